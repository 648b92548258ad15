//! Plant tests: they drive the model through the export layer's instance,
//! under the rules an FMU obeys (state machine, bounds, finiteness).

use super::*;
use crate::testing::{reference_config, Rig};

const PAPER_RATED: [f64; 4] = [6700.0, 6700.0, 4500.0, 4500.0];
const PAPER_STEPPED: [f64; 4] = [8000.0, 8000.0, 5400.0, 5400.0];
/// The paper reads its powers off plots to 0.1 kW (so +-50 W of rounding);
/// the topology, n_Q and the inner loops are assumed (REFERENCE-SYSTEM.md).
/// 100 W allows the rounding and a modest effect of the assumptions; it is
/// not fitted to the model's numbers, which are reported by the test.
const PAPER_TOL_W: f64 = 100.0;

/// Start off-equilibrium (all omega_n = omega*), let the harness secondary
/// loop settle, step L2 and L4 by +50 %, settle again. Returns the powers
/// at both steady states.
fn secondary_scenario(fidelity: f64, h: f64) -> (Vec<f64>, Vec<f64>, Rig) {
    let mut rig = Rig::reference(fidelity);
    for i in 1..=4 {
        rig.set(&format!("dg[{i}].omega_n"), 314.0);
    }
    rig.init();
    assert!(rig.get("dg[1].omega") < 310.0, "the start must be off the secondary equilibrium");
    rig.run_secondary(6.0, h);
    let rated = rig.powers();
    for i in 1..=4 {
        assert!((rig.get(&format!("dg[{i}].omega")) - 314.0).abs() < 1e-4, "omega_{i} not restored");
    }
    assert!(rig.power_balance_error() < 1e-3, "power balance at rated load: {:e}", rig.power_balance_error());
    rig.set("load[2].scale", 1.5);
    rig.set("load[4].scale", 1.5);
    rig.run_secondary(6.0, h);
    let stepped = rig.powers();
    for i in 1..=4 {
        assert!((rig.get(&format!("dg[{i}].omega")) - 314.0).abs() < 1e-4, "omega_{i} not restored after the step");
    }
    assert!(rig.power_balance_error() < 1e-3, "power balance after the step: {:e}", rig.power_balance_error());
    (rated, stepped, rig)
}

fn check_against_paper(label: &str, rated: &[f64], stepped: &[f64]) {
    eprintln!("{label}: rated   P = {rated:.1?} W (paper {PAPER_RATED:?})");
    eprintln!("{label}: L2,L4+50% P = {stepped:.1?} W (paper {PAPER_STEPPED:?})");
    for (got, paper) in [(rated, PAPER_RATED), (stepped, PAPER_STEPPED)] {
        // Sharing in proportion to m_P: m_P1 P1 = m_P3 P3, P1 = P2, P3 = P4.
        assert!((got[0] - got[1]).abs() < 1e-3 * got[0] && (got[2] - got[3]).abs() < 1e-3 * got[2]);
        assert!((2e-3 * got[0] - 3e-3 * got[2]).abs() < 1e-3 * 2e-3 * got[0]);
        for i in 0..4 {
            assert!(
                (got[i] - paper[i]).abs() < PAPER_TOL_W,
                "{label}: DG{} gives {:.1} W, paper {} W",
                i + 1,
                got[i],
                paper[i]
            );
        }
    }
}

/// The static secondary equilibrium the dynamic runs must settle at.
fn power_flow_powers(scale_l2_l4: f64) -> Vec<f64> {
    let net = crate::testing::reference_network();
    let scale = [1.0, scale_l2_l4, 1.0, scale_l2_l4, 1.0];
    powerflow::solve(&net, powerflow::Mode::Secondary { omega: 314.0 }, &[338.8; 4], &scale).unwrap().p
}

#[test]
fn phasor_secondary_loop_reaches_paper_sharing() {
    let (rated, stepped, _) = secondary_scenario(1.0, 1e-3);
    check_against_paper("phasor", &rated, &stepped);
    for (got, pf) in [(&rated, power_flow_powers(1.0)), (&stepped, power_flow_powers(1.5))] {
        for i in 0..4 {
            assert!((got[i] - pf[i]).abs() < 1e-4 * pf[i], "settled {} vs power flow {}", got[i], pf[i]);
        }
    }
}

