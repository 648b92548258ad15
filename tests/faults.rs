//! Faults during `mgfmu run`, through the real CLI in a fresh TMPDIR:
//! an FMU that aborts or segfaults inside fmi2DoStep, one that never
//! returns, an fmi2Error, and Ctrl-C (SIGINT) mid-run. Each must end with
//! a non-zero exit code, a message naming the instance, the call and the
//! time, the rows up to the last completed step on disk, and an empty TMPDIR
//! (the guard's child process and its unpacked FMUs are gone).
//!
//! The misbehaving FMU is `tests/data/crasher_fmu.c`, compiled here with the
//! system C compiler: y = t, and from t >= `at` it aborts (mode 1),
//! dereferences NULL (2), sleeps per step (3) or hangs (4).

use mgfmu_import::ssp::{self, ComponentDef, Connector, Experiment, ParamValue, Parameter, Ssd};
use mgfmu_master::observer::read_csv;
use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The crasher FMU, built once.
fn crasher_fmu() -> &'static [u8] {
    static F: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    F.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        let so = dir.path().join("crasher.so");
        let out = Command::new("cc")
            .args(["-shared", "-fPIC", "-O1", "-o"])
            .arg(&so)
            .arg(data.join("crasher_fmu.c"))
            .output()
            .expect("a C compiler (cc) is needed for this test");
        assert!(out.status.success(), "cc failed: {}", String::from_utf8_lossy(&out.stderr));
        let fmu = dir.path().join("crasher.fmu");
        let entries = vec![
            ("modelDescription.xml".to_string(), std::fs::read(data.join("crasher_md.xml")).unwrap()),
            ("binaries/linux64/crasher.so".to_string(), std::fs::read(&so).unwrap()),
        ];
        mgfmu_package::write_zip(&fmu, &entries).unwrap();
        std::fs::read(&fmu).unwrap()
    })
}

struct Work {
    dir: tempfile::TempDir,
}

impl Work {
    /// A work folder with an empty `tmp/` (the run's TMPDIR).
    fn new() -> Work {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("tmp")).unwrap();
        Work { dir }
    }

    /// A folder system with one crasher instance (mode, at, sleep), 10 ms steps.
    fn crasher(mode: i64, at: f64, sleep: f64, stop: f64) -> Work {
        let Work { dir } = Work::new();
        let sys = dir.path().join("system");
        std::fs::create_dir_all(&sys).unwrap();
        std::fs::write(sys.join("crasher.fmu"), crasher_fmu()).unwrap();
        let ssd = Ssd {
            name: "faults".into(),
            system_name: "faults".into(),
            components: vec![ComponentDef {
                name: "crasher".into(),
                source: "crasher.fmu".into(),
                connectors: vec![Connector { name: "y".into(), kind: "output".into(), var_type: None }],
                parameters: vec![
                    Parameter { name: "mode".into(), value: ParamValue::Integer(mode) },
                    Parameter { name: "at".into(), value: ParamValue::Real(at) },
                    Parameter { name: "sleep".into(), value: ParamValue::Real(sleep) },
                ],
            }],
            connections: vec![],
            experiment: Experiment { start: Some(0.0), stop: Some(stop), step: Some(0.01) },
        };
        std::fs::write(sys.join(ssp::SSD_FILE), ssp::write_ssd(&ssd)).unwrap();
        Work { dir }
    }

    fn system(&self) -> PathBuf {
        self.dir.path().join("system")
    }

    fn csv(&self) -> PathBuf {
        self.dir.path().join("out/results.csv")
    }

    fn spawn(&self, system: &Path, extra: &[&str]) -> Child {
        Command::new(env!("CARGO_BIN_EXE_mgfmu"))
            .arg("run")
            .arg(system)
            .arg("--out")
            .arg(self.dir.path().join("out"))
            .args(["--quiet", "--no-plots"])
            .args(extra)
            .env("TMPDIR", self.dir.path().join("tmp"))
            .env_remove("MGFMU_NO_GUARD")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start mgfmu")
    }

    fn tmp_is_empty(&self) -> bool {
        std::fs::read_dir(self.dir.path().join("tmp")).unwrap().next().is_none()
    }
}

