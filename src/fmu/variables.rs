//! The variable table: each model variable is declared once, and that one
//! declaration drives its value reference, `fmi2Get*`/`fmi2Set*` access rules
//! and its `<ScalarVariable>` in `modelDescription.xml`.
//!
//! Values live in one `Vec<f64>` indexed by value reference: Integers are
//! stored exactly (|i| < 2^53) and Booleans as 0/1. Models read and write
//! them through [`Values`] with the [`Vr`] handles the declaration returned.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A value reference: the index of a variable in its model's table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Vr(pub u32);

impl Vr {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

impl VarType {
    pub fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }

    pub fn from_xml(s: &str) -> Option<Self> {
        Some(match s {
            "parameter" => Causality::Parameter,
            "calculatedParameter" => Causality::CalculatedParameter,
            "input" => Causality::Input,
            "output" => Causality::Output,
            "local" => Causality::Local,
            "independent" => Causality::Independent,
            _ => return None,
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }

    pub fn from_xml(s: &str) -> Option<Self> {
        Some(match s {
            "constant" => Variability::Constant,
            "fixed" => Variability::Fixed,
            "tunable" => Variability::Tunable,
            "discrete" => Variability::Discrete,
            "continuous" => Variability::Continuous,
            _ => return None,
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }

    pub fn from_xml(s: &str) -> Option<Self> {
        Some(match s {
            "exact" => Initial::Exact,
            "approx" => Initial::Approx,
            "calculated" => Initial::Calculated,
            _ => return None,
        })
    }
}

/// FMI 2.0 section 2.2.7, the table of causality x variability: which
/// combinations are legal, and for a legal one which `initial` values are
/// allowed (the first is the default). `None` for an illegal combination;
/// an empty list means `initial` must not be given.
pub fn allowed_initials(c: Causality, v: Variability) -> Option<&'static [Initial]> {
    use Causality as C;
    use Initial::*;
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) => Some(&[Exact]),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Input, V::Discrete | V::Continuous) => Some(&[]),
        (C::Output, V::Constant) => Some(&[Exact]),
        (C::Output, V::Discrete | V::Continuous) => Some(&[Calculated, Exact, Approx]),
        (C::Local, V::Constant) => Some(&[Exact]),
        (C::Local, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Local, V::Discrete | V::Continuous) => Some(&[Calculated, Exact, Approx]),
        (C::Independent, V::Continuous) => Some(&[]),
        _ => None,
    }
}

/// Whether a variable with this causality and (effective) initial must
/// carry a start value (`Some(true)`), must not (`Some(false)`).
pub fn start_required(c: Causality, initial: Option<Initial>) -> bool {
    match c {
        Causality::Input => true,
        Causality::Independent => false,
        _ => matches!(initial, Some(Initial::Exact | Initial::Approx)),
    }
}

/// One model variable, declared once.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Variable {
    pub name: String,
    pub vr: Vr,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// The effective initial (the table's default when not stated).
    pub initial: Option<Initial>,
    /// Whether `initial` is written to the XML (false when it is the default).
    pub initial_explicit: bool,
    pub start: Option<f64>,
    pub unit: Option<String>,
    pub description: String,
    /// Lower and upper bounds, written as `min`/`max` and enforced by `fmi2Set*`.
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl Variable {
    /// May `fmi2Set*` change this variable in Instantiated mode
    /// (FMI 2.0 section 4.2.4: variables with initial exact or approx, and inputs)?
    pub fn settable_before_init(&self) -> bool {
        self.variability != Variability::Constant
            && (self.causality == Causality::Input
                || matches!(self.initial, Some(Initial::Exact | Initial::Approx)))
    }

    /// May `fmi2Set*` change it in Initialization Mode?
    pub fn settable_in_init(&self) -> bool {
        self.settable_before_init()
    }

    /// May `fmi2Set*` change it in Step Mode (inputs and tunable parameters)?
    pub fn settable_in_step(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }

    pub fn format_start(&self) -> Option<String> {
        self.start.map(|s| format_value(self.ty, s))
    }
}

/// The XML text of a value of the given type.
pub fn format_value(ty: VarType, v: f64) -> String {
    match ty {
        VarType::Real => format_real(v),
        VarType::Integer => format!("{}", v as i64),
        VarType::Boolean => if v != 0.0 { "true" } else { "false" }.to_string(),
    }
}

/// Shortest decimal text that parses back to the same f64.
pub fn format_real(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        format!("{v:?}")
    }
}

/// Builder for one declaration; finish it with [`VariableTable::add`].
#[derive(Debug, Clone)]
pub struct VarSpec {
    name: String,
    ty: VarType,
    causality: Causality,
    variability: Option<Variability>,
    initial: Option<Initial>,
    start: Option<f64>,
    unit: Option<String>,
    description: String,
    min: Option<f64>,
    max: Option<f64>,
}

