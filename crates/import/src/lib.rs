//! The importer side of mgfmu: what the master, the checker, the tests and
//! the examples use to load FMUs, ours or other tools'.
//!
//! * [`archive`]: the one unpacker for FMUs and SSPs (entry names, links,
//!   size caps while inflating, DTD refusal).
//! * [`binary`]: platform folders and whether a binary suits this machine.
//! * `fmu`: an unpacked [`Fmu`] with its model description (the one
//!   [`mgfmu_fmi2::ModelDescription`] type, read leniently) and its loaded
//!   [`Library`] (rust-fmi's fmi2 binding).
//! * `instance`: the one [`Instance`] wrapper over the function table,
//!   with checked lengths, named errors and the importer logger.
//! * `log`: the logger callback (a C shim formats the variadic message).
//! * [`recorder`]: the flight recorder of fmi2 calls the crash guard reads.

pub mod archive;
pub mod binary;
mod fmu;
mod instance;
mod log;
pub mod recorder;
pub mod ssp;

pub use archive::Limits;
pub use binary::Platform;
pub use fmu::{file_uri, Fmu, Library, LoadError};
pub use instance::{CallError, Instance, InstantiateError, Options};
pub use log::{LogEnv, LogRecord};
pub use recorder::{CallRecorder, Snapshot};

/// The fmi2 binding types (fmi-sys, through rust-fmi), for callers that
/// drive a function table directly.
pub use fmi::fmi2::binding;
