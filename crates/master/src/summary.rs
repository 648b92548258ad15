//! The text summary of a case: each figure the paper reports, measured on
//! the recorded results the same way every time, beside the paper's value
//! and the difference. What is measured is declared in the scenario file
//! (`[[paper]]` entries), so a reader can check the definition against the
//! paper's sentence it comes from:
//!
//! ```toml
//! [[paper]]
//! label = "common frequency under the frequency attack"
//! metric = "mean"               # mean | settling_time | first_above | max_deviation | alarms
//! signals = "plant.dg[*].omega" # globs over the CSV columns, space-separated
//! window = [25.0, 30.0]         # s
//! paper = 295.0                 # number, or text
//! law = 295.0                   # optional: what a stated steady-state law predicts
//! unit = "rad/s"
//! ```
//!
//! `law` puts a third value beside ours and the paper's (the 1 + beta^2 law
//! of the reverse-engineered bias cases); a case's table has that column only
//! when one of its checks has a `law`.
//!
//! Metrics, over the rows with `window[0] <= t <= window[1]`:
//! * `mean`: mean over time of the mean over the matching signals, times
//!   `scale` (default 1), minus `minus` (a column) first if given.
//! * `settling_time`: the time from `window[0]` after which every matching
//!   signal stays within `tolerance` of its target up to `window[1]`; the
//!   target is `target`, or each signal's own mean over `reference_window`.
//! * `first_above`: the time from `window[0]` to the first row where any
//!   matching signal (minus `minus`, in absolute value) exceeds `threshold`.
//! * `max_deviation`: the largest |signal - target| (target default 0) over
//!   the matching signals and rows, times `scale`.
//! * `alarms`: the matching signals that exceed `threshold` (default 0.5)
//!   anywhere in the window, as text ("none" if none).

use crate::observer::Recorder;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Metric {
    Mean,
    SettlingTime,
    FirstAbove,
    MaxDeviation,
    Alarms,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
enum Value {
    Number(f64),
    Text(String),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(x) if x.is_nan() => write!(f, "n/a"),
            Value::Number(x) => write!(f, "{}", short(*x)),
            Value::Text(s) => write!(f, "{s}"),
        }
    }
}

fn short(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:.3e}")
    } else if a >= 100.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperCheck {
    label: String,
    metric: Metric,
    signals: String,
    window: [f64; 2],
    #[serde(default)]
    minus: Option<String>,
    #[serde(default)]
    target: Option<f64>,
    #[serde(default)]
    reference_window: Option<[f64; 2]>,
    #[serde(default)]
    tolerance: Option<f64>,
    #[serde(default)]
    threshold: Option<f64>,
    #[serde(default)]
    scale: Option<f64>,
    paper: Value,
    #[serde(default)]
    law: Option<f64>,
    #[serde(default)]
    unit: String,
    #[serde(default)]
    note: String,
}

