//! What a model is to the export layer: built from its configuration (its
//! variable table and metadata with it), a start-up computation and a step,
//! over plain Rust state. No FFI here.

use crate::table::VariableTable;
use crate::values::Values;
use serde::{de::DeserializeOwned, Serialize};

/// Severity of a message a model sends to the FMU's logger.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Warning,
}

/// Where a model's messages go; the export layer forwards them to the
/// importer's logger callback with the instance name.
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
#[derive(Debug, Clone, thiserror::Error)]
#[error("{0}")]
pub struct ModelError(pub String);

impl ModelError {
    pub fn new(msg: impl Into<String>) -> Self {
        ModelError(msg.into())
    }
}

impl From<crate::table::TableError> for ModelError {
    fn from(e: crate::table::TableError) -> Self {
        ModelError(format!("variable table: {e}"))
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

impl DefaultExperiment {
    /// The experiment of each of the three models and of the system they
    /// make up (the `.ssp`'s DefaultExperiment): 10 s at the 1 ms
    /// communication step, so that an FMU run alone and the system agree.
    pub const SYSTEM: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3, tolerance: None };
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
    /// `Some` when the model also offers Model Exchange (it implements
    /// [`ModelExchange`]; its states are the table's `der(...)` variables).
    pub model_exchange: Option<ModelExchangeInfo>,
}

/// What `<ModelExchange>` needs beyond the variable table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelExchangeInfo {
    /// `numberOfEventIndicators`: the length of the vector
    /// [`ModelExchange::evaluate`] fills.
    pub event_indicators: usize,
}

/// What one pass of event iteration (`fmi2NewDiscreteStates`) found.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventUpdate {
    /// Another pass is needed at this instant (newDiscreteStatesNeeded).
    pub again: bool,
    /// The model asks the importer to stop (terminateSimulation).
    pub terminate: bool,
    /// The continuous states were changed (valuesOfContinuousStatesChanged).
    pub states_changed: bool,
    /// The nominals were changed (nominalsOfContinuousStatesChanged).
    pub nominals_changed: bool,
    /// The next time event, if one is scheduled (nextEventTime).
    pub next_time_event: Option<f64>,
}

/// The Model Exchange view of a model: continuous states the importer's
/// solver integrates, their derivatives, event indicators whose sign
/// changes are state events, and the discrete update at events. The state
/// vector x is in the order of [`VariableTable::states`]; its length and
/// that of the indicators are fixed by the table and [`ModelExchangeInfo`],
/// and the states' nominals are the table's (declared once, written to the
/// XML).
pub trait ModelExchange {
    /// x as the model holds it (after initialization: the initial state).
    fn states(&self, x: &mut [f64]);
    /// Take x from the importer's solver.
    fn set_states(&mut self, x: &[f64]);
    /// At time `t`, with the states and the inputs in `values`: every
    /// computed variable into `values`, dx/dt into `dx`, the event
    /// indicators into `z`. Must depend only on (t, x, values, the discrete
    /// state), so the importer may call it at any trial point.
    fn evaluate(&mut self, values: &mut Values, t: f64, dx: &mut [f64], z: &mut [f64]) -> Result<(), ModelError>;
    /// Event Mode at time `t`: one pass of the discrete update (alarms,
    /// tunable parameters set in Event Mode take effect here).
    fn update_discrete(&mut self, values: &mut Values, t: f64, log: &mut dyn Log) -> Result<EventUpdate, ModelError>;
}

/// A model ready to be instantiated or described: its state, its variables
/// and its metadata, all built from one configuration.
pub struct Built<M> {
    pub model: M,
    pub table: VariableTable,
    pub info: ModelInfo,
}

