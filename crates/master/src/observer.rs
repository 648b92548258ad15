//! Observers (libcosim's `observer`): what an execution reports its rows
//! to. The execution reads the recorded columns at every output point and
//! hands the row to each observer; [`Observer::step_complete`] hears every
//! communication point (progress, interruption).
//!
//! * [`Recorder`]: the rows in memory (plots, summaries, tests).
//! * the result files, CSV and Parquet: [`crate::output`].
//! * `Observers`: several at once.
//!
//! Columns are `time` and then `instance.variable`, the names FMPy's
//! `simulate_ssp` gives its result fields (component name, a dot, the FMU
//! variable name as in modelDescription.xml, e.g. `plant.dg[1].omega`).
//! By default every output of every component is recorded; `--outputs`
//! patterns select instead (`*` matches any run of characters, `?` one
//! character, everything else, brackets included, is literal; a pattern
//! without a dot matches the variable name in every component).
//!

use crate::system::CheckedSystem;
use mgfmu_fmi2::md::ScalarVariable;
use mgfmu_fmi2::{BaseType, Causality};
use std::path::Path;

/// One recorded column.
#[derive(Debug, Clone)]
pub(crate) struct Column {
    pub(crate) component: usize,
    pub(crate) var: ScalarVariable,
    /// `instance.variable`.
    pub(crate) name: String,
}

/// `*` and `?` wildcards; brackets are literal (FMI names are full of them).
pub(crate) fn glob_match(pattern: &str, text: &str) -> bool {
    // Bytes when both are ASCII (every name mgfmu writes): no allocation,
    // and select_columns tries each pattern on every variable (150,000 at
    // 1024 DGs). Otherwise characters, so that `?` is one character.
    if pattern.is_ascii() && text.is_ascii() {
        wildcard_match(pattern.as_bytes(), text.as_bytes(), b'*', b'?')
    } else {
        let p: Vec<char> = pattern.chars().collect();
        let t: Vec<char> = text.chars().collect();
        wildcard_match(&p, &t, '*', '?')
    }
}

fn wildcard_match<T: Copy + PartialEq>(p: &[T], t: &[T], any: T, one: T) -> bool {
    let (mut pi, mut ti) = (0, 0);
    let (mut star, mut mark) = (None, 0);
    while ti < t.len() {
        if pi < p.len() && (p[pi] == one || p[pi] == t[ti]) {
            pi += 1;
            ti += 1;
        } else if pi < p.len() && p[pi] == any {
            star = Some(pi);
            mark = ti;
            pi += 1;
        } else if let Some(s) = star {
            pi = s + 1;
            mark += 1;
            ti = mark;
        } else {
            return false;
        }
    }
    while pi < p.len() && p[pi] == any {
        pi += 1;
    }
    pi == p.len()
}

#[derive(Debug, thiserror::Error)]
pub enum ObserverError {
    #[error("--outputs pattern `{0}` matches no variable")]
    NoMatch(String),
    #[error("cannot write {path}: {source}")]
    Io { path: String, source: std::io::Error },
}

/// The columns to record: all outputs, or the variables matching any
/// pattern (any causality, so parameters and locals can be recorded too).
pub(crate) fn select_columns(system: &CheckedSystem, patterns: &[String]) -> Result<Vec<Column>, ObserverError> {
    let mut cols = Vec::new();
    let mut used = vec![false; patterns.len()];
    // One buffer for the full names: most variables are not recorded, and a
    // 1024-DG system has 150,000 of them.
    let mut full = String::new();
    let literal: Vec<bool> = patterns.iter().map(|p| !p.contains(['*', '?'])).collect();
    for (ci, c) in system.components.iter().enumerate() {
        for v in c.variables() {
            if matches!(v.base_type(), Some(BaseType::String) | None) {
                continue;
            }
            full.clear();
            full.push_str(&c.name);
            full.push('.');
            full.push_str(&v.name);
            let take = if patterns.is_empty() {
                v.causality() == Causality::Output
            } else {
                let mut any = false;
                for (k, p) in patterns.iter().enumerate() {
                    let hit = if literal[k] {
                        *p == full || *p == v.name
                    } else if p.contains('.') {
                        glob_match(p, &full) || glob_match(p, &v.name)
                    } else {
                        glob_match(p, &v.name)
                    };
                    if hit {
                        used[k] = true;
                        any = true;
                    }
                }
                any
            };
            if take {
                cols.push(Column { component: ci, var: v.clone(), name: full.clone() });
            }
        }
    }
    if let Some(k) = used.iter().position(|u| !u) {
        return Err(ObserverError::NoMatch(patterns[k].clone()));
    }
    Ok(cols)
}

