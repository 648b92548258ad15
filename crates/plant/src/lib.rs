//! The droop-controlled islanded microgrid (the physical layer).
//!
//! * [`network`]: validation of `system.electrical`, admittance assembly and
//!   the sparse network solves ([`sparse`]: LDL^T in minimum-degree order).
//! * [`powerflow`]: the droop power flow a run starts from, and
//!   [`steady_state_setpoints`], the secondary-controlled equilibrium.
//! * [`phasor`] (fidelity 1) and [`dq`] (fidelity 2, Pogaku et al. 2007).
//! * [`generate`]: synthetic systems of any size for tests and benchmarks.
//!
//! Powers: internally every P and Q is v_d*i_d + v_q*i_q (and v_q*i_d -
//! v_d*i_q) of peak-phase dq quantities (S = V I^*, peak phasors), which is
//! what the droop laws act on: m_P and n_Q are per W and var of that
//! quantity (the paper's). The `power_convention` parameter only scales
//! what the power outputs report, so changing it never changes the
//! dynamics; `dg[i].mP_P` is the droop term m_P*P in rad/s in either case.

pub mod dq;
pub mod generate;
pub mod integrate;
pub mod network;
pub mod phasor;
pub mod powerflow;
pub mod sparse;
#[cfg(test)]
mod tests;

pub use generate::generated_system;

use crate::fmu::{
    BuiltModel, DefaultExperiment, Log, ModelError, ModelInfo, SimModel, Values, VarSpec, VariableTable, Vr,
};
use crate::system::{PowerConvention, System};
use network::Network;
use serde::{Deserialize, Serialize};

/// The inputs both fidelities read during a step (held constant over it).
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    pub omega_n: &'a [f64],
    pub v_n: &'a [f64],
    pub scale: &'a [f64],
}

/// What the fidelities report, all powers peak-dq (W, var).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Outputs {
    pub omega: Vec<f64>,
    /// Measured (low-pass filtered) P and Q, what the droop uses.
    pub p: Vec<f64>,
    pub q: Vec<f64>,
    /// Unfiltered P at the DG's capacitor.
    pub p_inst: Vec<f64>,
    /// Capacitor voltage magnitude (V peak phase).
    pub v_dg: Vec<f64>,
    pub delta: Vec<f64>,
    pub v_bus: Vec<f64>,
    pub p_load: Vec<f64>,
    /// Resistive losses in the coupling inductors, feeders and lines.
    pub p_loss: f64,
}

impl Outputs {
    fn clear(&mut self) {
        for v in [&mut self.omega, &mut self.p, &mut self.q, &mut self.p_inst, &mut self.v_dg, &mut self.delta] {
            v.clear();
        }
        self.v_bus.clear();
        self.p_load.clear();
        self.p_loss = 0.0;
    }
}

/// The state of the chosen fidelity.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Fidelity {
    Phasor(phasor::Phasor),
    Dq(dq::Dq),
}

impl Fidelity {
    pub fn step(&mut self, net: &Network, inp: &Inputs<'_>, h: f64, h_max: (f64, f64)) -> Result<(), ModelError> {
        match self {
            Fidelity::Phasor(m) => m.step(net, inp, h, h_max.0),
            Fidelity::Dq(m) => m.step(net, inp, h, h_max.1),
        }
    }
    pub fn outputs(&mut self, net: &Network, inp: &Inputs<'_>, out: &mut Outputs) -> Result<(), ModelError> {
        match self {
            Fidelity::Phasor(m) => m.outputs(net, inp, out),
            Fidelity::Dq(m) => m.outputs(net, inp, out),
        }
    }
}

/// The omega_n_i that hold the secondary-controlled equilibrium of
/// `system` at its rated loads and v_n = v_ref: every omega_i = omega* and
/// m_P_i P_i equal for all i (so all omega_n_i are equal, omega* + m_P P).
pub fn steady_state_setpoints(system: &System) -> Result<Vec<f64>, ModelError> {
    Ok(steady_state(system)?.omega_n.clone())
}

