//! Scenarios: timed events that set an input or a parameter of a component
//! (a load step, the start of an attack, switching the auxiliary layer),
//! plus optional experiment settings and the paper's figures to compare
//! against. TOML, read with serde:
//!
//! ```toml
//! name = "case3-load-steps"
//! description = "..."
//! [experiment]            # every field optional; flags override
//! stop = 90.0
//! step = 1e-3
//! output_interval = 0.01  # seconds between result rows (default: every step)
//! [parameters]            # start values, set before initialization
//! "controller.aux_layer" = true
//! "plant.fidelity" = 2    # `mgfmu run --set` overrides these
//! [[event]]               # timed changes
//! time = 30.0             # s; events at or before the start time are start values too
//! set = "plant.load[2].scale"
//! value = 1.5             # number or true/false
//! note = "L2 +50 %"
//! [[paper]]               # see summary.rs
//! ...
//! ```
//!
//! The paper's four case studies ship under `scenarios/` and are embedded,
//! so `--scenario case2-aux` works from any folder.

use crate::summary::PaperCheck;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentOverride {
    pub(crate) start: Option<f64>,
    pub(crate) stop: Option<f64>,
    pub(crate) step: Option<f64>,
    pub(crate) output_interval: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum EventValue {
    Bool(bool),
    Int(i64),
    Real(f64),
}

impl std::fmt::Display for EventValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EventValue::Bool(b) => write!(f, "{b}"),
            EventValue::Int(i) => write!(f, "{i}"),
            EventValue::Real(x) => write!(f, "{x:?}"),
        }
    }
}

/// `component.variable=value` (`--set`): the value is true/false, an
/// integer or a real number, as in a scenario file.
pub fn parse_set(s: &str) -> Result<(String, EventValue), String> {
    let (target, value) =
        s.split_once('=').ok_or_else(|| format!("`{s}`: expected component.variable=value, e.g. plant.fidelity=2"))?;
    let (target, value) = (target.trim(), value.trim());
    if !target.contains('.') {
        return Err(format!("`{s}`: `{target}` is not component.variable"));
    }
    let value = match value {
        "true" => EventValue::Bool(true),
        "false" => EventValue::Bool(false),
        v => match (v.parse::<i64>(), v.parse::<f64>()) {
            (Ok(i), _) => EventValue::Int(i),
            (_, Ok(x)) if x.is_finite() => EventValue::Real(x),
            _ => return Err(format!("`{s}`: the value `{v}` is not a number, true or false")),
        },
    };
    Ok((target.to_string(), value))
}

impl EventValue {
    pub fn as_f64(&self) -> f64 {
        match *self {
            EventValue::Bool(b) => f64::from(u8::from(b)),
            EventValue::Int(i) => i as f64,
            EventValue::Real(x) => x,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    pub time: f64,
    /// `component.variable`, e.g. `plant.load[2].scale`.
    pub set: String,
    pub value: EventValue,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub note: String,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub experiment: ExperimentOverride,
    /// Start values (`"component.variable" = value`), applied before
    /// initialization, as FMPy's `start_values`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub parameters: BTreeMap<String, EventValue>,
    #[serde(default, rename = "event")]
    pub events: Vec<Event>,
    #[serde(default, rename = "paper")]
    pub paper: Vec<PaperCheck>,
    /// Where the scenario was read from, for messages (not in the file).
    #[serde(skip)]
    pub origin: String,
    /// The line of each event's `set` key, aligned with `events` (0 where
    /// unknown), for messages.
    #[serde(skip)]
    pub event_lines: Vec<usize>,
    /// The line of each `[parameters]` key (absent where unknown).
    #[serde(skip)]
    pub parameter_lines: BTreeMap<String, usize>,
}

#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("cannot read scenario {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("scenario {path}: {message}")]
    Parse { path: String, message: String },
    #[error("no scenario file `{name}` and no built-in scenario of that name (built in: {known})")]
    Unknown { name: String, known: String },
}

/// The paper's case studies, as shipped under `scenarios/`.
pub const BUILT_IN: [(&str, &str); 6] = [
    ("case1-no-aux", include_str!("../../../scenarios/case1-no-aux.toml")),
    ("case2-aux", include_str!("../../../scenarios/case2-aux.toml")),
    ("case3-load-steps", include_str!("../../../scenarios/case3-load-steps.toml")),
    ("case4-detection", include_str!("../../../scenarios/case4-detection.toml")),
    // Reverse-engineered from the paper's reported figures, not its attack
    // (the files say how); the paper's cases above stay the default.
    ("case1-bias-no-aux", include_str!("../../../scenarios/case1-bias-no-aux.toml")),
    ("case2-bias-aux", include_str!("../../../scenarios/case2-bias-aux.toml")),
];

impl Scenario {
    pub fn from_toml(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let mut s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: origin.to_string(),
            message: mgfmu_system::toml_error::describe(text, &e),
        })?;
        let headers: Vec<usize> = text
            .lines()
            .enumerate()
            .filter(|(_, l)| l.trim_start().starts_with("[[event]]"))
            .map(|(i, _)| i + 1)
            .collect();
        // The line of a key inside the k-th [[event]] block (its header if absent).
        let key_line = |k: usize, key: &str| -> usize {
            let Some(&h) = headers.get(k).filter(|_| headers.len() == s.events.len()) else { return 0 };
            text.lines()
                .enumerate()
                .skip(h)
                .take_while(|(_, l)| !l.trim_start().starts_with('['))
                .find(|(_, l)| l.split_once('=').is_some_and(|(a, _)| a.trim() == key))
                .map(|(i, _)| i + 1)
                .unwrap_or(h)
        };
        let lines: Vec<usize> = (0..s.events.len()).map(|k| key_line(k, "set")).collect();
        for (k, e) in s.events.iter().enumerate() {
            if !e.time.is_finite() {
                let l = key_line(k, "time");
                let at = if l > 0 { format!("line {l}, ") } else { String::new() };
                return Err(ScenarioError::Parse {
                    path: origin.into(),
                    message: format!("{at}event {} (`{}`), field `time`: {} is not finite", k + 1, e.set, e.time),
                });
            }
        }
        // Stable: events at the same time keep their file order.
        let mut paired: Vec<(Event, usize)> = std::mem::take(&mut s.events).into_iter().zip(lines).collect();
        paired.sort_by(|a, b| a.0.time.total_cmp(&b.0.time));
        (s.events, s.event_lines) = paired.into_iter().unzip();
        s.parameter_lines = parameter_lines(text, &s.parameters);
        s.origin = origin.to_string();
        Ok(s)
    }

    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| ScenarioError::Read { path: path.display().to_string(), source })?;
        let mut s = Self::from_toml(&text, &path.display().to_string())?;
        if s.name.is_empty() {
            s.name = path.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        }
        Ok(s)
    }

    pub fn built_in(name: &str) -> Option<Scenario> {
        BUILT_IN.iter().find(|(n, _)| *n == name).map(|(n, text)| {
            // The embedded files are parsed by a unit test.
            let mut s = Self::from_toml(text, &format!("scenarios/{n}.toml")).unwrap_or_default();
            if s.name.is_empty() {
                s.name = n.to_string();
            }
            s
        })
    }

    /// A path to a TOML file if it exists, else a built-in name.
    pub fn find(name_or_path: &str) -> Result<Scenario, ScenarioError> {
        let p = Path::new(name_or_path);
        if p.is_file() {
            return Self::from_file(p);
        }
        let stem = name_or_path.strip_suffix(".toml").unwrap_or(name_or_path);
        let stem = stem.rsplit('/').next().unwrap_or(stem);
        Self::built_in(stem).ok_or_else(|| ScenarioError::Unknown {
            name: name_or_path.to_string(),
            known: BUILT_IN.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "),
        })
    }
}

