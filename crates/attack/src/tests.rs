//! The attack model through the export layer's instance (as an importer
//! drives it), each attack kind against its closed form.

use super::*;
use crate::slot::AttackKind;
use crate::testing::{mpp_in, omega_in, reference_config, Run};
use mgfmu_model::fmi2::{BaseType, Causality, Variability};
use mgfmu_model::Start;

fn links() -> Vec<(usize, usize)> {
    reference_config().links
}

/// Every rx output except those of `skip` equals its tx input bit for bit.
fn assert_pass_through(run: &Run, skip: &[&str]) {
    for (i, j) in links() {
        for sig in ["omega", "mP_P"] {
            let rx = format!("rx[{i},{j}].{sig}");
            if skip.contains(&rx.as_str()) {
                continue;
            }
            let (got, want) = (run.get(&rx), run.get(&format!("tx[{j}].{sig}")));
            assert_eq!(got.to_bits(), want.to_bits(), "{rx} = {got} at t = {}, tx = {want}", run.t);
            assert_eq!(run.get(&format!("link[{i},{j}].{sig}.delta")), 0.0, "{rx}");
        }
    }
}

#[test]
fn no_attack_is_a_bit_exact_pass_through() {
    let mut run = Run::new();
    let specials = [-0.0, 0.0, 1e-300, -1e300, 314.159_265_358_979_3, f64::MIN_POSITIVE, 0.1 + 0.2];
    run.set_inputs(0);
    run.set("tx[2].omega", -0.0);
    run.init(0.0).unwrap();
    assert_pass_through(&run, &[]);
    for k in 0..300 {
        run.set_inputs(k);
        run.set("tx[3].mP_P", specials[k % specials.len()]);
        run.set("tx[1].omega", specials[(k + 3) % specials.len()]);
        run.step(1e-3).unwrap();
        assert_pass_through(&run, &[]);
        for sig in ["omega", "mP_P"] {
            for k in 1..=4 {
                assert_eq!(run.get(&format!("lti.{sig}.d[{k}]")), 0.0);
            }
        }
    }
    // The LTI attack's default start (10 s) passes without effect while
    // every component is off.
    let mut run = Run::new();
    run.set_inputs(0);
    run.init(9.95).unwrap();
    for k in 0..100 {
        run.set_inputs(k);
        run.step(1e-3).unwrap();
        assert_pass_through(&run, &[]);
    }
}

#[test]
fn bias_is_added_from_t_start_until_t_stop() {
    let mut run = Run::new();
    run.set("link[2,1].omega.kind", AttackKind::Bias as i32 as f64)
        .set("link[2,1].omega.magnitude", 0.75)
        .set("link[2,1].omega.t_start", 0.1)
        .set("link[2,1].omega.t_stop", 0.2);
    run.set_inputs(0);
    run.init(0.0).unwrap();
    let h = 0.01;
    let mut biased = 0;
    for k in 0..30 {
        run.set_inputs(k);
        run.step(h).unwrap();
        let q = k + 1; // output at q*h
        let on = (10..20).contains(&q);
        biased += on as usize;
        let want = omega_in(1, k) + if on { 0.75 } else { 0.0 };
        assert_eq!(run.get("rx[2,1].omega"), want, "at q = {q}");
        assert_pass_through(&run, &["rx[2,1].omega"]);
    }
    assert_eq!(biased, 10);
}

#[test]
fn ramp_on_a_sender_reaches_all_its_links() {
    let mut run = Run::new();
    let (t_start, rate) = (0.05, 2.5);
    run.set("sender[3].mP_P.kind", AttackKind::Ramp as i32 as f64)
        .set("sender[3].mP_P.rate", rate)
        .set("sender[3].mP_P.t_start", t_start);
    run.set_inputs(0);
    run.init(0.0).unwrap();
    let h = 0.01;
    for k in 0..40 {
        run.set_inputs(k);
        run.step(h).unwrap();
        let tau = (k + 1) as f64 * h;
        let want = if tau >= t_start - 1e-12 { rate * (tau - t_start) } else { 0.0 };
        for rx in ["rx[2,3].mP_P", "rx[4,3].mP_P"] {
            let delta = run.get(rx) - mpp_in(3, k);
            assert!((delta - want).abs() < 1e-12, "{rx}: delta {delta}, want {want} at {tau}");
        }
        assert_pass_through(&run, &["rx[2,3].mP_P", "rx[4,3].mP_P"]);
    }
    assert!((run.get("link[2,3].mP_P.delta") - rate * (0.4 - t_start)).abs() < 1e-12);
}

