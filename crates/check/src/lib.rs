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
//! * `report`: findings, text and JSON output; the exit code is the
//!   number of errors, capped at 255.

mod archive;
mod binary;
mod md;
mod platforms;
pub mod probe;
mod report;
mod run;

pub use mgfmu_fmi2::{Finding, Severity};
pub use probe::{RunSettings, COMMAND as PROBE_COMMAND};
pub(crate) use report::Report;

use mgfmu_fmi2::md::Capabilities;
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
}

impl Default for Options {
    fn default() -> Self {
        Options {
            run: RunSettings::default(),
            timeout: Duration::from_secs(60),
            probe_exe: std::env::current_exe().ok(),
        }
    }
}

/// Check one FMU.
fn check_fmu(path: &Path, options: &Options) -> Report {
    let mut report = Report::new(path.display().to_string());
    let Some(unpacked) = archive::unpack(path, &mut report) else { return report };
    let Some(bytes) = unpacked.model_description.as_deref() else { return report };
    if let Err(why) = mgfmu_import::archive::refuse_dtd(bytes) {
        report.error("FMI2 2.2", "modelDescription.xml", why);
        report.skip("model description, binary and run checks: the XML declares a DTD");
        return report;
    }
    let (md, map) = mgfmu_fmi2::strict::read(bytes, &mut report.findings);
    report.checked("model description");
    md::check(&md, &map, &mut report.findings);
    if !map.complete {
        report.skip("binary and run checks: the model description could not be read to its end");
        return report;
    }
    let binary = archive::check_binaries(&unpacked, &md, options.probe_exe.is_some(), &mut report);
    let (Some(_), Some(exe)) = (binary, options.probe_exe.as_deref()) else {
        report.skip("binary and run checks: no loadable binary for this platform or no probe executable");
        return report;
    };
    let root = unpacked.root();
    probe::run_child(exe, "binary", root, &options.run, options.timeout, &mut report);
    probe::run_child(exe, "run", root, &options.run, options.timeout, &mut report);
    if md.co_simulation.as_ref().is_some_and(|k| k.can_get_and_set_fmu_state()) {
        probe::run_child(exe, "state", root, &options.run, options.timeout, &mut report);
    } else {
        report.skip("FMU state: canGetAndSetFMUstate is not declared");
    }
    for (name, _, _) in run::ILLEGAL {
        probe::run_child(exe, &format!("illegal:{name}"), root, &options.run, options.timeout, &mut report);
    }
    report
}

/// `mgfmu check`: check each file, print the reports, return the exit code.
pub fn cli(files: &[PathBuf], json: bool, options: &Options) -> i32 {
    let reports: Vec<Report> = files.iter().map(|f| check_fmu(f, options)).collect();
    if json {
        println!("{}", report::json(&reports));
    } else {
        for r in &reports {
            print!("{}", r.text());
        }
    }
    report::exit_code(&reports)
}
