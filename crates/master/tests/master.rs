//! The Rust master end to end, through FMUs exported in the test: SSP
//! checks with clear errors, Gauss-Seidel against Jacobi, the reference
//! system and the paper's detection case. A failing FMU mid-run (no
//! completed row lost, the message the user sees) is checked through the
//! CLI, in the root package's tests/faults.rs.

use mgfmu_import::ssp::{self, ConnectionDef, Connector, ParamValue, Parameter, Ssd};
use mgfmu_master::observer::{read_csv, Observer, ObserverError, Recorder};
use mgfmu_master::scenario::Scenario;
use mgfmu_master::{AlgorithmKind, MasterError, NoHooks, Outcome, RunOptions};
use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::path::{Path, PathBuf};

/// The three FMUs and the reference SSP in a temp folder.
struct Exported {
    dir: tempfile::TempDir,
    ssp: PathBuf,
}

fn export_reference() -> Exported {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("write reference.ssp");
    Exported { dir, ssp }
}

/// A folder system: `SystemStructure.ssd` beside `resources/` holding the FMUs.
fn folder_system(exported: &Exported, ssd: &Ssd) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("resources")).unwrap();
    for kind in Kind::ALL {
        let f = reference::fmu_file(kind);
        std::fs::copy(exported.dir.path().join(&f), dir.path().join("resources").join(&f)).unwrap();
    }
    std::fs::write(dir.path().join(ssp::SSD_FILE), ssp::write_ssd(ssd)).unwrap();
    dir
}

fn reference_ssd() -> Ssd {
    reference::reference_ssd(&System::reference(), 1.0).unwrap()
}

fn load_err(exported: &Exported, ssd: &Ssd) -> String {
    let dir = folder_system(exported, ssd);
    match mgfmu_master::system::load(dir.path()) {
        Ok(_) => panic!("the broken system loaded"),
        Err(e) => e.to_string(),
    }
}

fn find_conn<'a>(ssd: &'a mut Ssd, end: &str) -> &'a mut ConnectionDef {
    ssd.connections.iter_mut().find(|c| c.end_connector == end && c.end_element == "plant").unwrap()
}

