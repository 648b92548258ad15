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

use crate::slave::Slave;
use crate::system::CheckedSystem;
use mgfmu_fmi2::BaseType;
use mgfmu_import::CallError;
use std::time::{Duration, Instant};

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
    /// One macro step from `t` to `t + h`.
    fn step(&mut self, coupling: &mut Coupling, t: f64, h: f64) -> Result<(), CallError>;
}

struct GaussSeidel;

impl Algorithm for GaussSeidel {
    fn step(&mut self, c: &mut Coupling, t: f64, h: f64) -> Result<(), CallError> {
        for i in 0..c.order.len() {
            let k = c.order[i];
            c.set_inputs(k)?;
            c.do_step(k, t, h)?;
            c.get_outputs(k)?;
        }
        Ok(())
    }
}

struct Jacobi;

impl Algorithm for Jacobi {
    fn step(&mut self, c: &mut Coupling, t: f64, h: f64) -> Result<(), CallError> {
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
}

/// The slaves of an execution and how data moves between them.
pub(crate) struct Coupling {
    pub(crate) slaves: Vec<Box<dyn Slave>>,
    ports: Vec<Ports>,
    order: Vec<usize>,
    ibuf: Vec<i32>,
    /// Time spent inside fmi2DoStep, all components together.
    pub(crate) in_do_step: Duration,
}

impl Coupling {
    pub(crate) fn new(system: &CheckedSystem, slaves: Vec<Box<dyn Slave>>) -> Coupling {
        let mut ports: Vec<Ports> = (0..system.components.len()).map(|_| Ports::default()).collect();
        for c in &system.connections {
            let k = kind_of(c.from.base_type()) as usize;
            let src = &mut ports[c.from_component].sources[k];
            let vr = c.from.value_reference;
            let idx = match src.vrs.iter().position(|&v| v == vr) {
                Some(i) => i,
                None => {
                    src.vrs.push(vr);
                    src.vals.push(0.0);
                    src.vrs.len() - 1
                }
            };
            let dst = &mut ports[c.to_component];
            dst.inputs[k].vrs.push(c.to.value_reference);
            dst.inputs[k].vals.push(0.0);
            dst.input_from[k].push((c.from_component, idx));
        }
        Coupling { slaves, ports, order: system.connection_order(), ibuf: Vec::new(), in_do_step: Duration::ZERO }
    }

    /// The components in the algorithm's order.
    pub(crate) fn order(&self) -> &[usize] {
        &self.order
    }

    pub(crate) fn slave(&mut self, c: usize) -> &mut dyn Slave {
        self.slaves[c].as_mut()
    }

    /// Set component `c`'s connected inputs from the latest outputs read.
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
        Ok(())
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
        let t0 = Instant::now();
        let r = self.slaves[c].do_step(t, h);
        self.in_do_step += t0.elapsed();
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
