//! The resilient distributed secondary controller: control layer Sigma plus
//! the hidden auxiliary layer Pi, for n DGs on any connected undirected
//! graph (paper Sections III-V). One FMU holds the controllers of all DGs,
//! so the Pi layer (which attacks never touch) is internal: the Pi-carried
//! values w_j, x_j = m_P,j P_j are the FMU's true local inputs `dg[j].*`,
//! while the Sigma values come in as `rx[i,j].*` from the attack FMU.
//!
//! * `dynamics`: the control law (u_w, z, u_P, zeta, omega_n) and its RK4
//!   integration over a macro step.
//! * Model Exchange (at the end of this file): z, zeta and omega_n are the
//!   continuous states, detection works through one event indicator per
//!   link and time events for the dwell ([`detection`]).
//! * [`detection`]: the Pi estimates, residuals and alarms per link.
//! * `graph`: graph validation, Laplacian, connectivity checks.
//! * [`bounds`]: the bounds of Theorems 1 and 2.
//! * `config`: the `[communication]` and `[controller]` sections of a system
//!   file and the resolved configuration an FMU carries.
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
mod config;
pub mod detection;
mod dynamics;
mod graph;
#[cfg(test)]
pub(crate) mod testing;

pub use bounds::bounds;
pub use config::{Communication, ControllerConfig, ControllerSpec};

use detection::{Detector, Event, Settings};
use dynamics::{Gains, Inputs, Law, Neighbour, Neighbours};
use graph::{validate_pinning, Graph};
use mgfmu_model::{
    group, Built, Declare, DefaultExperiment, EventUpdate, Log, ModelError, ModelExchange, ModelExchangeInfo,
    ModelInfo, SimModel, Values, VariableTable, Vr,
};
use serde::{Deserialize, Serialize};

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// z(0) and zeta(0) for n DGs drawn from `seed`: uniform in [-1, 1) rad/s,
/// z first, then zeta (the paper chooses z(0) at random).
fn draw_initial_aux(seed: u64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut s = seed;
    let mut draw = || 2.0 * ((splitmix64(&mut s) >> 11) as f64 / (1u64 << 53) as f64) - 1.0;
    let z: Vec<f64> = (0..n).map(|_| draw()).collect();
    let zeta: Vec<f64> = (0..n).map(|_| draw()).collect();
    (z, zeta)
}

group! {
    /// The controller-wide parameters.
    struct Parameters(c: &ControllerSpec, omega_star: f64) {
        beta: f64 = real("beta", "gain beta > 0 of the coupling between Sigma and the auxiliary layer Pi (paper eqs. (u_w), (u_P)); \
             also divides in the Pi estimates (1); min is the smallest positive double").unit("1").parameter(c.beta).min(f64::MIN_POSITIVE);
        omega_star: f64 = real("omega_star", "frequency reference omega* > 0 fed to the leaders (rad/s)").unit("rad/s").parameter(omega_star)
            .min(f64::MIN_POSITIVE);
        c_omega: f64 = real("c_omega", "rate gain of the frequency controller u_omega, 1 reproduces the paper; 0 switches frequency control off (1/s)")
            .unit("1/s").parameter(c.c_omega).min(0.0);
        c_P: f64 = real("c_P", "rate gain of the power-sharing controller u_P, 1 reproduces the paper; 0 switches power sharing off (1/s)")
            .unit("1/s").parameter(c.c_p).min(0.0);
        aux_layer: bool = boolean("aux_layer", "auxiliary layer Pi present: true uses every beta term and runs detection; false is the paper's case 1 \
             (no Pi: beta terms dropped, z and zeta held, detection off). Tunable").tunable(c.aux_layer);
        isolate: bool = boolean("isolate", "isolate alarmed links: the edge leaves Sigma and Pi (both directions) if the rest stays connected with a \
             path to a leader; latched while true, false restores every edge. Tunable").tunable(false);
        seed: i32 = integer("seed", "seed of the splitmix64 draw of dg[i].z0, dg[i].zeta0 (uniform in [-1,1) rad/s); a changed seed redraws \
             those still at their start values").parameter(c.seed as i32);
    }
}