#[test]
fn broken_systems_get_errors_that_name_the_culprit() {
    let ex = export_reference();

    // The reference system itself is fine.
    let dir = folder_system(&ex, &reference_ssd());
    let sys = mgfmu_master::system::load(dir.path()).expect("reference system");
    assert_eq!(sys.components.len(), 3);
    assert_eq!(sys.connections.len(), 4 * 2 * 2 + 8 * 2 + 4);
    let order: Vec<&str> = sys.connection_order().iter().map(|&i| sys.components[i].name.as_str()).collect();
    assert_eq!(order, ["plant", "attack", "controller"]);

    // A missing FMU.
    let mut s = reference_ssd();
    s.components[1].source = "resources/no_such_attack.fmu".into();
    let e = load_err(&ex, &s);
    assert!(
        e.contains("component `attack`") && e.contains("no_such_attack.fmu") && e.contains("does not exist"),
        "{e}"
    );

    // FMUs are opened while the SSD is read, from the `source="...fmu"`
    // the text names: a broken FMU named only in a comment is opened for
    // nothing and does not stop the load; a broken FMU a component uses is
    // that component's error, as without the prefetch.
    let dir = folder_system(&ex, &reference_ssd());
    std::fs::write(dir.path().join("resources/broken.fmu"), b"not a zip").unwrap();
    let ssd_path = dir.path().join(ssp::SSD_FILE);
    let text = std::fs::read_to_string(&ssd_path).unwrap();
    let hinted = text.replacen("<ssd:System ", "<!-- source=\"resources/broken.fmu\" --><ssd:System ", 1);
    assert_ne!(hinted, text);
    std::fs::write(&ssd_path, &hinted).unwrap();
    assert_eq!(mgfmu_master::system::load(dir.path()).expect("the comment names an unused FMU").components.len(), 3);
    let uses_it = hinted.replacen("resources/mgfmu_attack.fmu\"", "resources/broken.fmu\"", 1);
    assert_ne!(uses_it, hinted);
    std::fs::write(&ssd_path, &uses_it).unwrap();
    let e = mgfmu_master::system::load(dir.path()).map(|_| ()).expect_err("the attack component's FMU is broken");
    assert!(e.to_string().contains("component `attack`") && e.to_string().contains("broken.fmu"), "{e}");

    // Two broken components: the first in SSD order is the one reported.
    let mut s = reference_ssd();
    s.components[1].source = "resources/no_such_attack.fmu".into();
    s.components[2].source = "resources/no_such_controller.fmu".into();
    let e = load_err(&ex, &s);
    assert!(e.contains("component `attack`") && !e.contains("no_such_controller"), "{e}");

    // A wrong connector name in a connection (declared nowhere, not in the FMU).
    let mut s = reference_ssd();
    s.connections[0].end_connector = "tx[1].omegaa".into();
    let e = load_err(&ex, &s);
    assert!(e.contains("connection plant.dg[1].omega -> attack.tx[1].omegaa"), "{e}");
    assert!(e.contains("has no connector `tx[1].omegaa`") && e.contains("did you mean `tx[1].omega`"), "{e}");

    // A connector the FMU does not have.
    let mut s = reference_ssd();
    s.components[0].connectors.push(Connector { name: "dg[9].omega".into(), kind: "output".into(), var_type: None });
    let e = load_err(&ex, &s);
    assert!(e.contains("component `plant`, connector `dg[9].omega`") && e.contains("no variable"), "{e}");

    // A type mismatch: a Boolean alarm into a Real set-point.
    let mut s = reference_ssd();
    let c = find_conn(&mut s, "dg[1].omega_n");
    c.start_connector = "rx[1,2].alarm".into();
    let e = load_err(&ex, &s);
    assert!(e.contains("connection controller.rx[1,2].alarm -> plant.dg[1].omega_n"), "{e}");
    assert!(e.contains("type mismatch") && e.contains("Boolean") && e.contains("Real"), "{e}");

    // Input to input.
    let mut s = reference_ssd();
    let c = find_conn(&mut s, "dg[1].omega_n");
    c.start_element = "attack".into();
    c.start_connector = "tx[1].omega".into();
    let e = load_err(&ex, &s);
    assert!(e.contains("attack.tx[1].omega -> plant.dg[1].omega_n") && e.contains("not an output"), "{e}");

    // An unknown component.
    let mut s = reference_ssd();
    s.connections[0].start_element = "plnat".into();
    let e = load_err(&ex, &s);
    assert!(e.contains("there is no component `plnat`"), "{e}");

    // A connector whose kind does not match the causality.
    let mut s = reference_ssd();
    s.components[0].connectors.iter_mut().find(|k| k.name == "dg[1].omega_n").unwrap().kind = "output".into();
    let e = load_err(&ex, &s);
    assert!(e.contains("connector `dg[1].omega_n`") && e.contains("causality `input`"), "{e}");

    // A parameter binding on an output.
    let mut s = reference_ssd();
    s.components[0].parameters.push(Parameter { name: "dg[1].P".into(), value: ParamValue::Real(1.0) });
    let e = load_err(&ex, &s);
    assert!(e.contains("parameter binding `dg[1].P`") && e.contains("cannot be set before initialization"), "{e}");
}

