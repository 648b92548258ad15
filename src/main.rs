//! `mgfmu`: export the FMUs, run the paper's case studies, check FMUs.
//!
//! A thin binary over the workspace's crates: argument parsing and the
//! commands' console output live here, the work in `mgfmu-package`
//! (export), `mgfmu-master` (run, demo), `mgfmu-check` (check); `bench`,
//! `sweep` and the detection Monte Carlo are the research harness.

mod bench;
mod detection_mc;
mod federate;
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
    /// Write a synthetic meshed system of N DGs (the one `mgfmu bench`'s
    /// scale table uses) as a system file for `mgfmu export --system`.
    Generate(GenerateArgs),
    /// Run an SSP system (a .ssp, or a folder with SystemStructure.ssd) with
    /// the Rust master; results.csv, the paper's figures and a summary go to --out.
    Run(RunArgs),
    /// Export the reference FMUs and SSP, run the paper's four case studies and
    /// the two reverse-engineered bias cases into DIR/<case>/ (results.csv, figures, summary) and print the summary table.
    Demo(DemoArgs),
    /// Check FMI 2.0 co-simulation FMUs (any tool's). Exit code: the number
    /// of errors over all files, capped at 255 (warnings do not count).
    Check(CheckArgs),
    /// Print the performance tables (docs/performance.md): master overhead
    /// against FMPy and libcosim, case 3 real-time factor, scale, sweeps.
    Bench(BenchArgs),
    /// Run some components of an SSP system as one HELICS value federate;
    /// the connections to the other components are HELICS publications and
    /// inputs (docs/federation.md).
    Federate(FederateArgs),
    /// Run a grid or Monte Carlo set of scenarios on an SSP system in
    /// parallel; one CSV row per run. The sweep file's format: docs/master.md
    /// ("Sweeps"); an example: scenarios/sweeps/beta-kind-grid.toml.
    Sweep(SweepArgs),
    /// Merge the CSVs of a sweep's shards (`mgfmu sweep --shard K/N`) into
    /// the CSV of the whole sweep, rows in run order.
    #[command(name = "sweep-merge")]
    SweepMerge(SweepMergeArgs),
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
            Command::Generate(args) => generate(args),
            Command::Run(args) => run_system(args),
            Command::Demo(args) => demo(args),
            Command::Check(args) => check(args),
            Command::Bench(args) => bench_tables(args),
            Command::Federate(args) => federate(args),
            Command::Sweep(args) => sweep(args),
            Command::SweepMerge(args) => sweep_merge(args),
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

/// The times and the recorded columns of `run` and `federate`.
#[derive(Args)]
struct ExperimentArgs {
    /// Start time (s); default: scenario, then the SSP's DefaultExperiment.
    #[arg(long)]
    start: Option<f64>,
    /// Stop time (s); default: scenario, then the SSP's DefaultExperiment.
    #[arg(long)]
    stop: Option<f64>,
    /// Macro step (s); default: scenario, then the SSP's osp:FixedStepAlgorithm. In a
    /// federation it is the federate's period: every federate must use the same.
    #[arg(long)]
    step: Option<f64>,
    /// Seconds between result rows (a multiple of the step); default: every step.
    #[arg(long)]
    output_interval: Option<f64>,
    /// Record these variables (globs over `instance.variable`) instead of every output.
    #[arg(long, num_args = 1..)]
    outputs: Vec<String>,
    /// A start value, `instance.variable=value` (repeatable; FMPy's start
    /// values), e.g. `--set plant.fidelity=2`; wins over the scenario's
    /// `[parameters]`.
    #[arg(long = "set", value_name = "INSTANCE.VARIABLE=VALUE", value_parser = mgfmu_master::scenario::parse_set)]
    set: Vec<(String, mgfmu_master::scenario::EventValue)>,
}

impl ExperimentArgs {
    fn options(
        &mut self,
        algorithm: mgfmu_master::AlgorithmKind,
        initial_inputs: mgfmu_master::InitialInputs,
    ) -> mgfmu_master::RunOptions {
        mgfmu_master::RunOptions {
            start: self.start,
            stop: self.stop,
            step: self.step,
            output_interval: self.output_interval,
            algorithm,
            initial_inputs,
            outputs: std::mem::take(&mut self.outputs),
            results: None,
            format: mgfmu_master::output::Format::default(),
            set: std::mem::take(&mut self.set),
            fmu_logging: true,
            memory: None,
        }
    }
}

#[derive(Args)]
struct GenerateArgs {
    /// Number of DGs (at least 1).
    #[arg(long)]
    dgs: usize,
    /// Seed of the random meshed network and line data; the benchmark uses 7.
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// The system file (TOML); default: print it.
    #[arg(long)]
    out: Option<PathBuf>,
}