group! {
    /// The detector's settings, `detection.*`.
    struct DetectionParameters(d: Settings) {
        threshold_omega: f64 = real("threshold_omega", "alarm threshold on the frequency residual statistic min over m <= lag_steps of \
             |rx[i,j].omega(t) - omega_hat(t - m h)| (rad/s)").unit("rad/s").parameter(d.threshold_omega).min(0.0);
        threshold_mP_P: f64 = real("threshold_mP_P", "alarm threshold on the same statistic for m_P*P (rad/s)")
            .unit("rad/s").parameter(d.threshold_mp_p).min(0.0);
        dwell: f64 = real("dwell", "time a statistic must stay above its threshold before the alarm rises, and below before it falls (s)")
            .unit("s").parameter(d.dwell).min(0.0);
        lag_steps: i32 = integer("lag_steps", "communication points of lag tolerated between what Sigma delivers and the Pi values \
             (1: Jacobi master, 0: exact coupling)").parameter(d.lag_steps as i32).min(0.0).max(64.0);
    }
}

group! {
    /// The per-DG parameters, `dg[k].*`.
    struct DgParameters(k: usize, g: f64, z0: f64, zeta0: f64, omega_n0: f64) {
        g: f64 = real("g", format!("pinning gain g_{k} of DG{k}; > 0 makes DG{k} a leader that receives omega_star (1)"))
            .unit("1").parameter(g).min(0.0);
        z0: f64 = real("z0", format!("initial frequency auxiliary state z_{k}(0) (rad/s)")).unit("rad/s").parameter(z0);
        zeta0: f64 = real("zeta0", format!("initial power auxiliary state zeta_{k}(0) (rad/s)")).unit("rad/s").parameter(zeta0);
        omega_n0: f64 = real("omega_n0", format!("initial droop set-point omega_n_{k}(0) (rad/s)")).unit("rad/s").parameter(omega_n0);
    }
}

group! {
    /// What a DG measures itself, `dg[k].*`: the true local values, which Pi carries too.
    struct DgInputs(k: usize, omega_star: f64) {
        omega: f64 = real("omega", format!(
            "measured frequency omega_{k} of DG{k}, the true local value; also what Pi carries to the neighbours (rad/s)"
        )).unit("rad/s").input(omega_star);
        mP_P: f64 = real("mP_P", format!(
            "m_P,{k}*P_{k} of DG{k} from its measured active power, the true local value; also what Pi carries (rad/s)"
        )).unit("rad/s").input(0.0);
    }
}

group! {
    /// The secondary control of one DG and its auxiliary states, `dg[k].*`.
    struct DgOutputs(k: usize) {
        omega_n: f64 = real("omega_n", format!(
            "nominal-frequency set-point omega_n_{k} = omega_n_{k}(0) + integral(u_omega_{k} + u_P_{k}) to the \
             primary droop omega = omega_n - m_P P (rad/s)"
        )).unit("rad/s").output();
        u_omega: f64 = real("u_omega", format!("frequency control u_omega_{k} (rad/s2)")).unit("rad/s2").output();
        u_P: f64 = real("u_P", format!("power-sharing control u_P_{k} (rad/s2)")).unit("rad/s2").output();
        z: f64 = real("z", format!("frequency auxiliary state z_{k} of Pi (rad/s)")).unit("rad/s").output();
        zeta: f64 = real("zeta", format!("power auxiliary state zeta_{k} of Pi (rad/s)")).unit("rad/s").output();
    }
}

