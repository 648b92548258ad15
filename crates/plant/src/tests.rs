//! Plant tests: they drive the model through `SimModel` as an FMU would.

use super::*;
use crate::fmu::VecLog;

struct Rig {
    plant: Plant,
    table: VariableTable,
    values: Values,
    t: f64,
    log: VecLog,
}

impl Rig {
    fn new(system: &System, params: &[(&str, f64)]) -> Rig {
        let (plant, table) = Plant::new(system).unwrap();
        let values = table.start_values();
        let mut rig = Rig { plant, table, values, t: 0.0, log: VecLog::default() };
        for &(name, v) in params {
            rig.set(name, v);
        }
        rig
    }
    fn reference(fidelity: f64) -> Rig {
        Rig::new(&System::reference(), &[("fidelity", fidelity)])
    }
    fn vr(&self, name: &str) -> Vr {
        self.table.by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
    }
    fn set(&mut self, name: &str, v: f64) {
        let vr = self.vr(name);
        self.values.set(vr, v);
    }
    fn get(&self, name: &str) -> f64 {
        self.values.get(self.vr(name))
    }
    fn init(&mut self) {
        self.plant.initialize(&mut self.values, 0.0, &mut self.log).unwrap();
    }
    fn step(&mut self, h: f64) {
        self.plant.do_step(&mut self.values, self.t, h, &mut self.log).unwrap();
        self.t += h;
    }
    fn n_dg(&self) -> usize {
        self.plant.network().n_dg()
    }
    fn powers(&self) -> Vec<f64> {
        (1..=self.n_dg()).map(|i| self.get(&format!("dg[{i}].P"))).collect()
    }
    /// Run with a simple centralised secondary loop in the harness:
    /// integral action on omega_n that restores omega* and equalises m_P*P.
    fn run_secondary(&mut self, seconds: f64, h: f64) {
        let n = self.n_dg();
        let (k_w, k_p) = (4.0, 4.0);
        let steps = (seconds / h).round() as usize;
        for _ in 0..steps {
            let w: Vec<f64> = (1..=n).map(|i| self.get(&format!("dg[{i}].omega"))).collect();
            let mp: Vec<f64> = (1..=n).map(|i| self.get(&format!("dg[{i}].mP_P"))).collect();
            let mean = mp.iter().sum::<f64>() / n as f64;
            for i in 0..n {
                let name = format!("dg[{}].omega_n", i + 1);
                let wn = self.get(&name) + h * (k_w * (314.0 - w[i]) - k_p * (mp[i] - mean));
                self.set(&name, wn);
            }
            self.step(h);
        }
    }
    fn power_balance_error(&self) -> f64 {
        let gen: f64 = self.powers().iter().sum();
        let nl = self.plant.network().load.len();
        let load: f64 = (1..=nl).map(|k| self.get(&format!("load[{k}].P"))).sum();
        let loss = self.get("network.P_loss");
        (gen - load - loss).abs() / gen
    }
}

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
            assert!((got[i] - paper[i]).abs() < PAPER_TOL_W, "{label}: DG{} gives {:.1} W, paper {} W", i + 1, got[i], paper[i]);
        }
    }
}

/// The static secondary equilibrium the dynamic runs must settle at.
fn power_flow_powers(scale_l2_l4: f64) -> Vec<f64> {
    let net = Network::from_system(&System::reference()).unwrap();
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
    let (rated, stepped, dq) = secondary_scenario(2.0, 1e-3);
    check_against_paper("dq", &rated, &stepped);
    let (rated_ph, stepped_ph, ph) = secondary_scenario(1.0, 1e-3);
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
    let mut rig = Rig::new(&generated_system(16, 3), &[]);
    rig.init();
    assert!(rig.power_balance_error() < 1e-3);
}

#[test]
fn initialization_is_at_rest() {
    for fidelity in [1.0, 2.0] {
        let mut rig = Rig::reference(fidelity);
        rig.init();
        let before: Vec<f64> = rig.values.0.clone();
        for i in 1..=4 {
            assert!((rig.get(&format!("dg[{i}].omega")) - 314.0).abs() < 1e-6, "fidelity {fidelity}: omega_{i}");
        }
        // initialize is idempotent (the export layer may call it repeatedly).
        rig.init();
        assert_eq!(before, rig.values.0);
        for _ in 0..100 {
            rig.step(1e-3);
        }
        for (k, var) in rig.table.iter().enumerate() {
            if var.causality == crate::fmu::Causality::Output {
                let (a, b) = (before[k], rig.values.0[k]);
                assert!((a - b).abs() <= 1e-7 * a.abs().max(1.0), "fidelity {fidelity}: {} drifted {a} -> {b}", var.name);
            }
        }
    }
    // The dq derivative at the start is zero to round-off: i' = v/L ~ 1e5 A/s
    // per volt, so |dx| < 1e-3 means a voltage mismatch below 1e-8 V.
    let mut rig = Rig::reference(2.0);
    rig.init();
    let inp = Inputs { omega_n: &rig.plant.omega_n.clone(), v_n: &rig.plant.v_n.clone(), scale: &rig.plant.scale.clone() };
    let net = rig.plant.net.clone();
    if let Some(Fidelity::Dq(dq)) = rig.plant.state.as_mut() {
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
        let mut rig = Rig::new(&System::reference(), &[("fidelity", 2.0), ("solver.h_max_dq", h_max)]);
        rig.init();
        rig.set("load[2].scale", 1.5);
        rig.set("load[4].scale", 0.5);
        rig.set("dg[3].v_n", 345.0);
        for _ in 0..10 {
            rig.step(1e-3);
        }
        match rig.plant.state() {
            Some(Fidelity::Dq(dq)) => dq.x.clone(),
            _ => panic!("not dq"),
        }
    };
    let reference = run(2e-6);
    let hs = [2e-4, 1e-4, 5e-5, 2.5e-5];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| run(h).iter().zip(&reference).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())))
        .collect();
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
    let mut b = Rig::new(&System::reference(), &[("fidelity", 1.0), ("power_convention", 2.0)]);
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

