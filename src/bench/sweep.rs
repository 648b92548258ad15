//! `mgfmu sweep`: many scenarios of one SSP system, in parallel, one
//! summary row per run.
//!
//! The user's description of the file is docs/master.md ("Sweeps"), with
//! an example in scenarios/sweeps/. A sweep file (TOML) names the
//! parameters and how to vary them:
//!
//! ```toml
//! mode = "grid"            # every combination; or "monte-carlo"
//! runs = 100               # monte-carlo only: how many draws
//! seed = 1                 # monte-carlo only
//! stop = 20.0              # simulated seconds per run
//! step = 0.01              # macro step (s)
//! signal = "omega"         # the attacked signal: omega or mP_P
//! [parameters]
//! beta = [1.0, 2.0, 5.0]
//! kind = ["bias", "ramp", "lti"]
//! magnitude = [0.5, 2.0]
//! link = ["4->1", "1->2"]
//! onset = [5.0, 10.0]
//! ```
//!
//! In a grid every list is a set of values. In a Monte Carlo sweep a
//! numeric list `[lo, hi]` is a uniform range and a list of strings (or a
//! numeric list of another length) a set to draw from. `kind` is an attack
//! kind of the attack FMU's link stage (bias, ramp: `magnitude` is the
//! rate, sinusoid, noise, dos, delay: `magnitude` is the delay in s, set
//! before the start) or `lti`, the paper's LTI attack on that link alone
//! (d0 = magnitude). Each run is the auxiliary layer on (`aux = false` in
//! the file turns it off) plus that one attack from `onset`.
//!
//! Runs are numbered 0.. in the file's order; `--shard K/N` takes the runs
//! whose number is K-1 modulo N, so N machines cover the sweep between them
//! and their CSVs concatenate (each row carries its run number):
//! `mgfmu sweep-merge` checks the shards' headers, that no run is there
//! twice (and, given the sweep file, that none is missing) and writes the
//! rows in run order, the unsharded sweep's CSV. Workers
//! are threads; each loads the system once (its own unpacked FMUs and
//! libraries) and runs its share one after another, so no two runs share
//! an instance.

use mgfmu_master::observer::Recorder;
use mgfmu_master::scenario::{Event, EventValue, Scenario};
use mgfmu_master::system::{self, CheckedSystem};
use mgfmu_master::{NoHooks, RunOptions};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("sweep file {path}: {message}")]
    File { path: String, message: String },
    #[error("sweep: the system: {0}")]
    System(String),
    #[error("sweep: cannot write {path}: {source}")]
    Io { path: String, source: std::io::Error },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    #[default]
    Grid,
    MonteCarlo,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    #[serde(default)]
    pub mode: Mode,
    #[serde(default = "default_runs")]
    pub runs: usize,
    #[serde(default = "default_seed")]
    pub seed: u64,
    #[serde(default = "default_stop")]
    pub stop: f64,
    #[serde(default = "default_step")]
    pub step: f64,
    #[serde(default = "default_signal")]
    pub signal: String,
    #[serde(default = "default_aux")]
    pub aux: bool,
    #[serde(default)]
    pub parameters: Parameters,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    pub beta: Option<Vec<f64>>,
    pub kind: Option<Vec<String>>,
    pub magnitude: Option<Vec<f64>>,
    pub link: Option<Vec<String>>,
    pub onset: Option<Vec<f64>>,
}

fn default_runs() -> usize {
    20
}
fn default_seed() -> u64 {
    1
}
fn default_stop() -> f64 {
    20.0
}
fn default_step() -> f64 {
    0.01
}
fn default_signal() -> String {
    "omega".into()
}
fn default_aux() -> bool {
    true
}

/// One run's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    pub index: usize,
    pub beta: Option<f64>,
    pub kind: String,
    pub magnitude: f64,
    /// (receiver, sender), 1-based.
    pub link: (usize, usize),
    pub onset: f64,
}

/// What one run measured.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub spec: RunSpec,
    /// max over DGs and time of |omega_i - omega*| (rad/s).
    pub max_freq_dev: f64,
    /// Links whose alarm rose at some time.
    pub alarms: usize,
    /// Alarmed links other than the attacked one.
    pub false_alarms: usize,
    /// First alarm of the attacked link minus the onset (s); None if never.
    pub detection_delay: Option<f64>,
    /// mean omega over DGs at the end (rad/s).
    pub final_omega: f64,
    pub wall_s: f64,
    pub error: Option<String>,
}