group! {
    /// One directed Sigma link j -> i, `rx[i,j].*`: what DG i received, its
    /// Pi estimate, residuals, alarm and isolation.
    struct LinkVars(a: usize, b: usize, omega_star: f64) {
        rx_omega: f64 = real("omega", format!("frequency of DG{b} as DG{a} received it over Sigma, possibly corrupted (rad/s)"))
            .unit("rad/s").input(omega_star);
        rx_mP_P: f64 = real("mP_P", format!("m_P*P of DG{b} as DG{a} received it over Sigma, possibly corrupted (rad/s)"))
            .unit("rad/s").input(0.0);
        omega_hat: f64 = real("omega_hat", format!(
            "DG{a}'s Pi estimate of omega_{b}, (1/beta)(zbar/beta - wbar) with zbar = beta z_{b}, \
             wbar = z_{b} - beta omega_{b}; 0 with aux_layer off (rad/s)"
        )).unit("rad/s").output();
        r_omega: f64 = real("r_omega", format!(
            "frequency residual rx[{a},{b}].omega - omega_hat (the corruption, plus any coupling lag); \
             0 with aux_layer off (rad/s)"
        )).unit("rad/s").output();
        mP_P_hat: f64 = real("mP_P_hat", format!(
            "DG{a}'s Pi estimate of m_P,{b} P_{b}, (1/beta)(xbar - zbar/beta) with zbar = beta zeta_{b}, \
             xbar = zeta_{b} + beta m_P,{b} P_{b}; 0 with aux_layer off (rad/s)"
        )).unit("rad/s").output();
        r_mP_P: f64 = real("r_mP_P", format!("power residual rx[{a},{b}].mP_P - mP_P_hat; 0 with aux_layer off (rad/s)"))
            .unit("rad/s").output();
        alarm: bool = boolean("alarm", format!("attack alarm on link {b}->{a}: a residual statistic above its threshold for detection.dwell"))
            .output();
        t_alarm: f64 = real("t_alarm", format!("time the alarm of link {b}->{a} first rose, -1 before (s)")).unit("s").output().discrete();
        isolated: bool = boolean("isolated", format!("edge {{{a},{b}}} removed from Sigma and Pi (either direction alarmed)")).output();
    }
}

/// Value references of every variable.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Vars {
    p: Parameters,
    detection: DetectionParameters,
    dg_p: Vec<DgParameters>,
    dg_in: Vec<DgInputs>,
    dg_out: Vec<DgOutputs>,
    link: Vec<LinkVars>,
    /// der(dg[k].z), der(dg[k].zeta), der(dg[k].omega_n): y's order.
    der: Vec<Vr<f64>>,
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
    /// Buffers of one step, kept so a step allocates nothing; not state.
    #[serde(skip)]
    work: Work,
}

#[derive(Debug, Clone, Default)]
struct Work {
    measured: Measured,
    buf: Vec<f64>,
}

/// The inputs of one communication point.
#[derive(Debug, Clone, Default)]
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

