//! One FMU instance in safe Rust: the FMI 2.0 state machines of
//! co-simulation and Model Exchange (their table is
//! [`mgfmu_fmi2::Call::allowed_states`]), value access rules, stepping,
//! continuous states and events, and FMU states. `ffi.rs` only translates C
//! arguments into calls on this type; an in-process master drives it
//! directly, under the same rules.
//!
//! Model Exchange: the model is evaluated lazily. fmi2SetTime,
//! fmi2SetContinuousStates and fmi2Set* mark the last evaluation stale; the
//! next getter (values, derivatives, event indicators) or
//! fmi2NewDiscreteStates evaluates the model once at (t, x, inputs).

use crate::logger::{Category, Logger};
use mgfmu_fmi2::{BaseType, Call, Causality, Interface, State, Status, Variability};
use mgfmu_model::{EventUpdate, Level, Log, Model, ModelError, SimModel, ValueType, Values, Variable, VariableTable};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::Arc;

use State::*;

/// A saved FMU state (fmi2GetFMUstate): a clone of the model and its values.
#[derive(Clone)]
struct SavedState {
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    values: Values,
    model: Box<dyn Model>,
    me: MeCache,
}

/// Model Exchange: the derivatives and event indicators of the last
/// evaluation, and whether they still hold for (t, x, inputs).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct MeCache {
    dx: Vec<f64>,
    z: Vec<f64>,
    fresh: bool,
}

impl MeCache {
    fn new(states: usize, indicators: usize) -> MeCache {
        MeCache { dx: vec![0.0; states], z: vec![0.0; indicators], fresh: false }
    }
}

/// A saved state as bytes (fmi2SerializeFMUstate).
#[derive(Serialize, Deserialize)]
struct SerializedState {
    format: String,
    guid: String,
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    values: Values,
    model: Vec<u8>,
    me: MeCache,
}

const STATE_FORMAT: &str = "mgfmu-fmustate-3";

pub struct Instance {
    pub name: String,
    guid: String,
    pub state: State,
    interface: Interface,
    table: Arc<VariableTable>,
    values: Values,
    model: Box<dyn Model>,
    /// The model as built, for fmi2Reset.
    pristine: Box<dyn Model>,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// Calculated values are stale in Initialization Mode after a set.
    init_dirty: bool,
    pub(crate) logger: Logger,
    states: HashMap<usize, SavedState>,
    next_state_id: usize,
    /// The C strings last handed out by fmi2GetString: valid until the next
    /// call (FMI 2.0 section 2.1.7).
    pub(crate) c_strings: Vec<std::ffi::CString>,
    /// Real values the model computes (outputs, locals, calculated
    /// parameters), as (value reference, slot): checked finite after every
    /// initialization and step, so an importer is never handed a NaN or an
    /// infinity with fmi2OK (finite but huge inputs can overflow a model's
    /// arithmetic).
    computed: Vec<(u32, usize)>,
    /// The slots of `computed` as sorted runs of consecutive slots: the
    /// check after every step reads them as slices (a branch-free scan that
    /// vectorizes), `computed` only names the culprit.
    computed_runs: Vec<std::ops::Range<usize>>,
    /// The model's on-demand values ([`SimModel::on_demand`]): which value
    /// references they are (empty when the model has none), and as
    /// (value reference, slot) and slot runs, like `computed`, for their
    /// own finiteness check when they are completed.
    on_demand: Vec<bool>,
    on_demand_computed: Vec<(u32, usize)>,
    on_demand_runs: Vec<std::ops::Range<usize>>,
    /// The last fmi2DoStep left the on-demand values to be completed.
    outputs_stale: bool,
    /// Model Exchange: the cache of the last evaluation; the state
    /// derivatives' value references (for messages) and the states'
    /// nominals, in state-vector order.
    me: MeCache,
    derivative_vrs: Vec<u32>,
    nominals: Vec<f64>,
}

/// Adapts the instance logger to the model-side `Log` trait.
struct ModelLog<'a>(&'a mut Logger);

impl Log for ModelLog<'_> {
    fn log(&mut self, level: Level, message: &str) {
        match level {
            Level::Info => self.0.log(Status::Ok, Category::Events, message),
            Level::Warning => self.0.log(Status::Warning, Category::Warning, message),
        }
    }
}

/// Accept a communication point that differs from ours by rounding: masters
/// compute t = t0 + k*h or a running sum; fmpy passes 0.10000000000000003.
fn same_time(a: f64, b: f64, h: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0) + 1e-6 * h.abs()
}

/// A value the C side passes: how it is stored, how it is checked.
pub trait CValue: Copy {
    type Stored: ValueType;
    const CALL_GET: Call;
    const CALL_SET: Call;
    fn to_stored(self) -> Self::Stored;
    fn from_stored(v: &Self::Stored) -> Self;
    /// The value as a number, for the finiteness and bound checks.
    fn as_f64(self) -> f64;
}

impl CValue for f64 {
    type Stored = f64;
    const CALL_GET: Call = Call::GetReal;
    const CALL_SET: Call = Call::SetReal;
    fn to_stored(self) -> f64 {
        self
    }
    fn from_stored(v: &f64) -> f64 {
        *v
    }
    fn as_f64(self) -> f64 {
        self
    }
}

impl CValue for i32 {
    type Stored = i32;
    const CALL_GET: Call = Call::GetInteger;
    const CALL_SET: Call = Call::SetInteger;
    fn to_stored(self) -> i32 {
        self
    }
    fn from_stored(v: &i32) -> i32 {
        *v
    }
    fn as_f64(self) -> f64 {
        f64::from(self)
    }
}

/// fmi2Boolean: any non-zero integer is true.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
pub struct CBool(pub i32);

impl CBool {
    /// fmi2Boolean values as the C interface passes them (int), viewed in place.
    pub fn slice(values: &[i32]) -> &[CBool] {
        // SAFETY: CBool is repr(transparent) over i32: same size, alignment
        // and validity; the lifetime and length carry over.
        unsafe { std::slice::from_raw_parts(values.as_ptr().cast::<CBool>(), values.len()) }
    }

