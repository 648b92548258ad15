//! The `.fmu` archive (FMI 2.0 section 2.3): entry names, sizes, the
//! model description at the root and the binary for each declared
//! modelIdentifier; unpacked into a temporary folder that is removed when
//! the [`Unpacked`] is dropped.

use super::report::Report;
use mgfmu_fmi2::ModelDescription;
use mgfmu_import::archive::{self as unpacker, Limits, Policy};
use mgfmu_import::binary::Platform;
use std::path::{Path, PathBuf};

const RULE: &str = "FMI2 2.3";

pub(crate) struct Unpacked {
    dir: tempfile::TempDir,
    /// Entry names as stored (directories included).
    entries: Vec<String>,
    /// The raw bytes of `modelDescription.xml` at the root, if present.
    pub(crate) model_description: Option<Vec<u8>>,
}

impl Unpacked {
    pub(crate) fn root(&self) -> &Path {
        self.dir.path()
    }
}

/// Read and unpack the archive (with the importer's unpacker and limits,
/// [`mgfmu_import::archive`]). `None` when it cannot be read at all (the
/// reason is a finding). Unsafe entries are reported and not unpacked.
pub(crate) fn unpack(path: &Path, report: &mut Report) -> Option<Unpacked> {
    let dir = match tempfile::Builder::new().prefix("mgfmu-check-").tempdir() {
        Ok(d) => d,
        Err(e) => {
            report.error("mgfmu", "temporary folder", format!("cannot create one: {e}"));
            return None;
        }
    };
    let listing = match unpacker::unpack(path, dir.path(), &Limits::from_env(), Policy::ReportAll) {
        Ok(l) => l,
        Err(e) => {
            report.error(RULE, path.display().to_string(), e.to_string());
            return None;
        }
    };
    report.checked("archive");
    for issue in &listing.issues {
        let at = match &issue.entry {
            Some(e) => format!("archive entry \"{}\"", e.escape_debug()),
            None => "archive".to_string(),
        };
        match issue.severity {
            unpacker::Severity::Error => report.error(RULE, at, issue.message.clone()),
            unpacker::Severity::Warning => report.warning(RULE, at, issue.message.clone()),
        }
    }
    let at_root = listing.entries.iter().any(|e| e == "modelDescription.xml");
    let model_description = if at_root { std::fs::read(dir.path().join("modelDescription.xml")).ok() } else { None };
    let unpacked = Unpacked { dir, entries: listing.entries, model_description };
    if unpacked.model_description.is_none() {
        let elsewhere: Vec<&String> = unpacked.entries.iter().filter(|e| e.ends_with("modelDescription.xml")).collect();
        let hint =
            if elsewhere.is_empty() { String::new() } else { format!(" (found {elsewhere:?}: not at the root)") };
        report.error(RULE, "archive", format!("no modelDescription.xml at the root of the archive{hint}"));
    }
    Some(unpacked)
}

/// The binaries of every platform folder, read as files; then the binary
/// of each declared modelIdentifier for this machine's platform; returns
/// the CoSimulation one (the one the probes load), if present.
/// `host_exports_probed`: the probes will look the host binary's exports up
/// (so reading them here would repeat their findings).
pub(crate) fn check_binaries(
    unpacked: &Unpacked,
    md: &ModelDescription,
    host_exports_probed: bool,
    report: &mut Report,
) -> Option<PathBuf> {
    let host = Platform::host();
    let probed = host.filter(|_| host_exports_probed).map(Platform::folder);
    super::platforms::check(unpacked.root(), &unpacked.entries, md, probed, report);
    let Some(platform) = host else {
        report.skip("binary checks: this machine's platform has no FMI 2.0 binaries folder");
        return None;
    };
    let folder = format!("binaries/{}/", platform.folder());
    let extension = format!(".{}", platform.extension());
    let mut co_sim = None;
    let has_sources = unpacked.entries.iter().any(|e| e.starts_with("sources/") && !e.ends_with('/'));
    let in_platform: Vec<&String> =
        unpacked.entries.iter().filter(|e| e.starts_with(&folder) && e.ends_with(&extension)).collect();
    let kinds = [
        ("CoSimulation", md.co_simulation.as_ref().map(|k| k.model_identifier.as_str())),
        ("ModelExchange", md.model_exchange.as_ref().map(|k| k.model_identifier.as_str())),
    ];
    for (element, id) in kinds {
        // Without a modelIdentifier (reported by the reader) there is no
        // name to look for.
        let Some(id) = id.filter(|id| !id.is_empty()) else { continue };
        let entry = platform.binary_path(id);
        if unpacked.entries.contains(&entry) {
            if element == "CoSimulation" {
                co_sim = Some(unpacked.root().join(&entry));
            }
            continue;
        }
        let at = format!("<{element}> modelIdentifier=\"{id}\"");
        if !in_platform.is_empty() {
            let message = format!(
                "{entry} is missing; {folder} holds {in_platform:?}: the binary must be named after the modelIdentifier"
            );
            report.error(RULE, at, message);
        } else if has_sources {
            report.warning(
                RULE,
                at,
                format!("no {entry} (source-only for this platform): the binary checks cannot run"),
            );
        } else {
            report.error(RULE, at, format!("{entry} is missing, and there are no sources"));
        }
    }
    co_sim
}
