//! The resilient controller driven directly through `SimModel`, closed over
//! simple plants simulated here: the ideal plants (omega = omega_n,
//! or m_P P' = u_P) and a quasi-static droop network with the power filter,
//! which reproduces the fast frequency transients of a load step. A master
//! is mimicked: Jacobi coupling delays what Sigma delivers by one macro step
//! (rx(t_k) = tx(t_{k-1}) + d(t_k)); `lag = 0` is the exact coupling.
//!
//! Run with `cargo test -p mgfmu-controller --test tests -- --nocapture` to
//! see the figures.

use mgfmu_controller::{Controller, ControllerConfig};
use mgfmu_model::fmi2::{BaseType, Causality};
use mgfmu_model::{Built, Level, ModelError, SimModel, ValueType, Values, Variable, VecLog, Vr};
use mgfmu_system::resolve::{resolve_one, Kind, ModelConfig};
use mgfmu_system::System;
use nalgebra::{DMatrix, DVector};

// ---------------------------------------------------------------- harness

/// The controller's configuration for `system`, as an export resolves it.
fn controller_config(system: &System) -> ControllerConfig {
    match resolve_one(system, Kind::Controller).expect("the controller configuration resolves") {
        ModelConfig::Controller(config) => config,
        other => panic!("resolved a {:?} configuration for the controller", other.kind()),
    }
}

fn build(system: &System) -> Result<Built<Controller>, ModelError> {
    Controller::build(&controller_config(system))
}

/// The controller model with its values and log, driven through `SimModel`.
struct Ctl {
    built: Built<Controller>,
    v: Values,
    log: VecLog,
}

