//! `mgfmu sweep` on the exported reference system: one row per run in run
//! order whatever the thread count, shards that partition the sweep, the
//! LTI attack resolved to its link's component, detection on the attacked
//! link only.
//!
//! The sweep runs through the binary (the root package has no library):
//! `--threads` and `--shard` are the CLI's, and the run and failure counts
//! are read from the line it prints when done.

use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::path::Path;
use std::process::Command;

const SWEEP: &str = r#"
stop = 3.0
step = 0.01
[parameters]
kind = ["bias", "lti"]
magnitude = [3.0]
link = ["4->1", "2->3"]
onset = [1.0]
"#;

fn rows(csv: &[u8]) -> Vec<Vec<String>> {
    String::from_utf8_lossy(csv).lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
}

/// What one `mgfmu sweep` did: the CSV it wrote and its (runs, failed).
struct Swept {
    csv: Vec<u8>,
    runs: usize,
    failed: usize,
}

/// `mgfmu sweep SSP --sweep SWEEP_FILE --threads N [--shard K/M] --quiet`
/// into a CSV in `dir` named after `label`.
fn sweep(
    ssp: &Path,
    sweep_file: &Path,
    threads: usize,
    shard: Option<(usize, usize)>,
    dir: &Path,
    label: &str,
) -> Swept {
    let out = dir.join(format!("{label}.csv"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mgfmu"));
    cmd.arg("sweep").arg(ssp).arg("--sweep").arg(sweep_file).arg("--out").arg(&out);
    cmd.args(["--threads", &threads.to_string(), "--quiet"]);
    if let Some((k, n)) = shard {
        cmd.args(["--shard", &format!("{k}/{n}")]);
    }
    let run = cmd.output().expect("run mgfmu sweep");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "mgfmu sweep {label} failed:\n{stdout}{stderr}");
    // "N runs (F failed) on T threads in ..."
    let count = |before: &str| -> usize {
        let at = stdout.find(before).unwrap_or_else(|| panic!("no `{before}` in: {stdout}"));
        let digits = stdout[..at].rsplit(|c: char| !c.is_ascii_digit()).next().unwrap_or_default();
        digits.parse().unwrap_or_else(|_| panic!("no count before `{before}` in: {stdout}"))
    };
    let (runs, failed) = (count(" runs ("), count(" failed)"));
    Swept { csv: std::fs::read(&out).expect("the sweep CSV"), runs, failed }
}

#[test]
fn a_sweep_runs_every_scenario_in_order_on_any_thread_count_and_splits_into_shards() {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("reference.ssp");
    let file = dir.path().join("sweep.toml");
    std::fs::write(&file, SWEEP).unwrap();

    let one = sweep(&ssp, &file, 1, None, dir.path(), "one");
    assert_eq!((one.runs, one.failed), (4, 0));
    let two = sweep(&ssp, &file, 2, None, dir.path(), "two");
    let (r1, r2) = (rows(&one.csv), rows(&two.csv));
    assert_eq!(r1.len(), 4);
    // Same rows apart from the wall time column.
    let strip = |r: &[Vec<String>]| r.iter().map(|row| [&row[..11], &row[12..]].concat()).collect::<Vec<_>>();
    assert_eq!(strip(&r1), strip(&r2), "the thread count changes nothing but the wall time");
    assert_eq!(r1.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(), ["0", "1", "2", "3"]);

    for row in &r1 {
        let (link, alarms, false_alarms, delay, err) = (&row[4], &row[7], &row[8], &row[9], &row[12]);
        assert_eq!(err, "\"\"", "run {} failed: {row:?}", row[0]);
        assert_eq!(alarms, "1", "only the attacked link {link} alarms: {row:?}");
        assert_eq!(false_alarms, "0", "{row:?}");
        let d: f64 = delay.parse().unwrap_or_else(|_| panic!("no detection on {link}: {row:?}"));
        assert!((0.0..0.5).contains(&d), "detection delay {d} s on {link}");
        let dev: f64 = row[6].parse().unwrap();
        assert!(dev > 0.0 && dev < 5.0, "max frequency deviation {dev}");
    }

    // Three shard processes, merged by `mgfmu sweep-merge` (given in the
    // wrong order), are the whole sweep, each run once, in run order.
    let mut parts = Vec::new();
    for k in 1..=3 {
        let part = sweep(&ssp, &file, 1, Some((k, 3)), dir.path(), &format!("shard{k}"));
        assert_eq!(part.runs, [2, 1, 1][k - 1], "shard {k}/3");
        parts.push(dir.path().join(format!("shard{k}.csv")));
    }
    let merged_csv = dir.path().join("merged.csv");
    let merge = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .arg("sweep-merge")
        .args([&parts[2], &parts[0], &parts[1]])
        .arg("--sweep")
        .arg(&file)
        .arg("--out")
        .arg(&merged_csv)
        .output()
        .expect("run mgfmu sweep-merge");
    assert!(merge.status.success(), "sweep-merge: {}", String::from_utf8_lossy(&merge.stderr));
    let merged = std::fs::read(&merged_csv).unwrap();
    assert_eq!(merged.split(|&b| b == b'\n').next(), one.csv.split(|&b| b == b'\n').next(), "the header");
    assert_eq!(strip(&rows(&merged)), strip(&r1));
    // A shard left out is an error naming its runs.
    let short = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .arg("sweep-merge")
        .args([&parts[0], &parts[1]])
        .arg("--sweep")
        .arg(&file)
        .arg("--out")
        .arg(dir.path().join("short.csv"))
        .output()
        .expect("run mgfmu sweep-merge");
    assert!(!short.status.success());
    assert!(String::from_utf8_lossy(&short.stderr).contains("runs 2"), "{}", String::from_utf8_lossy(&short.stderr));
}

#[test]
fn an_lti_attack_on_a_link_without_a_component_fails_that_run_only() {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("reference.ssp");
    // The reference LTI attack has components on 1->2, 2->3, 3->4, 4->1 only.
    let file = dir.path().join("sweep.toml");
    std::fs::write(&file, SWEEP.replace("\"2->3\"", "\"1->4\"").replace("stop = 3.0", "stop = 1.5")).unwrap();
    let o = sweep(&ssp, &file, 2, None, dir.path(), "lti");
    assert_eq!((o.runs, o.failed), (4, 1));
    let r = rows(&o.csv);
    let bad: Vec<_> = r.iter().filter(|row| row[12] != "\"\"").collect();
    assert_eq!(bad.len(), 1);
    assert_eq!((bad[0][2].as_str(), bad[0][4].as_str()), ("lti", "1->4"));
    assert!(bad[0][12].contains("no component on link 1->4"), "{:?}", bad[0]);
}