/// The secondary-controlled operating point of `system`, remembered for the
/// last system asked (keyed by its serialized form): exporting builds the
/// plant and the controller, and the SSP all three models again, and each
/// asks for it; at 1000 DGs one solve is seconds (dense Newton).
fn steady_state(system: &System) -> Result<std::sync::Arc<powerflow::OperatingPoint>, ModelError> {
    use std::hash::{Hash, Hasher};
    use std::sync::{Arc, Mutex};
    static LAST: Mutex<Option<(u64, String, Arc<powerflow::OperatingPoint>)>> = Mutex::new(None);
    let text = serde_json::to_string(system).map_err(|e| ModelError::new(format!("plant: cannot serialize the system: {e}")))?;
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    text.hash(&mut hasher);
    let key = hasher.finish();
    if let Ok(last) = LAST.lock() {
        if let Some((k, t, op)) = last.as_ref() {
            if *k == key && *t == text {
                return Ok(Arc::clone(op));
            }
        }
    }
    let net = Network::from_system(system)?;
    let v_n = vec![net.v_ref; net.n_dg()];
    let scale = vec![1.0; net.load.len()];
    let op = Arc::new(powerflow::solve(&net, powerflow::Mode::Secondary { omega: net.omega_star }, &v_n, &scale)?);
    if let Ok(mut last) = LAST.lock() {
        *last = Some((key, text, Arc::clone(&op)));
    }
    Ok(op)
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Refs {
    fidelity: Vr,
    convention: Vr,
    h_max_phasor: Vr,
    h_max_dq: Vr,
    m_p: Vec<Vr>,
    n_q: Vec<Vr>,
    omega_n: Vec<Vr>,
    v_n: Vec<Vr>,
    scale: Vec<Vr>,
    omega: Vec<Vr>,
    p: Vec<Vr>,
    q: Vec<Vr>,
    mp_p: Vec<Vr>,
    v: Vec<Vr>,
    delta: Vec<Vr>,
    bus_v: Vec<Vr>,
    load_p: Vec<Vr>,
    p_loss: Vr,
}

/// The plant model: the network from the system file, the parameter and
/// input handles, and the state of the fidelity chosen at initialization.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plant {
    base: Network,
    net: Network,
    vr: Refs,
    state: Option<Fidelity>,
    h_max: (f64, f64),
    factor: f64,
    out: Outputs,
    /// Parameters and inputs the current state was initialized from, so a
    /// repeated `initialize` with unchanged values does not redo the power flow.
    init_key: Option<Vec<f64>>,
    omega_n: Vec<f64>,
    v_n: Vec<f64>,
    scale: Vec<f64>,
    /// The secondary-controlled point of the start values: the power flow
    /// of `initialize` starts from it (for the start set-points it is the
    /// answer). Recomputable, so not part of the FMU state.
    #[serde(skip)]
    steady: Option<std::sync::Arc<powerflow::OperatingPoint>>,
}

fn convention_code(c: PowerConvention) -> f64 {
    match c {
        PowerConvention::PeakDq => 1.0,
        PowerConvention::ThreePhase => 2.0,
    }
}

pub fn build(system: &System) -> Result<BuiltModel, ModelError> {
    let (plant, table) = Plant::new(system)?;
    let n = plant.base.n_dg();
    let info = ModelInfo {
        kind: "plant",
        model_name: format!("mgfmu plant: droop-controlled islanded microgrid `{}`", system.name),
        model_identifier: crate::models::Kind::Plant.model_identifier().to_string(),
        description: format!(
            "Islanded AC microgrid of {n} droop-controlled inverter DGs, {} buses, {} lines and {} \
             constant-impedance loads; fidelity 1 = phasor (quasi-static network), 2 = averaged dq \
             (Pogaku et al. 2007). Starts at the droop steady state of its inputs.",
            plant.base.n_bus,
            plant.base.line.len(),
            plant.base.load.len()
        ),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3, tolerance: None },
    };
    Ok(BuiltModel { model: Box::new(plant), table, info })
}