impl PaperCheck {
    /// The column patterns the check reads (its signals, and `minus`).
    pub fn signals(&self) -> impl Iterator<Item = &str> {
        self.signals.split_whitespace().chain(self.minus.as_deref())
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct CheckResult {
    label: String,
    ours: Value,
    paper: Value,
    law: Option<f64>,
    /// ours - paper, where both are numbers.
    diff: Option<f64>,
    unit: String,
    note: String,
}

fn rows_in(rec: &Recorder, w: [f64; 2]) -> Vec<usize> {
    let eps = 1e-9 * (1.0 + w[1].abs());
    rec.time.iter().enumerate().filter(|(_, &t)| t >= w[0] - eps && t <= w[1] + eps).map(|(i, _)| i).collect()
}

/// Measure one check on the recorded results.
fn measure(check: &PaperCheck, rec: &Recorder) -> Result<Value, String> {
    let mut signals: Vec<(&str, &[f64])> = Vec::new();
    for pattern in check.signals.split_whitespace() {
        for (n, d) in rec.matching(pattern) {
            if !signals.iter().any(|(m, _)| *m == n) {
                signals.push((n, d));
            }
        }
    }
    if signals.is_empty() {
        return Err(format!("no recorded column matches `{}`", check.signals));
    }
    let minus: Option<&[f64]> = match &check.minus {
        Some(m) => Some(rec.column(m).ok_or_else(|| format!("no recorded column `{m}`"))?),
        None => None,
    };
    let value = |s: &[f64], i: usize| s[i] - minus.map_or(0.0, |m| m[i]);
    let rows = rows_in(rec, check.window);
    if rows.is_empty() {
        return Err(format!("no rows in the window {:?} s (the run ends at {:?} s)", check.window, rec.time.last()));
    }
    let scale = check.scale.unwrap_or(1.0);
    Ok(match check.metric {
        Metric::Mean => {
            let mut sum = 0.0;
            for &i in &rows {
                sum += signals.iter().map(|(_, s)| value(s, i)).sum::<f64>() / signals.len() as f64;
            }
            Value::Number(scale * sum / rows.len() as f64)
        }
        Metric::SettlingTime => {
            let tol = check.tolerance.ok_or("settling_time needs a tolerance")?;
            let targets: Vec<f64> = match (check.target, check.reference_window) {
                (Some(t), _) => vec![t; signals.len()],
                (None, Some(rw)) => {
                    let r = rows_in(rec, rw);
                    if r.is_empty() {
                        return Err(format!("no rows in the reference window {rw:?}"));
                    }
                    signals.iter().map(|(_, s)| r.iter().map(|&i| value(s, i)).sum::<f64>() / r.len() as f64).collect()
                }
                (None, None) => return Err("settling_time needs a target or a reference_window".into()),
            };
            // The last row outside the band; settled right after it.
            let last_out = rows.iter().rev().find(|&&i| {
                signals.iter().zip(&targets).any(|((_, s), &target)| (scale * (value(s, i) - target)).abs() > tol)
            });
            match last_out {
                None => Value::Number(0.0),
                Some(&i) if i == *rows.last().unwrap_or(&i) => Value::Text("not settled".into()),
                Some(&i) => Value::Number(rec.time[i + 1] - check.window[0]),
            }
        }
        Metric::FirstAbove => {
            let th = check.threshold.ok_or("first_above needs a threshold")?;
            match rows.iter().find(|&&i| signals.iter().any(|(_, s)| (scale * value(s, i)).abs() > th)) {
                Some(&i) => Value::Number(rec.time[i] - check.window[0]),
                None => Value::Text("never".into()),
            }
        }
        Metric::MaxDeviation => {
            let target = check.target.unwrap_or(0.0);
            let worst = rows
                .iter()
                .flat_map(|&i| signals.iter().map(move |(_, s)| (s, i)))
                .map(|(s, i)| (scale * (value(s, i) - target)).abs())
                .fold(0.0, f64::max);
            Value::Number(worst)
        }
        Metric::Alarms => {
            let th = check.threshold.unwrap_or(0.5);
            let names: Vec<&str> =
                signals.iter().filter(|(_, s)| rows.iter().any(|&i| value(s, i) > th)).map(|(n, _)| *n).collect();
            Value::Text(if names.is_empty() { "none".into() } else { names.join(" ") })
        }
    })
}

pub fn evaluate(checks: &[PaperCheck], rec: &Recorder) -> Vec<CheckResult> {
    checks
        .iter()
        .map(|c| {
            let (ours, note) = match measure(c, rec) {
                Ok(v) => (v, c.note.clone()),
                Err(e) => (Value::Text("n/a".into()), format!("cannot measure: {e}")),
            };
            let diff = match (&ours, &c.paper) {
                (Value::Number(a), Value::Number(b)) if a.is_finite() => Some(a - b),
                _ => None,
            };
            CheckResult {
                label: c.label.clone(),
                ours,
                paper: c.paper.clone(),
                law: c.law,
                diff,
                unit: c.unit.clone(),
                note,
            }
        })
        .collect()
}

fn law_text(r: &CheckResult) -> String {
    r.law.map(short).unwrap_or_else(|| "-".into())
}

/// A plain-text table: one line per check.
pub fn table(case: &str, results: &[CheckResult]) -> String {
    let with_law = results.iter().any(|r| r.law.is_some());
    let mut out = format!("{case}\n");
    let w = results.iter().map(|r| r.label.len()).max().unwrap_or(10).max(10);
    let law_head = if with_law { format!("  {:>14}", "law") } else { String::new() };
    out.push_str(&format!(
        "  {:<w$}  {:>14}  {:>14}{law_head}  {:>11}  {}\n",
        "figure", "ours", "paper", "difference", "unit"
    ));
    for r in results {
        let diff = r.diff.map(short).unwrap_or_else(|| "-".into());
        let law = if with_law { format!("  {:>14}", law_text(r)) } else { String::new() };
        out.push_str(&format!(
            "  {:<w$}  {:>14}  {:>14}{law}  {:>11}  {}\n",
            r.label,
            r.ours.to_string(),
            r.paper.to_string(),
            diff,
            r.unit
        ));
        if !r.note.is_empty() {
            out.push_str(&format!("  {:<w$}    note: {}\n", "", r.note));
        }
    }
    out
}

/// The same as a Markdown table (for the README and `summary.md`).
pub fn markdown(case: &str, results: &[CheckResult]) -> String {
    let with_law = results.iter().any(|r| r.law.is_some());
    let (law_head, law_rule) = if with_law { (" law |", "---|") } else { ("", "") };
    let mut out = format!(
        "### {case}\n\n| figure | ours | paper |{law_head} difference | unit | note |\n|---|---|---|{law_rule}---|---|---|\n"
    );
    for r in results {
        let diff = r.diff.map(short).unwrap_or_else(|| "-".into());
        let law = if with_law { format!(" {} |", law_text(r)) } else { String::new() };
        out.push_str(&format!(
            "| {} | {} | {} |{law} {} | {} | {} |\n",
            r.label,
            r.ours,
            r.paper,
            diff,
            r.unit,
            r.note.replace('|', "/")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec() -> Recorder {
        use crate::observer::Observer;
        let mut r = Recorder::default();
        let names: Vec<String> =
            ["p.dg[1].omega", "p.dg[2].omega", "c.alarm[1,4]", "c.alarm[1,2]"].map(String::from).into();
        r.start(&names).unwrap();
        for k in 0..=100 {
            let t = k as f64 * 0.1;
            // Steps to 300 at t = 2, back to 314 from t = 6 on.
            let w = if (2.0..6.0).contains(&t) { 300.0 } else { 314.0 };
            let alarm = if t >= 2.0 { 1.0 } else { 0.0 };
            r.row(t, &[w, w + 2.0, alarm, 0.0]).unwrap();
        }
        r
    }

    fn check(metric: Metric, window: [f64; 2]) -> PaperCheck {
        PaperCheck {
            label: "x".into(),
            metric,
            signals: "p.dg[*].omega".into(),
            window,
            minus: None,
            target: None,
            reference_window: None,
            tolerance: None,
            threshold: None,
            scale: None,
            paper: Value::Number(0.0),
            law: None,
            unit: String::new(),
            note: String::new(),
        }
    }

    #[test]
    fn metrics_measure_what_they_say() {
        let r = rec();
        assert_eq!(measure(&check(Metric::Mean, [3.0, 5.0]), &r).unwrap(), Value::Number(301.0));
        let mut c = check(Metric::SettlingTime, [2.0, 10.0]);
        c.target = Some(315.0);
        c.tolerance = Some(1.5);
        let Value::Number(ts) = measure(&c, &r).unwrap() else { panic!() };
        assert!((ts - 4.0).abs() < 1e-9, "{ts}");
        c.target = Some(400.0);
        assert_eq!(measure(&c, &r).unwrap(), Value::Text("not settled".into()));
        c.target = None;
        c.reference_window = Some([0.0, 1.9]);
        let Value::Number(ts) = measure(&c, &r).unwrap() else { panic!() };
        assert!((ts - 4.0).abs() < 1e-9, "{ts}");
        let mut c = check(Metric::FirstAbove, [1.0, 10.0]);
        c.signals = "c.alarm*".into();
        c.threshold = Some(0.5);
        let Value::Number(td) = measure(&c, &r).unwrap() else { panic!() };
        assert!((td - 1.0).abs() < 1e-9, "{td}");
        c.metric = Metric::Alarms;
        assert_eq!(measure(&c, &r).unwrap(), Value::Text("c.alarm[1,4]".into()));
        c.window = [0.0, 1.5];
        assert_eq!(measure(&c, &r).unwrap(), Value::Text("none".into()));
        // dg[1] falls from 314 to 300 and dg[2] from 316 to 302: 14 below 314.
        let mut c = check(Metric::MaxDeviation, [0.0, 10.0]);
        c.target = Some(314.0);
        assert_eq!(measure(&c, &r).unwrap(), Value::Number(14.0));
        c.window = [6.0, 10.0];
        assert_eq!(measure(&c, &r).unwrap(), Value::Number(2.0));
        let e = measure(&check(Metric::Mean, [20.0, 30.0]), &r).unwrap_err();
        assert!(e.contains("no rows"), "{e}");
    }

    #[test]
    fn a_law_column_appears_only_when_a_check_states_a_law() {
        let r = rec();
        let plain = evaluate(&[check(Metric::Mean, [3.0, 5.0])], &r);
        assert!(!table("c", &plain).contains("law") && !markdown("c", &plain).contains("law"));
        assert!(markdown("c", &plain).contains("| figure | ours | paper | difference | unit | note |"));
        let mut with = check(Metric::Mean, [3.0, 5.0]);
        with.law = Some(301.5);
        let results = evaluate(&[with, check(Metric::Mean, [0.0, 1.0])], &r);
        let md = markdown("c", &results);
        assert!(md.contains("| figure | ours | paper | law | difference | unit | note |"), "{md}");
        assert!(md.contains("| 0.000 | 301.50 | 301.00 |") && md.contains("| 0.000 | - | 315.00 |"), "{md}");
        let text = table("c", &results);
        assert!(text.lines().nth(1).is_some_and(|h| h.contains("law")), "{text}");
    }
}