    /// As [`CBool::slice`], for output arrays.
    pub fn slice_mut(values: &mut [i32]) -> &mut [CBool] {
        // SAFETY: as in `slice`; the borrow is exclusive for its lifetime.
        unsafe { std::slice::from_raw_parts_mut(values.as_mut_ptr().cast::<CBool>(), values.len()) }
    }
}

impl CValue for CBool {
    type Stored = bool;
    const CALL_GET: Call = Call::GetBoolean;
    const CALL_SET: Call = Call::SetBoolean;
    fn to_stored(self) -> bool {
        self.0 != 0
    }
    fn from_stored(v: &bool) -> CBool {
        CBool(i32::from(*v))
    }
    fn as_f64(self) -> f64 {
        if self.0 != 0 {
            1.0
        } else {
            0.0
        }
    }
}

/// Whether `v` may be set to `x` in `state`: Ok(is a parameter), or why not.
fn settable(v: &Variable, state: State, x: Option<f64>) -> Result<bool, String> {
    let allowed = match state {
        Instantiated | InitializationMode => v.settable_before_init(),
        // Section 3.2.3: between events only continuous inputs change;
        // tunable parameters wait for Event Mode.
        ContinuousTimeMode => v.causality == Causality::Input && v.variability == Variability::Continuous,
        _ => v.settable_during_run(),
    };
    if !allowed {
        return Err(format!(
            "`{}` (causality {}, variability {}) cannot be set in state {state:?}",
            v.name,
            v.causality.xml_name(),
            v.variability.xml_name(),
        ));
    }
    if let Some(x) = x {
        if !x.is_finite() {
            return Err(format!("`{}` = {x} is not a finite number; the value is rejected", v.name));
        }
        if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
            return Err(format!("`{}` = {x} is outside [{:?}, {:?}]", v.name, v.min, v.max));
        }
    }
    Ok(v.causality == Causality::Parameter)
}

fn type_matches(ty: BaseType, want: BaseType) -> bool {
    ty == want || (want == BaseType::Integer && ty == BaseType::Enumeration)
}

/// The slots as sorted runs of consecutive values.
fn runs(slots: impl Iterator<Item = usize>) -> Vec<std::ops::Range<usize>> {
    let mut sorted: Vec<usize> = slots.collect();
    sorted.sort_unstable();
    sorted.dedup();
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for s in sorted {
        match runs.last_mut() {
            Some(r) if r.end == s => r.end = s + 1,
            _ => runs.push(s..s + 1),
        }
    }
    runs
}

impl Instance {
    pub(crate) fn new(
        name: String,
        guid: String,
        interface: Interface,
        model: Box<dyn Model>,
        table: VariableTable,
        event_indicators: usize,
        logger: Logger,
    ) -> Instance {
        let values = table.start_values();
        let states = table.states();
        let nominals =
            states.iter().map(|&(s, _)| table.get(s).and_then(|v| v.nominal).unwrap_or(1.0)).collect::<Vec<_>>();
        let derivative_vrs = states.iter().map(|&(_, d)| d).collect();
        let mut on_demand = vec![false; table.len()];
        for vr in model.on_demand() {
            if let Some(v) = table.get(vr).filter(|v| v.is_computed() && v.ty == BaseType::Real) {
                on_demand[v.vr as usize] = true;
            }
        }
        let (on_demand_computed, computed): (Vec<_>, Vec<_>) = table
            .iter()
            .filter(|v| v.is_computed() && v.ty == BaseType::Real)
            .map(|v| (v.vr, v.slot as usize))
            .partition(|&(vr, _)| on_demand[vr as usize]);
        if on_demand_computed.is_empty() {
            on_demand = Vec::new();
        }
        let computed_runs = runs(computed.iter().map(|&(_, slot)| slot));
        let on_demand_runs = runs(on_demand_computed.iter().map(|&(_, slot)| slot));
        Instance {
            name,
            guid,
            state: Instantiated,
            interface,
            pristine: model.clone_box(),
            model,
            values,
            table: Arc::new(table),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            init_dirty: true,
            logger,
            states: HashMap::new(),
            next_state_id: 1,
            c_strings: Vec::new(),
            computed,
            computed_runs,
            on_demand,
            on_demand_computed,
            on_demand_runs,
            outputs_stale: false,
            me: MeCache::new(nominals.len(), event_indicators),
            derivative_vrs,
            nominals,
        }
    }

    /// An instance of model `M` built from its configuration, in this
    /// process: what fmi2Instantiate does after reading the resources, for
    /// masters and tests that run models without loading a binary. Its
    /// GUID is the model's.
    pub fn in_process<M: SimModel>(name: &str, config: &M::Config, logger: Logger) -> Result<Instance, ModelError> {
        Self::in_process_as::<M>(name, config, Interface::CoSimulation, logger)
    }

    /// As [`Instance::in_process`], for either interface; Model Exchange
    /// only for a model that offers it.
    pub fn in_process_as<M: SimModel>(
        name: &str,
        config: &M::Config,
        interface: Interface,
        logger: Logger,
    ) -> Result<Instance, ModelError> {
        let built = M::build(config)?;
        let guid = mgfmu_model::guid(&built.info, &built.table);
        let indicators = match (interface, built.info.model_exchange) {
            (Interface::ModelExchange, None) => {
                return Err(ModelError::new(format!("the {} model implements Co-Simulation only", M::KIND)))
            }
            (_, me) => me.map_or(0, |m| m.event_indicators),
        };
        let model = Box::new(built.model);
        Ok(Instance::new(name.to_string(), guid, interface, model, built.table, indicators, logger))
    }

    /// The first computed value that is not finite, as `name = value`; the
    /// on-demand values too unless they are stale.
    fn non_finite_computed(&self) -> Option<String> {
        self.non_finite_in(&self.computed_runs, &self.computed).or_else(|| {
            if self.outputs_stale {
                None
            } else {
                self.non_finite_in(&self.on_demand_runs, &self.on_demand_computed)
            }
        })
    }

    fn non_finite_in(&self, runs: &[std::ops::Range<usize>], computed: &[(u32, usize)]) -> Option<String> {
        let real = &self.values.real;
        if runs.iter().all(|r| real[r.clone()].iter().fold(true, |ok, v| ok & v.is_finite())) {
            return None;
        }
        let &(vr, slot) = computed.iter().find(|&&(_, slot)| !real[slot].is_finite())?;
        let name = self.table.get(vr).map_or("?", |v| v.name.as_str());
        Some(format!("`{name}` = {} is not finite", real[slot]))
    }