fn generate(args: GenerateArgs) -> Result<()> {
    anyhow::ensure!(args.dgs >= 1, "--dgs must be at least 1");
    let system = bench::scale_system(args.dgs, args.seed);
    let text = system.to_toml();
    let Some(path) = &args.out else {
        print!("{text}");
        return Ok(());
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    std::fs::write(path, &text).with_context(|| format!("cannot write {}", path.display()))?;
    // Read back as `mgfmu export --system` will.
    System::from_file(path).context("the generated system does not read back (a bug)")?;
    println!(
        "wrote {} ({} DGs, {} buses, {} lines, {} communication edges); export it with `mgfmu export --system {}`",
        path.display(),
        system.electrical.dg.len(),
        system.electrical.buses,
        system.electrical.line.len(),
        system.communication.edges.len(),
        path.display()
    );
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
    #[command(flatten)]
    experiment: ExperimentArgs,
    /// Co-simulation algorithm.
    #[arg(long, default_value = "gauss-seidel", value_parser = run::parse_algorithm)]
    algorithm: mgfmu_master::AlgorithmKind,
    /// `outputs`: exchange outputs to inputs in initialization mode;
    /// `zero`: connected inputs are 0.0 for the first step (FMPy's simulate_ssp).
    #[arg(long, default_value = "outputs", value_parser = run::parse_initial_inputs)]
    initial_inputs: mgfmu_master::InitialInputs,
    /// The result file: results.csv, or results.parquet (columnar, for
    /// pandas, polars and Arrow).
    #[arg(long, default_value = "csv", value_parser = run::parse_format)]
    format: mgfmu_master::output::Format,
    /// No progress bar and no FMU info messages (warnings and errors still show).
    #[arg(long)]
    quiet: bool,
    /// Do not draw the figures.
    #[arg(long)]
    no_plots: bool,
    #[command(flatten)]
    sandbox: SandboxArgs,
}

impl RunArgs {
    /// The master's options; the rest of the arguments say what to run and
    /// where its results go.
    fn options(&mut self) -> mgfmu_master::RunOptions {
        mgfmu_master::RunOptions { format: self.format, ..self.experiment.options(self.algorithm, self.initial_inputs) }
    }
}

fn run_system(mut args: RunArgs) -> Result<()> {
    use mgfmu_master::{guard, scenario::Scenario};
    // FMUs may crash the process: run in a guarded child (crates/master/src/guard.rs).
    if guard::should_supervise() {
        std::process::exit(guard::supervise());
    }
    guard::install_child_handlers();
    let scenario = match &args.scenario {
        Some(s) => Scenario::find(s)?,
        None => Scenario::default(),
    };
    let options = args.options();
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let system_folder = args.system.parent().filter(|_| args.system.is_file()).map(Path::to_path_buf);
    let read: Vec<PathBuf> = std::iter::once(args.system.clone()).chain(system_folder).collect();
    guard::confine_child(args.sandbox.limits(), &read, std::slice::from_ref(&args.out));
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
            report.results.display(),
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
    use mgfmu_master::guard;
    // The same guarded child as `run`: an FMU that crashes ends the demo with
    // the instance, call and time named, and the rows so far kept.
    if guard::should_supervise() {
        std::process::exit(guard::supervise());
    }
    guard::install_child_handlers();
    let binaries = args.binaries.binaries(&Kind::ALL)?;
    match run::demo(&args.out, &binaries, args.quiet, args.stop) {
        Err(e) if guard::interrupted(None).is_some() => {
            eprintln!("error: {e}");
            std::process::exit(guard::EXIT_INTERRUPTED);
        }
        other => other,
    }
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
    /// FMUs checked at once (each in its own confined probes).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Also write a JUnit XML report (one testsuite per FMU, one testcase
    /// per check group) for CI test reporters.
    #[arg(long)]
    junit: Option<PathBuf>,
    #[command(flatten)]
    sandbox: SandboxArgs,
}

/// The confinement of the processes that load FMU binaries (crates/sandbox).
#[derive(Args, Clone)]
struct SandboxArgs {
    /// Load the FMU binaries unconfined: network, every file this user may
    /// write, new programs and processes, no resource limits.
    #[arg(long)]
    no_sandbox: bool,
    /// Address-space limit of a confined process, MiB.
    #[arg(long, value_name = "MIB", default_value_t = mgfmu_check::Limits::DEFAULT_ADDRESS_SPACE >> 20)]
    memory_limit: u64,
    /// CPU-time limit of a confined process, s (check: default the
    /// --timeout; run and sweep: none).
    #[arg(long, value_name = "S")]
    cpu_limit: Option<u64>,
    /// Largest file a confined process may write, MiB.
    #[arg(long, value_name = "MIB", default_value_t = mgfmu_check::Limits::DEFAULT_FILE_SIZE >> 20)]
    file_size_limit: u64,
}

impl SandboxArgs {
    /// The limits, or `None` with --no-sandbox.
    fn limits(&self) -> Option<mgfmu_check::Limits> {
        (!self.no_sandbox).then_some(mgfmu_check::Limits {
            address_space: Some(self.memory_limit << 20),
            cpu_seconds: self.cpu_limit,
            file_size: Some(self.file_size_limit << 20),
        })
    }
}

/// Exits with the checker's code (the number of errors).
fn check(args: CheckArgs) -> Result<()> {
    let options = mgfmu_check::Options {
        run: mgfmu_check::RunSettings { stop: args.stop, step: args.step, preload: args.preload },
        timeout: std::time::Duration::from_secs_f64(args.timeout.max(0.1)),
        sandbox: args.sandbox.limits(),
        jobs: args.jobs.max(1),
        ..Default::default()
    };
    let output = mgfmu_check::Output { json: args.json, junit: args.junit };
    std::process::exit(mgfmu_check::cli(&args.files, &output, &options));
}

#[derive(Args)]
struct BenchArgs {
    /// Scratch folder for FMUs, SSPs and CSVs.
    #[arg(long, default_value = "target/bench")]
    dir: PathBuf,
    /// Only these tables (1 overhead, 2 real-time factor, 3 scale, 4 sweep, 5 output and whole run).
    #[arg(long = "table")]
    tables: Vec<u8>,
    /// Python with fmpy and libcosimpy (default: MGFMU_PYTHON, .venv/bin/python, python3).
    #[arg(long)]
    python: Option<PathBuf>,
    /// Largest generated system of table 3 (of 4, 16, 64, 256, 1024, 10000).
    #[arg(long, default_value_t = 10000)]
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
struct FederateArgs {
    /// The whole system: `.ssp`, a folder holding SystemStructure.ssd, or a `.ssd`.
    system: PathBuf,
    /// The components this federate runs (SSP instance names).
    #[arg(long, num_args = 1.., value_delimiter = ',', required = true)]
    components: Vec<String>,
    /// The federate's name in the federation (unique in it).
    #[arg(long)]
    name: String,
    /// A scenario TOML file or a built-in name; its events for the
    /// components of other federates are left to them.
    #[arg(long)]
    scenario: Option<String>,
    /// results.csv (and summary.txt) of this federate's components go here.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// HELICS core type; the broker must use the same.
    #[arg(long, default_value = "zmq", value_parser = federate::parse_core)]
    core: mgfmu_helics::CoreType,
    /// The broker's address (zmq: `tcp://HOST:PORT`, tcp: `HOST:PORT`); default: the local default port.
    #[arg(long)]
    broker_address: Option<String>,
    /// libhelics (default: $MGFMU_HELICS_LIB, then the `helics` Python package of $MGFMU_PYTHON or python3).
    #[arg(long)]
    helics_lib: Option<PathBuf>,
    /// The longest wait (s) for the broker or a peer federate before giving up with an error.
    #[arg(long, default_value = "30", value_parser = federate::parse_timeout)]
    timeout: std::time::Duration,
    #[command(flatten)]
    experiment: ExperimentArgs,
    /// No progress bar, no FMU info messages, HELICS errors only.
    #[arg(long)]
    quiet: bool,
}

/// A federate that failed leaves at once (see
/// `mgfmu_helics::exit_immediately`): HELICS may still be waiting for a
/// dead peer.
fn federate(args: FederateArgs) -> Result<()> {
    if let Err(e) = federate_inner(args) {
        eprintln!("error: {e:#}");
        mgfmu_helics::exit_immediately(1);
    }
    Ok(())
}

fn federate_inner(mut args: FederateArgs) -> Result<()> {
    let scenario = match &args.scenario {
        Some(s) => mgfmu_master::scenario::Scenario::find(s)?,
        None => mgfmu_master::scenario::Scenario::default(),
    };
    let options = args.experiment.options(mgfmu_master::AlgorithmKind::Jacobi, mgfmu_master::InitialInputs::Outputs);
    federate::federate(federate::FederateJob {
        system: args.system,
        components: args.components,
        name: args.name,
        scenario,
        options,
        out: args.out,
        core: args.core,
        broker_address: args.broker_address,
        helics_lib: args.helics_lib,
        timeout: args.timeout,
        quiet: args.quiet,
    })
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
    #[command(flatten)]
    sandbox: SandboxArgs,
}

fn sweep(args: SweepArgs) -> Result<()> {
    // Confined in a child before anything is read (see confine_sweep).
    if let Some(code) = confine_sweep(&args)? {
        std::process::exit(code);
    }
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

/// Set in the child that runs a confined sweep: its scratch folder.
const SWEEP_CHILD_ENV: &str = "MGFMU_SWEEP_CHILD";

/// The sweep's worker threads load the FMUs, so the process that runs them
/// is confined as a whole (one namespace, filter and Landlock domain for
/// all of them) rather than one child per worker: the threat is an FMU
/// reaching the machine, not one run reaching another run of the same
/// FMUs, and threads keep the sweep's shared, read-once system. This
/// process (the parent) makes a scratch folder, runs itself again in it as
/// the confined child, then reports what the sandbox refused and removes
/// the folder (which the child cannot: it may write only inside it). The
/// child's record (denials, and the crash handlers' instance, call and
/// time of a worker that crashed) is in that folder too.
/// `Ok(None)`: this is the child, or --no-sandbox; go on and run here.
fn confine_sweep(args: &SweepArgs) -> Result<Option<i32>> {
    let Some(limits) = args.sandbox.limits() else {
        eprintln!("sandbox: off (--no-sandbox): the FMU binaries run with every right of this user");
        return Ok(None);
    };
    if let Some(scratch) = std::env::var_os(SWEEP_CHILD_ENV).map(PathBuf::from) {
        // A worker that crashes inside an FMU leaves its thread's instance,
        // call and time in the record (each worker watches its own run).
        mgfmu_master::guard::install_crash_handlers_with_record(&scratch.join("record"));
        let log = std::fs::OpenOptions::new().append(true).open(scratch.join("record"))?;
        mgfmu_master::choose_clock_source();
        let mut policy = mgfmu_sandbox::Policy::new(limits).with_python_environment();
        policy.read.extend([args.system.clone(), args.sweep.clone()]);
        policy.read.extend(args.system.parent().filter(|_| args.system.is_file()).map(Path::to_path_buf));
        policy.write.push(scratch);
        // The results CSV, created empty by the parent.
        policy.write.push(args.out.clone());
        use std::os::fd::AsRawFd;
        mgfmu_sandbox::log_denials_to(log.as_raw_fd());
        // Open for the life of the process: the supervisor writes to it.
        std::mem::forget(log);
        for line in mgfmu_sandbox::apply(&policy).missing_lines() {
            eprintln!("{line}");
        }
        return Ok(None);
    }
    let scratch =
        tempfile::Builder::new().prefix("mgfmu-sweep-").tempdir().context("cannot create a scratch folder")?;
    let record = scratch.path().join("record");
    std::fs::File::create(&record).with_context(|| format!("cannot create {}", record.display()))?;
    std::fs::File::create(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let status = std::process::Command::new(std::env::current_exe().context("cannot find this program")?)
        .args(std::env::args_os().skip(1))
        .env(SWEEP_CHILD_ENV, scratch.path())
        .env("TMPDIR", scratch.path())
        .status()
        .context("cannot start the confined sweep")?;
    // What the sandbox refused; where a crashed worker was.
    let code = mgfmu_master::guard::report_child_exit(status, &record, "sweep");
    Ok(Some(code))
}

#[derive(Args)]
struct SweepMergeArgs {
    /// The shards' CSVs, in any order.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// The merged CSV.
    #[arg(long)]
    out: PathBuf,
    /// The sweep file: every one of its runs must be in a shard.
    #[arg(long)]
    sweep: Option<PathBuf>,
}

fn sweep_merge(args: SweepMergeArgs) -> Result<()> {
    let expected = match &args.sweep {
        Some(f) => Some(bench::sweep::SweepFile::from_file(f)?.runs().len()),
        None => None,
    };
    let mut shards = Vec::new();
    for p in &args.shards {
        let text = std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
        shards.push((p.display().to_string(), text));
    }
    let merged = bench::sweep::merge_shards(&shards, expected)?;
    std::fs::write(&args.out, &merged).with_context(|| format!("cannot write {}", args.out.display()))?;
    println!("{} runs from {} shard(s); wrote {}", merged.lines().count() - 1, shards.len(), args.out.display());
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
    /// The phasor plant's largest RK4 substep `solver.h_max_phasor` (s);
    /// the plant's default (1 ms) when absent.
    #[arg(long = "phasor-substep")]
    phasor_substep: Option<f64>,
    /// Load the system an earlier run exported into --dir instead of
    /// exporting it again (to profile load + init alone).
    #[arg(long = "reuse-export")]
    reuse_export: bool,
    /// Only export the system into --dir (table 3 times it in a process of
    /// its own, as `mgfmu export` runs).
    #[arg(long = "export-only")]
    export_only: bool,
}

fn bench_scale(args: BenchScaleArgs) -> Result<()> {
    let run = bench::ScaleRun {
        n: args.n,
        stop: args.stop,
        step: args.step,
        phasor_substep: args.phasor_substep,
        reuse_export: args.reuse_export,
        export_only: args.export_only,
    };
    println!("{}", bench::scale_child(&run, &args.dir, args.lib_dir.as_deref())?);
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
