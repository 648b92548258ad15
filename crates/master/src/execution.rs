//! An execution (libcosim's `execution`): the slaves of a checked system,
//! an `Algorithm`, the scenario's timed changes (manipulators), and the
//! observers the rows go to; initialization and the macro-step loop.
//!
//! Initial inputs ([`InitialInputs`]): by default the outputs are
//! propagated to the inputs once in initialization mode (in connection
//! order) and the first step uses the outputs after initialization. FMPy's
//! `simulate_ssp` instead starts every connector at 0.0 and exchanges
//! nothing before its first step; [`InitialInputs::Zero`] reproduces that,
//! so the two masters can be compared exactly.
//!
//! Communication points are `start + k*h` (no accumulated round-off) and
//! every step is exactly `h`, except a last step shortened to end at
//! `stop`. Scenario events fire at the first communication point at or
//! after their time (within h*1e-6), before that step's inputs are set.

use crate::algorithm::{kind_of, read, Algorithm, AlgorithmKind, Coupling, Group, KINDS};
use crate::observer::{Column, Observer, ObserverError};
use crate::slave::Message;
use crate::system::CheckedSystem;
use mgfmu_fmi2::md::ScalarVariable;
use mgfmu_fmi2::Status;
use mgfmu_import::ssp::ParamValue;
use mgfmu_import::{CallError, CallRecorder, Snapshot};
use std::sync::Arc;
use std::time::{Duration, Instant};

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
    pub algorithm: AlgorithmKind,
    pub(crate) initial_inputs: InitialInputs,
    /// Record every `output_every`-th communication point (and the last).
    pub(crate) output_every: usize,
    /// fmi2Instantiate's loggingOn.
    pub(crate) fmu_logging: bool,
}

/// A resolved scenario event.
#[derive(Debug, Clone)]
pub(crate) struct TimedSet {
    pub(crate) time: f64,
    pub(crate) component: usize,
    pub(crate) var: ScalarVariable,
    pub(crate) value: f64,
}

/// Where an interrupted run was.
#[derive(Debug, Clone, PartialEq)]
pub struct Interruption {
    pub(crate) signal: &'static str,
    pub(crate) at: Snapshot,
}

impl std::fmt::Display for Interruption {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "interrupted by {} {}", self.signal, self.at.describe())
    }
}