/// What an execution reports to.
pub trait Observer {
    /// Before the first row: the recorded columns' names.
    fn start(&mut self, _names: &[String]) -> Result<(), ObserverError> {
        Ok(())
    }
    /// One recorded row: the time and a value per column.
    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError>;
    /// After every communication point (recorded or not).
    fn step_complete(&mut self, _t: f64) {}
    /// After the last row, also of a run that failed: write out what is
    /// held.
    fn finish(&mut self) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// Several observers, each told in turn.
#[derive(Default)]
pub(crate) struct Observers<'a> {
    list: Vec<&'a mut dyn Observer>,
}

impl<'a> Observers<'a> {
    pub(crate) fn new() -> Self {
        Observers { list: Vec::new() }
    }

    pub(crate) fn with(mut self, o: &'a mut dyn Observer) -> Self {
        self.list.push(o);
        self
    }

    pub(crate) fn push(&mut self, o: &'a mut dyn Observer) {
        self.list.push(o);
    }
}

impl Observer for Observers<'_> {
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        self.list.iter_mut().try_for_each(|o| o.start(names))
    }
    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        self.list.iter_mut().try_for_each(|o| o.row(t, values))
    }
    fn step_complete(&mut self, t: f64) {
        self.list.iter_mut().for_each(|o| o.step_complete(t))
    }
    /// Every observer is finished, even after one fails; the first error
    /// is returned.
    fn finish(&mut self) -> Result<(), ObserverError> {
        let mut first = Ok(());
        for o in &mut self.list {
            let r = o.finish();
            if first.is_ok() {
                first = r;
            }
        }
        first
    }
}

/// The rows in memory.
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// One vector per column, aligned with `time`.
    pub data: Vec<Vec<f64>>,
    /// Rows to make room for at the start (the run's row count): columns
    /// that grow by doubling copy themselves over and over (glibc's realloc
    /// copies blocks this large), 10 % of a full-output run's CPU.
    expected_rows: usize,
}

impl Observer for Recorder {
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        self.names = names.to_vec();
        self.time = Vec::with_capacity(self.expected_rows);
        self.data = (0..names.len()).map(|_| Vec::with_capacity(self.expected_rows)).collect();
        Ok(())
    }

    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        self.time.push(t);
        for (col, &v) in self.data.iter_mut().zip(values) {
            col.push(v);
        }
        Ok(())
    }
}

impl Recorder {
    /// A recorder that makes room for `rows` rows (at most 2^20; more grow
    /// as they come) when the run starts.
    pub fn expecting(rows: usize) -> Recorder {
        Recorder { expected_rows: rows.min(1 << 20), ..Default::default() }
    }

    pub fn rows(&self) -> usize {
        self.time.len()
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.data[i].as_slice())
    }

    /// Columns whose names match a glob pattern, in column order.
    pub fn matching(&self, pattern: &str) -> Vec<(&str, &[f64])> {
        self.names
            .iter()
            .zip(&self.data)
            .filter(|(n, _)| glob_match(pattern, n))
            .map(|(n, d)| (n.as_str(), d.as_slice()))
            .collect()
    }
}

/// A [`Recorder`] of some of the columns: `kept` (indices into the rows'
/// columns), or every column.
pub(crate) struct Kept {
    recorder: Recorder,
    kept: Option<Vec<usize>>,
    row: Vec<f64>,
}