impl Plant {
    /// The model and its variable table for `system`.
    pub fn new(system: &System) -> Result<(Plant, VariableTable), ModelError> {
        let base = Network::from_system(system)?;
        let steady = steady_state(system)?;
        let omega_n0 = steady.omega_n.clone();
        let conv = base.convention;
        let cd = conv.describe();
        let mut t = VariableTable::new();
        let mut add = |spec: VarSpec| t.add(spec).map_err(|e| ModelError::new(format!("plant: {e}")));
        let fidelity = add(VarSpec::integer(
            "fidelity",
            "model fidelity: 1 = phasor (quasi-static network, droop and power-filter dynamics), \
             2 = averaged dq (Pogaku et al. 2007: power, voltage and current loops, LC filter, R-L network)",
        )
        .parameter(1.0)
        .min(1.0)
        .max(2.0))?;
        let convention = add(VarSpec::integer(
            "power_convention",
            "convention of the power outputs: 1 = peak-dq v_d*i_d+v_q*i_q with peak-phase dq values \
             (2/3 of three-phase power, the paper's), 2 = true three-phase power; does not change the dynamics",
        )
        .parameter(convention_code(conv))
        .min(1.0)
        .max(2.0))?;
        let h_max_phasor = add(VarSpec::real("solver.h_max_phasor", "largest internal RK4 substep of the phasor fidelity (s)")
            .parameter(1e-3)
            .unit("s")
            .min(0.0))?;
        let h_max_dq = add(VarSpec::real("solver.h_max_dq", "largest internal RK4 substep of the averaged dq fidelity (s)")
            .parameter(5e-5)
            .unit("s")
            .min(0.0))?;
        let n = base.n_dg();
        let mut vr = Refs {
            fidelity,
            convention,
            h_max_phasor,
            h_max_dq,
            m_p: vec![],
            n_q: vec![],
            omega_n: vec![],
            v_n: vec![],
            scale: vec![],
            omega: vec![],
            p: vec![],
            q: vec![],
            mp_p: vec![],
            v: vec![],
            delta: vec![],
            bus_v: vec![],
            load_p: vec![],
            p_loss: Vr(0),
        };
        for (i, d) in system.electrical.dg.iter().enumerate() {
            let k = i + 1;
            vr.m_p.push(add(VarSpec::real(
                format!("dg[{k}].m_P"),
                format!("P-f droop coefficient of DG{k} ({}): rad/s per W of peak-dq active power", d.name),
            )
            .parameter(d.m_p)
            .unit("rad/s/W")
            .min(0.0))?);
            vr.n_q.push(add(VarSpec::real(
                format!("dg[{k}].n_Q"),
                format!("Q-V droop coefficient of DG{k} ({}): V (peak phase) per var of peak-dq reactive power", d.name),
            )
            .parameter(d.n_q)
            .unit("V/var")
            .min(0.0))?);
        }
        for k in 1..=n {
            vr.omega_n.push(add(VarSpec::real(
                format!("dg[{k}].omega_n"),
                format!(
                    "secondary set-point of DG{k}'s P-f droop, omega_{k} = omega_n - m_P*P (rad/s); \
                     the start holds the secondary-controlled equilibrium (all at omega*, m_P*P equal)"
                ),
            )
            .input(omega_n0[k - 1])
            .unit("rad/s"))?);
            vr.v_n.push(add(VarSpec::real(
                format!("dg[{k}].v_n"),
                format!("voltage set-point of DG{k}'s Q-V droop, v_od* = v_n - n_Q*Q (V, peak phase)"),
            )
            .input(base.v_ref)
            .unit("V"))?);
        }
        for (k, l) in system.electrical.load.iter().enumerate() {
            let k1 = k + 1;
            vr.scale.push(add(VarSpec::real(
                format!("load[{k1}].scale"),
                format!(
                    "multiplier of load L{k1} ({}): its admittance is scale times the rated one \
                     (P = {} W, Q = {} var three-phase at {} V line-to-line); 1 = rated, >= 0",
                    l.name, l.p, l.q, system.electrical.v_rated_ll
                ),
            )
            .input(1.0)
            .min(0.0))?);
        }
        for (i, d) in system.electrical.dg.iter().enumerate() {
            let k = i + 1;
            let nm = &d.name;
            vr.omega.push(add(VarSpec::real(format!("dg[{k}].omega"), format!("angular frequency of DG{k} ({nm}) (rad/s)"))
                .output()
                .unit("rad/s"))?);
            vr.p.push(add(VarSpec::real(
                format!("dg[{k}].P"),
                format!("measured (low-pass filtered) active power of DG{k} at its filter capacitor (W), {cd} when power_convention has its start value; see power_convention"),
            )
            .output()
            .unit("W"))?);
            vr.q.push(add(VarSpec::real(
                format!("dg[{k}].Q"),
                format!("measured (low-pass filtered) reactive power of DG{k}, positive when supplying lagging loads (var), {cd} when power_convention has its start value; see power_convention"),
            )
            .output()
            .unit("var"))?);
            vr.mp_p.push(add(VarSpec::real(
                format!("dg[{k}].mP_P"),
                format!("droop term m_P*P of DG{k} (rad/s), P in the peak-dq convention whatever power_convention says"),
            )
            .output()
            .unit("rad/s"))?);
            vr.v.push(add(VarSpec::real(format!("dg[{k}].v"), format!("output (filter capacitor) voltage magnitude of DG{k} (V, peak phase)"))
                .output()
                .unit("V"))?);
            vr.delta.push(add(VarSpec::real(
                format!("dg[{k}].delta"),
                format!("angle of DG{k}'s reference frame against DG1's (rad), diagnostic"),
            )
            .output()
            .unit("rad"))?);
        }
        for b in 1..=base.n_bus {
            vr.bus_v.push(add(VarSpec::real(format!("bus[{b}].v"), format!("voltage magnitude of bus B{b} (V, peak phase)"))
                .output()
                .unit("V"))?);
        }
        for (k, l) in system.electrical.load.iter().enumerate() {
            let k1 = k + 1;
            vr.load_p.push(add(VarSpec::real(
                format!("load[{k1}].P"),
                format!("active power drawn by load L{k1} ({}) (W), {cd} when power_convention has its start value; see power_convention", l.name),
            )
            .output()
            .unit("W"))?);
        }
        vr.p_loss = add(VarSpec::real(
            "network.P_loss",
            format!("resistive losses of all coupling inductors, feeders and lines (W), {cd} when power_convention has its start value; see power_convention"),
        )
        .output()
        .unit("W"))?;
        let plant = Plant {
            net: base.clone(),
            base,
            vr,
            state: None,
            h_max: (1e-3, 5e-5),
            factor: conv.factor(),
            out: Outputs::default(),
            init_key: None,
            omega_n: vec![],
            v_n: vec![],
            scale: vec![],
            steady: Some(steady),
        };
        Ok((plant, t))
    }

