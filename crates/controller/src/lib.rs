//! The resilient distributed secondary controller: control layer Sigma plus
//! the hidden auxiliary layer Pi, for n DGs on any connected undirected
//! graph (paper Sections III-V). One FMU holds the controllers of all DGs,
//! so the Pi layer (which attacks never touch) is internal: the Pi-carried
//! values w_j, x_j = m_P,j P_j are the FMU's true local inputs `dg[j].*`,
//! while the Sigma values come in as `rx[i,j].*` from the attack FMU.
//!
//! * [`dynamics`]: the control law (u_w, z, u_P, zeta, omega_n) and its RK4
//!   integration over a macro step.
//! * [`detection`]: the Pi estimates, residuals and alarms per link.
//! * [`graph`]: graph validation, Laplacian, connectivity checks.
//! * [`bounds`]: the bounds of Theorems 1 and 2.
//!
//! Decisions the paper leaves open, documented here once:
//!
//! * **Auxiliary layer off** (`aux_layer = false`, the paper's case 1): every
//!   beta term leaves the law and z, zeta are held at their values (the
//!   auxiliary nodes do not exist, so they do not evolve; switching the layer
//!   back on resumes from where they stopped rather than from a state that
//!   drifted while uncoupled). Detection is disabled then: it needs the Pi
//!   signals, and a Pi layer kept only as a detector is a different design
//!   the paper does not study. Alarms read false, `omega_hat`, `mP_P_hat`
//!   and the residuals read 0; `t_alarm` keeps any earlier first alarm, and
//!   edges already isolated stay out while `isolate` is true.
//! * **Isolation** removes the undirected edge {i, j} from Sigma *and* Pi
//!   for both nodes, although only the direction j -> i alarmed: the paper
//!   removes the edge (1,4), and its stability argument (K = Phi (x) A
//!   Hurwitz, and the bounds) needs the symmetric L of an undirected graph;
//!   with a one-way removal A = -(L+G) has complex eigenvalues in general
//!   and (1 +- j beta) lambda(A) may leave the left half-plane for large
//!   beta. Both `rx[i,j].isolated` and `rx[j,i].isolated` then read true.
//!   An edge is removed only if the rest stays connected (hence every DG
//!   keeps a path to a leader); otherwise it stays and the log says why,
//!   once. Isolation is latched while `isolate` is true, because an
//!   attack that crosses zero (the paper's d_w4 goes from -2 to about +1
//!   rad/s) would otherwise let the attacker toggle the topology; setting
//!   `isolate` to false puts every edge back. Detection keeps running on
//!   isolated links, so the alarm shows whether the attack persists.
//! * **Attack injection**: the paper writes the attacked dynamics with L d;
//!   a corruption delta_ij on link j -> i enters node i as a_ij delta_ij,
//!   which equals (L d)_i only for delta_ij = d_i - d_j. The controller
//!   does not care (it only sees rx); the tests use both forms.
//! * **Initial auxiliary states**: `dg[i].z0`, `dg[i].zeta0` start values
//!   are drawn from `seed` (uniform in [-1, 1) rad/s, splitmix64) at
//!   export, so the modelDescription is reproducible. If `seed` is set to
//!   another value, every z0/zeta0 still at its exported start value is
//!   redrawn from the new seed at initialization; values set explicitly win.

pub mod bounds;
pub mod detection;
pub mod dynamics;
pub mod graph;

pub use bounds::{bounds, Bounds};

use crate::fmu::{
    BuiltModel, DefaultExperiment, Log, ModelError, ModelInfo, SimModel, Values, VarSpec, VariableTable, Vr,
};
use crate::models::Kind;
use crate::system::System;
use detection::{Detector, Event, Settings};
use dynamics::{Gains, Inputs, Law, Neighbour, Neighbours};
use graph::{validate_pinning, Graph};
use serde::{Deserialize, Serialize};