#[test]
fn dq_secondary_loop_reaches_paper_sharing_and_agrees_with_phasor() {
    let (rated, stepped, mut dq) = secondary_scenario(2.0, 1e-3);
    check_against_paper("dq", &rated, &stepped);
    let (rated_ph, stepped_ph, mut ph) = secondary_scenario(1.0, 1e-3);
    let mut worst = 0.0f64;
    for (a, b) in [(&rated, &rated_ph), (&stepped, &stepped_ph)] {
        for i in 0..4 {
            worst = worst.max((a[i] - b[i]).abs() / b[i]);
        }
    }
    for name in ["dg[1].Q", "dg[3].Q", "dg[1].v", "dg[4].v", "bus[3].v", "load[2].P", "network.P_loss"] {
        worst = worst.max((dq.get(name) - ph.get(name)).abs() / ph.get(name).abs());
    }
    eprintln!("dq vs phasor at steady state: largest relative difference {worst:.2e}");
    assert!(worst < 1e-2, "fidelities disagree by {worst}");
}

#[test]
fn power_balance_at_initialization() {
    for fidelity in [1.0, 2.0] {
        let mut rig = Rig::reference(fidelity);
        rig.set("load[1].scale", 0.7);
        rig.set("load[4].scale", 1.8);
        rig.set("dg[2].omega_n", 328.0);
        rig.init();
        let e = rig.power_balance_error();
        eprintln!("fidelity {fidelity}: power balance error {e:.2e}, losses {:.1} W", rig.get("network.P_loss"));
        assert!(e < 1e-3, "fidelity {fidelity}: {e}");
        assert!(rig.get("network.P_loss") > 0.0);
    }
}

#[test]
fn initialization_is_at_rest() {
    for fidelity in [1.0, 2.0] {
        let mut rig = Rig::reference(fidelity);
        rig.init();
        let before = rig.inst.values().expect("values").clone();
        for i in 1..=4 {
            assert!((rig.get(&format!("dg[{i}].omega")) - 314.0).abs() < 1e-6, "fidelity {fidelity}: omega_{i}");
        }
        // initialize is idempotent (the export layer may call it repeatedly).
        let mut again = before.clone();
        rig.plant().initialize(&mut again, 0.0, &mut mgfmu_model::VecLog::default()).unwrap();
        assert_eq!(before, again);
        for _ in 0..100 {
            rig.step(1e-3);
        }
        let outputs: Vec<(String, u32)> = rig
            .inst
            .table()
            .iter()
            .filter(|v| v.causality == mgfmu_model::fmi2::Causality::Output)
            .map(|v| (v.name.clone(), v.vr))
            .collect();
        for (name, vr) in outputs {
            let slot = rig.inst.table().get(vr).unwrap().slot as usize;
            let (a, b) = (before.real[slot], rig.inst.values().expect("values").real[slot]);
            assert!((a - b).abs() <= 1e-7 * a.abs().max(1.0), "fidelity {fidelity}: {name} drifted {a} -> {b}");
        }
    }
    // The dq derivative at the start is zero to round-off: i' = v/L ~ 1e5 A/s
    // per volt, so |dx| < 1e-3 means a voltage mismatch below 1e-8 V.
    let mut rig = Rig::reference(2.0);
    rig.init();
    let plant = rig.plant();
    let inp = Inputs { omega_n: &plant.omega_n.clone(), v_n: &plant.v_n.clone(), scale: &plant.scale.clone() };
    let net = plant.net.clone();
    if let Some(Fidelity::Dq(dq)) = plant.state.as_mut() {
        let dx = dq.derivative(&net, &inp).unwrap();
        let worst = dx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        eprintln!("dq |dx/dt| at start: {worst:.2e}");
        assert!(worst < 1e-3, "{worst}");
    } else {
        panic!("fidelity 2 must build the dq state");
    }
}