    pub fn network(&self) -> &Network {
        &self.net
    }

    pub fn outputs(&self) -> &Outputs {
        &self.out
    }

    pub fn state(&self) -> Option<&Fidelity> {
        self.state.as_ref()
    }

    /// Read and check the inputs into the model's buffers.
    fn read_inputs(&mut self, values: &Values) -> Result<(), ModelError> {
        let get = |vrs: &[Vr], out: &mut Vec<f64>| {
            out.clear();
            out.extend(vrs.iter().map(|&v| values.get(v)));
        };
        get(&self.vr.omega_n, &mut self.omega_n);
        get(&self.vr.v_n, &mut self.v_n);
        get(&self.vr.scale, &mut self.scale);
        for (i, w) in self.omega_n.iter().enumerate() {
            if !w.is_finite() {
                return Err(ModelError::new(format!("plant: input dg[{}].omega_n = {w} is not finite", i + 1)));
            }
        }
        for (i, v) in self.v_n.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(ModelError::new(format!("plant: input dg[{}].v_n = {v} must be a positive voltage", i + 1)));
            }
        }
        for (k, s) in self.scale.iter().enumerate() {
            if !(s.is_finite() && *s >= 0.0) {
                return Err(ModelError::new(format!("plant: input load[{}].scale = {s} must be finite and >= 0", k + 1)));
            }
        }
        Ok(())
    }

    fn write_outputs(&self, values: &mut Values) {
        let o = &self.out;
        let f = self.factor;
        for (i, d) in self.net.dg.iter().enumerate() {
            values.set(self.vr.omega[i], o.omega[i]);
            values.set(self.vr.p[i], f * o.p[i]);
            values.set(self.vr.q[i], f * o.q[i]);
            values.set(self.vr.mp_p[i], d.m_p * o.p[i]);
            values.set(self.vr.v[i], o.v_dg[i]);
            values.set(self.vr.delta[i], o.delta[i]);
        }
        for (b, &vr) in self.vr.bus_v.iter().enumerate() {
            values.set(vr, o.v_bus[b]);
        }
        for (k, &vr) in self.vr.load_p.iter().enumerate() {
            values.set(vr, f * o.p_load[k]);
        }
        values.set(self.vr.p_loss, f * o.p_loss);
    }
}

