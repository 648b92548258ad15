//! The mgfmu command line, end to end: check, run and its failure modes,
//! hostile archives, Python FMUs, HELICS federations, sweeps, configuration
//! errors.

mod check;
mod config_errors;
mod demo;
mod faults;
mod federation;
mod hostile;
mod paper;
mod python;
mod sandbox;
mod sweep;