#[test]
fn unsafe_ssp_archives_are_refused_without_writing_outside() {
    let dir = tempfile::tempdir().unwrap();
    let marker = format!("mgfmu-evil-{}.txt", std::process::id());
    for name in [format!("../{marker}"), format!("/tmp/{marker}"), format!("resources/../../{marker}")] {
        let path = dir.path().join("evil.ssp");
        let entries = vec![(ssp::SSD_FILE.to_string(), b"<x/>".to_vec()), (name.clone(), b"gotcha".to_vec())];
        mgfmu_package::write_zip(&path, &entries).unwrap();
        let e = match mgfmu_master::system::load(&path) {
            Ok(_) => panic!("loaded"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains("refusing to unpack"), "{name}: {e}");
        assert!(!std::env::temp_dir().join(&marker).exists(), "{name} was written outside the unpack folder");
    }
}

/// The run's rows are in the outcome's recorder; no progress to show.
struct NoProgress;

impl Observer for NoProgress {
    fn row(&mut self, _t: f64, _values: &[f64]) -> Result<(), ObserverError> {
        Ok(())
    }
}

fn run(ssp: &Path, scenario: &Scenario, opts: &RunOptions) -> Result<Outcome, MasterError> {
    mgfmu_master::run(ssp, scenario, opts, &mut NoProgress, &mut NoHooks)
}

/// `load_for_run` instantiates each FMU while the others still open (on
/// the loading thread); the run uses those instances and nothing else
/// changes: the same rows as `load` + `run_checked`, the same errors.
#[test]
fn a_system_loaded_for_a_run_is_instantiated_once_while_it_loads() {
    use mgfmu_master::system::{load_for_run, InstanceOptions};
    let ex = export_reference();
    let names = std::sync::Arc::new(std::sync::Mutex::new(Vec::<String>::new()));
    let sink = std::sync::Arc::clone(&names);
    let on_register = Box::new(move |_: u64, _: usize, name: &str| sink.lock().unwrap().push(name.to_string()));
    let recorder = std::sync::Arc::new(mgfmu_import::CallRecorder::new(Some(on_register)));
    let made_with = InstanceOptions { logging_on: false, recorder: Some(std::sync::Arc::clone(&recorder)) };
    let registered = || {
        let mut n = names.lock().unwrap().clone();
        n.sort();
        n
    };
    let (checked, instances) = load_for_run(&ex.ssp, &made_with).expect("load for a run");
    assert_eq!(registered(), ["attack", "controller", "plant"], "each instantiated while loading");
    let opts = RunOptions { stop: Some(0.2), ..Default::default() };
    let run_loaded = |checked, instances, opts: &RunOptions| {
        let rec = Some(std::sync::Arc::clone(&recorder));
        mgfmu_master::run_loaded(checked, instances, &Scenario::default(), opts, &mut NoProgress, &mut NoHooks, rec)
    };
    let loaded = run_loaded(&checked, instances, &opts).expect("run");
    assert_eq!(names.lock().unwrap().len(), 3, "the run used the instances made while loading");
    let plain = run(&ex.ssp, &Scenario::default(), &opts).expect("run");
    assert_eq!(loaded.recorder.data, plain.recorder.data, "the same rows as load + run_checked");

    // Made with other options (loggingOn): not used, made again for the run.
    let (checked, instances) = load_for_run(&ex.ssp, &made_with).expect("load for a run");
    assert_eq!(names.lock().unwrap().len(), 6);
    let logging = RunOptions { fmu_logging: true, ..opts.clone() };
    let again = run_loaded(&checked, instances, &logging).expect("run");
    assert_eq!(names.lock().unwrap().len(), 9, "instantiated again with loggingOn");
    assert_eq!(again.recorder.data, plain.recorder.data);

    // A second component of one FMU: the prefetched FMU is instantiated for
    // the first while loading, the second when the run starts.
    let mut ssd = reference_ssd();
    let attack = ssd.components.iter().find(|c| c.name == "attack").unwrap().clone();
    ssd.components.push(mgfmu_import::ssp::ComponentDef { name: "attack2".into(), ..attack });
    let dir = folder_system(&ex, &ssd);
    names.lock().unwrap().clear();
    let (checked, instances) = load_for_run(dir.path(), &made_with).expect("load for a run");
    assert_eq!(registered(), ["attack", "controller", "plant"]);
    let twice = run_loaded(&checked, instances, &opts).expect("run");
    assert_eq!(registered(), ["attack", "attack2", "controller", "plant"]);
    assert_eq!(twice.recorder.column("plant.dg[1].omega"), plain.recorder.column("plant.dg[1].omega"));

    // A system that does not check: the error load gives.
    let mut ssd = reference_ssd();
    find_conn(&mut ssd, "dg[1].omega_n").start_connector = "dg[1].nonexistent".into();
    let dir = folder_system(&ex, &ssd);
    let err = load_for_run(dir.path(), &made_with).err().expect("the broken system loaded");
    let plain_err = mgfmu_master::system::load(dir.path()).err().expect("the broken system loaded");
    assert_eq!(err.to_string(), plain_err.to_string());
    assert!(err.to_string().contains("has no connector `dg[1].nonexistent`"), "{err}");
}

#[test]
fn reference_system_runs_and_writes_every_output() {
    let ex = export_reference();
    let csv = ex.dir.path().join("out/results.csv");
    let opts = RunOptions { stop: Some(0.5), results: Some(csv.clone()), ..Default::default() };
    let out = run(&ex.ssp, &Scenario::default(), &opts).expect("run");
    assert_eq!(out.settings.step, 1e-3, "the step comes from the SSP's osp annotation");
    assert_eq!(out.stats.steps, 500);
    // Each component's time inside fmi2DoStep, named, adding up to the total.
    let by: Vec<&str> = out.stats.in_do_step_by_component.iter().map(|(name, _)| name.as_str()).collect();
    assert_eq!(by.len(), 3, "{by:?}");
    assert!(["plant", "attack", "controller"].iter().all(|c| by.contains(c)), "{by:?}");
    let sum: f64 = out.stats.in_do_step_by_component.iter().map(|(_, d)| d.as_secs_f64()).sum();
    let total = out.stats.in_do_step.as_secs_f64();
    assert!(total > 0.0 && (sum - total).abs() <= 1e-6 + 1e-9 * total, "{sum} against {total}");
    assert!(out.stats.in_do_step_by_component.iter().all(|(_, d)| !d.is_zero() && *d <= out.stats.wall));
    let back = read_csv(&csv).unwrap();
    assert_eq!(back.rows(), 501);
    assert_eq!(back.time[0], 0.0);
    assert_eq!(*back.time.last().unwrap(), 0.5);
    assert_eq!(back.data, out.recorder.data, "the CSV holds the values exactly");
    for name in
        ["plant.dg[1].omega", "attack.rx[1,4].omega", "controller.rx[1,4].omega_hat", "controller.dg[4].omega_n"]
    {
        let col = back.column(name).unwrap_or_else(|| panic!("no column {name}"));
        assert!(col.iter().all(|v| v.is_finite()), "{name}");
    }
    // No attack: what DG1 receives from DG4 is DG4's frequency, exactly (Gauss-Seidel:
    // the attack steps after the plant, with its outputs at t + h).
    let rx = back.column("attack.rx[1,4].omega").unwrap();
    let w4 = back.column("plant.dg[4].omega").unwrap();
    assert_eq!(rx, w4);

    // RunOptions::memory: the file keeps every column, memory the ones asked for.
    let kept = vec!["plant.dg[*].omega".to_string(), "controller.dg[4].omega_n".to_string()];
    let opts = RunOptions { memory: Some(kept), ..opts.clone() };
    let some = run(&ex.ssp, &Scenario::default(), &opts).expect("run");
    let expected: Vec<String> = back
        .names
        .iter()
        .filter(|n| (n.starts_with("plant.dg[") && n.ends_with("].omega")) || *n == "controller.dg[4].omega_n")
        .cloned()
        .collect();
    assert_eq!(expected.len(), 5);
    assert_eq!(some.recorder.names, expected, "memory keeps the matching columns, in column order");
    for name in &expected {
        assert_eq!(some.recorder.column(name), back.column(name), "{name}");
    }
    assert_eq!(some.recorder.time, back.time);
    assert_eq!(read_csv(&csv).unwrap().data, back.data, "the file still holds every column");
    let none = run(&ex.ssp, &Scenario::default(), &RunOptions { memory: Some(Vec::new()), ..opts.clone() }).unwrap();
    assert!(none.recorder.names.is_empty() && none.recorder.rows() == 501);

    // --outputs selects; a pattern that matches nothing is an error.
    let opts = RunOptions {
        stop: Some(0.1),
        outputs: vec!["plant.dg[*].omega".into(), "rx[1,4].omega_hat".into()],
        ..Default::default()
    };
    let out = run(&ex.ssp, &Scenario::default(), &opts).unwrap();
    assert_eq!(out.recorder.names.len(), 5, "{:?}", out.recorder.names);
    let opts = RunOptions { stop: Some(0.1), outputs: vec!["plant.nothing*".into()], ..Default::default() };
    let e = run(&ex.ssp, &Scenario::default(), &opts).err().unwrap().to_string();
    assert!(e.contains("`plant.nothing*` matches no variable"), "{e}");
}

/// Two attack FMUs in a chain: a1 (its LTI attack on rx[2,1] on) feeds a2
/// (no attack, so rx[2,1] = tx[1]). Gauss-Seidel hands a2 the output of
/// a1 at t + h, Jacobi the one at t: a2's output equals a1's at the same
/// row, or one row later.
#[test]
fn gauss_seidel_and_jacobi_differ_by_exactly_one_step_on_a_chain() {
    let (dir, fmus) = testkit::export(&[Kind::Attack]);
    let source = fmus[0].file_name().unwrap().to_string_lossy().into_owned();
    let params = |on: bool| {
        vec![
            Parameter { name: "lti.omega.on[1]".into(), value: ParamValue::Boolean(on) },
            Parameter { name: "lti.omega.t_start".into(), value: ParamValue::Real(0.05) },
            Parameter { name: "lti.omega.d0[1]".into(), value: ParamValue::Real(4.5) },
        ]
    };
    let conn = |name: &str, kind: &str| Connector { name: name.into(), kind: kind.into(), var_type: None };
    let ssd = Ssd {
        name: "chain".into(),
        system_name: "chain".into(),
        components: vec![
            ssp::ComponentDef {
                name: "a1".into(),
                source: source.clone(),
                connectors: vec![conn("rx[2,1].omega", "output")],
                parameters: params(true),
            },
            ssp::ComponentDef {
                name: "a2".into(),
                source,
                connectors: vec![conn("tx[1].omega", "input"), conn("rx[2,1].omega", "output")],
                parameters: params(false),
            },
        ],
        connections: vec![ConnectionDef {
            start_element: "a1".into(),
            start_connector: "rx[2,1].omega".into(),
            end_element: "a2".into(),
            end_connector: "tx[1].omega".into(),
        }],
        experiment: ssp::Experiment { start: Some(0.0), stop: Some(0.5), step: Some(0.01) },
    };
    std::fs::write(dir.path().join(ssp::SSD_FILE), ssp::write_ssd(&ssd)).unwrap();
    let opts = |algorithm| RunOptions { algorithm, outputs: vec!["rx[2,1].omega".into()], ..Default::default() };
    let gs = run(dir.path(), &Scenario::default(), &opts(AlgorithmKind::GaussSeidel)).unwrap().recorder;
    let ja = run(dir.path(), &Scenario::default(), &opts(AlgorithmKind::Jacobi)).unwrap().recorder;
    let (a1_gs, a2_gs) = (gs.column("a1.rx[2,1].omega").unwrap(), gs.column("a2.rx[2,1].omega").unwrap());
    let (a1_ja, a2_ja) = (ja.column("a1.rx[2,1].omega").unwrap(), ja.column("a2.rx[2,1].omega").unwrap());
    assert_eq!(a1_gs, a1_ja, "a1 has no inputs: both algorithms give the same");
    // The attack really moves the signal, so the comparison means something.
    let spread =
        a1_gs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - a1_gs.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread > 1.0, "a1's attack did not act (spread {spread})");
    assert_eq!(a2_gs, a1_gs, "Gauss-Seidel: a2 sees a1 at t + h");
    assert_eq!(a2_ja[0], a1_ja[0], "both: the inputs are exchanged in initialization mode");
    assert_eq!(&a2_ja[1..], &a1_ja[..a1_ja.len() - 1], "Jacobi: a2 sees a1 at t");
}

