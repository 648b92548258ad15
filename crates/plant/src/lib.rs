//! The droop-controlled islanded microgrid (the physical layer).
//!
//! * `config`: the `[electrical]` section of a system file and the
//!   resolved configuration an FMU carries.
//! * `network`: validation of the electrical data, admittance assembly and
//!   the sparse network solves (`sparse`: LDL^T in minimum-degree order).
//! * `powerflow`: the droop power flow a run starts from, and
//!   [`steady_state`], the secondary-controlled equilibrium.
//! * `phasor` (fidelity 1) and `dq` (fidelity 2, Pogaku et al. 2007).
//! * `exchange`: Model Exchange, both fidelities' states and derivatives
//!   for the importer's solver.
//!
//! Powers: internally every P and Q is v_d*i_d + v_q*i_q (and v_q*i_d -
//! v_d*i_q) of peak-phase dq quantities (S = V I^*, peak phasors), which is
//! what the droop laws act on: m_P and n_Q are per W and var of that
//! quantity (the paper's). The `power_convention` parameter only scales
//! what the power outputs report, so changing it never changes the
//! dynamics; `dg[i].mP_P` is the droop term m_P*P in rad/s in either case.

mod config;
mod dq;
mod exchange;
mod integrate;
mod network;
mod phasor;
mod powerflow;
mod sparse;
#[cfg(test)]
mod testing;
#[cfg(test)]
mod tests;

pub use config::{Dg, Electrical, Impedance, Line, Load, PlantConfig, PowerConvention};
// Reached through Plant::network and steady_state (the benches read them).
pub use integrate::SolverCounts;
pub use network::Network;
pub use powerflow::OperatingPoint;
pub use sparse::Ldl;

use mgfmu_model::{
    group, Built, Declare, DefaultExperiment, Log, ModelError, ModelExchange, ModelExchangeInfo, ModelInfo, SimModel,
    Values, VariableTable, Vr,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The inputs both fidelities read during a step (held constant over it).
#[derive(Debug, Clone, Copy)]
struct Inputs<'a> {
    omega_n: &'a [f64],
    v_n: &'a [f64],
    scale: &'a [f64],
}

/// What the fidelities report, all powers peak-dq (W, var).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct Outputs {
    omega: Vec<f64>,
    /// Measured (low-pass filtered) P and Q, what the droop uses.
    p: Vec<f64>,
    q: Vec<f64>,
    /// Unfiltered P at the DG's capacitor.
    p_inst: Vec<f64>,
    /// Capacitor voltage magnitude (V peak phase).
    v_dg: Vec<f64>,
    delta: Vec<f64>,
    v_bus: Vec<f64>,
    p_load: Vec<f64>,
    /// Resistive losses in the coupling inductors, feeders and lines.
    p_loss: f64,
}

impl Outputs {
    fn clear(&mut self) {
        self.clear_state_part();
        self.clear_evaluated_part();
    }

    /// What the averaged dq fidelity reads off its state.
    fn clear_state_part(&mut self) {
        for v in [&mut self.omega, &mut self.p, &mut self.q, &mut self.v_dg, &mut self.delta] {
            v.clear();
        }
        self.p_loss = 0.0;
    }

    /// What it needs an evaluation of f for.
    fn clear_evaluated_part(&mut self) {
        for v in [&mut self.p_inst, &mut self.v_bus, &mut self.p_load] {
            v.clear();
        }
    }
}

/// The state of the chosen fidelity.
#[derive(Debug, Clone, Serialize, Deserialize)]
enum Fidelity {
    Phasor(phasor::Phasor),
    Dq(dq::Dq),
}

impl Fidelity {
    fn step(&mut self, net: &Network, inp: &Inputs<'_>, h: f64, solver: &Solver) -> Result<(), ModelError> {
        match self {
            Fidelity::Phasor(m) => m.step(net, inp, h, solver.h_max_phasor),
            Fidelity::Dq(m) => m.step(net, inp, h, &solver.dq),
        }
    }
    fn outputs(&mut self, net: &Network, inp: &Inputs<'_>, out: &mut Outputs) -> Result<(), ModelError> {
        match self {
            Fidelity::Phasor(m) => m.outputs(net, inp, out),
            Fidelity::Dq(m) => m.outputs(net, inp, out),
        }
    }
}

