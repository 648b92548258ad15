//! `mgfmu run` and `mgfmu demo`: progress, FMU messages, results, plots
//! and the summary. main.rs only parses the arguments.

use super::algorithm::{Algorithm, Hooks, InitialInputs};
use super::log::FmuMessage;
use super::scenario::Scenario;
use super::{plot, reference, summary, MasterError, Outcome, RunOptions};
use crate::models::Kind;
use crate::package;
use crate::system::System;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

pub fn parse_algorithm(s: &str) -> Result<Algorithm, String> {
    Algorithm::from_name(s).ok_or_else(|| format!("unknown algorithm `{s}` (gauss-seidel or jacobi)"))
}

pub fn parse_initial_inputs(s: &str) -> Result<InitialInputs, String> {
    match s {
        "outputs" => Ok(InitialInputs::Outputs),
        "zero" => Ok(InitialInputs::Zero),
        _ => Err(format!("unknown initial inputs `{s}` (outputs or zero)")),
    }
}

/// Progress bar (only for runs longer than a second) and FMU messages,
/// printed with the instance name.
pub struct Console {
    quiet: bool,
    label: String,
    started: Instant,
    start: f64,
    stop: f64,
    bar: Option<ProgressBar>,
}

impl Console {
    pub fn new(label: &str, start: f64, stop: f64, quiet: bool) -> Console {
        Console { quiet, label: label.to_string(), started: Instant::now(), start, stop, bar: None }
    }

    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

impl Hooks for Console {
    fn message(&mut self, m: &FmuMessage) {
        // Errors and warnings always; the FMUs' info messages unless --quiet.
        if self.quiet && m.level > log::Level::Warn {
            return;
        }
        let line = m.to_string();
        match &self.bar {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    fn progress(&mut self, t: f64) {
        if self.quiet {
            return;
        }
        const SCALE: f64 = 1000.0;
        if self.bar.is_none() && self.started.elapsed() > Duration::from_secs(1) {
            let bar = ProgressBar::new(((self.stop - self.start) * SCALE) as u64);
            let style = ProgressStyle::with_template("{prefix} [{bar:40}] {msg} ({elapsed}, eta {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            bar.set_style(style);
            bar.set_prefix(self.label.clone());
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(((t - self.start) * SCALE) as u64);
            bar.set_message(format!("t = {t:.2} s"));
        }
    }
}

/// What `mgfmu run` writes into its folder.
pub struct RunReport {
    pub outcome: Outcome,
    pub csv: PathBuf,
    pub figures: Vec<PathBuf>,
    pub skipped_figures: Vec<String>,
    pub summary: Option<(Vec<summary::CheckResult>, String)>,
}

/// Run a system with a scenario into `out` (results.csv, figures, summary.txt).
pub fn run_into(system: &Path, scenario: &Scenario, mut opts: RunOptions, out: &Path, plots: bool, quiet: bool) -> Result<RunReport, MasterError> {
    let csv = out.join("results.csv");
    opts.csv = Some(csv.clone());
    let label = if scenario.name.is_empty() { "run".to_string() } else { scenario.name.clone() };
    let checked = super::system::load(system)?;
    let settings = super::settings(&checked, scenario, &opts)?;
    let mut console = Console::new(&label, settings.start, settings.stop, quiet);
    let result = super::run_checked(&checked, scenario, &opts, &mut console);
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
        std::fs::write(&path, &text).map_err(|source| {
            MasterError::Observer(super::observer::ObserverError::Io { path: path.display().to_string(), source })
        })?;
        Some((results, text))
    };
    Ok(RunReport { outcome, csv, figures, skipped_figures, summary })
}

pub fn run_stats_line(o: &Outcome) -> String {
    let s = &o.stats;
    format!(
        "  {} macro steps of {} s ({}), {} rows; wall {:.2} s, in fmi2DoStep {:.2} s, master overhead {:.1} us/step\n",
        s.steps,
        o.settings.step,
        o.settings.algorithm.name(),
        s.rows,
        s.wall.as_secs_f64(),
        s.in_do_step.as_secs_f64(),
        s.master_overhead_per_step().as_secs_f64() * 1e6
    )
}

/// The message for a failed run: what failed, and where the rows are.
pub fn explain(e: &MasterError) -> String {
    match e {
        MasterError::Failed { failure, csv: Some(csv) } => {
            format!("{}\nthe rows up to the last completed step are in {}", failure, csv.display())
        }
        other => other.to_string(),
    }
}

/// `mgfmu export` also writes the reference system as an SSP when all
/// three FMUs were exported.
pub fn write_reference_ssp_if_complete(system: &System, kinds: &[Kind], dir: &Path) -> Result<Option<PathBuf>, package::PackageError> {
    if Kind::ALL.iter().all(|k| kinds.contains(k)) {
        reference::write_ssp(system, dir).map(Some)
    } else {
        Ok(None)
    }
}

/// `mgfmu demo`: export the reference FMUs and SSP into `out/fmus`, run
/// the four cases into `out/<case>/`, print and write the summary table.
pub fn demo(out: &Path, library: Option<&Path>, quiet: bool, stop: Option<f64>) -> anyhow::Result<()> {
    let system = System::reference();
    let library = package::find_library(library)?;
    let fmus = out.join("fmus");
    let written = package::export(&system, &Kind::ALL, &library, &fmus)?;
    let ssp = reference::write_ssp(&system, &fmus)?;
    if !quiet {
        for p in &written {
            println!("wrote {}", p.display());
        }
        println!("wrote {}", ssp.display());
    }
    let mut markdown = String::from("# mgfmu demo: the paper's four case studies\n\n");
    let mut all_text = String::new();
    for (name, _) in super::scenario::BUILT_IN {
        let scenario = Scenario::built_in(name).ok_or_else(|| anyhow::anyhow!("built-in scenario {name} is missing"))?;
        let dir = out.join(name);
        let opts = RunOptions { stop, ..Default::default() };
        let report = run_into(&ssp, &scenario, opts, &dir, true, quiet).map_err(|e| anyhow::anyhow!("{name}: {}", explain(&e)))?;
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
