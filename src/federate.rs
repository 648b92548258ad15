//! `mgfmu federate`: some of a system's components as one HELICS value
//! federate. The plan (what is published, subscribed, run) is the master's
//! (`mgfmu_master::federation`); here it meets a HELICS federate
//! (`mgfmu-helics`) through the master's `Bus`, and the results are written
//! as `mgfmu run` writes them.

use crate::run::{self, Console};
use anyhow::{Context, Result};
use mgfmu_fmi2::BaseType;
use mgfmu_helics::{Config, CoreType, Federate, Helics, ValueType};
use mgfmu_master::federation::{Bus, Plan};
use mgfmu_master::observer::ObserverError;
use mgfmu_master::scenario::Scenario;
use mgfmu_master::{summary, MasterError, RunOptions};
use std::path::PathBuf;
use std::time::Duration;

/// What `mgfmu federate` is asked to do.
pub struct FederateJob {
    pub system: PathBuf,
    pub components: Vec<String>,
    pub name: String,
    pub scenario: Scenario,
    pub options: RunOptions,
    pub out: PathBuf,
    pub core: CoreType,
    pub broker_address: Option<String>,
    pub helics_lib: Option<PathBuf>,
    pub timeout: Duration,
    pub quiet: bool,
}

/// The HELICS federate as the master's bus. Its times are the
/// federation's (the run's time minus its start).
struct HelicsBus {
    fed: Federate,
}

impl Bus for HelicsBus {
    fn publish(&mut self, values: &[f64]) -> Result<(), String> {
        for (i, &v) in values.iter().enumerate() {
            self.fed.publish(i, v).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    fn receive(&mut self, values: &mut [f64], updated: &mut [bool]) -> Result<(), String> {
        for i in 0..values.len() {
            updated[i] = self.fed.is_updated(i);
            values[i] = self.fed.value(i).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    fn iterate(&mut self) -> Result<(), String> {
        self.fed.iterate_initialization().map_err(|e| e.to_string())
    }

    fn start(&mut self) -> Result<(), String> {
        self.fed.enter_executing_mode().map_err(|e| e.to_string())
    }

    fn advance(&mut self, t: f64) -> Result<(), String> {
        self.fed.request_time(t).map_err(|e| e.to_string())
    }

    fn finish(&mut self) -> Result<(), String> {
        self.fed.finalize().map_err(|e| e.to_string())
    }

    fn abort(&mut self, message: &str) {
        let text = format!("federate `{}` failed: {message}", self.fed.name());
        self.fed.global_error(&text);
    }
}

fn value_type(t: Option<BaseType>) -> ValueType {
    match t {
        Some(BaseType::Integer | BaseType::Enumeration) => ValueType::Integer,
        Some(BaseType::Boolean) => ValueType::Boolean,
        _ => ValueType::Double,
    }
}

/// Join the federation, run the plan, write results.csv (and summary.txt
/// when the scenario has the paper's checks) into `job.out`.
pub fn federate(mut job: FederateJob) -> Result<()> {
    std::fs::create_dir_all(&job.out).with_context(|| format!("cannot create {}", job.out.display()))?;
    let csv = job.out.join("results.csv");
    job.options.results = Some(csv.clone());
    let checked = mgfmu_master::system::load(&job.system)?;
    let plan = Plan::new(&checked, &job.components, &job.scenario, &job.options)?;
    let settings = plan.settings().clone();
    let lib = mgfmu_helics::locate(job.helics_lib.as_deref())?;
    let helics = Helics::open(&lib)?;
    if !job.quiet {
        eprintln!(
            "federate `{}` ({}): HELICS {} from {}; {} publication(s), {} input(s), period {} s",
            job.name,
            plan.components().join(", "),
            helics.version(),
            helics.path().display(),
            plan.publications.len(),
            plan.subscriptions.len(),
            settings.step
        );
    }
    let config = Config {
        name: job.name.clone(),
        core: job.core,
        broker_address: job.broker_address.clone(),
        period: settings.step,
        timeout: job.timeout,
        quiet: job.quiet,
    };
    let mut fed = Federate::join(helics, &config)?;
    for p in &plan.publications {
        let unit = p.variable.ty().unit().unwrap_or("").to_string();
        fed.add_publication(&p.key, value_type(p.variable.base_type()), &unit)?;
    }
    for s in &plan.subscriptions {
        // No unit: HELICS would convert between differing units, which
        // `mgfmu run` never does; the SSP connection is taken as it is.
        fed.add_input(&s.key, "")?;
    }
    fed.enter_initializing_mode()?;
    let label =
        if job.scenario.name.is_empty() { job.name.clone() } else { format!("{} {}", job.name, job.scenario.name) };
    let console = Console::new(&label, settings.start, settings.stop, job.quiet);
    let result = plan.run(Box::new(HelicsBus { fed }), &mut console.progress(), &mut console.hooks(), None);
    console.finish();
    let outcome = result.map_err(|e| anyhow::anyhow!(run::explain(&e)))?;
    let stats = &outcome.stats;
    if !job.scenario.paper.is_empty() {
        let results = summary::evaluate(&job.scenario.paper, &outcome.recorder);
        let mut text = summary::table(
            &format!("{label}: {} (federate `{}`: its own components only)", job.scenario.description, job.name),
            &results,
        );
        text.push_str(&run::run_stats_line(&outcome));
        let path = job.out.join("summary.txt");
        std::fs::write(&path, &text)
            .map_err(|source| MasterError::Observer(ObserverError::Io { path: path.display().to_string(), source }))?;
        if !job.quiet {
            println!("{text}");
        }
    }
    let per_step = |d: Duration| d.as_secs_f64() * 1e6 / stats.steps.max(1) as f64;
    println!(
        "federate `{}`: {} macro steps of {} s to t = {} s; wall {:.3} s ({:.1} us/step: {:.1} in fmi2DoStep, {:.1} \
         waiting for the federation); wrote {} ({} rows)",
        job.name,
        stats.steps,
        settings.step,
        settings.stop,
        stats.wall.as_secs_f64(),
        per_step(stats.wall),
        per_step(stats.in_do_step),
        per_step(stats.in_exchange),
        csv.display(),
        stats.rows
    );
    Ok(())
}

/// `--core`.
pub fn parse_core(s: &str) -> Result<CoreType, String> {
    CoreType::from_name(s).ok_or_else(|| format!("unknown HELICS core type `{s}` (zmq or tcp)"))
}

/// `--timeout` in seconds.
pub fn parse_timeout(s: &str) -> Result<Duration, String> {
    let v: f64 = s.trim().parse().map_err(|_| format!("timeout `{s}` is not a number of seconds"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("timeout `{s}` must be a positive number of seconds"));
    }
    Ok(Duration::from_secs_f64(v))
}