/// The co-simulation integrators' settings (the `solver.*` parameters).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Solver {
    h_max_phasor: f64,
    dq: dq::DqSolver,
}

/// Defaults of the `solver.*` parameters. The dq tolerance is chosen so that
/// case 3's state error against RK4 at 0.05 ms stays below 1e-6 of each
/// state kind's largest value (docs/plant.md, "Integrators").
const H_MAX_PHASOR: f64 = 1e-3;
const H_MAX_DQ: f64 = 5e-5;
const RTOL_DQ: f64 = 1e-6;
const METHOD_AUTO: i32 = 0;
const METHOD_RK4: i32 = 1;
const METHOD_ROSW: i32 = 2;
/// solver.method_dq = 0 takes ROS34PW2 up to this many dq states, RK4 above:
/// the border of its W^-1 by blocks (the independent branch currents) is a
/// dense matrix, n_b^2 per stage. Time in the plant's fmi2DoStep per 1 ms
/// macro step, generated systems with one Jacobian (issue 13, sixth pass),
/// ROS34PW2 against RK4 at 0.05 ms: 10 against 40 us at 16 DGs (280 states),
/// 30 against 80 at 32 (564), 60 against 120 at 48 (846), 140 against 160 at
/// 64 (1128), 740 against 340 at 128 (2260). Up to 900 it is at least twice
/// as fast, with room for the Jacobians that load changes cost it.
const AUTO_ROSW_MAX_STATES: usize = 900;

/// The secondary-controlled operating point of a network at its rated
/// loads and v_n = v_ref: every omega_i = omega* and m_P_i P_i equal for all
/// i (so all omega_n_i are equal, omega* + m_P P). The exporter computes it
/// once; its set-points are the start values of `dg[i].omega_n`.
pub fn steady_state(omega_star: f64, electrical: &Electrical) -> Result<OperatingPoint, ModelError> {
    let net = Network::new(omega_star, electrical)?;
    let v_n = vec![net.v_ref; net.n_dg()];
    let scale = vec![1.0; net.load.len()];
    powerflow::solve(&net, powerflow::Mode::Secondary { omega: net.omega_star }, &v_n, &scale)
}

group! {
    /// The droop coefficients of one DG, `dg[k].*`.
    struct DgDroop(k: usize, d: &Dg) {
        m_P: f64 = real("m_P", format!("P-f droop coefficient of DG{k} ({}): rad/s per W of peak-dq active power", d.name))
            .parameter(d.m_p).unit("rad/s/W").min(0.0);
        n_Q: f64 = real("n_Q", format!("Q-V droop coefficient of DG{k} ({}): V (peak phase) per var of peak-dq reactive power", d.name))
            .parameter(d.n_q).unit("V/var").min(0.0);
    }
}

group! {
    /// The secondary set-points of one DG, `dg[k].*`: the plant's inputs.
    struct DgSetpoints(k: usize, omega_n0: f64, v_ref: f64) {
        omega_n: f64 = real("omega_n", format!(
            "secondary set-point of DG{k}'s P-f droop, omega_{k} = omega_n - m_P*P (rad/s); \
             the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)"
        )).input(omega_n0).unit("rad/s");
        v_n: f64 = real("v_n", format!(
            "voltage set-point of DG{k}'s Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase); \
             must be > 0, so min is the smallest positive double"
        )).input(v_ref).unit("V").min(f64::MIN_POSITIVE);
    }
}