/// What the caller sees while a run goes.
pub trait Hooks {
    fn message(&mut self, _message: &Message) {}
    /// Asked after every communication point: stop here?
    fn interrupted(&mut self, _recorder: Option<&CallRecorder>) -> Option<Interruption> {
        None
    }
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
    /// The same per component (instance name, time), in the system's order.
    pub in_do_step_by_component: Vec<(String, Duration)>,
    /// Time spent waiting for the rest of a federation (zero outside one).
    pub in_exchange: Duration,
    final_time: f64,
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
pub(crate) enum RunError {
    #[error(transparent)]
    Fmu(#[from] CallError),
    #[error(transparent)]
    Output(#[from] ObserverError),
    #[error("{0}")]
    Setup(String),
    /// SIGINT or SIGTERM; the step in progress was completed.
    #[error("{0}")]
    Interrupted(Interruption),
    /// The federation this execution is a federate of.
    #[error("{0}")]
    Federation(String),
}

/// A run that stopped early: the error, and how far it got.
#[derive(Debug, thiserror::Error)]
#[error("{error} (stopped at t = {stopped_at} s; {rows} completed rows are on disk)")]
pub struct Failure {
    pub(crate) error: RunError,
    pub(crate) stopped_at: f64,
    pub rows: usize,
}

/// The recorded variables of one component, by kind, with their column.
#[derive(Default)]
struct Observed {
    groups: [Group; 3],
    columns: [Vec<usize>; 3],
}

pub(crate) struct Execution<'a> {
    system: &'a CheckedSystem,
    coupling: Coupling,
    algorithm: Box<dyn Algorithm>,
    settings: Settings,
    events: Vec<TimedSet>,
    next_event: usize,
    observed: Vec<Observed>,
    names: Vec<String>,
    row: Vec<f64>,
    ibuf: Vec<i32>,
    stats: RunStats,
    time: f64,
    recorder: Option<Arc<CallRecorder>>,
}

impl<'a> Execution<'a> {
    /// Instantiate every component and plan the data exchange. Events at
    /// or before the start time are applied as start values.
    /// `algorithm`: instead of the one `settings` names; `instances`: those
    /// made while loading, used where made with these settings.
    pub(crate) fn new(
        system: &'a CheckedSystem,
        settings: Settings,
        mut events: Vec<TimedSet>,
        columns: &[Column],
        recorder: Option<Arc<CallRecorder>>,
        algorithm: Option<Box<dyn Algorithm>>,
        mut instances: crate::system::Instances,
    ) -> Result<Self, RunError> {
        if !(settings.step.is_finite() && settings.step > 0.0) {
            return Err(RunError::Setup(format!("the step size {} must be positive", settings.step)));
        }
        if !(settings.start.is_finite() && settings.stop.is_finite() && settings.stop > settings.start) {
            return Err(RunError::Setup(format!(
                "stop time {} must be after start time {}",
                settings.stop, settings.start
            )));
        }
        let mut observed: Vec<Observed> = (0..system.components.len()).map(|_| Observed::default()).collect();
        for (col, c) in columns.iter().enumerate() {
            let k = kind_of(c.var.base_type()) as usize;
            observed[c.component].groups[k].vrs.push(c.var.value_reference);
            observed[c.component].groups[k].vals.push(0.0);
            observed[c.component].columns[k].push(col);
        }
        events.sort_by(|a, b| a.time.total_cmp(&b.time));
        let mut slaves = Vec::with_capacity(system.components.len());
        let options = crate::system::InstanceOptions { logging_on: settings.fmu_logging, recorder: recorder.clone() };
        for (ci, c) in system.components.iter().enumerate() {
            let made = instances.take(ci, &options);
            let slave = made.unwrap_or_else(|| c.instantiate(&options));
            slaves.push(slave.map_err(RunError::Setup)?);
        }
        let mut coupling = Coupling::new(system, slaves);
        let mut algorithm = algorithm.unwrap_or_else(|| settings.algorithm.build());
        algorithm.prepare(&mut coupling);
        let time = settings.start;
        Ok(Execution {
            system,
            coupling,
            algorithm,
            settings,
            events,
            next_event: 0,
            observed,
            names: columns.iter().map(|c| c.name.clone()).collect(),
            row: vec![0.0; columns.len()],
            ibuf: Vec::new(),
            stats: RunStats::default(),
            time,
            recorder,
        })
    }

    fn drain_messages(&mut self, hooks: &mut dyn Hooks) {
        for s in &mut self.coupling.slaves {
            for m in s.take_messages() {
                hooks.message(&m);
            }
        }
    }

    fn observe(&mut self) -> Result<(), CallError> {
        for c in 0..self.observed.len() {
            for k in KINDS {
                let ki = k as usize;
                if self.observed[c].groups[ki].vrs.is_empty() {
                    continue;
                }
                read(self.coupling.slave(c), k, &mut self.observed[c].groups[ki], &mut self.ibuf)?;
                for (j, &col) in self.observed[c].columns[ki].iter().enumerate() {
                    self.row[col] = self.observed[c].groups[ki].vals[j];
                }
            }
        }
        Ok(())
    }

    fn record(&mut self, t: f64, observer: &mut dyn Observer) -> Result<(), RunError> {
        self.observe()?;
        observer.row(t, &self.row)?;
        self.stats.rows += 1;
        Ok(())
    }

    fn apply_events_due(&mut self, t: f64) -> Result<(), CallError> {
        let tol = self.settings.step * 1e-6;
        while let Some(e) = self.events.get(self.next_event) {
            if e.time > t + tol {
                break;
            }
            let e = e.clone();
            self.coupling.slave(e.component).set_value(&e.var, e.value)?;
            self.next_event += 1;
        }
        Ok(())
    }

    /// Setup, parameters, initialization; records the row at the start time.
    pub(crate) fn initialize(&mut self, observer: &mut dyn Observer, hooks: &mut dyn Hooks) -> Result<(), RunError> {
        let r = observer.start(&self.names).map_err(RunError::from).and_then(|_| self.initialize_inner(observer));
        self.drain_messages(hooks);
        if let Err(e) = &r {
            // Tell the algorithm's peers, if it has any; the error is the run's.
            let _ = self.algorithm.finish(Some(&e.to_string()));
        }
        r
    }