/// Start values of `dg[i].omega_n0`, the set-points the secondary control
/// starts from (rad/s): the plant's secondary-controlled steady state
/// (all omega_i = omega*, power shared in proportion to m_P), so the
/// reference co-simulation starts at rest. A system whose network has no
/// such operating point falls back to omega* (the controller may drive
/// another tool's plant).
pub fn default_omega_n0(system: &System) -> Vec<f64> {
    crate::models::plant::steady_state_setpoints(system).unwrap_or_else(|_| vec![system.omega_star; system.n_dg()])
}

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// z(0) and zeta(0) for n DGs drawn from `seed`: uniform in [-1, 1) rad/s,
/// z first, then zeta (the paper chooses z(0) at random).
pub fn draw_initial_aux(seed: u64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut s = seed;
    let mut draw = || 2.0 * ((splitmix64(&mut s) >> 11) as f64 / (1u64 << 53) as f64) - 1.0;
    let z: Vec<f64> = (0..n).map(|_| draw()).collect();
    let zeta: Vec<f64> = (0..n).map(|_| draw()).collect();
    (z, zeta)
}

/// Value references of every variable.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Vars {
    beta: Vr,
    omega_star: Vr,
    c_omega: Vr,
    c_p: Vr,
    aux_layer: Vr,
    isolate: Vr,
    seed: Vr,
    threshold_omega: Vr,
    threshold_mp_p: Vr,
    dwell: Vr,
    lag_steps: Vr,
    g: Vec<Vr>,
    z0: Vec<Vr>,
    zeta0: Vec<Vr>,
    omega_n0: Vec<Vr>,
    omega: Vec<Vr>,
    mp_p: Vec<Vr>,
    omega_n: Vec<Vr>,
    u_omega: Vec<Vr>,
    u_p: Vec<Vr>,
    z: Vec<Vr>,
    zeta: Vec<Vr>,
    link: Vec<LinkVars>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct LinkVars {
    rx_omega: Vr,
    rx_mp_p: Vr,
    omega_hat: Vr,
    r_omega: Vr,
    mp_p_hat: Vr,
    r_mp_p: Vr,
    alarm: Vr,
    t_alarm: Vr,
    isolated: Vr,
}

/// The controller's state between steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Controller {
    vars: Vars,
    graph: Graph,
    /// Directed links (receiver i, sender j), 0-based, in
    /// `Communication::directed_links()` order, and the edge each one uses.
    links: Vec<(usize, usize)>,
    link_edge: Vec<usize>,
    export_seed: u64,
    export_z0: Vec<f64>,
    export_zeta0: Vec<f64>,
    /// y = (z, zeta, omega_n).
    y: Vec<f64>,
    pinning: Vec<f64>,
    gains: Gains,
    settings: Settings,
    /// Edges still in Sigma and Pi; edges whose removal was refused (logged).
    active: Vec<bool>,
    refused: Vec<bool>,
    nb: Neighbours,
    detectors: Vec<Detector>,
}

/// The inputs of one communication point.
struct Measured {
    omega: Vec<f64>,
    x: Vec<f64>,
    rx_omega: Vec<f64>,
    rx_x: Vec<f64>,
}

impl Measured {
    fn inputs(&self) -> Inputs<'_> {
        Inputs { omega: &self.omega, x: &self.x, rx_omega: &self.rx_omega, rx_x: &self.rx_x }
    }
}

fn cfg_err(msg: String) -> ModelError {
    ModelError::new(format!("controller configuration: {msg}"))
}

fn table_err(e: crate::fmu::variables::TableError) -> ModelError {
    ModelError::new(format!("controller variable table: {e}"))
}

