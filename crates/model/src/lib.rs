//! Authoring a model for an mgfmu FMU, with no FFI.
//!
//! * `values`: typed value references ([`Vr<f64>`], [`Vr<i32>`],
//!   [`Vr<bool>`], [`Vr<String>`]) and the [`Values`] of an instance, each
//!   base type kept as what it is.
//! * `table`: the [`VariableTable`]. Each variable is declared once
//!   (name, unit, description, causality, start, bounds); the declaration
//!   hands back its typed value reference and drives get/set rules and the
//!   XML. [`group!`] declares a struct of value references and the function
//!   that declares them, for variables that exist once per DG, link or bus.
//! * `model`: the [`SimModel`] trait: build from a configuration,
//!   initialize, step; FMU states are clones of the model and its values.
//!   A model with continuous states also implements [`ModelExchange`]
//!   (states, derivatives, event indicators, the discrete update).
//! * [`describe`]: the `modelDescription.xml` ([`mgfmu_fmi2::ModelDescription`])
//!   and the GUID, both derived from the table.

pub mod describe;
mod model;
mod table;
mod values;

pub use describe::{guid, model_description};
pub use model::{
    Built, DefaultExperiment, EventUpdate, Level, Log, Model, ModelError, ModelExchange, ModelExchangeInfo, ModelInfo,
    SimModel, VecLog,
};
pub use table::{Declare, Spec, TableError, Variable, VariableTable};
pub use values::{Start, ValueType, Values, Vr};

pub use mgfmu_fmi2 as fmi2;
