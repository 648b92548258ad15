//! Model Exchange against co-simulation on the coupled plant and controller
//! (the attack FMU is co-simulation only, so the links carry what the
//! plant measures: no attack). Both through the C interface of the same
//! binaries: co-simulation with fmi2DoStep at the reference step (Jacobi
//! exchange at each communication point), Model Exchange with an
//! integrator of this test's own (Dormand-Prince 5(4), tight tolerances,
//! error scaled by the states' nominals), the importer's job of wiring
//! outputs to inputs at every evaluation, event indicators watched and
//! time events honoured.
//!
//! The disturbance is case 3's load step: L2 and L4 up by 50 %.
//!
//! ```text
//! cargo test -p mgfmu-export --test tests agreement -- --nocapture
//! ```
//! prints the figures.

use mgfmu_testkit::fmi::*;

/// Output -> input pairs between the two FMUs (value references).
struct Wiring {
    /// controller output -> plant input
    to_plant: Vec<(u32, u32)>,
    /// plant output -> controller input
    to_controller: Vec<(u32, u32)>,
}

fn wiring(plant: &Fmu, ctrl: &Fmu) -> Wiring {
    let mut to_plant = Vec::new();
    for v in plant.table.iter().filter(|v| v.causality == Causality::Input) {
        if v.name.ends_with(".omega_n") {
            to_plant.push((ctrl.vr(&v.name), v.vr));
        }
    }
    let mut to_controller = Vec::new();
    for v in ctrl.table.iter().filter(|v| v.causality == Causality::Input) {
        // dg[j].sig is DG j's measurement; rx[i,j].sig what DG i receives
        // from j, here uncorrupted.
        let (head, sig) = v.name.split_once('.').expect("structured");
        let source = match head.strip_prefix("rx[") {
            Some(ij) => format!("dg[{}].{sig}", ij.trim_end_matches(']').split(',').nth(1).expect("i,j")),
            None => v.name.clone(),
        };
        to_controller.push((plant.vr(&source), v.vr));
    }
    assert_eq!(to_plant.len(), 4);
    assert_eq!(to_controller.len(), 8 + 16);
    Wiring { to_plant, to_controller }
}

fn get(fmu: &Fmu, c: fmi2Component, vrs: &[u32]) -> Vec<f64> {
    let mut v = vec![0.0; vrs.len()];
    assert_eq!(unsafe { fmu.c().fmi2GetReal(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) }, OK);
    v
}

fn set(fmu: &Fmu, c: fmi2Component, vrs: &[u32], v: &[f64]) {
    assert_eq!(unsafe { fmu.c().fmi2SetReal(c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }, OK);
}

/// Copy outputs to inputs along pairs.
fn pass(from: (&Fmu, fmi2Component), to: (&Fmu, fmi2Component), pairs: &[(u32, u32)]) {
    let (out, inp): (Vec<u32>, Vec<u32>) = pairs.iter().copied().unzip();
    let v = get(from.0, from.1, &out);
    set(to.0, to.1, &inp, &v);
}

/// What is compared: every DG's frequency and active power.
fn observed(plant: &Fmu) -> (Vec<String>, Vec<u32>) {
    let names: Vec<String> =
        (1..=4).flat_map(|i| [format!("dg[{i}].omega"), format!("dg[{i}].P"), format!("dg[{i}].Q")]).collect();
    let vrs = names.iter().map(|n| plant.vr(n)).collect();
    (names, vrs)
}

struct Run {
    /// Samples at the output times.
    samples: Vec<Vec<f64>>,
}

const T_STEP: f64 = 0.2;
const OUTPUT: f64 = 0.01;

fn load_step(plant: &Fmu) -> (Vec<u32>, Vec<f64>) {
    (vec![plant.vr("load[2].scale"), plant.vr("load[4].scale")], vec![1.5, 1.5])
}

fn init(fmu: &Fmu, c: fmi2Component, stop: f64) {
    unsafe {
        assert_eq!(fmu.c().fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, stop), OK);
        assert_eq!(fmu.c().fmi2EnterInitializationMode(c), OK);
    }
}

fn exit_init(pair: [(&Fmu, fmi2Component); 2], w: &Wiring) {
    let [(plant, cp), (ctrl, cc)] = pair;
    pass((ctrl, cc), (plant, cp), &w.to_plant);
    pass((plant, cp), (ctrl, cc), &w.to_controller);
    unsafe {
        assert_eq!(plant.c().fmi2ExitInitializationMode(cp), OK);
        assert_eq!(ctrl.c().fmi2ExitInitializationMode(cc), OK);
    }
}

