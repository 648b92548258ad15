//! Model Exchange for the plant: the fidelities' ODEs handed to the
//! importer's solver instead of the internal RK4.
//!
//! The state vector x is the phasor fidelity's states (3 per DG) followed by
//! the averaged-dq fidelity's (11 per DG and a complex current per branch),
//! each a local `phasor.*` / `dq.*` variable with its `der(...)`. The
//! number of states of an FMU is fixed by its model description, while
//! `fidelity` is a parameter chosen at initialization, so both sets are
//! declared: the states of the fidelity not chosen keep their values (0
//! after initialization) with derivative 0. The plant has no discrete
//! behaviour (no event indicators, no time events); `solver.h_max_*` only
//! concern co-simulation.
//!
//! Nominals: each state's magnitude at the secondary-controlled operating
//! point of the configuration (angles 1 rad; never below 1).

use crate::powerflow::OperatingPoint;
use crate::{dq, phasor, Fidelity, Network, Plant};
use mgfmu_model::{Declare, EventUpdate, Log, ModelError, ModelExchange, Values, Vr};
use serde::{Deserialize, Serialize};

/// What a state derivative reads: an input, or a state of the same
/// fidelity (its index in that fidelity's x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Known {
    OmegaN(usize),
    VN(usize),
    Scale(usize),
    State(usize),
}

/// One state of a fidelity, as that fidelity lays out its x.
#[derive(Debug, Clone)]
pub(crate) struct StateInfo {
    name: String,
    unit: &'static str,
    derivative_unit: &'static str,
    description: String,
    reads: Reads,
}

/// What a derivative reads, as its `dependencies` will say.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Reads {
    Listed(Vec<Known>),
    /// More than [`MAX_DEPENDENCIES`] knowns: written without a list (all
    /// inputs and states). Not kept as a list: the network rows are dense,
    /// and a copy per row is quadratic (about 70 million knowns for the
    /// averaged dq's 6,816 branch currents at 1024 DGs).
    Dense,
}

impl From<Vec<Known>> for Reads {
    fn from(reads: Vec<Known>) -> Reads {
        if reads.len() <= MAX_DEPENDENCIES {
            Reads::Listed(reads)
        } else {
            Reads::Dense
        }
    }
}

impl Reads {
    /// `base` and then `extra`, without copying `base` where the whole
    /// would be too long to list.
    pub(crate) fn extended(base: &[Known], extra: Known) -> Reads {
        if base.len() < MAX_DEPENDENCIES {
            let mut reads = base.to_vec();
            reads.push(extra);
            Reads::Listed(reads)
        } else {
            Reads::Dense
        }
    }
}

impl From<&[Known]> for Reads {
    fn from(reads: &[Known]) -> Reads {
        if reads.len() <= MAX_DEPENDENCIES {
            Reads::Listed(reads.to_vec())
        } else {
            Reads::Dense
        }
    }
}

impl StateInfo {
    pub(crate) fn new(
        name: String,
        unit: &'static str,
        derivative_unit: &'static str,
        description: String,
        reads: impl Into<Reads>,
    ) -> StateInfo {
        StateInfo { name, unit, derivative_unit, description, reads: reads.into() }
    }
}

/// A derivative reading more knowns than this is written without a
/// `dependencies` list (which says "all inputs and states"): the network
/// rows are dense, and listed for a 1000-DG system they would be most of
/// the model description.
pub(crate) const MAX_DEPENDENCIES: usize = 256;

/// The value references of x and of dx/dt, phasor first.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct StateVars {
    x: Vec<Vr<f64>>,
    dx: Vec<Vr<f64>>,
    /// Where the averaged-dq states begin.
    split: usize,
}

/// The inputs' value references, for the dependency lists.
pub(crate) struct InputVrs {
    pub(crate) omega_n: Vec<Vr<f64>>,
    pub(crate) v_n: Vec<Vr<f64>>,
    pub(crate) scale: Vec<Vr<f64>>,
}

fn nominal(unit: &str, x0: f64) -> f64 {
    if unit == "rad" {
        1.0
    } else {
        x0.abs().max(1.0)
    }
}