/// Step halving on a hard transient (load step and set-point step at t=0,
/// the fast LC and current-loop modes excited): the error of RK4 must fall
/// by about 2^4 = 16 per halving of the substep.
/// (Substeps of 1e-3/ceil(1e-3/h_max); the 2e-6 s run is the reference.)
#[test]
fn dq_error_falls_at_fourth_order() {
    let run = |h_max: f64| -> Vec<f64> {
        let mut rig =
            Rig::new(reference_config(), &[("fidelity", 2.0), ("solver.method_dq", 1.0), ("solver.h_max_dq", h_max)]);
        rig.init();
        rig.set("load[2].scale", 1.5);
        rig.set("load[4].scale", 0.5);
        rig.set("dg[3].v_n", 345.0);
        for _ in 0..10 {
            rig.step(1e-3);
        }
        match rig.plant().state() {
            Some(Fidelity::Dq(dq)) => dq.x.clone(),
            _ => panic!("not dq"),
        }
    };
    let reference = run(2e-6);
    let hs = [2e-4, 1e-4, 5e-5, 2.5e-5];
    let errs: Vec<f64> =
        hs.iter().map(|&h| run(h).iter().zip(&reference).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))).collect();
    let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
    let shown: Vec<String> = errs.iter().map(|e| format!("{e:.3e}")).collect();
    eprintln!("dq step halving: h_max {hs:?} -> max state error {shown:?}, ratios {ratios:.2?}");
    // Coarse substeps (h*|lambda| ~ 1 for the 8e3 rad/s current-loop mode)
    // are pre-asymptotic and converge faster than 16; the finest pair must
    // show the order itself, and no pair may converge slower.
    assert!(ratios.iter().all(|&r| r > 11.0), "a ratio below 11 (order < 3.5): {ratios:?}");
    let last = ratios[ratios.len() - 1];
    assert!((12.0..20.0).contains(&last), "finest ratio {last} is not near 16 (fourth order)");
}

#[test]
fn three_phase_convention_only_rescales_outputs() {
    let mut a = Rig::reference(1.0);
    let mut b = Rig::new(reference_config(), &[("fidelity", 1.0), ("power_convention", 2.0)]);
    for r in [&mut a, &mut b] {
        r.init();
        r.set("load[3].scale", 1.3);
        for _ in 0..50 {
            r.step(1e-3);
        }
    }
    for i in 1..=4 {
        let (pa, pb) = (a.get(&format!("dg[{i}].P")), b.get(&format!("dg[{i}].P")));
        assert!((pb - 1.5 * pa).abs() < 1e-9 * pb, "{pa} {pb}");
        assert_eq!(a.get(&format!("dg[{i}].mP_P")), b.get(&format!("dg[{i}].mP_P")));
        assert_eq!(a.get(&format!("dg[{i}].omega")), b.get(&format!("dg[{i}].omega")));
    }
}

