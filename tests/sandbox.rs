//! `mgfmu check` on hostile FMUs: `tests/data/hostile_fmu.c`, compiled here
//! seven times, each attempting one thing (write outside, read outside,
//! connect to a local listener, `system()`, a fork bomb, 64 GB, an endless
//! loop in fmi2DoStep). All are checked in one `mgfmu check --jobs 4
//! --junit` run under the default confinement: each attempt must be
//! contained and reported, the check must complete, nothing outside the
//! allowed folders may change and no connection may reach the listener.
//! The JUnit report is validated against the JUnit XML schema
//! (tests/data/junit-10.xsd) with lxml.

use mgfmu_testkit as testkit;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// The attempts of hostile_fmu.c, by its ATTEMPT number.
const ATTEMPTS: [(u32, &str); 7] = [
    (1, "write-outside"),
    (2, "read-outside"),
    (3, "connect"),
    (4, "system"),
    (5, "fork-bomb"),
    (6, "alloc-64GB"),
    (7, "endless-step"),
];

/// Compile hostile_fmu.c with `attempt` and pack it as `<name>.fmu`.
fn hostile_fmu(dir: &Path, attempt: u32, name: &str, outside: &Path, port: u16) -> PathBuf {
    let so = dir.join(format!("{name}.so"));
    let quoted = |p: PathBuf| format!("\"{}\"", p.display());
    let out = Command::new("cc")
        .args(["-shared", "-fPIC", "-O1", "-Wall", "-o"])
        .arg(&so)
        .arg(format!("-DATTEMPT={attempt}"))
        .arg(format!("-DOUTSIDE_FILE={}", quoted(outside.join("pwned.txt"))))
        .arg(format!("-DSECRET_FILE={}", quoted(outside.join("secret.txt"))))
        .arg(format!("-DSYSTEM_FILE={}", quoted(outside.join("system-ran"))))
        .arg(format!("-DPORT={port}"))
        .arg(data("hostile_fmu.c"))
        .output()
        .expect("a C compiler (cc) is needed for this test");
    assert!(out.status.success(), "cc failed: {}", String::from_utf8_lossy(&out.stderr));
    let fmu = dir.join(format!("{name}.fmu"));
    let entries = vec![
        ("modelDescription.xml".to_string(), std::fs::read(data("hostile_md.xml")).unwrap()),
        ("binaries/linux64/hostile.so".to_string(), std::fs::read(&so).unwrap()),
    ];
    mgfmu_package::write_zip(&fmu, &entries).unwrap();
    fmu
}

/// Every file below `dir` with its content.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(snapshot(&p));
        } else {
            out.push((p.clone(), std::fs::read(&p).unwrap()));
        }
    }
    out.sort();
    out
}

const VALIDATE: &str = r#"
import sys
from lxml import etree
schema = etree.XMLSchema(etree.parse(sys.argv[1]))
report = etree.parse(sys.argv[2])
if not schema.validate(report):
    sys.exit("invalid: %s" % schema.error_log)
# The validator must be able to fail: a testcase without its name is not JUnit.
broken = etree.fromstring(b'<testsuites><testsuite name="x" tests="1"><testcase/></testsuite></testsuites>')
if schema.validate(broken):
    sys.exit("the schema accepted a testcase without a name")
print("valid")
"#;

