//! Zip archives made by others (`.fmu`, `.ssp`): one unpacker for the
//! master and the checker, so both refuse the same things.
//!
//! * **Names**: no backslash, absolute path, `..` component, control
//!   character, empty or non-UTF-8 name (`bad_name`); such entries are
//!   never written.
//! * **Links**: symbolic-link entries are refused (one could point outside
//!   the folder, and a later entry could be written through it). Hard links
//!   do not exist in zip.
//! * **Size** ([`Limits`]): at most so many entries, bytes per entry and
//!   bytes in all, counted while inflating (a header's size may lie) and
//!   streamed to disk, so a zip bomb costs at most the limit in disk and a
//!   small buffer in memory.
//! * **XML**: [`refuse_dtd`] refuses a document type declaration in the XML
//!   files the tools read; FMI and SSP files have none, and internal entities
//!   are how an entity bomb ("billion laughs") works.
//!
//! The checker unpacks everything ([`unpack`]); the master, which runs the
//! archive, leaves `documentation/` unwritten after checking its names
//! ([`unpack_to_run`]).
//!
//! The folder itself is the caller's (a `tempfile::TempDir`, removed on drop).

use std::io::Read;
use std::ops::ControlFlow;
use std::path::{Component, Path, PathBuf};

/// Caps on what an archive may unpack to. Generous for real FMUs, which
/// are rarely above 100 MB.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    max_entries: usize,
    max_entry_bytes: u64,
    max_total_bytes: u64,
}

const MAX_ENTRIES: usize = 20_000;
const MAX_ENTRY_BYTES: u64 = 1 << 30;
const MAX_TOTAL_BYTES: u64 = 2 << 30;

impl Default for Limits {
    fn default() -> Self {
        Limits { max_entries: MAX_ENTRIES, max_entry_bytes: MAX_ENTRY_BYTES, max_total_bytes: MAX_TOTAL_BYTES }
    }
}

/// Environment variables that lower (or raise) the limits, in bytes.
const MAX_TOTAL_ENV: &str = "MGFMU_MAX_UNPACK_BYTES";
const MAX_ENTRY_ENV: &str = "MGFMU_MAX_ENTRY_BYTES";

impl Limits {
    /// The defaults, with `MGFMU_MAX_UNPACK_BYTES` / `MGFMU_MAX_ENTRY_BYTES`
    /// applied when set to a number (a machine with little disk, a test).
    pub fn from_env() -> Limits {
        let get = |k: &str| std::env::var(k).ok().and_then(|v| v.trim().parse::<u64>().ok());
        let mut l = Limits::default();
        if let Some(v) = get(MAX_TOTAL_ENV) {
            l.max_total_bytes = v;
            l.max_entry_bytes = l.max_entry_bytes.min(v);
        }
        if let Some(v) = get(MAX_ENTRY_ENV) {
            l.max_entry_bytes = v;
        }
        l
    }
}

/// A compression ratio beyond this on an entry above 1 MiB is a warning.
const SUSPICIOUS_RATIO: u64 = 1000;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
}

/// Something wrong with the archive or one of its entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    pub severity: Severity,
    /// The entry name as stored (lossy UTF-8), or None for the archive as a whole.
    pub entry: Option<String>,
    pub message: String,
}

