//! The FMI 2.0 vocabulary of mgfmu, written once and used by every side:
//! the FMU side (export), the importer (master, checker, tests) and the
//! model authors.
//!
//! * `call`: every fmi2 function as a [`Call`], with its interface and
//!   the states in which it may be called (FMI 2.0 sections 3.2.3 and
//!   4.2.4), and the [`State`]s of an instance.
//! * [`variables`]: base types, causality, variability, initial, and the
//!   rules of section 2.2.7 that tie them together.
//! * [`md`]: one [`ModelDescription`] type, written by the exporter and
//!   read leniently by the master (serde over quick-xml for the header, a
//!   hand-written event reader for the variables and the model structure).
//! * [`names`]: variables by name without a copy of their names.
//! * [`strict`]: the same type read strictly, with line numbers and
//!   findings for every departure from the schema (the checker's reader).
//!
//! No FFI and no I/O: the C side lives in `mgfmu-export` (FMU) and
//! `mgfmu-import` (importer).

mod call;
pub mod finding;
mod lenient;
pub mod md;
pub mod names;
pub mod strict;
pub mod variables;

pub use call::{Call, Interface, State, Status};
pub use finding::{Finding, Severity};
pub use md::ModelDescription;
pub use variables::{BaseType, Causality, Initial, Variability};