pub const KINDS: [(&str, i64); 7] =
    [("bias", 1), ("ramp", 2), ("sinusoid", 3), ("noise", 4), ("dos", 6), ("delay", 7), ("lti", -1)];

/// Parse `i->j`/`j->i` notation: "4->1" is the link from sender 4 to receiver 1.
pub fn parse_link(s: &str) -> Option<(usize, usize)> {
    let (from, to) = s.split_once("->")?;
    let (from, to) = (from.trim().parse().ok()?, to.trim().parse().ok()?);
    Some((to, from))
}

/// "K/N" with 1 <= K <= N.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or_else(|| format!("shard `{s}` is not K/N"))?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| format!("shard `{s}`: K is not a number"))?,
        n.trim().parse().map_err(|_| format!("shard `{s}`: N is not a number"))?,
    );
    if n == 0 || k == 0 || k > n {
        return Err(format!("shard `{s}`: need 1 <= K <= N"));
    }
    Ok((k, n))
}

/// Is run `index` in shard K/N?
pub fn in_shard(index: usize, (k, n): (usize, usize)) -> bool {
    index % n == k - 1
}

impl SweepFile {
    pub fn from_toml(text: &str, origin: &str) -> Result<SweepFile, SweepError> {
        let f: SweepFile =
            toml::from_str(text).map_err(|e| SweepError::File { path: origin.into(), message: e.to_string() })?;
        let bad = |m: String| SweepError::File { path: origin.into(), message: m };
        if !(f.stop > 0.0 && f.stop.is_finite() && f.step > 0.0 && f.step <= f.stop) {
            return Err(bad(format!("stop = {} and step = {} must satisfy 0 < step <= stop", f.stop, f.step)));
        }
        if f.signal != "omega" && f.signal != "mP_P" {
            return Err(bad(format!("signal `{}` is neither omega nor mP_P", f.signal)));
        }
        for k in f.parameters.kind.iter().flatten() {
            if !KINDS.iter().any(|(n, _)| n == k) {
                let names: Vec<&str> = KINDS.iter().map(|(n, _)| *n).collect();
                return Err(bad(format!("unknown attack kind `{k}` (one of {})", names.join(", "))));
            }
        }
        for l in f.parameters.link.iter().flatten() {
            if parse_link(l).is_none() {
                return Err(bad(format!("link `{l}` is not `sender->receiver`, e.g. \"4->1\"")));
            }
        }
        for (name, v) in
            [("beta", &f.parameters.beta), ("magnitude", &f.parameters.magnitude), ("onset", &f.parameters.onset)]
        {
            if let Some(v) = v {
                if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
                    return Err(bad(format!("`{name}` needs finite values")));
                }
            }
        }
        if f.parameters.kind.as_ref().is_some_and(|v| v.is_empty())
            || f.parameters.link.as_ref().is_some_and(|v| v.is_empty())
        {
            return Err(bad("`kind` and `link` need at least one entry".into()));
        }
        if f.mode == Mode::MonteCarlo && f.runs == 0 {
            return Err(bad("runs must be at least 1".into()));
        }
        Ok(f)
    }

    pub fn from_file(path: &Path) -> Result<SweepFile, SweepError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SweepError::File { path: path.display().to_string(), message: e.to_string() })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Every run of the sweep, numbered in order.
    pub fn runs(&self) -> Vec<RunSpec> {
        let p = &self.parameters;
        let beta: Vec<Option<f64>> = p.beta.as_ref().map_or(vec![None], |v| v.iter().map(|&b| Some(b)).collect());
        let kind = p.kind.clone().unwrap_or_else(|| vec!["bias".into()]);
        let mag = p.magnitude.clone().unwrap_or_else(|| vec![1.0]);
        let link: Vec<(usize, usize)> =
            p.link.as_ref().map_or(vec![(1, 4)], |v| v.iter().filter_map(|s| parse_link(s)).collect());
        let onset = p.onset.clone().unwrap_or_else(|| vec![self.stop / 4.0]);
        let mut out = Vec::new();
        match self.mode {
            Mode::Grid => {
                for &b in &beta {
                    for k in &kind {
                        for &m in &mag {
                            for &l in &link {
                                for &o in &onset {
                                    out.push(RunSpec {
                                        index: out.len(),
                                        beta: b,
                                        kind: k.clone(),
                                        magnitude: m,
                                        link: l,
                                        onset: o,
                                    });
                                }
                            }
                        }
                    }
                }
            }
            Mode::MonteCarlo => {
                let mut rng = SplitMix(self.seed);
                let range = |rng: &mut SplitMix, v: &[f64]| {
                    if v.len() == 2 {
                        v[0] + (v[1] - v[0]) * rng.uniform()
                    } else {
                        v[rng.below(v.len())]
                    }
                };
                for index in 0..self.runs {
                    let b = p.beta.as_ref().map(|v| range(&mut rng, v));
                    let k = kind[rng.below(kind.len())].clone();
                    let m = range(&mut rng, &mag);
                    let l = link[rng.below(link.len())];
                    let o = range(&mut rng, &onset);
                    out.push(RunSpec { index, beta: b, kind: k, magnitude: m, link: l, onset: o });
                }
            }
        }
        out
    }

    /// The scenario of one run.
    pub fn scenario(&self, r: &RunSpec) -> Scenario {
        let mut events = Vec::new();
        let mut ev = |set: String, value: EventValue| events.push(Event { time: 0.0, set, value, note: String::new() });
        ev("controller.aux_layer".into(), EventValue::Bool(self.aux));
        if let Some(b) = r.beta {
            ev("controller.beta".into(), EventValue::Real(b));
        }
        let sig = &self.signal;
        let (i, j) = r.link;
        if r.kind == "lti" {
            // Component k of the LTI attack is the one on this link; the
            // run fails (and says so) if the system has none there.
            ev(format!("attack.lti.{sig}.t_start"), EventValue::Real(r.onset));
            ev(format!("attack.lti.{sig}.on[{}]", lti_component(j, i)), EventValue::Bool(true));
            ev(format!("attack.lti.{sig}.d0[{}]", lti_component(j, i)), EventValue::Real(r.magnitude));
        } else {
            let code = KINDS.iter().find(|(n, _)| *n == r.kind).map_or(1, |(_, c)| *c);
            let slot = format!("attack.link[{i},{j}].{sig}");
            ev(format!("{slot}.kind"), EventValue::Int(code));
            ev(format!("{slot}.t_start"), EventValue::Real(r.onset));
            let field = match r.kind.as_str() {
                "ramp" => Some("rate"),
                "delay" => Some("delay"),
                "dos" => None,
                _ => Some("magnitude"),
            };
            if let Some(f) = field {
                // Noise bounds and delays are magnitudes; bias, ramp and
                // sinusoid keep the sign.
                let x = if matches!(r.kind.as_str(), "noise" | "delay") { r.magnitude.abs() } else { r.magnitude };
                ev(format!("{slot}.{f}"), EventValue::Real(x));
            }
        }
        Scenario { name: format!("sweep-{}", r.index), events, ..Default::default() }
    }
}

