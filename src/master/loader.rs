//! Loading FMI 2.0 Co-Simulation FMUs through the `fmi` crate (rust-fmi).
//!
//! rust-fmi parses the model description, loads the shared library and
//! wraps the fmi2 calls. What it lacks is filled in here, once, so the rest
//! of the master never works around it:
//!
//! * **Unpacking.** `fmi::import::from_path` extracts with the zip crate's
//!   own rules; we extract ourselves into a fresh temporary folder, refuse
//!   entries that are absolute or climb out with `..`, and hand the folder to
//!   rust-fmi. The folder is removed when the last [`Slave`] of the FMU is
//!   dropped.
//! * **Lifetime.** An instance reads its `resources/` and runs code from the
//!   unpacked library for as long as it lives; [`Slave`] holds an
//!   `Arc<Fmu>`, so the unpacked FMU outlives every instance made from it.
//! * **Send.** rust-fmi's instance holds raw pointers and is not `Send`;
//!   [`Slave`] is, see the safety note on the impl.
//! * **Slice lengths.** rust-fmi `assert!`s (panics) on a length mismatch
//!   for some calls and does not check others (`get_integer`,
//!   `get_boolean`); every accessor here checks and returns an error.
//! * **Errors.** Every failing call becomes an [`FmuCallError`] that names the
//!   instance, the call, the simulation time and the FMU's last log message.

use super::log::{self as mlog, FmuMessage};
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::fmi2::schema::{Causality, Fmi2ModelDescription, ScalarVariableElement, Variability};
use fmi::fmi2::{import::Fmi2Import, Fmi2Error};
use fmi::traits::{FmiImport, FmiInstance};
use fmi::CS;
use std::collections::HashMap;
use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// Errors while opening an FMU archive.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("cannot read FMU {path}: {message}")]
    Read { path: String, message: String },
    #[error("FMU {path}: archive entry `{entry}` {why}; refusing to unpack it")]
    UnsafeEntry { path: String, entry: String, why: &'static str },
    #[error("FMU {path}: {message}")]
    Description { path: String, message: String },
    #[error("FMU {path} has no co-simulation interface (FMI 2.0 CS is required)")]
    NotCoSimulation { path: String },
    #[error("cannot instantiate `{instance}` from {path}: {message}{detail}")]
    Instantiate { instance: String, path: String, message: String, detail: String },
}

/// A failing fmi2 call: which instance, which call, when, what the FMU said.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{instance}: {call} at t = {time} s returned {status}{}", detail_text(.detail))]
pub struct FmuCallError {
    pub instance: String,
    pub call: String,
    pub time: f64,
    /// fmi2Discard, fmi2Error, fmi2Fatal, or a master-side check.
    pub status: String,
    /// The FMU's own error/warning messages logged during the call.
    pub detail: Vec<String>,
}

fn detail_text(detail: &[String]) -> String {
    if detail.is_empty() {
        String::new()
    } else {
        format!(": {}", detail.join("; "))
    }
}

/// The base type of an FMI 2.0 scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl VarType {
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
        }
    }
}

/// What the master needs to know about one variable.
#[derive(Debug, Clone)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `initial` = exact or approx (or unset where the default allows setting).
    pub settable_before_init: bool,
    pub start: Option<f64>,
    pub description: String,
}

impl VarInfo {
    pub fn causality_name(&self) -> String {
        self.causality.to_string()
    }

    /// May this variable be set between communication points (FMI 2.0
    /// section 4.2.4: inputs, and tunable parameters)?
    pub fn settable_during_run(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}

/// An unpacked FMU: the rust-fmi import (which owns the temporary folder)
/// and a name index of its variables.
pub struct Fmu {
    pub path: PathBuf,
    import: Fmi2Import,
    variables: Vec<VarInfo>,
    by_name: HashMap<String, usize>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Fmu({})", self.path.display())
    }
}

