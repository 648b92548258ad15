//! Malformed configuration gets an error naming the file, the line and the
//! field: the system file (TOML), scenarios (TOML) and SSP system
//! structures (XML: syntax, attribute values, and the checks against the
//! FMUs). Expected lines are found in the broken text, not hard-coded.

use mgfmu_import::ssp;
use mgfmu_master::observer::Recorder;
use mgfmu_master::scenario::Scenario;
use mgfmu_master::NoHooks;
use mgfmu_package::reference;
use mgfmu_system::{Kind, System, REFERENCE_TOML};
use mgfmu_testkit as testkit;
use std::path::Path;

/// 1-based line of the first line containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("no `{needle}` in the text")) + 1
}

fn system_error(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    System::from_file(&p).err().unwrap_or_else(|| panic!("{name} was accepted")).to_string()
}

#[test]
fn system_file_errors_name_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "type.toml",
            REFERENCE_TOML.replace("beta = 2.0", "beta = \"two\""),
            "beta = \"two\"",
            "controller.beta",
            "invalid type",
        ),
        (
            "syntax.toml",
            REFERENCE_TOML.replace("v_ref = 338.8", "v_ref = 338.8.1"),
            "v_ref = 338.8.1",
            "electrical.v_ref",
            "invalid",
        ),
        (
            "unknown.toml",
            REFERENCE_TOML.replace("c_p = 1.0", "c_p = 1.0\ngamma = 3"),
            "gamma = 3",
            "controller.gamma",
            "unknown field `gamma`",
        ),
        (
            "dg.toml",
            REFERENCE_TOML.replacen("m_p = 3e-3", "m_p = \"fast\"", 2).replacen("m_p = \"fast\"", "m_p = 3e-3", 1),
            "m_p = \"fast\"",
            "electrical.dg[3].m_p",
            "invalid type",
        ),
        // Checks after parsing name their field too.
        (
            "pinning.toml",
            REFERENCE_TOML.replace("pinning = [1.0, 0.0, 0.0, 0.0]", "pinning = [1.0, 0.0, 0.0]"),
            "pinning = [1.0, 0.0, 0.0]",
            "communication.pinning",
            "3 entries for 4 DGs",
        ),
        (
            "edges.toml",
            REFERENCE_TOML
                .replace("edges = [[1, 2], [2, 3], [3, 4], [4, 1]]", "edges = [[1, 2], [2, 3], [3, 4], [4, 7]]"),
            "[4, 7]",
            "communication.edges[3]",
            "outside 1..=4",
        ),
    ];
    for (name, text, at, field, what) in cases {
        let e = system_error(dir.path(), name, &text);
        let line = line_of(&text, at);
        assert!(e.contains(name), "{name}: no file in: {e}");
        assert!(e.contains(&format!("line {line}")), "{name}: no `line {line}` in: {e}");
        assert!(e.contains(&format!("field `{field}`")), "{name}: no field `{field}` in: {e}");
        assert!(e.contains(what), "{name}: no `{what}` in: {e}");
    }
    // What the user sees, with exit code 1.
    let p = dir.path().join("type.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .args(["bounds", "--beta", "2", "--d-omega", "1", "--d-p", "1", "--system"])
        .arg(&p)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("type.toml: line ") && err.contains("field `controller.beta`"), "{err}");
}

#[test]
fn scenario_errors_name_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let base =
        "name = \"s\"\n[experiment]\nstop = 1.0\n\n[[event]]\ntime = 0.5\nset = \"plant.load[2].scale\"\nvalue = 1.5\n";
    let cases = [
        (base.replace("time = 0.5", "time = \"soon\""), "time = \"soon\"", "event[0].time", "invalid type"),
        (base.replace("value = 1.5", "valu = 1.5"), "valu = 1.5", "event[0].valu", "unknown field `valu`"),
        (base.replace("stop = 1.0", "stop = 1.0.0"), "stop = 1.0.0", "experiment.stop", "invalid"),
        (base.replace("[experiment]", "[experimnt]"), "[experimnt]", "experimnt", "unknown field `experimnt`"),
    ];
    for (k, (text, at, field, what)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("s{k}.toml"));
        std::fs::write(&p, text).unwrap();
        let e = Scenario::from_file(&p).err().unwrap_or_else(|| panic!("case {k} accepted")).to_string();
        let line = line_of(text, at);
        assert!(e.contains(&format!("s{k}.toml")) && e.contains(&format!("line {line}")), "{e}");
        assert!(e.contains(&format!("field `{field}`")) && e.contains(what), "{e}");
    }

    // An event the system cannot take, found only against the FMUs: the
    // message names the file, the line of its `set`, the field and the variable.
    let (fmus, _) = testkit::export(&Kind::ALL);
    let ssp_path = reference::write_ssp(&System::reference(), fmus.path()).unwrap();
    let text = format!("{base}\n[[event]]\ntime = 0.7\nset = \"plant.load[9].scale\"\nvalue = 1.0\n");
    let p = dir.path().join("bad-target.toml");
    std::fs::write(&p, &text).unwrap();
    let scenario = Scenario::from_file(&p).unwrap();
    let opts = mgfmu_master::RunOptions { stop: Some(0.01), ..Default::default() };
    let e = // The rows stay in the outcome (none are expected); no progress shown.
    match mgfmu_master::run(&ssp_path, &scenario, &opts, &mut Recorder::default(), &mut NoHooks) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    let line = line_of(&text, "load[9]");
    assert!(e.contains("bad-target.toml") && e.contains(&format!("line {line}, field `set`")), "{e}");
    assert!(e.contains("has no variable `load[9].scale`"), "{e}");
}

