//! A federate (`mgfmu federate`): an execution over some of a system's
//! components, the federate's own, whose connections to the components of
//! other federates go over a [`Bus`] (HELICS in the binary).
//!
//! Every SSP connection from a component inside to one outside becomes a
//! publication named after its source, `instance.variable` (one per source
//! output, however many inputs it feeds); every connection from outside to
//! inside becomes an input subscribed to the source's name. The federate
//! steps its components with the Jacobi algorithm, and the federation as a
//! whole computes exactly what `mgfmu run --algorithm jacobi` computes on
//! the whole system:
//!
//! * **Steps.** The bus's time is the simulation time minus the start time,
//!   on a grid of the macro step h (the federate's period). At the grant of
//!   t_k the federate reads its inputs, which are the peers' outputs at t_k,
//!   sets them (and the inputs fed inside the federate), steps every
//!   component from t_k to t_k+1, reads the outputs at t_k+1 and publishes
//!   them, still at time t_k; then it requests t_k+1. HELICS delivers a
//!   value published at t_k to a federate granted t_k at its next grant,
//!   t_k+1 (never at t_k: the grant of t_k happens before the peer, itself
//!   only granted t_k then, can publish at t_k). So every federate steps
//!   t_k -> t_k+1 from the outputs at t_k: Jacobi. After the last step the
//!   federate leaves without requesting the stop time.
//! * **Initialization.** `mgfmu run` exchanges outputs to inputs once in
//!   initialization mode, component after component in the system's
//!   connection order, each one's sources read just before its inputs are
//!   set. A federate does the same in as many forced initialization
//!   iterations as the system has components: in round r every federate
//!   reads and publishes its outputs, iterates, and the owner of the r-th
//!   component sets that component's inputs. Then every federate leaves
//!   initialization mode, reads and publishes its outputs, and enters
//!   executing mode: those values are the inputs of the first step.
//! * **Checks.** At the first step every input must have a value; at every
//!   later step every input must have been published anew since the last
//!   (a peer that left, died or publishes less often than every step is an
//!   error naming the input, its source and the time).
//!
//! Scenario events apply to the federate's own components (events for the
//! others are checked against the whole system, then left to their
//! federates); results and summaries cover its own components.

use crate::algorithm::{Algorithm, AlgorithmKind, Coupling, Jacobi};
use crate::execution::{InitialInputs, RunError, Settings, TimedSet};
use crate::observer::{self, Column, Observer};
use crate::scenario::Scenario;
use crate::system::CheckedSystem;
use crate::{Hooks, MasterError, Outcome, RunOptions};
use mgfmu_fmi2::md::ScalarVariable;
use mgfmu_import::CallRecorder;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// The federation as a federate sees it. Times are federation times
/// (simulation time minus the start time); every error is a message that
/// says what failed and when.
pub trait Bus: Send {
    /// Publish the boundary's outputs: one value per [`Plan::publications`] entry.
    fn publish(&mut self, values: &[f64]) -> Result<(), String>;
    /// The subscriptions' latest values (NaN if none arrived yet) and
    /// whether each arrived since the last call: one per [`Plan::subscriptions`] entry.
    fn receive(&mut self, values: &mut [f64], updated: &mut [bool]) -> Result<(), String>;
    /// One forced iteration of initialization mode.
    fn iterate(&mut self) -> Result<(), String>;
    /// Leave initialization mode: the federation is at time 0.
    fn start(&mut self) -> Result<(), String>;
    /// Request time `t` and wait for its grant.
    fn advance(&mut self, t: f64) -> Result<(), String>;
    /// Leave the federation after a complete run.
    fn finish(&mut self) -> Result<(), String>;
    /// End the federation for every federate, with this reason.
    fn abort(&mut self, message: &str);
}

/// One value that crosses the federate's boundary.
#[derive(Debug, Clone)]
pub struct Port {
    /// The publication's name: `instance.variable` of the source output.
    pub key: String,
    /// The federate's own end: the output published, or the input fed.
    pub component: String,
    pub variable: ScalarVariable,
    /// Index of `component` among the federate's components.
    local: usize,
}

/// A federate, checked and resolved before it joins any federation:
/// its components, boundary, settings, events and recorded columns.
pub struct Plan {
    /// The federate's components as a system of their own.
    system: CheckedSystem,
    pub publications: Vec<Port>,
    pub subscriptions: Vec<Port>,
    /// The whole system's initialization order, as local indices (None: a
    /// component of another federate).
    rounds: Vec<Option<usize>>,
    settings: Settings,
    events: Vec<TimedSet>,
    columns: Vec<Column>,
    results: Option<std::path::PathBuf>,
    format: crate::output::Format,
}