/// Is this zip entry name safe to unpack below a folder? Returns the
/// relative path, or why not.
pub fn safe_entry_path(name: &str) -> Result<PathBuf, &'static str> {
    if name.contains('\0') {
        return Err("contains a NUL byte");
    }
    if name.starts_with('/') || name.starts_with('\\') || name.contains(':') {
        return Err("is an absolute path");
    }
    let mut out = PathBuf::new();
    // Zip names use '/', but a hostile archive may use '\' too.
    for part in name.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => return Err("climbs out of the unpack folder with `..`"),
            p => out.push(p),
        }
    }
    for c in out.components() {
        if !matches!(c, Component::Normal(_)) {
            return Err("is not a plain relative path");
        }
    }
    Ok(out)
}

/// Unpack a zip archive into `dir`, refusing unsafe entry names and
/// symbolic links (a link could point outside `dir`).
pub fn unpack_zip(archive_path: &Path, dir: &Path) -> Result<(), LoadError> {
    let path = archive_path.display().to_string();
    let read_err = |message: String| LoadError::Read { path: path.clone(), message };
    let file = std::fs::File::open(archive_path).map_err(|e| read_err(e.to_string()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| read_err(format!("not a zip archive: {e}")))?;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| read_err(e.to_string()))?;
        let name = entry.name().to_string();
        let rel = safe_entry_path(&name).map_err(|why| LoadError::UnsafeEntry { path: path.clone(), entry: name.clone(), why })?;
        if entry.is_symlink() {
            return Err(LoadError::UnsafeEntry { path: path.clone(), entry: name, why: "is a symbolic link" });
        }
        let target = dir.join(&rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(|e| read_err(format!("{}: {e}", target.display())))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| read_err(format!("{}: {e}", parent.display())))?;
        }
        let mut bytes = Vec::with_capacity(entry.size() as usize);
        entry.read_to_end(&mut bytes).map_err(|e| read_err(format!("{name}: {e}")))?;
        std::fs::write(&target, &bytes).map_err(|e| read_err(format!("{}: {e}", target.display())))?;
        #[cfg(unix)]
        if let Some(mode) = entry.unix_mode() {
            use std::os::unix::fs::PermissionsExt;
            // Keep the executable bits, nothing else (no setuid from an archive).
            let _ = std::fs::set_permissions(&target, std::fs::Permissions::from_mode(mode & 0o755));
        }
    }
    Ok(())
}

fn var_info(md: &Fmi2ModelDescription) -> Vec<VarInfo> {
    md.model_variables
        .variables
        .iter()
        .map(|v| {
            let (var_type, start) = match &v.elem {
                ScalarVariableElement::Real(r) => (VarType::Real, r.start),
                ScalarVariableElement::Integer(i) => (VarType::Integer, i.start.map(f64::from)),
                ScalarVariableElement::Boolean(b) => (VarType::Boolean, b.start.map(|b| if b { 1.0 } else { 0.0 })),
                ScalarVariableElement::String => (VarType::String, None),
                ScalarVariableElement::Enumeration => (VarType::Enumeration, None),
            };
            let variability = v.variability.unwrap_or(Variability::Continuous);
            let settable_before_init = variability != Variability::Constant
                && match &v.initial {
                    Some(fmi::fmi2::schema::Initial::Calculated) => false,
                    Some(_) => true,
                    // Defaults (FMI 2.0 table in 2.2.7): inputs and parameters are exact.
                    None => matches!(v.causality, Causality::Input | Causality::Parameter),
                };
            VarInfo {
                name: v.name.clone(),
                vr: v.value_reference,
                var_type,
                causality: v.causality.clone(),
                variability,
                settable_before_init,
                start,
                description: v.description.clone().unwrap_or_default(),
            }
        })
        .collect()
}