impl VarSpec {
    fn new(ty: VarType, name: impl Into<String>, description: impl Into<String>) -> Self {
        VarSpec {
            name: name.into(),
            ty,
            causality: Causality::Local,
            variability: None,
            initial: None,
            start: None,
            unit: None,
            description: description.into(),
            min: None,
            max: None,
        }
    }
    pub fn real(name: impl Into<String>, description: impl Into<String>) -> Self {
        Self::new(VarType::Real, name, description)
    }
    pub fn integer(name: impl Into<String>, description: impl Into<String>) -> Self {
        Self::new(VarType::Integer, name, description)
    }
    pub fn boolean(name: impl Into<String>, description: impl Into<String>) -> Self {
        Self::new(VarType::Boolean, name, description)
    }
    /// A fixed parameter with this start value.
    pub fn parameter(mut self, start: f64) -> Self {
        self.causality = Causality::Parameter;
        self.start = Some(start);
        self
    }
    /// A parameter that may also change in Step Mode.
    pub fn tunable(mut self, start: f64) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Some(Variability::Tunable);
        self.start = Some(start);
        self
    }
    pub fn input(mut self, start: f64) -> Self {
        self.causality = Causality::Input;
        self.start = Some(start);
        self
    }
    /// An output computed by the model (initial = calculated, no start).
    pub fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self
    }
    pub fn local(mut self) -> Self {
        self.causality = Causality::Local;
        self
    }
    pub fn discrete(mut self) -> Self {
        self.variability = Some(Variability::Discrete);
        self
    }
    pub fn initial(mut self, initial: Initial, start: f64) -> Self {
        self.initial = Some(initial);
        self.start = Some(start);
        self
    }
    pub fn unit(mut self, unit: &str) -> Self {
        self.unit = Some(unit.to_string());
        self
    }
    pub fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }
    pub fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }
}

#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("variable `{0}` is declared twice")]
    Duplicate(String),
    #[error("variable `{name}`: causality {causality} with variability {variability} is not allowed (FMI 2.0 section 2.2.7)")]
    IllegalCombination { name: String, causality: &'static str, variability: &'static str },
    #[error("variable `{name}`: initial=\"{initial}\" is not allowed for causality {causality}, variability {variability}")]
    IllegalInitial { name: String, initial: &'static str, causality: &'static str, variability: &'static str },
    #[error("variable `{name}`: {problem}")]
    Start { name: String, problem: &'static str },
    #[error("variable `{0}`: the name does not follow the structured naming convention")]
    BadName(String),
}

/// The declarations of one model, in value-reference order.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct VariableTable {
    vars: Vec<Variable>,
    #[serde(skip)]
    by_name: std::collections::HashMap<String, Vr>,
}

impl VariableTable {
    pub fn new() -> Self {
        Self::default()
    }

    /// Declare a variable. Illegal declarations are a programming error of
    /// the model (the tables are built from validated configuration), so the
    /// error is returned for the caller to report as a configuration failure.
    pub fn add(&mut self, spec: VarSpec) -> Result<Vr, TableError> {
        if self.by_name.contains_key(&spec.name) {
            return Err(TableError::Duplicate(spec.name));
        }
        if !is_structured_name(&spec.name) {
            return Err(TableError::BadName(spec.name));
        }
        let variability = spec.variability.unwrap_or(match spec.causality {
            Causality::Parameter | Causality::CalculatedParameter => Variability::Fixed,
            _ if spec.ty != VarType::Real => Variability::Discrete,
            _ => Variability::Continuous,
        });
        let allowed = allowed_initials(spec.causality, variability).ok_or_else(|| {
            TableError::IllegalCombination {
                name: spec.name.clone(),
                causality: spec.causality.xml_name(),
                variability: variability.xml_name(),
            }
        })?;
        let initial = match spec.initial {
            Some(i) if !allowed.contains(&i) => {
                return Err(TableError::IllegalInitial {
                    name: spec.name,
                    initial: i.xml_name(),
                    causality: spec.causality.xml_name(),
                    variability: variability.xml_name(),
                })
            }
            Some(i) => Some(i),
            None => allowed.first().copied(),
        };
        let initial_explicit = spec.initial.is_some() && spec.initial != allowed.first().copied();
        let needs_start = start_required(spec.causality, initial);
        match (needs_start, spec.start) {
            (true, None) => {
                return Err(TableError::Start { name: spec.name, problem: "a start value is required" })
            }
            (false, Some(_)) => {
                return Err(TableError::Start { name: spec.name, problem: "a start value is not allowed" })
            }
            (_, Some(s)) if !s.is_finite() => {
                return Err(TableError::Start { name: spec.name, problem: "the start value is not finite" })
            }
            _ => {}
        }
        let vr = Vr(self.vars.len() as u32);
        self.by_name.insert(spec.name.clone(), vr);
        self.vars.push(Variable {
            name: spec.name,
            vr,
            ty: spec.ty,
            causality: spec.causality,
            variability,
            initial,
            initial_explicit,
            start: spec.start,
            unit: spec.unit,
            description: spec.description,
            min: spec.min,
            max: spec.max,
        });
        Ok(vr)
    }

    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.vars.get(vr as usize)
    }

    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|vr| &self.vars[vr.index()])
    }

    pub fn vars_slice(&self) -> &[Variable] {
        &self.vars
    }

    pub fn iter(&self) -> impl Iterator<Item = &Variable> {
        self.vars.iter()
    }

    pub fn len(&self) -> usize {
        self.vars.len()
    }

    pub fn is_empty(&self) -> bool {
        self.vars.is_empty()
    }

    /// The values every variable starts with (0 where no start is declared).
    pub fn start_values(&self) -> Values {
        Values(self.vars.iter().map(|v| v.start.unwrap_or(0.0)).collect())
    }

    /// Units used by the table, sorted, for `<UnitDefinitions>`.
    pub fn units(&self) -> Vec<&str> {
        let mut u: Vec<&str> = self.vars.iter().filter_map(|v| v.unit.as_deref()).collect();
        u.sort_unstable();
        u.dedup();
        u
    }
}