fn finish(child: Child) -> (Option<i32>, String) {
    let out = child.wait_with_output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn rows_on_disk(csv: &Path) -> (usize, f64) {
    let rec = read_csv(csv).unwrap_or_else(|e| panic!("the CSV is not readable to its end: {e}"));
    (rec.rows(), *rec.time.last().unwrap())
}

fn send(child: &Child, sig: &str) {
    // Our own child, by its id.
    let ok = Command::new("kill").arg(format!("-{sig}")).arg(child.id().to_string()).status().unwrap().success();
    assert!(ok, "kill -{sig} failed");
}

fn wait_for_rows(csv: &Path, rows: usize) {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        let n = std::fs::read_to_string(csv).map(|t| t.lines().count()).unwrap_or(0);
        if n > rows {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("the run did not reach {rows} rows within 30 s");
}

#[test]
fn an_abort_inside_do_step_is_reported_with_instance_call_and_time() {
    for (mode, sig, name) in [(1, 6, "SIGABRT"), (2, 11, "SIGSEGV")] {
        let w = Work::crasher(mode, 0.2, 0.0, 1.0);
        let (code, err) = finish(w.spawn(&w.system(), &[]));
        assert_eq!(code, Some(128 + sig), "{err}");
        assert!(err.contains(&format!("died with signal {sig} ({name}) in crasher: fmi2DoStep at t = 0.2 s")), "{err}");
        // Rows at t = 0, 0.01, ..., 0.2: the step from 0.2 never completed.
        assert!(
            err.contains("the rows up to the last completed step are in") && err.contains("(21 rows, up to t = 0.2 s)"),
            "{err}"
        );
        assert_eq!(rows_on_disk(&w.csv()), (21, 0.2));
        assert!(w.tmp_is_empty(), "{name}: the dead child's temporary files are left");
    }
}

/// The Parquet file is written by the guarding parent from the rows the
/// child handed over: after an abort it has its footer and every completed
/// row, the same values a CSV run keeps.
#[test]
fn after_an_abort_results_parquet_is_readable_with_every_completed_row() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::RowAccessor;
    let w = Work::crasher(1, 0.2, 0.0, 1.0);
    let (code, err) = finish(w.spawn(&w.system(), &["--format", "parquet"]));
    assert_eq!(code, Some(128 + 6), "{err}");
    let path = w.dir.path().join("out/results.parquet");
    assert!(err.contains(&format!("are in {} (21 rows, up to t = 0.2 s)", path.display())), "{err}");
    let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).expect("a footer");
    let names: Vec<String> =
        reader.metadata().file_metadata().schema_descr().columns().iter().map(|c| c.name().to_string()).collect();
    assert_eq!(names, ["time", "crasher.y"]);
    let rows: Vec<(f64, f64)> = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| r.map(|r| (r.get_double(0).unwrap(), r.get_double(1).unwrap())).unwrap())
        .collect();
    assert_eq!(rows.len(), 21);
    // The CSV of the same run, for the values.
    let c = Work::crasher(1, 0.2, 0.0, 1.0);
    let (code, err) = finish(c.spawn(&c.system(), &[]));
    assert_eq!(code, Some(128 + 6), "{err}");
    let csv = read_csv(&c.csv()).unwrap();
    let from_csv: Vec<(f64, f64)> = csv.time.iter().copied().zip(csv.data[0].iter().copied()).collect();
    assert_eq!(rows, from_csv);
    assert!(w.tmp_is_empty());
}

