//! `mgfmu run` and `mgfmu demo`: progress, FMU messages, results, plots
//! and the summary. main.rs only parses the arguments.

use crate::plot;
use indicatif::{ProgressBar, ProgressStyle};
use mgfmu_import::CallRecorder;
use mgfmu_master::execution::Interruption;
use mgfmu_master::observer::{Observer, ObserverError};
use mgfmu_master::scenario::Scenario;
use mgfmu_master::system::InstanceOptions;
use mgfmu_master::{summary, AlgorithmKind, Hooks, InitialInputs, MasterError, Message, Outcome, RunOptions};
use mgfmu_package::Binaries;
use mgfmu_system::{Kind, System};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

pub fn parse_algorithm(s: &str) -> Result<AlgorithmKind, String> {
    AlgorithmKind::from_name(s).ok_or_else(|| format!("unknown algorithm `{s}` (gauss-seidel or jacobi)"))
}

pub fn parse_format(s: &str) -> Result<mgfmu_master::output::Format, String> {
    mgfmu_master::output::Format::from_name(s).ok_or_else(|| format!("unknown format `{s}` (csv or parquet)"))
}

pub fn parse_initial_inputs(s: &str) -> Result<InitialInputs, String> {
    match s {
        "outputs" => Ok(InitialInputs::Outputs),
        "zero" => Ok(InitialInputs::Zero),
        _ => Err(format!("unknown initial inputs `{s}` (outputs or zero)")),
    }
}

/// Progress bar (only for runs longer than a second) and FMU messages,
/// printed with the instance name. The execution sees it twice: as an
/// observer ([`Console::progress`]) and as its hooks ([`Console::hooks`]);
/// both print through the one bar.
pub struct Console {
    quiet: bool,
    label: String,
    started: Instant,
    start: f64,
    stop: f64,
    bar: std::cell::RefCell<Option<ProgressBar>>,
}

impl Console {
    pub fn new(label: &str, start: f64, stop: f64, quiet: bool) -> Console {
        Console { quiet, label: label.to_string(), started: Instant::now(), start, stop, bar: Default::default() }
    }

    pub fn finish(&self) {
        if let Some(bar) = self.bar.borrow_mut().take() {
            bar.finish_and_clear();
        }
    }

    pub fn progress(&self) -> ConsoleProgress<'_> {
        ConsoleProgress(self)
    }

    pub fn hooks(&self) -> ConsoleHooks<'_> {
        ConsoleHooks(self)
    }
}

/// The console's messages and the guard's interruption, as the hooks.
pub struct ConsoleHooks<'a>(&'a Console);

impl Hooks for ConsoleHooks<'_> {
    fn message(&mut self, m: &Message) {
        // Errors and warnings always; the FMUs' info messages unless --quiet.
        if self.0.quiet && !m.is_problem() {
            return;
        }
        let line = m.to_string();
        match self.0.bar.borrow().as_ref() {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    fn interrupted(&mut self, recorder: Option<&CallRecorder>) -> Option<Interruption> {
        interrupted(recorder)
    }
}

#[cfg(unix)]
fn interrupted(recorder: Option<&CallRecorder>) -> Option<Interruption> {
    mgfmu_master::guard::interrupted(recorder)
}

#[cfg(not(unix))]
fn interrupted(_recorder: Option<&CallRecorder>) -> Option<Interruption> {
    None
}

/// The console's progress bar, as an observer.
pub struct ConsoleProgress<'a>(&'a Console);

impl Observer for ConsoleProgress<'_> {
    fn row(&mut self, _t: f64, _values: &[f64]) -> Result<(), ObserverError> {
        Ok(())
    }

    fn step_complete(&mut self, t: f64) {
        let c = self.0;
        if c.quiet {
            return;
        }
        const SCALE: f64 = 1000.0;
        let mut bar = c.bar.borrow_mut();
        if bar.is_none() && c.started.elapsed() > Duration::from_secs(1) {
            let b = ProgressBar::new(((c.stop - c.start) * SCALE) as u64);
            let style = ProgressStyle::with_template("{prefix} [{bar:40}] {msg} ({elapsed}, eta {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            b.set_style(style);
            b.set_prefix(c.label.clone());
            *bar = Some(b);
        }
        if let Some(b) = bar.as_ref() {
            b.set_position(((t - c.start) * SCALE) as u64);
            b.set_message(format!("t = {t:.2} s"));
        }
    }
}

/// What `mgfmu run` writes into its folder.
pub struct RunReport {
    pub outcome: Outcome,
    /// results.csv or results.parquet.
    pub results: PathBuf,
    pub figures: Vec<PathBuf>,
    pub skipped_figures: Vec<String>,
    pub summary: Option<(Vec<summary::CheckResult>, String)>,
}

