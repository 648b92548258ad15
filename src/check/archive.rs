//! The `.fmu` archive (FMI 2.0 section 2.3): entry names, sizes, the
//! model description at the root and the binary for each declared
//! modelIdentifier; unpacked into a temporary folder that is removed when
//! the [`Unpacked`] is dropped.

use super::md::ModelDescription;
use super::report::Report;
use std::io::Read;
use std::path::{Path, PathBuf};

const RULE: &str = "FMI2 2.3";

/// Limits that keep a hostile archive (zip bomb, millions of entries) from
/// filling the disk. Generous for real FMUs, which are rarely above 100 MB.
pub const MAX_ENTRIES: usize = 20_000;
pub const MAX_ENTRY_BYTES: u64 = 1 << 30;
pub const MAX_TOTAL_BYTES: u64 = 2 << 30;
/// A compression ratio beyond this on a large entry is reported.
const SUSPICIOUS_RATIO: u64 = 1000;

/// The platform folder whose binary this checker can load.
pub const PLATFORM: &str = "linux64";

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

/// Why an entry name is unsafe or non-portable, if it is.
pub fn bad_name(raw: &[u8]) -> Option<&'static str> {
    let Ok(name) = std::str::from_utf8(raw) else {
        return Some("is not UTF-8");
    };
    if name.contains('\\') {
        return Some("contains a backslash (the separator in an FMU is '/')");
    }
    if name.starts_with('/') || name.as_bytes().get(1) == Some(&b':') {
        return Some("is an absolute path");
    }
    if name.split('/').any(|c| c == "..") {
        return Some("contains a `..` component");
    }
    if name.chars().any(|c| c.is_control()) {
        return Some("contains a control character");
    }
    if name.is_empty() {
        return Some("is empty");
    }
    None
}

/// Read and unpack the archive. `None` when it cannot be read at all (the
/// reason is a finding). Unsafe entries are reported and not unpacked.
pub fn unpack(path: &Path, report: &mut Report) -> Option<Unpacked> {
    let file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) => {
            report.error(RULE, path.display().to_string(), format!("cannot open: {e}"));
            return None;
        }
    };
    let mut zip = match zip::ZipArchive::new(file) {
        Ok(z) => z,
        Err(e) => {
            report.error(RULE, path.display().to_string(), format!("not a readable zip archive: {e}"));
            return None;
        }
    };
    let dir = match tempfile::Builder::new().prefix("mgfmu-check-").tempdir() {
        Ok(d) => d,
        Err(e) => {
            report.error("mgfmu", "temporary folder", format!("cannot create one: {e}"));
            return None;
        }
    };
    report.checked("archive");
    if zip.len() > MAX_ENTRIES {
        report.error(RULE, "archive", format!("{} entries (more than {MAX_ENTRIES}); not unpacked", zip.len()));
        return None;
    }
    let mut unpacked = Unpacked { dir, entries: Vec::new(), model_description: None };
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = match zip.by_index(i) {
            Ok(e) => e,
            Err(e) => {
                report.error(RULE, format!("entry {i}"), format!("cannot be read: {e}"));
                continue;
            }
        };
        let raw = entry.name_raw().to_vec();
        let name = String::from_utf8_lossy(&raw).into_owned();
        let at = format!("archive entry \"{}\"", name.escape_debug());
        unpacked.entries.push(name.clone());
        if let Some(why) = bad_name(&raw) {
            report.error(RULE, at, format!("the name {why}"));
            continue;
        }
        if entry.encrypted() {
            report.error(RULE, at, "is encrypted");
            continue;
        }
        if !matches!(entry.compression(), zip::CompressionMethod::Stored | zip::CompressionMethod::Deflated) {
            report.error(RULE, at.clone(), format!("compression method {:?}: only store and deflate are portable", entry.compression()));
        }
        if entry.is_dir() {
            let _ = std::fs::create_dir_all(unpacked.root().join(&name));
            continue;
        }
        if entry.is_symlink() {
            report.error(RULE, at, "is a symbolic link");
            continue;
        }
        let declared = entry.size();
        if declared > MAX_ENTRY_BYTES {
            report.error(RULE, at, format!("declares {declared} bytes unpacked (limit {MAX_ENTRY_BYTES}); not unpacked"));
            continue;
        }
        if declared > 1 << 20 && declared / entry.compressed_size().max(1) > SUSPICIOUS_RATIO {
            report.warning(RULE, at.clone(), format!("compression ratio above {SUSPICIOUS_RATIO}:1 ({declared} bytes)"));
        }
        // The header's size may lie: read at most one byte past the limit.
        let limit = MAX_ENTRY_BYTES.min(MAX_TOTAL_BYTES - total);
        let mut data = Vec::with_capacity(declared.min(limit) as usize);
        if let Err(e) = (&mut entry).take(limit + 1).read_to_end(&mut data) {
            report.error(RULE, at, format!("cannot be unpacked: {e}"));
            continue;
        }
        if data.len() as u64 > limit {
            report.error(RULE, at, "unpacks to more than the size limit; stopped");
            return Some(unpacked);
        }
        total += data.len() as u64;
        let target = unpacked.root().join(&name);
        if let Some(parent) = target.parent() {
            let _ = std::fs::create_dir_all(parent);
        }
        if let Err(e) = std::fs::write(&target, &data) {
            report.error("mgfmu", at, format!("cannot write {}: {e}", target.display()));
            continue;
        }
        if name == "modelDescription.xml" {
            unpacked.model_description = Some(data);
        }
    }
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
    let mut head = [0u8; 20];
    let ok = std::fs::File::open(path).and_then(|mut f| f.read_exact(&mut head)).is_ok();
    if !ok || &head[..4] != b"\x7fELF" {
        report.error(RULE, at, "not an ELF file");
        return;
    }
    if head[4] != 2 {
        report.error(RULE, at, "not a 64-bit ELF file (linux64 holds 64-bit binaries)");
        return;
    }
    let le = head[5] == 1;
    let u16_at = |i: usize| if le { u16::from_le_bytes([head[i], head[i + 1]]) } else { u16::from_be_bytes([head[i], head[i + 1]]) };
    if u16_at(16) != 3 {
        report.error(RULE, at.clone(), format!("ELF type {} is not a shared object (ET_DYN)", u16_at(16)));
    }
    let host: u16 = if cfg!(target_arch = "x86_64") {
        62
    } else if cfg!(target_arch = "aarch64") {
        183
    } else {
        0
    };
    if host != 0 && u16_at(18) != host {
        report.error(RULE, at, format!("ELF machine {} is not this machine's ({host})", u16_at(18)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names() {
        assert_eq!(bad_name(b"binaries/linux64/a.so"), None);
        assert!(bad_name(b"resources\\a.txt").unwrap().contains("backslash"));
        assert!(bad_name(b"/etc/passwd").unwrap().contains("absolute"));
        assert!(bad_name(b"C:/x").unwrap().contains("absolute"));
        assert!(bad_name(b"resources/../../x").unwrap().contains(".."));
        assert!(bad_name(b"\xff").is_some());
    }
}
