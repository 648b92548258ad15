//! The co-simulation master: runs FMI 2.0 Co-Simulation FMUs (ours and
//! other tools') coupled by an SSP 1.0 system structure, or mgfmu's own
//! models in this process. The seams are libcosim's:
//!
//! * `slave`: the `Slave` trait, implemented by an
//!   imported FMU and by a model behind the export layer in this process.
//! * [`system`]: the system checked against the model descriptions before
//!   anything runs; from an SSP ([`system::load`]) or in process
//!   ([`system::in_process`]).
//! * `algorithm`: the `Algorithm` trait,
//!   Gauss-Seidel and Jacobi over one exchange plan.
//! * [`execution`]: the `Execution` that owns the
//!   slaves, the algorithm, the scenario's timed changes and the observers.
//! * [`observer`]: the [`Observer`](observer::Observer) trait; the rows in
//!   memory.
//! * [`output`]: the result files, CSV and Parquet.
//! * [`scenario`]: timed events from TOML; the paper's four cases built in.
//! * [`summary`]: the paper's figures measured on the rows.
//! * [`guard`] (unix): runs in a guarded child process; crashes, Ctrl-C and
//!   SIGTERM are reported with the instance, call and time, the rows up to
//!   the last completed step kept and the temporary files removed; the
//!   child commits its rows to memory shared with the parent (`handoff`),
//!   which writes what the child could not.
//! * [`federation`]: some of a system's components as one federate of a
//!   co-simulation federation (HELICS), the connections to the others over
//!   a [`Bus`](federation::Bus).
//!
//! [`run`] ties them together for `mgfmu run` and `mgfmu demo`;
//! [`federation::Plan::run`] for `mgfmu federate`.

mod algorithm;
mod clock;
pub use clock::choose_source as choose_clock_source;
pub mod execution;
pub mod federation;
#[cfg(unix)]
pub mod guard;
#[cfg(unix)]
mod handoff;
pub mod observer;
pub mod output;
pub mod scenario;
mod slave;
pub mod summary;
pub mod system;

pub use algorithm::AlgorithmKind;
use execution::{Execution, RunError, TimedSet};
use execution::{Failure, RunStats, Settings};
pub use execution::{Hooks, InitialInputs, NoHooks};
pub use slave::Message;

use observer::{Observer, Observers, Recorder};
use output::{ColumnKind, Format};
use scenario::{EventValue, Scenario};
use std::path::{Path, PathBuf};
use system::CheckedSystem;

/// Everything `mgfmu run` can be told. `None` means: from the scenario,
/// else from the SSP's DefaultExperiment.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    /// Seconds between recorded rows; default every macro step.
    pub output_interval: Option<f64>,
    pub algorithm: AlgorithmKind,
    pub initial_inputs: InitialInputs,
    /// `--outputs` patterns; empty = every output.
    pub outputs: Vec<String>,
    /// The result file; None = the rows in memory only.
    pub results: Option<PathBuf>,
    /// The result file's format.
    pub format: Format,
    /// `--set component.variable=value`: start values, over the scenario's
    /// `[parameters]`.
    pub set: Vec<(String, EventValue)>,
    pub fmu_logging: bool,
    /// The columns kept in memory ([`Outcome::recorder`]): None, every
    /// recorded column; Some(patterns), only those whose name matches one
    /// (globs as `--outputs`; none: the times only). `mgfmu run --no-plots`
    /// keeps what its summary reads: a full-output run held every value of
    /// every row twice (file and memory), 1 us of its 6 per row and all
    /// of its memory on a long run.
    pub memory: Option<Vec<String>>,
}

