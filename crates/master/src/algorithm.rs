//! The co-simulation algorithm (libcosim's `algorithm`): how one macro step
//! moves data between the slaves and steps them. The [`Coupling`] is the
//! exchange plan (which outputs feed which inputs, grouped by type, one
//! fmi2Get/Set call per type and component); an [`Algorithm`] decides the
//! order.
//!
//! * [`GaussSeidel`] (default): the components step one after another in
//!   connection order (see `CheckedSystem::connection_order`); each one's
//!   inputs are set just before its step from the latest outputs, so a
//!   component downstream in the order already sees its upstream
//!   neighbours' outputs at t + h. For the reference system that is
//!   plant -> attack -> controller, the paper's signal path.
//! * [`Jacobi`]: every component's inputs are set from the outputs at t,
//!   then all step, then outputs are exchanged (libcosim's fixed-step
//!   algorithm, and FMPy's `simulate_ssp`).
//! * `federation::Federated`: Jacobi over the components of one federate,
//!   the others' outputs arriving over a bus (HELICS).
//!
//! The coupling can also have a boundary: inputs whose values come from
//! outside the execution (set with the other connected inputs) and
//! outputs that are read for outside with the others (see
//! [`Coupling::attach_boundary`]).

use crate::clock;
use crate::execution::RunError;
use crate::slave::Slave;
use crate::system::CheckedSystem;
use mgfmu_fmi2::md::ScalarVariable;
use mgfmu_fmi2::BaseType;
use mgfmu_import::CallError;
use std::time::Duration;

/// The algorithms by name (the CLI's `--algorithm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AlgorithmKind {
    #[default]
    GaussSeidel,
    Jacobi,
}

impl AlgorithmKind {
    pub fn name(self) -> &'static str {
        match self {
            AlgorithmKind::GaussSeidel => "gauss-seidel",
            AlgorithmKind::Jacobi => "jacobi",
        }
    }

    pub fn from_name(s: &str) -> Option<AlgorithmKind> {
        match s {
            "gauss-seidel" | "gs" => Some(AlgorithmKind::GaussSeidel),
            "jacobi" => Some(AlgorithmKind::Jacobi),
            _ => None,
        }
    }

    pub(crate) fn build(self) -> Box<dyn Algorithm> {
        match self {
            AlgorithmKind::GaussSeidel => Box::new(GaussSeidel),
            AlgorithmKind::Jacobi => Box::new(Jacobi),
        }
    }
}

/// How a macro step moves data and steps the slaves.
pub(crate) trait Algorithm: Send {
    /// Once, after the slaves are made: anything the coupling must know.
    fn prepare(&mut self, _coupling: &mut Coupling) {}

    /// In initialization mode: move the outputs to the inputs. By default
    /// once, in the coupling's order, each component's sources read just
    /// before its inputs are set.
    fn exchange_initial(&mut self, coupling: &mut Coupling) -> Result<(), RunError> {
        exchange_in_order(coupling).map_err(RunError::from)
    }

    /// After initialization, with the outputs read: ready for the first step.
    fn start(&mut self, _coupling: &mut Coupling) -> Result<(), RunError> {
        Ok(())
    }

    /// One macro step from `t` to `t + h`.
    fn step(&mut self, coupling: &mut Coupling, t: f64, h: f64) -> Result<(), RunError>;

    /// The run is over: complete (`failure` None) or not. A complete run's
    /// problem here is only reported: every row is already written.
    fn finish(&mut self, _failure: Option<&str>) -> Result<(), String> {
        Ok(())
    }
}

/// The initialization exchange of a whole system: in the coupling's order,
/// each component's sources are read (in initialization mode), then its
/// inputs set.
pub(crate) fn exchange_in_order(c: &mut Coupling) -> Result<(), CallError> {
    for i in 0..c.order.len() {
        let k = c.order[i];
        for f in c.sources_of(k) {
            c.get_outputs(f)?;
        }
        c.set_inputs(k)?;
    }
    Ok(())
}

struct GaussSeidel;

impl Algorithm for GaussSeidel {
    fn step(&mut self, c: &mut Coupling, t: f64, h: f64) -> Result<(), RunError> {
        for i in 0..c.order.len() {
            let k = c.order[i];
            c.set_inputs(k)?;
            c.do_step(k, t, h)?;
            c.get_outputs(k)?;
        }
        Ok(())
    }
}

pub(crate) struct Jacobi;

impl Jacobi {
    pub(crate) fn step_all(c: &mut Coupling, t: f64, h: f64) -> Result<(), CallError> {
        for i in 0..c.order.len() {
            c.set_inputs(c.order[i])?;
        }
        for i in 0..c.order.len() {
            c.do_step(c.order[i], t, h)?;
        }
        for i in 0..c.order.len() {
            c.get_outputs(c.order[i])?;
        }
        Ok(())
    }
}

