//! Opening an FMU made by anyone: the hardened unpacker, the model
//! description read leniently into the one [`ModelDescription`] type, and
//! the binary for this platform loaded through rust-fmi's fmi2 binding.
//!
//! An [`Fmu`] owns its unpacked folder; a [`Library`] holds the loaded
//! binary and keeps the folder alive, and every [`Instance`](crate::Instance)
//! holds its library, so the unpacked FMU outlives every instance made from
//! it and is removed when the last one goes.

use crate::archive::{self, Limits};
use crate::binary::{self, Platform};
use fmi::fmi2::binding::Fmi2Binding;
use mgfmu_fmi2::{Call, ModelDescription};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// Errors while opening an FMU archive or instantiating from it.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("cannot read FMU {path}: {message}")]
    Read { path: String, message: String },
    #[error("FMU {path}: archive entry `{entry}` {why}; refusing to unpack it")]
    UnsafeEntry { path: String, entry: String, why: String },
    #[error("FMU {path}: {message}; refusing to unpack it")]
    Archive { path: String, message: String },
    #[error("FMU {path}: {message}")]
    Binary { path: String, message: String },
    #[error("FMU {path}: {message}")]
    Description { path: String, message: String },
    #[error("FMU {path} has no co-simulation interface (FMI 2.0 CS is required)")]
    NotCoSimulation { path: String },
    #[error("cannot instantiate `{instance}` from {path}: {message}{detail}")]
    Instantiate { instance: String, path: String, message: String, detail: String },
}

/// Unpack a zip archive into `dir` to run it, with the shared unpacker
/// ([`crate::archive::unpack_to_run`]): unsafe names, symbolic links and
/// archives beyond the size limits are refused at the first offending
/// entry. Returns the content of the entry `keep` when there is one.
pub(crate) fn unpack_zip(
    archive_path: &Path,
    dir: &Path,
    limits: &Limits,
    keep: &str,
) -> Result<Option<Vec<u8>>, LoadError> {
    let path = archive_path.display().to_string();
    let listing = archive::unpack_to_run(archive_path, dir, limits, keep)
        .map_err(|e| LoadError::Read { path: path.clone(), message: e.to_string() })?;
    match listing.first_error() {
        None => Ok(listing.kept),
        Some(issue) => Err(match &issue.entry {
            Some(entry) => LoadError::UnsafeEntry { path, entry: entry.clone(), why: issue.message.clone() },
            None => LoadError::Archive { path, message: issue.message.clone() },
        }),
    }
}

/// Whether mgfmu made the FMU (its generationTool), whose binaries build
/// their model from resources/ and check it against the GUID, never
/// reading modelDescription.xml: the importer then leaves that file
/// unwritten (60 MB at 1024 DGs, about 40 ms of a 0.3 s load).
fn built_by_mgfmu(md: &ModelDescription) -> bool {
    md.generation_tool.as_deref().is_some_and(|t| t.split(' ').next() == Some("mgfmu"))
}

/// `file://` URI of a folder (FMI 2.0 section 2.1.5), percent-encoded.
pub fn file_uri(path: &Path) -> String {
    let mut s = String::from("file://");
    let text = path.to_string_lossy().replace('\\', "/");
    if !text.starts_with('/') {
        // A Windows path: file:///C:/dir.
        s.push('/');
    }
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~:".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

/// A loaded FMU binary: its fmi2 function table.
pub struct Library {
    binding: Fmi2Binding,
    path: PathBuf,
    /// Keeps the unpacked folder (and so the binary's resources) alive.
    _unpacked: Option<Arc<Unpacked>>,
}

impl std::fmt::Debug for Library {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Library({})", self.path.display())
    }
}

/// An FMU's unpacked folder, removed when dropped.
#[derive(Debug)]
pub(crate) struct Unpacked {
    dir: tempfile::TempDir,
}

impl Unpacked {
    fn path(&self) -> &Path {
        self.dir.path()
    }
}