group! {
    /// The multiplier of one load, `load[k].scale`.
    struct LoadInput(k: usize, l: &Load, v_rated_ll: f64) {
        scale: f64 = real("scale", format!(
            "multiplier of load L{k} ({}): its admittance is scale times the rated one \
             (P = {} W, Q = {} var three-phase at {} V line-to-line); 1 = rated, >= 0",
            l.name, l.p, l.q, v_rated_ll
        )).input(1.0).min(0.0);
    }
}

group! {
    /// What the plant reports of one DG, `dg[k].*`.
    pub struct DgOutputs(k: usize, nm: &str, cd: &str) {
        omega: f64 = real("omega", format!("angular frequency of DG{k} ({nm}) (rad/s)")).output().unit("rad/s");
        P: f64 = real("P", format!(
            "measured (low-pass filtered) active power of DG{k} at its filter capacitor (W), {cd} when \
             power_convention has its start value; see power_convention"
        )).output().unit("W");
        Q: f64 = real("Q", format!(
            "measured (low-pass filtered) reactive power of DG{k}, positive when supplying lagging loads (var), \
             {cd} when power_convention has its start value; see power_convention"
        )).output().unit("var");
        mP_P: f64 = real("mP_P", format!(
            "droop term m_P*P of DG{k} (rad/s), P in the peak-dq convention whatever power_convention says"
        )).output().unit("rad/s");
        v: f64 = real("v", format!("output (filter capacitor) voltage magnitude of DG{k} (V, peak phase)")).output().unit("V");
        delta: f64 = real("delta", format!("angle of DG{k}'s reference frame against DG1's (rad), diagnostic"))
            .output().unit("rad");
    }
}

group! {
    /// The voltage of one bus, `bus[b].v`.
    struct BusOutput(b: usize) {
        v: f64 = real("v", format!("voltage magnitude of bus B{b} (V, peak phase)")).output().unit("V");
    }
}

group! {
    /// The power of one load, `load[k].P`.
    struct LoadOutput(k: usize, l: &Load, cd: &str) {
        P: f64 = real("P", format!(
            "active power drawn by load L{k} ({}) (W), {cd} when power_convention has its start value; \
             see power_convention",
            l.name
        )).output().unit("W");
    }
}

/// Every variable of the plant, in value-reference order.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Vars {
    fidelity: Vr<i32>,
    convention: Vr<i32>,
    h_max_phasor: Vr<f64>,
    h_max_dq: Vr<f64>,
    method_dq: Vr<i32>,
    rtol_dq: Vr<f64>,
    droop: Vec<DgDroop>,
    setpoints: Vec<DgSetpoints>,
    load_in: Vec<LoadInput>,
    dg: Vec<DgOutputs>,
    bus: Vec<BusOutput>,
    load_out: Vec<LoadOutput>,
    p_loss: Vr<f64>,
    states: exchange::StateVars,
}

