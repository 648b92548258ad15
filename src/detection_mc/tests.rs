//! The detection Monte Carlo on a small scale, for CI: hand-picked cases
//! with a known answer, then a batch of random draws checked against
//! invariants. The full study (1000 runs) is
//! `cargo run --release -- detection-mc --runs 1000`, see docs/detection.md.

use super as detection_mc;
use super::{Attack, AttackKind, Config, Experiment, RunSpec, Signal, THRESHOLD};
use mgfmu_system::System;

fn config() -> Config {
    Config { runs: 16, horizon: 5.0, evasion_runs: 2, ..Config::default() }
}

fn attack(kind: AttackKind, receiver: usize, sender: usize, signal: Signal, ratio: f64, onset: f64) -> Attack {
    let links = System::reference().communication.directed_links();
    Attack {
        kind,
        link: links.iter().position(|&l| l == (receiver, sender)).expect("a directed link"),
        receiver_sender: (receiver, sender),
        signal,
        ratio,
        onset,
        magnitude: ratio * THRESHOLD,
        frequency: 2.0,
        phase: 0.3,
        period: 1e-3,
        delay: 0.3,
        t_rec: 0.5,
        window: 1.0,
        lti_component: 3,
    }
}

fn spec(index: usize, experiment: Experiment, attack: Option<Attack>, loads: Vec<(f64, usize, f64)>) -> RunSpec {
    let links = System::reference().communication.directed_links();
    RunSpec { index, links, experiment, attack, loads, seed: 1000 + index as u64 }
}

fn latency(r: &detection_mc::RunResult) -> Option<f64> {
    Some(r.t_detect? - r.spec.attack.as_ref()?.onset)
}