impl Library {
    /// Load a shared library with every symbol resolved now (a missing
    /// dependency shows here, not at the first call), local to it.
    pub fn open(path: &Path) -> Result<Arc<Library>, String> {
        Self::open_in(path, None)
    }

    fn open_in(path: &Path, unpacked: Option<Arc<Unpacked>>) -> Result<Arc<Library>, String> {
        // SAFETY: loading runs the library's initialisers; that is what
        // importing an FMU means (the checker and the guard run it in a
        // child process).
        #[cfg(unix)]
        let library: libloading::Library = unsafe {
            use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
            Library::open(Some(path), RTLD_NOW | RTLD_LOCAL).map(Into::into)
        }
        .map_err(|e| e.to_string())?;
        #[cfg(not(unix))]
        // SAFETY: as above.
        let library = unsafe { libloading::Library::new(path) }.map_err(|e| e.to_string())?;
        // SAFETY: the binding only looks the symbols up; calls check presence first.
        let binding = unsafe { Fmi2Binding::from_library(library) }.map_err(|e| e.to_string())?;
        Ok(Arc::new(Library { binding, path: path.to_path_buf(), _unpacked: unpacked }))
    }

    pub fn binding(&self) -> &Fmi2Binding {
        &self.binding
    }

    /// Does the binary export this function?
    pub fn has(&self, call: Call) -> bool {
        let b = &self.binding;
        match call {
            Call::GetTypesPlatform => b.fmi2GetTypesPlatform.is_ok(),
            Call::GetVersion => b.fmi2GetVersion.is_ok(),
            Call::SetDebugLogging => b.fmi2SetDebugLogging.is_ok(),
            Call::Instantiate => b.fmi2Instantiate.is_ok(),
            Call::FreeInstance => b.fmi2FreeInstance.is_ok(),
            Call::SetupExperiment => b.fmi2SetupExperiment.is_ok(),
            Call::EnterInitializationMode => b.fmi2EnterInitializationMode.is_ok(),
            Call::ExitInitializationMode => b.fmi2ExitInitializationMode.is_ok(),
            Call::Terminate => b.fmi2Terminate.is_ok(),
            Call::Reset => b.fmi2Reset.is_ok(),
            Call::GetReal => b.fmi2GetReal.is_ok(),
            Call::GetInteger => b.fmi2GetInteger.is_ok(),
            Call::GetBoolean => b.fmi2GetBoolean.is_ok(),
            Call::GetString => b.fmi2GetString.is_ok(),
            Call::SetReal => b.fmi2SetReal.is_ok(),
            Call::SetInteger => b.fmi2SetInteger.is_ok(),
            Call::SetBoolean => b.fmi2SetBoolean.is_ok(),
            Call::SetString => b.fmi2SetString.is_ok(),
            Call::GetFMUstate => b.fmi2GetFMUstate.is_ok(),
            Call::SetFMUstate => b.fmi2SetFMUstate.is_ok(),
            Call::FreeFMUstate => b.fmi2FreeFMUstate.is_ok(),
            Call::SerializedFMUstateSize => b.fmi2SerializedFMUstateSize.is_ok(),
            Call::SerializeFMUstate => b.fmi2SerializeFMUstate.is_ok(),
            Call::DeSerializeFMUstate => b.fmi2DeSerializeFMUstate.is_ok(),
            Call::GetDirectionalDerivative => b.fmi2GetDirectionalDerivative.is_ok(),
            Call::EnterEventMode => b.fmi2EnterEventMode.is_ok(),
            Call::NewDiscreteStates => b.fmi2NewDiscreteStates.is_ok(),
            Call::EnterContinuousTimeMode => b.fmi2EnterContinuousTimeMode.is_ok(),
            Call::CompletedIntegratorStep => b.fmi2CompletedIntegratorStep.is_ok(),
            Call::SetTime => b.fmi2SetTime.is_ok(),
            Call::SetContinuousStates => b.fmi2SetContinuousStates.is_ok(),
            Call::GetDerivatives => b.fmi2GetDerivatives.is_ok(),
            Call::GetEventIndicators => b.fmi2GetEventIndicators.is_ok(),
            Call::GetContinuousStates => b.fmi2GetContinuousStates.is_ok(),
            Call::GetNominalsOfContinuousStates => b.fmi2GetNominalsOfContinuousStates.is_ok(),
            Call::SetRealInputDerivatives => b.fmi2SetRealInputDerivatives.is_ok(),
            Call::GetRealOutputDerivatives => b.fmi2GetRealOutputDerivatives.is_ok(),
            Call::DoStep => b.fmi2DoStep.is_ok(),
            Call::CancelStep => b.fmi2CancelStep.is_ok(),
            Call::GetStatus => b.fmi2GetStatus.is_ok(),
            Call::GetRealStatus => b.fmi2GetRealStatus.is_ok(),
            Call::GetIntegerStatus => b.fmi2GetIntegerStatus.is_ok(),
            Call::GetBooleanStatus => b.fmi2GetBooleanStatus.is_ok(),
            Call::GetStringStatus => b.fmi2GetStringStatus.is_ok(),
        }
    }