impl Vars {
    fn declare(d: &mut Declare<'_>, config: &PlantConfig, net: &Network) -> Result<Vars, ModelError> {
        let e = &config.electrical;
        let cd = e.power_convention.describe();
        let fidelity = d
            .integer(
                "fidelity",
                "model fidelity: 1 = phasor (quasi-static network, droop and power-filter dynamics), \
                 2 = averaged dq (Pogaku et al. 2007: power, voltage and current loops, LC filter, R-L network)",
            )
            .parameter(1)
            .min(1.0)
            .max(2.0)
            .add()?;
        let convention = d
            .integer(
                "power_convention",
                "convention of the power outputs: 1 = peak-dq v_d*i_d+v_q*i_q with peak-phase dq values \
                 (2/3 of three-phase power, the paper's), 2 = true three-phase power; does not change the dynamics",
            )
            .parameter(convention_code(e.power_convention))
            .min(1.0)
            .max(2.0)
            .add()?;
        let h_max_phasor = d
            .real("solver.h_max_phasor", "largest internal RK4 substep of the phasor fidelity in co-simulation (s)")
            .parameter(H_MAX_PHASOR)
            .unit("s")
            .min(0.0)
            .add()?;
        let h_max_dq = d
            .real(
                "solver.h_max_dq",
                "largest internal RK4 substep of the averaged dq fidelity in co-simulation, when solver.method_dq = 1 (s)",
            )
            .parameter(H_MAX_DQ)
            .unit("s")
            .min(0.0)
            .add()?;
        let method_dq = d
            .integer(
                "solver.method_dq",
                format!(
                    "integrator of the averaged dq fidelity in co-simulation: 1 = classical RK4 in equal substeps of \
                     solver.h_max_dq (the accuracy reference), 2 = Rosenbrock-W ROS34PW2 (L-stable, third order, \
                     dense Jacobian) with error control at solver.rtol_dq, large steps where the fast loops are at \
                     rest; 0 = 2 for systems of up to {AUTO_ROSW_MAX_STATES} dq states (11 per DG and 2 per branch), \
                     1 above"
                ),
            )
            .parameter(METHOD_AUTO)
            .min(0.0)
            .max(2.0)
            .add()?;
        let rtol_dq = d
            .real(
                "solver.rtol_dq",
                "relative tolerance of solver.method_dq = 2: each step's error estimate stays below rtol_dq times \
                 the larger of the state's magnitude and the largest start value of its kind (1)",
            )
            .parameter(RTOL_DQ)
            .unit("1")
            .min(0.0)
            .add()?;
        let mut droop = Vec::new();
        for (i, g) in e.dg.iter().enumerate() {
            droop.push(d.within(format!("dg[{}]", i + 1), |d| DgDroop::declare(d, i + 1, g))?);
        }
        let mut setpoints = Vec::new();
        for (i, w) in config.steady.omega_n.iter().enumerate() {
            setpoints.push(d.within(format!("dg[{}]", i + 1), |d| DgSetpoints::declare(d, i + 1, *w, net.v_ref))?);
        }
        let mut load_in = Vec::new();
        for (k, l) in e.load.iter().enumerate() {
            load_in.push(d.within(format!("load[{}]", k + 1), |d| LoadInput::declare(d, k + 1, l, e.v_rated_ll))?);
        }
        let mut dg = Vec::new();
        for (i, g) in e.dg.iter().enumerate() {
            dg.push(d.within(format!("dg[{}]", i + 1), |d| DgOutputs::declare(d, i + 1, &g.name, cd))?);
        }
        let mut bus = Vec::new();
        for b in 1..=net.n_bus {
            bus.push(d.within(format!("bus[{b}]"), |d| BusOutput::declare(d, b))?);
        }
        let mut load_out = Vec::new();
        for (k, l) in e.load.iter().enumerate() {
            load_out.push(d.within(format!("load[{}]", k + 1), |d| LoadOutput::declare(d, k + 1, l, cd))?);
        }
        let p_loss = d
            .real(
                "network.P_loss",
                format!(
                    "resistive losses of all coupling inductors, feeders and lines (W), {cd} when power_convention \
                     has its start value; see power_convention"
                ),
            )
            .output()
            .unit("W")
            .add()?;
        let inputs = exchange::InputVrs {
            omega_n: setpoints.iter().map(|s| s.omega_n).collect(),
            v_n: setpoints.iter().map(|s| s.v_n).collect(),
            scale: load_in.iter().map(|l| l.scale).collect(),
        };
        let states = exchange::declare(d, net, &config.steady, &inputs)?;
        Ok(Vars {
            fidelity,
            convention,
            h_max_phasor,
            h_max_dq,
            method_dq,
            rtol_dq,
            droop,
            setpoints,
            load_in,
            dg,
            bus,
            load_out,
            p_loss,
            states,
        })
    }
}