/// Build the controller for `system`: validate the graph and gains,
/// declare every variable.
pub fn build(system: &System) -> Result<BuiltModel, ModelError> {
    let graph = Graph::from_system(system)?;
    let n = graph.n();
    let c = &system.controller;
    validate_pinning(&system.communication.pinning, n)?;
    check_gains(c.beta, system.omega_star, c.c_omega, c.c_p)?;
    if c.seed > i32::MAX as u64 {
        return Err(cfg_err(format!("controller.seed = {} must fit an FMI Integer (<= {})", c.seed, i32::MAX)));
    }
    let mut links = Vec::new();
    let mut link_edge = Vec::new();
    for (i, j) in system.communication.directed_links() {
        let k = graph
            .edge_index(i - 1, j - 1)
            .ok_or_else(|| cfg_err(format!("directed link ({i}, {j}) has no edge in the graph")))?;
        links.push((i - 1, j - 1));
        link_edge.push(k);
    }
    let (z0, zeta0) = draw_initial_aux(c.seed, n);
    let omega_n0 = default_omega_n0(system);
    if omega_n0.len() != n || omega_n0.iter().any(|v| !v.is_finite()) {
        return Err(cfg_err("default_omega_n0 must give one finite set-point per DG".into()));
    }

    let mut t = VariableTable::new();
    let mut add = |spec: VarSpec| t.add(spec).map_err(table_err);
    let real = |name: &str, unit: &str, description: String| VarSpec::real(name, description).unit(unit);
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let d = detection::DEFAULT;
    let beta = add(real(
        "beta",
        "1",
        "gain beta > 0 of the coupling between Sigma and the auxiliary layer Pi (paper eqs. (u_w), (u_P)); \
         also divides in the Pi estimates (1)"
            .into(),
    )
    .parameter(c.beta)
    .min(0.0))?;
    let omega_star = add(real("omega_star", "rad/s", "frequency reference omega* fed to the leaders (rad/s)".into())
        .parameter(system.omega_star))?;
    let c_omega = add(real(
        "c_omega",
        "1/s",
        "rate gain of the frequency controller u_omega, 1 reproduces the paper; 0 switches frequency control off (1/s)"
            .into(),
    )
    .parameter(c.c_omega)
    .min(0.0))?;
    let c_p = add(real(
        "c_P",
        "1/s",
        "rate gain of the power-sharing controller u_P, 1 reproduces the paper; 0 switches power sharing off (1/s)"
            .into(),
    )
    .parameter(c.c_p)
    .min(0.0))?;
    let aux_layer = add(VarSpec::boolean(
        "aux_layer",
        "auxiliary layer Pi present: true uses every beta term and runs detection; false is the paper's case 1 \
         (no Pi: beta terms dropped, z and zeta held, detection off). Tunable",
    )
    .tunable(flag(c.aux_layer)))?;
    let isolate = add(VarSpec::boolean(
        "isolate",
        "isolate alarmed links: the edge leaves Sigma and Pi (both directions) if the rest stays connected with a \
         path to a leader; latched while true, false restores every edge. Tunable",
    )
    .tunable(0.0))?;
    let seed = add(VarSpec::integer(
        "seed",
        "seed of the splitmix64 draw of dg[i].z0, dg[i].zeta0 (uniform in [-1,1) rad/s); a changed seed redraws \
         those still at their start values",
    )
    .parameter(c.seed as f64))?;
    let threshold_omega = add(real(
        "detection.threshold_omega",
        "rad/s",
        "alarm threshold on the frequency residual statistic min over m <= lag_steps of \
         |rx[i,j].omega(t) - omega_hat(t - m h)| (rad/s)"
            .into(),
    )
    .parameter(d.threshold_omega)
    .min(0.0))?;
    let threshold_mp_p = add(real(
        "detection.threshold_mP_P",
        "rad/s",
        "alarm threshold on the same statistic for m_P*P (rad/s)".into(),
    )
    .parameter(d.threshold_mp_p)
    .min(0.0))?;
    let dwell = add(real(
        "detection.dwell",
        "s",
        "time a statistic must stay above its threshold before the alarm rises, and below before it falls (s)".into(),
    )
    .parameter(d.dwell)
    .min(0.0))?;
    let lag_steps = add(VarSpec::integer(
        "detection.lag_steps",
        "communication points of lag tolerated between what Sigma delivers and the Pi values \
         (1: Jacobi master, 0: exact coupling)",
    )
    .parameter(d.lag_steps as f64)
    .min(0.0)
    .max(64.0))?;
    let (mut g, mut z0v, mut zeta0v, mut omega_n0v) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let k = i + 1;
        let pin = format!("pinning gain g_{k} of DG{k}; > 0 makes DG{k} a leader that receives omega_star (1)");
        g.push(add(real(&format!("dg[{k}].g"), "1", pin).parameter(system.communication.pinning[i]).min(0.0))?);
        let z = format!("initial frequency auxiliary state z_{k}(0) (rad/s)");
        z0v.push(add(real(&format!("dg[{k}].z0"), "rad/s", z).parameter(z0[i]))?);
        let zeta = format!("initial power auxiliary state zeta_{k}(0) (rad/s)");
        zeta0v.push(add(real(&format!("dg[{k}].zeta0"), "rad/s", zeta).parameter(zeta0[i]))?);
        let wn = format!("initial droop set-point omega_n_{k}(0) (rad/s)");
        omega_n0v.push(add(real(&format!("dg[{k}].omega_n0"), "rad/s", wn).parameter(omega_n0[i]))?);
    }
    let (mut omega, mut mp_p) = (Vec::new(), Vec::new());
    for i in 0..n {
        let k = i + 1;
        let w = format!(
            "measured frequency omega_{k} of DG{k}, the true local value; also what Pi carries to the \
             neighbours (rad/s)"
        );
        omega.push(add(real(&format!("dg[{k}].omega"), "rad/s", w).input(system.omega_star))?);
        let x = format!(
            "m_P,{k}*P_{k} of DG{k} from its measured active power, the true local value; also what Pi carries (rad/s)"
        );
        mp_p.push(add(real(&format!("dg[{k}].mP_P"), "rad/s", x).input(0.0))?);
    }
    let (mut omega_n, mut u_omega, mut u_p, mut zv, mut zetav) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let k = i + 1;
        let wn = format!(
            "nominal-frequency set-point omega_n_{k} = omega_n_{k}(0) + integral(u_omega_{k} + u_P_{k}) to the \
             primary droop omega = omega_n - m_P P (rad/s)"
        );
        omega_n.push(add(real(&format!("dg[{k}].omega_n"), "rad/s", wn).output())?);
        let uw = format!("frequency control u_omega_{k} (rad/s2)");
        u_omega.push(add(real(&format!("dg[{k}].u_omega"), "rad/s2", uw).output())?);
        let up = format!("power-sharing control u_P_{k} (rad/s2)");
        u_p.push(add(real(&format!("dg[{k}].u_P"), "rad/s2", up).output())?);
        let z = format!("frequency auxiliary state z_{k} of Pi (rad/s)");
        zv.push(add(real(&format!("dg[{k}].z"), "rad/s", z).output())?);
        let zeta = format!("power auxiliary state zeta_{k} of Pi (rad/s)");
        zetav.push(add(real(&format!("dg[{k}].zeta"), "rad/s", zeta).output())?);
    }
    let mut link = Vec::new();
    for &(i, j) in &links {
        let (a, b) = (i + 1, j + 1);
        let name = |s: &str| format!("rx[{a},{b}].{s}");
        let rx = |what: &str| format!("{what} of DG{b} as DG{a} received it over Sigma, possibly corrupted (rad/s)");
        let w_hat = format!(
            "DG{a}'s Pi estimate of omega_{b}, (1/beta)(zbar/beta - wbar) with zbar = beta z_{b}, \
             wbar = z_{b} - beta omega_{b}; 0 with aux_layer off (rad/s)"
        );
        let r_w = format!(
            "frequency residual rx[{a},{b}].omega - omega_hat (the corruption, plus any coupling lag); \
             0 with aux_layer off (rad/s)"
        );
        let x_hat = format!(
            "DG{a}'s Pi estimate of m_P,{b} P_{b}, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_{b}, \
             xbar = zeta_{b} + beta m_P,{b} P_{b}; 0 with aux_layer off (rad/s)"
        );
        let r_x = format!("power residual rx[{a},{b}].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)");
        let alarm =
            format!("attack alarm on link {b}->{a}: a residual statistic above its threshold for detection.dwell");
        let t_alarm = format!("time the alarm of link {b}->{a} first rose, -1 before (s)");
        let isolated = format!("edge {{{a},{b}}} removed from Sigma and Pi (either direction alarmed)");
        link.push(LinkVars {
            rx_omega: add(real(&name("omega"), "rad/s", rx("frequency")).input(system.omega_star))?,
            rx_mp_p: add(real(&name("mP_P"), "rad/s", rx("m_P*P")).input(0.0))?,
            omega_hat: add(real(&name("omega_hat"), "rad/s", w_hat).output())?,
            r_omega: add(real(&name("r_omega"), "rad/s", r_w).output())?,
            mp_p_hat: add(real(&name("mP_P_hat"), "rad/s", x_hat).output())?,
            r_mp_p: add(real(&name("r_mP_P"), "rad/s", r_x).output())?,
            alarm: add(VarSpec::boolean(name("alarm"), alarm).output())?,
            t_alarm: add(real(&name("t_alarm"), "s", t_alarm).output().discrete())?,
            isolated: add(VarSpec::boolean(name("isolated"), isolated).output())?,
        });
    }
    let vars = Vars {
        beta,
        omega_star,
        c_omega,
        c_p,
        aux_layer,
        isolate,
        seed,
        threshold_omega,
        threshold_mp_p,
        dwell,
        lag_steps,
        g,
        z0: z0v,
        zeta0: zeta0v,
        omega_n0: omega_n0v,
        omega,
        mp_p,
        omega_n,
        u_omega,
        u_p,
        z: zv,
        zeta: zetav,
        link,
    };
    let n_edges = graph.edges().len();
    let n_links = links.len();
    let model = Controller {
        vars,
        graph,
        links,
        link_edge,
        export_seed: c.seed,
        export_z0: z0.clone(),
        export_zeta0: zeta0.clone(),
        y: [z0, zeta0, omega_n0].concat(),
        pinning: system.communication.pinning.clone(),
        gains: Gains { beta: c.beta, omega_star: system.omega_star, c_omega: c.c_omega, c_p: c.c_p, aux: c.aux_layer },
        settings: d,
        active: vec![true; n_edges],
        refused: vec![false; n_edges],
        nb: Vec::new(),
        detectors: vec![Detector::default(); n_links],
    };
    let info = ModelInfo {
        kind: Kind::Controller.name(),
        model_name: format!("mgfmu controller ({})", system.name),
        model_identifier: Kind::Controller.model_identifier().to_string(),
        description: format!(
            "Cyber-resilient distributed secondary control of {n} DGs: leader-follower frequency control and \
             leaderless power sharing over the control layer Sigma with the hidden auxiliary layer Pi, \
             per-link attack detection and optional link isolation"
        ),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-3, tolerance: None },
    };
    Ok(BuiltModel { model: Box::new(model), table: t, info })
}