/// The line of each key of the `[parameters]` table in `text`.
fn parameter_lines(text: &str, parameters: &BTreeMap<String, EventValue>) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    let mut inside = false;
    for (i, line) in text.lines().enumerate() {
        let l = line.trim_start();
        if l.starts_with('[') {
            inside = l.trim_end().starts_with("[parameters]");
            continue;
        }
        let Some((key, _)) = l.split_once('=').filter(|_| inside) else { continue };
        let key = key.trim().trim_matches(|c| c == '"' || c == '\'');
        if parameters.contains_key(key) {
            out.insert(key.to_string(), i + 1);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_scenarios_parse() {
        for (name, text) in BUILT_IN {
            let s = Scenario::from_toml(text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!s.events.is_empty() || !s.parameters.is_empty(), "{name} sets nothing");
            assert!(s.experiment.stop.is_some(), "{name} has no stop time");
            assert!(!s.paper.is_empty(), "{name} states none of the paper's figures");
        }
    }

    #[test]
    fn events_sort_and_values_parse() {
        let s = Scenario::from_toml(
            "[[event]]\ntime = 2.0\nset = \"a.x\"\nvalue = true\n[[event]]\ntime = 1.0\nset = \"a.y\"\nvalue = 3\n[[event]]\ntime = 1.0\nset = \"a.z\"\nvalue = 0.5\n",
            "t",
        )
        .unwrap();
        let sets: Vec<&str> = s.events.iter().map(|e| e.set.as_str()).collect();
        assert_eq!(sets, ["a.y", "a.z", "a.x"]);
        assert_eq!(s.events[0].value, EventValue::Int(3));
        assert_eq!(s.events[2].value.as_f64(), 1.0);
        let e = Scenario::from_toml("[[event]]\ntime = 1.0\nset = \"a.x\"\nvalu = 1\n", "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.toml") && e.contains("valu"), "{e}");
        assert!(Scenario::find("no-such-case").unwrap_err().to_string().contains("case2-aux"));
    }

    #[test]
    fn set_flags_parse() {
        assert_eq!(parse_set("plant.fidelity=2").unwrap(), ("plant.fidelity".into(), EventValue::Int(2)));
        assert_eq!(parse_set("controller.aux_layer=true").unwrap().1, EventValue::Bool(true));
        assert_eq!(parse_set("plant.load[2].scale=1.5e0").unwrap().1, EventValue::Real(1.5));
        assert!(parse_set("plant.fidelity").unwrap_err().contains("component.variable=value"));
        assert!(parse_set("fidelity=2").unwrap_err().contains("not component.variable"));
        assert!(parse_set("plant.fidelity=two").unwrap_err().contains("`two` is not a number"));
    }

    #[test]
    fn parameters_parse_with_their_lines() {
        let s = Scenario::from_toml(
            "name = \"p\"\n[parameters]\n\"controller.aux_layer\" = true\n'plant.load[2].scale' = 1.5\n\n[[event]]\ntime = 1.0\nset = \"a.x\"\nvalue = 2\n",
            "p.toml",
        )
        .unwrap();
        assert_eq!(s.parameters["controller.aux_layer"], EventValue::Bool(true));
        assert_eq!(s.parameters["plant.load[2].scale"], EventValue::Real(1.5));
        assert_eq!(s.parameter_lines["controller.aux_layer"], 3);
        assert_eq!(s.parameter_lines["plant.load[2].scale"], 4);
        assert_eq!(s.events.len(), 1);
        let e = Scenario::from_toml("[parameters]\n\"a.x\" = \"on\"\n", "bad.toml").unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("line 2"), "{e}");
    }
}
