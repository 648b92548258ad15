//! `mgfmu demo` reproduces the recorded results of the paper's four case
//! studies, and of the two reverse-engineered bias cases, in every sample.
//!
//! tests/data/demo holds the SHA-256 of each case's results.csv and of
//! summary.md, and every 5-s row of each results.csv as text. The four paper
//! cases' CSVs are as the single-crate mgfmu (commit ae610c0, the last before
//! the workspace split) wrote them; `summary-four-cases.md` is that commit's
//! whole summary.md, whose four case sections the demo must still write
//! verbatim. A refactor must leave every written digit as it was; a model
//! change that moves a result updates these files in the same commit, with
//! the reason (`scripts/demo-fixture` rewrites them).

use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::Command;

const CASES: [&str; 6] =
    ["case1-no-aux", "case2-aux", "case3-load-steps", "case4-detection", "case1-bias-no-aux", "case2-bias-aux"];

/// SHA-256 of the summary.md that commit ae610c0 wrote (its four cases).
const FOUR_CASE_SUMMARY_SHA256: &str = "696ab659e4f1abc9a83ff680e75f8cb275d474803359b01c5fc6665101367f06";

fn fixture() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/demo")
}

/// The rows of `written` whose time matches a fixture row must be the
/// fixture's, digit for digit; the first difference is named.
fn compare_rows(case: &str, written: &str, recorded: &str) {
    let mut recorded_lines = recorded.lines();
    let header = recorded_lines.next().expect("fixture header");
    let mut written_lines = written.lines();
    assert_eq!(written_lines.next(), Some(header), "{case}: the CSV columns changed");
    let columns: Vec<&str> = header.split(',').collect();
    let by_time: std::collections::HashMap<&str, &str> =
        written_lines.map(|l| (l.split(',').next().unwrap_or(""), l)).collect();
    for row in recorded_lines {
        let time = row.split(',').next().expect("time");
        let got = by_time.get(time).unwrap_or_else(|| panic!("{case}: no row at t = {time} s"));
        for ((name, want), have) in columns.iter().zip(row.split(',')).zip(got.split(',')) {
            assert_eq!(have, want, "{case}, t = {time} s, column {name}: written {have}, recorded {want}");
        }
    }
}