fn check_gains(beta: f64, omega_star: f64, c_omega: f64, c_p: f64) -> Result<(), ModelError> {
    if !(beta.is_finite() && beta > 0.0) {
        return Err(cfg_err(format!("beta = {beta} must be positive (it divides in the Pi estimates)")));
    }
    if !(omega_star.is_finite() && omega_star > 0.0) {
        return Err(cfg_err(format!("omega_star = {omega_star} must be positive")));
    }
    for (name, v) in [("c_omega", c_omega), ("c_P", c_p)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(cfg_err(format!("{name} = {v} must be finite and >= 0 (a negative gain destabilises)")));
        }
    }
    Ok(())
}

impl Controller {
    fn n(&self) -> usize {
        self.graph.n()
    }

    fn link_name(&self, l: usize) -> String {
        let (i, j) = self.links[l];
        format!("rx[{},{}]", i + 1, j + 1)
    }

    fn rebuild_neighbours(&mut self) {
        let mut nb: Neighbours = vec![Vec::new(); self.n()];
        for (l, &(i, j)) in self.links.iter().enumerate() {
            let k = self.link_edge[l];
            if self.active[k] {
                nb[i].push(Neighbour { j, a: self.graph.edges()[k].weight, link: l });
            }
        }
        self.nb = nb;
    }