/// The behaviour of a model. State lives in `self`; every FMI variable
/// lives in `values`, indexed by the typed references its table handed out.
pub trait SimModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The resolved configuration an FMU carries in `resources/`: every
    /// parameter's start value already computed, so building needs no
    /// other model's code.
    type Config: Serialize + DeserializeOwned;

    /// The kind name (`plant`); the FMU's resources name it too.
    const KIND: &'static str;

    /// Check the configuration, declare every variable, set up the state.
    fn build(config: &Self::Config) -> Result<Built<Self>, ModelError>;

    /// Compute the initial state and every calculated output from the
    /// parameters and inputs in `values`. Called in Initialization Mode
    /// whenever a calculated value is read and at fmi2ExitInitializationMode,
    /// so it must depend only on `values` (idempotent).
    fn initialize(&mut self, values: &mut Values, t_start: f64, log: &mut dyn Log) -> Result<(), ModelError>;

    /// Advance from `t` to `t + h` (h > 0) with the inputs in `values`
    /// held constant, and update the outputs (all but those it names in
    /// [`SimModel::on_demand`], which may wait for `complete_outputs`).
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError>;

    /// Called after an fmi2Set* call wrote a parameter (fixed or tunable;
    /// not after inputs), in any state. A model that caches its validated
    /// parameters between steps drops the cache here and reads them again
    /// at its next step; one that reads everything every step ignores it.
    fn parameters_changed(&mut self) {}

    /// The Real variables (value references) whose values `do_step` may
    /// leave to [`SimModel::complete_outputs`]: outputs that cost a
    /// model evaluation of their own and that an importer reads less often
    /// than it steps (a recorder every tenth step, a connection never). The
    /// export layer completes them before any of them is read, before an
    /// FMU state is saved, and checks them finite then. Empty (the default):
    /// `do_step` computes everything.
    fn on_demand(&self) -> Vec<u32> {
        Vec::new()
    }

    /// Compute the on-demand values the last `do_step` left stale, exactly
    /// as that step would have: from the model's own state and the inputs
    /// it stepped with, never from `values` (the importer may have set the
    /// next step's inputs since). Called at most once per step; a model
    /// with nothing left to do returns at once.
    fn complete_outputs(&mut self, _values: &mut Values) -> Result<(), ModelError> {
        Ok(())
    }

    /// The model's Model Exchange interface; `None` (the default) for a
    /// co-simulation-only model. A model that returns `Some` declares its
    /// states with [`crate::Declare::derivative`] and sets
    /// [`ModelInfo::model_exchange`].
    fn model_exchange(&mut self) -> Option<&mut dyn ModelExchange> {
        None
    }
}

/// The object-safe view of a [`SimModel`] that the export layer drives, so
/// that an in-process master can hold instances of different models.
pub trait Model: Send {
    fn initialize(&mut self, values: &mut Values, t_start: f64, log: &mut dyn Log) -> Result<(), ModelError>;
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError>;
    fn parameters_changed(&mut self);
    fn on_demand(&self) -> Vec<u32>;
    fn complete_outputs(&mut self, values: &mut Values) -> Result<(), ModelError>;
    fn model_exchange(&mut self) -> Option<&mut dyn ModelExchange>;
    fn clone_box(&self) -> Box<dyn Model>;
    /// The state as bytes, for FMU-state serialization.
    fn to_bytes(&self) -> Result<Vec<u8>, ModelError>;
    /// A model of the same kind as `self`, restored from [`Model::to_bytes`].
    fn restore(&self, bytes: &[u8]) -> Result<Box<dyn Model>, ModelError>;
    /// The model itself, for in-process diagnostics and tests that look at
    /// its state (`downcast_mut::<Plant>()`).
    fn as_any_mut(&mut self) -> &mut dyn std::any::Any;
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
    fn on_demand(&self) -> Vec<u32> {
        SimModel::on_demand(self)
    }
    fn complete_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        SimModel::complete_outputs(self, values)
    }
    fn model_exchange(&mut self) -> Option<&mut dyn ModelExchange> {
        SimModel::model_exchange(self)
    }
    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }
    fn to_bytes(&self) -> Result<Vec<u8>, ModelError> {
        postcard::to_allocvec(self).map_err(|e| ModelError::new(format!("cannot serialize the model state: {e}")))
    }
    fn restore(&self, bytes: &[u8]) -> Result<Box<dyn Model>, ModelError> {
        let m: T = postcard::from_bytes(bytes)
            .map_err(|e| ModelError::new(format!("the serialized FMU state does not fit this model: {e}")))?;
        Ok(Box::new(m))
    }
    fn as_any_mut(&mut self) -> &mut dyn std::any::Any {
        self
    }
}

impl Clone for Box<dyn Model> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
