//! `mgfmu federate` in real HELICS federations on localhost: a
//! `helics_broker` and `mgfmu federate` processes (and one federate written
//! with the `helics` Python API), against the single-process
//! `mgfmu run --algorithm jacobi` on the exported reference system.
//!
//! libhelics and `helics_broker` come from the `helics` wheel in the Python
//! of $MGFMU_PYTHON (requirements-test.txt); a missing wheel fails these
//! tests with what to install. Each test has a broker port of its own, so
//! they run in parallel.

use mgfmu_master::observer::{read_csv, Recorder};
use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

struct Helics {
    lib: PathBuf,
    broker: PathBuf,
}

fn helics() -> Helics {
    let python = testkit::python();
    std::env::set_var(mgfmu_helics::PYTHON_ENV, &python);
    let lib = mgfmu_helics::locate(None).unwrap_or_else(|e| panic!("{e}"));
    let broker = mgfmu_helics::broker_beside(&lib)
        .unwrap_or_else(|| panic!("no helics_broker beside {} (the helics wheel installs one)", lib.display()));
    Helics { lib, broker }
}

/// A `helics_broker -f N` on `port`, killed when dropped.
struct Broker(Child);

impl Broker {
    fn start(h: &Helics, federates: usize, port: u16) -> Broker {
        let child = Command::new(&h.broker)
            .args(["-f", &federates.to_string(), "-t", "zmq", &format!("--port={port}"), "--loglevel=error"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start helics_broker");
        Broker(child)
    }
}

impl Drop for Broker {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn address(port: u16) -> String {
    format!("tcp://127.0.0.1:{port}")
}

/// `mgfmu federate SSP --components C --name NAME --broker-address ... --quiet ARGS`,
/// its results in `out`.
fn federate(h: &Helics, ssp: &Path, components: &str, name: &str, port: u16, out: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .arg("federate")
        .arg(ssp)
        .args(["--components", components, "--name", name, "--broker-address", &address(port), "--quiet"])
        .arg("--helics-lib")
        .arg(&h.lib)
        .arg("--out")
        .arg(out)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start mgfmu federate")
}

/// Wait for `child` at most `limit`; a process still running then is
/// killed and the test fails (a hang is a failure, not a slow test).
fn finish(mut child: Child, what: &str, limit: Duration) -> (Output, Duration) {
    let started = Instant::now();
    loop {
        if child.try_wait().expect("poll the child").is_some() {
            return (child.wait_with_output().expect("collect the output"), started.elapsed());
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().expect("collect the output");
            panic!(
                "{what} still running after {limit:?} (killed): {}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn succeeded(child: Child, what: &str, limit: Duration) -> Output {
    let (out, _) = finish(child, what, limit);
    assert!(out.status.success(), "{what} failed: {}", text(&out));
    out
}

/// `mgfmu run SSP --algorithm jacobi ARGS` into `out`.
fn run_jacobi(ssp: &Path, out: &Path, args: &[&str]) -> Recorder {
    let o = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .arg("run")
        .arg(ssp)
        .args(["--algorithm", "jacobi", "--quiet", "--no-plots", "--out"])
        .arg(out)
        .args(args)
        .output()
        .expect("run mgfmu run");
    assert!(o.status.success(), "mgfmu run failed: {}", text(&o));
    read_csv(&out.join("results.csv")).unwrap()
}

/// Every column of `part` equals the same column of `whole` (same times,
/// to `tol`); returns the largest difference.
fn same_columns(part: &Recorder, whole: &Recorder, tol: f64, what: &str) -> f64 {
    assert_eq!(part.time, whole.time, "{what}: the row times differ");
    let mut worst: f64 = 0.0;
    for (name, values) in part.names.iter().zip(&part.data) {
        let expected = whole.column(name).unwrap_or_else(|| panic!("{what}: `{name}` is not a column of the run"));
        for (k, (a, b)) in values.iter().zip(expected).enumerate() {
            let d = (a - b).abs();
            assert!(d <= tol, "{what}: `{name}` at t = {} s is {a}, the single process has {b}", part.time[k]);
            worst = worst.max(d);
        }
    }
    worst
}

fn reference_ssp() -> (tempfile::TempDir, PathBuf) {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("reference.ssp");
    (dir, ssp)
}

/// Plant + attack in one federate, the controller in the other, against
/// `mgfmu run --algorithm jacobi`, for `scenario` (to `stop`, or its end).
fn two_federates_against_jacobi(
    port: u16,
    scenario: &str,
    stop: Option<&str>,
    limit: Duration,
) -> (Recorder, Recorder, Recorder) {
    let h = helics();
    let (dir, ssp) = reference_ssp();
    let mut args = vec!["--scenario", scenario];
    if let Some(s) = stop {
        args.extend(["--stop", s]);
    }
    let single = run_jacobi(&ssp, &dir.path().join("single"), &args);
    let _broker = Broker::start(&h, 2, port);
    let (pa_out, ctl_out) = (dir.path().join("pa"), dir.path().join("ctl"));
    let pa = federate(&h, &ssp, "plant,attack", "plant-attack", port, &pa_out, &args);
    let ctl = federate(&h, &ssp, "controller", "controller", port, &ctl_out, &args);
    let pa_run = succeeded(pa, "the plant+attack federate", limit);
    succeeded(ctl, "the controller federate", limit);
    let pa = read_csv(&pa_out.join("results.csv")).unwrap();
    let ctl = read_csv(&ctl_out.join("results.csv")).unwrap();
    assert!(pa.names.iter().any(|n| n == "plant.dg[1].P") && pa.names.iter().all(|n| !n.starts_with("controller.")));
    assert!(ctl.names.iter().all(|n| n.starts_with("controller.")), "{:?}", ctl.names);
    let worst = same_columns(&pa, &single, 1e-9, "plant+attack").max(same_columns(&ctl, &single, 1e-9, "controller"));
    eprintln!("{scenario}: {} rows, largest difference {worst:e}; {}", pa.rows(), text(&pa_run).trim());
    (pa, ctl, single)
}

#[test]
fn case3_as_two_federates_equals_the_single_process_jacobi_run_to_its_end() {
    let (pa, _, single) = two_federates_against_jacobi(24300, "case3-load-steps", None, Duration::from_secs(600));
    assert_eq!(pa.time.last().copied(), Some(90.0), "case 3 runs to its end");
    // The load steps moved the DG powers: the comparison is not of constants.
    let p1 = single.column("plant.dg[1].P").unwrap();
    let (lo, hi) = p1.iter().fold((f64::MAX, f64::MIN), |(l, u), &v| (l.min(v), u.max(v)));
    assert!(hi - lo > 1.0, "plant.dg[1].P spans [{lo}, {hi}]");
}

#[test]
fn case4_alarm_in_a_federation_is_the_single_process_alarm() {
    // The alarm comes 10 s in; 12 s covers it.
    let (_, ctl, single) = two_federates_against_jacobi(24400, "case4-detection", Some("12"), Duration::from_secs(300));
    let alarm = ctl.column("controller.rx[1,4].alarm").expect("the alarm of link 4->1");
    let first = alarm.iter().position(|&a| a != 0.0).expect("link 4->1 alarms");
    assert!((10.0..11.0).contains(&ctl.time[first]), "alarm at {} s", ctl.time[first]);
    assert_eq!(Some(alarm), single.column("controller.rx[1,4].alarm"));
    for (name, col) in ctl.names.iter().zip(&ctl.data) {
        if name.ends_with(".alarm") && name != "controller.rx[1,4].alarm" {
            assert!(col.iter().all(|&a| a == 0.0), "{name} alarms");
        }
    }
}

#[test]
fn a_python_helics_federate_replaces_the_attack_fmu_and_its_corruption_reaches_the_controller() {
    let h = helics();
    let (dir, ssp) = reference_ssp();
    let port = 24500;
    let _broker = Broker::start(&h, 3, port);
    let args = ["--stop", "1", "--step", "0.001"];
    let (plant_out, ctl_out) = (dir.path().join("plant"), dir.path().join("ctl"));
    let plant = federate(&h, &ssp, "plant", "plant", port, &plant_out, &args);
    let ctl = federate(&h, &ssp, "controller", "controller", port, &ctl_out, &args);
    // The system's connection order is plant, attack, controller: three
    // initialization rounds, the attack's is the second (index 1).
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/helics_attack.py");
    let py = Command::new(testkit::python())
        .arg(script)
        .args(["--broker", &address(port), "--stop", "1", "--step", "0.001", "--rounds", "3", "--my-round", "1"])
        .args(["--bias", "-2", "--t-start", "0.3"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the Python federate");
    let limit = Duration::from_secs(120);
    let py_out = succeeded(py, "the Python attack federate", limit);
    succeeded(plant, "the plant federate", limit);
    succeeded(ctl, "the controller federate", limit);
    assert!(text(&py_out).contains("1000 steps"), "{}", text(&py_out));
    let ctl = read_csv(&ctl_out.join("results.csv")).unwrap();

    // Until the bias starts, the Python federate passes everything through
    // as the attack FMU does with no attack: the controller is the single
    // process's to 1e-9.
    let single = run_jacobi(&ssp, &dir.path().join("single"), &args);
    let before = ctl.time.iter().position(|&t| t >= 0.3).unwrap();
    for (name, col) in ctl.names.iter().zip(&ctl.data) {
        let expected = single.column(name).unwrap();
        for k in 0..before {
            assert!(
                (col[k] - expected[k]).abs() <= 1e-9,
                "{name} at t = {} s: {} vs {}",
                ctl.time[k],
                col[k],
                expected[k]
            );
        }
    }
    // Then DG1's controller sees rx[1,4].omega off by -2 rad/s: its
    // residual on that link and its alarm; no other link alarms.
    let alarm = ctl.column("controller.rx[1,4].alarm").unwrap();
    let first = alarm.iter().position(|&a| a != 0.0).expect("DG1 alarms on link 4->1");
    assert!(ctl.time[first] >= 0.3 && ctl.time[first] < 0.6, "alarm at {} s", ctl.time[first]);
    for (name, col) in ctl.names.iter().zip(&ctl.data) {
        if name.ends_with(".alarm") && name != "controller.rx[1,4].alarm" {
            assert!(col.iter().all(|&a| a == 0.0), "{name} alarms");
        }
    }
    let r = ctl.column("controller.rx[1,4].r_omega").unwrap();
    assert!(r[before..].iter().any(|v| v.abs() > 1.0), "the residual of link 4->1 never grew");
}

#[test]
fn a_killed_federate_makes_the_other_exit_with_an_error_in_bounded_time() {
    let h = helics();
    let (dir, ssp) = reference_ssp();
    let port = 24700;
    let _broker = Broker::start(&h, 2, port);
    let args = ["--scenario", "case3-load-steps", "--timeout", "5"];
    let pa = federate(&h, &ssp, "plant,attack", "plant-attack", port, &dir.path().join("pa"), &args);
    let mut ctl = federate(&h, &ssp, "controller", "controller", port, &dir.path().join("ctl"), &args);
    // Well into the run (case 3 takes a minute federated), then SIGKILL.
    std::thread::sleep(Duration::from_secs(3));
    assert!(ctl.try_wait().unwrap().is_none(), "the controller federate ended early");
    ctl.kill().expect("kill the controller federate");
    let _ = ctl.wait();
    let (out, took) = finish(pa, "the plant+attack federate after its peer was killed", Duration::from_secs(60));
    let msg = text(&out);
    assert!(!out.status.success(), "the federate succeeded without its peer: {msg}");
    assert!(msg.contains("t = "), "the error names the time: {msg}");
    assert!(msg.contains("HELICS federate `plant-attack`"), "{msg}");
    eprintln!("the peer's death was an error after {took:?}: {msg}");
}

#[test]
fn no_broker_is_an_error_naming_the_address_not_a_hang() {
    let h = helics();
    let (dir, ssp) = reference_ssp();
    let args = ["--stop", "1", "--timeout", "2"];
    let fed = federate(&h, &ssp, "controller", "controller", 24800, &dir.path().join("ctl"), &args);
    let (out, _) = finish(fed, "a federate without a broker", Duration::from_secs(60));
    let msg = text(&out);
    assert!(!out.status.success(), "{msg}");
    assert!(msg.contains("tcp://127.0.0.1:24800") && msg.contains("helics_broker"), "{msg}");
}