#[test]
fn known_cases() {
    let system = System::reference();
    let c = config();
    let dwell = mgfmu_controller::detection::DEFAULT.dwell;
    let load_step = vec![(1.0, 1, 1.5), (3.0, 3, 0.6)];
    let cases: Vec<(&str, RunSpec, bool)> = vec![
        ("no attack, two load steps", spec(0, Experiment::Sigma, None, load_step.clone()), false),
        // |bias| + channel noise = 0.07 < 0.1 rad/s: can never alarm.
        (
            "bias at half the threshold",
            spec(
                1,
                Experiment::Sigma,
                Some(attack(AttackKind::Bias, 1, 4, Signal::Omega, 0.5, 2.0)),
                load_step.clone(),
            ),
            false,
        ),
        (
            "bias at 3 x threshold on power",
            spec(2, Experiment::Sigma, Some(attack(AttackKind::Bias, 3, 2, Signal::MpP, 3.0, 2.0)), vec![]),
            true,
        ),
        (
            "ramp",
            spec(3, Experiment::Sigma, Some(attack(AttackKind::Ramp, 2, 1, Signal::Omega, 1.0, 2.0)), vec![]),
            true,
        ),
        (
            "sinusoid at 10 x",
            spec(4, Experiment::Sigma, Some(attack(AttackKind::Sinusoid, 2, 3, Signal::Omega, 10.0, 2.0)), vec![]),
            true,
        ),
        (
            "noise at 10 x",
            spec(5, Experiment::Sigma, Some(attack(AttackKind::Noise, 4, 1, Signal::MpP, 10.0, 2.0)), vec![]),
            true,
        ),
        (
            "the paper's LTI attack on 4->1",
            spec(6, Experiment::Sigma, Some(attack(AttackKind::Lti, 1, 4, Signal::Omega, 20.0, 2.0)), vec![]),
            true,
        ),
        // Time-shift attacks bite when the signal moves: a load step after the onset.
        (
            "replay of power across a load step",
            spec(
                7,
                Experiment::Sigma,
                Some(attack(AttackKind::Replay, 1, 2, Signal::MpP, f64::NAN, 2.0)),
                vec![(3.0, 1, 1.5)],
            ),
            true,
        ),
        (
            "DoS of power across a load step",
            spec(
                8,
                Experiment::Sigma,
                Some(attack(AttackKind::Dos, 4, 3, Signal::MpP, f64::NAN, 2.0)),
                vec![(3.0, 1, 1.5)],
            ),
            true,
        ),
        (
            "delay of power across a load step",
            spec(
                9,
                Experiment::Sigma,
                Some(attack(AttackKind::Delay, 3, 4, Signal::MpP, f64::NAN, 2.0)),
                vec![(3.0, 1, 1.5)],
            ),
            true,
        ),
        // Beyond the paper's assumption: Sigma and Pi corrupted alike.
        (
            "omega_2 corrupted on Sigma only",
            spec(
                10,
                Experiment::SenderSigmaOnly,
                Some(attack(AttackKind::Bias, 1, 2, Signal::Omega, 5.0, 2.0)),
                vec![],
            ),
            true,
        ),
        (
            "omega_2 corrupted on Sigma and Pi",
            spec(11, Experiment::Evasion, Some(attack(AttackKind::Bias, 1, 2, Signal::Omega, 5.0, 2.0)), vec![]),
            false,
        ),
    ];
    let specs: Vec<RunSpec> = cases.iter().map(|c| c.1.clone()).collect();
    let results = detection_mc::run_all(&system, &c, &specs).expect("runs");
    for ((name, _, expect), r) in cases.iter().zip(&results) {
        assert_eq!(r.t_detect.is_some(), *expect, "{name}: detected at {:?}", r.t_detect);
        assert_eq!(r.false_alarms, 0, "{name}: false alarms");
        if let Some(l) = latency(r) {
            assert!(l >= dwell - 1.5e-3, "{name}: alarm {l} s after the onset, before the dwell");
        }
    }
    // A bias well above the threshold is caught after the dwell (5 steps).
    let l = latency(&results[2]).unwrap();
    assert!((dwell - 1e-3..=dwell + 2e-3).contains(&l), "bias latency {l} s");
    // The ramp crosses the threshold after 1 s (rate = threshold per second).
    let l = latency(&results[3]).unwrap();
    assert!((0.8..1.3).contains(&l), "ramp latency {l} s");
    // The undetected consistent corruption still moves what DG2 thinks it
    // runs at: the residual is zero, not the effect.
    assert!(results[11].sustained_corruption > 4.0 * THRESHOLD);
}

#[test]
fn random_draws_keep_the_invariants() {
    let system = System::reference();
    let c = config();
    let specs = detection_mc::specs(&system, &c);
    let results = detection_mc::run_all(&system, &c, &specs).expect("runs");
    let s = detection_mc::summarize(&results, &c);
    assert_eq!(s.runs, 16);
    assert_eq!(s.clean_link_false_alarms, 0, "no link without an attack alarms");
    assert_eq!(
        (s.evasion_detected, s.control_detected),
        (0, s.control_runs),
        "Sigma-only corruption is caught, consistent one is not"
    );
    for r in &results {
        let Some(a) = &r.spec.attack else { continue };
        if r.spec.experiment == Experiment::Sigma && a.kind.has_magnitude() && a.ratio >= 5.0 {
            assert!(r.t_detect.is_some(), "run {}: {:?} at r = {} not detected", r.spec.index, a.kind, a.ratio);
        }
        // What the link really carried bounds what the detector can see: a
        // corruption that never held above the threshold for the dwell
        // cannot alarm (the statistic is at most |rx - tx|).
        if r.spec.experiment == Experiment::Sigma && r.sustained_corruption <= THRESHOLD {
            assert!(
                r.t_detect.is_none(),
                "run {}: alarm with sustained corruption {}",
                r.spec.index,
                r.sustained_corruption
            );
        }
    }
    let report = detection_mc::report(&results, &c);
    assert!(report.contains("### False alarms") && report.contains("### Latency"), "{report}");
}
