//! The binary of `mgfmu_controller.fmu` (`binaries/<platform>/mgfmu_controller.*`): the
//! controller model behind the 44 functions of `fmi2Functions.h`.

mgfmu_export::export_fmu!(mgfmu_controller::Controller);