impl Fmu {
    /// Unpack and parse an FMU.
    pub fn open(path: &Path) -> Result<Arc<Fmu>, LoadError> {
        let shown = path.display().to_string();
        if !path.is_file() {
            return Err(LoadError::Read { path: shown, message: "no such file".into() });
        }
        let dir = tempfile::Builder::new()
            .prefix("mgfmu-fmu-")
            .tempdir()
            .map_err(|e| LoadError::Read { path: shown.clone(), message: format!("cannot create a temporary folder: {e}") })?;
        unpack_zip(path, dir.path())?;
        let xml_path = dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path).map_err(|e| LoadError::Description {
            path: shown.clone(),
            message: format!("no readable modelDescription.xml: {e}"),
        })?;
        let import = Fmi2Import::new(dir, &xml)
            .map_err(|e| LoadError::Description { path: shown.clone(), message: format!("modelDescription.xml: {e}") })?;
        let md = import.model_description();
        if !md.fmi_version.starts_with("2.") {
            return Err(LoadError::Description {
                path: shown,
                message: format!("fmiVersion {} is not FMI 2.0", md.fmi_version),
            });
        }
        if md.co_simulation.is_none() {
            return Err(LoadError::NotCoSimulation { path: shown });
        }
        let variables = var_info(md);
        let by_name = variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        Ok(Arc::new(Fmu { path: path.to_path_buf(), import, variables, by_name }))
    }

    pub fn model_description(&self) -> &Fmi2ModelDescription {
        self.import.model_description()
    }

    pub fn model_name(&self) -> &str {
        &self.model_description().model_name
    }

    pub fn variables(&self) -> &[VarInfo] {
        &self.variables
    }

    pub fn variable(&self, name: &str) -> Option<&VarInfo> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The unpacked folder (removed when the last user drops the FMU).
    pub fn unpacked_dir(&self) -> &Path {
        self.import.archive_path()
    }

    /// Instantiate a co-simulation slave.
    pub fn instantiate(self: &Arc<Fmu>, instance_name: &str, logging_on: bool) -> Result<Slave, LoadError> {
        mlog::install();
        let result = self.import.instantiate_cs(instance_name, false, logging_on);
        let messages = mlog::take_thread_messages();
        match result {
            Ok(instance) => {
                Ok(Slave {
                    instance,
                    fmu: Arc::clone(self),
                    name: instance_name.to_string(),
                    time: 0.0,
                    failed: false,
                    messages,
                })
            }
            Err(e) => Err(LoadError::Instantiate {
                instance: instance_name.to_string(),
                path: self.path.display().to_string(),
                message: e.to_string(),
                detail: detail_text(&messages.iter().map(|m| m.message.clone()).collect::<Vec<_>>()),
            }),
        }
    }
}

/// One FMU instance. Field order matters: `instance` is dropped (and
/// `fmi2FreeInstance` called) before `fmu` may remove the unpacked folder.
pub struct Slave {
    instance: Instance<CS>,
    fmu: Arc<Fmu>,
    name: String,
    /// The time of the last communication point, for error messages.
    time: f64,
    /// After fmi2Error/fmi2Fatal only fmi2FreeInstance (and, for Error,
    /// fmi2Reset) is allowed; the master must not call fmi2Terminate then.
    failed: bool,
    /// Messages the FMU logged, until the master takes them.
    messages: Vec<FmuMessage>,
}

// SAFETY: an FMI 2.0 instance may be used from any thread as long as calls
// on it are not concurrent (FMI 2.0 leaves threading to the environment and
// only forbids simultaneous calls on one instance). `Slave` hands out no
// shared references to the instance that could be used concurrently: every
// call takes `&mut self`. The function table (libloading) and the
// model-description data are immutable and `Send`.
unsafe impl Send for Slave {}

fn status_name(e: &Fmi2Error) -> String {
    match e {
        Fmi2Error::Discard => "fmi2Discard".into(),
        Fmi2Error::Error => "fmi2Error".into(),
        Fmi2Error::Fatal => "fmi2Fatal".into(),
        other => other.to_string(),
    }
}

impl Slave {
    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn has_failed(&self) -> bool {
        self.failed
    }