#[test]
fn scenario_events_are_checked_before_the_run() {
    let ex = export_reference();
    let opts = RunOptions { stop: Some(0.1), ..Default::default() };
    let cases = [
        ("time = 0.05\nset = \"plant.load[9].scale\"\nvalue = 1.0", "has no variable `load[9].scale`"),
        ("time = 0.05\nset = \"plnt.load[2].scale\"\nvalue = 1.0", "no component of that name"),
        (
            "time = 0.05\nset = \"plant.dg[1].omega_n\"\nvalue = 300.0",
            "fed by the connection controller.dg[1].omega_n -> plant.dg[1].omega_n",
        ),
        ("time = 0.05\nset = \"plant.dg[1].P\"\nvalue = 1.0", "only inputs and tunable parameters"),
    ];
    for (event, expected) in cases {
        let s = Scenario::from_toml(&format!("[[event]]\n{event}\n"), "s.toml").unwrap();
        let e = run(&ex.ssp, &s, &opts).err().expect("accepted").to_string();
        assert!(e.contains(expected) && e.contains("t = 0.05 s"), "{event}: {e}");
    }
}

/// `[parameters]` and `--set` are start values: the same rows as an event
/// at the start time; `--set` wins over the scenario; bad ones are refused
/// before the run with where they came from.
#[test]
fn parameters_and_set_are_start_values_and_checked() {
    use mgfmu_master::scenario::EventValue;
    let ex = export_reference();
    let opts = RunOptions { stop: Some(0.05), outputs: vec!["plant.dg[*].P".into()], ..Default::default() };
    let with_event =
        Scenario::from_toml("[[event]]\ntime = 0.0\nset = \"plant.load[2].scale\"\nvalue = 1.5\n", "e.toml").unwrap();
    let with_parameter = Scenario::from_toml("[parameters]\n\"plant.load[2].scale\" = 1.5\n", "p.toml").unwrap();
    let a = run(&ex.ssp, &with_event, &opts).unwrap().recorder;
    let b = run(&ex.ssp, &with_parameter, &opts).unwrap().recorder;
    assert_eq!(a.data, b.data, "a parameter is an event at the start time");
    let plain = run(&ex.ssp, &Scenario::default(), &opts).unwrap().recorder;
    assert_ne!(plain.data, a.data, "the load step changes the powers");
    let set = vec![("plant.load[2].scale".to_string(), EventValue::Real(1.0))];
    let overridden = run(&ex.ssp, &with_parameter, &RunOptions { set, ..opts.clone() }).unwrap().recorder;
    assert_eq!(overridden.data, plain.data, "--set wins over [parameters]");

    let bad = Scenario::from_toml("name = \"s\"\n[parameters]\n\"plant.load[9].scale\" = 1.0\n", "s.toml").unwrap();
    let e = run(&ex.ssp, &bad, &opts).err().expect("accepted").to_string();
    assert!(
        e.contains("scenario `s` (s.toml, line 3, [parameters]): cannot set `plant.load[9].scale`")
            && e.contains("has no variable `load[9].scale`"),
        "{e}"
    );
    for (target, value, expected) in [
        ("controller.aux_layer", EventValue::Int(2), "Boolean; the value must be true or false"),
        ("plant.dg[1].P", EventValue::Real(1.0), "cannot be set before initialization"),
        ("plnt.fidelity", EventValue::Int(2), "no component of that name"),
    ] {
        let opts = RunOptions { set: vec![(target.to_string(), value.clone())], ..opts.clone() };
        let e = run(&ex.ssp, &Scenario::default(), &opts).err().expect("accepted").to_string();
        assert!(e.contains(&format!("--set {target}={value}")) && e.contains(expected), "{e}");
    }
}

