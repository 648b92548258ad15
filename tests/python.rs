//! The master against other tools: FMPy's SSP runner on the exported
//! reference.ssp, a pythonfmu attack FMU in place of ours, and a pythonfmu
//! FMU that crashes mid-run. Python comes from $MGFMU_PYTHON (default
//! .venv/bin/python); a missing one fails these tests (`.ci/run` installs it).
//!
//! pythonfmu's Linux binary does not link libpython: it expects the host
//! process to have loaded it (FMPy runs inside Python). So the pythonfmu
//! runs go through the `mgfmu` binary with `LD_PRELOAD` set to the
//! libpython of that Python, as a user would run them.

use mgfmu_import::ssp::{self, ComponentDef, Connector, Ssd};
use mgfmu_master::observer::{read_csv, Recorder};
use mgfmu_master::scenario::Scenario;
use mgfmu_master::{AlgorithmKind, InitialInputs, NoHooks, RunOptions};
use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// Build a pythonfmu FMU from tests/data/<script> into `dir`.
fn pythonfmu_build(python: &Path, script: &str, dir: &Path) -> PathBuf {
    let out = std::process::Command::new(python)
        .args(["-m", "pythonfmu", "build", "-f"])
        .arg(data(script))
        .arg("-d")
        .arg(dir)
        .output()
        .expect("run pythonfmu");
    assert!(
        out.status.success(),
        "pythonfmu build failed: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let class = match script {
        "pyattack.py" => "PyAttack",
        _ => "PyFail",
    };
    dir.join(format!("{class}.fmu"))
}

/// The libpython of `python` (pythonfmu FMUs need it loaded in the master).
fn libpython(python: &Path) -> PathBuf {
    let code = "import sysconfig, os; \
                print(os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('LDLIBRARY')))";
    let (ok, text) = testkit::run_python(python, code, &[]);
    assert!(ok, "{text}");
    let path = PathBuf::from(text.trim());
    assert!(
        path.is_file(),
        "{} is not a shared libpython (a Python built with --enable-shared is needed for pythonfmu FMUs)",
        path.display()
    );
    path
}

/// `mgfmu run ARGS` with libpython preloaded; returns (exit code, stderr).
fn mgfmu_run(python: &Path, args: &[&std::ffi::OsStr]) -> (i32, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .arg("run")
        .args(args)
        .env("LD_PRELOAD", libpython(python))
        .output()
        .expect("run mgfmu");
    (
        out.status.code().unwrap_or(-1),
        format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)),
    )
}

const FMPY_SSP: &str = r#"
import sys
from fmpy.ssp.simulation import simulate_ssp
ssp, stop, step, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
r = simulate_ssp(ssp, stop_time=stop, step_size=step)
names = r.dtype.names
with open(out, "w") as f:
    f.write(",".join('"%s"' % n if "," in n else n for n in names) + "\n")
    for row in r:
        f.write(",".join(repr(float(v)) for v in row) + "\n")
"#;

/// `mgfmu run` and FMPy's `simulate_ssp` on the exported reference.ssp.
///
/// FMPy's runner is a Jacobi master whose connectors all start at 0.0 (it
/// exchanges nothing before its first step) and which labels each row with
/// the time at the *start* of the step that produced it. So we run Jacobi
/// with `InitialInputs::Zero` and compare FMPy's row k with our row k + 1
/// (time (k+1) h); the agreement asked for is 1e-9 relative.
#[test]
fn mgfmu_and_fmpy_simulate_ssp_agree_on_the_reference_ssp() {
    let python = testkit::python();
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp_path = reference::write_ssp(&System::reference(), dir.path()).unwrap();
    let (stop, step) = (0.4, 1e-3);
    let fmpy_csv = dir.path().join("fmpy.csv");
    let (ok, text) = testkit::run_python(
        &python,
        FMPY_SSP,
        &[ssp_path.to_str().unwrap(), &stop.to_string(), &step.to_string(), fmpy_csv.to_str().unwrap()],
    );
    assert!(ok, "fmpy simulate_ssp failed (it also validates the SSD against the SSP 1.0 schema):\n{text}");
    let fmpy = read_csv(&fmpy_csv).unwrap();

    let opts = RunOptions {
        stop: Some(stop),
        step: Some(step),
        algorithm: AlgorithmKind::Jacobi,
        initial_inputs: InitialInputs::Zero,
        ..Default::default()
    };
    // The rows are in the outcome's recorder; no progress shown.
    let ours = mgfmu_master::run(&ssp_path, &Scenario::default(), &opts, &mut Recorder::default(), &mut NoHooks)
        .unwrap()
        .recorder;
    assert!(fmpy.rows() >= 400 && fmpy.rows() <= 401, "{} FMPy rows", fmpy.rows());
    let rows = fmpy.rows().min(ours.rows() - 1);
    let mut compared = 0;
    let mut worst = (0.0_f64, String::new());
    for (name, ours_col) in ours.names.iter().zip(&ours.data) {
        let Some(theirs) = fmpy.column(name) else { continue };
        compared += 1;
        for k in 0..rows {
            let (a, b) = (ours_col[k + 1], theirs[k]);
            let rel = (a - b).abs() / a.abs().max(b.abs()).max(1e-12);
            if rel > worst.0 {
                worst = (rel, format!("{name} at t = {} s: ours {a:?}, fmpy {b:?}", ours.time[k + 1]));
            }
        }
    }
    assert_eq!(compared, ours.names.len(), "FMPy reports every output connector");
    for k in 0..rows {
        assert!((fmpy.time[k] - k as f64 * step).abs() < 1e-9, "FMPy's row {k} is labelled {}", fmpy.time[k]);
    }
    eprintln!("compared {compared} outputs over {rows} steps; worst relative difference {:e} ({})", worst.0, worst.1);
    assert!(worst.0 <= 1e-9, "worst relative difference {:e}: {}", worst.0, worst.1);
}