    /// Compute the on-demand values the last step left stale (a no-op when
    /// none are): before one is read or the state is saved.
    fn complete_outputs(&mut self, function: Call) -> Result<(), Status> {
        if !self.outputs_stale || self.state == Error {
            return Ok(());
        }
        self.outputs_stale = false;
        let failure = match self.model.complete_outputs(&mut self.values) {
            Ok(()) => self.non_finite_in(&self.on_demand_runs, &self.on_demand_computed),
            Err(ModelError(msg)) => Some(msg),
        };
        match failure {
            None => Ok(()),
            Some(what) => {
                // The outputs of the step are spoilt, and so is its state.
                self.state = Error;
                let msg = format!("the outputs of the step to t = {:?} s failed: {what}", self.time);
                Err(self.error(function, msg))
            }
        }
    }

    pub(crate) fn time(&self) -> f64 {
        self.time
    }

    pub fn table(&self) -> &VariableTable {
        &self.table
    }

    /// Every value, the on-demand ones completed (for tests and in-process
    /// diagnostics; an importer reads through [`Instance::get`]).
    pub fn values(&mut self) -> Result<&Values, Status> {
        self.complete_outputs(Call::GetReal)?;
        Ok(&self.values)
    }

    /// Log an error and answer fmi2Error.
    pub(crate) fn error(&mut self, function: Call, message: impl AsRef<str>) -> Status {
        self.logger.log(Status::Error, Category::Error, &format!("{function}: {}", message.as_ref()));
        Status::Error
    }

