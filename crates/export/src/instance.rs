//! One FMU instance in safe Rust: the FMI 2.0 co-simulation state machine
//! (FMI 2.0 section 4.2.4), value access rules, stepping and FMU states.
//! `ffi.rs` only translates C arguments into calls on this type.

use super::logger::{Category, Logger};
use crate::fmu::{Causality, Log, Level, Model, ModelError, VarType, Values, VariableTable};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::Arc;

/// fmi2Status, in the standard's numbering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// The co-simulation states of FMI 2.0 figure 4.2.4 that a synchronous
/// slave can be in (StepInProgress and StepCanceled need asynchronous
/// stepping, which these FMUs do not offer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl State {
    pub const ALL: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
}

use State::*;

/// An fmi2 function, for the state machine and for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Call {
    pub fn name(self) -> &'static str {
        match self {
            Call::GetTypesPlatform => "fmi2GetTypesPlatform",
            Call::GetVersion => "fmi2GetVersion",
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::Instantiate => "fmi2Instantiate",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::SetTime => "fmi2SetTime",
            Call::SetContinuousStates => "fmi2SetContinuousStates",
            Call::GetDerivatives => "fmi2GetDerivatives",
            Call::GetEventIndicators => "fmi2GetEventIndicators",
            Call::GetContinuousStates => "fmi2GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }
}

impl std::fmt::Display for Call {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Where each fmi2 function may be called (FMI 2.0 section 4.2.4, table of
/// the co-simulation calling sequence), for the states above.
pub fn allowed_states(function: Call) -> &'static [State] {
    const ANY_LIVE: &[State] = &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error];
    const AFTER_INIT_ENTERED: &[State] = &[InitializationMode, StepComplete, StepFailed, Terminated, Error];
    match function {
        Call::SetDebugLogging | Call::Reset | Call::FreeInstance => ANY_LIVE,
        Call::GetFMUstate | Call::SetFMUstate | Call::FreeFMUstate | Call::SerializedFMUstateSize
        | Call::SerializeFMUstate | Call::DeSerializeFMUstate => ANY_LIVE,
        Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
        Call::ExitInitializationMode => &[InitializationMode],
        Call::Terminate => &[StepComplete, StepFailed],
        Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => AFTER_INIT_ENTERED,
        Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => {
            &[Instantiated, InitializationMode, StepComplete]
        }
        Call::GetDirectionalDerivative => AFTER_INIT_ENTERED,
        Call::SetRealInputDerivatives => &[Instantiated, InitializationMode, StepComplete],
        Call::GetRealOutputDerivatives => &[StepComplete, StepFailed, Terminated, Error],
        Call::DoStep => &[StepComplete],
        Call::CancelStep => &[],
        // Not in Error: the status functions report on a step, and after
        // fmi2Error there is none to report on (as in the Reference FMUs).
        Call::GetStatus | Call::GetRealStatus | Call::GetIntegerStatus | Call::GetBooleanStatus
        | Call::GetStringStatus => &[StepComplete, StepFailed, Terminated],
        _ => &[],
    }
}

/// A saved FMU state (fmi2GetFMUstate), also the unit of serialization.
#[derive(Serialize, Deserialize)]
struct SavedState {
    format: String,
    guid: String,
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    values: Values,
    model: serde_json::Value,
}

const STATE_FORMAT: &str = "mgfmu-fmustate-1";

pub struct Instance {
    pub name: String,
    guid: String,
    pub state: State,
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
    pub logger: Logger,
    states: HashMap<usize, Box<SavedState>>,
    next_state_id: usize,
    /// What the model computes (outputs, locals, calculated parameters):
    /// checked finite after every initialization and step, so a master is
    /// never handed a NaN or an infinity with fmi2OK (finite but huge inputs
    /// can overflow a model's arithmetic).
    computed: Vec<u32>,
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

impl Instance {
    pub fn new(name: String, guid: String, model: Box<dyn Model>, table: VariableTable, logger: Logger) -> Instance {
        let values = table.start_values();
        let computed = table
            .iter()
            .filter(|v| !matches!(v.causality, Causality::Parameter | Causality::Input))
            .map(|v| v.vr.0)
            .collect();
        Instance {
            name,
            guid,
            state: Instantiated,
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
            computed,
        }
    }

