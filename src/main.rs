//! `mgfmu`: export the FMUs, run the paper's case studies, check FMUs.
//!
//! A thin binary over the workspace's crates: argument parsing and the
//! commands' console output live here, the work in `mgfmu-package`
//! (export), `mgfmu-master` (run, demo), `mgfmu-check` (check); `bench`,
//! `sweep` and the detection Monte Carlo are the research harness.

mod bench;
mod detection_mc;
mod plot;
mod run;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use mgfmu_package::{Binaries, Platforms};
use mgfmu_system::{Kind, System};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Parser)]
#[command(name = "mgfmu", version, about = "Cyber-resilient microgrid control as FMI 2.0 co-simulation FMUs")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The subcommands; each has its arguments and its function below, in
/// this order. A variant's doc comment is its help.
#[derive(Subcommand)]
enum Command {
    /// Write the FMUs of a system (default: the embedded reference system) into a folder.
    Export(ExportArgs),
    /// Spectral quantities of the communication graph and the steady-state
    /// bounds eps_w, eps_P of the paper's Theorems 1 and 2.
    Bounds(BoundsArgs),
    /// Write the generated modelDescription.xml of each model into a folder.
    Xml(XmlArgs),
    /// Run an SSP system (a .ssp, or a folder with SystemStructure.ssd) with
    /// the Rust master; results.csv, the paper's figures and a summary go to --out.
    Run(RunArgs),
    /// Export the reference FMUs and SSP, run the paper's four case studies
    /// into DIR/<case>/ (results.csv, figures, summary) and print the summary table.
    Demo(DemoArgs),
    /// Check FMI 2.0 co-simulation FMUs (any tool's). Exit code: the number
    /// of errors over all files, capped at 255 (warnings do not count).
    Check(CheckArgs),
    /// Print the performance tables (docs/performance.md): master overhead
    /// against FMPy and libcosim, case 3 real-time factor, scale, sweeps.
    Bench(BenchArgs),
    /// Run a grid or Monte Carlo set of scenarios on an SSP system in
    /// parallel; one CSV row per run (see src/bench/sweep.rs for the file).
    Sweep(SweepArgs),
    /// Internal: one size of `mgfmu bench` table 3, in a child process.
    #[command(name = "__bench-scale", hide = true)]
    BenchScale(BenchScaleArgs),
    /// The detection Monte Carlo of docs/detection.md: random attacks on
    /// the reference system, in-process, with measurement and channel noise.
    #[command(name = "detection-mc")]
    DetectionMc(DetectionMcArgs),
    /// Internal: one probe of `mgfmu check`, run in a child process.
    #[command(name = "__check-probe", hide = true)]
    CheckProbe(CheckProbeArgs),
}

impl Command {
    fn run(self) -> Result<()> {
        match self {
            Command::Export(args) => export(args),
            Command::Bounds(args) => bounds(args),
            Command::Xml(args) => xml(args),
            Command::Run(args) => run_system(args),
            Command::Demo(args) => demo(args),
            Command::Check(args) => check(args),
            Command::Bench(args) => bench_tables(args),
            Command::Sweep(args) => sweep(args),
            Command::BenchScale(args) => bench_scale(args),
            Command::DetectionMc(args) => detection_monte_carlo(args),
            Command::CheckProbe(args) => check_probe(args),
        }
    }
}

/// Errors are printed as a cause chain, without a backtrace even when
/// RUST_BACKTRACE is set: they are the user's input problems, not bugs.
fn main() -> std::process::ExitCode {
    match Cli::parse().command.run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn parse_kind(s: &str) -> Result<Kind, String> {
    Kind::from_name(s).ok_or_else(|| format!("unknown model `{s}` (expected attack, controller or plant)"))
}

fn load_system(path: Option<&Path>) -> Result<System> {
    Ok(match path {
        Some(p) => System::from_file(p)?,
        None => System::reference(),
    })
}

fn kinds_or_all(kinds: Vec<Kind>) -> Vec<Kind> {
    if kinds.is_empty() {
        Kind::ALL.to_vec()
    } else {
        kinds
    }
}

#[derive(Args)]
struct ExportArgs {
    /// System file (TOML); default: the paper's reference system.
    #[arg(long)]
    system: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "fmus")]
    out: PathBuf,
    /// Only these models (attack, controller, plant); default: all.
    #[arg(long = "kind", value_parser = parse_kind)]
    kinds: Vec<Kind>,
    #[command(flatten)]
    binaries: BinariesArgs,
}

