//! `mgfmu check FILE.fmu`: an FMI 2.0 co-simulation compliance checker for
//! any FMU, ours or another tool's.
//!
//! * `archive`: entry names, sizes, modelDescription.xml at the root, the
//!   binary named after the modelIdentifier (FMI 2.0 section 2.3), unpacked
//!   with `mgfmu-import`'s hardened unpacker.
//! * `md`: the rules of sections 2.2.1 to 2.2.9 and 4.3.1 over the model
//!   description that [`mgfmu_fmi2::strict::read`] read (the reader
//!   reports the schema-level problems itself).
//! * `platforms`: every platform folder's binary read as a file: format,
//!   bits, processor, shared library, the required functions exported.
//! * `binary`: exported functions, platform and version, GUID, logger,
//!   memory callbacks (section 2.1).
//! * `run`: initialization, reading every variable, stepping, reset, FMU
//!   state, illegal call sequences (sections 2.1.6 to 2.1.8, 4.2), through
//!   `mgfmu-import`'s [`Instance`](mgfmu_import::Instance).
//! * [`probe`]: everything that calls the binary runs in a child process
//!   (the probe executable, normally `mgfmu`, with a hidden subcommand), so
//!   a crash or hang is a finding.
//! * the probes run confined ([`mgfmu_sandbox`]): no network, writes only
//!   to a scratch folder, no programs or processes, resource limits; a
//!   refused call is an error under rule `mgfmu sandbox`.
//! * `report`: findings, text, JSON and JUnit XML output; the exit code is
//!   the number of errors, capped at 255.

mod archive;
mod binary;
mod md;
mod me;
mod platforms;
pub mod probe;
mod report;
mod run;

pub use mgfmu_fmi2::{Finding, Severity};
pub use mgfmu_sandbox::Limits;
pub use probe::{RunSettings, COMMAND as PROBE_COMMAND};
pub(crate) use report::Report;

use mgfmu_fmi2::md::Capabilities;
use mgfmu_sandbox::Policy;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How to check.
#[derive(Debug, Clone)]
pub struct Options {
    pub run: RunSettings,
    /// Per probe child.
    pub timeout: Duration,
    /// The executable that understands [`PROBE_COMMAND`] (normally `mgfmu`
    /// itself); `None` skips every check that loads the binary.
    pub probe_exe: Option<PathBuf>,
    /// The resource limits of the confined probes; `None` runs them
    /// unconfined (`--no-sandbox`). The CPU-time limit, when not set, is
    /// the timeout's (a probe that spins is stopped by both).
    pub sandbox: Option<Limits>,
    /// FMUs checked at once, each in its own probes.
    pub jobs: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            run: RunSettings::default(),
            timeout: Duration::from_secs(60),
            probe_exe: std::env::current_exe().ok(),
            sandbox: Some(Limits::with_cpu(None)),
            jobs: 1,
        }
    }
}

/// The confinement of one FMU's probes: they read the unpacked FMU, the
/// preloaded libraries with their installations and an embedded Python's
/// installation, and write only their scratch folder.
fn probe_policy(limits: &Limits, root: &Path, scratch: &Path, options: &Options) -> Policy {
    let mut limits = *limits;
    limits.cpu_seconds = limits.cpu_seconds.or(Some(options.timeout.as_secs() + 1));
    let mut policy = Policy::new(limits).with_python_environment().with_libraries(&options.run.preload);
    policy.read.push(root.to_path_buf());
    policy.write.push(scratch.to_path_buf());
    policy
}

/// Defects already reported that the probes would only report again:
/// "one defect, one error". A probe that depends on one is skipped, and
/// says which.
struct Defects {
    /// Why the run's start, stop and step are unusable (every probe that
    /// runs the experiment would fail on them).
    times: Option<String>,
}

impl Defects {
    fn of(md: &mgfmu_fmi2::ModelDescription, settings: &RunSettings) -> Defects {
        Defects { times: run::unusable_times(md, settings) }
    }

    /// Why probe `name` must not run, if it must not.
    fn blocks(&self, name: &str) -> Option<String> {
        let runs_the_experiment = name == "run" || name == "state" || name == "me" || name.starts_with("illegal:");
        self.times.clone().filter(|_| runs_the_experiment)
    }
}