    /// The first computed value that is not finite, as `name = value`.
    fn non_finite_computed(&self) -> Option<String> {
        let vr = *self.computed.iter().find(|&&vr| !self.values.0[vr as usize].is_finite())?;
        let name = self.table.get(vr).map_or("?", |v| v.name.as_str());
        Some(format!("`{name}` = {} is not finite", self.values.0[vr as usize]))
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Log an error and answer fmi2Error.
    pub fn error(&mut self, function: Call, message: impl AsRef<str>) -> Status {
        self.logger.log(Status::Error, Category::Error, &format!("{function}: {}", message.as_ref()));
        Status::Error
    }

    /// The state-machine gate every function passes first.
    pub fn check_state(&mut self, function: Call) -> Result<(), Status> {
        let allowed = allowed_states(function);
        if allowed.contains(&self.state) {
            return Ok(());
        }
        let list: Vec<String> = allowed.iter().map(|s| format!("{s:?}")).collect();
        let why = if list.is_empty() {
            "is not supported by this FMU (synchronous co-simulation only)".to_string()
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
        match self.model.initialize(&mut self.values, self.start_time, &mut log) {
            Ok(()) => match self.non_finite_computed() {
                None => {
                    self.init_dirty = false;
                    Status::Ok
                }
                Some(what) => self.error(function, format!("initialization failed: {what}")),
            },
            Err(ModelError(msg)) => {
                // The instance keeps its state: the master can fix the
                // parameter and try again, or reset.
                self.error(function, format!("initialization failed: {msg}"))
            }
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
            self.state = StepComplete;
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

    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check_state(Call::Reset) {
            return s;
        }
        self.model = self.pristine.clone_box();
        self.values = self.table.start_values();
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.init_dirty = true;
        self.state = Instantiated;
        Status::Ok
    }

    /// Validate value references for a get or set of type `ty`.
    fn check_vrs(&mut self, function: Call, vrs: &[u32], ty: VarType) -> Result<(), Status> {
        for &vr in vrs {
            match self.table.get(vr) {
                None => {
                    return Err(self.error(
                        function,
                        format!("unknown value reference {vr} (this FMU has 0..{})", self.table.len()),
                    ))
                }
                Some(v) if v.ty != ty => {
                    let msg = format!("value reference {vr} (`{}`) is a {} variable", v.name, v.ty.xml_name());
                    return Err(self.error(function, msg));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Read values, converted from their f64 storage (Integers and
    /// Booleans are stored exactly) straight into the caller's array.
    pub fn get<T>(&mut self, function: Call, ty: VarType, vrs: &[u32], out: &mut [T], convert: impl Fn(f64) -> T) -> Status {
        if let Err(s) = self.check_state(function) {
            return s;
        }
        if vrs.len() != out.len() {
            return self.error(function, "value and reference arrays differ in length");
        }
        if let Err(s) = self.check_vrs(function, vrs, ty) {
            return s;
        }
        if self.state == InitializationMode && self.init_dirty {
            // Calculated values are defined from the values set so far.
            let s = self.run_initialize(function);
            if s != Status::Ok {
                return s;
            }
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = convert(self.values.0[vr as usize]);
        }
        Status::Ok
    }

    /// Write values; all are checked before any is applied, so a rejected
    /// call leaves the instance as it was.
    pub fn set<T: Copy>(&mut self, function: Call, ty: VarType, vrs: &[u32], vals: &[T], convert: impl Fn(T) -> f64) -> Status {
        if let Err(s) = self.check_state(function) {
            return s;
        }
        if vrs.len() != vals.len() {
            return self.error(function, "value and reference arrays differ in length");
        }
        if let Err(s) = self.check_vrs(function, vrs, ty) {
            return s;
        }
        let table = Arc::clone(&self.table);
        let mut parameter = false;
        for (&vr, &x) in vrs.iter().zip(vals) {
            let x = convert(x);
            let v = &table.vars_slice()[vr as usize];
            parameter |= v.causality == Causality::Parameter;
            let settable = match self.state {
                Instantiated => v.settable_before_init(),
                InitializationMode => v.settable_in_init(),
                _ => v.settable_in_step(),
            };
            if !settable {
                let msg = format!(
                    "`{}` (causality {}, variability {}) cannot be set in state {:?}",
                    v.name,
                    v.causality.xml_name(),
                    v.variability.xml_name(),
                    self.state
                );
                return self.error(function, msg);
            }
            if !x.is_finite() {
                let msg = format!("`{}` = {x} is not a finite number; the value is rejected", v.name);
                return self.error(function, msg);
            }
            if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
                let msg = format!("`{}` = {x} is outside [{:?}, {:?}]", v.name, v.min, v.max);
                return self.error(function, msg);
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            self.values.0[vr as usize] = convert(x);
        }
        if parameter {
            self.model.parameters_changed();
        }
        if self.state == InitializationMode {
            self.init_dirty = true;
        }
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
                    self.error(F, format!("the step from t = {t:?} s with h = {h:?} s failed: {what} (the model's arithmetic overflowed)"))
                }
            },
            Err(ModelError(msg)) => {
                self.state = Error;
                self.error(F, format!("the step from t = {t} s with h = {h} s failed: {msg}"))
            }
        }
    }

    /// Look up a saved state by its handle.
    pub fn new_state_handle(&mut self) -> Result<usize, Status> {
        if let Err(s) = self.check_state(Call::GetFMUstate) {
            return Err(s);
        }
        let model = match self.model.save() {
            Ok(m) => m,
            Err(ModelError(msg)) => return Err(self.error(Call::GetFMUstate, msg)),
        };
        // JSON has no NaN: serde writes a non-finite number (a model spoilt
        // by a failed step) as null, which cannot be loaded back. Refuse
        // such a state here rather than hand out one fmi2SetFMUstate refuses.
        let mut probe = self.pristine.clone_box();
        if let Err(ModelError(msg)) = probe.load(model.clone()) {
            let msg = format!("the model state cannot be saved (it holds a non-finite number?): {msg}");
            return Err(self.error(Call::GetFMUstate, msg));
        }
        let saved = SavedState {
            format: STATE_FORMAT.into(),
            guid: self.guid.clone(),
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            values: self.values.clone(),
            model,
        };
        Ok(self.store_state(saved))
    }

    fn store_state(&mut self, saved: SavedState) -> usize {
        let id = self.next_state_id;
        self.next_state_id += 1;
        self.states.insert(id, Box::new(saved));
        id
    }

    /// Overwrite a state previously handed out (fmi2GetFMUstate with a
    /// non-NULL *FMUstate reuses it, as the standard allows).
    pub fn update_state(&mut self, id: usize) -> Status {
        match self.new_state_handle() {
            Ok(new_id) => {
                if let Some(s) = self.states.remove(&new_id) {
                    self.states.insert(id, s);
                }
                self.next_state_id -= 1;
                Status::Ok
            }
            Err(s) => s,
        }
    }

    pub fn has_state(&self, id: usize) -> bool {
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
        let model_state = saved.model.clone();
        let mut model = self.pristine.clone_box();
        if let Err(ModelError(msg)) = model.load(model_state) {
            return self.error(F, msg);
        }
        let saved = &self.states[&id];
        self.model = model;
        self.values = saved.values.clone();
        self.time = saved.time;
        self.start_time = saved.start_time;
        self.stop_time = saved.stop_time;
        self.state = saved.state;
        self.init_dirty = saved.state == InitializationMode;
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
        let bytes = serde_json::to_vec(saved.as_ref()).map_err(|e| self.error(F, format!("cannot serialize: {e}")))?;
        // A non-finite value (NaN outputs in the Error state) becomes null.
        if let Err(e) = serde_json::from_slice::<SavedState>(&bytes) {
            return Err(self.error(F, format!("cannot serialize: the state holds a non-finite value, which JSON cannot keep ({e})")));
        }
        Ok(bytes)
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<usize, Status> {
        const F: Call = Call::DeSerializeFMUstate;
        self.check_state(F)?;
        let saved: SavedState = serde_json::from_slice(bytes)
            .map_err(|e| self.error(F, format!("the bytes are not a serialized mgfmu FMU state: {e}")))?;
        if saved.format != STATE_FORMAT {
            return Err(self.error(F, format!("unknown state format `{}`", saved.format)));
        }
        if saved.guid != self.guid {
            return Err(self.error(F, "the state belongs to another FMU (GUID differs)"));
        }
        if saved.values.0.len() != self.table.len() {
            return Err(self.error(F, "the state has the wrong number of values"));
        }
        let mut probe = self.pristine.clone_box();
        if let Err(ModelError(msg)) = probe.load(saved.model.clone()) {
            return Err(self.error(F, msg));
        }
        Ok(self.store_state(saved))
    }

    pub fn table(&self) -> &VariableTable {
        &self.table
    }

    /// Outputs a master reads after the step are model values; exposed for
    /// tests of the export layer that bypass the C interface.
    pub fn value(&self, vr: u32) -> Option<f64> {
        self.values.0.get(vr as usize).copied()
    }

    pub fn is_output(&self, vr: u32) -> bool {
        self.table.get(vr).is_some_and(|v| v.causality == Causality::Output)
    }
}

#[cfg(test)]
mod tests {
    //! The Error state and what follows it, on a small model whose step
    //! fails on demand; the FMUs reach it through the C interface in
    //! tests/fmi_export.rs.
    use super::*;
    use crate::fmu::{SimModel, VarSpec, Vr};
    use std::sync::Mutex;

    /// y' = u; fails when `fail` is set, and overflows to infinity for huge u.
    #[derive(Clone, Serialize, Deserialize)]
    struct Integrator {
        y: f64,
    }

    const U: Vr = Vr(0);
    const FAIL: Vr = Vr(1);
    const Y: Vr = Vr(2);

    impl SimModel for Integrator {
        fn initialize(&mut self, values: &mut Values, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
            self.y = 0.0;
            values.set(Y, self.y);
            Ok(())
        }
        fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
            if values.bool(FAIL) {
                return Err(ModelError::new("asked to fail"));
            }
            self.y += values.get(U) * h;
            values.set(Y, self.y);
            Ok(())
        }
    }

    type Lines = Arc<Mutex<Vec<(Status, String)>>>;

    fn instance() -> (Instance, Lines) {
        let mut t = VariableTable::new();
        assert_eq!(t.add(VarSpec::real("u", "input (1)").input(0.0)).unwrap(), U);
        assert_eq!(t.add(VarSpec::boolean("fail", "fail the next step").tunable(0.0)).unwrap(), FAIL);
        assert_eq!(t.add(VarSpec::real("y", "integral of u (s)").output()).unwrap(), Y);
        let lines: Lines = Arc::default();
        let sink = Arc::clone(&lines);
        let logger = Logger::rust("test", Box::new(move |s, _cat, m| sink.lock().unwrap().push((s, m.to_string()))), false);
        let mut inst = Instance::new("test".into(), "{guid}".into(), Box::new(Integrator { y: 0.0 }), t, logger);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        (inst, lines)
    }

    fn take(lines: &Lines) -> Vec<(Status, String)> {
        std::mem::take(&mut *lines.lock().unwrap())
    }

    fn get(inst: &mut Instance, vr: Vr) -> (Status, f64) {
        let mut out = [f64::NAN];
        let s = inst.get(Call::GetReal, VarType::Real, &[vr.0], &mut out, |v| v);
        (s, out[0])
    }

    /// Every function's verdict in the Error state, against FMI 2.0
    /// section 4.2.4: after fmi2Error only getters, state functions,
    /// fmi2Reset and fmi2FreeInstance are allowed.
    #[test]
    fn a_failed_step_leaves_the_error_state_with_its_rules() {
        let (mut inst, lines) = instance();
        assert_eq!(inst.set(Call::SetReal, VarType::Real, &[U.0], &[2.0], |v| v), Status::Ok);
        assert_eq!(inst.do_step(0.0, 0.5), Status::Ok);
        assert_eq!(inst.set(Call::SetBoolean, VarType::Boolean, &[FAIL.0], &[1.0], |v| v), Status::Ok);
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
            (Call::SetReal, |i| i.set(Call::SetReal, VarType::Real, &[U.0], &[1.0], |v| v)),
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
        assert_eq!(inst.set(Call::SetBoolean, VarType::Boolean, &[FAIL.0], &[1.0], |v| v), Status::Ok);
        assert_eq!(inst.do_step(0.0, 0.5), Status::Error);
        assert_eq!(inst.set_state(before), Status::Ok);
        assert_eq!(inst.state, State::StepComplete);
        assert_eq!(inst.do_step(0.0, 0.5), Status::Ok, "fail = false again: the set was rolled back");
        assert_eq!(take(&lines).len(), 1, "only the failed step logged");
    }

    #[test]
    fn an_overflowing_step_is_an_error_not_an_infinite_output() {
        let (mut inst, lines) = instance();
        assert_eq!(inst.set(Call::SetReal, VarType::Real, &[U.0], &[f64::MAX], |v| v), Status::Ok);
        assert_eq!(inst.do_step(0.0, 1.0), Status::Ok, "y = MAX is finite");
        assert_eq!(inst.do_step(1.0, 1.0), Status::Error, "y = 2 MAX overflows");
        assert_eq!(inst.state, State::Error);
        let log = take(&lines);
        assert_eq!(log.len(), 1);
        assert!(log[0].1.contains("`y` = inf is not finite"), "{log:?}");
        assert_eq!(inst.time(), 1.0);
    }
}
