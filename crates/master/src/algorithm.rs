//! The co-simulation algorithm: fixed macro step, Gauss-Seidel or Jacobi.
//!
//! * **Gauss-Seidel** (default): the components step one after another in
//!   connection order (see [`CheckedSystem::connection_order`]); each one's
//!   inputs are set just before its step from the latest outputs, so a
//!   component downstream in the order already sees its upstream
//!   neighbours' outputs at t + h. For the reference system that is
//!   plant -> attack -> controller, the paper's signal path.
//! * **Jacobi**: every component's inputs are set from the outputs at t,
//!   then all step, then outputs are exchanged (libcosim's fixed-step
//!   algorithm, and FMPy's `simulate_ssp`).
//!
//! Initial inputs ([`InitialInputs`]): by default the outputs are
//! propagated to the inputs once in initialization mode (in connection
//! order) and the first step uses the outputs after initialization. FMPy's
//! `simulate_ssp` instead starts every connector at 0.0 and exchanges
//! nothing before its first step; [`InitialInputs::Zero`] reproduces that,
//! so the two masters can be compared exactly.
//!
//! Communication points are `start + k*h` (no accumulated round-off) and
//! every step is exactly `h`, except a last step shortened to end at `stop`. Scenario events fire at the first communication point at
//! or after their time (within h*1e-6), before that step's inputs are set.

use super::log::FmuMessage;
use super::loader::{FmuCallError, Slave, VarInfo, VarType};
use super::observer::{Column, ObserverError, Recorder};
use super::ssp::ParamValue;
use super::system::CheckedSystem;
use std::time::{Duration, Instant};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Algorithm {
    #[default]
    GaussSeidel,
    Jacobi,
}

