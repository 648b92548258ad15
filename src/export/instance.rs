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

/// Where each fmi2 function may be called (FMI 2.0 section 4.2.4, table of
/// the co-simulation calling sequence), for the states above.
pub fn allowed_states(function: &str) -> &'static [State] {
    const ANY_LIVE: &[State] = &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error];
    const AFTER_INIT_ENTERED: &[State] = &[InitializationMode, StepComplete, StepFailed, Terminated, Error];
    match function {
        "fmi2SetDebugLogging" | "fmi2Reset" | "fmi2FreeInstance" => ANY_LIVE,
        "fmi2GetFMUstate" | "fmi2SetFMUstate" | "fmi2FreeFMUstate" | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate" | "fmi2DeSerializeFMUstate" => ANY_LIVE,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[InitializationMode],
        "fmi2Terminate" => &[StepComplete, StepFailed],
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => AFTER_INIT_ENTERED,
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => {
            &[Instantiated, InitializationMode, StepComplete]
        }
        "fmi2GetDirectionalDerivative" => AFTER_INIT_ENTERED,
        "fmi2SetRealInputDerivatives" => &[Instantiated, InitializationMode, StepComplete],
        "fmi2GetRealOutputDerivatives" => &[StepComplete, StepFailed, Terminated, Error],
        "fmi2DoStep" => &[StepComplete],
        "fmi2CancelStep" => &[],
        "fmi2GetStatus" | "fmi2GetRealStatus" | "fmi2GetIntegerStatus" | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => &[StepComplete, StepFailed, Terminated, Error],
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
        }
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Log an error and answer fmi2Error.
    pub fn error(&mut self, function: &str, message: impl AsRef<str>) -> Status {
        self.logger.log(Status::Error, Category::Error, &format!("{function}: {}", message.as_ref()));
        Status::Error
    }

    /// The state-machine gate every function passes first.
    pub fn check_state(&mut self, function: &str) -> Result<(), Status> {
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
        const F: &str = "fmi2SetupExperiment";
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
        if let Err(s) = self.check_state("fmi2EnterInitializationMode") {
            return s;
        }
        self.state = InitializationMode;
        self.init_dirty = true;
        Status::Ok
    }

    fn run_initialize(&mut self, function: &str) -> Status {
        let mut log = ModelLog(&mut self.logger);
        match self.model.initialize(&mut self.values, self.start_time, &mut log) {
            Ok(()) => {
                self.init_dirty = false;
                Status::Ok
            }
            Err(ModelError(msg)) => {
                // The instance keeps its state: the master can fix the
                // parameter and try again, or reset.
                self.error(function, format!("initialization failed: {msg}"))
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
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
        if let Err(s) = self.check_state("fmi2Terminate") {
            return s;
        }
        self.state = Terminated;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.check_state("fmi2Reset") {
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
    fn check_vrs(&mut self, function: &str, vrs: &[u32], ty: VarType) -> Result<(), Status> {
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

    /// Read values as f64 (Integers and Booleans are stored exactly).
    pub fn get(&mut self, function: &str, ty: VarType, vrs: &[u32], out: &mut [f64]) -> Status {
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
            *o = self.values.0[vr as usize];
        }
        Status::Ok
    }

    /// Write values; all are checked before any is applied, so a rejected
    /// call leaves the instance as it was.
    pub fn set(&mut self, function: &str, ty: VarType, vrs: &[u32], vals: &[f64]) -> Status {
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
        for (&vr, &x) in vrs.iter().zip(vals) {
            let v = &table.vars_slice()[vr as usize];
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
            self.values.0[vr as usize] = x;
        }
        if self.state == InitializationMode {
            self.init_dirty = true;
        }
        Status::Ok
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        const F: &str = "fmi2DoStep";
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
            Ok(()) => {
                self.time = t + h;
                Status::Ok
            }
            Err(ModelError(msg)) => {
                self.state = Error;
                self.error(F, format!("the step from t = {t} s with h = {h} s failed: {msg}"))
            }
        }
    }

    /// Look up a saved state by its handle.
    pub fn new_state_handle(&mut self) -> Result<usize, Status> {
        if let Err(s) = self.check_state("fmi2GetFMUstate") {
            return Err(s);
        }
        let model = match self.model.save() {
            Ok(m) => m,
            Err(ModelError(msg)) => return Err(self.error("fmi2GetFMUstate", msg)),
        };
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
        const F: &str = "fmi2SetFMUstate";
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
        const F: &str = "fmi2FreeFMUstate";
        if let Err(s) = self.check_state(F) {
            return s;
        }
        if self.states.remove(&id).is_none() {
            return self.error(F, "unknown FMUstate (not created by this instance, or already freed)");
        }
        Status::Ok
    }

    pub fn serialize_state(&mut self, id: usize) -> Result<Vec<u8>, Status> {
        const F: &str = "fmi2SerializeFMUstate";
        self.check_state(F)?;
        let Some(saved) = self.states.get(&id) else {
            return Err(self.error(F, "unknown FMUstate"));
        };
        serde_json::to_vec(saved.as_ref()).map_err(|e| self.error(F, format!("cannot serialize: {e}")))
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<usize, Status> {
        const F: &str = "fmi2DeSerializeFMUstate";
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
