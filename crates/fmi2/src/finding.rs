//! What a check found: the strict reader and the checker's rules report
//! in the same shape.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The standard is violated, or the FMU does not work as declared.
    Error,
    /// Legal but fragile: a robustness problem, or a rule the standard
    /// states as "should".
    Warning,
}

/// One departure from the standard: the rule (section of FMI 2.0, or the
/// schema), where it is (element and line), and what is wrong.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    pub severity: Severity,
    /// The rule, citing the standard: `FMI2 2.2.7`.
    pub rule: String,
    /// Where: an element and its line, `ScalarVariable "x" (line 12)`, an
    /// archive entry, a probe.
    #[serde(rename = "where")]
    pub location: String,
    pub message: String,
}

impl Finding {
    fn error(rule: &str, location: impl Into<String>, message: impl Into<String>) -> Finding {
        Finding { severity: Severity::Error, rule: rule.into(), location: location.into(), message: message.into() }
    }

    fn warning(rule: &str, location: impl Into<String>, message: impl Into<String>) -> Finding {
        Finding { severity: Severity::Warning, rule: rule.into(), location: location.into(), message: message.into() }
    }
}

/// Where findings go.
pub trait Findings {
    fn push(&mut self, finding: Finding);

    fn error(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>)
    where
        Self: Sized,
    {
        self.push(Finding::error(rule, location, message))
    }

    fn warning(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>)
    where
        Self: Sized,
    {
        self.push(Finding::warning(rule, location, message))
    }
}

impl Findings for Vec<Finding> {
    fn push(&mut self, finding: Finding) {
        Vec::push(self, finding)
    }
}