/// The plant model: the network from the configuration, the value
/// references, and the state of the fidelity chosen at initialization.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plant {
    base: Network,
    net: Network,
    vr: Vars,
    state: Option<Fidelity>,
    solver: Solver,
    factor: f64,
    out: Outputs,
    /// Parameters and inputs the current state was initialized from, so a
    /// repeated `initialize` with unchanged values does not redo the power flow.
    init_key: Option<Vec<f64>>,
    omega_n: Vec<f64>,
    v_n: Vec<f64>,
    scale: Vec<f64>,
    /// Model Exchange: x as the importer last set it; the part of the
    /// fidelity not chosen is held here.
    held: Vec<f64>,
    /// The secondary-controlled point of the start values: the power flow
    /// of `initialize` starts from it (for the start set-points it is the
    /// answer). Part of the configuration, so not of the FMU state.
    #[serde(skip)]
    steady: Option<Arc<powerflow::OperatingPoint>>,
    /// The last step left the outputs that need an evaluation of f (bus
    /// voltages, load powers, dx) to `complete_outputs`.
    outputs_deferred: bool,
}

fn convention_code(c: PowerConvention) -> i32 {
    match c {
        PowerConvention::PeakDq => 1,
        PowerConvention::ThreePhase => 2,
    }
}

impl Plant {
    pub fn network(&self) -> &Network {
        &self.net
    }

    /// What the averaged dq fidelity's adaptive integrator did since
    /// initialization (None for the phasor fidelity).
    pub fn dq_solver_counts(&self) -> Option<SolverCounts> {
        match &self.state {
            Some(Fidelity::Dq(d)) => Some(d.solver_counts()),
            _ => None,
        }
    }

    #[cfg(test)]
    fn state(&self) -> Option<&Fidelity> {
        self.state.as_ref()
    }

    /// Read and check the inputs into the model's buffers.
    fn read_inputs(&mut self, values: &Values) -> Result<(), ModelError> {
        self.omega_n.clear();
        self.omega_n.extend(self.vr.setpoints.iter().map(|s| values[s.omega_n]));
        self.v_n.clear();
        self.v_n.extend(self.vr.setpoints.iter().map(|s| values[s.v_n]));
        self.scale.clear();
        self.scale.extend(self.vr.load_in.iter().map(|l| values[l.scale]));
        for (i, w) in self.omega_n.iter().enumerate() {
            if !w.is_finite() {
                return Err(ModelError::new(format!("plant: input dg[{}].omega_n = {w} is not finite", i + 1)));
            }
        }
        for (i, v) in self.v_n.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(ModelError::new(format!(
                    "plant: input dg[{}].v_n = {v} must be a positive voltage",
                    i + 1
                )));
            }
        }
        for (k, s) in self.scale.iter().enumerate() {
            if !(s.is_finite() && *s >= 0.0) {
                return Err(ModelError::new(format!(
                    "plant: input load[{}].scale = {s} must be finite and >= 0",
                    k + 1
                )));
            }
        }
        Ok(())
    }

    fn write_outputs(&self, values: &mut Values) {
        self.write_state_outputs(values);
        self.write_evaluated_outputs(values);
    }

    fn write_state_outputs(&self, values: &mut Values) {
        let o = &self.out;
        let f = self.factor;
        for (i, (d, vr)) in self.net.dg.iter().zip(&self.vr.dg).enumerate() {
            values[vr.omega] = o.omega[i];
            values[vr.P] = f * o.p[i];
            values[vr.Q] = f * o.q[i];
            values[vr.mP_P] = d.m_p * o.p[i];
            values[vr.v] = o.v_dg[i];
            values[vr.delta] = o.delta[i];
        }
        values[self.vr.p_loss] = f * o.p_loss;
        self.write_x(values);
    }

    /// The values `on_demand` names.
    fn write_evaluated_outputs(&self, values: &mut Values) {
        let o = &self.out;
        let f = self.factor;
        for (b, vr) in self.vr.bus.iter().enumerate() {
            values[vr.v] = o.v_bus[b];
        }
        for (k, vr) in self.vr.load_out.iter().enumerate() {
            values[vr.P] = f * o.p_load[k];
        }
        self.write_dx(values);
    }
}

impl SimModel for Plant {
    type Config = PlantConfig;
    const KIND: &'static str = "plant";

