//! Per-call cost of the FMI export layer on the pass-through attack FMU, as
//! an importer pays it: the real `libmgfmu_attack_fmu.so`, dlopened from the
//! exported archive, called through its fmi2 symbols:
//! `cargo bench -p mgfmu-export --bench call_cost`. Prints figures; asserts
//! nothing.

use mgfmu_testkit::fmi::*;
use std::time::Instant;

fn main() {
    let t0 = Instant::now();
    let (dir, fmus) = mgfmu_testkit::export(&[Kind::Attack]);
    let export_time = t0.elapsed();
    let size = std::fs::metadata(&fmus[0]).map(|m| m.len()).unwrap_or(0);
    drop(dir);
    let fmu = Fmu::export(Kind::Attack);
    let f = fmu.c();
    let inputs: Vec<u32> =
        (1..=4).flat_map(|j| [fmu.vr(&format!("tx[{j}].omega")), fmu.vr(&format!("tx[{j}].mP_P"))]).collect();
    let outputs: Vec<u32> = System::reference()
        .communication
        .directed_links()
        .iter()
        .flat_map(|(i, j)| [fmu.vr(&format!("rx[{i},{j}].omega")), fmu.vr(&format!("rx[{i},{j}].mP_P"))])
        .collect();

    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let n = 200_000;
    let h = 1e-4;
    let u = vec![314.0; inputs.len()];
    let mut y = vec![0.0; outputs.len()];
    // Step alone.
    let t = Instant::now();
    for k in 0..n {
        unsafe { f.fmi2DoStep(c, k as f64 * h, h, 1) };
    }
    let step_ns = t.elapsed().as_nanos() as f64 / n as f64;
    // A master's full exchange: set all inputs, step, get all outputs.
    let t = Instant::now();
    for k in n..2 * n {
        unsafe {
            f.fmi2SetReal(c, inputs.as_ptr(), inputs.len(), u.as_ptr());
            f.fmi2DoStep(c, k as f64 * h, h, 1);
            f.fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
        }
    }
    let exchange_ns = t.elapsed().as_nanos() as f64 / n as f64;
    unsafe { f.fmi2FreeInstance(c) };
    println!("machine: {} cores", std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    println!("attack FMU size:                 {:.1} kB", size as f64 / 1e3);
    println!("export time (attack FMU):        {:.1} ms", export_time.as_secs_f64() * 1e3);
    println!("fmi2DoStep, pass-through:        {step_ns:.0} ns/call ({n} calls)");
    println!("SetReal({}) + DoStep + GetReal({}): {exchange_ns:.0} ns/step", inputs.len(), outputs.len());
}