fn build_err(edit: impl FnOnce(&mut Electrical)) -> String {
    let mut c = reference_config();
    edit(&mut c.electrical);
    match Plant::build(&c) {
        Ok(_) => panic!("the edited network must be rejected"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn invalid_networks_are_rejected_with_clear_errors() {
    let e = build_err(|e| e.line.retain(|l| l.name != "Z3"));
    assert!(e.contains("disconnected") && e.contains("3, 4, 5"), "{e}");
    let e = build_err(|e| e.dg[1].bus = 9);
    assert!(e.contains("DG2") && e.contains("bus 9") && e.contains("1..=5"), "{e}");
    let e = build_err(|e| e.load[2].bus = 0);
    assert!(e.contains("load 3 (L3)") && e.contains("bus 0"), "{e}");
    let e = build_err(|e| e.line[0].r = 0.0);
    assert!(e.contains("line 1 (Z1) resistance") && e.contains("positive"), "{e}");
    let e = build_err(|e| e.dg[0].feeder.l = -5e-3);
    assert!(e.contains("DG1") && e.contains("feeder Z7 inductance"), "{e}");
    let e = build_err(|e| e.load[0].q = 0.0);
    assert!(e.contains("load 1 (L1) reactive power"), "{e}");
    let e = build_err(|e| e.line[1].to = e.line[1].from);
    assert!(e.contains("to itself"), "{e}");
    let e = build_err(|e| e.cf = f64::NAN);
    assert!(e.contains("electrical.cf"), "{e}");
}

#[test]
fn bad_parameters_and_inputs_are_errors() {
    // Out of the declared range: refused by fmi2SetInteger, named.
    let mut rig = Rig::reference(1.0);
    let e = rig.try_set("fidelity", 3.0).unwrap_err();
    assert!(e.contains("`fidelity` = 3"), "{e}");
    // Inside the declared range but not a model the plant can build: the
    // model's own check, at initialization.
    let mut plant = rig.plant().clone();
    let mut values = rig.inst.values().expect("values").clone();
    let fidelity = rig.inst.table().vr::<i32>("fidelity").unwrap();
    values[fidelity] = 3;
    let e = plant.initialize(&mut values, 0.0, &mut mgfmu_model::VecLog::default()).unwrap_err().to_string();
    assert!(e.contains("fidelity = 3"), "{e}");
    let mut rig = Rig::reference(1.0);
    rig.set("dg[2].m_P", 0.0);
    let e = rig.try_init().unwrap_err();
    assert!(e.contains("dg[2].m_P"), "{e}");
    let mut rig = Rig::reference(2.0);
    rig.init();
    let e = rig.try_set("load[5].scale", -1.0).unwrap_err();
    assert!(e.contains("load[5].scale"), "{e}");
    let mut rig = Rig::reference(1.0);
    assert!(rig.try_set("dg[1].omega_n", f64::INFINITY).is_err());
    // The dq solver settings: checked at initialization, named.
    let mut plant = Rig::reference(2.0).plant().clone();
    let mut rig = Rig::reference(2.0);
    for (name, bad) in [("solver.method_dq", 3.0), ("solver.rtol_dq", 0.0), ("solver.rtol_dq", f64::NAN)] {
        let mut values = rig.inst.values().expect("values").clone();
        match rig.inst.table().by_name(name).unwrap().ty {
            mgfmu_model::fmi2::BaseType::Integer => values[rig.inst.table().vr::<i32>(name).unwrap()] = bad as i32,
            _ => values[rig.inst.table().vr::<f64>(name).unwrap()] = bad,
        }
        let e = plant.initialize(&mut values, 0.0, &mut mgfmu_model::VecLog::default()).unwrap_err().to_string();
        assert!(e.contains(name), "{name} = {bad}: {e}");
    }
}

#[test]
fn state_survives_serialization() {
    for fidelity in [1.0, 2.0] {
        let mut rig = Rig::reference(fidelity);
        rig.init();
        rig.set("load[2].scale", 1.5);
        rig.step(1e-3);
        let id = rig.inst.new_state_handle().unwrap();
        let bytes = rig.inst.serialize_state(id).unwrap();
        let mut copy = Rig::reference(fidelity);
        let restored = copy.inst.deserialize_state(&bytes).unwrap();
        assert_eq!(copy.inst.set_state(restored), mgfmu_model::fmi2::Status::Ok);
        copy.t = rig.t;
        rig.step(1e-3);
        copy.step(1e-3);
        assert_eq!(rig.inst.values().expect("values"), copy.inst.values().expect("values"));
    }
}

#[test]
fn built_model_metadata() {
    let config = reference_config();
    let b = Plant::build(&config).unwrap();
    assert_eq!(b.info.kind, "plant");
    assert_eq!(b.info.model_identifier, "mgfmu_plant");
    for name in [
        "dg[1].omega_n",
        "dg[4].v_n",
        "load[5].scale",
        "dg[2].omega",
        "dg[3].P",
        "dg[1].Q",
        "dg[4].mP_P",
        "dg[2].v",
        "bus[5].v",
        "load[1].P",
    ] {
        assert!(b.table.by_name(name).is_some(), "{name}");
    }
    for var in b.table.iter() {
        if var.name.ends_with(".P") || var.name.ends_with(".Q") || var.name.ends_with("P_loss") {
            assert!(var.description.contains("convention"), "{}: {}", var.name, var.description);
        }
    }
    let wn = &config.steady.omega_n;
    assert_eq!(b.table.by_name("dg[3].omega_n").unwrap().start, Some(mgfmu_model::Start::Real(wn[2])));
}

/// The dq states after every macro step of a load-step run under the
/// harness secondary loop: 0.5 s at rest, then L2 and L4 +50 %, `after`
/// seconds more. Returns (the states after the step, wall seconds of the
/// stepping).
fn dq_load_step_trajectory(params: &[(&str, f64)], h: f64, after: f64) -> (Vec<Vec<f64>>, f64) {
    let mut p = vec![("fidelity", 2.0)];
    p.extend_from_slice(params);
    let mut rig = Rig::new(reference_config(), &p);
    rig.init();
    let t0 = std::time::Instant::now();
    rig.run_secondary(0.5, h);
    rig.set("load[2].scale", 1.5);
    rig.set("load[4].scale", 1.5);
    let mut states = Vec::new();
    let steps = (after / h).round() as usize;
    for _ in 0..steps {
        rig.run_secondary(h, h);
        match rig.plant().state() {
            Some(Fidelity::Dq(dq)) => states.push(dq.x.clone()),
            _ => panic!("not dq"),
        }
    }
    (states, t0.elapsed().as_secs_f64())
}

/// Error of `got` against `reference` over a trajectory: the largest over
/// time and states of |x - x_ref| divided by the largest |x_ref| over the
/// trajectory of the state's kind, and divided by the largest |x_ref| of all
/// states. A kind is a physical quantity: delta, P_f, Q_f, phi, gamma, i_l,
/// v_o (d and q axes together: the components of one vector in a rotating
/// frame) and the branch currents (re and im); with `by_axis` the d and q
/// axes are kinds of their own (v_oq and gamma_q are near 0 at rest, so that
/// reading is far stricter).
pub(crate) fn trajectory_error(got: &[Vec<f64>], reference: &[Vec<f64>], n_dg: usize, by_axis: bool) -> (f64, f64) {
    let off = 11 * n_dg;
    let kind = |j: usize| {
        if j >= off {
            return 11;
        }
        let k = j % 11;
        match k {
            _ if by_axis => k,
            4 | 6 | 8 | 10 => k - 1,
            _ => k,
        }
    };
    let mut kind_max = [0.0f64; 12];
    let mut overall: f64 = 0.0;
    for x in reference {
        for (j, v) in x.iter().enumerate() {
            kind_max[kind(j)] = kind_max[kind(j)].max(v.abs());
            overall = overall.max(v.abs());
        }
    }
    let (mut per_kind, mut abs): (f64, f64) = (0.0, 0.0);
    for (x, r) in got.iter().zip(reference) {
        for (j, (a, b)) in x.iter().zip(r).enumerate() {
            let e = (a - b).abs();
            // delta of DG1 is identically 0 (its own frame): no kind of zeros.
            if kind_max[kind(j)] > 0.0 {
                per_kind = per_kind.max(e / kind_max[kind(j)]);
            }
            abs = abs.max(e);
        }
    }
    (per_kind, abs / overall)
}

/// The adaptive dq integrator (ROS34PW2, the default) against RK4 at the
/// 0.05 ms substep (the accuracy reference of issue 13) and at 0.0125 ms
/// (converged: RK4's own error at 0.05 ms is printed), 3 s after a load
/// step under the harness secondary loop, at macro steps 1 ms and 10 ms;
/// then the tolerance-halving table (by decades) against the converged run.
/// Measured (x86-64): per kind 8.3e-7 (1 ms) and 9.8e-7 (10 ms), of the
/// largest state 3e-8 and 5e-8; the bounds allow 20 % on per kind, 2x on
/// the other (another libm's sin/cos moves the last digits).
#[test]
fn dq_rosenbrock_meets_its_accuracy_against_rk4() {
    let rk4 = |h_max: f64| [("solver.method_dq", 1.0), ("solver.h_max_dq", h_max)];
    for h in [1e-3, 1e-2] {
        let (fine, _) = dq_load_step_trajectory(&rk4(1.25e-5), h, 3.0);
        let (reference, _) = dq_load_step_trajectory(&rk4(5e-5), h, 3.0);
        let (k_ref, o_ref) = trajectory_error(&reference, &fine, 4, false);
        let (k_axis, _) = trajectory_error(&reference, &fine, 4, true);
        eprintln!(
            "h = {h} s: RK4 0.05 ms against 0.0125 ms: per kind {k_ref:.2e} (d, q apart {k_axis:.2e}), of the largest \
             {o_ref:.2e}"
        );
        let (default, _) = dq_load_step_trajectory(&[], h, 3.0);
        let (k, o) = trajectory_error(&default, &reference, 4, false);
        let (k_axis, _) = trajectory_error(&default, &reference, 4, true);
        eprintln!(
            "h = {h} s: ROS34PW2 (defaults) against RK4 0.05 ms: per kind {k:.2e} (d, q apart {k_axis:.2e}), of the \
             largest {o:.2e}"
        );
        assert!(k <= 1.2e-6 && o <= 1e-7, "h = {h}: per kind {k:e}, of the largest {o:e}");
        let mut last = f64::INFINITY;
        for rtol in [1e-5, 1e-6, 1e-7, 1e-8] {
            let (got, _) = dq_load_step_trajectory(&[("solver.rtol_dq", rtol)], h, 3.0);
            let (k, o) = trajectory_error(&got, &fine, 4, false);
            eprintln!("h = {h} s: rtol_dq {rtol:e}: against RK4 0.0125 ms per kind {k:.2e}, of the largest {o:.2e}");
            // A third-order method: the error follows the tolerance, a decade
            // of rtol giving several times less error.
            assert!(k < last / 3.0, "rtol {rtol}: {k:e} after {last:e}");
            last = k;
        }
    }
}

/// The averaged dq step leaves the bus voltages, load powers and dx to be
/// completed when read: an importer that reads them after every step and
/// one that reads them once at the end see the same bits, and they are the
/// values of the step (not stale ones from before it).
#[test]
fn dq_on_demand_outputs_are_the_steps_own() {
    let real_vrs = |rig: &Rig| -> Vec<u32> {
        rig.inst
            .table()
            .iter()
            .filter(|v| v.ty == mgfmu_model::fmi2::BaseType::Real && v.is_computed())
            .map(|v| v.vr)
            .collect()
    };
    let mut every_step = Rig::reference(2.0);
    let mut at_the_end = Rig::reference(2.0);
    let vrs = real_vrs(&every_step);
    for rig in [&mut every_step, &mut at_the_end] {
        rig.init();
    }
    let v_bus_at_rest = at_the_end.get("bus[2].v");
    let mut read = vec![0.0; vrs.len()];
    for k in 0..200 {
        if k == 20 {
            for rig in [&mut every_step, &mut at_the_end] {
                rig.set("load[2].scale", 1.5);
            }
        }
        every_step.step(1e-3);
        at_the_end.step(1e-3);
        assert_eq!(every_step.inst.get(&vrs, &mut read), mgfmu_model::fmi2::Status::Ok);
    }
    let mut last = vec![0.0; vrs.len()];
    assert_eq!(at_the_end.inst.get(&vrs, &mut last), mgfmu_model::fmi2::Status::Ok);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&read), bits(&last));
    let v_bus = at_the_end.get("bus[2].v");
    assert!((v_bus - v_bus_at_rest).abs() > 1.0, "the load step moved bus 2: {v_bus_at_rest} -> {v_bus} V");
}

/// The KCL rows that the Rosenbrock integrator solves the dependent branch
/// currents from are invariants of f: at a state off the rest point (every
/// state moved), each row's sum of derivatives vanishes to round-off.
#[test]
fn dq_kcl_rows_are_invariants_of_f() {
    let mut rig = Rig::reference(2.0);
    rig.set("load[3].scale", 0.6);
    rig.init();
    let plant = rig.plant();
    let inp = Inputs { omega_n: &plant.omega_n.clone(), v_n: &plant.v_n.clone(), scale: &[1.3, 0.0, 0.8, 1.1, 0.9] };
    let net = plant.net.clone();
    assert_eq!(inp.scale.len(), net.load.len());
    let Some(Fidelity::Dq(dq)) = plant.state.as_mut() else { panic!("fidelity 2 must build the dq state") };
    for (k, x) in dq.x.iter_mut().enumerate() {
        *x *= 1.0 + 0.05 * ((k as f64) * 0.71).sin();
    }
    let dx = dq.derivative(&net, &inp).unwrap();
    let rows = dq.kcl_rows().to_vec();
    assert_eq!(rows.len(), 2 * net.n_bus);
    for (r, row) in rows.iter().enumerate() {
        let sum: f64 = row.iter().map(|&(s, c)| c * dx[s]).sum();
        let size: f64 = row.iter().map(|&(s, c)| (c * dx[s]).abs()).sum();
        assert!(size > 1.0, "row {r} is not exercised: {size}");
        assert!(sum.abs() <= 1e-12 * size, "row {r}: {sum:e} of {size:e}");
    }
}