    fn build(config: &PlantConfig) -> Result<Built<Plant>, ModelError> {
        let base = Network::new(config.omega_star, &config.electrical)?;
        if config.steady.omega_n.len() != base.n_dg() {
            return Err(ModelError::new(format!(
                "plant configuration: the steady operating point has {} set-points for {} DGs",
                config.steady.omega_n.len(),
                base.n_dg()
            )));
        }
        let mut table = VariableTable::new();
        let vr = Vars::declare(&mut Declare::new(&mut table), config, &base)?;
        let n_states = vr.states.len();
        let info = ModelInfo {
            kind: Self::KIND,
            model_name: format!("mgfmu plant: droop-controlled islanded microgrid `{}`", config.system),
            model_identifier: "mgfmu_plant".to_string(),
            description: format!(
                "Islanded AC microgrid of {} droop-controlled inverter DGs, {} buses, {} lines and {} \
                 constant-impedance loads; fidelity 1 = phasor (quasi-static network), 2 = averaged dq \
                 (Pogaku et al. 2007). Starts at the droop steady state of its inputs.",
                base.n_dg(),
                base.n_bus,
                base.line.len(),
                base.load.len()
            ),
            default_experiment: DefaultExperiment::SYSTEM,
            model_exchange: Some(ModelExchangeInfo { event_indicators: 0 }),
        };
        let plant = Plant {
            net: base.clone(),
            factor: base.convention.factor(),
            base,
            vr,
            state: None,
            solver: Solver { h_max_phasor: H_MAX_PHASOR, dq: dq::DqSolver::RosW { rtol: RTOL_DQ } },
            out: Outputs::default(),
            init_key: None,
            omega_n: vec![],
            v_n: vec![],
            scale: vec![],
            held: vec![0.0; n_states],
            steady: Some(Arc::new(config.steady.clone())),
            outputs_deferred: false,
        };
        Ok(Built { model: plant, table, info })
    }

