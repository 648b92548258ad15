//! The variable table: each variable is declared once, and that one
//! declaration drives its value reference, its `fmi2Get*`/`fmi2Set*` rules
//! and its `<ScalarVariable>`.
//!
//! ```ignore
//! let mut table = VariableTable::new();
//! let mut d = Declare::new(&mut table);
//! let beta = d.real("beta", "coupling gain (1)").unit("1").parameter(2.0).min(0.0).add()?;
//! let dg: Vec<DgVars> = (1..=n).map(|k| d.within(format!("dg[{k}]"), |d| DgVars::declare(d, k))).collect::<Result<_, _>>()?;
//! ```
//!
//! [`group!`](crate::group) writes the struct of value references and its
//! `declare` function from one list, so that a group's variables are
//! written once each.

use crate::values::{Start, ValueType, Values, Vr};
use mgfmu_fmi2::names::NameIndex;
use mgfmu_fmi2::variables::{
    allowed_initials, is_structured_name, settable_before_init, settable_during_run, start_required,
};
use mgfmu_fmi2::{BaseType, Causality, Initial, Variability};
use std::borrow::Cow;
use std::collections::HashSet;
use std::marker::PhantomData;

/// One model variable, as declared.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    /// The FMI value reference: the variable's index in its table.
    pub vr: u32,
    /// Its index in the storage of its base type.
    pub slot: u32,
    pub ty: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    /// The effective initial (the table's default when not stated).
    pub initial: Option<Initial>,
    /// Whether `initial` is written to the XML (false when it is the default).
    pub(crate) initial_explicit: bool,
    pub start: Option<Start>,
    pub unit: Option<Cow<'static, str>>,
    /// Borrowed when the model states it as a literal (most do; 104,116
    /// copies of a dozen texts at 1024 DGs were a tenth of building the
    /// attack model).
    pub description: Cow<'static, str>,
    /// Bounds, written as `min`/`max` and enforced by `fmi2Set*`.
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// A positive scale of the value (`nominal`): for continuous states,
    /// what fmi2GetNominalsOfContinuousStates answers.
    pub nominal: Option<f64>,
    /// For the derivative of a continuous-time state (Model Exchange): the
    /// state's value reference, written as `derivative="index"`.
    pub derivative_of: Option<u32>,
    /// For a state derivative: the inputs and states it depends on (value
    /// references, ascending), for `<Derivatives>`; `None` means on all of
    /// them (what a dense row says more compactly).
    pub dependencies: Option<Vec<u32>>,
}

impl Variable {
    /// May `fmi2Set*` change this variable in Instantiated and
    /// Initialization Mode (inputs, and variables with initial exact or approx)?
    pub fn settable_before_init(&self) -> bool {
        settable_before_init(self.causality, self.variability, self.initial)
    }

    /// May it change in Step Mode or Event Mode (inputs and tunable parameters)?
    pub fn settable_during_run(&self) -> bool {
        settable_during_run(self.causality, self.variability)
    }