fn co_simulation(plant: &Fmu, ctrl: &Fmu, h: f64, stop: f64) -> Run {
    let env = LogEnv::new(None);
    let w = wiring(plant, ctrl);
    let (cp, cc) = (ready(plant, &env), ready(ctrl, &env));
    init(plant, cp, stop);
    init(ctrl, cc, stop);
    exit_init([(plant, cp), (ctrl, cc)], &w);
    let (_, obs) = observed(plant);
    let (scale, stepped) = load_step(plant);
    let per_output = (OUTPUT / h).round() as usize;
    let n = (stop / h).round() as usize;
    let mut samples = vec![get(plant, cp, &obs)];
    for k in 0..n {
        let t = k as f64 * h;
        if k == (T_STEP / h).round() as usize {
            set(plant, cp, &scale, &stepped);
        }
        pass((ctrl, cc), (plant, cp), &w.to_plant);
        pass((plant, cp), (ctrl, cc), &w.to_controller);
        unsafe {
            assert_eq!(plant.c().fmi2DoStep(cp, t, h, 1), OK, "{:?}", env.take());
            assert_eq!(ctrl.c().fmi2DoStep(cc, t, h, 1), OK, "{:?}", env.take());
        }
        if (k + 1) % per_output == 0 {
            samples.push(get(plant, cp, &obs));
        }
    }
    unsafe {
        plant.c().fmi2FreeInstance(cp);
        ctrl.c().fmi2FreeInstance(cc);
    }
    assert!(errors(&env.take()).is_empty());
    Run { samples }
}

/// The two Model Exchange instances as one ODE for the integrator.
struct Me<'a> {
    plant: &'a Fmu,
    ctrl: &'a Fmu,
    cp: fmi2Component,
    cc: fmi2Component,
    w: Wiring,
    nxp: usize,
    nx: usize,
    evaluations: usize,
}

/// An ODE for [`dopri`].
trait Rhs {
    fn f(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
}

impl Rhs for Me<'_> {
    /// dx/dt at (t, x), with the outputs wired to the inputs first (the
    /// controller's outputs are states: no algebraic loop).
    fn f(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let (p, c) = (self.plant.c(), self.ctrl.c());
        let (xp, xc) = x.split_at(self.nxp);
        let (dp, dc) = dx.split_at_mut(self.nxp);
        unsafe {
            assert_eq!(p.fmi2SetTime(self.cp, t), OK);
            assert_eq!(c.fmi2SetTime(self.cc, t), OK);
            assert_eq!(p.fmi2SetContinuousStates(self.cp, xp.as_ptr(), xp.len()), OK);
            assert_eq!(c.fmi2SetContinuousStates(self.cc, xc.as_ptr(), xc.len()), OK);
            self.wire();
            assert_eq!(p.fmi2GetDerivatives(self.cp, dp.as_mut_ptr(), dp.len()), OK);
            assert_eq!(c.fmi2GetDerivatives(self.cc, dc.as_mut_ptr(), dc.len()), OK);
        }
        self.evaluations += 1;
    }
}

impl Me<'_> {
    fn wire(&self) {
        pass((self.ctrl, self.cc), (self.plant, self.cp), &self.w.to_plant);
        pass((self.plant, self.cp), (self.ctrl, self.cc), &self.w.to_controller);
    }

    fn x(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.nx];
        let (xp, xc) = x.split_at_mut(self.nxp);
        unsafe {
            assert_eq!(self.plant.c().fmi2GetContinuousStates(self.cp, xp.as_mut_ptr(), xp.len()), OK);
            assert_eq!(self.ctrl.c().fmi2GetContinuousStates(self.cc, xc.as_mut_ptr(), xc.len()), OK);
        }
        x
    }

    fn nominals(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.nx];
        let (xp, xc) = x.split_at_mut(self.nxp);
        unsafe {
            assert_eq!(self.plant.c().fmi2GetNominalsOfContinuousStates(self.cp, xp.as_mut_ptr(), xp.len()), OK);
            assert_eq!(self.ctrl.c().fmi2GetNominalsOfContinuousStates(self.cc, xc.as_mut_ptr(), xc.len()), OK);
        }
        x
    }

    fn indicators(&self) -> Vec<f64> {
        let (_, nz) = self.ctrl.me_sizes();
        let mut z = vec![0.0; nz];
        assert_eq!(unsafe { self.ctrl.c().fmi2GetEventIndicators(self.cc, z.as_mut_ptr(), nz) }, OK);
        z
    }

    /// Event Mode for both at the current time, with `change` applied
    /// there; the event iteration; back to Continuous-Time Mode. Returns
    /// the earliest next time event.
    fn event(&mut self, change: impl FnOnce(&Self)) -> Option<f64> {
        let mut next: Option<f64> = None;
        unsafe {
            for (fmu, c) in [(self.plant, self.cp), (self.ctrl, self.cc)] {
                assert_eq!(fmu.c().fmi2EnterEventMode(c), OK);
            }
            change(self);
            self.wire();
            for (fmu, c) in [(self.plant, self.cp), (self.ctrl, self.cc)] {
                let mut info = std::mem::zeroed::<fmi2EventInfo>();
                info.newDiscreteStatesNeeded = 1;
                while info.newDiscreteStatesNeeded != 0 {
                    assert_eq!(fmu.c().fmi2NewDiscreteStates(c, &mut info), OK);
                    assert_eq!(info.terminateSimulation, 0);
                }
                if info.nextEventTimeDefined != 0 {
                    next = Some(next.map_or(info.nextEventTime, |t: f64| t.min(info.nextEventTime)));
                }
                assert_eq!(fmu.c().fmi2EnterContinuousTimeMode(c), OK);
            }
        }
        next
    }
}

