//! What a model is to the export layer: a variable table, a start-up
//! computation and a step, over plain Rust state. No FFI here.

use super::variables::{Values, VariableTable};
use serde::{de::DeserializeOwned, Serialize};

/// Severity of a message a model sends to the FMU's logger.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Warning,
}

/// Where a model's messages go; the export layer forwards them to the
/// master's logger callback with the instance name.
pub trait Log {
    fn log(&mut self, level: Level, message: &str);

    fn info(&mut self, message: &str) {
        self.log(Level::Info, message)
    }
    fn warning(&mut self, message: &str) {
        self.log(Level::Warning, message)
    }
}

/// A sink for tests and for running models without an FMI wrapper.
#[derive(Debug, Default)]
pub struct VecLog(pub Vec<(Level, String)>);

impl Log for VecLog {
    fn log(&mut self, level: Level, message: &str) {
        self.0.push((level, message.to_string()))
    }
}

/// A model failed; the export layer answers fmi2Error and logs the message.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ModelError(pub String);

impl ModelError {
    pub fn new(msg: impl Into<String>) -> Self {
        ModelError(msg.into())
    }
}

/// The behaviour of a model. State lives in `self`; every FMI variable
/// lives in `values`, indexed by the value references the model's variable
/// table handed out.
pub trait SimModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// Compute the initial state and every calculated output from the
    /// parameters and inputs in `values`. Called in Initialization Mode
    /// whenever a calculated value is read and at fmi2ExitInitializationMode,
    /// so it must depend only on `values` (idempotent).
    fn initialize(&mut self, values: &mut Values, t_start: f64, log: &mut dyn Log) -> Result<(), ModelError>;

    /// Advance from `t` to `t + h` (h > 0) with the inputs in `values`
    /// held constant, and update the outputs.
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError>;

    /// The export layer calls this after an fmi2Set* call wrote a parameter
    /// (fixed or tunable; not after inputs), in any state. A model that
    /// caches its validated parameters between steps drops the cache here
    /// and reads them again at its next step; one that reads everything
    /// every step ignores it. Inputs change every step and are always read.
    fn parameters_changed(&mut self) {}
}

/// Object-safe view of a [`SimModel`] used by the export layer, so one
/// shared library can serve every model.
pub trait Model: Send {
    fn initialize(&mut self, values: &mut Values, t_start: f64, log: &mut dyn Log) -> Result<(), ModelError>;
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError>;
    fn parameters_changed(&mut self);
    fn clone_box(&self) -> Box<dyn Model>;
    fn save(&self) -> Result<serde_json::Value, ModelError>;
    fn load(&mut self, state: serde_json::Value) -> Result<(), ModelError>;
}

impl<T: SimModel> Model for T {
    fn initialize(&mut self, values: &mut Values, t_start: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        SimModel::initialize(self, values, t_start, log)
    }
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        SimModel::do_step(self, values, t, h, log)
    }
    fn parameters_changed(&mut self) {
        SimModel::parameters_changed(self)
    }
    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }
    fn save(&self) -> Result<serde_json::Value, ModelError> {
        serde_json::to_value(self).map_err(|e| ModelError::new(format!("cannot serialize the model state: {e}")))
    }
    fn load(&mut self, state: serde_json::Value) -> Result<(), ModelError> {
        *self = serde_json::from_value(state)
            .map_err(|e| ModelError::new(format!("the serialized FMU state does not fit this model: {e}")))?;
        Ok(())
    }
}

/// `<DefaultExperiment>` of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

/// What the modelDescription says about the model besides its variables.
#[derive(Debug, Clone)]
pub struct ModelInfo {
    /// Short kind name: `attack`, `controller`, `plant`.
    pub kind: &'static str,
    pub model_name: String,
    pub model_identifier: String,
    pub description: String,
    pub default_experiment: DefaultExperiment,
}

/// A model ready to be instantiated or described: its behaviour, its
/// variables and its metadata, all built from one configuration.
pub struct BuiltModel {
    pub model: Box<dyn Model>,
    pub table: VariableTable,
    pub info: ModelInfo,
}