    /// The states this instance can be in (those of its interface's machine).
    fn machine(&self) -> &'static [State] {
        match self.interface {
            Interface::ModelExchange => &State::MODEL_EXCHANGE,
            _ => &State::CO_SIMULATION,
        }
    }

    /// The state-machine gate every function passes first.
    pub(crate) fn check_state(&mut self, function: Call) -> Result<(), Status> {
        if function.interface() == Interface::ModelExchange && self.interface == Interface::CoSimulation {
            let why = if self.derivative_vrs.is_empty() && self.me.z.is_empty() {
                "is a Model Exchange function; this FMU implements Co-Simulation only"
            } else {
                "is a Model Exchange function; this instance was instantiated for Co-Simulation"
            };
            return Err(self.error(function, why));
        }
        if function.interface() == Interface::CoSimulation && self.interface == Interface::ModelExchange {
            return Err(
                self.error(function, "is a Co-Simulation function; this instance was instantiated for Model Exchange")
            );
        }
        if function.allowed_in(self.state) {
            return Ok(());
        }
        let machine = self.machine();
        let list: Vec<String> =
            function.allowed_states().iter().filter(|s| machine.contains(s)).map(|s| format!("{s:?}")).collect();
        let why = if list.is_empty() {
            "is not supported by this FMU (no asynchronous co-simulation)".to_string()
        } else {
            format!("is not allowed in state {:?} (allowed in: {})", self.state, list.join(", "))
        };
        Err(self.error(function, why))
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        const F: Call = Call::SetupExperiment;
        if let Err(s) = self.check_state(F) {
            return s;
        }
        if !start.is_finite() {
            return self.error(F, format!("startTime = {start} is not finite"));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.error(F, format!("stopTime = {stop} is not a finite time >= startTime = {start}"));
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.error(F, format!("tolerance = {tol} is not positive"));
            }
        }
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check_state(Call::EnterInitializationMode) {
            return s;
        }
        self.state = InitializationMode;
        self.init_dirty = true;
        Status::Ok
    }

    fn run_initialize(&mut self, function: Call) -> Status {
        let mut log = ModelLog(&mut self.logger);
        // Initialization computes every value, the on-demand ones too.
        self.outputs_stale = false;
        match self.model.initialize(&mut self.values, self.start_time, &mut log) {
            Ok(()) => match self.non_finite_computed() {
                None => {
                    self.init_dirty = false;
                    self.me.fresh = false;
                    Status::Ok
                }
                Some(what) => self.error(function, format!("initialization failed: {what}")),
            },
            // The instance keeps its state: the importer can fix the
            // parameter and try again, or reset.
            Err(ModelError(msg)) => self.error(function, format!("initialization failed: {msg}")),
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: Call = Call::ExitInitializationMode;
        if let Err(s) = self.check_state(F) {
            return s;
        }
        let s = self.run_initialize(F);
        if s == Status::Ok {
            self.time = self.start_time;
            // Model Exchange starts with the event iteration at startTime.
            self.state = if self.is_model_exchange() { EventMode } else { StepComplete };
        }
        s
    }

    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check_state(Call::Terminate) {
            return s;
        }
        self.state = Terminated;
        Status::Ok
    }

    pub(crate) fn reset(&mut self) -> Status {
        if let Err(s) = self.check_state(Call::Reset) {
            return s;
        }
        self.model = self.pristine.clone_box();
        self.values = self.table.start_values();
        self.me = MeCache::new(self.me.dx.len(), self.me.z.len());
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.init_dirty = true;
        self.outputs_stale = false;
        self.state = Instantiated;
        Status::Ok
    }

    /// Validate value references for a get or set of type `ty`.
    fn check_vrs(&mut self, function: Call, vrs: &[u32], ty: BaseType) -> Result<(), Status> {
        for &vr in vrs {
            match self.table.get(vr) {
                None => {
                    let msg = format!("unknown value reference {vr} (this FMU has 0..{})", self.table.len());
                    return Err(self.error(function, msg));
                }
                Some(v) if !type_matches(v.ty, ty) => {
                    let msg = format!("value reference {vr} (`{}`) is a {} variable", v.name, v.ty.name());
                    return Err(self.error(function, msg));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Calculated values are defined from the values set so far.
    fn refresh_in_initialization(&mut self, function: Call) -> Result<(), Status> {
        if self.state == InitializationMode && self.init_dirty {
            let s = self.run_initialize(function);
            if s != Status::Ok {
                return Err(s);
            }
        }
        Ok(())
    }

    /// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean: straight into the
    /// caller's array.
    pub fn get<T: CValue>(&mut self, vrs: &[u32], out: &mut [T]) -> Status {
        let function = T::CALL_GET;
        if let Err(s) = self.check_state(function) {
            return s;
        }
        if vrs.len() != out.len() {
            return self.error(function, "value and reference arrays differ in length");
        }
        if let Err(s) = self.check_vrs(function, vrs, T::Stored::BASE) {
            return s;
        }
        if let Err(s) = self.refresh_in_initialization(function).and_then(|()| self.evaluate(function)) {
            return s;
        }
        if self.outputs_stale && T::Stored::BASE == BaseType::Real && vrs.iter().any(|&vr| self.on_demand[vr as usize])
        {
            if let Err(s) = self.complete_outputs(function) {
                return s;
            }
        }
        let stored = T::Stored::storage(&self.values);
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let slot = self.table.variables()[vr as usize].slot as usize;
            *o = T::from_stored(&stored[slot]);
        }
        Status::Ok
    }

    /// fmi2GetString: the values, for the C side to hand out.
    pub(crate) fn get_strings(&mut self, vrs: &[u32]) -> Result<Vec<String>, Status> {
        const F: Call = Call::GetString;
        self.check_state(F)?;
        self.check_vrs(F, vrs, BaseType::String)?;
        self.refresh_in_initialization(F)?;
        self.evaluate(F)?;
        Ok(vrs
            .iter()
            .map(|&vr| self.values.string[self.table.variables()[vr as usize].slot as usize].clone())
            .collect())
    }

    /// The settability check of one value in the current state.
    fn check_settable(&mut self, function: Call, vr: u32, x: Option<f64>) -> Result<bool, Status> {
        // Called for every value of every fmi2Set*: no reference counting,
        // no allocation unless the value is refused.
        match settable(&self.table.variables()[vr as usize], self.state, x) {
            Ok(parameter) => Ok(parameter),
            Err(msg) => Err(self.error(function, msg)),
        }
    }

    /// After values were written: drop the model's parameter cache, mark
    /// initialization values stale.
    fn after_set(&mut self, parameter: bool) {
        if parameter {
            self.model.parameters_changed();
        }
        if self.state == InitializationMode {
            self.init_dirty = true;
        }
        self.me.fresh = false;
    }

    /// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean: all values are checked
    /// before any is applied, so a rejected call leaves the instance as it was.
    pub fn set<T: CValue>(&mut self, vrs: &[u32], vals: &[T]) -> Status {
        let function = T::CALL_SET;
        if let Err(s) = self.check_state(function) {
            return s;
        }
        if vrs.len() != vals.len() {
            return self.error(function, "value and reference arrays differ in length");
        }
        if let Err(s) = self.check_vrs(function, vrs, T::Stored::BASE) {
            return s;
        }
        let mut parameter = false;
        for (&vr, &x) in vrs.iter().zip(vals) {
            match self.check_settable(function, vr, Some(x.as_f64())) {
                Ok(p) => parameter |= p,
                Err(s) => return s,
            }
        }
        let stored = T::Stored::storage_mut(&mut self.values);
        for (&vr, &x) in vrs.iter().zip(vals) {
            stored[self.table.variables()[vr as usize].slot as usize] = x.to_stored();
        }
        self.after_set(parameter);
        Status::Ok
    }

    /// fmi2SetString.
    pub(crate) fn set_strings(&mut self, vrs: &[u32], vals: &[String]) -> Status {
        const F: Call = Call::SetString;
        if let Err(s) = self.check_state(F) {
            return s;
        }
        if let Err(s) = self.check_vrs(F, vrs, BaseType::String) {
            return s;
        }
        let mut parameter = false;
        for &vr in vrs {
            match self.check_settable(F, vr, None) {
                Ok(p) => parameter |= p,
                Err(s) => return s,
            }
        }
        for (&vr, x) in vrs.iter().zip(vals) {
            let slot = self.table.variables()[vr as usize].slot as usize;
            self.values.string[slot] = x.clone();
        }
        self.after_set(parameter);
        Status::Ok
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        const F: Call = Call::DoStep;
        if let Err(s) = self.check_state(F) {
            return s;
        }
        if !(h.is_finite() && h > 0.0) {
            return self.error(F, format!("communicationStepSize = {h} must be positive and finite"));
        }
        if !t.is_finite() || !same_time(t, self.time, h) {
            let msg = format!("currentCommunicationPoint = {t:?} does not match the FMU's time {:?}", self.time);
            return self.error(F, msg);
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop && !same_time(t + h, stop, h) {
                return self.error(F, format!("the step to {} goes past stopTime = {stop}", t + h));
            }
        }
        // From here the on-demand values are the step's to complete.
        self.outputs_stale = !self.on_demand_runs.is_empty();
        let mut log = ModelLog(&mut self.logger);
        match self.model.do_step(&mut self.values, t, h, &mut log) {
            Ok(()) => match self.non_finite_computed() {
                None => {
                    self.time = t + h;
                    Status::Ok
                }
                Some(what) => {
                    // The model's state is as spoilt as its outputs.
                    self.state = Error;
                    let msg = format!(
                        "the step from t = {t:?} s with h = {h:?} s failed: {what} (the model's arithmetic overflowed)"
                    );
                    self.error(F, msg)
                }
            },
            Err(ModelError(msg)) => {
                self.state = Error;
                self.error(F, format!("the step from t = {t} s with h = {h} s failed: {msg}"))
            }
        }
    }

    fn saved(&self) -> SavedState {
        SavedState {
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            values: self.values.clone(),
            model: self.model.clone_box(),
            me: self.me.clone(),
        }
    }

    fn store_state(&mut self, saved: SavedState) -> usize {
        let id = self.next_state_id;
        self.next_state_id += 1;
        self.states.insert(id, saved);
        id
    }

    /// fmi2GetFMUstate with a new state: its handle.
    pub fn new_state_handle(&mut self) -> Result<usize, Status> {
        self.check_state(Call::GetFMUstate)?;
        self.complete_outputs(Call::GetFMUstate)?;
        let saved = self.saved();
        Ok(self.store_state(saved))
    }

    /// Overwrite a state previously handed out (fmi2GetFMUstate with a
    /// non-NULL *FMUstate reuses it, as the standard allows).
    pub(crate) fn update_state(&mut self, id: usize) -> Status {
        if let Err(s) = self.check_state(Call::GetFMUstate).and_then(|()| self.complete_outputs(Call::GetFMUstate)) {
            return s;
        }
        let saved = self.saved();
        self.states.insert(id, saved);
        Status::Ok
    }

    pub(crate) fn has_state(&self, id: usize) -> bool {
        self.states.contains_key(&id)
    }

    pub fn set_state(&mut self, id: usize) -> Status {
        const F: Call = Call::SetFMUstate;
        if let Err(s) = self.check_state(F) {
            return s;
        }
        let Some(saved) = self.states.get(&id) else {
            return self.error(F, "unknown FMUstate (not created by this instance, or already freed)");
        };
        let saved = saved.clone();
        self.model = saved.model;
        self.values = saved.values;
        self.time = saved.time;
        self.start_time = saved.start_time;
        self.stop_time = saved.stop_time;
        self.state = saved.state;
        self.init_dirty = saved.state == InitializationMode;
        // A state is saved with its on-demand values completed.
        self.outputs_stale = false;
        self.me = saved.me;
        Status::Ok
    }

    pub fn free_state(&mut self, id: usize) -> Status {
        const F: Call = Call::FreeFMUstate;
        if let Err(s) = self.check_state(F) {
            return s;
        }
        if self.states.remove(&id).is_none() {
            return self.error(F, "unknown FMUstate (not created by this instance, or already freed)");
        }
        Status::Ok
    }

    pub fn serialize_state(&mut self, id: usize) -> Result<Vec<u8>, Status> {
        const F: Call = Call::SerializeFMUstate;
        self.check_state(F)?;
        let Some(saved) = self.states.get(&id) else {
            return Err(self.error(F, "unknown FMUstate"));
        };
        let model = match saved.model.to_bytes() {
            Ok(b) => b,
            Err(ModelError(msg)) => return Err(self.error(F, msg)),
        };
        let s = SerializedState {
            format: STATE_FORMAT.into(),
            guid: self.guid.clone(),
            state: saved.state,
            time: saved.time,
            start_time: saved.start_time,
            stop_time: saved.stop_time,
            values: saved.values.clone(),
            model,
            me: saved.me.clone(),
        };
        postcard::to_allocvec(&s).map_err(|e| self.error(F, format!("cannot serialize: {e}")))
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<usize, Status> {
        const F: Call = Call::DeSerializeFMUstate;
        self.check_state(F)?;
        let s: SerializedState = postcard::from_bytes(bytes)
            .map_err(|e| self.error(F, format!("the bytes are not a serialized mgfmu FMU state: {e}")))?;
        if s.format != STATE_FORMAT {
            return Err(self.error(F, format!("unknown state format `{}`", s.format)));
        }
        if s.guid != self.guid {
            return Err(self.error(F, "the state belongs to another FMU (GUID differs)"));
        }
        let fresh = self.table.start_values();
        let same_shape = s.values.real.len() == fresh.real.len()
            && s.values.integer.len() == fresh.integer.len()
            && s.values.boolean.len() == fresh.boolean.len()
            && s.values.string.len() == fresh.string.len();
        let same_shape = same_shape && s.me.dx.len() == self.me.dx.len() && s.me.z.len() == self.me.z.len();
        if !same_shape {
            return Err(self.error(F, "the state has the wrong number of values"));
        }
        let model = match self.pristine.restore(&s.model) {
            Ok(m) => m,
            Err(ModelError(msg)) => return Err(self.error(F, msg)),
        };
        let saved = SavedState {
            state: s.state,
            time: s.time,
            start_time: s.start_time,
            stop_time: s.stop_time,
            values: s.values,
            model,
            me: s.me,
        };
        Ok(self.store_state(saved))
    }

    // -----------------------------------------------------------------------
    // Model Exchange

    pub fn is_model_exchange(&self) -> bool {
        self.interface == Interface::ModelExchange
    }

    /// The number of continuous states and of event indicators.
    pub fn model_exchange_sizes(&self) -> (usize, usize) {
        (self.me.dx.len(), self.me.z.len())
    }

    /// The first non-finite derivative or event indicator, as `name = value`.
    fn non_finite_me(&self) -> Option<String> {
        if let Some(k) = self.me.dx.iter().position(|x| !x.is_finite()) {
            let name = self.table.get(self.derivative_vrs[k]).map_or("?", |v| v.name.as_str());
            return Some(format!("`{name}` = {} is not finite", self.me.dx[k]));
        }
        let k = self.me.z.iter().position(|x| !x.is_finite())?;
        Some(format!("event indicator {} = {} is not finite", k + 1, self.me.z[k]))
    }

    /// Model Exchange: evaluate the model at (t, x, inputs) unless the last
    /// evaluation still holds. In Event and Continuous-Time Mode a failure
    /// is the Error state (the model's values are spoilt); in
    /// Initialization Mode the importer may fix a parameter and retry. In
    /// Error the last values stand.
    fn evaluate(&mut self, function: Call) -> Result<(), Status> {
        let live = matches!(self.state, InitializationMode | EventMode | ContinuousTimeMode | Terminated);
        if !self.is_model_exchange() || self.me.fresh || !live {
            return Ok(());
        }
        let t = if self.state == InitializationMode { self.start_time } else { self.time };
        let result = match self.model.model_exchange() {
            Some(me) => me.evaluate(&mut self.values, t, &mut self.me.dx, &mut self.me.z),
            None => Err(ModelError::new("the model has no Model Exchange interface")),
        };
        let failure = match result {
            Ok(()) => self.non_finite_computed().or_else(|| self.non_finite_me()),
            Err(ModelError(msg)) => Some(msg),
        };
        match failure {
            None => {
                self.me.fresh = true;
                Ok(())
            }
            Some(what) => {
                if matches!(self.state, EventMode | ContinuousTimeMode) {
                    self.state = Error;
                }
                Err(self.error(function, format!("the model evaluation at t = {t:?} s failed: {what}")))
            }
        }
    }

    fn check_length(&mut self, function: Call, what: &str, given: usize, expected: usize) -> Result<(), Status> {
        if given == expected {
            Ok(())
        } else {
            Err(self.error(function, format!("{what} has {given} elements; this FMU has {expected}")))
        }
    }

    fn enter(&mut self, function: Call, state: State) -> Status {
        if let Err(s) = self.check_state(function) {
            return s;
        }
        self.state = state;
        Status::Ok
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Status {
        self.enter(Call::EnterEventMode, EventMode)
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.enter(Call::EnterContinuousTimeMode, ContinuousTimeMode)
    }

    /// fmi2NewDiscreteStates: one pass of the model's discrete update at
    /// the current time, after evaluating it there.
    pub fn new_discrete_states(&mut self) -> Result<EventUpdate, Status> {
        const F: Call = Call::NewDiscreteStates;
        self.check_state(F)?;
        self.evaluate(F)?;
        let t = self.time;
        let mut log = ModelLog(&mut self.logger);
        let result = match self.model.model_exchange() {
            Some(me) => me.update_discrete(&mut self.values, t, &mut log),
            None => Err(ModelError::new("the model has no Model Exchange interface")),
        };
        // Discrete changes (an alarm, an isolated edge) change what the
        // model computes.
        self.me.fresh = false;
        match result {
            Ok(update) => match update.next_time_event {
                Some(te) if !(te.is_finite() && te > t) => {
                    self.state = Error;
                    Err(self.error(F, format!("the model scheduled a time event at {te:?}, not after t = {t:?}")))
                }
                _ => Ok(update),
            },
            Err(ModelError(msg)) => {
                self.state = Error;
                Err(self.error(F, format!("the event update at t = {t:?} s failed: {msg}")))
            }
        }
    }

    /// fmi2CompletedIntegratorStep: (enterEventMode, terminateSimulation).
    /// These models have nothing to do at an accepted step (their discrete
    /// behaviour is all state and time events), so neither is asked for.
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool), Status> {
        self.check_state(Call::CompletedIntegratorStep)?;
        Ok((false, false))
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> Status {
        const F: Call = Call::SetTime;
        if let Err(s) = self.check_state(F) {
            return s;
        }
        if !t.is_finite() {
            return self.error(F, format!("time = {t} is not finite"));
        }
        self.time = t;
        self.me.fresh = false;
        Status::Ok
    }

    /// fmi2SetContinuousStates: all are checked before any is taken.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        const F: Call = Call::SetContinuousStates;
        if let Err(s) = self.check_state(F).and_then(|()| self.check_length(F, "x", x.len(), self.me.dx.len())) {
            return s;
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let (state, _) = self.table.states()[k];
            let name = self.table.get(state).map_or("?", |v| v.name.as_str()).to_string();
            return self.error(F, format!("x[{k}] (`{name}`) = {} is not finite; the states are rejected", x[k]));
        }
        if let Some(me) = self.model.model_exchange() {
            me.set_states(x);
        }
        self.me.fresh = false;
        Status::Ok
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Status {
        const F: Call = Call::GetContinuousStates;
        let n = self.me.dx.len();
        if let Err(s) = self
            .check_state(F)
            .and_then(|()| self.check_length(F, "x", x.len(), n))
            .and_then(|()| self.refresh_in_initialization(F))
        {
            return s;
        }
        if let Some(me) = self.model.model_exchange() {
            me.states(x);
        }
        Status::Ok
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        const F: Call = Call::GetDerivatives;
        let n = self.me.dx.len();
        if let Err(s) = self
            .check_state(F)
            .and_then(|()| self.check_length(F, "derivatives", dx.len(), n))
            .and_then(|()| self.evaluate(F))
        {
            return s;
        }
        dx.copy_from_slice(&self.me.dx);
        Status::Ok
    }

    /// fmi2GetEventIndicators.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        const F: Call = Call::GetEventIndicators;
        let n = self.me.z.len();
        if let Err(s) = self
            .check_state(F)
            .and_then(|()| self.check_length(F, "eventIndicators", z.len(), n))
            .and_then(|()| self.refresh_in_initialization(F))
            .and_then(|()| self.evaluate(F))
        {
            return s;
        }
        z.copy_from_slice(&self.me.z);
        Status::Ok
    }

    /// fmi2GetNominalsOfContinuousStates: the `nominal` of each state in
    /// the model description.
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        const F: Call = Call::GetNominalsOfContinuousStates;
        let n = self.nominals.len();
        if let Err(s) = self.check_state(F).and_then(|()| self.check_length(F, "x_nominal", out.len(), n)) {
            return s;
        }
        out.copy_from_slice(&self.nominals);
        Status::Ok
    }

    /// The model, when it is an `M` (in-process diagnostics and tests).
    pub fn model_mut<M: 'static>(&mut self) -> Option<&mut M> {
        self.model.as_any_mut().downcast_mut::<M>()
    }

    /// The current value of a variable as f64 (Booleans 0/1), for tests and
    /// in-process observers; `None` for an unknown reference or a String.
    /// `None` too for an on-demand value a step left stale: [`Instance::get`]
    /// and [`Instance::values`] complete it.
    pub fn value(&self, vr: u32) -> Option<f64> {
        if self.outputs_stale && self.on_demand.get(vr as usize) == Some(&true) {
            return None;
        }
        let v = self.table.get(vr)?;
        let slot = v.slot as usize;
        match v.ty {
            BaseType::Real => Some(self.values.real[slot]),
            BaseType::Integer | BaseType::Enumeration => Some(f64::from(self.values.integer[slot])),
            BaseType::Boolean => Some(if self.values.boolean[slot] { 1.0 } else { 0.0 }),
            BaseType::String => None,
        }
    }
}

#[cfg(test)]
mod tests {
    //! The Error state and what follows it, on a small model whose step
    //! fails on demand; the FMUs reach it through the C interface in the
    //! integration tests.
    use super::*;
    use mgfmu_model::{Built, Declare, DefaultExperiment, ModelInfo, Vr};
    use std::sync::Mutex;

    /// The metadata of a test model: Co-Simulation, 1 s in steps of 0.1 s.
    fn test_info(kind: &'static str, description: &str) -> ModelInfo {
        ModelInfo {
            kind,
            model_name: kind.into(),
            model_identifier: kind.into(),
            description: description.into(),
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: None },
            model_exchange: None,
        }
    }

    /// y' = u; fails when `fail` is set, and overflows to infinity for huge u.
    #[derive(Clone, Serialize, Deserialize)]
    struct Integrator {
        y: f64,
        u: Vr<f64>,
        fail: Vr<bool>,
        out: Vr<f64>,
    }

    impl SimModel for Integrator {
        type Config = ();
        const KIND: &'static str = "integrator";

        fn build(_: &()) -> Result<Built<Integrator>, ModelError> {
            let mut table = VariableTable::new();
            let mut d = Declare::new(&mut table);
            let u = d.real("u", "input (1)").input(0.0).add()?;
            let fail = d.boolean("fail", "fail the next step").tunable(false).add()?;
            let out = d.real("y", "integral of u (s)").output().add()?;
            Ok(Built { model: Integrator { y: 0.0, u, fail, out }, table, info: test_info("integrator", "y' = u") })
        }

        fn initialize(&mut self, values: &mut Values, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
            self.y = 0.0;
            values[self.out] = self.y;
            Ok(())
        }

        fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
            if values[self.fail] {
                return Err(ModelError::new("asked to fail"));
            }
            self.y += values[self.u] * h;
            values[self.out] = self.y;
            Ok(())
        }
    }

    const U: u32 = 0;
    const FAIL: u32 = 1;
    const Y: u32 = 2;

    type Lines = Arc<Mutex<Vec<(Status, String)>>>;

    /// An initialized instance of test model M and the lines it logs.
    fn initialized<M: SimModel<Config = ()>>() -> (Instance, Lines) {
        let lines: Lines = Arc::default();
        let sink = Arc::clone(&lines);
        let logger =
            Logger::rust("test", Box::new(move |s, _cat, m| sink.lock().unwrap().push((s, m.to_string()))), false);
        let mut inst = Instance::in_process::<M>(M::KIND, &(), logger).unwrap();
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        (inst, lines)
    }

    fn instance() -> (Instance, Lines) {
        initialized::<Integrator>()
    }

    fn take(lines: &Lines) -> Vec<(Status, String)> {
        std::mem::take(&mut *lines.lock().unwrap())
    }

    fn get(inst: &mut Instance, vr: u32) -> (Status, f64) {
        let mut out = [f64::NAN];
        let s = inst.get(&[vr], &mut out);
        (s, out[0])
    }

    /// Every function's verdict in the Error state, against FMI 2.0
    /// section 4.2.4: after fmi2Error only getters, state functions,
    /// fmi2Reset and fmi2FreeInstance are allowed.
    #[test]
    fn a_failed_step_leaves_the_error_state_with_its_rules() {
        let (mut inst, lines) = instance();
        assert_eq!(inst.set(&[U], &[2.0]), Status::Ok);
        assert_eq!(inst.do_step(0.0, 0.5), Status::Ok);
        assert_eq!(inst.set(&[FAIL], &[CBool(1)]), Status::Ok);
        assert!(take(&lines).is_empty());
        assert_eq!(inst.do_step(0.5, 0.5), Status::Error);
        assert_eq!(inst.state, State::Error);
        let log = take(&lines);
        assert_eq!(log.len(), 1);
        assert!(log[0].1.contains(Call::DoStep.name()) && log[0].1.contains("asked to fail"), "{log:?}");
        assert_eq!(inst.time(), 0.5, "the failed step did not advance time");

        // Refused, each with one line naming the function and the state.
        type Op = fn(&mut Instance) -> Status;
        let refused: [(Call, Op); 6] = [
            (Call::DoStep, |i| i.do_step(0.5, 0.5)),
            (Call::SetReal, |i| i.set(&[U], &[1.0])),
            (Call::Terminate, |i| i.terminate()),
            (Call::SetupExperiment, |i| i.setup_experiment(None, 0.0, None)),
            (Call::EnterInitializationMode, |i| i.enter_initialization_mode()),
            (Call::ExitInitializationMode, |i| i.exit_initialization_mode()),
        ];
        for (f, op) in refused {
            let f = f.name();
            assert_eq!(op(&mut inst), Status::Error, "{f} in Error");
            let log = take(&lines);
            assert_eq!(log.len(), 1, "{f}: {log:?}");
            assert!(log[0].1.starts_with(f) && log[0].1.contains("state Error"), "{f}: {log:?}");
        }
        assert_eq!(inst.state, State::Error, "refused calls do not move the state");

        // Allowed: reading the last values, FMU states, reset.
        assert_eq!(get(&mut inst, Y), (Status::Ok, 1.0));
        let id = inst.new_state_handle().expect("GetFMUstate in Error");
        let bytes = inst.serialize_state(id).expect("serialize in Error");
        let id2 = inst.deserialize_state(&bytes).expect("deserialize in Error");
        assert_eq!(inst.set_state(id2), Status::Ok);
        assert_eq!(inst.state, State::Error, "the saved state was taken in Error");
        assert_eq!(inst.free_state(id), Status::Ok);
        assert!(take(&lines).is_empty());
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(inst.state, State::Instantiated);
        // And a fresh run works (fail is back at its start value, false).
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        assert_eq!(inst.do_step(0.0, 0.25), Status::Ok);
        assert!(take(&lines).is_empty());
    }

    #[test]
    fn a_state_saved_before_the_failure_restores_a_steppable_instance() {
        let (mut inst, lines) = instance();
        let before = inst.new_state_handle().unwrap();
        assert_eq!(inst.set(&[FAIL], &[CBool(1)]), Status::Ok);
        assert_eq!(inst.do_step(0.0, 0.5), Status::Error);
        assert_eq!(inst.set_state(before), Status::Ok);
        assert_eq!(inst.state, State::StepComplete);
        assert_eq!(inst.do_step(0.0, 0.5), Status::Ok, "fail = false again: the set was rolled back");
        assert_eq!(take(&lines).len(), 1, "only the failed step logged");
    }

    #[test]
    fn slots_become_sorted_runs_of_consecutive_values() {
        assert_eq!(runs([7, 3, 4, 5, 9, 8, 0, 4].into_iter()), vec![0..1, 3..6, 7..10]);
        assert!(runs(std::iter::empty()).is_empty());
    }

    #[test]
    fn an_overflowing_step_is_an_error_not_an_infinite_output() {
        let (mut inst, lines) = instance();
        assert_eq!(inst.set(&[U], &[f64::MAX]), Status::Ok);
        assert_eq!(inst.do_step(0.0, 1.0), Status::Ok, "y = MAX is finite");
        assert_eq!(inst.do_step(1.0, 1.0), Status::Error, "y = 2 MAX overflows");
        assert_eq!(inst.state, State::Error);
        let log = take(&lines);
        assert_eq!(log.len(), 1);
        assert!(log[0].1.contains("`y` = inf is not finite"), "{log:?}");
        assert_eq!(inst.time(), 1.0);
    }

    #[test]
    fn a_state_with_a_non_finite_value_still_serializes_and_restores() {
        let (mut inst, _lines) = instance();
        assert_eq!(inst.set(&[U], &[f64::MAX]), Status::Ok);
        assert_eq!(inst.do_step(0.0, 1.0), Status::Ok);
        assert_eq!(inst.do_step(1.0, 1.0), Status::Error);
        let id = inst.new_state_handle().unwrap();
        let bytes = inst.serialize_state(id).expect("binary states keep infinities");
        let id2 = inst.deserialize_state(&bytes).unwrap();
        assert_eq!(inst.set_state(id2), Status::Ok);
        assert_eq!(inst.value(Y), Some(f64::INFINITY));
        assert!(inst.deserialize_state(&bytes[..bytes.len() / 2]).is_err());
    }

    /// y' = u, and z = exp(y) an on-demand output that counts the times it
    /// was completed.
    #[derive(Clone, Serialize, Deserialize)]
    struct Lazy {
        y: f64,
        completed: usize,
        stale: bool,
        u: Vr<f64>,
        out_y: Vr<f64>,
        out_z: Vr<f64>,
    }

    impl SimModel for Lazy {
        type Config = ();
        const KIND: &'static str = "lazy";

        fn build(_: &()) -> Result<Built<Lazy>, ModelError> {
            let mut table = VariableTable::new();
            let mut d = Declare::new(&mut table);
            let u = d.real("u", "input (1)").input(0.0).add()?;
            let out_y = d.real("y", "integral of u (s)").output().add()?;
            let out_z = d.real("z", "exp(y) (1)").output().add()?;
            let model = Lazy { y: 0.0, completed: 0, stale: false, u, out_y, out_z };
            Ok(Built { model, table, info: test_info("lazy", "y' = u, z = exp(y) on demand") })
        }

        fn initialize(&mut self, values: &mut Values, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
            self.y = 0.0;
            self.stale = false;
            values[self.out_y] = self.y;
            values[self.out_z] = self.y.exp();
            Ok(())
        }

        fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
            self.y += values[self.u] * h;
            values[self.out_y] = self.y;
            self.stale = true;
            Ok(())
        }

        fn on_demand(&self) -> Vec<u32> {
            vec![self.out_z.vr()]
        }

        fn complete_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
            if std::mem::take(&mut self.stale) {
                self.completed += 1;
                values[self.out_z] = self.y.exp();
            }
            Ok(())
        }
    }

    const LAZY_U: u32 = 0;
    const LAZY_Y: u32 = 1;
    const LAZY_Z: u32 = 2;

    fn lazy() -> (Instance, Lines) {
        initialized::<Lazy>()
    }

    fn completions(inst: &mut Instance) -> usize {
        inst.model_mut::<Lazy>().unwrap().completed
    }

    #[test]
    fn on_demand_outputs_are_computed_once_when_read_and_as_the_step_left_them() {
        let (mut inst, lines) = lazy();
        assert_eq!(inst.set(&[LAZY_U], &[2.0]), Status::Ok);
        for k in 0..3 {
            assert_eq!(inst.do_step(f64::from(k) * 0.25, 0.25), Status::Ok);
        }
        assert_eq!(get(&mut inst, LAZY_Y), (Status::Ok, 1.5), "the eager output");
        assert_eq!(completions(&mut inst), 0, "three steps and a read of y completed nothing");
        assert_eq!(inst.value(LAZY_Z), None, "a stale value is not handed out");
        // The next step's input is set before the read: z is the step's.
        assert_eq!(inst.set(&[LAZY_U], &[-7.0]), Status::Ok);
        assert_eq!(get(&mut inst, LAZY_Z), (Status::Ok, 1.5f64.exp()));
        assert_eq!(get(&mut inst, LAZY_Z), (Status::Ok, 1.5f64.exp()));
        assert_eq!(completions(&mut inst), 1, "read twice, completed once");
        assert_eq!(inst.value(LAZY_Z), Some(1.5f64.exp()));

        // A saved state holds the completed value; restoring it needs no
        // completion.
        assert_eq!(inst.do_step(0.75, 0.25), Status::Ok);
        let id = inst.new_state_handle().unwrap();
        assert_eq!(completions(&mut inst), 2, "fmi2GetFMUstate completed the step's z");
        let z_saved = (1.5f64 - 7.0 * 0.25).exp();
        assert_eq!(inst.do_step(1.0, 0.25), Status::Ok);
        assert_eq!(inst.set_state(id), Status::Ok);
        assert_eq!(inst.value(LAZY_Z), Some(z_saved));
        assert!(take(&lines).is_empty());
    }

    #[test]
    fn a_non_finite_on_demand_output_fails_when_it_is_read() {
        let (mut inst, lines) = lazy();
        assert_eq!(inst.set(&[LAZY_U], &[1e4]), Status::Ok);
        assert_eq!(inst.do_step(0.0, 1.0), Status::Ok, "y = 1e4 is finite; z is not computed yet");
        assert_eq!(get(&mut inst, LAZY_Y), (Status::Ok, 1e4));
        assert_eq!(get(&mut inst, LAZY_Z).0, Status::Error);
        assert_eq!(inst.state, State::Error);
        let log = take(&lines);
        assert_eq!(log.len(), 1, "{log:?}");
        assert!(log[0].1.contains("`z` = inf is not finite") && log[0].1.contains("t = 1.0"), "{log:?}");
        assert_eq!(inst.do_step(1.0, 1.0), Status::Error, "the instance is in Error");
    }
}