    /// Computed by the model (outputs, locals, calculated parameters).
    pub fn is_computed(&self) -> bool {
        !matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("variable `{0}` is declared twice")]
    Duplicate(String),
    #[error(
        "variable `{name}`: causality {causality} with variability {variability} is not allowed (FMI 2.0 section 2.2.7)"
    )]
    IllegalCombination { name: String, causality: &'static str, variability: &'static str },
    #[error(
        "variable `{name}`: initial=\"{initial}\" is not allowed for causality {causality}, variability {variability}"
    )]
    IllegalInitial { name: String, initial: &'static str, causality: &'static str, variability: &'static str },
    #[error("variable `{name}`: {problem}")]
    Start { name: String, problem: &'static str },
    #[error("variable `{0}`: the name does not follow the structured naming convention")]
    BadName(String),
    #[error("variable `{name}`: {problem}")]
    Derivative { name: String, problem: String },
}

/// The declarations of one model, in value-reference order.
#[derive(Debug, Clone, Default)]
pub struct VariableTable {
    vars: Vec<Variable>,
    by_name: NameIndex,
    /// Variables of each base type so far (Real, Integer, Boolean, String).
    counts: [u32; 4],
    /// The states that have a derivative declared: a state has one, and a
    /// scan of every variable for it made declaring the plant's 10^4 states
    /// quadratic.
    with_derivative: HashSet<u32>,
}

fn type_index(ty: BaseType) -> usize {
    match ty {
        BaseType::Real => 0,
        BaseType::Integer | BaseType::Enumeration => 1,
        BaseType::Boolean => 2,
        BaseType::String => 3,
    }
}

impl VariableTable {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.vars.get(vr as usize)
    }

    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        let vars = &self.vars;
        self.by_name.get(name, |k| &vars[k as usize].name).map(|k| &vars[k as usize])
    }

    /// The typed reference of a variable declared under this name, if it
    /// is of type `T`.
    pub fn vr<T: ValueType>(&self, name: &str) -> Option<Vr<T>> {
        let v = self.by_name(name)?;
        (type_index(v.ty) == type_index(T::BASE)).then(|| Vr::new(v.vr, v.slot))
    }

    pub fn variables(&self) -> &[Variable] {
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

    /// The values every variable starts with (0, false or "" where no start
    /// is declared).
    pub fn start_values(&self) -> Values {
        let [r, i, b, s] = self.counts.map(|c| c as usize);
        let mut values =
            Values { real: vec![0.0; r], integer: vec![0; i], boolean: vec![false; b], string: vec![String::new(); s] };
        for v in &self.vars {
            let slot = v.slot as usize;
            match &v.start {
                Some(Start::Real(x)) => values.real[slot] = *x,
                Some(Start::Integer(x)) => values.integer[slot] = *x,
                Some(Start::Boolean(x)) => values.boolean[slot] = *x,
                Some(Start::String(x)) => values.string[slot] = x.clone(),
                None => {}
            }
        }
        values
    }

    /// The continuous-time states as (state, derivative) value references,
    /// in the order of `<Derivatives>` (ascending derivative index), which
    /// is the order of the Model Exchange state vector x.
    pub fn states(&self) -> Vec<(u32, u32)> {
        self.vars.iter().filter_map(|v| v.derivative_of.map(|s| (s, v.vr))).collect()
    }

    fn check_derivative(&self, d: &Declaration) -> Result<(), TableError> {
        let Some(state) = d.derivative_of else { return Ok(()) };
        let bad = |problem: String| Err(TableError::Derivative { name: d.name.clone(), problem });
        let Some(s) = self.vars.get(state as usize) else {
            return bad(format!("its state (value reference {state}) is not declared before it"));
        };
        if d.name != format!("der({})", s.name) {
            return bad(format!("the derivative of `{}` is named `der({})`", s.name, s.name));
        }
        if s.ty != BaseType::Real || s.variability != Variability::Continuous {
            return bad(format!("its state `{}` is not a continuous Real", s.name));
        }
        if self.with_derivative.contains(&state) {
            return bad(format!("`{}` already has a derivative", s.name));
        }
        if let Some(k) = d.dependencies.iter().flatten().find(|&&k| self.vars.get(k as usize).is_none()) {
            return bad(format!("dependency {k} is not a declared value reference"));
        }
        Ok(())
    }

    fn add(&mut self, d: Declaration) -> Result<(u32, u32), TableError> {
        if self.by_name(&d.name).is_some() {
            return Err(TableError::Duplicate(d.name));
        }
        let plain = match d.derivative_of {
            Some(_) => d.name.strip_prefix("der(").and_then(|n| n.strip_suffix(')')).unwrap_or(""),
            None => d.name.as_str(),
        };
        if !is_structured_name(plain) {
            return Err(TableError::BadName(d.name));
        }
        self.check_derivative(&d)?;
        if d.nominal.is_some_and(|x| !(x.is_finite() && x > 0.0)) {
            return Err(TableError::Start { name: d.name, problem: "the nominal is not positive and finite" });
        }
        let variability = d.variability.unwrap_or(match d.causality {
            Causality::Parameter | Causality::CalculatedParameter => Variability::Fixed,
            _ if d.ty != BaseType::Real => Variability::Discrete,
            _ => Variability::Continuous,
        });
        let allowed = allowed_initials(d.causality, variability).ok_or_else(|| TableError::IllegalCombination {
            name: d.name.clone(),
            causality: d.causality.xml_name(),
            variability: variability.xml_name(),
        })?;
        let initial = match d.initial {
            Some(i) if !allowed.contains(&i) => {
                return Err(TableError::IllegalInitial {
                    name: d.name,
                    initial: i.xml_name(),
                    causality: d.causality.xml_name(),
                    variability: variability.xml_name(),
                })
            }
            Some(i) => Some(i),
            None => allowed.first().copied(),
        };
        let initial_explicit = d.initial.is_some() && d.initial != allowed.first().copied();
        match (start_required(d.causality, initial), &d.start) {
            (true, None) => return Err(TableError::Start { name: d.name, problem: "a start value is required" }),
            (false, Some(_)) => {
                return Err(TableError::Start { name: d.name, problem: "a start value is not allowed" })
            }
            (_, Some(Start::Real(s))) if !s.is_finite() => {
                return Err(TableError::Start { name: d.name, problem: "the start value is not finite" })
            }
            _ => {}
        }
        let vr = self.vars.len() as u32;
        let t = type_index(d.ty);
        let slot = self.counts[t];
        self.counts[t] += 1;
        let vars = &self.vars;
        self.by_name.insert(&d.name, vr, |k| vars.get(k as usize).map_or("", |v| v.name.as_str()));
        if let Some(state) = d.derivative_of {
            self.with_derivative.insert(state);
        }
        self.vars.push(Variable {
            name: d.name,
            vr,
            slot,
            ty: d.ty,
            causality: d.causality,
            variability,
            initial,
            initial_explicit,
            start: d.start,
            unit: d.unit,
            description: d.description,
            min: d.min,
            max: d.max,
            nominal: d.nominal,
            derivative_of: d.derivative_of,
            dependencies: d.dependencies,
        });
        Ok((vr, slot))
    }
}