    fn error(&self, call: &str, status: String, messages: &[FmuMessage]) -> FmuCallError {
        FmuCallError {
            instance: self.name.clone(),
            call: call.to_string(),
            time: self.time,
            status,
            detail: messages.iter().filter(|m| m.level <= ::log::Level::Warn).map(|m| m.message.clone()).collect(),
        }
    }

    /// Run one fmi2 call: collect the messages it logged, forward them to the
    /// user, and turn a failing status into an [`FmuCallError`].
    fn call<T>(&mut self, call: &str, f: impl FnOnce(&mut Instance<CS>) -> Result<T, Fmi2Error>) -> Result<T, FmuCallError> {
        let _ = mlog::take_thread_messages();
        let result = f(&mut self.instance);
        let messages = mlog::take_thread_messages();
        let out = match result {
            Ok(v) => Ok(v),
            Err(e) => {
                if matches!(e, Fmi2Error::Error | Fmi2Error::Fatal) {
                    self.failed = true;
                }
                Err(self.error(call, status_name(&e), &messages))
            }
        };
        self.messages.extend(messages);
        out
    }

    /// The messages the FMU logged since the last call of this.
    pub fn take_messages(&mut self) -> Vec<FmuMessage> {
        std::mem::take(&mut self.messages)
    }

    fn check_lengths(&self, call: &str, vrs: usize, values: usize) -> Result<(), FmuCallError> {
        if vrs == values {
            Ok(())
        } else {
            Err(FmuCallError {
                instance: self.name.clone(),
                call: call.into(),
                time: self.time,
                status: "not called".into(),
                detail: vec![format!("{vrs} value references but {values} values")],
            })
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuCallError> {
        self.time = start;
        self.call("fmi2SetupExperiment", |i| i.setup_experiment(None, start, stop)).map(|_| ())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), FmuCallError> {
        self.call("fmi2EnterInitializationMode", |i| Common::enter_initialization_mode(i)).map(|_| ())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), FmuCallError> {
        self.call("fmi2ExitInitializationMode", |i| Common::exit_initialization_mode(i)).map(|_| ())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmuCallError> {
        self.time = t;
        self.call("fmi2DoStep", |i| i.do_step(t, h, true)).map(|_| ())?;
        self.time = t + h;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), FmuCallError> {
        self.call("fmi2Terminate", |i| Common::terminate(i)).map(|_| ())
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2GetReal", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2GetReal", |i| i.get_real(vrs, out)).map(|_| ())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2SetReal", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2SetReal", |i| i.set_real(vrs, values)).map(|_| ())
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2GetInteger", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2GetInteger", |i| i.get_integer(vrs, out)).map(|_| ())
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2SetInteger", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2SetInteger", |i| i.set_integer(vrs, values)).map(|_| ())
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2GetBoolean", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2GetBoolean", |i| i.get_boolean(vrs, out)).map(|_| ())
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2SetBoolean", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2SetBoolean", |i| i.set_boolean(vrs, values)).map(|_| ())
    }

    /// Set one variable of any numeric type from an f64 (Booleans: 0/1,
    /// Integers: must be integral).
    pub fn set_value(&mut self, var: &VarInfo, value: f64) -> Result<(), FmuCallError> {
        match var.var_type {
            VarType::Real => self.set_real(&[var.vr], &[value]),
            VarType::Integer | VarType::Enumeration => self.set_integer(&[var.vr], &[value as i32]),
            VarType::Boolean => self.set_boolean(&[var.vr], &[(value != 0.0) as i32]),
            VarType::String => Err(FmuCallError {
                instance: self.name.clone(),
                call: "fmi2SetString".into(),
                time: self.time,
                status: "not called".into(),
                detail: vec![format!("`{}` is a String; the master sets numbers only", var.name)],
            }),
        }
    }

    /// The FMI version string the library reports.
    pub fn version(&self) -> String {
        FmiInstance::get_version(&self.instance).to_string()
    }
}