/// A placeholder for the LTI component of link sender -> receiver,
/// resolved against the attack FMU by `resolve_lti`.
fn lti_component(sender: usize, receiver: usize) -> String {
    format!("@{sender}->{receiver}")
}

struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Resolve the `[@j->i]` placeholders of LTI events to the component of
/// that link, found by the description of the attack FMU's
/// `lti.<signal>.on[k]` ("... (link j->i, ...").
fn resolve_lti(system: &CheckedSystem, sig: &str, mut sc: Scenario) -> Result<Scenario, String> {
    for e in &mut sc.events {
        let Some(start) = e.set.find("[@") else { continue };
        let end = start + e.set[start..].find(']').ok_or("unterminated placeholder")?;
        let link = e.set[start + 2..end].to_string();
        let ci = system.component_index("attack").ok_or("the system has no component `attack`")?;
        let on_prefix = format!("lti.{sig}.on[");
        let needle = format!("(link {link},");
        let k = system.components[ci]
            .variables()
            .iter()
            .find(|v| v.name.starts_with(&on_prefix) && v.description.as_deref().unwrap_or("").contains(&needle))
            .map(|v| v.name[on_prefix.len()..].trim_end_matches(']').to_string())
            .ok_or_else(|| format!("the LTI attack of the attack FMU has no component on link {link}"))?;
        e.set = format!("{}[{k}]{}", &e.set[..start], &e.set[end + 1..]);
    }
    Ok(sc)
}