    /// Read the inputs, rejecting non-finite values with the variable's name.
    fn read_inputs(&self, values: &Values) -> Result<Measured, ModelError> {
        let v = &self.vars;
        let get = |vr: Vr, what: &dyn Fn() -> String| {
            let x = values.get(vr);
            if x.is_finite() {
                Ok(x)
            } else {
                Err(ModelError::new(format!("controller: input {} = {x} is not finite", what())))
            }
        };
        let mut omega = Vec::with_capacity(self.n());
        let mut x = Vec::with_capacity(self.n());
        for i in 0..self.n() {
            omega.push(get(v.omega[i], &|| format!("dg[{}].omega", i + 1))?);
            x.push(get(v.mp_p[i], &|| format!("dg[{}].mP_P", i + 1))?);
        }
        let mut rx_omega = Vec::with_capacity(self.links.len());
        let mut rx_x = Vec::with_capacity(self.links.len());
        for (l, lv) in v.link.iter().enumerate() {
            rx_omega.push(get(lv.rx_omega, &|| format!("{}.omega", self.link_name(l)))?);
            rx_x.push(get(lv.rx_mp_p, &|| format!("{}.mP_P", self.link_name(l)))?);
        }
        Ok(Measured { omega, x, rx_omega, rx_x })
    }