impl Kept {
    pub(crate) fn new(recorder: Recorder, kept: Option<Vec<usize>>) -> Kept {
        Kept { recorder, kept, row: Vec::new() }
    }

    pub(crate) fn into_recorder(self) -> Recorder {
        self.recorder
    }
}

impl Observer for Kept {
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        match &self.kept {
            None => self.recorder.start(names),
            Some(kept) => {
                let names: Vec<String> = kept.iter().filter_map(|&k| names.get(k).cloned()).collect();
                self.recorder.start(&names)
            }
        }
    }

    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        match &self.kept {
            None => self.recorder.row(t, values),
            Some(kept) => {
                self.row.clear();
                self.row.extend(kept.iter().filter_map(|&k| values.get(k).copied()));
                self.recorder.row(t, &self.row)
            }
        }
    }
}

/// Read a CSV written by [`Recorder`] (for `mgfmu plot` and tests).
pub fn read_csv(path: &Path) -> Result<Recorder, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().ok_or_else(|| format!("{} is empty", path.display()))?;
    let fields = split_csv(header);
    if fields.first().map(String::as_str) != Some("time") {
        return Err(format!("{}: the first column is not `time`", path.display()));
    }
    let names: Vec<String> = fields[1..].to_vec();
    let mut rec = Recorder::default();
    rec.start(&names).map_err(|e| e.to_string())?;
    for (k, line) in lines.enumerate() {
        let vals: Result<Vec<f64>, _> = line.split(',').map(|x| x.trim().parse::<f64>()).collect();
        let vals = vals.map_err(|e| format!("{} line {}: {e}", path.display(), k + 2))?;
        if vals.len() != rec.names.len() + 1 {
            return Err(format!(
                "{} line {}: {} fields, expected {}",
                path.display(),
                k + 2,
                vals.len(),
                rec.names.len() + 1
            ));
        }
        rec.row(vals[0], &vals[1..]).map_err(|e| e.to_string())?;
    }
    Ok(rec)
}

fn split_csv(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            (c, _) => cur.push(c),
        }
    }
    out.push(cur);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_treat_brackets_literally() {
        assert!(glob_match("plant.dg[*].omega", "plant.dg[1].omega"));
        assert!(glob_match("rx[1,4].*", "rx[1,4].omega"));
        assert!(!glob_match("rx[1,4].*", "rx[1,2].omega"));
        assert!(glob_match("*", "anything"));
        assert!(glob_match("dg[?].P", "dg[3].P"));
        assert!(!glob_match("dg[?].P", "dg[3].Q"));
        // `?` is one character, also outside ASCII.
        assert!(glob_match("dg[?].P", "dg[\u{3c9}].P"));
        assert!(glob_match("\u{3c9}*", "\u{3c9}_n"));
        assert!(!glob_match("dg[?].P", "dg[\u{3c9}\u{3c9}].P"));
        assert!(glob_match("a*b*c", "aXXbYYc"));
        assert!(!glob_match("a*b*c", "aXXbYY"));
    }

    #[test]
    fn csv_round_trips_exactly_and_quotes_commas() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        let names = vec!["a.rx[1,4].omega".to_string(), "a.y".to_string()];
        let mut r = Recorder::default();
        let mut csv = crate::output::csv::CsvWriter::new(&path);
        let mut both = Observers::new().with(&mut r).with(&mut csv);
        both.start(&names).unwrap();
        both.row(0.0, &[314.0, 0.1 + 0.2]).unwrap();
        both.row(1e-3, &[-1.25e-12, 3.0]).unwrap();
        both.finish().unwrap();
        drop(both);
        // Written at finish: readable before the writer is dropped.
        let back = read_csv(&path).unwrap();
        assert_eq!(back.names, r.names);
        assert_eq!(back.time, r.time);
        assert_eq!(back.data, r.data);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("time,\"a.rx[1,4].omega\",a.y\n"), "{text}");
    }
}