fn case(ex: &Exported, name: &str, edit: impl Fn(&mut Scenario)) -> Outcome {
    let mut s = Scenario::built_in(name).unwrap();
    edit(&mut s);
    let opts = RunOptions {
        outputs: vec!["controller.rx[*].alarm".into(), "controller.rx[*].isolated".into(), "plant.dg[*].omega".into()],
        ..Default::default()
    };
    run(&ex.ssp, &s, &opts).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn alarmed(rec: &Recorder) -> Vec<String> {
    rec.matching("controller.rx[*].alarm")
        .into_iter()
        .filter(|(_, d)| d.iter().any(|&v| v > 0.5))
        .map(|(n, _)| n.to_string())
        .collect()
}

/// The paper's detection case (Section VI-B): only link 4->1 attacked, so
/// only rx[1,4] alarms, from t = 10 s; with no attack and the same load
/// steps, nothing alarms.
#[test]
fn case4_only_rx14_alarms_and_load_steps_alone_raise_none() {
    let ex = export_reference();
    let out = case(&ex, "case4-detection", |_| {});
    assert_eq!(alarmed(&out.recorder), ["controller.rx[1,4].alarm"]);
    let alarm = out.recorder.column("controller.rx[1,4].alarm").unwrap();
    let first = out.recorder.time[alarm.iter().position(|&v| v > 0.5).unwrap()];
    assert!((10.0..10.5).contains(&first), "alarm at {first} s");

    let out = case(&ex, "case4-detection", |s| s.parameters.retain(|target, _| !target.starts_with("attack.")));
    assert_eq!(alarmed(&out.recorder), Vec::<String>::new(), "load steps alone must not alarm");
}
