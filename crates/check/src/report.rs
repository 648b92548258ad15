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
    /// The confinement the probes ran under (what was in force), `None`
    /// when they ran without one (`--no-sandbox`, or no probe ran).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) sandbox: Option<String>,
    /// One line per protection the kernel did not allow.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(crate) sandbox_missing: Vec<String>,
    /// The system calls the sandbox refused, reported once each.
    #[serde(skip)]
    denied: Vec<String>,
    /// The check groups in order, each with the end of its findings (those
    /// since the previous group) and, when it did not run, why.
    #[serde(skip)]
    groups: Vec<Group>,
}

#[derive(Debug, Clone)]
struct Group {
    name: String,
    end: usize,
    skipped: Option<String>,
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

    /// The findings since the previous group belong to group `name` (a
    /// JUnit testcase).
    pub(crate) fn close_group(&mut self, name: &str) {
        self.groups.push(Group { name: name.to_string(), end: self.findings.len(), skipped: None });
    }

    /// Group `name` did not run, for this reason (also a skip line).
    pub(crate) fn skip_group(&mut self, name: &str, why: &str) {
        self.skip(format!("{name}: {why}"));
        self.groups.push(Group { name: name.to_string(), end: self.findings.len(), skipped: Some(why.to_string()) });
    }

    /// True the first time the sandbox's refusal of `call` is seen.
    pub(crate) fn first_denial_of(&mut self, call: &str) -> bool {
        let first = !self.denied.iter().any(|c| c == call);
        if first {
            self.denied.push(call.to_string());
        }
        first
    }

    /// What a probe said about its confinement (every probe says the same).
    pub(crate) fn sandbox_applied<'a>(&mut self, in_force: &str, missing: impl Iterator<Item = &'a str>) {
        if self.sandbox.is_none() {
            self.sandbox = Some(in_force.to_string());
        }
        for m in missing {
            if !self.sandbox_missing.iter().any(|x| x == m) {
                self.sandbox_missing.push(m.to_string());
            }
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

/// `--junit`: the JUnit XML that CI test reporters read (GitLab, Jenkins,
/// GitHub actions): one testsuite per FMU, one testcase per check group
/// (archive, model description, each probe), a `failure` per error with
/// the rule as its type, warnings in the testcase's system-out, a check
/// that did not run as a skipped testcase with the reason.
pub(crate) fn junit(reports: &[Report]) -> String {
    let mut suites = String::new();
    let (mut tests, mut failures) = (0, 0);
    for r in reports {
        let cases = r.junit_cases();
        let failed = cases.iter().filter(|c| c.failed).count();
        let skipped = cases.iter().filter(|c| c.skipped).count();
        tests += cases.len();
        failures += failed;
        let _ = writeln!(
            suites,
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failed}\" errors=\"0\" skipped=\"{skipped}\">",
            xml_escape(&r.file),
            cases.len()
        );
        for c in &cases {
            suites.push_str(&c.xml);
        }
        suites.push_str("  </testsuite>\n");
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"mgfmu check\" tests=\"{tests}\" \
         failures=\"{failures}\" errors=\"0\">\n{suites}</testsuites>\n"
    )
}

struct JunitCase {
    xml: String,
    failed: bool,
    skipped: bool,
}

impl Report {
    /// The testcases of this report, the findings of a group repeated
    /// groups merged into one testcase.
    fn junit_cases(&self) -> Vec<JunitCase> {
        let class = format!("mgfmu check.{}", xml_escape(&self.file));
        // (name, findings, skipped reason) in first-seen order.
        let mut cases: Vec<(String, Vec<&Finding>, Option<String>)> = Vec::new();
        let mut start = 0;
        for g in &self.groups {
            let found = &self.findings[start..g.end.min(self.findings.len())];
            start = g.end;
            match cases.iter_mut().find(|c| c.0 == g.name) {
                Some(c) => c.1.extend(found),
                None => cases.push((g.name.clone(), found.iter().collect(), g.skipped.clone())),
            }
        }
        if start < self.findings.len() {
            cases.push(("other".into(), self.findings[start..].iter().collect(), None));
        }
        // Skips not of a group ("FMU state: canGetAndSetFMUstate is not
        // declared") are testcases of their own.
        for s in &self.skipped {
            let name = s.split_once(": ").map_or(s.as_str(), |(n, _)| n);
            if !cases.iter().any(|c| c.0 == name) {
                cases.push((name.to_string(), Vec::new(), Some(s.clone())));
            }
        }
        cases
            .into_iter()
            .map(|(name, found, skipped)| {
                let mut xml = format!("    <testcase classname=\"{class}\" name=\"{}\">\n", xml_escape(&name));
                if let Some(why) = &skipped {
                    let _ = writeln!(xml, "      <skipped message=\"{}\"/>", xml_escape(why));
                }
                let errors: Vec<&&Finding> = found.iter().filter(|f| f.severity == Severity::Error).collect();
                for f in &errors {
                    let _ = writeln!(
                        xml,
                        "      <failure type=\"{}\" message=\"[{}] {}: {}\">{}: {}</failure>",
                        xml_escape(&f.rule),
                        xml_escape(&f.rule),
                        xml_escape(&f.location),
                        xml_escape(&f.message),
                        xml_escape(&f.location),
                        xml_escape(&f.message)
                    );
                }
                let warnings: Vec<String> = found
                    .iter()
                    .filter(|f| f.severity == Severity::Warning)
                    .map(|f| format!("warning [{}] {}: {}", f.rule, f.location, f.message))
                    .collect();
                if !warnings.is_empty() {
                    let _ = writeln!(xml, "      <system-out>{}</system-out>", xml_escape(&warnings.join("\n")));
                }
                xml.push_str("    </testcase>\n");
                JunitCase { xml, failed: !errors.is_empty(), skipped: skipped.is_some() }
            })
            .collect()
    }
}

/// Text for an XML attribute or element: the five predefined entities,
/// and the characters XML 1.0 cannot carry at all replaced.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\t' | '\r' => out.push(' '),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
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

    #[test]
    fn junit_has_a_testcase_per_group_and_a_failure_per_error() {
        let mut r = Report::new("a&b.fmu");
        r.close_group("archive");
        r.error("FMI2 2.2.7", "ScalarVariable \"x\"", "alias <set>");
        r.warning("FMI2 2.2.7", "y", "meh");
        r.close_group("model description");
        r.skip_group("run", "the DefaultExperiment is invalid (FMI2 2.2.5)");
        r.skip("FMU state: canGetAndSetFMUstate is not declared");
        let x = junit(&[r]);
        assert!(x.contains(r#"<testsuite name="a&amp;b.fmu" tests="4" failures="1" errors="0" skipped="2">"#), "{x}");
        assert!(x.contains(r#"<testcase classname="mgfmu check.a&amp;b.fmu" name="archive">"#), "{x}");
        assert!(
            x.contains(
                r#"<failure type="FMI2 2.2.7" message="[FMI2 2.2.7] ScalarVariable &quot;x&quot;: alias &lt;set&gt;">"#
            ),
            "{x}"
        );
        assert!(x.contains("<system-out>warning [FMI2 2.2.7] y: meh</system-out>"), "{x}");
        assert!(x.contains(r#"name="FMU state">"#) && x.contains(r#"<skipped message="the DefaultExperiment"#), "{x}");
    }
}