fn sha256(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn the_case_studies_reproduce_the_recorded_results_in_every_sample() {
    let out = tempfile::tempdir().expect("temp dir");
    let status = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .args(["demo", "--quiet", "--out"])
        .arg(out.path())
        .arg("--lib-dir")
        .arg(mgfmu_testkit::lib_dir())
        .output()
        .expect("run mgfmu demo");
    assert!(status.status.success(), "mgfmu demo failed:\n{}", String::from_utf8_lossy(&status.stderr));

    for case in CASES {
        let written = std::fs::read_to_string(out.path().join(case).join("results.csv")).expect("results.csv");
        let recorded = std::fs::read_to_string(fixture().join(format!("{case}.csv"))).expect("fixture rows");
        compare_rows(case, &written, &recorded);
    }
    let sums = std::fs::read_to_string(fixture().join("SHA256SUMS")).expect("SHA256SUMS");
    for line in sums.lines() {
        let (want, file) = line.split_once("  ").expect("`<sha256>  <file>` lines");
        assert_eq!(sha256(&out.path().join(file)), want, "{file} differs from the recorded run (the 5-s rows agree)");
    }

    let four = fixture().join("summary-four-cases.md");
    assert_eq!(sha256(&four), FOUR_CASE_SUMMARY_SHA256, "{} is not the recorded summary", four.display());
    let four = std::fs::read_to_string(four).expect("recorded summary");
    let sections = four.split_once("\n\n").expect("a title line").1;
    let summary = std::fs::read_to_string(out.path().join("summary.md")).expect("summary.md");
    let after_title = summary.split_once("\n\n").expect("a title line").1;
    assert!(after_title.starts_with(sections), "the four paper cases' sections of summary.md changed");
}

/// `mgfmu demo` runs in the guarded child as `run` does: Ctrl-C ends it
/// after the step in progress, says where, keeps every completed row, and
/// leaves its temporary folder empty.
#[test]
fn ctrl_c_stops_the_demo_after_the_step_in_progress_and_keeps_every_row() {
    use std::time::{Duration, Instant};
    let work = tempfile::tempdir().expect("temp dir");
    let (out, tmp) = (work.path().join("out"), work.path().join("tmp"));
    std::fs::create_dir(&tmp).expect("tmp");
    let child = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .args(["demo", "--quiet", "--out"])
        .arg(&out)
        .arg("--lib-dir")
        .arg(mgfmu_testkit::lib_dir())
        .env("TMPDIR", &tmp)
        .env_remove("MGFMU_NO_GUARD")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start mgfmu demo");
    let first = out.join(CASES[0]).join("results.csv");
    let start = Instant::now();
    while std::fs::read_to_string(&first).map(|t| t.lines().count()).unwrap_or(0) < 100 {
        assert!(start.elapsed() < Duration::from_secs(60), "the demo wrote no rows");
        std::thread::sleep(Duration::from_millis(10));
    }
    let ok = Command::new("kill").arg("-INT").arg(child.id().to_string()).status().expect("kill").success();
    assert!(ok, "kill -INT failed");
    let done = child.wait_with_output().expect("wait for mgfmu demo");
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted by SIGINT (Ctrl-C)") && err.contains("results.csv"), "{err}");
    // Whichever case was running: its CSV is complete to its last row.
    let interrupted = CASES
        .iter()
        .rev()
        .map(|c| out.join(c).join("results.csv"))
        .find(|p| p.is_file())
        .expect("a case's results.csv");
    let rows = mgfmu_master::observer::read_csv(&interrupted)
        .unwrap_or_else(|e| panic!("{} is not readable to its end: {e}", interrupted.display()))
        .rows();
    assert!(rows > 0 && err.contains(&format!("{rows} completed rows")), "{rows} rows; {err}");
    assert!(std::fs::read_dir(&tmp).expect("tmp").next().is_none(), "the guard left files in TMPDIR");
}

/// A demo runs its cases one after another in one guarded child, and every
/// case's rows go through the parent: a child killed outright (SIGKILL, no
/// handler runs) in the second case leaves that case's file complete to its
/// last handed-over row, as many rows as the report says.
#[test]
fn a_demo_child_killed_in_its_second_case_loses_no_completed_row() {
    use std::time::{Duration, Instant};
    let work = tempfile::tempdir().expect("temp dir");
    let out = work.path().join("out");
    let parent = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .args(["demo", "--quiet", "--out"])
        .arg(&out)
        .arg("--lib-dir")
        .arg(mgfmu_testkit::lib_dir())
        .env_remove("MGFMU_NO_GUARD")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start mgfmu demo");
    let second = out.join(CASES[1]).join("results.csv");
    let start = Instant::now();
    while std::fs::read_to_string(&second).map(|t| t.lines().count()).unwrap_or(0) < 100 {
        assert!(start.elapsed() < Duration::from_secs(120), "the demo's second case wrote no rows");
        std::thread::sleep(Duration::from_millis(5));
    }
    let children = format!("/proc/{0}/task/{0}/children", parent.id());
    let child = std::fs::read_to_string(&children).unwrap_or_else(|e| panic!("{children}: {e}"));
    let child = child.split_whitespace().next().expect("the guarded child is running").to_string();
    let ok = Command::new("kill").args(["-KILL", &child]).status().expect("kill").success();
    assert!(ok, "kill -KILL {child} failed");
    let done = parent.wait_with_output().expect("wait for mgfmu demo");
    let err = String::from_utf8_lossy(&done.stderr);
    assert!(!done.status.success() && err.contains("SIGKILL"), "{err}");
    let rows = mgfmu_master::observer::read_csv(&second)
        .unwrap_or_else(|e| panic!("{} is not readable to its end: {e}", second.display()))
        .rows();
    assert!(rows >= 100 && err.contains(&format!("{rows} rows")), "{rows} rows in {}; {err}", second.display());
    let first = mgfmu_master::observer::read_csv(&out.join(CASES[0]).join("results.csv")).expect("case 1").rows();
    assert_eq!(first, 5001, "the first case is complete");
}