impl std::fmt::Display for Issue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.entry {
            Some(e) => write!(f, "archive entry \"{}\" {}", e.escape_debug(), self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

/// What the caller wants on an error: stop there (the master: a bad
/// archive is not run), or report every entry (the checker).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Policy {
    StopAtFirstError,
    ReportAll,
}

/// What was unpacked.
#[derive(Debug, Clone, Default)]
pub struct Listing {
    /// Every entry name as stored (lossy UTF-8, directories included).
    pub entries: Vec<String>,
    pub issues: Vec<Issue>,
    /// Bytes written.
    total_bytes: u64,
    /// The content of the entry [`unpack_to_run`] was asked to keep, if the
    /// archive has it.
    pub kept: Option<Vec<u8>>,
}

impl Listing {
    pub(crate) fn first_error(&self) -> Option<&Issue> {
        self.issues.iter().find(|i| i.severity == Severity::Error)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    #[error("cannot open: {0}")]
    Open(String),
    #[error("not a readable zip archive: {0}")]
    NotZip(String),
}

/// Why an entry name is unsafe or non-portable, if it is.
fn bad_name(raw: &[u8]) -> Option<&'static str> {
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

/// The relative path of a safe name, or why it is not safe.
pub(crate) fn safe_relative_path(name: &str) -> Result<PathBuf, &'static str> {
    if let Some(why) = bad_name(name.as_bytes()) {
        return Err(why);
    }
    let mut out = PathBuf::new();
    for part in name.split('/') {
        if !(part.is_empty() || part == ".") {
            out.push(part);
        }
    }
    if out.components().any(|c| !matches!(c, Component::Normal(_))) || out.as_os_str().is_empty() {
        return Err("is not a plain relative path");
    }
    Ok(out)
}

/// Unpack `archive` into `dir` (which must exist and should be fresh).
/// Entries with an issue of severity Error are not written.
pub fn unpack(archive: &Path, dir: &Path, limits: &Limits, policy: Policy) -> Result<Listing, OpenError> {
    unpack_as(archive, dir, limits, policy, Purpose::Everything)
}

/// [`unpack`] for running the archive's model(s), stopping at the first
/// error: `documentation/` is checked and listed like every entry but not
/// written (it is for people; a 1024-DG FMU's is 22 MB), and the entry
/// named `keep` is returned in memory instead of written: its reader
/// decides whether the folder needs it (a 1024-DG system's three model
/// descriptions are 60 MB, a seventh of loading it).
pub fn unpack_to_run(archive: &Path, dir: &Path, limits: &Limits, keep: &str) -> Result<Listing, OpenError> {
    unpack_as(archive, dir, limits, Policy::StopAtFirstError, Purpose::Run { keep })
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Purpose<'a> {
    Everything,
    Run { keep: &'a str },
}

fn unpack_as(
    archive: &Path,
    dir: &Path,
    limits: &Limits,
    policy: Policy,
    purpose: Purpose,
) -> Result<Listing, OpenError> {
    let file = std::fs::File::open(archive).map_err(|e| OpenError::Open(e.to_string()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| OpenError::NotZip(e.to_string()))?;
    let mut u = Unpacker { dir, limits, stop: policy == Policy::StopAtFirstError, purpose, out: Listing::default() };
    if zip.len() > limits.max_entries {
        let _ = u.error(None, format!("{} entries (more than {}); not unpacked", zip.len(), limits.max_entries));
        return Ok(u.out);
    }
    for i in 0..zip.len() {
        let flow = match zip.by_index(i) {
            Ok(mut entry) => u.entry(&mut entry),
            Err(e) => u.error(Some(format!("#{i}")), format!("cannot be read: {e}")),
        };
        if flow.is_break() {
            break;
        }
    }
    Ok(u.out)
}

/// The state of one unpacking. Its functions return `Break` to stop
/// unpacking, `Continue` to go on with the next entry.
struct Unpacker<'a> {
    dir: &'a Path,
    limits: &'a Limits,
    /// Policy::StopAtFirstError.
    stop: bool,
    purpose: Purpose<'a>,
    out: Listing,
}

type Entry<'z> = zip::read::ZipFile<'z, std::fs::File>;

impl Unpacker<'_> {
    /// An error: recorded; the entry is not written, and unpacking stops
    /// if the policy says so.
    fn error(&mut self, entry: Option<String>, message: String) -> ControlFlow<()> {
        self.out.issues.push(Issue { severity: Severity::Error, entry, message });
        if self.stop {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    /// One entry: its name and kind checked, then (a folder) created or (a
    /// file) written.
    fn entry(&mut self, entry: &mut Entry) -> ControlFlow<()> {
        let raw = entry.name_raw().to_vec();
        let name = String::from_utf8_lossy(&raw).into_owned();
        self.out.entries.push(name.clone());
        let at = Some(name.clone());
        if let Some(why) = bad_name(&raw) {
            return self.error(at, format!("the name {why}"));
        }
        let Ok(rel) = safe_relative_path(&name) else {
            return self.error(at, "the name is not a plain relative path".to_string());
        };
        if entry.encrypted() {
            return self.error(at, "is encrypted".to_string());
        }
        if !matches!(entry.compression(), zip::CompressionMethod::Stored | zip::CompressionMethod::Deflated) {
            let message = format!("compression method {:?}: only store and deflate are portable", entry.compression());
            self.error(at.clone(), message)?;
        }
        if entry.is_symlink() {
            return self.error(at, "is a symbolic link".to_string());
        }
        if let Purpose::Run { .. } = self.purpose {
            if rel.starts_with("documentation") {
                return ControlFlow::Continue(());
            }
        }
        let target = self.dir.join(&rel);
        if entry.is_dir() {
            if let Err(e) = std::fs::create_dir_all(&target) {
                return self.error(at, format!("cannot be created as a folder: {e}"));
            }
            return ControlFlow::Continue(());
        }
        let keep = matches!(self.purpose, Purpose::Run { keep } if Path::new(keep) == rel);
        self.file(entry, &target, at, keep)
    }

    /// A file entry within the limits, streamed to `target` (and kept in
    /// `out.kept` when `keep`).
    fn file(&mut self, entry: &mut Entry, target: &Path, at: Option<String>, keep: bool) -> ControlFlow<()> {
        let limits = self.limits;
        let declared = entry.size();
        if declared > limits.max_entry_bytes {
            let message =
                format!("declares {declared} bytes unpacked (limit {}); not unpacked", limits.max_entry_bytes);
            return self.error(at, message);
        }
        if declared > 1 << 20 && declared / entry.compressed_size().max(1) > SUSPICIOUS_RATIO {
            self.out.issues.push(Issue {
                severity: Severity::Warning,
                entry: at.clone(),
                message: format!("compression ratio above {SUSPICIOUS_RATIO}:1 ({declared} bytes)"),
            });
        }
        if let Some(parent) = target.parent() {
            if let Err(e) = std::fs::create_dir_all(parent) {
                return self.error(at, format!("cannot be written: {}: {e}", parent.display()));
            }
        }
        // Streamed with a cap of one byte past the limit: the header's size may lie.
        let limit = limits.max_entry_bytes.min(limits.max_total_bytes.saturating_sub(self.out.total_bytes));
        let written = if keep {
            // The declared size only sizes the buffer; the cap is what counts.
            let mut content = Vec::with_capacity(declared.min(limit) as usize);
            entry.take(limit + 1).read_to_end(&mut content).map(|n| {
                self.out.kept = Some(content);
                n as u64
            })
        } else {
            std::fs::File::create(target).and_then(|mut f| std::io::copy(&mut entry.take(limit + 1), &mut f))
        };
        match written {
            Err(e) => {
                let _ = std::fs::remove_file(target);
                self.out.kept = None;
                return self.error(at, format!("cannot be unpacked: {e}"));
            }
            Ok(n) if n > limit => {
                let _ = std::fs::remove_file(target);
                self.out.kept = None;
                let which = if limit < limits.max_entry_bytes { "the archive's total" } else { "the per-entry" };
                self.out.issues.push(Issue {
                    severity: Severity::Error,
                    entry: at,
                    message: format!(
                        "unpacks to more than the size limit ({which} limit, {} bytes per entry, {} in all; zip bomb?); stopped",
                        limits.max_entry_bytes, limits.max_total_bytes
                    ),
                });
                return ControlFlow::Break(());
            }
            Ok(n) => self.out.total_bytes += n,
        }
        #[cfg(unix)]
        if let (false, Some(mode)) = (keep, entry.unix_mode()) {
            use std::os::unix::fs::PermissionsExt;
            // The executable bits, nothing else (no setuid from an archive).
            let _ = std::fs::set_permissions(target, std::fs::Permissions::from_mode((mode & 0o755) | 0o600));
        }
        ControlFlow::Continue(())
    }
}

/// Refuse an XML document with a document type declaration. FMI 2.0 and
/// SSP 1.0 files never have one; a DTD is where entity declarations live,
/// and nested entities are how an entity bomb expands to gigabytes.
pub fn refuse_dtd(xml: &[u8]) -> Result<(), String> {
    const NEEDLES: [&[u8]; 2] = [b"<!DOCTYPE", b"<!ENTITY"];
    let at =
        |p: usize| NEEDLES.into_iter().find(|n| xml.get(p..p + n.len()).is_some_and(|w| w.eq_ignore_ascii_case(n)));
    // One pass over the `<` (a memchr search on text: the descriptions of
    // large systems are tens of MB).
    let found = match std::str::from_utf8(xml) {
        Ok(text) => text.match_indices('<').find_map(|(p, _)| at(p).map(|n| (p, n))),
        Err(_) => (0..xml.len()).find_map(|p| at(p).map(|n| (p, n))),
    };
    if let Some((p, needle)) = found {
        let line = xml[..p].iter().filter(|&&b| b == b'\n').count() + 1;
        return Err(format!(
            "line {line}: a document type declaration ({}) is not allowed: FMI and SSP files have none, and \
             entity declarations are how an XML entity bomb works",
            String::from_utf8_lossy(needle)
        ));
    }
    Ok(())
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
        assert_eq!(safe_relative_path("./resources//a.fmu").unwrap(), PathBuf::from("resources/a.fmu"));
        assert!(safe_relative_path("./").is_err());
    }

    /// A zip whose headers say 1000 bytes for an entry that inflates to
    /// 64 MiB: either the reader stops at the declared size and the CRC
    /// check fails, or the streaming cap stops it; never 64 MiB on disk.
    #[test]
    fn a_lying_header_does_not_get_past_the_cap() {
        let dir = tempfile::tempdir().unwrap();
        let zip_path = dir.path().join("lie.zip");
        {
            use std::io::Write;
            let mut z = zip::ZipWriter::new(std::fs::File::create(&zip_path).unwrap());
            z.start_file("a/bomb.bin", zip::write::SimpleFileOptions::default()).unwrap();
            z.write_all(&vec![0u8; 64 << 20]).unwrap();
            z.finish().unwrap();
        }
        let mut b = std::fs::read(&zip_path).unwrap();
        let find = |b: &[u8], sig: &[u8]| b.windows(4).position(|w| w == sig).unwrap();
        let (l, c) = (find(&b, b"PK\x03\x04"), find(&b, b"PK\x01\x02"));
        b[l + 22..l + 26].copy_from_slice(&1000u32.to_le_bytes());
        b[c + 24..c + 28].copy_from_slice(&1000u32.to_le_bytes());
        std::fs::write(&zip_path, &b).unwrap();
        let out = dir.path().join("out");
        std::fs::create_dir(&out).unwrap();
        let limits = Limits { max_entries: 10, max_entry_bytes: 8 << 20, max_total_bytes: 8 << 20 };
        let listing = unpack(&zip_path, &out, &limits, Policy::StopAtFirstError).unwrap();
        let written = std::fs::metadata(out.join("a/bomb.bin")).map(|m| m.len()).unwrap_or(0);
        eprintln!("{:?} written {written}", listing.issues);
        assert!(written <= 8 << 20, "{written} bytes written");
        assert!(listing.first_error().is_some(), "the lie went unnoticed: {:?}", listing.issues);
    }

    fn zip_of(path: &Path, entries: &[(&str, &[u8])]) {
        use std::io::Write;
        let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        for (name, content) in entries {
            z.start_file(*name, zip::write::SimpleFileOptions::default()).unwrap();
            z.write_all(content).unwrap();
        }
        z.finish().unwrap();
    }

    #[test]
    fn unpacking_to_run_leaves_out_the_documentation_and_hands_over_one_entry() {
        let dir = tempfile::tempdir().unwrap();
        let zip_path = dir.path().join("m.fmu");
        let md: &[u8] = b"<fmiModelDescription/>";
        zip_of(
            &zip_path,
            &[
                ("modelDescription.xml", md),
                ("documentation/index.html", b"<html/>"),
                ("binaries/linux64/m.so", b"ELF"),
                ("documentationX/kept.txt", b"x"),
            ],
        );
        let out = dir.path().join("run");
        std::fs::create_dir(&out).unwrap();
        let listing = unpack_to_run(&zip_path, &out, &Limits::default(), "modelDescription.xml").unwrap();
        assert!(listing.issues.is_empty(), "{:?}", listing.issues);
        assert_eq!(listing.kept.as_deref(), Some(md));
        assert!(!out.join("modelDescription.xml").exists(), "the kept entry is handed over, not written");
        assert!(out.join("binaries/linux64/m.so").is_file());
        assert!(out.join("documentationX/kept.txt").is_file());
        assert!(!out.join("documentation").exists());
        assert_eq!(listing.entries.len(), 4, "every entry is listed: {:?}", listing.entries);

        // The checker's unpacking writes everything.
        let all = dir.path().join("all");
        std::fs::create_dir(&all).unwrap();
        let listing = unpack(&zip_path, &all, &Limits::default(), Policy::ReportAll).unwrap();
        assert!(all.join("documentation/index.html").is_file());
        assert_eq!(listing.kept, None);

        // A left-out entry is still checked: a bad name stops the unpacking.
        let bad = dir.path().join("bad.fmu");
        zip_of(&bad, &[("documentation/../../escape.txt", b"x"), ("modelDescription.xml", md)]);
        let out = dir.path().join("bad");
        std::fs::create_dir(&out).unwrap();
        let listing = unpack_to_run(&bad, &out, &Limits::default(), "modelDescription.xml").unwrap();
        assert!(listing.first_error().is_some_and(|i| i.message.contains("..")), "{:?}", listing.issues);
        assert_eq!(listing.kept, None, "nothing after the first error is unpacked");
    }

    /// The kept copy obeys the same size cap as the file.
    #[test]
    fn a_kept_entry_beyond_the_limit_is_refused_and_not_kept() {
        let dir = tempfile::tempdir().unwrap();
        let zip_path = dir.path().join("big.fmu");
        zip_of(&zip_path, &[("modelDescription.xml", &vec![b'x'; 4096])]);
        let out = dir.path().join("out");
        std::fs::create_dir(&out).unwrap();
        let limits = Limits { max_entries: 10, max_entry_bytes: 1000, max_total_bytes: 1000 };
        let listing = unpack_to_run(&zip_path, &out, &limits, "modelDescription.xml").unwrap();
        assert!(listing.first_error().is_some());
        assert_eq!(listing.kept, None);
        assert!(!out.join("modelDescription.xml").exists());
    }

    #[test]
    fn dtds_are_refused_with_their_line() {
        assert!(refuse_dtd(b"<?xml version=\"1.0\"?>\n<a/>").is_ok());
        let e = refuse_dtd(b"<?xml version=\"1.0\"?>\n<!DOCTYPE a [<!ENTITY x \"y\">]>\n<a>&x;</a>").unwrap_err();
        assert!(e.starts_with("line 2:") && e.contains("entity bomb"), "{e}");
        // Any case, and in bytes that are not UTF-8.
        let e = refuse_dtd(b"<a>\xff\n\n<!entity x 'y'></a>").unwrap_err();
        assert!(e.starts_with("line 3:") && e.contains("<!ENTITY"), "{e}");
        assert!(refuse_dtd(b"<a>\xff<!-- comment --><![CDATA[x]]></a>").is_ok());
    }
}