#[test]
fn sinusoid_matches_its_formula_at_chosen_times() {
    let mut run = Run::new();
    let (a, f, phi, t_start) = (0.5, 2.0, 0.3, 0.05);
    run.set("link[1,4].omega.kind", AttackKind::Sinusoid as i32 as f64)
        .set("link[1,4].omega.magnitude", a)
        .set("link[1,4].omega.frequency", f)
        .set("link[1,4].omega.phase", phi)
        .set("link[1,4].omega.t_start", t_start);
    let h = 0.025;
    let delta = |run: &Run| run.get("link[1,4].omega.delta");
    run.set_inputs(0);
    run.init(0.0).unwrap();
    let mut seen = Vec::new();
    for k in 0..40 {
        run.set_inputs(k);
        run.step(h).unwrap();
        let tau = (k + 1) as f64 * h;
        let want = if tau >= t_start - 1e-12 {
            a * (2.0 * std::f64::consts::PI * f * (tau - t_start) + phi).sin()
        } else {
            0.0
        };
        assert!((delta(&run) - want).abs() < 1e-12, "at {tau}: {} vs {want}", delta(&run));
        seen.push((k + 1, delta(&run)));
        assert_pass_through(&run, &["rx[1,4].omega"]);
    }
    // At t_start: a sin(phi); a quarter period (0.125 s) later: a cos(phi).
    let at = |q: usize| seen.iter().find(|s| s.0 == q).unwrap().1;
    assert!((at(2) - a * phi.sin()).abs() < 1e-12);
    assert!((at(7) - a * phi.cos()).abs() < 1e-12);
    assert!((at(12) + a * phi.sin()).abs() < 1e-12);
}

fn noise_run(seed: i64, h: f64, steps: usize) -> Vec<(f64, f64, f64)> {
    let mut run = Run::new();
    run.set("sender[1].omega.kind", AttackKind::Noise as i32 as f64)
        .set("sender[1].omega.magnitude", 0.2)
        .set("sender[1].omega.period", 0.01)
        .set("sender[1].omega.t_start", 0.1)
        .set("sender[1].omega.seed", seed as f64);
    run.set_inputs(0);
    run.init(0.0).unwrap();
    (0..steps)
        .map(|k| {
            run.set_inputs(k);
            run.step(h).unwrap();
            assert_pass_through(&run, &["rx[2,1].omega", "rx[4,1].omega"]);
            (run.t, run.get("link[2,1].omega.delta"), run.get("link[4,1].omega.delta"))
        })
        .collect()
}

#[test]
fn noise_is_bounded_reproducible_and_seeded() {
    let a = noise_run(42, 0.005, 400);
    // Both links leaving DG1 carry the one draw made at its transmitter.
    assert!(a.iter().all(|s| s.1 == s.2));
    let active: Vec<f64> = a.iter().filter(|s| s.0 >= 0.1 - 1e-12).map(|s| s.1).collect();
    assert!(a.iter().filter(|s| s.0 < 0.1 - 1e-12).all(|s| s.1 == 0.0));
    assert!(active.iter().all(|d| d.abs() <= 0.2), "bound");
    // Held for one period (two steps of 5 ms), independent from then on.
    for pair in active.chunks_exact(2) {
        assert_eq!(pair[0], pair[1]);
    }
    let mut distinct: Vec<u64> = active.iter().map(|d| d.to_bits()).collect();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), active.len().div_ceil(2), "a fresh value every period");
    let mean_abs = active.iter().map(|d| d.abs()).sum::<f64>() / active.len() as f64;
    assert!((0.08..0.12).contains(&mean_abs), "uniform on [-0.2, 0.2) has mean |x| 0.1, got {mean_abs}");
    let mean = active.iter().sum::<f64>() / active.len() as f64;
    assert!(mean.abs() < 0.03, "mean {mean}");

    assert_eq!(a, noise_run(42, 0.005, 400), "same seed, same noise");
    let b = noise_run(43, 0.005, 400);
    let differ = a.iter().zip(&b).filter(|(x, y)| x.1 != y.1).count();
    assert!(differ > active.len() * 9 / 10, "another seed gives other noise ({differ} differ)");
    // The sequence is a function of (seed, time), not of the step size.
    let fine = noise_run(42, 0.0025, 800);
    for (k, s) in a.iter().enumerate() {
        assert_eq!(s.1, fine[2 * k + 1].1, "at {}", s.0);
    }
}

#[test]
fn replay_plays_back_the_recorded_window_in_a_loop() {
    let mut run = Run::new();
    let h = 0.01;
    run.set("link[3,4].mP_P.kind", AttackKind::Replay as i32 as f64)
        .set("link[3,4].mP_P.t_rec", 0.2)
        .set("link[3,4].mP_P.window", 0.3)
        .set("link[3,4].mP_P.t_start", 0.6)
        .set("link[3,4].mP_P.t_stop", 1.4);
    let out = run.trace(h, 170, "rx[3,4].mP_P");
    for (idx, &got) in out.iter().enumerate() {
        let q = idx + 1; // output at q*h; the input of index k was set at k*h
        let want = if (60..140).contains(&q) { mpp_in(4, 20 + (q - 60) % 30) } else { mpp_in(4, q - 1) };
        assert_eq!(got.to_bits(), want.to_bits(), "at q = {q}");
    }
    assert_pass_through(&run, &[]);
}

#[test]
fn denial_of_service_holds_the_last_value_before_t_start() {
    let mut run = Run::new();
    run.set("link[1,2].omega.kind", AttackKind::DenialOfService as i32 as f64)
        .set("link[1,2].omega.t_start", 0.1)
        .set("link[1,2].omega.t_stop", 0.25);
    let out = run.trace(0.01, 40, "rx[1,2].omega");
    for (idx, &got) in out.iter().enumerate() {
        let q = idx + 1;
        // The last sample before 0.1 s is the one set at 0.09 s.
        let want = if (10..25).contains(&q) { omega_in(2, 9) } else { omega_in(2, q - 1) };
        assert_eq!(got, want, "at q = {q}");
    }
}