impl Plan {
    /// The federate of `system` that owns the components `names`, with
    /// the scenario and options of `mgfmu run` (always Jacobi, initial
    /// inputs from the outputs).
    pub fn new(
        system: &CheckedSystem,
        names: &[String],
        scenario: &Scenario,
        opts: &RunOptions,
    ) -> Result<Plan, MasterError> {
        let err = MasterError::Federation;
        if names.is_empty() {
            return Err(err("a federate needs at least one component (--components)".into()));
        }
        let all: Vec<&str> = system.components.iter().map(|c| c.name.as_str()).collect();
        let mut owned = Vec::new();
        for n in names {
            let i = system.component_index(n).ok_or_else(|| {
                err(format!("the system `{}` has no component `{n}` (components: {})", system.name, all.join(", ")))
            })?;
            if owned.contains(&i) {
                return Err(err(format!("component `{n}` is named twice")));
            }
            owned.push(i);
        }
        // Element order, as `mgfmu run` lists the columns.
        owned.sort_unstable();
        if owned.len() == system.components.len() {
            return Err(err(format!(
                "the federate would own every component of `{}`: nothing is left for a federation (use `mgfmu run`)",
                system.name
            )));
        }
        if opts.initial_inputs != InitialInputs::Outputs {
            return Err(err("a federate exchanges its initial outputs (--initial-inputs outputs only)".into()));
        }
        let local = |c: usize| owned.iter().position(|&o| o == c);
        let mut publications: Vec<Port> = Vec::new();
        let mut subscriptions = Vec::new();
        for c in &system.connections {
            let key = format!("{}.{}", system.components[c.from_component].name, system.start_of(c).name);
            match (local(c.from_component), local(c.to_component)) {
                (Some(from), None) if !publications.iter().any(|p| p.key == key) => {
                    let component = system.components[c.from_component].name.clone();
                    publications.push(Port { key, component, variable: system.start_of(c).clone(), local: from });
                }
                (None, Some(to)) => {
                    let component = system.components[c.to_component].name.clone();
                    subscriptions.push(Port { key, component, variable: system.end_of(c).clone(), local: to });
                }
                _ => {}
            }
        }
        let rounds = system.connection_order().into_iter().map(local).collect();
        let mut settings = crate::settings(system, scenario, opts)?;
        settings.algorithm = AlgorithmKind::Jacobi;
        let events = crate::resolve_events(system, scenario, &opts.set, settings.start)?
            .into_iter()
            .filter_map(|e| Some(TimedSet { component: local(e.component)?, ..e }))
            .collect();
        let sub = system.subset(&owned);
        let columns = observer::select_columns(&sub, &opts.outputs)?;
        Ok(Plan {
            system: sub,
            publications,
            subscriptions,
            rounds,
            settings,
            events,
            columns,
            results: opts.results.clone(),
            format: opts.format,
        })
    }

    /// The federate's components.
    pub fn components(&self) -> Vec<&str> {
        self.system.components.iter().map(|c| c.name.as_str()).collect()
    }

    /// Start, stop and macro step (the federate's period).
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Where the result file goes, if anywhere.
    pub fn results(&self) -> Option<&Path> {
        self.results.as_deref()
    }

    /// Join the run to `bus`: initialize, step to the stop time, leave.
    /// On any failure the federation is aborted with the reason.
    pub fn run(
        &self,
        bus: Box<dyn Bus>,
        progress: &mut dyn Observer,
        hooks: &mut dyn Hooks,
        recorder: Option<Arc<CallRecorder>>,
    ) -> Result<Outcome, MasterError> {
        let algorithm = Federated {
            bus,
            inputs: self.subscriptions.iter().map(|p| (p.local, p.variable.clone())).collect(),
            outputs: self.publications.iter().map(|p| (p.local, p.variable.clone())).collect(),
            ports: self.subscriptions.clone(),
            rounds: self.rounds.clone(),
            start: self.settings.start,
            step: self.settings.step,
            outbox: vec![0.0; self.publications.len()],
            received: vec![0.0; self.subscriptions.len()],
            updated: vec![false; self.subscriptions.len()],
            steps: 0,
            finished: false,
        };
        let job = crate::Job {
            settings: self.settings.clone(),
            events: self.events.clone(),
            columns: self.columns.clone(),
            results: self.results.clone(),
            format: self.format,
            algorithm: Some(Box::new(algorithm)),
            memory: None,
            instances: Default::default(),
        };
        crate::execute(&self.system, job, progress, hooks, recorder)
    }
}