    /// The functions an FMU declaring these interfaces must export but
    /// this binary does not.
    pub fn missing(&self, model_exchange: bool, co_simulation: bool) -> Vec<Call> {
        Call::ALL.iter().copied().filter(|c| c.required(model_exchange, co_simulation) && !self.has(*c)).collect()
    }
}

/// An unpacked FMU: its model description and a name index of its
/// variables; the binary is loaded on first use.
pub struct Fmu {
    pub path: PathBuf,
    unpacked: Arc<Unpacked>,
    /// Shared with the master's components (a large one is tens of MB).
    md: std::sync::Arc<ModelDescription>,
    binary: PathBuf,
    library: OnceLock<Arc<Library>>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Fmu({})", self.path.display())
    }
}

/// The fmiVersion attribute of the root element, read without parsing.
fn fmi_version_attr(xml: &str) -> Option<String> {
    let root = xml.find("<fmiModelDescription")?;
    let tag_end = xml[root..].find('>')? + root;
    let tag = &xml[root..tag_end];
    let at = tag.find("fmiVersion")?;
    let rest = tag[at + "fmiVersion".len()..].trim_start().strip_prefix('=')?.trim_start();
    let quote = rest.chars().next()?;
    let rest = &rest[1..];
    Some(rest[..rest.find(quote)?].to_string())
}

/// The binary this process will load: `binaries/<platform>/<id>.<ext>`,
/// present and a shared library for this machine, or a message saying
/// what is there.
fn check_binary(root: &Path, model_identifier: &str) -> Result<PathBuf, String> {
    let platform = Platform::host().ok_or("this platform has no FMI 2.0 binary folder")?;
    let rel = platform.binary_path(model_identifier);
    let path = root.join(&rel);
    if !path.is_file() {
        let mut found: Vec<String> = Vec::new();
        if let Ok(dirs) = std::fs::read_dir(root.join("binaries")) {
            for d in dirs.flatten() {
                let sub = d.file_name().to_string_lossy().into_owned();
                let files: Vec<String> = std::fs::read_dir(d.path())
                    .map(|fs| fs.flatten().map(|f| f.file_name().to_string_lossy().into_owned()).collect())
                    .unwrap_or_default();
                found.push(format!("binaries/{sub}/{{{}}}", files.join(", ")));
            }
        }
        found.sort();
        let held = if found.is_empty() {
            "the FMU has no binaries/ folder".to_string()
        } else {
            format!("it holds {}", found.join(" "))
        };
        return Err(format!("no binary for this platform: {rel} is missing ({held})"));
    }
    let problems = binary::host_problems(&path);
    if problems.is_empty() {
        Ok(path)
    } else {
        Err(format!("{rel} cannot be loaded here: {}", problems.join("; ")))
    }
}