/// Validate the graph and gains, declare every variable.
fn build(config: &ControllerConfig) -> Result<Built<Controller>, ModelError> {
    let graph = Graph::new(config.n_dg, &config.communication)?;
    let n = graph.n();
    let c = &config.controller;
    let pinning = &config.communication.pinning;
    validate_pinning(pinning, n)?;
    check_gains(c.beta, config.omega_star, c.c_omega, c.c_p)?;
    if c.seed > i32::MAX as u64 {
        return Err(cfg_err(format!("controller.seed = {} must fit an FMI Integer (<= {})", c.seed, i32::MAX)));
    }
    let mut links = Vec::new();
    let mut link_edge = Vec::new();
    for (i, j) in config.communication.directed_links() {
        let k = graph
            .edge_index(i - 1, j - 1)
            .ok_or_else(|| cfg_err(format!("directed link ({i}, {j}) has no edge in the graph")))?;
        links.push((i - 1, j - 1));
        link_edge.push(k);
    }
    let (z0, zeta0) = draw_initial_aux(c.seed, n);
    let omega_n0 = config.omega_n0.clone();
    if omega_n0.len() != n || omega_n0.iter().any(|v| !v.is_finite()) {
        return Err(cfg_err("omega_n0 must give one finite set-point per DG".into()));
    }

    let mut table = VariableTable::new();
    let mut d = Declare::new(&mut table);
    let det = detection::DEFAULT;
    let p = Parameters::declare(&mut d, c, config.omega_star)?;
    let detection = d.within("detection", |d| DetectionParameters::declare(d, det))?;
    let mut dg_p = Vec::with_capacity(n);
    for i in 0..n {
        let k = i + 1;
        dg_p.push(
            d.within(format!("dg[{k}]"), |d| DgParameters::declare(d, k, pinning[i], z0[i], zeta0[i], omega_n0[i]))?,
        );
    }
    let mut dg_in = Vec::with_capacity(n);
    for k in 1..=n {
        dg_in.push(d.within(format!("dg[{k}]"), |d| DgInputs::declare(d, k, config.omega_star))?);
    }
    let mut dg_out = Vec::with_capacity(n);
    for k in 1..=n {
        dg_out.push(d.within(format!("dg[{k}]"), |d| DgOutputs::declare(d, k))?);
    }
    let mut link = Vec::with_capacity(links.len());
    for &(i, j) in &links {
        let (a, b) = (i + 1, j + 1);
        link.push(d.within(format!("rx[{a},{b}]"), |d| LinkVars::declare(d, a, b, config.omega_star))?);
    }
    let der = declare_derivatives(&mut d, &dg_in, &dg_out, &link, &links)?;
    let vars = Vars { p, detection, dg_p, dg_in, dg_out, link, der };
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
        pinning: pinning.clone(),
        gains: Gains { beta: c.beta, omega_star: config.omega_star, c_omega: c.c_omega, c_p: c.c_p, aux: c.aux_layer },
        settings: det,
        active: vec![true; n_edges],
        refused: vec![false; n_edges],
        nb: Vec::new(),
        detectors: vec![Detector::default(); n_links],
        work: Work::default(),
    };
    let info = ModelInfo {
        kind: Controller::KIND,
        model_name: format!("mgfmu controller ({})", config.system),
        model_identifier: "mgfmu_controller".to_string(),
        description: format!(
            "Cyber-resilient distributed secondary control of {n} DGs: leader-follower frequency control and \
             leaderless power sharing over the control layer Sigma with the hidden auxiliary layer Pi, \
             per-link attack detection and optional link isolation"
        ),
        default_experiment: DefaultExperiment::SYSTEM,
        model_exchange: Some(ModelExchangeInfo { event_indicators: n_links }),
    };
    Ok(Built { model, table, info })
}