    fn initialize(&mut self, values: &mut Values, _t_start: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        self.read_inputs(values)?;
        let vr = &self.vr;
        let fidelity = values[vr.fidelity];
        if fidelity != 1 && fidelity != 2 {
            return Err(ModelError::new(format!("plant: fidelity = {fidelity}; use 1 (phasor) or 2 (averaged dq)")));
        }
        self.factor = match values[vr.convention] {
            1 => PowerConvention::PeakDq.factor(),
            2 => PowerConvention::ThreePhase.factor(),
            c => {
                return Err(ModelError::new(format!(
                    "plant: power_convention = {c}; use 1 (peak-dq) or 2 (three-phase)"
                )))
            }
        };
        let mut positive = [0.0; 3];
        for (slot, (vr, name)) in positive.iter_mut().zip([
            (vr.h_max_phasor, "solver.h_max_phasor"),
            (vr.h_max_dq, "solver.h_max_dq"),
            (vr.rtol_dq, "solver.rtol_dq"),
        ]) {
            let v = values[vr];
            if !(v.is_finite() && v > 0.0) {
                return Err(ModelError::new(format!("plant: {name} = {v} must be positive")));
            }
            *slot = v;
        }
        let [h_max_phasor, h_max_dq, rtol_dq] = positive;
        let method = match values[vr.method_dq] {
            METHOD_AUTO if dq::state_count(&self.base) <= AUTO_ROSW_MAX_STATES => METHOD_ROSW,
            METHOD_AUTO => METHOD_RK4,
            m => m,
        };
        let dq = match method {
            METHOD_RK4 => dq::DqSolver::Rk4 { h_max: h_max_dq },
            METHOD_ROSW => dq::DqSolver::RosW { rtol: rtol_dq },
            m => {
                return Err(ModelError::new(format!(
                    "plant: solver.method_dq = {m}; use 0 (automatic), 1 (RK4, fixed substeps) or 2 (Rosenbrock-W, \
                     error control)"
                )))
            }
        };
        self.solver = Solver { h_max_phasor, dq };
        let mut net = self.base.clone();
        for (i, (d, droop)) in net.dg.iter_mut().zip(&vr.droop).enumerate() {
            d.m_p = values[droop.m_P];
            d.n_q = values[droop.n_Q];
            if !(d.m_p.is_finite() && d.m_p > 0.0) {
                return Err(ModelError::new(format!("plant: dg[{}].m_P = {} must be positive", i + 1, d.m_p)));
            }
            if !(d.n_q.is_finite() && d.n_q >= 0.0) {
                return Err(ModelError::new(format!("plant: dg[{}].n_Q = {} must be non-negative", i + 1, d.n_q)));
            }
        }
        let key: Vec<f64> = [f64::from(fidelity)]
            .into_iter()
            .chain(net.dg.iter().flat_map(|d| [d.m_p, d.n_q]))
            .chain(self.omega_n.iter().chain(&self.v_n).chain(&self.scale).copied())
            .collect();
        if self.state.is_none() || self.init_key.as_ref() != Some(&key) {
            let op = powerflow::solve_from(
                &net,
                powerflow::Mode::Droop { omega_n: &self.omega_n },
                &self.v_n,
                &self.scale,
                self.steady.as_deref(),
            )?;
            self.state = Some(if fidelity == 1 {
                Fidelity::Phasor(phasor::Phasor::from_operating_point(&net, &op)?)
            } else {
                Fidelity::Dq(dq::Dq::from_operating_point(&net, &op, &self.scale)?)
            });
            if (op.omega - net.omega_star).abs() > 1e-6 * net.omega_star {
                log.info(&format!(
                    "plant: the inputs' droop steady state is at {:.4} rad/s, not omega* = {} rad/s",
                    op.omega, net.omega_star
                ));
            }
            self.net = net;
            self.init_key = Some(key);
            self.held.iter_mut().for_each(|x| *x = 0.0);
        }
        let inp = Inputs { omega_n: &self.omega_n, v_n: &self.v_n, scale: &self.scale };
        if let Some(s) = self.state.as_mut() {
            s.outputs(&self.net, &inp, &mut self.out)?;
        }
        self.outputs_deferred = false;
        self.write_outputs(values);
        self.write_held(values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.read_inputs(values)?;
        let inp = Inputs { omega_n: &self.omega_n, v_n: &self.v_n, scale: &self.scale };
        let state = self.state.as_mut().ok_or_else(|| ModelError::new("plant: do_step before initialize"))?;
        state
            .step(&self.net, &inp, h, &self.solver)
            .map_err(|e| ModelError::new(format!("{e} (step from t = {t} s, h = {h} s)")))?;
        match state {
            // f at the new state is a fifth evaluation per Rosenbrock step
            // (8 % of it) for outputs no connection of the reference system
            // reads: left to `complete_outputs`.
            Fidelity::Dq(d) => {
                d.state_outputs(&self.net, &inp, &mut self.out);
                self.write_state_outputs(values);
                self.outputs_deferred = true;
            }
            Fidelity::Phasor(_) => {
                state.outputs(&self.net, &inp, &mut self.out)?;
                self.write_outputs(values);
            }
        }
        Ok(())
    }

    fn on_demand(&self) -> Vec<u32> {
        let bus = self.vr.bus.iter().map(|b| b.v.vr());
        let load = self.vr.load_out.iter().map(|l| l.P.vr());
        bus.chain(load).chain(self.vr.states.derivative_vrs()).collect()
    }

    fn complete_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        if !std::mem::take(&mut self.outputs_deferred) {
            return Ok(());
        }
        let inp = Inputs { omega_n: &self.omega_n, v_n: &self.v_n, scale: &self.scale };
        if let Some(Fidelity::Dq(d)) = self.state.as_mut() {
            d.evaluated_outputs(&self.net, &inp, &mut self.out)?;
            self.write_evaluated_outputs(values);
        }
        Ok(())
    }

    fn model_exchange(&mut self) -> Option<&mut dyn ModelExchange> {
        Some(self)
    }
}