/// Run one scenario on a loaded system and summarize it.
pub fn run_one(system: &CheckedSystem, file: &SweepFile, spec: &RunSpec) -> RunSummary {
    let started = Instant::now();
    let mut summary = RunSummary {
        spec: spec.clone(),
        max_freq_dev: f64::NAN,
        alarms: 0,
        false_alarms: 0,
        detection_delay: None,
        final_omega: f64::NAN,
        wall_s: 0.0,
        error: None,
    };
    let result = (|| -> Result<(), String> {
        let scenario = resolve_lti(system, &file.signal, file.scenario(spec))?;
        let opts = RunOptions {
            stop: Some(file.stop),
            step: Some(file.step),
            outputs: vec!["plant.dg[*].omega".into(), "controller.rx[*].t_alarm".into()],
            fmu_logging: false,
            ..Default::default()
        };
        // This run's flight recorder, the current thread's for the crash
        // handler of a confined sweep (crates/master/src/guard.rs).
        let recorder = mgfmu_master::guard::recorder();
        let _watch = mgfmu_master::guard::watch(&recorder);
        let outcome =
            mgfmu_master::run_checked(system, &scenario, &opts, &mut Recorder::default(), &mut NoHooks, Some(recorder))
                .map_err(|e| e.to_string())?;
        let rec = &outcome.recorder;
        let omega_star = system
            .component_index("controller")
            .and_then(|c| system.components[c].variable("omega_star"))
            .and_then(|v| v.ty().start_f64())
            .unwrap_or(314.0);
        let omegas = rec.matching("plant.dg[*].omega");
        summary.max_freq_dev =
            omegas.iter().flat_map(|(_, c)| c.iter()).fold(0.0, |m: f64, w| m.max((w - omega_star).abs()));
        summary.final_omega = omegas.iter().filter_map(|(_, c)| c.last()).sum::<f64>() / omegas.len().max(1) as f64;
        let (i, j) = spec.link;
        let attacked = format!("controller.rx[{i},{j}].t_alarm");
        for (name, col) in rec.matching("controller.rx[*].t_alarm") {
            let t = col.last().copied().unwrap_or(-1.0);
            if t >= 0.0 {
                summary.alarms += 1;
                if name == attacked {
                    summary.detection_delay = Some(t - spec.onset);
                } else {
                    summary.false_alarms += 1;
                }
            }
        }
        Ok(())
    })();
    summary.error = result.err();
    summary.wall_s = started.elapsed().as_secs_f64();
    summary
}

pub const CSV_HEADER: &str =
    "run,beta,kind,magnitude,link,onset,max_freq_dev_rad_s,alarms,false_alarms,detection_delay_s,final_omega_rad_s,wall_s,error";

pub fn csv_row(s: &RunSummary) -> String {
    let r = &s.spec;
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    // Commas too: the field stays one CSV field for naive readers.
    let err = s.error.as_deref().unwrap_or("").replace('"', "'").replace(',', ";");
    format!(
        "{},{},{},{},{}->{},{},{},{},{},{},{},{:.4},\"{}\"",
        r.index,
        opt(r.beta),
        r.kind,
        r.magnitude,
        r.link.1,
        r.link.0,
        r.onset,
        s.max_freq_dev,
        s.alarms,
        s.false_alarms,
        opt(s.detection_delay),
        s.final_omega,
        s.wall_s,
        err
    )
}

/// What a sweep did.
pub struct SweepOutcome {
    pub runs: usize,
    pub failed: usize,
    pub wall_s: f64,
    pub threads: usize,
}

