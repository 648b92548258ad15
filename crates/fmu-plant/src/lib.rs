//! The binary of `mgfmu_plant.fmu` (`binaries/<platform>/mgfmu_plant.*`): the
//! plant model behind the 44 functions of `fmi2Functions.h`.

mgfmu_export::export_fmu!(mgfmu_plant::Plant);