fn build_err(edit: impl FnOnce(&mut System)) -> String {
    let mut s = System::reference();
    edit(&mut s);
    match build(&s) {
        Ok(_) => panic!("the edited system must be rejected"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn invalid_networks_are_rejected_with_clear_errors() {
    let e = build_err(|s| s.electrical.line.retain(|l| l.name != "Z3"));
    assert!(e.contains("disconnected") && e.contains("3, 4, 5"), "{e}");
    let e = build_err(|s| s.electrical.dg[1].bus = 9);
    assert!(e.contains("DG2") && e.contains("bus 9") && e.contains("1..=5"), "{e}");
    let e = build_err(|s| s.electrical.load[2].bus = 0);
    assert!(e.contains("load 3 (L3)") && e.contains("bus 0"), "{e}");
    let e = build_err(|s| s.electrical.line[0].r = 0.0);
    assert!(e.contains("line 1 (Z1) resistance") && e.contains("positive"), "{e}");
    let e = build_err(|s| s.electrical.dg[0].feeder.l = -5e-3);
    assert!(e.contains("DG1") && e.contains("feeder Z7 inductance"), "{e}");
    let e = build_err(|s| s.electrical.load[0].q = 0.0);
    assert!(e.contains("load 1 (L1) reactive power"), "{e}");
    let e = build_err(|s| s.electrical.line[1].to = s.electrical.line[1].from);
    assert!(e.contains("to itself"), "{e}");
    let e = build_err(|s| s.electrical.cf = f64::NAN);
    assert!(e.contains("electrical.cf"), "{e}");
}

#[test]
fn bad_parameters_and_inputs_are_errors() {
    let mut rig = Rig::reference(3.0);
    let e = rig.plant.initialize(&mut rig.values, 0.0, &mut rig.log).unwrap_err().to_string();
    assert!(e.contains("fidelity = 3"), "{e}");
    let mut rig = Rig::reference(1.0);
    rig.set("dg[2].m_P", 0.0);
    let e = rig.plant.initialize(&mut rig.values, 0.0, &mut rig.log).unwrap_err().to_string();
    assert!(e.contains("dg[2].m_P"), "{e}");
    let mut rig = Rig::reference(2.0);
    rig.init();
    rig.set("load[5].scale", -1.0);
    let e = rig.plant.do_step(&mut rig.values, 0.0, 1e-3, &mut rig.log).unwrap_err().to_string();
    assert!(e.contains("load[5].scale"), "{e}");
    let mut rig = Rig::reference(1.0);
    rig.set("dg[1].omega_n", f64::INFINITY);
    assert!(rig.plant.initialize(&mut rig.values, 0.0, &mut rig.log).is_err());
}

#[test]
fn state_survives_serialization() {
    for fidelity in [1.0, 2.0] {
        let mut rig = Rig::reference(fidelity);
        rig.init();
        rig.set("load[2].scale", 1.5);
        rig.step(1e-3);
        let saved = crate::fmu::Model::save(&rig.plant).unwrap();
        let mut copy = rig.plant.clone();
        crate::fmu::Model::load(&mut copy, saved).unwrap();
        let mut values2 = rig.values.clone();
        rig.step(1e-3);
        copy.do_step(&mut values2, 1e-3, 1e-3, &mut rig.log).unwrap();
        assert_eq!(rig.values.0, values2.0);
    }
}

#[test]
fn generated_systems_are_valid_and_start_at_rest() {
    for (n, seed) in [(1, 1), (2, 5), (16, 7), (64, 11)] {
        let s = generated_system(n, seed);
        s.validate().unwrap();
        assert_eq!(s.n_dg(), n);
        assert_eq!(s.attack.links.len(), if n >= 2 { n } else { 0 });
        let again = System::from_toml(&s.to_toml(), "generated").unwrap();
        assert_eq!(again, s);
        let wn = steady_state_setpoints(&s).unwrap();
        assert!(wn.iter().all(|w| (w - wn[0]).abs() < 1e-6), "{wn:?}");
        let mut rig = Rig::new(&s, &[]);
        rig.init();
        for _ in 0..20 {
            rig.step(1e-3);
        }
        for i in 1..=n {
            let w = rig.get(&format!("dg[{i}].omega"));
            assert!((w - 314.0).abs() < 1e-6, "n = {n}: omega_{i} = {w}");
        }
    }
}

#[test]
fn built_model_metadata() {
    let b = build(&System::reference()).unwrap();
    assert_eq!(b.info.kind, "plant");
    assert_eq!(b.info.model_identifier, crate::models::Kind::Plant.model_identifier());
    for name in ["dg[1].omega_n", "dg[4].v_n", "load[5].scale", "dg[2].omega", "dg[3].P", "dg[1].Q", "dg[4].mP_P", "dg[2].v", "bus[5].v", "load[1].P"] {
        assert!(b.table.by_name(name).is_some(), "{name}");
    }
    for var in b.table.iter() {
        if var.name.ends_with(".P") || var.name.ends_with(".Q") || var.name.ends_with("P_loss") {
            assert!(var.description.contains("convention"), "{}: {}", var.name, var.description);
        }
    }
    let wn = steady_state_setpoints(&System::reference()).unwrap();
    assert_eq!(b.table.by_name("dg[3].omega_n").unwrap().start, Some(wn[2]));
}