/// The state derivatives, in y's order, each with what it reads: its own
/// and its graph neighbours' auxiliary states and measurements, and for
/// omega_n what Sigma delivers to the DG.
fn declare_derivatives(
    d: &mut Declare<'_>,
    dg_in: &[DgInputs],
    dg_out: &[DgOutputs],
    link: &[LinkVars],
    links: &[(usize, usize)],
) -> Result<Vec<Vr<f64>>, ModelError> {
    let n = dg_out.len();
    let into = |i: usize| links.iter().enumerate().filter(move |(_, &(r, _))| r == i).map(|(l, &(_, j))| (l, j));
    let mut der = Vec::with_capacity(3 * n);
    for i in 0..n {
        let reads = [dg_out[i].z.vr(), dg_in[i].omega.vr()]
            .into_iter()
            .chain(into(i).flat_map(|(_, j)| [dg_out[j].z.vr(), dg_in[j].omega.vr()]))
            .collect();
        let what = format!("dz_{}/dt of Pi (rad/s2); 0 with aux_layer off", i + 1);
        der.push(d.derivative(dg_out[i].z, what).unit("rad/s2").depends_on(reads).add()?);
    }
    for i in 0..n {
        let reads = [dg_out[i].zeta.vr(), dg_in[i].mP_P.vr()]
            .into_iter()
            .chain(into(i).flat_map(|(_, j)| [dg_out[j].zeta.vr(), dg_in[j].mP_P.vr()]))
            .collect();
        let what = format!("dzeta_{}/dt of Pi (rad/s2); 0 with aux_layer off", i + 1);
        der.push(d.derivative(dg_out[i].zeta, what).unit("rad/s2").depends_on(reads).add()?);
    }
    for i in 0..n {
        let own = [dg_in[i].omega, dg_in[i].mP_P, dg_out[i].z, dg_out[i].zeta];
        let reads = own
            .iter()
            .map(|v| v.vr())
            .chain(into(i).flat_map(|(l, j)| {
                [link[l].rx_omega.vr(), link[l].rx_mP_P.vr(), dg_out[j].z.vr(), dg_out[j].zeta.vr()]
            }))
            .collect();
        let what = format!("domega_n_{}/dt = u_omega_{0} + u_P_{0} (rad/s2)", i + 1);
        der.push(d.derivative(dg_out[i].omega_n, what).unit("rad/s2").depends_on(reads).add()?);
    }
    Ok(der)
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

    /// Read the inputs into `m`, rejecting non-finite values with the variable's name.
    fn read_inputs(&self, values: &Values, m: &mut Measured) -> Result<(), ModelError> {
        let v = &self.vars;
        let get = |vr: Vr<f64>, what: &dyn Fn() -> String| {
            let x = values[vr];
            if x.is_finite() {
                Ok(x)
            } else {
                Err(ModelError::new(format!("controller: input {} = {x} is not finite", what())))
            }
        };
        let Measured { omega, x, rx_omega, rx_x } = m;
        for v in [&mut *omega, &mut *x, &mut *rx_omega, &mut *rx_x] {
            v.clear();
        }
        for (i, dg) in v.dg_in.iter().enumerate() {
            omega.push(get(dg.omega, &|| format!("dg[{}].omega", i + 1))?);
            x.push(get(dg.mP_P, &|| format!("dg[{}].mP_P", i + 1))?);
        }
        for (l, lv) in v.link.iter().enumerate() {
            rx_omega.push(get(lv.rx_omega, &|| format!("{}.omega", self.link_name(l)))?);
            rx_x.push(get(lv.rx_mP_P, &|| format!("{}.mP_P", self.link_name(l)))?);
        }
        Ok(())
    }

    /// Read and check the fixed parameters into the run state.
    fn read_parameters(&mut self, values: &Values, log: &mut dyn Log) -> Result<(), ModelError> {
        let v = &self.vars;
        let n = self.n();
        let gains = Gains {
            beta: values[v.p.beta],
            omega_star: values[v.p.omega_star],
            c_omega: values[v.p.c_omega],
            c_p: values[v.p.c_P],
            aux: values[v.p.aux_layer],
        };
        check_gains(gains.beta, gains.omega_star, gains.c_omega, gains.c_p)?;
        let pinning: Vec<f64> = v.dg_p.iter().map(|dg| values[dg.g]).collect();
        validate_pinning(&pinning, n)?;
        let lag = values[v.detection.lag_steps];
        let settings = Settings {
            threshold_omega: values[v.detection.threshold_omega],
            threshold_mp_p: values[v.detection.threshold_mP_P],
            dwell: values[v.detection.dwell],
            lag_steps: lag.max(0) as usize,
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
        if !(0..=64).contains(&lag) {
            return Err(cfg_err(format!("detection.lag_steps = {lag} must be in 0..=64")));
        }
        let seed = values[v.p.seed];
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
        for (i, dg) in v.dg_p.iter().enumerate() {
            let pick = |vr: Vr<f64>, start: f64, drawn: &[f64]| {
                let x = values[vr];
                if redraw && x.to_bits() == start.to_bits() {
                    drawn[i]
                } else {
                    x
                }
            };
            y[i] = pick(dg.z0, self.export_z0[i], &dz);
            y[n + i] = pick(dg.zeta0, self.export_zeta0[i], &dzeta);
            y[2 * n + i] = values[dg.omega_n0];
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

    /// The outputs of the inputs `m` and the state; `buf` is scratch.
    fn write_outputs(&self, values: &mut Values, m: &Measured, buf: &mut Vec<f64>) {
        let n = self.n();
        let inp = m.inputs();
        let Inputs { omega, x, rx_omega, rx_x } = inp;
        let law = Law { nb: &self.nb, pinning: &self.pinning, gains: self.gains };
        buf.clear();
        buf.resize(9 * n, 0.0);
        let (u_omega, rest) = buf.split_at_mut(n);
        let (u_p, rest) = rest.split_at_mut(n);
        let (dy, scratch) = rest.split_at_mut(3 * n);
        law.controls(&self.y, &inp, u_omega, u_p);
        let v = &self.vars;
        law.rhs(&self.y, &inp, dy, scratch);
        for (&vr, &d) in v.der.iter().zip(&*dy) {
            values[vr] = d;
        }
        for (i, dg) in v.dg_out.iter().enumerate() {
            values[dg.omega_n] = self.y[2 * n + i];
            values[dg.u_omega] = u_omega[i];
            values[dg.u_P] = u_p[i];
            values[dg.z] = self.y[i];
            values[dg.zeta] = self.y[n + i];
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
            values[lv.omega_hat] = w_hat;
            values[lv.r_omega] = if aux { rx_omega[l] - w_hat } else { 0.0 };
            values[lv.mP_P_hat] = x_hat;
            values[lv.r_mP_P] = if aux { rx_x[l] - x_hat } else { 0.0 };
            values[lv.alarm] = self.detectors[l].alarm;
            values[lv.t_alarm] = self.detectors[l].t_alarm;
            values[lv.isolated] = !self.active[self.link_edge[l]];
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
            let change = det.step(&set, (rx_omega[l], w_hat), (rx_x[l], x_hat), t, h);
            self.log_alarm(l, change, t + h, log);
        }
    }

    /// What an alarm change on link `l` at time `t` tells the log.
    fn log_alarm(&self, l: usize, change: Option<Event>, t: f64, log: &mut dyn Log) {
        let det = &self.detectors[l];
        match change {
            Some(Event::Rose) => {
                let (so, sx) = (det.s_omega, det.s_x);
                let (i, j) = self.links[l];
                log.warning(&format!(
                    "{}: attack alarm on link {}->{} at t = {t} s (residual statistics {so:.4} rad/s on omega, \
                     {sx:.4} rad/s on mP_P)",
                    self.link_name(l),
                    j + 1,
                    i + 1,
                ));
            }
            Some(Event::Fell) => log.info(&format!("{}: alarm cleared at t = {t} s", self.link_name(l))),
            None => {}
        }
    }

    /// The Pi estimates (w_hat, x_hat) of link l's sender.
    fn estimates(&self, m: &Measured, l: usize) -> (f64, f64) {
        let (n, beta, j) = (self.n(), self.gains.beta, self.links[l].1);
        (detection::omega_hat(beta, self.y[j], m.omega[j]), detection::mp_p_hat(beta, self.y[n + j], m.x[j]))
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
    type Config = ControllerConfig;
    const KIND: &'static str = "controller";

    fn build(config: &ControllerConfig) -> Result<Built<Controller>, ModelError> {
        build(config)
    }

    fn initialize(&mut self, values: &mut Values, _t_start: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        self.read_parameters(values, log)?;
        self.active.iter_mut().for_each(|a| *a = true);
        self.refused.iter_mut().for_each(|r| *r = false);
        self.detectors.iter_mut().for_each(|d| *d = Detector::default());
        self.rebuild_neighbours();
        let mut w = std::mem::take(&mut self.work);
        self.read_inputs(values, &mut w.measured)?;
        self.write_outputs(values, &w.measured, &mut w.buf);
        self.work = w;
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::new(format!("controller: communication step h = {h} must be positive")));
        }
        let aux = values[self.vars.p.aux_layer];
        if aux != self.gains.aux {
            log.info(&format!("controller: auxiliary layer switched {} at t = {t} s", if aux { "on" } else { "off" }));
            self.gains.aux = aux;
        }
        let mut w = std::mem::take(&mut self.work);
        self.read_inputs(values, &mut w.measured)?;
        let m = &w.measured;
        let isolate = values[self.vars.p.isolate];
        if !isolate {
            self.restore_all(t, log);
        }
        // Alarms rise at t + h (the dwell ends with this step), so an edge
        // they isolate leaves the graph from t + h on: after the integration.
        self.detect(m, t, h, log);
        let inp = m.inputs();
        let law = Law { nb: &self.nb, pinning: &self.pinning, gains: self.gains };
        let n_sub = law.substeps(h);
        let mut y = std::mem::take(&mut self.y);
        law.advance(&mut y, &inp, h, n_sub, &mut w.buf);
        self.y = y;
        if isolate {
            self.isolate_alarmed(t + h, log);
        }
        self.write_outputs(values, &w.measured, &mut w.buf);
        self.work = w;
        Ok(())
    }

    fn model_exchange(&mut self) -> Option<&mut dyn ModelExchange> {
        Some(self)
    }
}

/// Model Exchange: y = (z, zeta, omega_n) is x; the event indicator of each
/// link is positive while a residual statistic is above its threshold;
/// alarms and isolation change at events only. What differs from
/// co-simulation: the residual is compared at the same instant (no
/// `lag_steps`), the dwell runs from the located crossing rather than from
/// the first communication point above threshold, and `aux_layer` /
/// `isolate` set in Event Mode act at that event's fmi2NewDiscreteStates.
impl ModelExchange for Controller {
    fn states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.y);
    }

    fn set_states(&mut self, x: &[f64]) {
        self.y.copy_from_slice(x);
    }

    fn evaluate(&mut self, values: &mut Values, _t: f64, dx: &mut [f64], z: &mut [f64]) -> Result<(), ModelError> {
        let mut w = std::mem::take(&mut self.work);
        self.read_inputs(values, &mut w.measured)?;
        let m = &w.measured;
        let law = Law { nb: &self.nb, pinning: &self.pinning, gains: self.gains };
        w.buf.clear();
        w.buf.resize(4 * self.n(), 0.0);
        law.rhs(&self.y, &m.inputs(), dx, &mut w.buf);
        for (l, zl) in z.iter_mut().enumerate() {
            *zl = if self.gains.aux {
                let (w_hat, x_hat) = self.estimates(m, l);
                detection::indicator(&self.settings, m.rx_omega[l] - w_hat, m.rx_x[l] - x_hat)
            } else {
                // Detection is off: no event to locate.
                -1.0
            };
        }
        self.write_outputs(values, &w.measured, &mut w.buf);
        self.work = w;
        Ok(())
    }

    fn update_discrete(&mut self, values: &mut Values, t: f64, log: &mut dyn Log) -> Result<EventUpdate, ModelError> {
        let aux = values[self.vars.p.aux_layer];
        if aux != self.gains.aux {
            log.info(&format!("controller: auxiliary layer switched {} at t = {t} s", if aux { "on" } else { "off" }));
            self.gains.aux = aux;
        }
        let mut w = std::mem::take(&mut self.work);
        self.read_inputs(values, &mut w.measured)?;
        let m = &w.measured;
        let isolate = values[self.vars.p.isolate];
        if !isolate {
            self.restore_all(t, log);
        }
        let mut next: Option<f64> = None;
        if self.gains.aux {
            for l in 0..self.links.len() {
                let (w_hat, x_hat) = self.estimates(m, l);
                let set = self.settings;
                let (change, due) = self.detectors[l].event(&set, (m.rx_omega[l], w_hat), (m.rx_x[l], x_hat), t);
                self.log_alarm(l, change, t, log);
                next = match (next, due) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                };
            }
        } else {
            self.detectors.iter_mut().for_each(Detector::disable);
        }
        if isolate {
            self.isolate_alarmed(t, log);
        }
        self.work = w;
        Ok(EventUpdate { next_time_event: next, ..EventUpdate::default() })
    }
}