impl Ctl {
    fn new(system: &System) -> Ctl {
        let built = build(system).expect("controller builds");
        let v = built.table.start_values();
        Ctl { built, v, log: VecLog::default() }
    }
    fn vr<T: ValueType>(&self, name: &str) -> Vr<T> {
        self.built.table.vr::<T>(name).unwrap_or_else(|| panic!("no {:?} variable {name}", T::BASE))
    }
    fn variable(&self, name: &str) -> &Variable {
        self.built.table.by_name(name).unwrap_or_else(|| panic!("no variable {name}"))
    }
    fn base_type(&self, name: &str) -> BaseType {
        self.variable(name).ty
    }
    /// Set any numeric variable from a number (Booleans: nonzero is true),
    /// telling the model when a parameter changed, as the export layer does.
    fn set(&mut self, name: &str, x: f64) {
        match self.base_type(name) {
            BaseType::Real => {
                let vr = self.vr::<f64>(name);
                self.v[vr] = x;
            }
            BaseType::Integer => {
                assert_eq!(x.fract(), 0.0, "{name} is an Integer");
                let vr = self.vr::<i32>(name);
                self.v[vr] = x as i32;
            }
            BaseType::Boolean => {
                let vr = self.vr::<bool>(name);
                self.v[vr] = x != 0.0;
            }
            other => panic!("{name} is a {other:?}"),
        }
        if self.variable(name).causality == Causality::Parameter {
            self.built.model.parameters_changed();
        }
    }
    /// Any numeric variable as a number (Booleans read 0 or 1).
    fn get(&self, name: &str) -> f64 {
        match self.base_type(name) {
            BaseType::Real => self.v[self.vr::<f64>(name)],
            BaseType::Integer => f64::from(self.v[self.vr::<i32>(name)]),
            BaseType::Boolean => f64::from(u8::from(self.v[self.vr::<bool>(name)])),
            other => panic!("{name} is a {other:?}"),
        }
    }
    fn warnings(&self) -> Vec<&str> {
        self.log.0.iter().filter(|(l, _)| *l == Level::Warning).map(|(_, m)| m.as_str()).collect()
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Signal {
    Omega,
    MpP,
}

/// One attacked link: d' = f d + g . s (s the plant's omega or m_P P).
struct LinkAttack {
    link: usize,
    signal: Signal,
    f: f64,
    g: Vec<f64>,
    t_on: f64,
    d_on: f64,
    d: f64,
    on: bool,
}

/// The paper's node-form power attack: d in R^n, d' = F d + G x, and link
/// j -> i carries x_j + d_i - d_j, so node i receives (L d)_i in total.
struct NodeAttack {
    f: Vec<f64>,
    g: Vec<Vec<f64>>,
    d: Vec<f64>,
}

enum Plant {
    /// omega_i = omega_n_i; m_P P held at x.
    IdealFreq { x: Vec<f64> },
    /// m_P,i P_i' = u_P_i, i.e. x = x0 + omega_n - omega_n0; omega = omega*.
    IdealPower { x0: Vec<f64>, omega_n0: Vec<f64> },
    /// Lossless quasi-static droop network: all DGs at one frequency,
    /// sum P = load(t), P measured through the low-pass omega_c; omega =
    /// omega_n - m_P P_meas. The plant sees omega_n of the previous
    /// communication point (Jacobi).
    Droop { m: Vec<f64>, omega_c: f64, p_meas: Vec<f64>, omega_n_in: Vec<f64>, load: Box<dyn Fn(f64) -> f64> },
}

struct Loop {
    ctl: Ctl,
    /// (receiver, sender), 0-based.
    links: Vec<(usize, usize)>,
    lag: usize,
    plant: Plant,
    attacks: Vec<LinkAttack>,
    node_attack: Option<NodeAttack>,
    omega_star: f64,
    vr_omega: Vec<Vr<f64>>,
    vr_x: Vec<Vr<f64>>,
    vr_rx_omega: Vec<Vr<f64>>,
    vr_rx_x: Vec<Vr<f64>>,
    vr_omega_n: Vec<Vr<f64>>,
    vr_alarm: Vec<Vr<bool>>,
    prev: Option<(Vec<f64>, Vec<f64>)>,
}

impl Loop {
    fn new(system: &System, ctl: Ctl, plant: Plant, lag: usize) -> Loop {
        let links: Vec<(usize, usize)> =
            system.communication.directed_links().iter().map(|&(i, j)| (i - 1, j - 1)).collect();
        let n = system.n_dg();
        let reals = |f: &dyn Fn(usize) -> String, k: usize| -> Vec<Vr<f64>> { (0..k).map(|i| ctl.vr(&f(i))).collect() };
        let lr = &links;
        let ln = |s: &'static str| move |l: usize| format!("rx[{},{}].{s}", lr[l].0 + 1, lr[l].1 + 1);
        let vr_omega = reals(&|i| format!("dg[{}].omega", i + 1), n);
        let vr_x = reals(&|i| format!("dg[{}].mP_P", i + 1), n);
        let vr_omega_n = reals(&|i| format!("dg[{}].omega_n", i + 1), n);
        let vr_rx_omega = reals(&ln("omega"), links.len());
        let vr_rx_x = reals(&ln("mP_P"), links.len());
        let vr_alarm: Vec<Vr<bool>> = (0..links.len()).map(|l| ctl.vr(&ln("alarm")(l))).collect();
        Loop {
            ctl,
            links,
            lag,
            plant,
            attacks: Vec::new(),
            node_attack: None,
            omega_star: system.omega_star,
            vr_omega,
            vr_x,
            vr_rx_omega,
            vr_rx_x,
            vr_omega_n,
            vr_alarm,
            prev: None,
        }
    }

    fn link_index(&self, receiver: usize, sender: usize) -> usize {
        self.links.iter().position(|&l| l == (receiver - 1, sender - 1)).expect("link exists")
    }

    /// The paper's LTI frequency (or power) attack, component k on
    /// `system.attack.links[k]`, all switched on at t_on with d(t_on) = d_on[k].
    fn add_lti(&mut self, system: &System, signal: Signal, comps: &[usize], t_on: f64, d_on: &[f64]) {
        let (f, g) = match signal {
            Signal::Omega => (&system.attack.f_omega, &system.attack.g_omega),
            Signal::MpP => (&system.attack.f_p, &system.attack.g_p),
        };
        for (c, &k) in comps.iter().enumerate() {
            for (q, &fq) in f[k].iter().enumerate() {
                assert!(q == k || fq == 0.0, "the harness integrates diagonal F only");
            }
            let [s, r] = system.attack.links[k];
            let link = self.link_index(r, s);
            self.attacks.push(LinkAttack {
                link,
                signal,
                f: f[k][k],
                g: g[k].clone(),
                t_on,
                d_on: d_on[c],
                d: 0.0,
                on: false,
            });
        }
    }

    fn omega_n(&self) -> Vec<f64> {
        self.vr_omega_n.iter().map(|&vr| self.ctl.v[vr]).collect()
    }

    /// The plant's outputs (omega, m_P P) at the current communication point.
    fn plant_outputs(&self) -> (Vec<f64>, Vec<f64>) {
        let wn = self.omega_n();
        match &self.plant {
            Plant::IdealFreq { x } => (wn, x.clone()),
            Plant::IdealPower { x0, omega_n0 } => {
                let x = (0..wn.len()).map(|i| x0[i] + wn[i] - omega_n0[i]).collect();
                (vec![self.omega_star; wn.len()], x)
            }
            Plant::Droop { m, p_meas, omega_n_in, .. } => {
                let x: Vec<f64> = (0..m.len()).map(|i| m[i] * p_meas[i]).collect();
                let w = (0..m.len()).map(|i| omega_n_in[i] - x[i]).collect();
                (w, x)
            }
        }
    }

    fn run(&mut self, t_end: f64, h: f64, mut observe: impl FnMut(f64, &Ctl)) {
        // A first initialization gives omega_n(0), which the ideal plants
        // need for their outputs; the second (below) sees the plant's inputs.
        {
            let c = &mut self.ctl;
            c.built.model.initialize(&mut c.v, 0.0, &mut c.log).expect("initialize");
        }
        let steps = (t_end / h).round() as usize;
        for k in 0..steps {
            let t = k as f64 * h;
            let (w, x) = self.plant_outputs();
            for a in &mut self.attacks {
                if !a.on && t >= a.t_on - 1e-9 {
                    a.on = true;
                    a.d = a.d_on;
                }
            }
            let (w_tx, x_tx) = match (&self.prev, self.lag) {
                (Some(p), 1) => p.clone(),
                _ => (w.clone(), x.clone()),
            };
            let mut rx_w: Vec<f64> = self.links.iter().map(|&(_, j)| w_tx[j]).collect();
            let mut rx_x: Vec<f64> = self.links.iter().map(|&(_, j)| x_tx[j]).collect();
            for a in &self.attacks {
                if a.on {
                    match a.signal {
                        Signal::Omega => rx_w[a.link] += a.d,
                        Signal::MpP => rx_x[a.link] += a.d,
                    }
                }
            }
            if let Some(na) = &self.node_attack {
                for (l, &(i, j)) in self.links.iter().enumerate() {
                    rx_x[l] += na.d[i] - na.d[j];
                }
            }
            let n = w.len();
            for i in 0..n {
                self.ctl.v[self.vr_omega[i]] = w[i];
                self.ctl.v[self.vr_x[i]] = x[i];
            }
            for l in 0..self.links.len() {
                self.ctl.v[self.vr_rx_omega[l]] = rx_w[l];
                self.ctl.v[self.vr_rx_x[l]] = rx_x[l];
            }
            if k == 0 {
                let c = &mut self.ctl;
                c.built.model.initialize(&mut c.v, 0.0, &mut c.log).expect("initialize");
            }
            let wn_t = self.omega_n();
            {
                let c = &mut self.ctl;
                c.built.model.do_step(&mut c.v, t, h, &mut c.log).expect("do_step");
            }
            observe(t + h, &self.ctl);
            // The attack and plant states over [t, t + h], inputs held.
            for a in &mut self.attacks {
                if a.on {
                    let s = if a.signal == Signal::Omega { &w } else { &x };
                    let u: f64 = a.g.iter().zip(s).map(|(g, s)| g * s).sum();
                    let e = (a.f * h).exp();
                    a.d = e * a.d + (e - 1.0) / a.f * u;
                }
            }
            if let Some(na) = &mut self.node_attack {
                for q in 0..n {
                    let u: f64 = na.g[q].iter().zip(&x).map(|(g, s)| g * s).sum();
                    let e = (na.f[q] * h).exp();
                    na.d[q] = e * na.d[q] + (e - 1.0) / na.f[q] * u;
                }
            }
            if let Plant::Droop { m, omega_c, p_meas, omega_n_in, load } = &mut self.plant {
                let inv: f64 = m.iter().map(|m| 1.0 / m).sum();
                let w_sys = ((0..n).map(|i| wn_t[i] / m[i]).sum::<f64>() - load(t)) / inv;
                let e = (-*omega_c * h).exp();
                for i in 0..n {
                    let p_ss = (wn_t[i] - w_sys) / m[i];
                    p_meas[i] = p_ss + (p_meas[i] - p_ss) * e;
                }
                omega_n_in.clone_from(&wn_t);
            }
            self.prev = Some((w, x));
        }
    }
}

fn reference_matrices(system: &System) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    // Built here from the edge list, independently of the controller's graph code.
    let n = system.n_dg();
    let mut l = DMatrix::zeros(n, n);
    for (k, &[i, j]) in system.communication.edges.iter().enumerate() {
        let a = system.communication.weight(k);
        let (i, j) = (i - 1, j - 1);
        l[(i, j)] -= a;
        l[(j, i)] -= a;
        l[(i, i)] += a;
        l[(j, j)] += a;
    }
    let g = DMatrix::from_diagonal(&DVector::from_column_slice(&system.communication.pinning));
    // M: node r receives a_rs d_k from attack component k on link s -> r.
    let m_links = system.attack.links.len();
    let mut m = DMatrix::zeros(n, m_links);
    for (k, &[s, r]) in system.attack.links.iter().enumerate() {
        let e = system.communication.edges.iter().position(|&[a, b]| (a, b) == (s, r) || (a, b) == (r, s)).unwrap();
        m[(r - 1, k)] = system.communication.weight(e);
    }
    (l, g, m)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
}

// ------------------------------------------------------ frequency, Theorem 1

#[test]
fn frequency_steady_state_matches_closed_form_and_stays_within_eps_w() {
    let base = System::reference();
    let n = base.n_dg();
    let (l, g, m) = reference_matrices(&base);
    let lg = &l + &g;
    let ws = base.omega_star;
    let fw = DMatrix::from_fn(4, 4, |r, c| base.attack.f_omega[r][c]);
    let gw = DMatrix::from_fn(4, n, |r, c| base.attack.g_omega[r][c]);
    println!("beta  aux  max|w - w_cf| (rad/s)  max|z - z_cf|   ||w - w*1||   eps_w    ||d||");
    for beta in [0.5, 1.0, 2.0, 5.0] {
        for aux in [true, false] {
            let mut system = base.clone();
            system.controller.beta = beta;
            system.controller.aux_layer = aux;
            system.controller.c_p = 0.0;
            let ctl = Ctl::new(&system);
            let z0: Vec<f64> = (0..n).map(|i| ctl.get(&format!("dg[{}].z0", i + 1))).collect();
            let plant = Plant::IdealFreq { x: vec![13.44; n] };
            let mut lp = Loop::new(&system, ctl, plant, 1);
            lp.add_lti(&system, Signal::Omega, &[0, 1, 2, 3], 0.0, &[0.0; 4]);
            lp.run(150.0, 2e-3, |_, _| {});
            let w: Vec<f64> = (0..n).map(|i| lp.ctl.get(&format!("dg[{}].omega_n", i + 1))).collect();
            let z: Vec<f64> = (0..n).map(|i| lp.ctl.get(&format!("dg[{}].z", i + 1))).collect();

            // The linear model's equilibrium in (omega, z, d).
            let mut j = DMatrix::zeros(3 * n, 3 * n);
            let mut b = DVector::zeros(3 * n);
            let bb = if aux { beta } else { 0.0 };
            j.view_mut((0, 0), (n, n)).copy_from(&(-&lg));
            j.view_mut((0, n), (n, n)).copy_from(&(-bb * &lg));
            j.view_mut((0, 2 * n), (n, 4)).copy_from(&m);
            b.rows_mut(0, n).copy_from(&(-(&g * DVector::from_element(n, ws))));
            if aux {
                j.view_mut((n, n), (n, n)).copy_from(&(-&lg));
                j.view_mut((n, 0), (n, n)).copy_from(&(beta * &lg));
                b.rows_mut(n, n).copy_from(&(beta * (&g * DVector::from_element(n, ws))));
            } else {
                j.view_mut((n, n), (n, n)).fill_with_identity();
                b.rows_mut(n, n).copy_from(&DVector::from_column_slice(&z0));
            }
            j.view_mut((2 * n, 0), (4, n)).copy_from(&gw);
            j.view_mut((2 * n, 2 * n), (4, 4)).copy_from(&fw);
            let sol = j.lu().solve(&b).expect("equilibrium exists");
            let w_cf: Vec<f64> = sol.rows(0, n).iter().copied().collect();
            let z_cf: Vec<f64> = sol.rows(n, n).iter().copied().collect();
            let d_cf: Vec<f64> = sol.rows(2 * n, 4).iter().copied().collect();
            let ew = max_abs_diff(&w, &w_cf);
            let ez = max_abs_diff(&z, &z_cf);
            let dev = norm(&w.iter().map(|w| w - ws).collect::<Vec<_>>());
            let bnd = mgfmu_controller::bounds(n, &system.communication, bb, norm(&d_cf), 0.0).unwrap();
            println!("{beta:4} {aux:5} {ew:12.3e} {ez:18.3e} {dev:14.6} {:9.4} {:8.5}", bnd.eps_omega, norm(&d_cf));
            assert!(ew < 1e-6, "beta {beta} aux {aux}: omega differs from the closed form by {ew}");
            assert!(ez < 1e-6, "beta {beta} aux {aux}: z differs from the closed form by {ez}");
            assert!(dev <= bnd.eps_omega, "beta {beta} aux {aux}: ||e_w|| = {dev} > eps_w = {}", bnd.eps_omega);
            if aux {
                // With Pi the equilibrium is e = -(1+beta^2)^-1 (L+G)^-1 M d: check the
                // reduction against the no-Pi error for the same d.
                let e_nopi = lg.clone().lu().solve(&(&m * DVector::from_column_slice(&d_cf))).unwrap();
                let ratio = dev / e_nopi.norm();
                assert!((ratio * (1.0 + beta * beta) - 1.0).abs() < 1e-6, "reduction {ratio}");
            }
        }
    }
}

// ---------------------------------------------------------- power, Theorem 2

#[test]
fn power_steady_state_matches_closed_form_and_stays_within_eps_p() {
    let base = System::reference();
    let n = base.n_dg();
    let (l, _, _) = reference_matrices(&base);
    let fp: Vec<f64> = (0..n).map(|k| base.attack.f_p[k][k]).collect();
    let gp = DMatrix::from_fn(n, n, |r, c| base.attack.g_p[r][c]);
    let x0 = vec![13.0, 14.2, 12.5, 13.8];
    let delta_p = x0.iter().sum::<f64>() / n as f64;
    println!("beta  aux  max|x - x_cf| (rad/s)  |mean drift|  ||x - D_P 1||   eps_P    ||d_P||");
    for beta in [0.5, 1.0, 2.0, 5.0] {
        for aux in [true, false] {
            let mut system = base.clone();
            system.controller.beta = beta;
            system.controller.aux_layer = aux;
            system.controller.c_omega = 0.0;
            let ctl = Ctl::new(&system);
            let zeta0: Vec<f64> = (0..n).map(|i| ctl.get(&format!("dg[{}].zeta0", i + 1))).collect();
            let omega_n0: Vec<f64> = (0..n).map(|i| ctl.get(&format!("dg[{}].omega_n0", i + 1))).collect();
            let plant = Plant::IdealPower { x0: x0.clone(), omega_n0 };
            let mut lp = Loop::new(&system, ctl, plant, 1);
            lp.node_attack = Some(NodeAttack {
                f: fp.clone(),
                g: (0..n).map(|r| base.attack.g_p[r].clone()).collect(),
                d: vec![0.0; n],
            });
            lp.run(40.0, 2e-3, |_, _| {});
            let (_, x) = lp.plant_outputs();

            // Equilibrium of (x, zeta, d): L is singular, so the conserved
            // sums 1'x and 1'zeta close the system (least squares, consistent).
            let rows = 3 * n + 2;
            let mut j = DMatrix::zeros(rows, 3 * n);
            let mut b = DVector::zeros(rows);
            let bb = if aux { beta } else { 0.0 };
            j.view_mut((0, 0), (n, n)).copy_from(&(-&l));
            j.view_mut((0, n), (n, n)).copy_from(&(bb * &l));
            j.view_mut((0, 2 * n), (n, n)).copy_from(&l);
            if aux {
                j.view_mut((n, n), (n, n)).copy_from(&(-&l));
                j.view_mut((n, 0), (n, n)).copy_from(&(-beta * &l));
            } else {
                j.view_mut((n, n), (n, n)).fill_with_identity();
                b.rows_mut(n, n).copy_from(&DVector::from_column_slice(&zeta0));
            }
            j.view_mut((2 * n, 0), (n, n)).copy_from(&gp);
            for q in 0..n {
                j[(2 * n + q, 2 * n + q)] = fp[q];
                j[(3 * n, q)] = 1.0;
                j[(3 * n + 1, n + q)] = 1.0;
            }
            b[3 * n] = x0.iter().sum();
            b[3 * n + 1] = zeta0.iter().sum();
            let sol = j.clone().svd(true, true).solve(&b, 1e-12).unwrap();
            assert!((&j * &sol - &b).norm() < 1e-9, "inconsistent equilibrium equations");
            let x_cf: Vec<f64> = sol.rows(0, n).iter().copied().collect();
            let d_cf: Vec<f64> = sol.rows(2 * n, n).iter().copied().collect();
            let ex = max_abs_diff(&x, &x_cf);
            let drift = (x.iter().sum::<f64>() / n as f64 - delta_p).abs();
            let dev = norm(&x.iter().map(|x| x - delta_p).collect::<Vec<_>>());
            let bnd = mgfmu_controller::bounds(n, &system.communication, bb, 0.0, norm(&d_cf)).unwrap();
            println!("{beta:4} {aux:5} {ex:12.3e} {drift:18.3e} {dev:14.6} {:9.5} {:8.5}", bnd.eps_p, norm(&d_cf));
            assert!(ex < 1e-6, "beta {beta} aux {aux}: m_P P differs from the closed form by {ex}");
            assert!(drift < 1e-9, "the L d injection conserves the mean: drift {drift}");
            assert!(dev <= bnd.eps_p, "beta {beta} aux {aux}: ||e_P|| = {dev} > eps_P = {}", bnd.eps_p);
        }
    }
}

// ------------------------------------------------------------- detection

/// The droop plant of the reference system at rest at omega* with the
/// paper's pre-attack sharing, load `p0` (peak-dq W), L2/L4 +50 % in [t_up, t_down).
fn droop_loop(system: &System, lag: usize, t_up: f64, t_down: f64) -> Loop {
    let n = system.n_dg();
    let m: Vec<f64> = system.electrical.dg.iter().map(|d| d.m_p).collect();
    let inv: f64 = m.iter().map(|m| 1.0 / m).sum();
    // The paper's targets: 2 x 6.7 kW + 2 x 4.5 kW before, 2 x 8.0 + 2 x 5.4 after.
    let (p0, p1) = (22_400.0, 26_800.0);
    let x_eq = p0 / inv;
    let mut ctl = Ctl::new(system);
    for i in 0..n {
        ctl.set(&format!("dg[{}].omega_n0", i + 1), system.omega_star + x_eq);
    }
    let plant = Plant::Droop {
        m: m.clone(),
        omega_c: system.electrical.omega_c,
        p_meas: m.iter().map(|m| x_eq / m).collect(),
        omega_n_in: vec![system.omega_star + x_eq; n],
        load: Box::new(move |t| if t >= t_up && t < t_down { p1 } else { p0 }),
    };
    Loop::new(system, ctl, plant, lag)
}

/// Alarm rises per link (link index, time) and the largest |r_omega|,
/// |r_mP_P| seen on any link.
struct Record {
    rises: Vec<(usize, f64)>,
    max_r_omega: f64,
    max_r_x: f64,
    last: Vec<bool>,
}

fn record(lp: &mut Loop, t_end: f64, h: f64, from: f64) -> Record {
    let nl = lp.links.len();
    let names: Vec<(Vr<f64>, Vr<f64>)> = lp
        .links
        .iter()
        .map(|&(i, j)| {
            (
                lp.ctl.vr(&format!("rx[{},{}].r_omega", i + 1, j + 1)),
                lp.ctl.vr(&format!("rx[{},{}].r_mP_P", i + 1, j + 1)),
            )
        })
        .collect();
    let alarms = lp.vr_alarm.clone();
    let mut rec = Record { rises: Vec::new(), max_r_omega: 0.0, max_r_x: 0.0, last: vec![false; nl] };
    lp.run(t_end, h, |t, c| {
        for l in 0..nl {
            let a = c.v[alarms[l]];
            if a && !rec.last[l] {
                rec.rises.push((l, t));
            }
            rec.last[l] = a;
            if t > from {
                rec.max_r_omega = rec.max_r_omega.max(c.v[names[l].0].abs());
                rec.max_r_x = rec.max_r_x.max(c.v[names[l].1].abs());
            }
        }
    });
    rec
}

#[test]
fn no_attack_no_alarm_with_load_steps() {
    let system = System::reference();
    for (h, lag) in [(1e-3, 1), (1e-3, 0), (1e-2, 1)] {
        let mut lp = droop_loop(&system, lag, 4.0, 8.0);
        let rec = record(&mut lp, 12.0, h, 0.0);
        println!(
            "no attack, load steps at 4 s and 8 s, h = {h} s, lag {lag}: alarms {:?}, \
             max |r_omega| = {:.4} rad/s, max |r_mP_P| = {:.4} rad/s",
            rec.rises, rec.max_r_omega, rec.max_r_x
        );
        assert!(rec.rises.is_empty(), "false alarm: {:?}", rec.rises);
        if lag == 0 {
            assert!(rec.max_r_omega < 1e-9 && rec.max_r_x < 1e-9, "exact coupling: residuals are round-off");
        } else {
            // The load step is seen in the raw residual through the Jacobi lag...
            assert!(rec.max_r_omega > 0.01, "{}", rec.max_r_omega);
        }
    }
    // ...and without the lag allowance a Jacobi master at 10 ms would alarm.
    let mut lp = droop_loop(&system, 1, 4.0, 8.0);
    lp.ctl.set("detection.lag_steps", 0.0);
    let rec = record(&mut lp, 12.0, 1e-2, 0.0);
    println!("lag_steps = 0 under Jacobi, h = 10 ms: alarms at {:?}", rec.rises);
    assert!(
        !rec.rises.is_empty() && rec.rises.iter().all(|&(_, t)| (4.0..4.2).contains(&t) || (8.0..8.2).contains(&t))
    );
}

#[test]
fn detection_case_alarms_only_on_link_4_to_1() {
    let system = System::reference();
    for (h, lag) in [(1e-3, 1), (1e-3, 0), (1e-2, 1)] {
        let mut lp = droop_loop(&system, lag, 13.0, 16.0);
        // Only component 4 (link 4 -> 1, received as rx[1,4]): d_w4(10 s) = -2 rad/s.
        lp.add_lti(&system, Signal::Omega, &[3], 10.0, &[-2.0]);
        let rec = record(&mut lp, 20.0, h, 0.0);
        let l14 = lp.link_index(1, 4);
        let first = rec.rises.iter().find(|r| r.0 == l14).map(|r| r.1);
        println!(
            "detection case, h = {h} s, lag {lag}: rises {:?} (link rx[1,4] = {l14}), latency {:.4} s",
            rec.rises,
            first.map_or(f64::NAN, |t| t - 10.0)
        );
        assert!(rec.rises.iter().all(|r| r.0 == l14), "an alarm on another link: {:?}", rec.rises);
        let first = first.expect("rx[1,4] alarms");
        let dwell: f64 = 5e-3;
        assert!(first > 10.0 && first <= 10.0 + dwell.max(h) + h * 1.01, "alarm at {first}");
        assert_eq!(lp.ctl.get("rx[1,4].t_alarm"), first);
        assert_eq!(lp.ctl.get("rx[4,1].t_alarm"), -1.0);
        assert!(lp.ctl.warnings().iter().any(|w| w.contains("rx[1,4]: attack alarm on link 4->1")));
    }
}

#[test]
fn without_the_auxiliary_layer_detection_is_off() {
    let mut system = System::reference();
    system.controller.aux_layer = false;
    let mut lp = droop_loop(&system, 1, 100.0, 100.0);
    lp.add_lti(&system, Signal::Omega, &[3], 1.0, &[-2.0]);
    let rec = record(&mut lp, 3.0, 1e-3, 0.0);
    assert!(rec.rises.is_empty() && rec.max_r_omega == 0.0);
    assert_eq!(lp.ctl.get("rx[1,4].omega_hat"), 0.0);
    // z is held while the layer is off.
    let z0 = lp.ctl.get("dg[2].z0");
    assert_eq!(lp.ctl.get("dg[2].z"), z0);
    // Switched on mid-run (tunable), the running attack is caught at once.
    lp.ctl.set("aux_layer", 1.0);
    let t0 = 3.0;
    let mut rises = Vec::new();
    let alarm: Vr<bool> = lp.ctl.vr("rx[1,4].alarm");
    for k in 0..100 {
        let t = t0 + k as f64 * 1e-3;
        let c = &mut lp.ctl;
        c.built.model.do_step(&mut c.v, t, 1e-3, &mut c.log).unwrap();
        if c.v[alarm] {
            rises.push(t + 1e-3);
            break;
        }
    }
    assert!(!rises.is_empty() && rises[0] < t0 + 0.0061, "{rises:?}");
    assert!(lp.ctl.log.0.iter().any(|(_, m)| m.contains("auxiliary layer switched on")));
}

// ------------------------------------------------------------- isolation

#[test]
fn isolation_removes_the_attacked_edge_and_restores_the_frequency() {
    let system = System::reference();
    let n = system.n_dg();
    let mut final_dev = Vec::new();
    for isolate in [false, true] {
        let mut system = system.clone();
        system.controller.c_p = 0.0;
        let ctl = Ctl::new(&system);
        let mut lp = Loop::new(&system, ctl, Plant::IdealFreq { x: vec![13.44; n] }, 1);
        lp.ctl.set("isolate", if isolate { 1.0 } else { 0.0 });
        lp.add_lti(&system, Signal::Omega, &[3], 10.0, &[-2.0]);
        lp.run(160.0, 5e-3, |_, _| {});
        let w = lp.omega_n();
        let dev = w.iter().map(|w| (w - system.omega_star).abs()).fold(0.0, f64::max);
        final_dev.push(dev);
        let iso: Vec<String> = lp
            .links
            .iter()
            .filter(|&&(i, j)| lp.ctl.get(&format!("rx[{},{}].isolated", i + 1, j + 1)) != 0.0)
            .map(|&(i, j)| format!("rx[{},{}]", i + 1, j + 1))
            .collect();
        println!("isolate = {isolate}: isolated {iso:?}, max |omega - omega*| at 160 s = {dev:.3e} rad/s");
        if isolate {
            assert_eq!(iso, vec!["rx[1,4]".to_string(), "rx[4,1]".to_string()]);
            assert!(lp.ctl.warnings().iter().any(|w| w.contains("edge {1,4} isolated")));
            // The remaining path 1-2-3-4 carries no attack: omega* exactly.
            assert!(dev < 1e-6, "{dev}");
        } else {
            assert!(iso.is_empty());
        }
    }
    assert!(final_dev[0] > 1e-2, "the attack alone leaves an offset: {}", final_dev[0]);
}

#[test]
fn isolation_keeps_an_edge_whose_removal_would_disconnect() {
    let system = System::reference();
    let mut lp = droop_loop(&system, 1, 100.0, 100.0);
    lp.ctl.set("isolate", 1.0);
    // Links 4 -> 1 and 3 -> 4 attacked at once: removing {1,4} leaves the
    // path 1-2-3-4, on which {3,4} is a bridge.
    lp.add_lti(&system, Signal::Omega, &[2, 3], 1.0, &[1.5, -2.0]);
    lp.run(3.0, 1e-3, |_, _| {});
    let c = &lp.ctl;
    assert_eq!(c.get("rx[1,4].isolated"), 1.0);
    assert_eq!(c.get("rx[4,3].alarm"), 1.0);
    assert_eq!(c.get("rx[4,3].isolated"), 0.0);
    let kept: Vec<&str> = c.warnings().into_iter().filter(|w| w.contains("is kept")).collect();
    println!("{kept:?}");
    assert_eq!(kept.len(), 1, "logged once: {kept:?}");
    assert!(kept[0].contains("edge {4,3}") && kept[0].contains("DG4 would lose its last path to a leader"));
    // isolate = false puts the edge back.
    let mut lp = lp;
    lp.ctl.set("isolate", 0.0);
    let c = &mut lp.ctl;
    c.built.model.do_step(&mut c.v, 3.0, 1e-3, &mut c.log).unwrap();
    assert_eq!(c.get("rx[1,4].isolated"), 0.0);
    assert!(c.log.0.iter().any(|(_, m)| m.contains("every isolated edge is restored")));
}

// ------------------------------------------------- configuration, variables

#[test]
fn bad_configurations_are_rejected() {
    let err = |f: &dyn Fn(&mut System)| {
        let mut s = System::reference();
        f(&mut s);
        match build(&s) {
            Ok(_) => panic!("accepted"),
            Err(e) => e.to_string(),
        }
    };
    assert!(err(&|s| s.communication.edges = vec![[1, 2], [3, 4]]).contains("not connected"));
    assert!(err(&|s| s.communication.edges.push([2, 2])).contains("self-loop"));
    assert!(err(&|s| s.communication.edges.push([2, 1])).contains("duplicates"));
    assert!(err(&|s| s.communication.weights = Some(vec![1.0, 1.0, 0.0, 1.0])).contains("weights[2]"));
    assert!(err(&|s| s.communication.pinning = vec![0.0; 4]).contains("no leader"));
    assert!(err(&|s| s.controller.beta = 0.0).contains("beta"));
    assert!(err(&|s| s.controller.c_omega = -1.0).contains("c_omega"));
    assert!(err(&|s| s.controller.seed = 1 << 40).contains("seed"));
    // Parameters are checked again at initialization.
    let mut c = Ctl::new(&System::reference());
    for i in 1..=4 {
        c.set(&format!("dg[{i}].g"), 0.0);
    }
    let e = c.built.model.initialize(&mut c.v, 0.0, &mut c.log).unwrap_err().to_string();
    assert!(e.contains("no leader"), "{e}");
    let mut c = Ctl::new(&System::reference());
    c.set("rx[2,3].omega", f64::NAN);
    let e = c.built.model.initialize(&mut c.v, 0.0, &mut c.log).unwrap_err().to_string();
    assert!(e.contains("rx[2,3].omega"), "{e}");
}

#[test]
fn variables_info_and_reproducible_start_values() {
    let system = System::reference();
    let c = Ctl::new(&system);
    let info = &c.built.info;
    assert_eq!(info.kind, "controller");
    assert_eq!(info.model_identifier, "mgfmu_controller");
    assert_eq!((info.default_experiment.stop_time, info.default_experiment.step_size), (10.0, 1e-3));
    for v in c.built.table.iter() {
        assert!(!v.description.is_empty(), "{}", v.name);
        if v.ty == BaseType::Real {
            assert!(v.unit.is_some(), "{} has no unit", v.name);
        }
    }
    for (i, j) in system.communication.directed_links() {
        for s in ["omega", "mP_P", "omega_hat", "r_omega", "mP_P_hat", "r_mP_P", "alarm", "t_alarm", "isolated"] {
            c.variable(&format!("rx[{i},{j}].{s}"));
        }
    }
    for p in ["beta", "omega_star", "c_omega", "c_P", "aux_layer", "isolate", "seed", "detection.dwell"] {
        c.variable(p);
    }
    // Start values of z0 come from the seed: equal on rebuild, different for another seed.
    let z0 = |c: &Ctl| (1..=4).map(|i| c.get(&format!("dg[{i}].z0"))).collect::<Vec<_>>();
    let again = Ctl::new(&system);
    assert_eq!(z0(&c), z0(&again));
    assert!(z0(&c).iter().all(|z| (-1.0..1.0).contains(z)));
    let mut s7 = system.clone();
    s7.controller.seed = 7;
    let c7 = Ctl::new(&s7);
    assert_ne!(z0(&c), z0(&c7));
    // Setting seed = 7 on the seed-1 FMU redraws z0 to the seed-7 values,
    // except where z0 was set explicitly.
    let mut c1 = Ctl::new(&system);
    c1.set("seed", 7.0);
    c1.set("dg[3].z0", 0.25);
    c1.built.model.initialize(&mut c1.v, 0.0, &mut c1.log).unwrap();
    let z: Vec<f64> = (1..=4).map(|i| c1.get(&format!("dg[{i}].z"))).collect();
    let want = z0(&c7);
    assert_eq!((z[0], z[1], z[2], z[3]), (want[0], want[1], 0.25, want[3]));
    // At rest (omega = omega*, equal m_P P, no attack) only z drives u_omega.
    // The set-points start at the plant's secondary-controlled operating point.
    let steady =
        mgfmu_plant::steady_state(system.omega_star, &system.electrical).expect("the reference system has one");
    assert_eq!(c1.get("dg[1].omega_n"), steady.omega_n[0]);
    assert_eq!(c1.get("rx[1,2].t_alarm"), -1.0);
}

#[test]
fn power_attack_is_detected_on_its_link() {
    let system = System::reference();
    let mut lp = droop_loop(&system, 1, 1.5, 100.0);
    // The paper's case 3 d_P(50) first component, on link 1 -> 2 (rx[2,1].mP_P).
    lp.add_lti(&system, Signal::MpP, &[0], 1.0, &[-4.0]);
    let rec = record(&mut lp, 2.5, 1e-3, 0.0);
    let l21 = lp.link_index(2, 1);
    println!("power attack on 1->2 at 1 s, load step at 1.5 s: rises {:?}", rec.rises);
    assert_eq!(rec.rises.first().map(|r| r.0), Some(l21));
    assert!(rec.rises.iter().all(|r| r.0 == l21), "{:?}", rec.rises);
    assert!((rec.rises[0].1 - 1.005).abs() < 1e-9, "{:?}", rec.rises);
    // The frequency residual only carries the Jacobi lag.
    assert!(lp.ctl.get("rx[2,1].r_mP_P").abs() > 0.1 && lp.ctl.get("rx[2,1].r_omega").abs() < 0.1);
}