/// The guarded child of `parent` (`mgfmu run` re-executes itself).
fn guarded_child(parent: &Child) -> String {
    let children = format!("/proc/{0}/task/{0}/children", parent.id());
    let start = Instant::now();
    loop {
        let text = std::fs::read_to_string(&children).unwrap_or_else(|e| panic!("{children}: {e}"));
        if let Some(pid) = text.split_whitespace().next() {
            return pid.to_string();
        }
        assert!(start.elapsed() < Duration::from_secs(30), "no guarded child");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// A child killed outright mid-run (SIGKILL: no handler runs, nothing is
/// flushed) leaves exactly the rows it had published to the parent, each
/// complete and in order, and the report names as many: in the CSV (which
/// the parent wrote from the child's formatted lines) and in the Parquet
/// file (which the parent writes, footer and all, from the values the
/// child published, after it died).
#[test]
fn a_child_killed_mid_run_leaves_exactly_the_published_rows_in_csv_and_parquet() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::RowAccessor;
    for format in ["csv", "parquet"] {
        // 2 ms per step: 100 s would take 20 s.
        let w = Work::crasher(3, 0.0, 0.002, 100.0);
        let parent = w.spawn(&w.system(), &["--format", format]);
        let child = guarded_child(&parent);
        match format {
            "csv" => wait_for_rows(&w.csv(), 30),
            _ => std::thread::sleep(Duration::from_millis(600)),
        }
        let ok = Command::new("kill").args(["-KILL", &child]).status().unwrap().success();
        assert!(ok, "kill -KILL {child} failed");
        let (code, err) = finish(parent);
        assert_eq!(code, Some(128 + 9), "{err}");
        let path = w.dir.path().join(format!("out/results.{format}"));
        let rows: Vec<(f64, f64)> = if format == "csv" {
            let rec = read_csv(&path).unwrap_or_else(|e| panic!("the CSV is not readable to its end: {e}"));
            rec.time.iter().copied().zip(rec.data[0].iter().copied()).collect()
        } else {
            let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).expect("a footer");
            reader
                .get_row_iter(None)
                .unwrap()
                .map(|r| r.map(|r| (r.get_double(0).unwrap(), r.get_double(1).unwrap())).unwrap())
                .collect()
        };
        let n = rows.len();
        assert!(n > 10, "{format}: {n} rows");
        // y = t; the rows are the steps 0, 0.01, ... with none missing.
        for (k, &(t, y)) in rows.iter().enumerate() {
            assert!((t - k as f64 * 0.01).abs() < 1e-9 && (y - t).abs() < 1e-9, "{format} row {k}: ({t}, {y})");
        }
        let last = rows[n - 1].0;
        assert!(
            err.contains(&format!("are in {} ({n} rows, up to t = {last} s)", path.display())),
            "{format}: {n} rows; {err}"
        );
        assert!(w.tmp_is_empty());
    }
}

#[test]
fn an_fmi2_error_stops_the_run_naming_instance_call_and_time() {
    // The next test checks the rows kept and the FMU's own message; this
    // one the exit code 1, the same message and a clean TMPDIR.
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).unwrap();
    let w = Work::new();
    let scenario = w.dir.path().join("fail.toml");
    std::fs::write(&scenario, "[[event]]\ntime = 0.25\nset = \"plant.load[2].scale\"\nvalue = -1.0\n").unwrap();
    let (code, err) = finish(w.spawn(&ssp, &["--stop", "1", "--scenario", scenario.to_str().unwrap()]));
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("plant: fmi2SetReal at t = 0.25 s returned fmi2Error") && err.contains("251 completed rows"),
        "{err}"
    );
    assert_eq!(rows_on_disk(&w.csv()), (251, 0.25));
    assert!(w.tmp_is_empty());
}

/// Moved from the master crate's tests (it asserted on the message the
/// old `mgfmu::master::cli::explain` composed, now the binary's): the rows
/// up to the failure are kept, and the user is told the instance, call and
/// time, the FMU's own message, how many rows are on disk and where.
#[test]
fn a_failing_fmu_stops_the_run_naming_instance_call_and_time_and_keeps_the_rows() {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("write reference.ssp");
    let w = Work::new();
    // load[2].scale has min = 0: the plant refuses -1 with fmi2Error.
    let scenario = w.dir.path().join("fail.toml");
    std::fs::write(&scenario, "[[event]]\ntime = 0.25\nset = \"plant.load[2].scale\"\nvalue = -1.0\n").unwrap();
    let (code, msg) = finish(w.spawn(&ssp, &["--stop", "1", "--scenario", scenario.to_str().unwrap()]));
    assert_ne!(code, Some(0), "the run went through: {msg}");
    assert!(msg.contains("plant: fmi2SetReal at t = 0.25 s returned fmi2Error"), "{msg}");
    assert!(msg.contains("load[2].scale") || msg.contains("below"), "the FMU's own message is shown: {msg}");
    assert!(msg.contains("251 completed rows") && msg.contains("results.csv"), "{msg}");
    let back = read_csv(&w.csv()).unwrap();
    assert_eq!(back.rows(), 251);
    assert_eq!(*back.time.last().unwrap(), 0.25);
    assert!(back.data.iter().all(|c| c.iter().all(|v| v.is_finite())));
}