impl Algorithm for Jacobi {
    fn step(&mut self, c: &mut Coupling, t: f64, h: f64) -> Result<(), RunError> {
        Ok(Jacobi::step_all(c, t, h)?)
    }
}

/// Values of one type moved in one fmi2Get/Set call.
#[derive(Debug, Clone, Default)]
pub(crate) struct Group {
    pub(crate) vrs: Vec<u32>,
    pub(crate) vals: Vec<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Real = 0,
    Int = 1,
    Bool = 2,
}

pub(crate) const KINDS: [Kind; 3] = [Kind::Real, Kind::Int, Kind::Bool];

pub(crate) fn kind_of(t: Option<BaseType>) -> Kind {
    match t {
        Some(BaseType::Integer | BaseType::Enumeration) => Kind::Int,
        Some(BaseType::Boolean) => Kind::Bool,
        // Strings are rejected by the system check and the observer.
        _ => Kind::Real,
    }
}

pub(crate) fn read(slave: &mut dyn Slave, kind: Kind, g: &mut Group, ibuf: &mut Vec<i32>) -> Result<(), CallError> {
    match kind {
        Kind::Real => slave.get_real(&g.vrs, &mut g.vals),
        Kind::Int | Kind::Bool => {
            ibuf.clear();
            ibuf.resize(g.vrs.len(), 0);
            if kind == Kind::Int {
                slave.get_integer(&g.vrs, ibuf)?;
            } else {
                slave.get_boolean(&g.vrs, ibuf)?;
            }
            for (v, &i) in g.vals.iter_mut().zip(ibuf.iter()) {
                *v = if kind == Kind::Bool { f64::from(u8::from(i != 0)) } else { f64::from(i) };
            }
            Ok(())
        }
    }
}

fn write(slave: &mut dyn Slave, kind: Kind, g: &Group, ibuf: &mut Vec<i32>) -> Result<(), CallError> {
    match kind {
        Kind::Real => slave.set_real(&g.vrs, &g.vals),
        Kind::Int | Kind::Bool => {
            ibuf.clear();
            ibuf.extend(g.vals.iter().map(|&v| if kind == Kind::Bool { i32::from(v != 0.0) } else { v as i32 }));
            if kind == Kind::Int {
                slave.set_integer(&g.vrs, ibuf)
            } else {
                slave.set_boolean(&g.vrs, ibuf)
            }
        }
    }
}

/// The exchange plan of one component.
#[derive(Default)]
struct Ports {
    /// Its outputs that feed a connection, by kind.
    sources: [Group; 3],
    /// Its connected inputs, by kind, with where each value comes from:
    /// (component, index into that component's sources of the same kind).
    inputs: [Group; 3],
    input_from: [Vec<(usize, usize)>; 3],
    /// Its inputs fed from outside the execution, by kind, with the index
    /// of each one's value in `Coupling::external_in`.
    external: [Group; 3],
    external_from: [Vec<usize>; 3],
}

impl Ports {
    /// The index of output `vr` among the sources of kind `k`, added if new.
    fn source(&mut self, k: usize, vr: u32) -> usize {
        let src = &mut self.sources[k];
        match src.vrs.iter().position(|&v| v == vr) {
            Some(i) => i,
            None => {
                src.vrs.push(vr);
                src.vals.push(0.0);
                src.vrs.len() - 1
            }
        }
    }
}

/// The slaves of an execution and how data moves between them.
pub(crate) struct Coupling {
    pub(crate) slaves: Vec<Box<dyn Slave>>,
    ports: Vec<Ports>,
    order: Vec<usize>,
    ibuf: Vec<i32>,
    /// Ticks spent inside fmi2DoStep, per component (see `in_do_step`).
    do_step_ticks: Vec<u64>,
    /// What the ticks are converted by: the span since the coupling was made.
    clock: clock::Span,
    /// The values of the inputs fed from outside (the boundary), set by
    /// whoever brings them before `set_inputs`.
    pub(crate) external_in: Vec<f64>,
    /// Where each output read for outside is: (component, kind, index
    /// into that component's sources).
    external_out: Vec<(usize, usize, usize)>,
    /// Time spent waiting for the outside (a federation's grants).
    pub(crate) in_exchange: Duration,
}

impl Coupling {
    pub(crate) fn new(system: &CheckedSystem, slaves: Vec<Box<dyn Slave>>) -> Coupling {
        let n_slaves = slaves.len();
        let mut ports: Vec<Ports> = (0..system.components.len()).map(|_| Ports::default()).collect();
        for c in &system.connections {
            let (from, to) = (system.start_of(c), system.end_of(c));
            let k = kind_of(from.base_type()) as usize;
            let idx = ports[c.from_component].source(k, from.value_reference);
            let dst = &mut ports[c.to_component];
            dst.inputs[k].vrs.push(to.value_reference);
            dst.inputs[k].vals.push(0.0);
            dst.input_from[k].push((c.from_component, idx));
        }
        Coupling {
            slaves,
            ports,
            order: system.connection_order(),
            ibuf: Vec::new(),
            do_step_ticks: vec![0; n_slaves],
            clock: clock::Span::start(),
            external_in: Vec::new(),
            external_out: Vec::new(),
            in_exchange: Duration::ZERO,
        }
    }