    /// Read and check the fixed parameters into the run state.
    fn read_parameters(&mut self, values: &Values, log: &mut dyn Log) -> Result<(), ModelError> {
        let v = &self.vars;
        let n = self.n();
        let gains = Gains {
            beta: values.get(v.beta),
            omega_star: values.get(v.omega_star),
            c_omega: values.get(v.c_omega),
            c_p: values.get(v.c_p),
            aux: values.bool(v.aux_layer),
        };
        check_gains(gains.beta, gains.omega_star, gains.c_omega, gains.c_p)?;
        let pinning: Vec<f64> = v.g.iter().map(|&vr| values.get(vr)).collect();
        validate_pinning(&pinning, n)?;
        let lag = values.get(v.lag_steps);
        let settings = Settings {
            threshold_omega: values.get(v.threshold_omega),
            threshold_mp_p: values.get(v.threshold_mp_p),
            dwell: values.get(v.dwell),
            lag_steps: lag.max(0.0) as usize,
        };
        for (name, x) in [
            ("detection.threshold_omega", settings.threshold_omega),
            ("detection.threshold_mP_P", settings.threshold_mp_p),
            ("detection.dwell", settings.dwell),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(cfg_err(format!("{name} = {x} must be finite and >= 0")));
            }
        }
        if !(0.0..=64.0).contains(&lag) {
            return Err(cfg_err(format!("detection.lag_steps = {lag} must be in 0..=64")));
        }
        let seed = values.int(v.seed);
        let redraw = seed as u64 != self.export_seed;
        let (dz, dzeta) = if redraw { draw_initial_aux(seed as u64, n) } else { (Vec::new(), Vec::new()) };
        if redraw {
            log.info(&format!(
                "controller: seed = {seed} differs from the export seed {}; dg[i].z0 / dg[i].zeta0 left at their \
                 start values are redrawn",
                self.export_seed
            ));
        }
        let mut y = vec![0.0; 3 * n];
        for i in 0..n {
            let pick = |vr: Vr, start: f64, drawn: &[f64]| {
                let x = values.get(vr);
                if redraw && x.to_bits() == start.to_bits() {
                    drawn[i]
                } else {
                    x
                }
            };
            y[i] = pick(v.z0[i], self.export_z0[i], &dz);
            y[n + i] = pick(v.zeta0[i], self.export_zeta0[i], &dzeta);
            y[2 * n + i] = values.get(v.omega_n0[i]);
        }
        if let Some(k) = y.iter().position(|x| !x.is_finite()) {
            let what = ["z0", "zeta0", "omega_n0"][k / n];
            return Err(cfg_err(format!("dg[{}].{what} is not finite", k % n + 1)));
        }
        self.gains = gains;
        self.pinning = pinning;
        self.settings = settings;
        self.y = y;
        Ok(())
    }

    fn write_outputs(&self, values: &mut Values, m: &Measured) {
        let n = self.n();
        let inp = m.inputs();
        let Inputs { omega, x, rx_omega, rx_x } = inp;
        let law = Law { nb: &self.nb, pinning: &self.pinning, gains: self.gains };
        let mut u_omega = vec![0.0; n];
        let mut u_p = vec![0.0; n];
        law.controls(&self.y, &inp, &mut u_omega, &mut u_p);
        let v = &self.vars;
        for i in 0..n {
            values.set(v.omega_n[i], self.y[2 * n + i]);
            values.set(v.u_omega[i], u_omega[i]);
            values.set(v.u_p[i], u_p[i]);
            values.set(v.z[i], self.y[i]);
            values.set(v.zeta[i], self.y[n + i]);
        }
        let beta = self.gains.beta;
        for (l, lv) in v.link.iter().enumerate() {
            let j = self.links[l].1;
            let (w_hat, x_hat) = if self.gains.aux {
                (detection::omega_hat(beta, self.y[j], omega[j]), detection::mp_p_hat(beta, self.y[n + j], x[j]))
            } else {
                (0.0, 0.0)
            };
            let aux = self.gains.aux;
            values.set(lv.omega_hat, w_hat);
            values.set(lv.r_omega, if aux { rx_omega[l] - w_hat } else { 0.0 });
            values.set(lv.mp_p_hat, x_hat);
            values.set(lv.r_mp_p, if aux { rx_x[l] - x_hat } else { 0.0 });
            values.set_bool(lv.alarm, self.detectors[l].alarm);
            values.set(lv.t_alarm, self.detectors[l].t_alarm);
            values.set_bool(lv.isolated, !self.active[self.link_edge[l]]);
        }
    }

    /// Detection over [t, t + h) on the inputs held there.
    fn detect(&mut self, m: &Measured, t: f64, h: f64, log: &mut dyn Log) {
        let Inputs { omega, x, rx_omega, rx_x } = m.inputs();
        if !self.gains.aux {
            self.detectors.iter_mut().for_each(Detector::disable);
            return;
        }
        let n = self.n();
        let beta = self.gains.beta;
        for l in 0..self.links.len() {
            let j = self.links[l].1;
            let w_hat = detection::omega_hat(beta, self.y[j], omega[j]);
            let x_hat = detection::mp_p_hat(beta, self.y[n + j], x[j]);
            let set = self.settings;
            let det = &mut self.detectors[l];
            match det.step(&set, (rx_omega[l], w_hat), (rx_x[l], x_hat), t, h) {
                Some(Event::Rose) => {
                    let (so, sx) = (det.s_omega, det.s_x);
                    let (i, j) = self.links[l];
                    log.warning(&format!(
                        "{}: attack alarm on link {}->{} at t = {} s (residual statistics {so:.4} rad/s on omega, \
                         {sx:.4} rad/s on mP_P)",
                        self.link_name(l),
                        j + 1,
                        i + 1,
                        t + h
                    ));
                }
                Some(Event::Fell) => {
                    log.info(&format!("{}: alarm cleared at t = {} s", self.link_name(l), t + h));
                }
                None => {}
            }
        }
    }

    /// With `isolate` off every edge is back in the graph.
    fn restore_all(&mut self, t: f64, log: &mut dyn Log) {
        if self.active.iter().any(|a| !a) {
            log.info(&format!("controller: isolate = false at t = {t} s, every isolated edge is restored"));
            self.active.iter_mut().for_each(|a| *a = true);
            self.rebuild_neighbours();
        }
        self.refused.iter_mut().for_each(|r| *r = false);
    }

    /// Remove the edges of alarmed links where the rules allow, at time t.
    fn isolate_alarmed(&mut self, t: f64, log: &mut dyn Log) {
        let mut changed = false;
        for l in 0..self.links.len() {
            let k = self.link_edge[l];
            if !self.detectors[l].alarm || !self.active[k] {
                continue;
            }
            let (i, j) = self.links[l];
            match self.graph.removal_verdict(&self.active, &self.pinning, k) {
                Ok(()) => {
                    self.active[k] = false;
                    changed = true;
                    log.warning(&format!(
                        "{}: edge {{{},{}}} isolated at t = {t} s (removed from Sigma and Pi in both directions); \
                         the remaining graph is connected and every DG reaches a leader",
                        self.link_name(l),
                        i + 1,
                        j + 1,
                    ));
                }
                Err(why) => {
                    if !self.refused[k] {
                        self.refused[k] = true;
                        log.warning(&format!(
                            "{}: alarm at t = {t} s, but edge {{{},{}}} is kept in Sigma and Pi: removing it, {why}",
                            self.link_name(l),
                            i + 1,
                            j + 1
                        ));
                    }
                }
            }
        }
        if changed {
            self.rebuild_neighbours();
        }
    }
}