impl SimModel for Plant {
    fn initialize(&mut self, values: &mut Values, _t_start: f64, log: &mut dyn Log) -> Result<(), ModelError> {
        self.read_inputs(values)?;
        let vr = &self.vr;
        let fidelity = values.int(vr.fidelity);
        if fidelity != 1 && fidelity != 2 {
            return Err(ModelError::new(format!("plant: fidelity = {fidelity}; use 1 (phasor) or 2 (averaged dq)")));
        }
        self.factor = match values.int(vr.convention) {
            1 => PowerConvention::PeakDq.factor(),
            2 => PowerConvention::ThreePhase.factor(),
            c => return Err(ModelError::new(format!("plant: power_convention = {c}; use 1 (peak-dq) or 2 (three-phase)"))),
        };
        let mut h_max = [0.0; 2];
        for (slot, (vr, name)) in h_max.iter_mut().zip([(vr.h_max_phasor, "solver.h_max_phasor"), (vr.h_max_dq, "solver.h_max_dq")]) {
            let h = values.get(vr);
            if !(h.is_finite() && h > 0.0) {
                return Err(ModelError::new(format!("plant: {name} = {h} must be a positive time")));
            }
            *slot = h;
        }
        self.h_max = (h_max[0], h_max[1]);
        let mut net = self.base.clone();
        for (i, d) in net.dg.iter_mut().enumerate() {
            d.m_p = values.get(vr.m_p[i]);
            d.n_q = values.get(vr.n_q[i]);
            if !(d.m_p.is_finite() && d.m_p > 0.0) {
                return Err(ModelError::new(format!("plant: dg[{}].m_P = {} must be positive", i + 1, d.m_p)));
            }
            if !(d.n_q.is_finite() && d.n_q >= 0.0) {
                return Err(ModelError::new(format!("plant: dg[{}].n_Q = {} must be non-negative", i + 1, d.n_q)));
            }
        }
        let key: Vec<f64> = [fidelity as f64]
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
        }
        let inp = Inputs { omega_n: &self.omega_n, v_n: &self.v_n, scale: &self.scale };
        if let Some(s) = self.state.as_mut() {
            s.outputs(&self.net, &inp, &mut self.out)?;
        }
        self.write_outputs(values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.read_inputs(values)?;
        let inp = Inputs { omega_n: &self.omega_n, v_n: &self.v_n, scale: &self.scale };
        let state = self
            .state
            .as_mut()
            .ok_or_else(|| ModelError::new("plant: do_step before initialize"))?;
        state
            .step(&self.net, &inp, h, self.h_max)
            .map_err(|e| ModelError::new(format!("{e} (step from t = {t} s, h = {h} s)")))?;
        state.outputs(&self.net, &inp, &mut self.out)?;
        self.write_outputs(values);
        Ok(())
    }
}