impl Fmu {
    /// Unpack and read an FMU with the given archive limits.
    pub fn open_with(path: &Path, limits: &Limits) -> Result<Arc<Fmu>, LoadError> {
        let shown = path.display().to_string();
        if !path.is_file() {
            return Err(LoadError::Read { path: shown, message: "no such file".into() });
        }
        let dir = tempfile::Builder::new().prefix("mgfmu-fmu-").tempdir().map_err(|e| LoadError::Read {
            path: shown.clone(),
            message: format!("cannot create a temporary folder: {e}"),
        })?;
        let kept = unpack_zip(path, dir.path(), limits, "modelDescription.xml")?;
        let description = |message: String| LoadError::Description { path: shown.clone(), message };
        let xml = kept
            .ok_or_else(|| "the archive has none".to_string())
            .and_then(|bytes| String::from_utf8(bytes).map_err(|e| format!("it is not UTF-8: {e}")))
            .map_err(|e| description(format!("no readable modelDescription.xml: {e}")))?;
        archive::refuse_dtd(xml.as_bytes()).map_err(|m| description(format!("modelDescription.xml {m}")))?;
        // Say what the version is before a parser error about the content.
        if let Some(v) = fmi_version_attr(&xml) {
            if !v.starts_with("2.") {
                return Err(description(format!(
                    "fmiVersion=\"{v}\": this is not an FMI 2.0 FMU (the master runs FMI 2.0 co-simulation FMUs)"
                )));
            }
        }
        let md = ModelDescription::from_xml(&xml).map_err(|e| description(format!("modelDescription.xml: {e}")))?;
        if !md.fmi_version.starts_with("2.") {
            return Err(description(format!("fmiVersion {} is not FMI 2.0", md.fmi_version)));
        }
        let Some(cs) = md.co_simulation.as_ref() else {
            return Err(LoadError::NotCoSimulation { path: shown });
        };
        if !built_by_mgfmu(&md) {
            // The unpacked FMU as its binary may expect it: some read their
            // own model description from beside resources/ at run time.
            std::fs::write(dir.path().join("modelDescription.xml"), xml.as_bytes()).map_err(|e| LoadError::Read {
                path: shown.clone(),
                message: format!("cannot write the unpacked modelDescription.xml: {e}"),
            })?;
        }
        let binary = check_binary(dir.path(), &cs.model_identifier)
            .map_err(|message| LoadError::Binary { path: shown.clone(), message })?;
        Ok(Arc::new(Fmu {
            path: path.to_path_buf(),
            unpacked: Arc::new(Unpacked { dir }),
            md: std::sync::Arc::new(md),
            binary,
            library: OnceLock::new(),
        }))
    }

    pub fn model_description(&self) -> &ModelDescription {
        &self.md
    }

    /// The model description, shared rather than copied.
    pub fn shared_model_description(&self) -> std::sync::Arc<ModelDescription> {
        self.md.clone()
    }

    /// `fmuResourceLocation` for this FMU.
    pub fn resource_uri(&self) -> String {
        file_uri(&self.unpacked.path().join("resources"))
    }

    /// The loaded binary (loaded once).
    pub fn library(&self) -> Result<Arc<Library>, LoadError> {
        if let Some(l) = self.library.get() {
            return Ok(Arc::clone(l));
        }
        let lib =
            Library::open_in(&self.binary, Some(Arc::clone(&self.unpacked))).map_err(|message| LoadError::Binary {
                path: self.path.display().to_string(),
                message: format!("{} cannot be loaded: {message}", self.binary.display()),
            })?;
        Ok(Arc::clone(self.library.get_or_init(|| lib)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_are_percent_encoded() {
        assert_eq!(file_uri(Path::new("/tmp/a b/resources")), "file:///tmp/a%20b/resources");
    }
}