/// Check one FMU.
fn check_fmu(path: &Path, options: &Options) -> Report {
    let mut report = Report::new(path.display().to_string());
    let Some(unpacked) = archive::unpack(path, &mut report) else {
        report.close_group("archive");
        return report;
    };
    report.close_group("archive");
    let Some(bytes) = unpacked.model_description.as_deref() else { return report };
    if let Err(why) = mgfmu_import::archive::refuse_dtd(bytes) {
        report.error("FMI2 2.2", "modelDescription.xml", why);
        report.skip("model description, binary and run checks: the XML declares a DTD");
        report.close_group("model description");
        return report;
    }
    let (md, map) = mgfmu_fmi2::strict::read(bytes, &mut report.findings);
    report.checked("model description");
    md::check(&md, &map, &mut report.findings);
    let defects = Defects::of(&md, &options.run);
    report.close_group("model description");
    if !map.complete {
        report.skip("binary and run checks: the model description could not be read to its end");
        return report;
    }
    let binary = archive::check_binaries(&unpacked, &md, options.probe_exe.is_some(), &mut report);
    report.close_group("archive");
    let (Some(_), Some(exe)) = (binary, options.probe_exe.as_deref()) else {
        report.skip("binary and run checks: no loadable binary for this platform or no probe executable");
        return report;
    };
    let root = unpacked.root();
    let scratch = match options.sandbox.as_ref().map(|_| tempfile::Builder::new().prefix("mgfmu-probe-").tempdir()) {
        None => None,
        Some(Ok(d)) => Some(d),
        Some(Err(e)) => {
            report.error(probe::SANDBOX_RULE, "scratch folder", format!("cannot create one, probes not run: {e}"));
            return report;
        }
    };
    let policy = options.sandbox.as_ref().zip(scratch.as_ref()).map(|(l, d)| probe_policy(l, root, d.path(), options));
    let env = probe::ProbeEnv {
        exe,
        root,
        settings: &options.run,
        timeout: options.timeout,
        sandbox: policy.as_ref().zip(scratch.as_ref().map(|d| d.path())),
    };
    let probe = |name: &str, report: &mut Report| match defects.blocks(name) {
        Some(why) => report.skip_group(name, &why),
        None => {
            probe::run_child(&env, name, report);
            report.close_group(name);
        }
    };
    probe("binary", &mut report);
    probe("run", &mut report);
    if md.co_simulation.as_ref().is_some_and(|k| k.can_get_and_set_fmu_state()) {
        probe("state", &mut report);
    } else {
        report.skip("FMU state: canGetAndSetFMUstate is not declared");
    }
    if md.model_exchange.is_some() {
        probe("me", &mut report);
    }
    for (name, _, _) in run::ILLEGAL {
        probe(&format!("illegal:{name}"), &mut report);
    }
    report
}

/// Check each file, `jobs` at a time; the reports in the order of `files`.
pub(crate) fn check_all(files: &[PathBuf], options: &Options) -> Vec<Report> {
    let jobs = options.jobs.clamp(1, files.len().max(1));
    if jobs == 1 {
        return files.iter().map(|f| check_fmu(f, options)).collect();
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done: std::sync::Mutex<Vec<(usize, Report)>> = std::sync::Mutex::new(Vec::with_capacity(files.len()));
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some(file) = files.get(k) else { break };
                let report = check_fmu(file, options);
                done.lock().unwrap_or_else(|e| e.into_inner()).push((k, report));
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_else(|e| e.into_inner());
    done.sort_by_key(|(k, _)| *k);
    done.into_iter().map(|(_, r)| r).collect()
}

/// How `mgfmu check` prints its reports.
#[derive(Debug, Clone, Default)]
pub struct Output {
    /// JSON on stdout instead of text.
    pub json: bool,
    /// Also write a JUnit XML report here.
    pub junit: Option<PathBuf>,
}

/// `mgfmu check`: check each file, print the reports, return the exit code.
pub fn cli(files: &[PathBuf], output: &Output, options: &Options) -> i32 {
    let reports = check_all(files, options);
    // Once for the whole run: which protection the kernel did not allow.
    let mut missing: Vec<&String> = reports.iter().flat_map(|r| &r.sandbox_missing).collect();
    missing.sort();
    missing.dedup();
    for line in missing {
        eprintln!("{line}");
    }
    if options.sandbox.is_none() {
        eprintln!("sandbox: off (--no-sandbox): the FMU binaries ran with every right of this user");
    }
    if output.json {
        println!("{}", report::json(&reports));
    } else {
        for r in &reports {
            print!("{}", r.text());
        }
    }
    if let Some(path) = &output.junit {
        if let Err(e) = std::fs::write(path, report::junit(&reports)) {
            eprintln!("error: cannot write the JUnit report {}: {e}", path.display());
            return 255;
        }
    }
    report::exit_code(&reports)
}