/// What a [`Spec`] collects before it is added.
#[derive(Debug, Clone)]
struct Declaration {
    name: String,
    ty: BaseType,
    causality: Causality,
    variability: Option<Variability>,
    initial: Option<Initial>,
    start: Option<Start>,
    unit: Option<Cow<'static, str>>,
    description: Cow<'static, str>,
    min: Option<f64>,
    max: Option<f64>,
    nominal: Option<f64>,
    derivative_of: Option<u32>,
    dependencies: Option<Vec<u32>>,
}

/// Declares variables into a table, under a name prefix.
pub struct Declare<'t> {
    table: &'t mut VariableTable,
    prefix: String,
}

impl<'t> Declare<'t> {
    pub fn new(table: &'t mut VariableTable) -> Self {
        Declare { table, prefix: String::new() }
    }

    /// Declare under `prefix.`: `d.within("dg[1]", |d| d.real("omega", ..))`
    /// declares `dg[1].omega`.
    pub fn within<R>(&mut self, prefix: impl AsRef<str>, f: impl FnOnce(&mut Declare<'_>) -> R) -> R {
        let prefix = self.full(prefix.as_ref());
        let mut inner = Declare { table: self.table, prefix };
        f(&mut inner)
    }

    fn full(&self, name: &str) -> String {
        // Not format!: this runs for every variable (10^5 at 1024 DGs).
        let mut full = String::with_capacity(self.prefix.len() + 1 + name.len());
        if !self.prefix.is_empty() {
            full.push_str(&self.prefix);
            full.push('.');
        }
        full.push_str(name);
        full
    }

    fn spec<T: ValueType>(&mut self, name: &str, description: impl Into<Cow<'static, str>>) -> Spec<'_, T> {
        let name = self.full(name);
        Spec {
            table: self.table,
            d: Declaration {
                name,
                ty: T::BASE,
                causality: Causality::Local,
                variability: None,
                initial: None,
                start: None,
                unit: None,
                description: description.into(),
                min: None,
                max: None,
                nominal: None,
                derivative_of: None,
                dependencies: None,
            },
            _type: PhantomData,
        }
    }

    /// The time derivative `der(<state>)` of a continuous-time state (a
    /// local computed by the model), for Model Exchange. Declared at the
    /// top level whatever the prefix, since its name is the state's.
    pub fn derivative(&mut self, state: Vr<f64>, description: impl Into<Cow<'static, str>>) -> Spec<'_, f64> {
        let name = self.table.get(state.vr()).map_or_else(String::new, |s| format!("der({})", s.name));
        let mut spec = self.spec::<f64>("", description);
        spec.d.name = name;
        spec.d.derivative_of = Some(state.vr());
        spec
    }

    pub fn real(&mut self, name: &str, description: impl Into<Cow<'static, str>>) -> Spec<'_, f64> {
        self.spec(name, description)
    }

    pub fn integer(&mut self, name: &str, description: impl Into<Cow<'static, str>>) -> Spec<'_, i32> {
        self.spec(name, description)
    }

    pub fn boolean(&mut self, name: &str, description: impl Into<Cow<'static, str>>) -> Spec<'_, bool> {
        self.spec(name, description)
    }

    pub fn string(&mut self, name: &str, description: impl Into<Cow<'static, str>>) -> Spec<'_, String> {
        self.spec(name, description)
    }
}

/// One declaration being written; [`Spec::add`] checks it against FMI 2.0
/// section 2.2.7 and hands back its typed value reference.
pub struct Spec<'t, T> {
    table: &'t mut VariableTable,
    d: Declaration,
    _type: PhantomData<fn() -> T>,
}

impl<T: ValueType> Spec<'_, T> {
    /// A fixed parameter with this start value.
    pub fn parameter(mut self, start: T) -> Self {
        self.d.causality = Causality::Parameter;
        self.d.start = Some(start.start());
        self
    }

    /// A parameter that may also change in Step Mode.
    pub fn tunable(mut self, start: T) -> Self {
        self.d.causality = Causality::Parameter;
        self.d.variability = Some(Variability::Tunable);
        self.d.start = Some(start.start());
        self
    }

    pub fn input(mut self, start: T) -> Self {
        self.d.causality = Causality::Input;
        self.d.start = Some(start.start());
        self
    }

    /// An output computed by the model (initial = calculated, no start).
    pub fn output(mut self) -> Self {
        self.d.causality = Causality::Output;
        self
    }

    pub fn local(mut self) -> Self {
        self.d.causality = Causality::Local;
        self
    }

    pub fn discrete(mut self) -> Self {
        self.d.variability = Some(Variability::Discrete);
        self
    }

    pub fn initial(mut self, initial: Initial, start: T) -> Self {
        self.d.initial = Some(initial);
        self.d.start = Some(start.start());
        self
    }

    pub fn unit(mut self, unit: impl Into<Cow<'static, str>>) -> Self {
        self.d.unit = Some(unit.into());
        self
    }

    pub fn min(mut self, min: f64) -> Self {
        self.d.min = Some(min);
        self
    }

    pub fn max(mut self, max: f64) -> Self {
        self.d.max = Some(max);
        self
    }

    /// The variable's scale (a continuous state's nominal); must be
    /// positive and finite.
    pub fn nominal(mut self, nominal: f64) -> Self {
        self.d.nominal = Some(nominal);
        self
    }

    /// What a state derivative depends on (value references of inputs and
    /// states); sorted and deduplicated here. Not calling it means it
    /// depends on every input and state.
    pub fn depends_on(mut self, mut knowns: Vec<u32>) -> Self {
        knowns.sort_unstable();
        knowns.dedup();
        self.d.dependencies = Some(knowns);
        self
    }

    pub fn add(self) -> Result<Vr<T>, TableError> {
        let (vr, slot) = self.table.add(self.d)?;
        Ok(Vr::new(vr, slot))
    }
}

/// A struct of typed value references and the function that declares
/// them: every variable of a group is written once, with its Rust field,
/// its FMI name (under the prefix the caller opens with
/// [`Declare::within`]), its description, unit, causality and bounds.
///
/// ```ignore
/// mgfmu_model::group! {
///     /// What the controller reads and writes per DG.
///     pub struct DgInputs(k: usize, omega_star: f64) {
///         omega: f64 = real("omega", format!("measured frequency of DG{k} (rad/s)")).unit("rad/s").input(omega_star);
///         mP_P: f64 = real("mP_P", format!("m_P*P of DG{k} (rad/s)")).unit("rad/s").input(0.0);
///     }
/// }
/// let inputs = d.within(format!("dg[{k}]"), |d| DgInputs::declare(d, k, 314.0))?;
/// ```
#[macro_export]
macro_rules! group {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident ( $($arg:ident : $argty:ty),* $(,)? ) {
            $(
                $(#[$fmeta:meta])*
                $field:ident : $fty:ty = $method:ident ( $($margs:tt)* ) $( . $chain:ident ( $($cargs:tt)* ) )* ;
            )*
        }
    ) => {
        $(#[$meta])*
        // The crate using the macro depends on serde (its model state is serialized).
        #[derive(Debug, Clone, Copy, PartialEq, ::serde::Serialize, ::serde::Deserialize)]
        #[allow(non_snake_case)]
        $vis struct $name {
            $( $(#[$fmeta])* pub $field: $crate::Vr<$fty>, )*
        }

        impl $name {
            /// Declare the group's variables in order, under the prefix of `declare`.
            #[allow(clippy::too_many_arguments, unused_variables)]
            pub fn declare(declare: &mut $crate::Declare<'_>, $($arg: $argty),*) -> Result<Self, $crate::TableError> {
                Ok($name {
                    $( $field: declare.$method($($margs)*) $( .$chain($($cargs)*) )* .add()?, )*
                })
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    group! {
        /// A test group.
        struct Pair(k: usize) {
            x: f64 = real("x", format!("x of {k} (1)")).unit("1").input(1.0);
            on: bool = boolean("on", "switch").tunable(true);
            n: i32 = integer("n", "count").parameter(3).min(0.0);
            y: f64 = real("y", "out (1)").output();
        }
    }

    #[test]
    fn groups_declare_once_with_prefix_and_typed_slots() {
        let mut t = VariableTable::new();
        let mut d = Declare::new(&mut t);
        let top = d.real("beta", "gain (1)").parameter(2.0).add().unwrap();
        let pairs: Vec<Pair> =
            (1..=2).map(|k| d.within(format!("p[{k}]"), |d| Pair::declare(d, k))).collect::<Result<_, _>>().unwrap();
        assert_eq!(t.len(), 9);
        assert_eq!(t.get(1).unwrap().name, "p[1].x");
        assert_eq!(t.get(1).unwrap().description, "x of 1 (1)");
        assert_eq!(pairs[1].y.vr(), 8);
        assert_eq!((pairs[1].x.slot(), pairs[1].on.slot(), pairs[1].n.slot()), (3, 1, 1));
        let mut v = t.start_values();
        assert_eq!(v[top], 2.0);
        assert!(v[pairs[0].on]);
        assert_eq!(v[pairs[1].n], 3);
        v[pairs[0].y] = 5.0;
        assert_eq!(v.real, vec![2.0, 1.0, 5.0, 1.0, 0.0]);
        assert_eq!(t.vr::<f64>("p[2].y"), Some(pairs[1].y));
        assert_eq!(t.vr::<bool>("p[2].y"), None);
    }

    #[test]
    fn table_rules_are_enforced() {
        let mut t = VariableTable::new();
        let mut d = Declare::new(&mut t);
        d.real("x", "").output().add().unwrap();
        assert!(matches!(d.real("x", "").output().add(), Err(TableError::Duplicate(_))));
        assert!(matches!(
            d.real("p", "").parameter(1.0).initial(Initial::Calculated, 1.0).add(),
            Err(TableError::IllegalInitial { .. })
        ));
        assert!(matches!(
            d.real("y", "").output().initial(Initial::Exact, f64::NAN).add(),
            Err(TableError::Start { .. })
        ));
        assert!(matches!(
            d.real("u", "").local().initial(Initial::Calculated, 0.0).add(),
            Err(TableError::Start { .. })
        ));
        assert!(matches!(d.real("a b", "").output().add(), Err(TableError::BadName(_))));
        let b = d.boolean("on", "").tunable(true).add().unwrap();
        assert_eq!(t.get(b.vr()).unwrap().variability, Variability::Tunable);
        assert!(t.get(b.vr()).unwrap().settable_during_run());
        assert!(!t.get(0).unwrap().settable_before_init());
    }
}
