//! The model side of an FMU, without FFI: the variable table, the model
//! trait and the `modelDescription.xml` generated from them.

pub mod model;
pub mod variables;
pub mod xml;

pub use model::{BuiltModel, DefaultExperiment, Level, Log, Model, ModelError, ModelInfo, SimModel, VecLog};
pub use variables::{Causality, Initial, VarSpec, VarType, Values, Variability, Variable, VariableTable, Vr};
