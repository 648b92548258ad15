//! The 1 + beta^2 law, on the co-simulation rather than on paper: the
//! auxiliary layer divides the offset of any attack that settles to a
//! constant by 1 + beta^2 (README, "The 1 + beta^2 law").
//!
//! The two reverse-engineered bias scenarios run by name through `mgfmu run`
//! on the exported reference SSP; the settled common-frequency offsets are
//! read from their results.csv.

use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::path::Path;
use std::process::Command;

const OMEGA_STAR: f64 = 314.0;
const BETA: f64 = 2.0;

/// Runs a built-in scenario and returns the mean DG frequency (rad/s) over
/// each of the given time windows.
fn mean_frequency(ssp: &Path, scenario: &str, out: &Path, windows: &[(f64, f64)]) -> Vec<f64> {
    let dir = out.join(scenario);
    let run = Command::new(env!("CARGO_BIN_EXE_mgfmu"))
        .arg("run")
        .arg(ssp)
        .args(["--scenario", scenario, "--no-plots", "--out"])
        .arg(&dir)
        .output()
        .expect("run mgfmu run");
    assert!(run.status.success(), "mgfmu run {scenario} failed:\n{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(dir.join("results.csv")).expect("results.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let omega: Vec<usize> =
        (0..header.len()).filter(|&i| header[i].starts_with("plant.dg[") && header[i].ends_with("].omega")).collect();
    assert_eq!(omega.len(), 4, "{scenario}: the four DG frequencies are recorded");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap_or(f64::NAN)).collect()).collect();
    windows
        .iter()
        .map(|&(from, to)| {
            let picked: Vec<f64> = rows
                .iter()
                .filter(|r| r[0] >= from && r[0] <= to)
                .map(|r| omega.iter().map(|&i| r[i]).sum::<f64>() / omega.len() as f64)
                .collect();
            assert!(picked.len() > 100, "{scenario}: {} rows in [{from}, {to}] s", picked.len());
            picked.iter().sum::<f64>() / picked.len() as f64
        })
        .collect()
}

#[test]
fn the_auxiliary_layer_divides_a_settled_attack_offset_by_one_plus_beta_squared() {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).expect("reference.ssp");
    // The frequency bias alone (settled before 30 s), then with the power bias.
    let windows = [(28.0, 30.0), (48.0, 50.0)];
    let without = mean_frequency(&ssp, "case1-bias-no-aux", dir.path(), &windows);
    let with = mean_frequency(&ssp, "case2-bias-aux", dir.path(), &windows);
    // What the law says without Pi (g_1 = c_omega = c_P = 1): the sum of the
    // link biases, 4 x -4.75 and then 4 x (-4.75 + 0.75) rad/s.
    for ((&w, &p), law) in without.iter().zip(&with).zip([-19.0, -16.0]) {
        let (offset_without, offset_with) = (w - OMEGA_STAR, p - OMEGA_STAR);
        assert!(
            ((offset_without - law) / law).abs() < 0.02,
            "without Pi the offset {offset_without} rad/s is the sum of the biases {law} rad/s"
        );
        let ratio = offset_without / offset_with;
        let expected = 1.0 + BETA * BETA;
        assert!(
            ((ratio - expected) / expected).abs() < 0.02,
            "offset without Pi {offset_without} rad/s / with Pi {offset_with} rad/s = {ratio}, law {expected}"
        );
    }
}