/// Declare both fidelities' states, then their derivatives, at the end of
/// the table.
pub(crate) fn declare(
    d: &mut Declare<'_>,
    net: &Network,
    steady: &OperatingPoint,
    inputs: &InputVrs,
) -> Result<StateVars, ModelError> {
    let x0_phasor: Vec<f64> = steady.delta.iter().chain(&steady.p).chain(&steady.q).copied().collect();
    let rated = vec![1.0; net.load.len()];
    let x0_dq = dq::Dq::from_operating_point(net, steady, &rated)?.x;
    let fidelities = [
        ("phasor", "phasor", phasor::state_layout(net), x0_phasor),
        ("dq", "averaged-dq", dq::state_layout(net), x0_dq),
    ];
    let mut x = Vec::new();
    let mut split = 0;
    let mut first = Vec::new();
    for (prefix, label, layout, x0) in &fidelities {
        first.push(x.len());
        if *prefix == "dq" {
            split = x.len();
        }
        for (s, x0) in layout.iter().zip(x0) {
            let description = format!(
                "{label} fidelity continuous state (Model Exchange): {}; constant unless fidelity selects it",
                s.description
            );
            let name = format!("{prefix}.{}", s.name);
            x.push(d.real(&name, description).local().unit(s.unit).nominal(nominal(s.unit, *x0)).add()?);
        }
    }
    let mut dx = Vec::with_capacity(x.len());
    for ((_, _, layout, _), &base) in fidelities.iter().zip(&first) {
        for (k, s) in layout.iter().enumerate() {
            let spec = d.derivative(x[base + k], format!("time derivative of the state ({})", s.derivative_unit));
            let spec = spec.unit(s.derivative_unit);
            let spec = match &s.reads {
                Reads::Listed(reads) => spec.depends_on(
                    reads
                        .iter()
                        .map(|r| match *r {
                            Known::OmegaN(i) => inputs.omega_n[i].vr(),
                            Known::VN(i) => inputs.v_n[i].vr(),
                            Known::Scale(l) => inputs.scale[l].vr(),
                            Known::State(j) => x[base + j].vr(),
                        })
                        .collect(),
                ),
                Reads::Dense => spec,
            };
            dx.push(spec.add()?);
        }
    }
    Ok(StateVars { x, dx, split })
}

impl StateVars {
    pub(crate) fn len(&self) -> usize {
        self.x.len()
    }

    /// The derivatives' value references, both fidelities'.
    pub(crate) fn derivative_vrs(&self) -> impl Iterator<Item = u32> + '_ {
        self.dx.iter().map(|d| d.vr())
    }

    /// The part of x that `fidelity` integrates.
    fn range(&self, fidelity: &Fidelity) -> std::ops::Range<usize> {
        match fidelity {
            Fidelity::Phasor(_) => 0..self.split,
            Fidelity::Dq(_) => self.split..self.x.len(),
        }
    }
}

impl Fidelity {
    fn x(&self) -> &[f64] {
        match self {
            Fidelity::Phasor(m) => m.x(),
            Fidelity::Dq(m) => &m.x,
        }
    }

    fn x_mut(&mut self) -> &mut [f64] {
        match self {
            Fidelity::Phasor(m) => m.x_mut(),
            Fidelity::Dq(m) => &mut m.x,
        }
    }

    fn dx(&self) -> &[f64] {
        match self {
            Fidelity::Phasor(m) => m.dx(),
            Fidelity::Dq(m) => &m.dx,
        }
    }
}

impl Plant {
    /// The chosen fidelity's x into its variables.
    pub(crate) fn write_x(&self, values: &mut Values) {
        let Some(f) = &self.state else { return };
        let s = &self.vr.states;
        for (&vr, &v) in s.x[s.range(f)].iter().zip(f.x()) {
            values[vr] = v;
        }
    }

    /// The chosen fidelity's dx/dt into its variables (after `outputs`,
    /// which computes dx).
    pub(crate) fn write_dx(&self, values: &mut Values) {
        let Some(f) = &self.state else { return };
        let s = &self.vr.states;
        for (&dvr, &dv) in s.dx[s.range(f)].iter().zip(f.dx()) {
            values[dvr] = dv;
        }
    }

    /// The states of the fidelity not chosen: held, derivative 0.
    pub(crate) fn write_held(&self, values: &mut Values) {
        let s = &self.vr.states;
        let active = self.state.as_ref().map_or(0..0, |f| s.range(f));
        for k in (0..s.len()).filter(|k| !active.contains(k)) {
            values[s.x[k]] = self.held[k];
            values[s.dx[k]] = 0.0;
        }
    }
}

impl ModelExchange for Plant {
    fn states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.held);
        if let Some(f) = &self.state {
            x[self.vr.states.range(f)].copy_from_slice(f.x());
        }
    }

    fn set_states(&mut self, x: &[f64]) {
        self.held.copy_from_slice(x);
        if let Some(f) = self.state.as_mut() {
            let r = self.vr.states.range(f);
            f.x_mut().copy_from_slice(&x[r]);
        }
    }

    fn evaluate(&mut self, values: &mut Values, t: f64, dx: &mut [f64], _z: &mut [f64]) -> Result<(), ModelError> {
        self.read_inputs(values)?;
        let inp = crate::Inputs { omega_n: &self.omega_n, v_n: &self.v_n, scale: &self.scale };
        let state = self.state.as_mut().ok_or_else(|| ModelError::new("plant: evaluated before initialize"))?;
        state.outputs(&self.net, &inp, &mut self.out).map_err(|e| ModelError::new(format!("{e} (at t = {t} s)")))?;
        self.outputs_deferred = false;
        dx.fill(0.0);
        dx[self.vr.states.range(state)].copy_from_slice(state.dx());
        self.write_outputs(values);
        self.write_held(values);
        Ok(())
    }

    fn update_discrete(&mut self, _: &mut Values, _: f64, _: &mut dyn Log) -> Result<EventUpdate, ModelError> {
        Ok(EventUpdate::default())
    }
}