#[test]
fn ssp_errors_name_file_line_and_field() {
    let (fmus, _) = testkit::export(&Kind::ALL);
    let good = ssp::write_ssd(&reference::reference_ssd(&System::reference(), 0.05).unwrap());
    let load = |text: &str| -> String {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("resources")).unwrap();
        for kind in Kind::ALL {
            let f = reference::fmu_file(kind);
            std::fs::copy(fmus.path().join(&f), dir.path().join("resources").join(&f)).unwrap();
        }
        std::fs::write(dir.path().join(ssp::SSD_FILE), text).unwrap();
        match mgfmu_master::system::load(dir.path()) {
            Ok(_) => panic!("accepted"),
            Err(e) => e.to_string(),
        }
    };
    let check = |text: &str, at: &str, expect: &[&str]| {
        let e = load(text);
        let line = line_of(text, at);
        assert!(e.contains("SystemStructure.ssd") && e.contains(&format!("line {line}")), "no file/line {line}: {e}");
        for x in expect {
            assert!(e.contains(x), "no `{x}` in: {e}");
        }
    };
    // XML syntax, an attribute value, a missing attribute.
    // An unclosed element is reported where the parser finds the mismatch.
    let broken = good.replacen("<ssd:Connections>", "<ssd:Connections><oops>", 1);
    check(&broken, "</ssd:Connections>", &["malformed XML", "expected `</oops>`"]);
    let broken = good.replace("stopTime=\"0.05\"", "stopTime=\"soon\"");
    check(&broken, "stopTime=\"soon\"", &["stopTime = `soon` is not a number"]);
    let broken = good.replacen(" kind=\"input\"", "", 1);
    check(&broken, "<ssd:Connector name=", &["ssd:Connector without a kind"]);
    // Checks against the FMUs: a connection, a connector, a parameter binding.
    let broken = good.replacen("endConnector=\"tx[1].omega\"", "endConnector=\"tx[1].omegaa\"", 1);
    check(
        &broken,
        "tx[1].omegaa",
        &["connection plant.dg[1].omega -> attack.tx[1].omegaa", "did you mean `tx[1].omega`"],
    );
    let broken = good.replacen(
        "<ssd:Connector name=\"dg[1].omega_n\" kind=\"input\"",
        "<ssd:Connector name=\"dg[1].omega_n\" kind=\"output\"",
        1,
    );
    check(
        &broken,
        "name=\"dg[1].omega_n\" kind=\"output\"",
        &["component `plant`, connector `dg[1].omega_n`", "causality `input`"],
    );
    let mut with_param = reference::reference_ssd(&System::reference(), 0.05).unwrap();
    with_param.components[0]
        .parameters
        .push(ssp::Parameter { name: "solver.h_max_phasor".into(), value: ssp::ParamValue::Boolean(true) });
    let text = ssp::write_ssd(&with_param);
    check(
        &text,
        "<ssv:Parameter name=\"solver.h_max_phasor\"",
        &["parameter binding `solver.h_max_phasor`", "a Boolean value for a Real variable"],
    );
}

#[test]
fn generate_writes_a_system_file_that_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let generate = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_mgfmu")).arg("generate").args(args).output().unwrap()
    };
    let a = dir.path().join("sys/a.toml");
    let out = generate(&["--dgs", "12", "--seed", "3", "--out", a.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("12 DGs"));
    let system = System::from_file(&a).unwrap();
    assert_eq!(system.n_dg(), 12);
    // The same seed, the same file (here on stdout); another seed, another network.
    let again = generate(&["--dgs", "12", "--seed", "3"]);
    assert_eq!(again.stdout, std::fs::read(&a).unwrap());
    let other = generate(&["--dgs", "12", "--seed", "4"]);
    assert!(other.status.success());
    assert_ne!(other.stdout, again.stdout);
    let zero = generate(&["--dgs", "0"]);
    assert_eq!(zero.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&zero.stderr).contains("--dgs must be at least 1"));
}

#[test]
fn run_set_values_are_checked_and_named() {
    let (fmus, _) = testkit::export(&Kind::ALL);
    let ssp_path = reference::write_ssp(&System::reference(), fmus.path()).unwrap();
    let out_dir = tempfile::tempdir().unwrap();
    let run = |set: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_mgfmu"))
            .arg("run")
            .arg(&ssp_path)
            .args(["--stop", "0.01", "--quiet", "--no-plots", "--set", set, "--out"])
            .arg(out_dir.path())
            .output()
            .unwrap()
    };
    let out = run("plant.fidelty=2");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("--set plant.fidelty=2") && err.contains("has no variable `fidelty`"), "{err}");
    let out = run("plant.fidelity");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("component.variable=value"), "{err}");
    let out = run("plant.fidelity=1");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