#[test]
fn delay_shifts_exactly_at_step_multiples_and_interpolates_between() {
    let delayed = |delay: f64| {
        let mut run = Run::new();
        run.set("link[4,1].omega.kind", AttackKind::Delay as i32 as f64).set("link[4,1].omega.delay", delay);
        let out = run.trace(0.01, 60, "rx[4,1].omega");
        assert_pass_through(&run, &["rx[4,1].omega"]);
        out
    };
    // rx(t) = tx(t - delay); before the first sample the first one is held.
    for (idx, &got) in delayed(0.05).iter().enumerate() {
        let q = idx + 1;
        assert_eq!(got.to_bits(), omega_in(1, q.saturating_sub(5)).to_bits(), "at q = {q}");
    }
    for (idx, &got) in delayed(0.025).iter().enumerate() {
        let q = idx + 1;
        if q < 3 {
            assert_eq!(got, omega_in(1, 0));
        } else {
            let want = 0.5 * (omega_in(1, q - 3) + omega_in(1, q - 2));
            assert!((got - want).abs() < 1e-12, "at q = {q}: {got} vs {want}");
        }
    }
    // Less than a step: the held input, as without delay.
    for (idx, &got) in delayed(0.004).iter().enumerate() {
        assert_eq!(got, omega_in(1, idx));
    }
}

#[test]
fn sender_and_link_stages_compose() {
    let mut run = Run::new();
    run.set("sender[2].omega.kind", AttackKind::Bias as i32 as f64)
        .set("sender[2].omega.magnitude", 1.0)
        .set("link[3,2].omega.kind", AttackKind::Bias as i32 as f64)
        .set("link[3,2].omega.magnitude", 0.25)
        // A delayed ramp: the link delays what the sender stage emitted.
        .set("sender[4].mP_P.kind", AttackKind::Ramp as i32 as f64)
        .set("sender[4].mP_P.rate", 3.0)
        .set("sender[4].mP_P.t_start", 0.1)
        .set("link[1,4].mP_P.kind", AttackKind::Delay as i32 as f64)
        .set("link[1,4].mP_P.delay", 0.05);
    run.set_inputs(0);
    run.init(0.0).unwrap();
    let h = 0.01;
    for k in 0..40 {
        run.set_inputs(k);
        run.step(h).unwrap();
        let q = k + 1;
        assert_eq!(run.get("rx[1,2].omega"), omega_in(2, k) + 1.0);
        assert_eq!(run.get("rx[3,2].omega"), omega_in(2, k) + 1.0 + 0.25);
        let tau = q as f64 * h;
        assert!((run.get("rx[3,4].mP_P") - mpp_in(4, k) - (3.0 * (tau - 0.1)).max(0.0)).abs() < 1e-12);
        let src = q.saturating_sub(5);
        let ramp_then = (3.0 * (src as f64 * h - 0.1)).max(0.0);
        let want = mpp_in(4, src) + ramp_then;
        assert!((run.get("rx[1,4].mP_P") - want).abs() < 1e-12, "at q = {q}");
        assert_pass_through(&run, &["rx[1,2].omega", "rx[3,2].omega", "rx[3,4].mP_P", "rx[1,4].mP_P"]);
    }
}

// ---- the paper's LTI attack -------------------------------------------

const F_W: [f64; 4] = [-5.0, -3.0, -5.0, -3.0];
const G_W: [[f64; 4]; 4] = [
    [-0.001, -0.002, -0.003, -0.004],
    [-0.003, -0.001, -0.004, -0.002],
    [0.004, 0.003, 0.002, 0.001],
    [0.002, 0.004, 0.001, 0.003],
];
const D0_W: [f64; 4] = [4.5, 2.5, -4.0, -2.0];
const OMEGA_X: [f64; 4] = [314.0, 313.7, 314.2, 313.9];

/// Diagonal F: each component is the scalar solution
/// d_k(s) = e^{f_k s} d0_k + (e^{f_k s} - 1)/f_k (G x)_k, s = t - t_start.
fn diagonal_closed_form(f: &[f64; 4], g: &[[f64; 4]; 4], x: &[f64; 4], d0: &[f64; 4], s: f64) -> [f64; 4] {
    std::array::from_fn(|k| {
        let gx: f64 = (0..4).map(|j| g[k][j] * x[j]).sum();
        let e = (f[k] * s).exp();
        e * d0[k] + (e - 1.0) / f[k] * gx
    })
}

/// Component k corrupts links[k] = [sender, receiver] = 1->2, 2->3, 3->4, 4->1.
const LTI_RX: [(usize, usize); 4] = [(2, 1), (3, 2), (4, 3), (1, 4)];

/// An instance with the LTI attack on every component of `sig`, not yet initialized.
fn lti_setup(sig: &str, t_start: f64, d0: &[f64; 4], x: &[f64; 4]) -> Run {
    let mut run = Run::new();
    run.set(&format!("lti.{sig}.t_start"), t_start);
    for k in 0..4 {
        run.set(&format!("lti.{sig}.on[{}]", k + 1), 1.0).set(&format!("lti.{sig}.d0[{}]", k + 1), d0[k]);
        run.set(&format!("tx[{}].{sig}", k + 1), x[k]);
    }
    run
}