    fn initialize_inner(&mut self, observer: &mut dyn Observer) -> Result<(), RunError> {
        let (start, stop) = (self.settings.start, self.settings.stop);
        for s in &mut self.coupling.slaves {
            s.setup_experiment(start, Some(stop))?;
        }
        for (c, comp) in self.system.components.iter().enumerate() {
            for (var, value) in &comp.parameters {
                let slave = self.coupling.slave(c);
                match value {
                    ParamValue::Real(x) => slave.set_value(var, *x)?,
                    ParamValue::Integer(i) => slave.set_value(var, *i as f64)?,
                    ParamValue::Boolean(b) => slave.set_value(var, f64::from(u8::from(*b)))?,
                    ParamValue::String(_) => {
                        return Err(RunError::Setup(format!(
                            "component `{}`: String parameter `{}` is not supported",
                            comp.name, var.name
                        )))
                    }
                }
            }
        }
        self.apply_events_due(start)?;
        for s in &mut self.coupling.slaves {
            s.enter_initialization_mode()?;
        }
        if self.settings.initial_inputs == InitialInputs::Outputs {
            self.algorithm.exchange_initial(&mut self.coupling)?;
        }
        for s in &mut self.coupling.slaves {
            s.exit_initialization_mode()?;
        }
        for c in 0..self.coupling.slaves.len() {
            self.coupling.get_outputs(c)?;
        }
        if self.settings.initial_inputs == InitialInputs::Zero {
            self.coupling.zero_outputs();
        }
        self.algorithm.start(&mut self.coupling)?;
        self.record(start, observer)
    }

    /// Step from start to stop, reporting rows as they complete.
    pub(crate) fn run(&mut self, observer: &mut dyn Observer, hooks: &mut dyn Hooks) -> Result<RunStats, Failure> {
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
            let recorded = (k + 1) % every == 0 || k + 1 == n;
            let result = self
                .apply_events_due(t)
                .map_err(RunError::from)
                .and_then(|_| self.algorithm.step(&mut self.coupling, t, h_k))
                .and_then(|_| if recorded { self.record(t_next, observer) } else { Ok(()) });
            self.drain_messages(hooks);
            if let Err(error) = result {
                return Err(self.failed(error, t, wall));
            }
            self.stats.steps = k + 1;
            self.time = t_next;
            observer.step_complete(t_next);
            if let Some(why) = hooks.interrupted(self.recorder.as_deref()) {
                // The last completed step is reported even between output rows.
                let flushed = if recorded { Ok(()) } else { self.record(t_next, observer) };
                self.drain_messages(hooks);
                let error = match flushed {
                    Err(error) => error,
                    Ok(()) => RunError::Interrupted(why),
                };
                return Err(self.failed(error, t_next, wall));
            }
        }
        for s in &mut self.coupling.slaves {
            if !s.has_failed() {
                // A failing fmi2Terminate after a complete run is reported,
                // not fatal: every row is already on disk.
                if let Err(e) = s.terminate() {
                    hooks.message(&Message {
                        instance: e.instance.clone(),
                        status: Status::Warning,
                        message: e.to_string(),
                    });
                }
            }
        }
        if let Err(e) = self.algorithm.finish(None) {
            hooks.message(&Message { instance: self.system.name.clone(), status: Status::Warning, message: e });
        }
        self.drain_messages(hooks);
        self.take_times(wall);
        self.stats.final_time = self.time;
        Ok(self.stats.clone())
    }

    fn take_times(&mut self, wall: Instant) {
        self.stats.wall = wall.elapsed();
        self.stats.in_do_step = self.coupling.in_do_step();
        self.stats.in_do_step_by_component = (self.system.components.iter().enumerate())
            .map(|(c, component)| (component.name.clone(), self.coupling.in_do_step_of(c)))
            .collect();
        self.stats.in_exchange = self.coupling.in_exchange;
    }

    /// A run that stopped at `at`: the algorithm is told (a federate's
    /// peers learn why), the times are taken.
    fn failed(&mut self, error: RunError, at: f64, wall: Instant) -> Failure {
        let _ = self.algorithm.finish(Some(&format!("{error} (at t = {at} s)")));
        self.take_times(wall);
        Failure { error, stopped_at: at, rows: self.stats.rows }
    }
}
