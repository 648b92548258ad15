//! The `.fmu` archive (FMI 2.0 section 2.3): entry names, sizes, the
//! model description at the root and the binary for each declared
//! modelIdentifier; unpacked into a temporary folder that is removed when
//! the [`Unpacked`] is dropped.

use super::md::ModelDescription;
use super::report::Report;
use std::path::{Path, PathBuf};

const RULE: &str = "FMI2 2.3";

pub use crate::archive::{bad_name, MAX_ENTRIES, MAX_ENTRY_BYTES, MAX_TOTAL_BYTES, PLATFORM};

pub struct Unpacked {
    dir: tempfile::TempDir,
    /// Entry names as stored (directories included).
    pub entries: Vec<String>,
    /// The raw bytes of `modelDescription.xml` at the root, if present.
    pub model_description: Option<Vec<u8>>,
}

impl Unpacked {
    pub fn root(&self) -> &Path {
        self.dir.path()
    }
}

/// Read and unpack the archive (with the master's unpacker and limits,
/// [`crate::archive`]). `None` when it cannot be read at all (the reason is
/// a finding). Unsafe entries are reported and not unpacked.
pub fn unpack(path: &Path, report: &mut Report) -> Option<Unpacked> {
    let dir = match tempfile::Builder::new().prefix("mgfmu-check-").tempdir() {
        Ok(d) => d,
        Err(e) => {
            report.error("mgfmu", "temporary folder", format!("cannot create one: {e}"));
            return None;
        }
    };
    let listing = match crate::archive::unpack(path, dir.path(), &crate::archive::Limits::from_env(), crate::archive::Policy::ReportAll) {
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
            crate::archive::Severity::Error => report.error(RULE, at, issue.message.clone()),
            crate::archive::Severity::Warning => report.warning(RULE, at, issue.message.clone()),
        }
    }
    let at_root = listing.entries.iter().any(|e| e == "modelDescription.xml");
    let model_description = if at_root { std::fs::read(dir.path().join("modelDescription.xml")).ok() } else { None };
    let unpacked = Unpacked { dir, entries: listing.entries, model_description };
    if unpacked.model_description.is_none() {
        let elsewhere: Vec<&String> = unpacked.entries.iter().filter(|e| e.ends_with("modelDescription.xml")).collect();
        let hint = if elsewhere.is_empty() { String::new() } else { format!(" (found {elsewhere:?}: not at the root)") };
        report.error(RULE, "archive", format!("no modelDescription.xml at the root of the archive{hint}"));
    }
    Some(unpacked)
}

/// The binary of each declared modelIdentifier; returns the linux64 one
/// of the CoSimulation element (the one the probes load), if present.
pub fn check_binaries(unpacked: &Unpacked, md: &ModelDescription, report: &mut Report) -> Option<PathBuf> {
    let mut co_sim = None;
    let has_sources = unpacked.entries.iter().any(|e| e.starts_with("sources/") && !e.ends_with('/'));
    let in_platform: Vec<&String> = unpacked
        .entries
        .iter()
        .filter(|e| e.starts_with(&format!("binaries/{PLATFORM}/")) && e.ends_with(".so"))
        .collect();
    for (element, kind) in [("CoSimulation", &md.co_simulation), ("ModelExchange", &md.model_exchange)] {
        let Some(id) = kind.as_ref().and_then(|k| k.model_identifier.as_deref()) else { continue };
        let entry = format!("binaries/{PLATFORM}/{id}.so");
        if unpacked.entries.contains(&entry) {
            if element == "CoSimulation" {
                co_sim = Some(unpacked.root().join(&entry));
            }
            continue;
        }
        let at = format!("<{element}> modelIdentifier=\"{id}\"");
        if !in_platform.is_empty() {
            report.error(RULE, at, format!("{entry} is missing; binaries/{PLATFORM}/ holds {in_platform:?}: the binary must be named after the modelIdentifier"));
        } else if has_sources {
            report.warning(RULE, at, format!("no {entry} (source-only for this platform): the binary checks cannot run"));
        } else {
            report.error(RULE, at, format!("{entry} is missing, and there are no sources"));
        }
    }
    if let Some(path) = &co_sim {
        check_elf(path, report);
    }
    co_sim
}

/// The binary is a 64-bit ELF shared object for this machine.
fn check_elf(path: &Path, report: &mut Report) {
    let at = format!("binaries/{PLATFORM}/{}", path.file_name().map(|f| f.to_string_lossy()).unwrap_or_default());
    for problem in crate::archive::elf_problems(path) {
        report.error(RULE, at.clone(), problem);
    }
}