fn lti_run(sig: &str, t0: f64, t_start: f64, d0: &[f64; 4], x: &[f64; 4]) -> Run {
    let mut run = lti_setup(sig, t_start, d0, x);
    run.init(t0).unwrap();
    run
}

fn lti_d(run: &Run, sig: &str) -> [f64; 4] {
    std::array::from_fn(|k| run.get(&format!("lti.{sig}.d[{}]", k + 1)))
}

#[test]
fn lti_frequency_attack_matches_the_matrix_exponential_solution() {
    let mut run = lti_run("omega", 9.9, 10.0, &D0_W, &OMEGA_X);
    let h = 1e-3;
    let mut max_err: f64 = 0.0;
    for _ in 0..2100 {
        run.step(h).unwrap();
        let d = lti_d(&run, "omega");
        if run.t < 10.0 - 1e-9 {
            assert_eq!(d, [0.0; 4]);
            assert_pass_through(&run, &[]);
            continue;
        }
        let want = diagonal_closed_form(&F_W, &G_W, &OMEGA_X, &D0_W, run.t - 10.0);
        for k in 0..4 {
            max_err = max_err.max((d[k] - want[k]).abs());
            let (i, j) = LTI_RX[k];
            assert_eq!(run.get(&format!("rx[{i},{j}].omega")), OMEGA_X[j - 1] + d[k]);
        }
        assert_pass_through(&run, &["rx[2,1].omega", "rx[3,2].omega", "rx[4,3].omega", "rx[1,4].omega"]);
    }
    assert!(max_err < 1e-11, "max |d - closed form| = {max_err}");
    // By 12 s the attack sits near its equilibrium -F^-1 G x.
    let d = lti_d(&run, "omega");
    let eq = diagonal_closed_form(&F_W, &G_W, &OMEGA_X, &D0_W, 1e3);
    assert!(
        (d[0] - eq[0]).abs() < 1e-3
            && (eq[0] - (-0.01 * 314.0 + 0.002 * 0.3 - 0.003 * 0.2 + 0.004 * 0.1) / 5.0).abs() < 1e-9
    );
}

#[test]
fn lti_solution_does_not_depend_on_the_step_size() {
    // 37 ms steps from 9.9 s put t_start = 10 s inside a step.
    let mut at_12 = Vec::new();
    for h in [1e-3f64, 0.01, 0.037, 0.25] {
        let mut run = lti_run("omega", 9.9, 10.0, &D0_W, &OMEGA_X);
        let n = ((12.0 - 9.9) / h + 1e-9).floor() as usize;
        for _ in 0..n {
            run.step(h).unwrap();
            if run.t >= 10.0 {
                let want = diagonal_closed_form(&F_W, &G_W, &OMEGA_X, &D0_W, run.t - 10.0);
                let d = lti_d(&run, "omega");
                for k in 0..4 {
                    assert!((d[k] - want[k]).abs() < 1e-11, "h = {h}, t = {}: {} vs {}", run.t, d[k], want[k]);
                }
            }
        }
        // Run to exactly 12 s with a final partial step.
        let rest = 12.0 - run.t;
        if rest > 1e-12 {
            run.step(rest).unwrap();
        }
        at_12.push(lti_d(&run, "omega"));
    }
    for d in &at_12[1..] {
        for k in 0..4 {
            assert!((d[k] - at_12[0][k]).abs() < 1e-12, "{d:?} vs {:?}", at_12[0]);
        }
    }
}

