//! Findings and how they are printed: one line per finding (severity, the
//! rule with the standard's section, where, what), a summary line, or JSON.
//!
//! The exit code of `mgfmu check` is the number of errors over all files,
//! capped at 255 (warnings do not count), so CI can gate on it.

pub use mgfmu_fmi2::{Finding, Severity};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// The result of checking one FMU.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(crate) struct Report {
    file: String,
    pub(crate) findings: Vec<Finding>,
    /// What was checked (one entry per check group run), so a clean report
    /// says what it covered.
    pub(crate) checks: Vec<String>,
    /// Checks that could not run, with the reason (not findings: the cause is
    /// reported as a finding where it is one).
    skipped: Vec<String>,
}

impl Report {
    pub(crate) fn new(file: impl Into<String>) -> Self {
        Report { file: file.into(), ..Default::default() }
    }

    fn add(&mut self, severity: Severity, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        self.findings.push(Finding {
            severity,
            rule: rule.to_string(),
            location: location.into(),
            message: message.into(),
        });
    }

    pub(crate) fn error(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        self.add(Severity::Error, rule, location, message)
    }

    pub(crate) fn warning(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        self.add(Severity::Warning, rule, location, message)
    }

    pub(crate) fn checked(&mut self, what: impl Into<String>) {
        self.checks.push(what.into());
    }

    pub(crate) fn skip(&mut self, what: impl Into<String>) {
        let what = what.into();
        // Every probe computes the same run settings; say it once.
        if !self.skipped.contains(&what) {
            self.skipped.push(what);
        }
    }

    pub(crate) fn errors(&self) -> usize {
        self.findings.iter().filter(|f| f.severity == Severity::Error).count()
    }

    pub(crate) fn warnings(&self) -> usize {
        self.findings.iter().filter(|f| f.severity == Severity::Warning).count()
    }

    /// The human-readable report: findings, then one summary line.
    pub(crate) fn text(&self) -> String {
        let mut out = String::new();
        for f in &self.findings {
            let sev = match f.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            let _ = writeln!(out, "{}: {sev} [{}] {}: {}", self.file, f.rule, f.location, f.message);
        }
        for s in &self.skipped {
            let _ = writeln!(out, "{}: skipped: {s}", self.file);
        }
        let _ = writeln!(
            out,
            "{}: {} error(s), {} warning(s); {} check group(s) run: {}",
            self.file,
            self.errors(),
            self.warnings(),
            self.checks.len(),
            self.checks.join(", ")
        );
        out
    }
}

/// The exit code for a set of reports: the number of errors, capped at 255.
pub(crate) fn exit_code(reports: &[Report]) -> i32 {
    reports.iter().map(Report::errors).sum::<usize>().min(255) as i32
}

/// `--json`: one object with every report and the totals.
pub(crate) fn json(reports: &[Report]) -> String {
    let value = serde_json::json!({
        "reports": reports,
        "errors": reports.iter().map(Report::errors).sum::<usize>(),
        "warnings": reports.iter().map(Report::warnings).sum::<usize>(),
        "exit_code": exit_code(reports),
    });
    serde_json::to_string_pretty(&value).unwrap_or_else(|e| format!("{{\"error\": \"cannot write JSON: {e}\"}}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_code_counts_errors_only_and_caps() {
        let mut r = Report::new("a.fmu");
        r.error("FMI2 2.2.7", "x", "bad");
        r.warning("FMI2 2.2.7", "y", "meh");
        assert_eq!(exit_code(&[r.clone()]), 1);
        for _ in 0..300 {
            r.error("FMI2 2.2.7", "x", "bad");
        }
        assert_eq!(exit_code(&[r.clone()]), 255);
        let text = r.text();
        assert!(text.contains("a.fmu: error [FMI2 2.2.7] x: bad"), "{text}");
        assert!(text.contains("301 error(s), 1 warning(s)"), "{text}");
        let j: serde_json::Value = serde_json::from_str(&json(&[r])).unwrap();
        assert_eq!(j["errors"], 301);
        assert_eq!(j["reports"][0]["findings"][1]["where"], "y");
    }
}