/// FMI 2.0 section 2.2.9 structured names: `a.b[1,2].c`, identifiers of
/// letters, digits and `_` not starting with a digit, array subscripts of
/// unsigned integers, and `der(...)` which our models do not use.
pub fn is_structured_name(name: &str) -> bool {
    let b = name.as_bytes();
    let mut i = 0;
    loop {
        // identifier
        let s = i;
        while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
            i += 1;
        }
        if i == s || b[s].is_ascii_digit() {
            return false;
        }
        if i < b.len() && b[i] == b'[' {
            i += 1;
            loop {
                let s = i;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                if i == s {
                    return false;
                }
                if i < b.len() && b[i] == b',' {
                    i += 1;
                    continue;
                }
                break;
            }
            if i >= b.len() || b[i] != b']' {
                return false;
            }
            i += 1;
        }
        if i == b.len() {
            return true;
        }
        if b[i] != b'.' {
            return false;
        }
        i += 1;
    }
}

/// The values of one instance, indexed by value reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Values(pub Vec<f64>);

impl Values {
    pub fn get(&self, vr: Vr) -> f64 {
        self.0[vr.index()]
    }
    pub fn set(&mut self, vr: Vr, v: f64) {
        self.0[vr.index()] = v;
    }
    pub fn bool(&self, vr: Vr) -> bool {
        self.0[vr.index()] != 0.0
    }
    pub fn set_bool(&mut self, vr: Vr, v: bool) {
        self.0[vr.index()] = if v { 1.0 } else { 0.0 };
    }
    pub fn int(&self, vr: Vr) -> i64 {
        self.0[vr.index()] as i64
    }
}

impl std::ops::Index<Vr> for Values {
    type Output = f64;
    fn index(&self, vr: Vr) -> &f64 {
        &self.0[vr.index()]
    }
}

impl std::ops::IndexMut<Vr> for Values {
    fn index_mut(&mut self, vr: Vr) -> &mut f64 {
        &mut self.0[vr.index()]
    }
}

impl fmt::Display for Vr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structured_names() {
        for ok in ["a", "dg[1].omega", "rx[1,4].omega", "lti.omega.F[1,2]", "x_1.y"] {
            assert!(is_structured_name(ok), "{ok}");
        }
        for bad in ["", "1a", "a.", "a[]", "a[1", "a[x]", "a..b", "a b", "a[1,]", ".a"] {
            assert!(!is_structured_name(bad), "{bad}");
        }
    }

    #[test]
    fn table_rules_are_enforced() {
        let mut t = VariableTable::new();
        t.add(VarSpec::real("x", "").output()).unwrap();
        assert!(matches!(t.add(VarSpec::real("x", "").output()), Err(TableError::Duplicate(_))));
        assert!(matches!(
            t.add(VarSpec::real("p", "").parameter(1.0).initial(Initial::Calculated, 1.0)),
            Err(TableError::IllegalInitial { .. })
        ));
        assert!(matches!(
            t.add(VarSpec::real("y", "").output().initial(Initial::Exact, f64::NAN)),
            Err(TableError::Start { .. })
        ));
        let mut spec = VarSpec::real("u", "").input(0.0);
        spec.start = None;
        assert!(matches!(t.add(spec), Err(TableError::Start { .. })));
        let b = t.add(VarSpec::boolean("on", "").tunable(1.0)).unwrap();
        assert_eq!(t.get(b.0).unwrap().variability, Variability::Tunable);
        assert!(t.get(b.0).unwrap().settable_in_step());
        assert!(!t.get(0).unwrap().settable_before_init());
    }

    #[test]
    fn real_formatting_round_trips() {
        for v in [0.0, 314.0, 2e-3, 0.1 + 0.2, -1.5e300, 338.8] {
            assert_eq!(format_real(v).parse::<f64>().unwrap(), v);
        }
    }
}