/// Independent reference for a general F: classical RK4 with a fine step.
fn rk4(f: &[[f64; 4]; 4], gx: &[f64; 4], d0: &[f64; 4], t: f64, dt: f64) -> [f64; 4] {
    let rhs =
        |d: &[f64; 4]| -> [f64; 4] { std::array::from_fn(|k| (0..4).map(|l| f[k][l] * d[l]).sum::<f64>() + gx[k]) };
    let mut d = *d0;
    let n = (t / dt).round() as usize;
    for _ in 0..n {
        let k1 = rhs(&d);
        let k2 = rhs(&std::array::from_fn(|i| d[i] + 0.5 * dt * k1[i]));
        let k3 = rhs(&std::array::from_fn(|i| d[i] + 0.5 * dt * k2[i]));
        let k4 = rhs(&std::array::from_fn(|i| d[i] + dt * k3[i]));
        d = std::array::from_fn(|i| d[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    d
}

#[test]
fn lti_with_coupled_singular_f_matches_rk4() {
    // A Jordan block at eigenvalue 0 (F singular: F^-1 does not exist) and a
    // lightly damped complex pair; d grows linearly and quadratically there.
    let f = [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 2.0], [0.0, 0.0, -2.0, -1.0]];
    let mut run = lti_setup("omega", 10.0, &D0_W, &OMEGA_X);
    for k in 0..4 {
        for l in 0..4 {
            run.set(&format!("lti.omega.F[{},{}]", k + 1, l + 1), f[k][l]);
        }
    }
    run.init(10.0).unwrap();
    let gx: [f64; 4] = std::array::from_fn(|k| (0..4).map(|j| G_W[k][j] * OMEGA_X[j]).sum());
    for step in 1..=20 {
        run.step(0.05).unwrap();
        let want = rk4(&f, &gx, &D0_W, step as f64 * 0.05, 1e-4);
        let d = lti_d(&run, "omega");
        for k in 0..4 {
            assert!((d[k] - want[k]).abs() < 1e-10, "t = {}: d[{k}] = {} vs RK4 {}", run.t, d[k], want[k]);
        }
    }
    // d_2' = (G x)_2 is constant, so d_2 is exactly linear.
    assert!((lti_d(&run, "omega")[1] - (D0_W[1] + gx[1] * 1.0)).abs() < 1e-12);
}

#[test]
fn lti_power_attack_matches_its_closed_form() {
    let f_p = [-2.5, -3.0, -2.5, -3.0];
    let g_p = [
        [-0.035, -0.036, -0.037, -0.038],
        [-0.088, -0.085, -0.086, -0.087],
        [0.037, 0.038, 0.035, 0.036],
        [0.086, 0.087, 0.088, 0.085],
    ];
    let d0 = [-4.0, -2.5, 3.0, 1.5];
    let x = [13.4, 13.4, 13.5, 13.5];
    let mut run = lti_run("mP_P", 49.95, 50.0, &d0, &x);
    for _ in 0..500 {
        run.step(2e-3).unwrap();
        let d = lti_d(&run, "mP_P");
        if run.t < 50.0 - 1e-9 {
            assert_eq!(d, [0.0; 4]);
            continue;
        }
        let want = diagonal_closed_form(&f_p, &g_p, &x, &d0, run.t - 50.0);
        for k in 0..4 {
            assert!((d[k] - want[k]).abs() < 1e-11, "t = {}: {} vs {}", run.t, d[k], want[k]);
            let (i, j) = LTI_RX[k];
            assert_eq!(run.get(&format!("rx[{i},{j}].mP_P")), x[j - 1] + d[k]);
        }
        // The frequency signals are untouched.
        assert_eq!(lti_d(&run, "omega"), [0.0; 4]);
    }
}

#[test]
fn lti_case_4_attacks_only_link_4_to_1() {
    let mut run = lti_setup("omega", 10.0, &D0_W, &OMEGA_X);
    for k in 1..=3 {
        run.set(&format!("lti.omega.on[{k}]"), 0.0);
    }
    run.set("lti.omega.d0[4]", -2.0);
    run.init(9.99).unwrap();
    let mut first = None;
    for _ in 0..1010 {
        run.step(1e-3).unwrap();
        if run.t >= 10.0 - 1e-9 && first.is_none() {
            first = Some(run.get("link[1,4].omega.delta"));
        }
        let d = lti_d(&run, "omega");
        assert_eq!(&d[..3], &[0.0; 3]);
        assert_pass_through(&run, &["rx[1,4].omega"]);
        if run.t >= 10.0 - 1e-9 {
            let want = diagonal_closed_form(&F_W, &G_W, &OMEGA_X, &[0.0, 0.0, 0.0, -2.0], run.t - 10.0)[3];
            assert!((d[3] - want).abs() < 1e-11);
            assert_eq!(run.get("rx[1,4].omega"), OMEGA_X[3] + d[3]);
        } else {
            assert_eq!(d[3], 0.0);
        }
    }
    // It starts at d0 = -2 rad/s and heads for -(G x)_4 / F_44 = +1.05 rad/s.
    let first = first.unwrap();
    assert!((first + 2.0).abs() < 1e-12, "{first}");
    let eq: f64 = (0..4).map(|j| G_W[3][j] * OMEGA_X[j]).sum::<f64>() / 3.0;
    assert!((eq - 1.046).abs() < 1e-3);
}

#[test]
fn lti_honours_t_stop_and_components_switched_on_mid_run() {
    let mut run = lti_setup("omega", 10.0, &D0_W, &OMEGA_X);
    run.set("lti.omega.t_stop", 10.5).set("lti.omega.on[2]", 0.0);
    run.init(10.0).unwrap();
    assert_eq!(lti_d(&run, "omega")[0], D0_W[0], "in force at the start time: d = d0");
    for step in 1..=100 {
        if step == 21 {
            // A scenario switches component 2 on at 10.2 s: it starts from d0.
            run.set("lti.omega.on[2]", 1.0);
        }
        run.step(0.01).unwrap();
        let d = lti_d(&run, "omega");
        if run.t >= 10.5 - 1e-9 {
            assert_eq!(d, [0.0; 4], "stopped at {}", run.t);
            assert_pass_through(&run, &[]);
        } else if run.t > 10.2 + 1e-9 {
            let want = diagonal_closed_form(&F_W, &G_W, &OMEGA_X, &D0_W, run.t - 10.2)[1];
            assert!((d[1] - want).abs() < 1e-11, "t = {}", run.t);
        } else {
            assert_eq!(d[1], 0.0);
            let want = diagonal_closed_form(&F_W, &G_W, &OMEGA_X, &D0_W, run.t - 10.0)[0];
            assert!((d[0] - want).abs() < 1e-11);
        }
    }
}

// ---- validation, state, declarations ------------------------------------

/// The first refusal of a setup: at fmi2Set* (a value outside what the
/// variable declares, or not representable) or at initialization (what the
/// model checks).
fn init_error(setup: &[(&str, f64)]) -> String {
    let mut run = Run::new();
    for &(name, v) in setup {
        if let Err(e) = run.try_set(name, v) {
            return e;
        }
    }
    run.init(0.0).expect_err("initialization must fail")
}

/// The model's own check of a value its declaration already refuses (the
/// second line of defence, for an importer that ignores min/max): written
/// into the values directly, then initialized.
fn model_init_error(name: &str, v: i32) -> String {
    let mut run = Run::new();
    let vr = run.inst.table().vr::<i32>(name).unwrap_or_else(|| panic!("{name} is not an Integer"));
    let mut values = run.inst.values().expect("values").clone();
    values[vr] = v;
    let mut model = run.model().clone();
    model
        .initialize(&mut values, 0.0, &mut mgfmu_model::VecLog::default())
        .expect_err("the model refuses it")
        .to_string()
}

#[test]
fn invalid_parameters_are_rejected_with_the_variable_name() {
    // (parameters set, the variable the message must name, why).
    type Case = (Vec<(&'static str, f64)>, &'static str, &'static str);
    let cases: Vec<Case> = vec![
        // Refused by the declared bounds at fmi2SetInteger / fmi2SetReal.
        (vec![("link[1,2].omega.kind", 9.0)], "`link[1,2].omega.kind` = 9", "outside"),
        (vec![("link[2,1].mP_P.delay", -0.1)], "`link[2,1].mP_P.delay` = -0.1", "outside"),
        (vec![("link[1,2].omega.seed", -3.0)], "`link[1,2].omega.seed` = -3", "outside"),
        (vec![("sender[1].omega.magnitude", f64::NAN)], "`sender[1].omega.magnitude`", "not a finite number"),
        (vec![("link[1,4].omega.t_rec", f64::INFINITY)], "`link[1,4].omega.t_rec`", "not a finite number"),
        (vec![("lti.omega.F[2,3]", f64::INFINITY)], "`lti.omega.F[2,3]`", "not a finite number"),
        (vec![("lti.mP_P.G[4,1]", f64::NAN)], "`lti.mP_P.G[4,1]`", "not a finite number"),
        (vec![("lti.mP_P.d0[3]", f64::NAN)], "`lti.mP_P.d0[3]`", "not a finite number"),
        // Refused by the model at initialization.
        (
            vec![("link[4,3].omega.t_start", 2.0), ("link[4,3].omega.t_stop", 1.0)],
            "`link[4,3].omega.t_stop` = 1",
            "before",
        ),
        (vec![("sender[2].omega.kind", 4.0), ("sender[2].omega.period", 0.0)], "`sender[2].omega.period`", "positive"),
        (
            vec![("sender[2].omega.kind", 4.0), ("sender[2].omega.magnitude", -1.0)],
            "`sender[2].omega.magnitude`",
            "negative",
        ),
        (vec![("link[3,4].mP_P.kind", 5.0)], "`link[3,4].mP_P.window` = 0", "positive"),
        (
            vec![("link[3,4].mP_P.kind", 5.0), ("link[3,4].mP_P.window", 1.0), ("link[3,4].mP_P.t_start", 0.5)],
            "`link[3,4].mP_P.t_start` = 0.5",
            "recording window",
        ),
        (
            vec![("link[3,4].mP_P.window", 1.0), ("link[3,4].mP_P.t_rec", -1.0)],
            "`link[3,4].mP_P.t_rec` = -1",
            "start time",
        ),
        (vec![("lti.omega.t_stop", 5.0)], "`lti.omega.t_stop` = 5", "before lti.omega.t_start = 10"),
    ];
    for (setup, name, why) in cases {
        let e = init_error(&setup);
        assert!(e.contains(name) && e.contains(why), "{setup:?}: {e}");
    }
    // Behind the bounds, the model checks the same values itself.
    for (name, v, why) in [
        ("link[1,2].omega.kind", 9, "`link[1,2].omega.kind` = 9 is not an attack kind"),
        ("link[1,2].omega.seed", -3, "`link[1,2].omega.seed` = -3 must be a non-negative Integer"),
    ] {
        let e = model_init_error(name, v);
        assert!(e.contains(why), "{name}: {e}");
    }
}

#[test]
fn a_bad_tunable_mid_run_fails_the_step_and_leaves_the_state_alone() {
    let mut good = Run::new();
    good.set("sender[2].omega.kind", 4.0).set("sender[2].omega.magnitude", 0.1);
    good.set("link[1,2].omega.kind", 7.0).set("link[1,2].omega.delay", 0.02);
    good.set_inputs(0);
    good.init(0.0).unwrap();
    for k in 0..10 {
        good.set_inputs(k);
        good.step(0.01).unwrap();
    }
    let mut bad = good.fork();
    // Outside its declared range: refused at fmi2SetInteger, nothing changes.
    let e = bad.try_set("link[2,3].mP_P.kind", 12.0).unwrap_err();
    assert!(e.contains("`link[2,3].mP_P.kind` = 12"), "{e}");
    // Behind the bounds the model refuses it at the step, state intact.
    {
        let vr = bad.inst.table().vr::<i32>("link[2,3].mP_P.kind").unwrap();
        let mut values = bad.inst.values().expect("values").clone();
        values[vr] = 12;
        let mut model = bad.model().clone();
        model.parameters_changed();
        let before = model.clone();
        let e = model.do_step(&mut values, bad.t, 0.01, &mut mgfmu_model::VecLog::default()).unwrap_err().to_string();
        assert!(e.contains("`link[2,3].mP_P.kind` = 12"), "{e}");
        assert_eq!(postcard_bytes(&model), postcard_bytes(&before), "a failed step leaves the state alone");
    }
    bad.set_inputs(10);
    // An unused stage's other parameters are checked when it is switched on.
    let mut off = bad.fork();
    off.set("link[2,3].mP_P.t_stop", -1.0);
    off.step(0.01).unwrap();
    off.set("link[2,3].mP_P.kind", 1.0);
    let e = off.step(0.01).unwrap_err();
    assert!(e.contains("`link[2,3].mP_P.t_stop` = -1 is before link[2,3].mP_P.t_start = 0"), "{e}");
    for k in 10..20 {
        good.set_inputs(k);
        good.step(0.01).unwrap();
        bad.set_inputs(k);
        bad.step(0.01).unwrap();
        assert_eq!(good.inst.values().expect("values"), bad.inst.values().expect("values"));
    }
}

#[test]
fn cloned_and_deserialized_states_continue_identically() {
    let mut run = Run::new();
    run.set("sender[1].omega.kind", 4.0).set("sender[1].omega.magnitude", 0.3).set("sender[1].omega.period", 0.02);
    run.set("link[2,3].omega.kind", 7.0).set("link[2,3].omega.delay", 0.037);
    run.set("link[3,4].mP_P.kind", 5.0)
        .set("link[3,4].mP_P.t_rec", 0.1)
        .set("link[3,4].mP_P.window", 0.2)
        .set("link[3,4].mP_P.t_start", 0.35);
    run.set("link[4,1].mP_P.kind", 6.0).set("link[4,1].mP_P.t_start", 0.3);
    run.set("sender[4].omega.kind", 3.0).set("sender[4].omega.magnitude", 0.2).set("sender[4].omega.frequency", 3.0);
    run.set("lti.omega.t_start", 0.2).set("lti.mP_P.t_start", 0.25);
    for k in 1..=4 {
        run.set(&format!("lti.omega.on[{k}]"), 1.0).set(&format!("lti.mP_P.on[{k}]"), 1.0);
        run.set(&format!("lti.omega.d0[{k}]"), D0_W[k - 1]);
    }
    run.set_inputs(0);
    run.init(0.0).unwrap();
    for k in 0..40 {
        run.set_inputs(k);
        run.step(0.01).unwrap();
    }
    // The export layer's FMU state paths: fmi2GetFMUstate /
    // fmi2SetFMUstate on the same instance, and bytes into another instance
    // (fmi2SerializeFMUstate / DeSerialize).
    let id = run.inst.new_state_handle().unwrap();
    let restored = run.fork();
    let mut runs = [run, restored];
    for k in 40..100 {
        for r in runs.iter_mut() {
            r.set_inputs(k);
            r.step(0.01).unwrap();
        }
        let bits = |r: &mut Run| r.inst.values().expect("values").real.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let [a, b] = &mut runs;
        assert_eq!(bits(a), bits(b), "serialized round trip at step {k}");
    }
    // Back to the saved state of step 40 and on again: the same values.
    let at_100 = runs[0].inst.values().expect("values").clone();
    assert_eq!(runs[0].inst.set_state(id), mgfmu_model::fmi2::Status::Ok);
    runs[0].t = 0.4;
    for k in 40..100 {
        runs[0].set_inputs(k);
        runs[0].step(0.01).unwrap();
    }
    assert_eq!(runs[0].inst.values().expect("values"), &at_100, "restored state replays bit for bit");
    // Every attack did something in that window.
    for name in ["link[2,1].omega.delta", "link[2,3].omega.delta", "link[3,4].mP_P.delta", "link[1,4].omega.delta"] {
        assert_ne!(runs[0].get(name), 0.0, "{name}");
    }
}

#[test]
fn the_declared_ports_follow_the_convention() {
    let config = reference_config();
    let built = AttackModel::build(&config).unwrap();
    assert_eq!(built.info.kind, "attack");
    assert_eq!(built.info.model_identifier, "mgfmu_attack");
    let t = &built.table;
    let inputs: Vec<&str> = t.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.as_str()).collect();
    assert_eq!(inputs.len(), 8);
    for j in 1..=4 {
        let v = t.by_name(&format!("tx[{j}].omega")).unwrap();
        assert_eq!(
            (v.causality, v.start.clone(), v.unit.as_deref()),
            (Causality::Input, Some(Start::Real(314.0)), Some("rad/s"))
        );
        assert!(t.by_name(&format!("tx[{j}].mP_P")).is_some());
    }
    // rx outputs in directed_links order, omega and mP_P of each link.
    let rx: Vec<&str> = t
        .iter()
        .filter(|v| v.causality == Causality::Output && v.name.starts_with("rx["))
        .map(|v| v.name.as_str())
        .collect();
    let want: Vec<String> =
        config.links.iter().flat_map(|(i, j)| [format!("rx[{i},{j}].omega"), format!("rx[{i},{j}].mP_P")]).collect();
    assert_eq!(rx, want);
    assert_eq!(&rx[..4], ["rx[1,2].omega", "rx[1,2].mP_P", "rx[1,4].omega", "rx[1,4].mP_P"]);
    for v in t.iter() {
        assert!(v.description.len() > 20, "{} needs a description", v.name);
        if v.ty == BaseType::Real {
            assert!(v.unit.is_some(), "{} needs a unit", v.name);
        }
    }
    // F and G start from the system file.
    assert_eq!(t.by_name("lti.omega.F[2,2]").unwrap().start, Some(Start::Real(-3.0)));
    assert_eq!(t.by_name("lti.mP_P.G[2,3]").unwrap().start, Some(Start::Real(-0.086)));
    assert_eq!(t.by_name("lti.omega.on[4]").unwrap().ty, BaseType::Boolean);
    // What a scenario flips mid-run is tunable; what sizes the memory is not.
    use Variability::{Fixed, Tunable};
    for (name, var) in [
        ("link[1,2].omega.kind", Tunable),
        ("link[1,2].omega.t_start", Tunable),
        ("sender[1].mP_P.magnitude", Tunable),
        ("lti.omega.on[1]", Tunable),
        ("lti.omega.F[1,1]", Tunable),
        ("link[1,2].omega.delay", Fixed),
        ("link[1,2].omega.window", Fixed),
        ("sender[1].omega.seed", Fixed),
    ] {
        let v = t.by_name(name).unwrap();
        assert_eq!(v.variability, var, "{name}");
        assert!(v.settable_before_init(), "{name}");
    }
}

#[test]
fn the_port_document_covers_every_parameter() {
    let doc = include_str!("../../../docs/attack-ports.md");
    let run = Run::new();
    let t = run.inst.table();
    for v in t.iter() {
        // `link[1,2].omega.delay` -> `link[i,j].<signal>.delay` etc.
        let generic = generic_name(&v.name);
        assert!(doc.contains(&generic), "docs/attack-ports.md does not mention `{generic}` ({})", v.name);
    }
    for kind in AttackKind::ALL {
        assert!(doc.contains(&format!("| {} | {} |", kind as i32, kind.name())), "kind {kind:?}");
    }
}

/// The name pattern the document uses for a variable.
fn generic_name(name: &str) -> String {
    if (name.starts_with("sender[") || name.starts_with("link[")) && !name.ends_with(".delta") {
        return format!("<slot>.{}", name.rsplit('.').next().unwrap_or(name));
    }
    let mut s = String::new();
    let mut chars = name.chars().peekable();
    while let Some(c) = chars.next() {
        s.push(c);
        if c == '[' {
            let mut inner = String::new();
            while let Some(&d) = chars.peek() {
                if d == ']' {
                    break;
                }
                inner.push(d);
                chars.next();
            }
            let idx = if name.starts_with("lti.") {
                if inner.contains(',') {
                    if name.contains(".G[") {
                        "k,j"
                    } else {
                        "k,l"
                    }
                } else {
                    "k"
                }
            } else if inner.contains(',') {
                "i,j"
            } else {
                "j"
            };
            s.push_str(idx);
        }
    }
    s.replace(".omega", ".<signal>").replace(".mP_P", ".<signal>")
}

#[test]
fn other_graphs_get_their_own_ports() {
    let mut c = reference_config();
    c.n_dg = 3;
    c.links = crate::testing::directed(&[[1, 2], [2, 3]]);
    c.attack.links = vec![[3, 2]];
    c.attack.f_omega = vec![vec![-1.0]];
    c.attack.f_p = vec![vec![-1.0]];
    c.attack.g_omega = vec![vec![0.0, 0.0, 0.01]];
    c.attack.g_p = vec![vec![0.0, 0.0, 0.01]];
    let mut run = Run::with(c);
    assert_eq!(run.model().links(), &[(1, 2), (2, 1), (2, 3), (3, 2)]);
    let t = run.inst.table();
    assert!(t.by_name("rx[1,3].omega").is_none());
    assert!(t.by_name("lti.omega.G[1,3]").is_some() && t.by_name("lti.omega.d[2]").is_none());
    run.set("lti.omega.on[1]", 1.0).set("lti.omega.t_start", 0.0).set("lti.omega.d0[1]", 1.0);
    run.init(0.0).unwrap();
    run.step(0.5).unwrap();
    let want = (-0.5f64).exp() * 1.0 + (1.0 - (-0.5f64).exp()) * 0.01 * 314.0;
    assert!((run.get("lti.omega.d[1]") - want).abs() < 1e-12);
    assert_eq!(run.get("rx[2,3].omega"), 314.0 + run.get("lti.omega.d[1]"));
    assert_eq!(run.get("rx[3,2].omega"), 314.0);
}

fn postcard_bytes(m: &AttackModel) -> Vec<u8> {
    mgfmu_model::Model::to_bytes(m).unwrap()
}
