//! `mgfmu sweep` on the exported reference system: one row per run in run
//! order whatever the thread count, shards that partition the sweep, the
//! LTI attack resolved to its link's component, detection on the attacked
//! link only.

mod common;

use mgfmu::bench::sweep::{in_shard, run_sweep, SweepFile};
use mgfmu::master::reference;
use mgfmu::models::Kind;
use mgfmu::system::System;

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

#[test]
fn a_sweep_runs_every_scenario_in_order_on_any_thread_count_and_splits_into_shards() {
    let (dir, _) = common::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("reference.ssp");
    let file = SweepFile::from_toml(SWEEP, "test").unwrap();
    let specs = file.runs();
    assert_eq!(specs.len(), 4);

    let mut one = Vec::new();
    let o = run_sweep(&ssp, &file, &specs, 1, &mut one, false).unwrap();
    assert_eq!((o.runs, o.failed), (4, 0));
    let mut two = Vec::new();
    run_sweep(&ssp, &file, &specs, 2, &mut two, false).unwrap();
    let (r1, r2) = (rows(&one), rows(&two));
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

    // Shards 1/2 and 2/2 together are the whole sweep, each run once.
    let mut merged = Vec::new();
    for k in 1..=2 {
        let part: Vec<_> = specs.iter().filter(|r| in_shard(r.index, (k, 2))).cloned().collect();
        let mut csv = Vec::new();
        run_sweep(&ssp, &file, &part, 2, &mut csv, false).unwrap();
        merged.extend(rows(&csv));
    }
    merged.sort_by_key(|r| r[0].parse::<usize>().unwrap());
    assert_eq!(strip(&merged), strip(&r1));
}

#[test]
fn an_lti_attack_on_a_link_without_a_component_fails_that_run_only() {
    let (dir, _) = common::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("reference.ssp");
    // The reference LTI attack has components on 1->2, 2->3, 3->4, 4->1 only.
    let file = SweepFile::from_toml(&SWEEP.replace("\"2->3\"", "\"1->4\"").replace("stop = 3.0", "stop = 1.5"), "test").unwrap();
    let mut csv = Vec::new();
    let o = run_sweep(&ssp, &file, &file.runs(), 2, &mut csv, false).unwrap();
    assert_eq!((o.runs, o.failed), (4, 1));
    let r = rows(&csv);
    let bad: Vec<_> = r.iter().filter(|row| row[12] != "\"\"").collect();
    assert_eq!(bad.len(), 1);
    assert_eq!((bad[0][2].as_str(), bad[0][4].as_str()), ("lti", "1->4"));
    assert!(bad[0][12].contains("no component on link 1->4"), "{:?}", bad[0]);
}