/// Jacobi over the federate's components, the boundary over the bus.
struct Federated {
    bus: Box<dyn Bus>,
    /// The boundary, as the coupling takes it: (local component, variable).
    inputs: Vec<(usize, ScalarVariable)>,
    outputs: Vec<(usize, ScalarVariable)>,
    /// The subscriptions, for messages.
    ports: Vec<Port>,
    rounds: Vec<Option<usize>>,
    start: f64,
    step: f64,
    outbox: Vec<f64>,
    received: Vec<f64>,
    updated: Vec<bool>,
    steps: usize,
    finished: bool,
}

impl Federated {
    fn timed<T>(c: &mut Coupling, f: impl FnOnce() -> Result<T, String>) -> Result<T, RunError> {
        let t0 = Instant::now();
        let r = f();
        c.in_exchange += t0.elapsed();
        r.map_err(RunError::Federation)
    }

    fn publish(&mut self, c: &mut Coupling) -> Result<(), RunError> {
        c.external_outputs(&mut self.outbox);
        let (bus, out) = (&mut self.bus, &self.outbox);
        Self::timed(c, || bus.publish(out))
    }

    fn receive(&mut self, c: &mut Coupling) -> Result<(), RunError> {
        let (bus, values, updated) = (&mut self.bus, &mut self.received, &mut self.updated);
        Self::timed(c, || bus.receive(values, updated))
    }

    fn port(&self, i: usize) -> String {
        let p = &self.ports[i];
        format!("input `{}.{}` (fed by `{}`)", p.component, p.variable.name, p.key)
    }

    /// The inputs of the step at `t`: every one must have a value, and
    /// after the first step a new one.
    fn inputs_for_step(&mut self, c: &mut Coupling, t: f64) -> Result<(), RunError> {
        self.receive(c)?;
        for i in 0..self.received.len() {
            if self.steps == 0 && self.received[i].is_nan() {
                return Err(RunError::Federation(format!(
                    "{} has no value at the start (t = {t} s): the federate that owns its source published none \
                     in initialization",
                    self.port(i)
                )));
            }
            if self.steps > 0 && !self.updated[i] {
                return Err(RunError::Federation(format!(
                    "{} received no new value for t = {t} s: the federate that owns its source stopped publishing \
                     (it left, died, or publishes less often than every macro step of {} s)",
                    self.port(i),
                    self.step
                )));
            }
        }
        c.external_in.copy_from_slice(&self.received);
        Ok(())
    }
}

impl Algorithm for Federated {
    fn prepare(&mut self, c: &mut Coupling) {
        c.attach_boundary(&self.inputs, &self.outputs);
        // Until a peer publishes, an input keeps the value the FMU starts with.
        for (i, (_, var)) in self.inputs.iter().enumerate() {
            c.external_in[i] = var.ty().start_f64().unwrap_or(0.0);
        }
    }

    fn exchange_initial(&mut self, c: &mut Coupling) -> Result<(), RunError> {
        for r in 0..self.rounds.len() {
            for k in 0..c.slaves.len() {
                c.get_outputs(k)?;
            }
            self.publish(c)?;
            let bus = &mut self.bus;
            Self::timed(c, || bus.iterate())?;
            if let Some(k) = self.rounds[r] {
                self.receive(c)?;
                for (i, &v) in self.received.iter().enumerate() {
                    if !v.is_nan() {
                        c.external_in[i] = v;
                    }
                }
                c.set_inputs(k)?;
            }
        }
        Ok(())
    }

    fn start(&mut self, c: &mut Coupling) -> Result<(), RunError> {
        self.publish(c)?;
        let bus = &mut self.bus;
        Self::timed(c, || bus.start())
    }

    fn step(&mut self, c: &mut Coupling, t: f64, h: f64) -> Result<(), RunError> {
        if self.steps > 0 {
            let (bus, at) = (&mut self.bus, t - self.start);
            Self::timed(c, || bus.advance(at))?;
        }
        self.inputs_for_step(c, t)?;
        Jacobi::step_all(c, t, h)?;
        self.publish(c)?;
        self.steps += 1;
        Ok(())
    }

    fn finish(&mut self, failure: Option<&str>) -> Result<(), String> {
        if std::mem::replace(&mut self.finished, true) {
            return Ok(());
        }
        match failure {
            None => self.bus.finish(),
            Some(why) => {
                self.bus.abort(why);
                Ok(())
            }
        }
    }
}

impl Drop for Federated {
    fn drop(&mut self) {
        if !self.finished {
            self.bus.abort("the federate stopped before the end of the run");
        }
    }
}
