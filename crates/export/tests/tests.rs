//! The export layer's contract, tested on the three real FMU binaries
//! (the mgfmu-*-fmu cdylibs) through their C functions, and its C types
//! against the standard's headers.

mod abi;
mod agreement;
mod fmi_export;
mod fuzz;
mod me_fuzz;
mod model_exchange;
mod parameters_changed;