// Dormand-Prince 5(4).
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Integrate from t0 to t1 (no event inside); returns the state at t1.
fn dopri(me: &mut impl Rhs, t0: f64, t1: f64, x0: &[f64], h: &mut f64, rtol: f64, nominal: &[f64]) -> Vec<f64> {
    let n = x0.len();
    let (mut t, mut x) = (t0, x0.to_vec());
    let mut k = vec![vec![0.0; n]; 7];
    let mut xs = vec![0.0; n];
    me.f(t, &x, &mut k[0]);
    while t < t1 - 1e-14 {
        let hh = h.min(t1 - t);
        for s in 1..7 {
            for i in 0..n {
                xs[i] = x[i] + hh * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
            }
            let (_, rest) = k.split_at_mut(s);
            me.f(t + C[s] * hh, &xs, &mut rest[0]);
        }
        // xs is the 5th-order solution (FSAL: k[6] = f(t + hh, xs)).
        let err = ((0..n)
            .map(|i| {
                let e = hh * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
                let scale = rtol * (x[i].abs().max(xs[i].abs()) + nominal[i] * 1e-3);
                (e / scale).powi(2)
            })
            .sum::<f64>()
            / n as f64)
            .sqrt();
        if err <= 1.0 {
            t += hh;
            x.copy_from_slice(&xs);
            k[0] = k[6].clone();
        }
        // A rejected step keeps k[0] = f(t, x).
        *h = hh * (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
    }
    x
}

fn model_exchange(plant: &Fmu, ctrl: &Fmu, rtol: f64, stop: f64) -> (Run, usize) {
    let env = LogEnv::new(None);
    let w = wiring(plant, ctrl);
    let (cp, cc) = (instantiate_me(plant, &env), instantiate_me(ctrl, &env));
    init(plant, cp, stop);
    init(ctrl, cc, stop);
    exit_init([(plant, cp), (ctrl, cc)], &w);
    let nxp = plant.me_sizes().0;
    let nx = nxp + ctrl.me_sizes().0;
    let mut me = Me { plant, ctrl, cp, cc, w, nxp, nx, evaluations: 0 };
    let mut next_time_event = me.event(|_| {});
    let (_, obs) = observed(plant);
    let (scale, stepped) = load_step(plant);
    let nominal = me.nominals();
    let mut samples = vec![get(plant, cp, &obs)];
    let mut x = me.x();
    let mut h = 1e-5;
    let mut z = me.indicators();
    let n_out = (stop / OUTPUT).round() as usize;
    let mut state_events = 0;
    let mut t = 0.0;
    for k in 1..=n_out {
        let t_out = k as f64 * OUTPUT;
        while t < t_out - 1e-12 {
            // Land on the load step and on time events.
            let mut t1 = t_out;
            if t < T_STEP - 1e-12 && T_STEP < t1 {
                t1 = T_STEP;
            }
            if let Some(te) = next_time_event.filter(|&te| te < t1) {
                t1 = te;
            }
            x = dopri(&mut me, t, t1, &x, &mut h, rtol, &nominal);
            t = t1;
            me.f(t, &x, &mut vec![0.0; nx]);
            let z1 = me.indicators();
            let crossed = z.iter().zip(&z1).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
            state_events += usize::from(crossed);
            let at_step = (t - T_STEP).abs() < 1e-12;
            let at_time_event = next_time_event.is_some_and(|te| (t - te).abs() < 1e-12);
            if at_step || at_time_event || crossed {
                next_time_event = me.event(|me| {
                    if at_step {
                        set(me.plant, me.cp, &scale, &stepped);
                    }
                });
                x = me.x();
                z = me.indicators();
            } else {
                z = z1;
            }
        }
        samples.push(get(plant, cp, &obs));
    }
    assert_eq!(state_events, 0, "no attack: no residual crosses its threshold");
    unsafe {
        plant.c().fmi2FreeInstance(cp);
        ctrl.c().fmi2FreeInstance(cc);
    }
    assert!(errors(&env.take()).is_empty());
    (Run { samples }, me.evaluations)
}

/// The largest relative difference per signal over the samples in [from, to].
fn worst(a: &Run, b: &Run, from: f64, to: f64) -> Vec<f64> {
    let (i0, i1) = ((from / OUTPUT).round() as usize, (to / OUTPUT).round() as usize);
    (0..a.samples[0].len())
        .map(|s| {
            (i0..=i1)
                .map(|i| {
                    let (x, y) = (a.samples[i][s], b.samples[i][s]);
                    (x - y).abs() / x.abs().max(y.abs()).max(1e-300)
                })
                .fold(0.0, f64::max)
        })
        .collect()
}

/// Where the load step is compared, and how long the run settles.
const ALONG: f64 = 1.2;
const SETTLED: f64 = 200.0;

#[test]
fn model_exchange_agrees_with_co_simulation() {
    let plant = Fmu::export(Kind::Plant);
    let ctrl = Fmu::export(Kind::Controller);
    let cs = co_simulation(&plant, &ctrl, 1e-3, SETTLED);
    let cs_fine = co_simulation(&plant, &ctrl, 1e-4, ALONG);
    let (me, evaluations) = model_exchange(&plant, &ctrl, 1e-10, SETTLED);
    let (names, _) = observed(&plant);
    let along = worst(&me, &cs, T_STEP, ALONG);
    let along_fine = worst(&me, &cs_fine, T_STEP, ALONG);
    let steady = worst(&me, &cs, SETTLED, SETTLED);
    // How far from a rest point the end is: the change over the last second.
    let last = me.samples.len() - 1;
    let second_before = last - (1.0 / OUTPUT).round() as usize;
    println!("Model Exchange (Dormand-Prince 5(4), rtol 1e-10, {evaluations} evaluations) vs co-simulation,");
    println!("largest relative difference; load step (L2, L4 +50 %) at t = {T_STEP} s:");
    println!(
        "{:>12} {:>22} {:>22} {:>16} {:>16}",
        "signal", "step..1.2 s, h=1e-3", "step..1.2 s, h=1e-4", "settled", "ME drift, last 1 s"
    );
    for (k, name) in names.iter().enumerate() {
        let (a, b) = (me.samples[last][k], me.samples[second_before][k]);
        let moved = (a - b).abs() / a.abs().max(b.abs());
        println!("{name:>12} {:>22.3e} {:>22.3e} {:>16.3e} {:>16.3e}", along[k], along_fine[k], steady[k], moved);
    }
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    assert!(max(&steady) <= 1e-9, "steady state: {steady:?}");
    // Co-simulation's error is that of its zero-order-hold coupling, first
    // order in h (the h = 1e-3 column is ten times the h = 1e-4 one).
    assert!(max(&along_fine) <= 1e-4, "along the load step: {along_fine:?}");
    assert!(max(&along) > 3.0 * max(&along_fine), "co-simulation converges to Model Exchange as h shrinks");
    // The load step moves the powers by tens of percent: the agreement is
    // not that of two constants.
    let p2 = names.iter().position(|n| n == "dg[2].P").expect("dg[2].P");
    let (before, after) = (me.samples[(T_STEP / OUTPUT) as usize][p2], me.samples[last][p2]);
    assert!((after - before).abs() > 0.05 * before.abs(), "{before} -> {after}");
}

/// The plant alone in Model Exchange (its inputs held by the importer).
struct PlantOnly<'a> {
    fmu: &'a Fmu,
    c: fmi2Component,
}