/// Where the FMU binaries come from.
#[derive(Args)]
struct BinariesArgs {
    /// `linux64,win64,darwin64` (any of them): the release builds of
    /// `scripts/build-fmus`; `host`: this machine's binaries beside this
    /// program, for development. Default: all three, or host with --lib-dir
    /// or $MGFMU_LIB_DIR.
    #[arg(long, value_parser = parse_platforms)]
    platforms: Option<Platforms>,
    /// Folder of this machine's FMU binaries (implies --platforms host;
    /// default: beside this program).
    #[arg(long = "lib-dir")]
    lib_dir: Option<PathBuf>,
    /// The cargo target folder holding the builds of --platforms
    /// (default: the one this program was built into, or ./target).
    #[arg(long = "target-dir")]
    target_dir: Option<PathBuf>,
}

fn parse_platforms(s: &str) -> Result<Platforms, String> {
    Platforms::parse(s).map_err(|e| e.to_string())
}

impl BinariesArgs {
    fn platforms(&self) -> Result<Platforms> {
        match (&self.platforms, &self.lib_dir) {
            (Some(Platforms::Built(_)), Some(dir)) => anyhow::bail!(
                "--lib-dir {} holds this machine's binaries, so it goes with --platforms host; the builds of other \
                 platforms are found with --target-dir",
                dir.display()
            ),
            (Some(p), _) => Ok(p.clone()),
            (None, Some(_)) => Ok(Platforms::Host),
            (None, None) if std::env::var_os("MGFMU_LIB_DIR").is_some() => Ok(Platforms::Host),
            (None, None) => Ok(Platforms::all()),
        }
    }

    fn binaries(&self, kinds: &[Kind]) -> Result<Binaries> {
        let platforms = self.platforms()?;
        Ok(Binaries::of_platforms(kinds, &platforms, self.lib_dir.as_deref(), self.target_dir.as_deref())?)
    }
}

fn export(args: ExportArgs) -> Result<()> {
    let system = load_system(args.system.as_deref())?;
    let start = Instant::now();
    let kinds = kinds_or_all(args.kinds);
    let binaries = args.binaries.binaries(&kinds)?;
    let (written, ssp) = mgfmu_package::export_with_ssp(&system, &kinds, &binaries, &args.out)?;
    for path in &written {
        let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        println!("wrote {} ({:.1} kB)", path.display(), size as f64 / 1e3);
    }
    if let Some(ssp) = ssp {
        println!("wrote {} (the system as SSP 1.0)", ssp.display());
    }
    println!("exported {} FMU(s) of system `{}` in {:.2} s", written.len(), system.name, start.elapsed().as_secs_f64());
    Ok(())
}

#[derive(Args)]
struct BoundsArgs {
    #[arg(long)]
    system: Option<PathBuf>,
    /// Coupling gain beta between Sigma and the auxiliary layer Pi.
    #[arg(long)]
    beta: f64,
    /// Bound D_w on ||d_omega|| (rad/s).
    #[arg(long = "d-omega")]
    d_omega: f64,
    /// Bound D_P on ||d_P|| (rad/s, droop-scaled power).
    #[arg(long = "d-p")]
    d_p: f64,
}

fn bounds(args: BoundsArgs) -> Result<()> {
    let system = load_system(args.system.as_deref())?;
    let bounds = mgfmu_controller::bounds(system.n_dg(), &system.communication, args.beta, args.d_omega, args.d_p)?;
    println!("{bounds}");
    Ok(())
}

#[derive(Args)]
struct XmlArgs {
    #[arg(long)]
    system: Option<PathBuf>,
    #[arg(long, default_value = "modelDescription")]
    out: PathBuf,
    #[arg(long = "kind", value_parser = parse_kind)]
    kinds: Vec<Kind>,
}