    /// Give the coupling a boundary: `inputs` (component, input) take
    /// their values from `external_in` (in this order), `outputs`
    /// (component, output) are read with the other sources and handed out
    /// by [`Coupling::external_outputs`] (in this order).
    pub(crate) fn attach_boundary(&mut self, inputs: &[(usize, ScalarVariable)], outputs: &[(usize, ScalarVariable)]) {
        for (i, (c, var)) in inputs.iter().enumerate() {
            let k = kind_of(var.base_type()) as usize;
            let p = &mut self.ports[*c];
            p.external[k].vrs.push(var.value_reference);
            p.external[k].vals.push(0.0);
            p.external_from[k].push(i);
        }
        self.external_in = vec![0.0; inputs.len()];
        self.external_out = outputs
            .iter()
            .map(|(c, var)| {
                let k = kind_of(var.base_type()) as usize;
                (*c, k, self.ports[*c].source(k, var.value_reference))
            })
            .collect();
    }

    /// The boundary's outputs as last read, into `out` (one per output).
    pub(crate) fn external_outputs(&self, out: &mut [f64]) {
        for (o, &(c, k, idx)) in out.iter_mut().zip(&self.external_out) {
            *o = self.ports[c].sources[k].vals[idx];
        }
    }

    pub(crate) fn slave(&mut self, c: usize) -> &mut dyn Slave {
        self.slaves[c].as_mut()
    }

    /// Set component `c`'s connected inputs from the latest outputs read,
    /// and its boundary inputs from `external_in`.
    pub(crate) fn set_inputs(&mut self, c: usize) -> Result<(), CallError> {
        for k in KINDS {
            let ki = k as usize;
            if self.ports[c].inputs[ki].vrs.is_empty() {
                continue;
            }
            for i in 0..self.ports[c].input_from[ki].len() {
                let (from, idx) = self.ports[c].input_from[ki][i];
                self.ports[c].inputs[ki].vals[i] = self.ports[from].sources[ki].vals[idx];
            }
            write(self.slaves[c].as_mut(), k, &self.ports[c].inputs[ki], &mut self.ibuf)?;
        }
        for k in KINDS {
            let ki = k as usize;
            if self.ports[c].external[ki].vrs.is_empty() {
                continue;
            }
            for i in 0..self.ports[c].external_from[ki].len() {
                self.ports[c].external[ki].vals[i] = self.external_in[self.ports[c].external_from[ki][i]];
            }
            write(self.slaves[c].as_mut(), k, &self.ports[c].external[ki], &mut self.ibuf)?;
        }
        Ok(())
    }

    /// Time spent inside fmi2DoStep so far, all components together.
    pub(crate) fn in_do_step(&self) -> Duration {
        self.clock.duration(self.do_step_ticks.iter().sum())
    }

    /// Time spent inside component `c`'s fmi2DoStep so far.
    pub(crate) fn in_do_step_of(&self, c: usize) -> Duration {
        self.do_step_ticks.get(c).map_or(Duration::ZERO, |&t| self.clock.duration(t))
    }

    /// Read component `c`'s outputs that feed connections.
    pub(crate) fn get_outputs(&mut self, c: usize) -> Result<(), CallError> {
        for k in KINDS {
            let ki = k as usize;
            if !self.ports[c].sources[ki].vrs.is_empty() {
                read(self.slaves[c].as_mut(), k, &mut self.ports[c].sources[ki], &mut self.ibuf)?;
            }
        }
        Ok(())
    }

    fn do_step(&mut self, c: usize, t: f64, h: f64) -> Result<(), CallError> {
        let t0 = clock::ticks();
        let r = self.slaves[c].do_step(t, h);
        self.do_step_ticks[c] += clock::ticks().saturating_sub(t0);
        r
    }

    /// The components whose outputs feed `c`'s inputs, each once (a
    /// component feeding thousands of inputs is read once, not per input).
    pub(crate) fn sources_of(&self, c: usize) -> Vec<usize> {
        let mut from: Vec<usize> = Vec::new();
        for &(f, _) in self.ports[c].input_from.iter().flatten() {
            if !from.contains(&f) {
                from.push(f);
            }
        }
        from
    }

    /// Every connected value as if the outputs were all 0.0 (FMPy's start).
    pub(crate) fn zero_outputs(&mut self) {
        for p in &mut self.ports {
            for g in &mut p.sources {
                g.vals.iter_mut().for_each(|v| *v = 0.0);
            }
        }
    }
}