impl Algorithm {
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::GaussSeidel => "gauss-seidel",
            Algorithm::Jacobi => "jacobi",
        }
    }
    pub fn from_name(s: &str) -> Option<Algorithm> {
        match s {
            "gauss-seidel" | "gs" => Some(Algorithm::GaussSeidel),
            "jacobi" => Some(Algorithm::Jacobi),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitialInputs {
    /// Exchange outputs -> inputs in initialization mode and before the first step.
    #[default]
    Outputs,
    /// Every connected input is 0.0 for the first step (FMPy's simulate_ssp).
    Zero,
}

#[derive(Debug, Clone)]
pub struct Settings {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub algorithm: Algorithm,
    pub initial_inputs: InitialInputs,
    /// Record every `output_every`-th communication point (and the last).
    pub output_every: usize,
    /// fmi2Instantiate's loggingOn.
    pub fmu_logging: bool,
}

/// A resolved scenario event.
#[derive(Debug, Clone)]
pub struct TimedSet {
    pub time: f64,
    pub component: usize,
    pub var: VarInfo,
    pub value: f64,
    pub label: String,
}

/// What the caller sees while a run goes.
pub trait Hooks {
    fn message(&mut self, _message: &FmuMessage) {}
    /// Called after every communication point.
    fn progress(&mut self, _t: f64) {}
}

pub struct NoHooks;
impl Hooks for NoHooks {}

#[derive(Debug, Clone, Default)]
pub struct RunStats {
    pub steps: usize,
    pub rows: usize,
    pub wall: Duration,
    /// Time spent inside fmi2DoStep, all components together.
    pub in_do_step: Duration,
    pub final_time: f64,
}

impl RunStats {
    /// Wall time per macro step that is not spent in fmi2DoStep: data
    /// exchange, events, observation, CSV writing.
    pub fn master_overhead_per_step(&self) -> Duration {
        if self.steps == 0 {
            return Duration::ZERO;
        }
        self.wall.saturating_sub(self.in_do_step) / self.steps as u32
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Fmu(#[from] FmuCallError),
    #[error(transparent)]
    Output(#[from] ObserverError),
    #[error("{0}")]
    Setup(String),
    /// SIGINT or SIGTERM (see [`super::guard`]); the step in progress was completed.
    #[error("{0}")]
    Interrupted(super::guard::Interruption),
}

/// A run that stopped early: the error, and how far it got.
#[derive(Debug, thiserror::Error)]
#[error("{error} (stopped at t = {stopped_at} s; {rows} completed rows are on disk)")]
pub struct Failure {
    pub error: RunError,
    pub stopped_at: f64,
    pub rows: usize,
}

/// Values of one type moved in one fmi2Get/Set call.
#[derive(Debug, Clone, Default)]
struct Group {
    vrs: Vec<u32>,
    vals: Vec<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Real = 0,
    Int = 1,
    Bool = 2,
}

fn kind_of(t: VarType) -> Kind {
    match t {
        VarType::Real => Kind::Real,
        VarType::Integer | VarType::Enumeration => Kind::Int,
        VarType::Boolean => Kind::Bool,
        // Rejected by the system check and the observer.
        VarType::String => Kind::Real,
    }
}

fn read(slave: &mut Slave, kind: Kind, g: &mut Group, ibuf: &mut Vec<i32>) -> Result<(), FmuCallError> {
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

fn write(slave: &mut Slave, kind: Kind, g: &Group, ibuf: &mut Vec<i32>) -> Result<(), FmuCallError> {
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
    /// (component, kind, index into that component's sources).
    inputs: [Group; 3],
    input_from: [Vec<(usize, usize)>; 3],
    /// Its recorded variables, by kind, with their column index.
    observed: [Group; 3],
    observed_col: [Vec<usize>; 3],
}

pub struct Simulation<'a> {
    system: &'a CheckedSystem,
    slaves: Vec<Slave>,
    ports: Vec<Ports>,
    order: Vec<usize>,
    settings: Settings,
    events: Vec<TimedSet>,
    next_event: usize,
    row: Vec<f64>,
    ibuf: Vec<i32>,
    stats: RunStats,
    time: f64,
}

impl<'a> Simulation<'a> {
    /// Instantiate every component and plan the data exchange. Events at
    /// or before the start time are applied as start values.
    pub fn new(system: &'a CheckedSystem, settings: Settings, mut events: Vec<TimedSet>, columns: &[Column]) -> Result<Self, RunError> {
        if !(settings.step.is_finite() && settings.step > 0.0) {
            return Err(RunError::Setup(format!("the step size {} must be positive", settings.step)));
        }
        if !(settings.start.is_finite() && settings.stop.is_finite() && settings.stop > settings.start) {
            return Err(RunError::Setup(format!("stop time {} must be after start time {}", settings.stop, settings.start)));
        }
        let n = system.components.len();
        let mut ports: Vec<Ports> = (0..n).map(|_| Ports::default()).collect();
        for c in &system.connections {
            let k = kind_of(c.from.var_type) as usize;
            let src = &mut ports[c.from_component].sources[k];
            let idx = match src.vrs.iter().position(|&vr| vr == c.from.vr) {
                Some(i) => i,
                None => {
                    src.vrs.push(c.from.vr);
                    src.vals.push(0.0);
                    src.vrs.len() - 1
                }
            };
            let dst = &mut ports[c.to_component];
            dst.inputs[k].vrs.push(c.to.vr);
            dst.inputs[k].vals.push(0.0);
            dst.input_from[k].push((c.from_component, idx));
        }
        for (col, c) in columns.iter().enumerate() {
            let k = kind_of(c.var.var_type) as usize;
            ports[c.component].observed[k].vrs.push(c.var.vr);
            ports[c.component].observed[k].vals.push(0.0);
            ports[c.component].observed_col[k].push(col);
        }
        events.sort_by(|a, b| a.time.total_cmp(&b.time));
        let mut slaves = Vec::with_capacity(n);
        for c in &system.components {
            let slave = c.fmu.instantiate(&c.name, settings.fmu_logging).map_err(|e| RunError::Setup(e.to_string()))?;
            slaves.push(slave);
        }
        let order = system.connection_order();
        let time = settings.start;
        Ok(Simulation {
            system,
            slaves,
            ports,
            order,
            settings,
            events,
            next_event: 0,
            row: vec![0.0; columns.len()],
            ibuf: Vec::new(),
            stats: RunStats::default(),
            time,
        })
    }

    pub fn slaves_mut(&mut self) -> &mut [Slave] {
        &mut self.slaves
    }

    fn drain_messages(&mut self, hooks: &mut dyn Hooks) {
        for s in &mut self.slaves {
            for m in s.take_messages() {
                hooks.message(&m);
            }
        }
    }

    fn set_inputs(&mut self, c: usize) -> Result<(), FmuCallError> {
        for k in [Kind::Real, Kind::Int, Kind::Bool] {
            let ki = k as usize;
            if self.ports[c].inputs[ki].vrs.is_empty() {
                continue;
            }
            for i in 0..self.ports[c].input_from[ki].len() {
                let (from, idx) = self.ports[c].input_from[ki][i];
                self.ports[c].inputs[ki].vals[i] = self.ports[from].sources[ki].vals[idx];
            }
            write(&mut self.slaves[c], k, &self.ports[c].inputs[ki], &mut self.ibuf)?;
        }
        Ok(())
    }

    fn get_sources(&mut self, c: usize) -> Result<(), FmuCallError> {
        for k in [Kind::Real, Kind::Int, Kind::Bool] {
            let ki = k as usize;
            if !self.ports[c].sources[ki].vrs.is_empty() {
                read(&mut self.slaves[c], k, &mut self.ports[c].sources[ki], &mut self.ibuf)?;
            }
        }
        Ok(())
    }

    fn observe(&mut self) -> Result<(), FmuCallError> {
        for c in 0..self.slaves.len() {
            for k in [Kind::Real, Kind::Int, Kind::Bool] {
                let ki = k as usize;
                if self.ports[c].observed[ki].vrs.is_empty() {
                    continue;
                }
                read(&mut self.slaves[c], k, &mut self.ports[c].observed[ki], &mut self.ibuf)?;
                for (j, &col) in self.ports[c].observed_col[ki].iter().enumerate() {
                    self.row[col] = self.ports[c].observed[ki].vals[j];
                }
            }
        }
        Ok(())
    }

    fn apply_events_due(&mut self, t: f64) -> Result<(), FmuCallError> {
        let tol = self.settings.step * 1e-6;
        while let Some(e) = self.events.get(self.next_event) {
            if e.time > t + tol {
                break;
            }
            let e = e.clone();
            self.slaves[e.component].set_value(&e.var, e.value)?;
            self.next_event += 1;
        }
        Ok(())
    }

    /// Setup, parameters, initialization; records the row at the start time.
    pub fn initialize(&mut self, recorder: &mut Recorder, hooks: &mut dyn Hooks) -> Result<(), RunError> {
        let r = self.initialize_inner(recorder);
        self.drain_messages(hooks);
        r
    }

    fn initialize_inner(&mut self, recorder: &mut Recorder) -> Result<(), RunError> {
        let (start, stop) = (self.settings.start, self.settings.stop);
        for s in &mut self.slaves {
            s.setup_experiment(start, Some(stop))?;
        }
        for (c, comp) in self.system.components.iter().enumerate() {
            for (var, value) in &comp.parameters {
                match value {
                    ParamValue::Real(x) => self.slaves[c].set_value(var, *x)?,
                    ParamValue::Integer(i) => self.slaves[c].set_value(var, *i as f64)?,
                    ParamValue::Boolean(b) => self.slaves[c].set_value(var, f64::from(u8::from(*b)))?,
                    ParamValue::String(_) => {
                        return Err(RunError::Setup(format!("component `{}`: String parameter `{}` is not supported", comp.name, var.name)))
                    }
                }
            }
        }
        self.apply_events_due(start)?;
        for s in &mut self.slaves {
            s.enter_initialization_mode()?;
        }
        if self.settings.initial_inputs == InitialInputs::Outputs {
            for i in 0..self.order.len() {
                let c = self.order[i];
                // The sources of c's inputs, read now (in initialization mode).
                let froms: Vec<usize> = self.ports[c].input_from.iter().flatten().map(|&(f, _)| f).collect();
                for f in froms {
                    self.get_sources(f)?;
                }
                self.set_inputs(c)?;
            }
        }
        for s in &mut self.slaves {
            s.exit_initialization_mode()?;
        }
        for c in 0..self.slaves.len() {
            self.get_sources(c)?;
        }
        if self.settings.initial_inputs == InitialInputs::Zero {
            for p in &mut self.ports {
                for g in &mut p.sources {
                    g.vals.iter_mut().for_each(|v| *v = 0.0);
                }
            }
        }
        self.observe()?;
        recorder.push(start, &self.row)?;
        self.stats.rows = 1;
        Ok(())
    }

    fn step_once(&mut self, t: f64, h: f64) -> Result<(), FmuCallError> {
        self.apply_events_due(t)?;
        match self.settings.algorithm {
            Algorithm::GaussSeidel => {
                for i in 0..self.order.len() {
                    let c = self.order[i];
                    self.set_inputs(c)?;
                    let t0 = Instant::now();
                    self.slaves[c].do_step(t, h)?;
                    self.stats.in_do_step += t0.elapsed();
                    self.get_sources(c)?;
                }
            }
            Algorithm::Jacobi => {
                for i in 0..self.order.len() {
                    self.set_inputs(self.order[i])?;
                }
                for i in 0..self.order.len() {
                    let c = self.order[i];
                    let t0 = Instant::now();
                    self.slaves[c].do_step(t, h)?;
                    self.stats.in_do_step += t0.elapsed();
                }
                for i in 0..self.order.len() {
                    self.get_sources(self.order[i])?;
                }
            }
        }
        Ok(())
    }

    /// Step from start to stop, recording rows as they complete.
    pub fn run(&mut self, recorder: &mut Recorder, hooks: &mut dyn Hooks) -> Result<RunStats, Failure> {
        let wall = Instant::now();
        let (start, stop, h) = (self.settings.start, self.settings.stop, self.settings.step);
        let n = ((stop - start) / h - 1e-9).ceil().max(1.0) as usize;
        let every = self.settings.output_every.max(1);
        for k in 0..n {
            let t = start + k as f64 * h;
            let t_next = if k + 1 == n { stop } else { start + (k + 1) as f64 * h };
            // Every step is exactly h (t_next - t can be an ulp off), except
            // a last step shortened to end at stop.
            let h_k = if (t_next - t - h).abs() <= 1e-9 * h { h } else { t_next - t };
            self.time = t;
            let result = self.step_once(t, h_k).map_err(RunError::from).and_then(|_| {
                if (k + 1) % every == 0 || k + 1 == n {
                    self.observe()?;
                    recorder.push(t_next, &self.row)?;
                    self.stats.rows += 1;
                }
                Ok(())
            });
            self.drain_messages(hooks);
            if let Err(error) = result {
                self.stats.wall = wall.elapsed();
                return Err(Failure { error, stopped_at: t, rows: self.stats.rows });
            }
            self.stats.steps = k + 1;
            self.time = t_next;
            hooks.progress(t_next);
            if let Some(why) = super::guard::interrupted() {
                // The last completed step goes on disk even between output rows.
                let recorded = (k + 1) % every == 0 || k + 1 == n;
                let flushed = if recorded {
                    Ok(())
                } else {
                    self.observe().map_err(RunError::from).and_then(|_| recorder.push(t_next, &self.row).map_err(RunError::from))
                };
                self.drain_messages(hooks);
                self.stats.wall = wall.elapsed();
                if let Err(error) = flushed {
                    return Err(Failure { error, stopped_at: t_next, rows: self.stats.rows });
                }
                if !recorded {
                    self.stats.rows += 1;
                }
                return Err(Failure { error: RunError::Interrupted(why), stopped_at: t_next, rows: self.stats.rows });
            }
        }
        for s in &mut self.slaves {
            if !s.has_failed() {
                // A failing fmi2Terminate after a complete run is reported,
                // not fatal: every row is already on disk.
                if let Err(e) = s.terminate() {
                    hooks.message(&FmuMessage { instance: e.instance.clone(), level: log::Level::Warn, message: e.to_string() });
                }
            }
        }
        self.drain_messages(hooks);
        self.stats.wall = wall.elapsed();
        self.stats.final_time = self.time;
        Ok(self.stats.clone())
    }

    pub fn time(&self) -> f64 {
        self.time
    }
}