impl SimModel for Controller {
    fn initialize(&mut self, values: &mut Values, _t_start: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        self.read_parameters(values, log)?;
        self.active.iter_mut().for_each(|a| *a = true);
        self.refused.iter_mut().for_each(|r| *r = false);
        self.detectors.iter_mut().for_each(|d| *d = Detector::default());
        self.rebuild_neighbours();
        let m = self.read_inputs(values)?;
        self.write_outputs(values, &m);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::new(format!("controller: communication step h = {h} must be positive")));
        }
        let aux = values.bool(self.vars.aux_layer);
        if aux != self.gains.aux {
            log.info(&format!("controller: auxiliary layer switched {} at t = {t} s", if aux { "on" } else { "off" }));
            self.gains.aux = aux;
        }
        let m = self.read_inputs(values)?;
        let isolate = values.bool(self.vars.isolate);
        if !isolate {
            self.restore_all(t, log);
        }
        // Alarms rise at t + h (the dwell ends with this step), so an edge
        // they isolate leaves the graph from t + h on: after the integration.
        self.detect(&m, t, h, log);
        let inp = m.inputs();
        let law = Law { nb: &self.nb, pinning: &self.pinning, gains: self.gains };
        let n_sub = law.substeps(h);
        let mut y = std::mem::take(&mut self.y);
        law.advance(&mut y, &inp, h, n_sub);
        self.y = y;
        if isolate {
            self.isolate_alarmed(t + h, log);
        }
        self.write_outputs(values, &m);
        Ok(())
    }
}