impl Rhs for PlantOnly<'_> {
    fn f(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        let f = self.fmu.c();
        unsafe {
            assert_eq!(f.fmi2SetTime(self.c, t), OK);
            assert_eq!(f.fmi2SetContinuousStates(self.c, x.as_ptr(), x.len()), OK);
            assert_eq!(f.fmi2GetDerivatives(self.c, dx.as_mut_ptr(), dx.len()), OK);
        }
    }
}

/// The averaged-dq fidelity (parameter `fidelity` = 2) through the same
/// Model Exchange interface: the plant alone, set-points held, case 3's
/// load step at 20 ms; Dormand-Prince at rtol 1e-10 against co-simulation
/// at h = 1e-4 (which integrates with the plant's default, ROS34PW2 at
/// solver.rtol_dq = 1e-6, and has no coupling here, so the two differ by
/// integration error only).
#[test]
fn averaged_dq_model_exchange_agrees_with_co_simulation() {
    const STEP_AT: f64 = 0.02;
    const END: f64 = 0.1;
    const EVERY: f64 = 1e-3;
    let plant = Fmu::export(Kind::Plant);
    let f = plant.c();
    let env = LogEnv::new(None);
    let fidelity = plant.vr("fidelity");
    let (_, obs) = observed(&plant);
    let (scale, stepped) = load_step(&plant);
    let dq = |c: fmi2Component| unsafe {
        init(&plant, c, END);
        assert_eq!(f.fmi2SetInteger(c, &fidelity, 1, &2), OK);
        assert_eq!(f.fmi2ExitInitializationMode(c), OK, "{:?}", env.take());
    };
    // Co-simulation.
    let cs = ready(&plant, &env);
    dq(cs);
    let h = 1e-4;
    let mut cs_samples = vec![get(&plant, cs, &obs)];
    let n = (END / h).round() as usize;
    for k in 0..n {
        if k == (STEP_AT / h).round() as usize {
            set(&plant, cs, &scale, &stepped);
        }
        assert_eq!(unsafe { f.fmi2DoStep(cs, k as f64 * h, h, 1) }, OK);
        if (k + 1) % (EVERY / h).round() as usize == 0 {
            cs_samples.push(get(&plant, cs, &obs));
        }
    }
    // Model Exchange.
    let me = instantiate_me(&plant, &env);
    dq(me);
    let nx = plant.me_sizes().0;
    let mut info = unsafe { std::mem::zeroed::<fmi2EventInfo>() };
    let mut x = vec![0.0; nx];
    let mut nominal = vec![0.0; nx];
    unsafe {
        assert_eq!(f.fmi2NewDiscreteStates(me, &mut info), OK);
        assert_eq!(f.fmi2EnterContinuousTimeMode(me), OK);
        assert_eq!(f.fmi2GetContinuousStates(me, x.as_mut_ptr(), nx), OK);
        assert_eq!(f.fmi2GetNominalsOfContinuousStates(me, nominal.as_mut_ptr(), nx), OK);
    }
    let mut ode = PlantOnly { fmu: &plant, c: me };
    let mut me_samples = vec![get(&plant, me, &obs)];
    let (mut t, mut hh) = (0.0, 1e-6);
    for k in 1..=(END / EVERY).round() as usize {
        let t1 = k as f64 * EVERY;
        x = dopri(&mut ode, t, t1, &x, &mut hh, 1e-10, &nominal);
        t = t1;
        ode.f(t, &x, &mut vec![0.0; nx]);
        if (t - STEP_AT).abs() < 1e-12 {
            unsafe {
                assert_eq!(f.fmi2EnterEventMode(me), OK);
                set(&plant, me, &scale, &stepped);
                assert_eq!(f.fmi2NewDiscreteStates(me, &mut info), OK);
                assert_eq!(f.fmi2EnterContinuousTimeMode(me), OK);
            }
        }
        me_samples.push(get(&plant, me, &obs));
    }
    unsafe {
        f.fmi2FreeInstance(cs);
        f.fmi2FreeInstance(me);
    }
    assert!(errors(&env.take()).is_empty());
    let (names, _) = observed(&plant);
    let worst: Vec<f64> = (0..names.len())
        .map(|s| {
            me_samples
                .iter()
                .zip(&cs_samples)
                .map(|(a, b)| (a[s] - b[s]).abs() / a[s].abs().max(b[s].abs()).max(1e-300))
                .fold(0.0, f64::max)
        })
        .collect();
    println!("averaged dq, plant alone, load step at {STEP_AT} s, to {END} s: largest relative difference");
    for (name, w) in names.iter().zip(&worst) {
        println!("{name:>12} {w:.3e}");
    }
    let p2 = names.iter().position(|n| n == "dg[2].P").expect("dg[2].P");
    let at_step = (STEP_AT / EVERY).round() as usize;
    let moved = (me_samples[me_samples.len() - 1][p2] - me_samples[at_step][p2]).abs();
    assert!(moved > 0.05 * me_samples[at_step][p2].abs(), "the load step moves the power");
    assert!(worst.iter().all(|w| *w <= 1e-6), "{worst:?}");
}