#[test]
fn ctrl_c_stops_after_the_step_in_progress_and_keeps_every_row() {
    // 2 ms per step: 100 s would take 20 s; interrupted after > 20 rows.
    let w = Work::crasher(3, 0.0, 0.002, 100.0);
    let child = w.spawn(&w.system(), &[]);
    wait_for_rows(&w.csv(), 20);
    send(&child, "INT");
    let (code, err) = finish(child);
    assert_eq!(code, Some(130), "{err}");
    // The call in progress when the signal came (or, on a loaded machine
    // where the child may be preempted anywhere, the last one made), its
    // instance and time.
    assert!(
        err.contains("interrupted by SIGINT (Ctrl-C) during crasher: fmi2")
            || err.contains("interrupted by SIGINT (Ctrl-C) between fmi2 calls, after crasher: fmi2"),
        "{err}"
    );
    let t_at = |key: &str| -> f64 {
        let i = err.find(key).unwrap_or_else(|| panic!("no `{key}` in {err}")) + key.len();
        err[i..].split(' ').next().unwrap().parse().unwrap()
    };
    let (during, stopped) = (t_at(" at t = "), t_at("stopped at t = "));
    assert!(stopped >= during && stopped - during < 0.0101, "{during} {stopped}");
    assert!(err.contains("completed rows are on disk") && err.contains("results.csv"), "{err}");
    let (rows, last) = rows_on_disk(&w.csv());
    assert!(rows > 20, "{rows}");
    assert_eq!(last, stopped, "the last completed step is on disk");
    assert!(err.contains(&format!("{rows} completed rows")), "{err}");
    assert!(w.tmp_is_empty());

    // With --output-interval the last completed step is still written.
    let w = Work::crasher(3, 0.0, 0.002, 100.0);
    let child = w.spawn(&w.system(), &["--output-interval", "0.07"]);
    wait_for_rows(&w.csv(), 3);
    send(&child, "TERM");
    let (code, err) = finish(child);
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted by SIGTERM"), "{err}");
    let (_, last) = rows_on_disk(&w.csv());
    assert_eq!(last, t_at_of(&err, "stopped at t = "));
    assert!(w.tmp_is_empty());
}

fn t_at_of(err: &str, key: &str) -> f64 {
    let i = err.find(key).unwrap() + key.len();
    err[i..].split(' ').next().unwrap().parse().unwrap()
}

#[test]
fn an_fmu_that_never_returns_is_ended_by_a_second_ctrl_c() {
    let w = Work::crasher(4, 0.05, 0.0, 1.0);
    let child = w.spawn(&w.system(), &[]);
    wait_for_rows(&w.csv(), 5);
    std::thread::sleep(Duration::from_millis(100));
    send(&child, "INT");
    // The first one is noted; the FMU does not return, so nothing more happens.
    std::thread::sleep(Duration::from_millis(500));
    send(&child, "INT");
    let (code, err) = finish(child);
    assert_eq!(code, Some(130), "{err}");
    assert!(
        err.contains("stopped by a second SIGINT while an FMU did not return (in crasher: fmi2DoStep at t = 0.05 s)"),
        "{err}"
    );
    assert!(err.contains("(6 rows, up to t = 0.05 s)"), "{err}");
    assert_eq!(rows_on_disk(&w.csv()), (6, 0.05));
    assert!(w.tmp_is_empty());
}