/// Run a system with a scenario into `out` (results.csv or
/// results.parquet, figures, summary.txt).
pub fn run_into(
    system: &Path,
    scenario: &Scenario,
    mut opts: RunOptions,
    out: &Path,
    plots: bool,
    quiet: bool,
) -> Result<RunReport, MasterError> {
    let results = out.join(opts.format.file_name());
    opts.results = Some(results.clone());
    if !plots {
        // The file holds every row; memory only what the summary reads.
        opts.memory.get_or_insert_with(|| scenario.paper.iter().flat_map(|c| c.signals()).map(String::from).collect());
    }
    let label = if scenario.name.is_empty() { "run".to_string() } else { scenario.name.clone() };
    // Watched from the start: fmi2Instantiate runs while the FMUs load.
    let recorder = guarded_recorder();
    let _watch = watch(&recorder);
    let made_with = InstanceOptions { logging_on: opts.fmu_logging, recorder: Some(Arc::clone(&recorder)) };
    let (checked, instances) = mgfmu_master::system::load_for_run(system, &made_with)?;
    let settings = mgfmu_master::settings(&checked, scenario, &opts)?;
    let console = Console::new(&label, settings.start, settings.stop, quiet);
    let result = mgfmu_master::run_loaded(
        &checked,
        instances,
        scenario,
        &opts,
        &mut console.progress(),
        &mut console.hooks(),
        Some(Arc::clone(&recorder)),
    );
    console.finish();
    let outcome = result?;
    let (figures, skipped_figures) = if plots {
        plot::write_figures(&plot::paper_figures(&label), &outcome.recorder, out).map_err(MasterError::Settings)?
    } else {
        (Vec::new(), Vec::new())
    };
    let summary = if scenario.paper.is_empty() {
        None
    } else {
        let results = summary::evaluate(&scenario.paper, &outcome.recorder);
        let mut text = summary::table(&format!("{label}: {}", scenario.description), &results);
        text.push_str(&run_stats_line(&outcome));
        let path = out.join("summary.txt");
        std::fs::write(&path, &text)
            .map_err(|source| MasterError::Observer(ObserverError::Io { path: path.display().to_string(), source }))?;
        Some((results, text))
    };
    Ok(RunReport { outcome, results, figures, skipped_figures, summary })
}

pub fn run_stats_line(o: &Outcome) -> String {
    let s = &o.stats;
    let by_component = if s.in_do_step_by_component.len() > 1 {
        let each: Vec<String> =
            s.in_do_step_by_component.iter().map(|(name, d)| format!("{name} {:.2}", d.as_secs_f64())).collect();
        format!(" ({})", each.join(", "))
    } else {
        String::new()
    };
    format!(
        "  {} macro steps of {} s ({}), {} rows; wall {:.2} s, in fmi2DoStep {:.2} s{by_component}, master overhead {:.1} \
         us/step\n",
        s.steps,
        o.settings.step,
        o.settings.algorithm.name(),
        s.rows,
        s.wall.as_secs_f64(),
        s.in_do_step.as_secs_f64(),
        s.master_overhead_per_step().as_secs_f64() * 1e6
    )
}

/// The message for a failed run: what failed, and where the rows are (or
/// that none were written, when it failed before the first).
pub fn explain(e: &MasterError) -> String {
    match e {
        MasterError::Failed { failure, results: Some(path) } if path.is_file() && failure.rows > 0 => {
            format!("{}\nthe rows up to the last completed step are in {}", failure, path.display())
        }
        MasterError::Failed { failure, results: Some(path) } if path.is_file() => {
            format!("{failure}\nno row was completed; {} holds the columns only", path.display())
        }
        MasterError::Failed { failure, .. } => format!("{failure}\nno results were written"),
        other => other.to_string(),
    }
}

/// `mgfmu demo`: export the reference FMUs and SSP into `out/fmus`, run
/// the built-in cases (the paper's four, then the two reverse-engineered
/// bias cases) into `out/<case>/`, print and write the summary table.
pub fn demo(out: &Path, binaries: &Binaries, quiet: bool, stop: Option<f64>) -> anyhow::Result<()> {
    let system = System::reference();
    let fmus = out.join("fmus");
    let (written, ssp) = mgfmu_package::export_with_ssp(&system, &Kind::ALL, binaries, &fmus)?;
    let ssp = ssp.ok_or_else(|| anyhow::anyhow!("the reference SSP was not written"))?;
    if !quiet {
        for p in &written {
            println!("wrote {}", p.display());
        }
        println!("wrote {}", ssp.display());
    }
    let mut markdown =
        String::from("# mgfmu demo: the paper's four case studies, and two reverse-engineered bias cases\n\n");
    let mut all_text = String::new();
    for (name, _) in mgfmu_master::scenario::BUILT_IN {
        let scenario =
            Scenario::built_in(name).ok_or_else(|| anyhow::anyhow!("built-in scenario {name} is missing"))?;
        let dir = out.join(name);
        let opts = RunOptions { stop, ..Default::default() };
        let report = run_into(&ssp, &scenario, opts, &dir, true, quiet)
            .map_err(|e| anyhow::anyhow!("{name}: {}", explain(&e)))?;
        if let Some((results, text)) = &report.summary {
            println!("{text}");
            all_text.push_str(text);
            all_text.push('\n');
            markdown.push_str(&summary::markdown(&format!("{name}: {}", scenario.description), results));
            markdown.push('\n');
            for f in &report.figures {
                if f.extension().is_some_and(|e| e == "png") {
                    let rel = f.strip_prefix(out).unwrap_or(f);
                    markdown.push_str(&format!("![{}]({})\n", rel.display(), rel.display()));
                }
            }
            markdown.push('\n');
        }
        for s in &report.skipped_figures {
            eprintln!("{name}: figure skipped: {s}");
        }
    }
    std::fs::write(out.join("summary.md"), markdown)?;
    std::fs::write(out.join("summary.txt"), all_text)?;
    if !quiet {
        println!("wrote {}/<case>/results.csv, the figures, and {}", out.display(), out.join("summary.md").display());
    }
    Ok(())
}

/// The run's flight recorder; in the guarded child its instance names go
/// to the record the parent reads.
#[cfg(unix)]
fn guarded_recorder() -> Arc<CallRecorder> {
    mgfmu_master::guard::recorder()
}

#[cfg(not(unix))]
fn guarded_recorder() -> Arc<CallRecorder> {
    Arc::new(CallRecorder::default())
}

#[cfg(unix)]
fn watch(recorder: &Arc<CallRecorder>) -> mgfmu_master::guard::Watch {
    mgfmu_master::guard::watch(recorder)
}

#[cfg(not(unix))]
fn watch(_recorder: &Arc<CallRecorder>) {}