#[derive(Debug, thiserror::Error)]
pub enum MasterError {
    #[error(transparent)]
    System(#[from] system::SystemError),
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
    #[error("scenario `{scenario}`, event at t = {time} s setting `{target}`: {message}")]
    Event { scenario: String, time: f64, target: String, message: String },
    /// A start value from `--set` or a scenario's `[parameters]`.
    #[error("{place}: cannot set `{target}`: {message}")]
    Parameter { place: String, target: String, message: String },
    #[error("{0}")]
    Settings(String),
    #[error(transparent)]
    Observer(#[from] observer::ObserverError),
    #[error("{0}")]
    Federation(String),
    /// Boxed: the failure carries the call that failed and its log; the
    /// other variants are a few strings.
    #[error("{failure}")]
    Failed { failure: Box<Failure>, results: Option<PathBuf> },
}

/// A finished run.
pub struct Outcome {
    pub recorder: Recorder,
    pub stats: RunStats,
    pub settings: Settings,
}

/// Where a set comes from, for messages.
enum Origin<'a> {
    Event {
        scenario: String,
        time: f64,
    },
    /// A `[parameters]` key: "scenario `name` (file, line N)".
    Parameter(String),
    /// `--set target=value`.
    Flag(&'a EventValue),
}

/// Resolve the `--set` values, the scenario's `[parameters]` (both start
/// values; `--set` wins) and its events against the system: the variable
/// exists, may be set at that time, takes the value, and is not a
/// connected input (the next data exchange would overwrite it). Start
/// values come first: an event at the start time still sets after them.
fn resolve_events(
    system: &CheckedSystem,
    scenario: &Scenario,
    set: &[(String, EventValue)],
    start: f64,
) -> Result<Vec<TimedSet>, MasterError> {
    let mut out = Vec::new();
    let in_file = |line: Option<usize>| match (scenario.origin.is_empty(), line) {
        (true, _) => format!("scenario `{}`, [parameters]", scenario.name),
        (false, None | Some(0)) => format!("scenario `{}` ({}, [parameters])", scenario.name, scenario.origin),
        (false, Some(l)) => format!("scenario `{}` ({}, line {l}, [parameters])", scenario.name, scenario.origin),
    };
    for (target, value) in &scenario.parameters {
        if set.iter().any(|(t, _)| t == target) {
            continue;
        }
        let origin = Origin::Parameter(in_file(scenario.parameter_lines.get(target).copied()));
        out.push(resolve_one(system, target, value, start, start, origin)?);
    }
    for (target, value) in set {
        out.push(resolve_one(system, target, value, start, start, Origin::Flag(value))?);
    }
    for (k, e) in scenario.events.iter().enumerate() {
        // "name (file, line N, field `set`)" when the scenario came from a file.
        let line = scenario.event_lines.get(k).copied().unwrap_or(0);
        let shown = match (scenario.origin.is_empty(), line) {
            (true, _) => scenario.name.clone(),
            (false, 0) => format!("{} ({})", scenario.name, scenario.origin),
            (false, l) => format!("{} ({}, line {l}, field `set`)", scenario.name, scenario.origin),
        };
        out.push(resolve_one(
            system,
            &e.set,
            &e.value,
            e.time,
            start,
            Origin::Event { scenario: shown, time: e.time },
        )?);
    }
    Ok(out)
}

fn resolve_one(
    system: &CheckedSystem,
    target: &str,
    given: &EventValue,
    time: f64,
    start: f64,
    origin: Origin,
) -> Result<TimedSet, MasterError> {
    let err = |message: String| match &origin {
        Origin::Event { scenario, time } => {
            MasterError::Event { scenario: scenario.clone(), time: *time, target: target.to_string(), message }
        }
        Origin::Parameter(place) => {
            MasterError::Parameter { place: place.clone(), target: target.to_string(), message }
        }
        Origin::Flag(v) => {
            MasterError::Parameter { place: format!("--set {target}={v}"), target: target.to_string(), message }
        }
    };
    let (ci, var_name) = system.split_target(target).ok_or_else(|| {
        let names: Vec<&str> = system.components.iter().map(|c| c.name.as_str()).collect();
        err(format!("no component of that name (components: {})", names.join(", ")))
    })?;
    let comp = &system.components[ci];
    let var = comp.variable(var_name).ok_or_else(|| {
        err(format!("component `{}` has no variable `{var_name}`{}", comp.name, system::suggest(comp, var_name)))
    })?;
    let at_start = time <= start;
    if at_start && !var.settable_before_init() {
        return Err(err(format!(
            "`{}` ({}, {}) cannot be set before initialization",
            var.name,
            var.causality(),
            var.variability()
        )));
    }
    if !at_start && !var.settable_during_run() {
        return Err(err(format!(
            "`{}` is a {} {} variable; only inputs and tunable parameters can change during a run (set it at t <= {start} instead)",
            var.name,
            var.variability(),
            var.causality()
        )));
    }
    if let Some(c) = system
        .connections
        .iter()
        .find(|c| c.to_component == ci && system.end_of(c).value_reference == var.value_reference)
    {
        return Err(err(format!(
            "`{}` is fed by the connection {}; a set value would be overwritten",
            var.name, c.def
        )));
    }
    let value = given.as_f64();
    let ty = var.base_type();
    if ty == Some(mgfmu_fmi2::BaseType::Boolean)
        && !matches!(given, EventValue::Bool(_))
        && value != 0.0
        && value != 1.0
    {
        return Err(err(format!("`{}` is Boolean; the value must be true or false", var.name)));
    }
    if matches!(ty, Some(mgfmu_fmi2::BaseType::Integer | mgfmu_fmi2::BaseType::Enumeration)) && value != value.trunc() {
        return Err(err(format!("`{}` is an Integer; {value} is not", var.name)));
    }
    Ok(TimedSet { time, component: ci, var: var.clone(), value })
}

/// Start, stop, step and output spacing: flags, then scenario, then SSP.
pub fn settings(system: &CheckedSystem, scenario: &Scenario, opts: &RunOptions) -> Result<Settings, MasterError> {
    let ex = &system.experiment;
    let sx = &scenario.experiment;
    let start = opts.start.or(sx.start).or(ex.start).unwrap_or(0.0);
    let stop = opts.stop.or(sx.stop).or(ex.stop).ok_or_else(|| {
        MasterError::Settings("no stop time: give --stop, or a DefaultExperiment stopTime in the SSP".into())
    })?;
    let step = opts.step.or(sx.step).or(ex.step).ok_or_else(|| {
        MasterError::Settings(
            "no macro step: give --step, or the osp:FixedStepAlgorithm baseStepSize annotation in the SSP".into(),
        )
    })?;
    if !(step.is_finite() && step > 0.0) {
        return Err(MasterError::Settings(format!("the macro step {step} must be positive")));
    }
    if !(stop > start) {
        return Err(MasterError::Settings(format!("stop time {stop} s is not after start time {start} s")));
    }
    let output_every = match opts.output_interval.or(sx.output_interval) {
        None => 1,
        Some(dt) => {
            let k = (dt / step).round();
            if !(k >= 1.0) || ((k * step - dt).abs() > 1e-9 * dt.abs().max(step)) {
                return Err(MasterError::Settings(format!(
                    "the output interval {dt} s is not a whole multiple of the step {step} s"
                )));
            }
            k as usize
        }
    };
    Ok(Settings {
        start,
        stop,
        step,
        algorithm: opts.algorithm,
        initial_inputs: opts.initial_inputs,
        output_every,
        fmu_logging: opts.fmu_logging,
    })
}

/// Load, check and run a system, writing rows as they complete.
pub fn run(
    system_path: &Path,
    scenario: &Scenario,
    opts: &RunOptions,
    progress: &mut dyn Observer,
    hooks: &mut dyn Hooks,
) -> Result<Outcome, MasterError> {
    let system = system::load(system_path)?;
    run_checked(&system, scenario, opts, progress, hooks, None)
}

/// The result file's observer: handed to the guarding parent when this is
/// its child, else written here.
fn result_file(path: &Path, format: Format, kinds: Vec<ColumnKind>) -> Box<dyn Observer> {
    #[cfg(unix)]
    if let Some(ring) = handoff::take_ring() {
        return Box::new(handoff::HandoffWriter::new(ring, path, format, kinds));
    }
    output::writer(path, format, kinds)
}

/// Run a checked system: the rows go to memory, to `opts.results` if given,
/// and to `progress`; `recorder` notes every fmi2 call (the crash guard).
pub fn run_checked(
    system: &CheckedSystem,
    scenario: &Scenario,
    opts: &RunOptions,
    progress: &mut dyn Observer,
    hooks: &mut dyn Hooks,
    recorder: Option<std::sync::Arc<mgfmu_import::CallRecorder>>,
) -> Result<Outcome, MasterError> {
    run_loaded(system, system::Instances::default(), scenario, opts, progress, hooks, recorder)
}

/// [`run_checked`] with the instances [`system::load_for_run`] made: those
/// made with `opts.fmu_logging` and `recorder` are this run's.
pub fn run_loaded(
    system: &CheckedSystem,
    instances: system::Instances,
    scenario: &Scenario,
    opts: &RunOptions,
    progress: &mut dyn Observer,
    hooks: &mut dyn Hooks,
    recorder: Option<std::sync::Arc<mgfmu_import::CallRecorder>>,
) -> Result<Outcome, MasterError> {
    let settings = settings(system, scenario, opts)?;
    let events = resolve_events(system, scenario, &opts.set, settings.start)?;
    let columns = observer::select_columns(system, &opts.outputs)?;
    let job = Job {
        settings,
        events,
        columns,
        results: opts.results.clone(),
        format: opts.format,
        algorithm: None,
        memory: opts.memory.clone(),
        instances,
    };
    execute(system, job, progress, hooks, recorder)
}

/// What [`execute`] runs: the resolved settings, events and columns, and
/// the algorithm if not the one the settings name.
struct Job {
    settings: Settings,
    events: Vec<TimedSet>,
    columns: Vec<observer::Column>,
    /// The result file, if any, and its format.
    results: Option<PathBuf>,
    format: Format,
    algorithm: Option<Box<dyn algorithm::Algorithm>>,
    /// [`RunOptions::memory`].
    memory: Option<Vec<String>>,
    /// Instances made while loading ([`system::load_for_run`]).
    instances: system::Instances,
}

/// Instantiate, initialize and run; the rows go to memory, the result
/// file if any, and `progress`.
fn execute(
    system: &CheckedSystem,
    job: Job,
    progress: &mut dyn Observer,
    hooks: &mut dyn Hooks,
    recorder: Option<std::sync::Arc<mgfmu_import::CallRecorder>>,
) -> Result<Outcome, MasterError> {
    let Job { settings, events, columns, results, format, algorithm, memory, instances } = job;
    let steps = ((settings.stop - settings.start) / settings.step).ceil().max(1.0) as usize;
    let kept = memory.map(|patterns| {
        let keep = |name: &str| patterns.iter().any(|p| observer::glob_match(p, name));
        columns.iter().enumerate().filter(|(_, c)| keep(&c.name)).map(|(k, _)| k).collect()
    });
    let mut memory = observer::Kept::new(Recorder::expecting(steps / settings.output_every.max(1) + 2), kept);
    let kinds = columns.iter().map(|c| ColumnKind::of(c.var.base_type())).collect();
    let mut file = results.as_deref().map(|p| result_file(p, format, kinds));
    let mut observers = Observers::new().with(&mut memory).with(progress);
    if let Some(f) = file.as_mut() {
        observers.push(f.as_mut());
    }
    let failed = |failure: Failure| MasterError::Failed { failure: Box::new(failure), results: results.clone() };
    let at_start = |error: RunError| Failure { error, stopped_at: settings.start, rows: 0 };
    let result = Execution::new(system, settings.clone(), events, &columns, recorder, algorithm, instances)
        .map_err(at_start)
        .and_then(|mut ex| {
            ex.initialize(&mut observers, hooks).map_err(at_start)?;
            ex.run(&mut observers, hooks)
        });
    // The file gets its last rows (and a Parquet footer) also after a failure.
    let finished = observers.finish();
    drop(observers);
    let stats = result.map_err(failed)?;
    finished?;
    Ok(Outcome { recorder: memory.into_recorder(), stats, settings })
}