/// A pythonfmu attack FMU that follows the port convention runs in place of
/// ours: it biases what DG1 receives from DG4, and the controller's
/// auxiliary layer flags exactly that link.
#[test]
fn a_pythonfmu_attack_fmu_runs_in_place_of_ours() {
    let python = testkit::python();
    let (dir, _) = testkit::export(&[Kind::Plant, Kind::Controller]);
    let res = dir.path().join("resources");
    std::fs::create_dir_all(&res).unwrap();
    let py = pythonfmu_build(&python, "pyattack.py", &res);
    for kind in [Kind::Plant, Kind::Controller] {
        let f = reference::fmu_file(kind);
        std::fs::rename(dir.path().join(&f), res.join(&f)).unwrap();
    }
    let mut ssd = reference::reference_ssd(&System::reference(), 1.0).unwrap();
    let attack = ssd.components.iter_mut().find(|c| c.name == "attack").unwrap();
    // Only the convention's ports: the diagnostics are our attack's own.
    attack.connectors.retain(|k| k.name.starts_with("tx[") || k.name.starts_with("rx["));
    attack.source = format!("resources/{}", py.file_name().unwrap().to_string_lossy());
    std::fs::write(dir.path().join(ssp::SSD_FILE), ssp::write_ssd(&ssd)).unwrap();

    let scenario = dir.path().join("py.toml");
    std::fs::write(&scenario, "[[event]]\ntime = 0.0\nset = \"attack.t_start\"\nvalue = 0.3\n").unwrap();
    let out_dir = dir.path().join("out");
    let (code, text) = mgfmu_run(
        &python,
        &[
            dir.path().as_os_str(),
            "--scenario".as_ref(),
            scenario.as_os_str(),
            "--stop".as_ref(),
            "1".as_ref(),
            "--out".as_ref(),
            out_dir.as_os_str(),
            "--no-plots".as_ref(),
            "--quiet".as_ref(),
        ],
    );
    assert_eq!(code, 0, "{text}");
    let out = read_csv(&out_dir.join("results.csv")).unwrap();
    let rx14 = out.column("attack.rx[1,4].omega").unwrap();
    let rx12 = out.column("attack.rx[1,2].omega").unwrap();
    let (w2, w4) = (out.column("plant.dg[2].omega").unwrap(), out.column("plant.dg[4].omega").unwrap());
    for (k, &t) in out.time.iter().enumerate() {
        let expected = if t >= 0.3 - 1e-9 { -2.0 } else { 0.0 };
        assert!((rx14[k] - w4[k] - expected).abs() < 1e-9, "t = {t}: rx[1,4] - omega_4 = {}", rx14[k] - w4[k]);
        assert_eq!(rx12[k], w2[k], "t = {t}: an unattacked link passes through");
    }
    let alarmed: Vec<&str> = out
        .matching("controller.rx[*].alarm")
        .into_iter()
        .filter(|(_, d)| d.iter().any(|&v| v > 0.5))
        .map(|(n, _)| n)
        .collect();
    assert_eq!(alarmed, ["controller.rx[1,4].alarm"]);
}

/// A crash inside fmi2DoStep (a Python exception: pythonfmu returns
/// fmi2Fatal and logs with a NULL category) stops the run with the
/// instance, the call and the time, a non-zero exit code, and the rows
/// before it on disk.
#[test]
fn a_crash_in_do_step_mid_run_loses_no_completed_row() {
    let python = testkit::python();
    let dir = tempfile::tempdir().unwrap();
    let fmu = pythonfmu_build(&python, "pyfail.py", dir.path());
    let ssd = Ssd {
        name: "fail".into(),
        system_name: "fail".into(),
        components: vec![ComponentDef {
            name: "pyfail".into(),
            source: fmu.file_name().unwrap().to_string_lossy().into_owned(),
            connectors: vec![Connector { name: "y".into(), kind: "output".into(), var_type: None }],
            parameters: vec![],
        }],
        connections: vec![],
        experiment: ssp::Experiment { start: Some(0.0), stop: Some(1.0), step: Some(0.01) },
    };
    std::fs::write(dir.path().join(ssp::SSD_FILE), ssp::write_ssd(&ssd)).unwrap();
    let out_dir = dir.path().join("out");
    let csv = out_dir.join("results.csv");
    let (code, e) =
        mgfmu_run(&python, &[dir.path().as_os_str(), "--out".as_ref(), out_dir.as_os_str(), "--no-plots".as_ref()]);
    assert_eq!(code, 1, "a failed run exits non-zero (and does not crash): {e}");
    assert!(e.contains("error: pyfail: fmi2DoStep at t = 0.2 s returned"), "{e}");
    assert!(e.contains("deliberate failure"), "the FMU's own message is shown: {e}");
    assert!(e.contains("21 completed rows") && e.contains("results.csv"), "{e}");
    let back = read_csv(&csv).unwrap();
    assert_eq!(back.rows(), 21, "t = 0, 0.01, ..., 0.2");
    let y = back.column("pyfail.y").unwrap();
    assert!((y[20] - 0.2).abs() < 1e-12 && (back.time[20] - 0.2).abs() < 1e-12);
}
