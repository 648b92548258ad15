//! The binary of `mgfmu_attack.fmu` (`binaries/<platform>/mgfmu_attack.*`): the
//! attack model behind the 44 functions of `fmi2Functions.h`.

mgfmu_export::export_fmu!(mgfmu_attack::AttackModel);
