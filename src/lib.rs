//! # mgfmu
//!
//! The cyber-resilient distributed microgrid controller of "Auxiliary
//! Network-Enabled Attack Detection and Resilient Control of Islanded AC
//! Microgrid" as FMI 2.0 Co-Simulation FMUs compiled from Rust, and a Rust
//! master that couples them.
//!
//! ## Architecture
//!
//! * [`system`]: the system file (microgrid, communication graph, attack
//!   model, controller defaults); the paper's reference system is embedded.
//! * [`fmu`]: the model side of an FMU, free of FFI. A model declares each
//!   variable once in a [`fmu::VariableTable`]; that table drives value
//!   references, get/set rules and the generated `modelDescription.xml`.
//! * [`models`]: the attack (communication layer Sigma), controller
//!   (Sigma + auxiliary layer Pi) and plant (droop microgrid) models.
//! * [`export`]: the FMU side's only `extern "C"` code: every function of
//!   `fmi2Functions.h`, the FMI 2.0 co-simulation state machine, the logger,
//!   FMU state save/restore. One shared library serves all models; the
//!   FMU's `resources/mgfmu.toml` says which one it is.
//! * [`package`]: zips the shared library, the XML and the resources into
//!   `.fmu` archives (`mgfmu export`).
//!
//! The importer side, which loads FMUs (ours or other tools'):
//!
//! * [`archive`]: the one unpacker for FMUs and SSPs (entry names, links,
//!   size caps while inflating, DTD refusal).
//! * [`import_log`]: the logger callback an importer hands to an FMU (a C
//!   shim formats the variadic message).
//! * [`master`]: loading through rust-fmi, the SSP system, the stepping
//!   algorithm, scenarios, observers (CSV, plots), summaries, the guarded
//!   child process.
//! * [`check`]: `mgfmu check`, the FMI 2.0 compliance checker.
//! * [`bench`]: `mgfmu bench` and `mgfmu sweep`; [`detection_mc`]: the
//!   detection Monte Carlo.
//! * [`toml_error`]: TOML errors with file, line and field.

pub mod archive;
pub mod bench;
pub mod check;
pub mod detection_mc;
pub mod export;
pub mod fmu;
pub mod import_log;
pub mod master;
pub mod models;
pub mod package;
pub mod system;
pub mod toml_error;
