//! Per-call cost of the FMI export layer on the pass-through attack FMU:
//! `cargo bench --bench export`. Prints figures; asserts nothing.

use fmi_sys::fmi2::*;
use mgfmu::export::ffi::*;
use mgfmu::import_log::LogEnv;
use mgfmu::models::Kind;
use mgfmu::system::System;
use std::ffi::CString;
use std::time::Instant;

fn main() {
    let dir = tempfile::tempdir().expect("temp dir");
    let lib = mgfmu::package::find_library(None).expect("libmgfmu.so");
    let t0 = Instant::now();
    let fmus = mgfmu::package::export(&System::reference(), &[Kind::Attack], &lib, dir.path()).expect("export");
    let export_time = t0.elapsed();
    let size = std::fs::metadata(&fmus[0]).map(|m| m.len()).unwrap_or(0);
    let root = dir.path().join("u");
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmus[0]).unwrap()).unwrap();
    zip.extract(&root).unwrap();
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let guid = xml.split("guid=\"").nth(1).and_then(|s| s.split('"').next()).unwrap().to_string();
    let vr_of = |name: &str| -> u32 {
        let key = format!("name=\"{name}\" valueReference=\"");
        let s = &xml[xml.find(&key).unwrap() + key.len()..];
        s[..s.find('"').unwrap()].parse().unwrap()
    };
    let inputs: Vec<u32> = (1..=4).flat_map(|j| [vr_of(&format!("tx[{j}].omega")), vr_of(&format!("tx[{j}].mP_P"))]).collect();
    let system = System::reference();
    let outputs: Vec<u32> = system
        .communication
        .directed_links()
        .iter()
        .flat_map(|(i, j)| [vr_of(&format!("rx[{i},{j}].omega")), vr_of(&format!("rx[{i},{j}].mP_P"))])
        .collect();

    let env = LogEnv::new(None);
    let callbacks = env.callbacks();
    let (name, guid, loc) = (
        CString::new("bench").unwrap(),
        CString::new(guid).unwrap(),
        CString::new(format!("file://{}/resources", root.display())).unwrap(),
    );
    let c = unsafe { fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), loc.as_ptr(), &callbacks, 0, 0) };
    assert!(!c.is_null());
    unsafe {
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(c);
        fmi2ExitInitializationMode(c);
    }
    let n = 200_000;
    let h = 1e-4;
    let u = vec![314.0; inputs.len()];
    let mut y = vec![0.0; outputs.len()];
    // Step alone.
    let t = Instant::now();
    for k in 0..n {
        unsafe { fmi2DoStep(c, k as f64 * h, h, 1) };
    }
    let step_ns = t.elapsed().as_nanos() as f64 / n as f64;
    // A master's full exchange: set all inputs, step, get all outputs.
    let t = Instant::now();
    for k in n..2 * n {
        unsafe {
            fmi2SetReal(c, inputs.as_ptr(), inputs.len(), u.as_ptr());
            fmi2DoStep(c, k as f64 * h, h, 1);
            fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
        }
    }
    let exchange_ns = t.elapsed().as_nanos() as f64 / n as f64;
    unsafe { fmi2FreeInstance(c) };
    println!("machine: {} cores", std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    println!("attack FMU size:                 {:.1} kB", size as f64 / 1e3);
    println!("export time (attack FMU):        {:.1} ms", export_time.as_secs_f64() * 1e3);
    println!("fmi2DoStep, pass-through:        {step_ns:.0} ns/call ({n} calls)");
    println!("SetReal({}) + DoStep + GetReal({}): {exchange_ns:.0} ns/step", inputs.len(), outputs.len());
}