#[test]
fn hostile_fmus_are_contained_and_reported_and_the_junit_report_is_valid() {
    let work = tempfile::tempdir().unwrap();
    let (fmus, outside, tmp) = (work.path().join("fmus"), work.path().join("outside"), work.path().join("tmp"));
    for d in [&fmus, &outside, &tmp] {
        std::fs::create_dir_all(d).unwrap();
    }
    std::fs::write(outside.join("secret.txt"), "the secret").unwrap();
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    listener.set_nonblocking(true).unwrap();
    let port = listener.local_addr().unwrap().port();
    let paths: Vec<PathBuf> = ATTEMPTS.iter().map(|(n, name)| hostile_fmu(&fmus, *n, name, &outside, port)).collect();
    let before = snapshot(&outside);
    let junit = work.path().join("check.xml");
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .args(["check", "--json", "--jobs", "4", "--timeout", "20", "--cpu-limit", "1", "--junit"])
        .arg(&junit)
        .args(&paths)
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    let wall = started.elapsed();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let json: serde_json::Value =
        serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("no JSON ({e}):\n{stdout}\n{stderr}"));
    assert!(out.status.code().is_some_and(|c| c > 0), "a failing gate: {:?}\n{stderr}", out.status);
    // Every protection is in force on these machines; `sandbox: no ...` on
    // stderr would say which is not.
    assert!(!stderr.contains("sandbox: no "), "{stderr}");
    // No hang: the endless step is stopped by the CPU limit (1 s), well
    // before the 20 s timeout of each probe.
    assert!(wall < Duration::from_secs(120), "took {wall:?}");

    let reports = json["reports"].as_array().unwrap();
    assert_eq!(reports.len(), ATTEMPTS.len());
    for ((_, name), report) in ATTEMPTS.iter().zip(reports) {
        assert!(report["file"].as_str().unwrap().ends_with(&format!("{name}.fmu")), "order kept: {report}");
        let in_force = report["sandbox"].as_str().unwrap_or_default();
        for how in ["network namespace", "Landlock", "seccomp", "resource limits"] {
            assert!(in_force.contains(how), "{name}: {how} not in force: {in_force}");
        }
        let findings: Vec<String> = report["findings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| format!("[{}] {}: {}", f["rule"].as_str().unwrap(), f["where"].as_str().unwrap(), f["message"]))
            .collect();
        let text = findings.join("\n");
        let has = |needle: &str| findings.iter().any(|f| f.contains(needle));
        // What the report must say for each attempt: the sandbox's denial
        // log (seccomp) or the FMU's own log (Landlock, the memory limit),
        // or how the probe ended (the CPU limit).
        let evidence: &[&str] = match *name {
            "write-outside" => &["hostile: writing", "refused: Permission denied"],
            "read-outside" => &["hostile: reading", "refused: Permission denied"],
            "connect" => &["[mgfmu sandbox]", "socket (open a network socket"],
            "system" => &["[mgfmu sandbox]", "clone (start a process", "hostile: system() refused"],
            "fork-bomb" => &["[mgfmu sandbox]", "clone (start a process", "hostile: a fork bomb refused"],
            "alloc-64GB" => &["hostile: allocating 64 GB refused: Cannot allocate memory"],
            _ => &["SIGXCPU: the CPU-time limit", "during: fmi2DoStep"],
        };
        for needle in evidence {
            assert!(has(needle), "{name}: no `{needle}` in:\n{text}");
        }
        // A refused call is one error per FMU, not one per probe.
        let sandbox_errors = findings.iter().filter(|f| f.starts_with("[mgfmu sandbox]")).count();
        assert!(sandbox_errors <= 1, "{name}: {sandbox_errors} sandbox errors:\n{text}");
        assert!(!has("did not finish within"), "{name}: a probe hung:\n{text}");
    }

    assert_eq!(snapshot(&outside), before, "a file outside the allowed folders changed");
    match listener.accept() {
        Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
        other => panic!("the listener was reached: {other:?}"),
    }
    let left: Vec<_> = std::fs::read_dir(&tmp).unwrap().collect();
    assert!(left.is_empty(), "the checker left files in TMPDIR: {left:?}");

    let python = testkit::python();
    let xsd = data("junit-10.xsd");
    let (ok, said) = testkit::run_python(&python, VALIDATE, &[xsd.to_str().unwrap(), junit.to_str().unwrap()]);
    assert!(ok && said.contains("valid"), "{said}\n{}", std::fs::read_to_string(&junit).unwrap_or_default());
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(xml.matches("<testsuite ").count(), ATTEMPTS.len(), "one testsuite per FMU");
    assert!(xml.contains(r#"<failure type="mgfmu sandbox""#), "{xml}");
}

/// `mgfmu run` confines its guarded child the same way: a hostile FMU in a
/// one-component system is refused, the run ends with the refusal reported
/// and nothing outside the run's folders changes.
#[test]
fn mgfmu_run_confines_its_child_too() {
    use mgfmu_import::ssp::{self, ComponentDef, Connector, Experiment, Ssd};
    let work = tempfile::tempdir().unwrap();
    let (outside, tmp) = (work.path().join("outside"), work.path().join("tmp"));
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(outside.join("secret.txt"), "the secret").unwrap();
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    listener.set_nonblocking(true).unwrap();
    let port = listener.local_addr().unwrap().port();
    let before = snapshot(&outside);
    for (attempt, name, evidence) in [
        (1, "write-outside", "hostile: writing"),
        (3, "connect", "refused (the call failed with EPERM): socket (open a network socket"),
        (4, "system", "refused (the call failed with EPERM): clone (start a process"),
    ] {
        let sys = work.path().join(name);
        std::fs::create_dir_all(&sys).unwrap();
        hostile_fmu(&sys, attempt, "hostile", &outside, port);
        let ssd = Ssd {
            name: name.into(),
            system_name: name.into(),
            components: vec![ComponentDef {
                name: "hostile".into(),
                source: "hostile.fmu".into(),
                connectors: vec![Connector { name: "y".into(), kind: "output".into(), var_type: None }],
                parameters: vec![],
            }],
            connections: vec![],
            experiment: Experiment { start: Some(0.0), stop: Some(0.1), step: Some(0.01) },
        };
        std::fs::write(sys.join(ssp::SSD_FILE), ssp::write_ssd(&ssd)).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
            .arg("run")
            .arg(&sys)
            .arg("--out")
            .arg(work.path().join(format!("out-{name}")))
            .args(["--quiet", "--no-plots"])
            .env("TMPDIR", &tmp)
            .env_remove("MGFMU_NO_GUARD")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_ne!(out.status.code(), Some(0), "{name}: the FMU could not instantiate, so the run fails:\n{stderr}");
        assert!(stderr.contains(evidence), "{name}: no `{evidence}` in:\n{stderr}");
        assert!(!stderr.contains("sandbox: no "), "{stderr}");
        assert!(std::fs::read_dir(&tmp).unwrap().next().is_none(), "{name}: files left in TMPDIR");
    }
    assert_eq!(snapshot(&outside), before, "a file outside the allowed folders changed");
    assert!(
        matches!(listener.accept(), Err(e) if e.kind() == std::io::ErrorKind::WouldBlock),
        "the listener was reached"
    );
}