/// Run `specs` on `threads` workers, writing a CSV row per run (in run
/// order) to `out`. Each worker loads `ssp` itself.
pub fn run_sweep(
    ssp: &Path,
    file: &SweepFile,
    specs: &[RunSpec],
    threads: usize,
    out: &mut dyn Write,
    progress: bool,
) -> Result<SweepOutcome, SweepError> {
    let threads = threads.max(1).min(specs.len().max(1));
    let started = Instant::now();
    let io = |source| SweepError::Io { path: "the CSV".into(), source };
    writeln!(out, "{CSV_HEADER}").map_err(io)?;
    let bar = if progress {
        let b = indicatif::ProgressBar::new(specs.len() as u64);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} runs ({elapsed}, eta {eta}) {msg}")
        {
            b.set_style(style.progress_chars("=> "));
        }
        Some(b)
    } else {
        None
    };
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<Result<RunSummary, String>>();
    let mut failed = 0;
    let mut written = 0;
    let result = std::thread::scope(|scope| -> Result<(), SweepError> {
        for _ in 0..threads {
            let tx = tx.clone();
            let next = &next;
            scope.spawn(move || {
                let system = match system::load(ssp) {
                    Ok(s) => s,
                    Err(e) => {
                        let _ = tx.send(Err(e.to_string()));
                        return;
                    }
                };
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = specs.get(k) else { break };
                    if tx.send(Ok(run_one(&system, file, spec))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        // Rows in run order: finished runs wait here for their predecessors.
        let mut pending: BTreeMap<usize, RunSummary> = BTreeMap::new();
        let mut load_error = None;
        for msg in rx {
            let s = match msg {
                Ok(s) => s,
                Err(e) => {
                    load_error = Some(e);
                    next.store(specs.len(), Ordering::Relaxed);
                    continue;
                }
            };
            if s.error.is_some() {
                failed += 1;
            }
            pending.insert(s.spec.index, s);
            while let Some(first) = pending.first_key_value().map(|(k, _)| *k) {
                if first != specs[written].index {
                    break;
                }
                let s = pending.remove(&first).expect("present");
                writeln!(out, "{}", csv_row(&s)).map_err(io)?;
                written += 1;
                if let Some(b) = &bar {
                    b.inc(1);
                }
            }
        }
        if let Some(e) = load_error {
            return Err(SweepError::System(e));
        }
        Ok(())
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    result?;
    out.flush().map_err(io)?;
    Ok(SweepOutcome { runs: written, failed, wall_s: started.elapsed().as_secs_f64(), threads })
}

/// The CSVs of a sweep's shards (name, text) as the one CSV of the whole
/// sweep: rows in run order under the one header. `expected_runs`: the
/// sweep's run count, when every run must be present.
pub fn merge_shards(shards: &[(String, String)], expected_runs: Option<usize>) -> Result<String, SweepError> {
    let bad = |path: &str, message: String| SweepError::File { path: path.to_string(), message };
    let mut rows: BTreeMap<usize, (&str, &str)> = BTreeMap::new();
    for (name, text) in shards {
        let mut lines = text.lines();
        match lines.next() {
            Some(h) if h == CSV_HEADER => {}
            Some(h) => return Err(bad(name, format!("the header is not an mgfmu sweep CSV's: `{h}`"))),
            None => return Err(bad(name, "empty: not an mgfmu sweep CSV".into())),
        }
        for (i, line) in lines.enumerate().filter(|(_, l)| !l.is_empty()) {
            let run = line
                .split(',')
                .next()
                .and_then(|r| r.parse::<usize>().ok())
                .ok_or_else(|| bad(name, format!("line {}: no run number in the first field: `{line}`", i + 2)))?;
            if let Some((other, _)) = rows.insert(run, (name, line)) {
                return Err(bad(name, format!("run {run} is also in {other}: are two shards the same K/N?")));
            }
        }
    }
    if let Some(n) = expected_runs {
        let missing: Vec<String> = (0..n).filter(|r| !rows.contains_key(r)).map(|r| r.to_string()).collect();
        if !missing.is_empty() {
            let shown = missing.iter().take(20).cloned().collect::<Vec<_>>().join(", ");
            return Err(SweepError::System(format!(
                "{} of the sweep's {n} runs are in no shard (runs {shown}{}): a shard is missing or failed",
                missing.len(),
                if missing.len() > 20 { ", ..." } else { "" }
            )));
        }
        if let Some((&run, (name, _))) = rows.range(n..).next() {
            return Err(bad(name, format!("run {run} is not a run of the sweep (it has {n})")));
        }
    }
    let mut out = String::with_capacity(shards.iter().map(|(_, t)| t.len()).sum());
    out.push_str(CSV_HEADER);
    out.push('\n');
    for (_, line) in rows.values() {
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_merge_in_run_order_and_gaps_or_repeats_are_errors() {
        let shard = |rows: &[usize]| {
            let mut t = format!("{CSV_HEADER}\n");
            for r in rows {
                t.push_str(&format!("{r},1,bias,1,4->1,1,0.1,1,0,0.05,314,0.5,\"\"\n"));
            }
            t
        };
        let parts = vec![("a".to_string(), shard(&[0, 2])), ("b".to_string(), shard(&[1, 3]))];
        let merged = merge_shards(&parts, Some(4)).unwrap();
        let runs: Vec<&str> = merged.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
        assert_eq!(runs, ["0", "1", "2", "3"]);
        assert_eq!(merged.lines().next(), Some(CSV_HEADER));
        assert!(merge_shards(&parts, Some(5)).unwrap_err().to_string().contains("runs 4"));
        let twice = vec![parts[0].clone(), parts[0].clone()];
        assert!(merge_shards(&twice, None).unwrap_err().to_string().contains("run 0 is also in a"));
        let foreign = vec![("c".to_string(), "time,x\n0,1\n".to_string())];
        assert!(merge_shards(&foreign, None).unwrap_err().to_string().contains("header"));
    }

    fn file(text: &str) -> SweepFile {
        SweepFile::from_toml(text, "test").unwrap()
    }

    #[test]
    fn a_grid_is_the_product_in_file_order() {
        let f = file(
            "[parameters]\nbeta = [1.0, 2.0]\nkind = [\"bias\", \"lti\"]\nlink = [\"4->1\"]\nonset = [1.0, 2.0, 3.0]\n",
        );
        let runs = f.runs();
        assert_eq!(runs.len(), 12);
        assert_eq!(runs.iter().map(|r| r.index).collect::<Vec<_>>(), (0..12).collect::<Vec<_>>());
        assert_eq!(
            runs[0],
            RunSpec { index: 0, beta: Some(1.0), kind: "bias".into(), magnitude: 1.0, link: (1, 4), onset: 1.0 }
        );
        assert_eq!((runs[11].beta, runs[11].kind.as_str(), runs[11].onset), (Some(2.0), "lti", 3.0));
    }

    #[test]
    fn monte_carlo_draws_inside_the_ranges_reproducibly() {
        let text = "mode = \"monte-carlo\"\nruns = 50\nseed = 7\n[parameters]\nmagnitude = [0.5, 2.0]\nonset = [1.0, 5.0]\nkind = [\"bias\", \"ramp\", \"noise\"]\n";
        let a = file(text).runs();
        assert_eq!(a.len(), 50);
        assert!(a.iter().all(|r| (0.5..2.0).contains(&r.magnitude) && (1.0..5.0).contains(&r.onset)));
        assert!(a.iter().any(|r| r.kind == "ramp") && a.iter().any(|r| r.kind == "noise"));
        assert_eq!(a, file(text).runs(), "same seed, same runs");
        assert_ne!(a, file(&text.replace("seed = 7", "seed = 8")).runs());
    }

    #[test]
    fn shards_partition_the_runs() {
        assert_eq!(parse_shard("2/3"), Ok((2, 3)));
        for bad in ["0/3", "4/3", "1/0", "x/2", "3"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
        let n = 3;
        let mut seen = vec![0; 10];
        for k in 1..=n {
            for i in (0..10).filter(|&i| in_shard(i, (k, n))) {
                seen[i] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let err = |t: &str| SweepFile::from_toml(t, "s.toml").unwrap_err().to_string();
        assert!(err("[parameters]\nkind = [\"laser\"]\n").contains("unknown attack kind `laser`"));
        assert!(err("[parameters]\nlink = [\"4-1\"]\n").contains("link `4-1`"));
        assert!(err("stop = 1.0\nstep = 2.0\n").contains("0 < step <= stop"));
        assert!(err("signal = \"v\"\n").contains("signal `v`"));
        assert!(err("bogus = 1\n").contains("bogus"));
    }

    #[test]
    fn the_shipped_example_sweep_parses() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sweeps/beta-kind-grid.toml");
        let f = SweepFile::from_file(&path).unwrap();
        let runs = f.runs();
        assert_eq!(runs.len(), 6, "3 betas x 2 kinds");
        assert_eq!((runs[5].beta, runs[5].kind.as_str(), runs[5].link), (Some(5.0), "ramp", (1, 4)));
    }

    #[test]
    fn scenarios_set_the_attack_of_the_run() {
        let f = file("stop = 4.0\n");
        let r = RunSpec { index: 3, beta: Some(2.5), kind: "ramp".into(), magnitude: 0.5, link: (1, 4), onset: 1.5 };
        let sets: Vec<(String, f64)> =
            f.scenario(&r).events.iter().map(|e| (e.set.clone(), e.value.as_f64())).collect();
        for want in [
            ("controller.aux_layer", 1.0),
            ("controller.beta", 2.5),
            ("attack.link[1,4].omega.kind", 2.0),
            ("attack.link[1,4].omega.t_start", 1.5),
            ("attack.link[1,4].omega.rate", 0.5),
        ] {
            assert!(sets.iter().any(|(s, v)| s == want.0 && *v == want.1), "{want:?} not in {sets:?}");
        }
        assert_eq!(parse_link("4->1"), Some((1, 4)));
    }
}
