//! The harness itself: what it exports loads and runs.
use mgfmu_testkit::fmi::*;

#[test]
fn an_exported_fmu_loads_initializes_and_steps() {
    let fmu = Fmu::export(Kind::Attack);
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    assert_eq!(unsafe { fmu.c().fmi2DoStep(c, 0.0, 1e-3, 1) }, OK, "{:?}", env.take());
    assert_eq!(last_time(&fmu, c), Some(1e-3));
    unsafe { fmu.c().fmi2FreeInstance(c) };
}