fn xml(args: XmlArgs) -> Result<()> {
    let system = load_system(args.system.as_deref())?;
    let out = args.out;
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    for (name, text) in mgfmu_package::model_descriptions(&system, &kinds_or_all(args.kinds))? {
        let path = out.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

#[derive(Args)]
struct RunArgs {
    /// The system: `.ssp`, a folder holding SystemStructure.ssd, or a `.ssd`.
    system: PathBuf,
    /// A scenario TOML file, or a built-in name (case1-no-aux, case2-aux,
    /// case3-load-steps, case4-detection).
    #[arg(long)]
    scenario: Option<String>,
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Start time (s); default: scenario, then the SSP's DefaultExperiment.
    #[arg(long)]
    start: Option<f64>,
    /// Stop time (s); default: scenario, then the SSP's DefaultExperiment.
    #[arg(long)]
    stop: Option<f64>,
    /// Macro step (s); default: scenario, then the SSP's osp:FixedStepAlgorithm.
    #[arg(long)]
    step: Option<f64>,
    /// Co-simulation algorithm.
    #[arg(long, default_value = "gauss-seidel", value_parser = run::parse_algorithm)]
    algorithm: mgfmu_master::AlgorithmKind,
    /// `outputs`: exchange outputs to inputs in initialization mode;
    /// `zero`: connected inputs are 0.0 for the first step (FMPy's simulate_ssp).
    #[arg(long, default_value = "outputs", value_parser = run::parse_initial_inputs)]
    initial_inputs: mgfmu_master::InitialInputs,
    /// Seconds between CSV rows (a multiple of the step); default: every step.
    #[arg(long)]
    output_interval: Option<f64>,
    /// Record these variables (globs over `instance.variable`) instead of every output.
    #[arg(long, num_args = 1..)]
    outputs: Vec<String>,
    /// No progress bar and no FMU info messages (warnings and errors still show).
    #[arg(long)]
    quiet: bool,
    /// Do not draw the figures.
    #[arg(long)]
    no_plots: bool,
}

impl RunArgs {
    /// The master's options; the rest of the arguments say what to run and
    /// where its results go.
    fn options(&mut self) -> mgfmu_master::RunOptions {
        mgfmu_master::RunOptions {
            start: self.start,
            stop: self.stop,
            step: self.step,
            output_interval: self.output_interval,
            algorithm: self.algorithm,
            initial_inputs: self.initial_inputs,
            outputs: std::mem::take(&mut self.outputs),
            csv: None,
            fmu_logging: true,
        }
    }
}

fn run_system(mut args: RunArgs) -> Result<()> {
    use mgfmu_master::{guard, scenario::Scenario};
    // FMUs may crash the process: run in a guarded child (src/master/guard.rs).
    if guard::should_supervise() {
        std::process::exit(guard::supervise());
    }
    guard::install_child_handlers();
    let scenario = match &args.scenario {
        Some(s) => Scenario::find(s)?,
        None => Scenario::default(),
    };
    let options = args.options();
    let report = match run::run_into(&args.system, &scenario, options, &args.out, !args.no_plots, args.quiet) {
        Ok(r) => r,
        Err(e) if guard::interrupted(None).is_some() => {
            eprintln!("error: {}", run::explain(&e));
            std::process::exit(guard::EXIT_INTERRUPTED);
        }
        Err(e) => return Err(anyhow::anyhow!(run::explain(&e))),
    };
    if let Some((_, text)) = &report.summary {
        println!("{text}");
    } else if !args.quiet {
        print!("{}", run::run_stats_line(&report.outcome));
    }
    if !args.quiet {
        println!(
            "wrote {} ({} rows) and {} figure file(s) in {}",
            report.csv.display(),
            report.outcome.stats.rows,
            report.figures.len(),
            args.out.display()
        );
    }
    Ok(())
}

#[derive(Args)]
struct DemoArgs {
    #[arg(long, default_value = "out")]
    out: PathBuf,
    #[command(flatten)]
    binaries: BinariesArgs,
    /// Stop every case early (s), for a quick look.
    #[arg(long)]
    stop: Option<f64>,
    #[arg(long)]
    quiet: bool,
}

fn demo(args: DemoArgs) -> Result<()> {
    let binaries = args.binaries.binaries(&Kind::ALL)?;
    run::demo(&args.out, &binaries, args.quiet, args.stop)
}

#[derive(Args)]
struct CheckArgs {
    /// The .fmu files.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Machine-readable report (JSON) on stdout.
    #[arg(long)]
    json: bool,
    /// Stop time of the run (default: DefaultExperiment stopTime).
    #[arg(long)]
    stop: Option<f64>,
    /// Communication step size (default: DefaultExperiment stepSize).
    #[arg(long)]
    step: Option<f64>,
    /// Seconds each probe of the binary may take before it counts as hung.
    #[arg(long, default_value_t = 60.0)]
    timeout: f64,
    /// Shared library to load (RTLD_GLOBAL) before the FMU binary, e.g.
    /// libpython for pythonfmu FMUs; repeatable.
    #[arg(long)]
    preload: Vec<PathBuf>,
}

/// Exits with the checker's code (the number of errors).
fn check(args: CheckArgs) -> Result<()> {
    let options = mgfmu_check::Options {
        run: mgfmu_check::RunSettings { stop: args.stop, step: args.step, preload: args.preload },
        timeout: std::time::Duration::from_secs_f64(args.timeout.max(0.1)),
        ..Default::default()
    };
    std::process::exit(mgfmu_check::cli(&args.files, args.json, &options));
}

#[derive(Args)]
struct BenchArgs {
    /// Scratch folder for FMUs, SSPs and CSVs.
    #[arg(long, default_value = "target/bench")]
    dir: PathBuf,
    /// Only these tables (1 overhead, 2 real-time factor, 3 scale, 4 sweep).
    #[arg(long = "table")]
    tables: Vec<u8>,
    /// Python with fmpy and libcosimpy (default: MGFMU_PYTHON, .venv/bin/python, python3).
    #[arg(long)]
    python: Option<PathBuf>,
    /// Largest generated system of table 3.
    #[arg(long, default_value_t = 1024)]
    max_dg: usize,
    /// Also write the tables (markdown) to this file.
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Folder of the FMU binaries (default: beside this program).
    #[arg(long = "lib-dir")]
    lib_dir: Option<PathBuf>,
}

fn bench_tables(args: BenchArgs) -> Result<()> {
    let BenchArgs { dir, tables, python, max_dg, markdown, lib_dir } = args;
    let text = bench::run(&bench::BenchOptions { dir, python, lib_dir, tables, max_dg })?;
    if let Some(path) = markdown {
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

#[derive(Args)]
struct SweepArgs {
    /// The system (.ssp).
    system: PathBuf,
    /// The sweep file (TOML).
    #[arg(long)]
    sweep: PathBuf,
    /// Output CSV.
    #[arg(long, default_value = "sweep.csv")]
    out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Only the runs of shard K of N (run number = K-1 mod N).
    #[arg(long, value_parser = bench::sweep::parse_shard)]
    shard: Option<(usize, usize)>,
    #[arg(long)]
    quiet: bool,
}

fn sweep(args: SweepArgs) -> Result<()> {
    let file = bench::sweep::SweepFile::from_file(&args.sweep)?;
    let in_shard = |index| args.shard.is_none_or(|s| bench::sweep::in_shard(index, s));
    let specs: Vec<_> = file.runs().into_iter().filter(|r| in_shard(r.index)).collect();
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let out = &args.out;
    let mut csv = std::io::BufWriter::new(
        std::fs::File::create(out).with_context(|| format!("cannot create {}", out.display()))?,
    );
    let o = bench::sweep::run_sweep(&args.system, &file, &specs, threads, &mut csv, !args.quiet)?;
    println!(
        "{} runs ({} failed) on {} threads in {:.2} s ({:.1} runs/s); wrote {}",
        o.runs,
        o.failed,
        o.threads,
        o.wall_s,
        o.runs as f64 / o.wall_s,
        out.display()
    );
    Ok(())
}

#[derive(Args)]
struct BenchScaleArgs {
    #[arg(long)]
    n: usize,
    #[arg(long)]
    stop: f64,
    #[arg(long)]
    step: f64,
    #[arg(long)]
    dir: PathBuf,
    #[arg(long = "lib-dir")]
    lib_dir: Option<PathBuf>,
}

fn bench_scale(args: BenchScaleArgs) -> Result<()> {
    println!("{}", bench::scale_child(args.n, args.stop, args.step, &args.dir, args.lib_dir.as_deref())?);
    Ok(())
}

#[derive(Args)]
struct DetectionMcArgs {
    /// Runs of the paper's threat model (Sigma attacked).
    #[arg(long, default_value_t = 1000)]
    runs: usize,
    /// Simulated seconds per run.
    #[arg(long, default_value_t = 20.0)]
    horizon: f64,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    threads: usize,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Pairs of the evasion experiment (Sigma and Pi corrupted, and its control).
    #[arg(long, default_value_t = 60)]
    evasion: usize,
    /// Bound of the uniform measurement noise on omega and m_P P (rad/s).
    #[arg(long = "sensor-noise", default_value_t = 0.05)]
    sensor_noise: f64,
    /// Bound of the Sigma channel noise on every sender (rad/s).
    #[arg(long = "channel-noise", default_value_t = 0.02)]
    channel_noise: f64,
    /// One line per run.
    #[arg(long)]
    csv: Option<PathBuf>,
}

fn detection_monte_carlo(args: DetectionMcArgs) -> Result<()> {
    let config = detection_mc::Config {
        runs: args.runs,
        horizon: args.horizon,
        threads: args.threads,
        seed: args.seed,
        evasion_runs: args.evasion,
        sensor_noise_omega: args.sensor_noise,
        sensor_noise_mp_p: args.sensor_noise,
        channel_noise: args.channel_noise,
        ..Default::default()
    };
    print!("{}", detection_mc::cli(&config, args.csv.as_deref())?);
    Ok(())
}

#[derive(Args)]
struct CheckProbeArgs {
    probe: String,
    dir: PathBuf,
    #[arg(long)]
    stop: Option<f64>,
    #[arg(long)]
    step: Option<f64>,
    #[arg(long)]
    preload: Vec<PathBuf>,
}

/// Exits with the probe's code.
fn check_probe(args: CheckProbeArgs) -> Result<()> {
    let settings = mgfmu_check::RunSettings { stop: args.stop, step: args.step, preload: args.preload };
    std::process::exit(mgfmu_check::probe::child_main(&args.probe, &args.dir, settings));
}
