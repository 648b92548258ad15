//! Loading FMI 2.0 Co-Simulation FMUs through the `fmi` crate (rust-fmi).
//!
//! rust-fmi parses the model description and loads the shared library
//! (its function table). What it lacks is filled in here, once, so the rest
//! of the master never works around it:
//!
//! * **Unpacking.** `fmi::import::from_path` extracts with the zip crate's
//!   own rules; we extract with the checker's unpacker ([`crate::archive`])
//!   into a fresh temporary folder (refusing unsafe names, symbolic links,
//!   and archives beyond the size limits), refuse a modelDescription.xml
//!   with a DTD (entity bombs), one that is not FMI 2.0, and an FMU without a
//!   loadable `binaries/linux64/<modelIdentifier>.so`, and hand the folder to
//!   rust-fmi. The folder is removed when the last [`Slave`] of the FMU is
//!   dropped (or at once on any error).
//! * **Lifetime.** An instance reads its `resources/` and runs code from the
//!   unpacked library for as long as it lives; [`Slave`] holds an
//!   `Arc<Fmu>`, so the unpacked FMU outlives every instance made from it.
//! * **Logging.** rust-fmi's instance always gives the FMU its own C logger,
//!   whose Rust side runs `strlen` on the category and instance pointers:
//!   an FMU that logs with a NULL category (pythonfmu does, on an exception
//!   in do_step) crashes the master, and all instances share one global
//!   `log` sink. [`Slave`] therefore instantiates through the FMU's function
//!   table itself, with the crate's importer callbacks (`import_log`): a
//!   NULL-safe shim and a per-instance componentEnvironment.
//! * **Send.** rust-fmi's instance holds raw pointers and is not `Send`;
//!   [`Slave`] is, see the safety note on the impl.
//! * **Slice lengths.** rust-fmi `assert!`s (panics) on a length mismatch
//!   for some calls and does not check others (`get_integer`,
//!   `get_boolean`); every accessor here checks and returns an error.
//! * **Missing functions.** rust-fmi panics when a function the binary does
//!   not export is called; instantiation checks the ones the master uses.
//! * **Errors.** Every failing call becomes an [`FmuCallError`] that names the
//!   instance, the call, the simulation time and the FMU's last log message.

use super::log::FmuMessage;
use crate::import_log::{LogEnv, LogRecord};
use fmi::fmi2::binding;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::{Causality, Fmi2ModelDescription, ScalarVariableElement, Variability};
use fmi::traits::FmiImport;
use std::collections::HashMap;
use std::ffi::CString;
use std::mem::ManuallyDrop;
pub use crate::archive::Limits;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Errors while opening an FMU archive.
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
/// relative path, or why not ([`crate::archive::bad_name`]).
pub fn safe_entry_path(name: &str) -> Result<PathBuf, &'static str> {
    crate::archive::safe_relative_path(name)
}

/// Unpack a zip archive into `dir` with the default limits.
pub fn unpack_zip(archive_path: &Path, dir: &Path) -> Result<(), LoadError> {
    unpack_zip_with(archive_path, dir, &Limits::from_env())
}

/// Unpack a zip archive into `dir` with the shared unpacker
/// ([`crate::archive`]): unsafe names, symbolic links and archives beyond
/// the size limits are refused at the first offending entry.
pub fn unpack_zip_with(archive_path: &Path, dir: &Path, limits: &Limits) -> Result<(), LoadError> {
    let path = archive_path.display().to_string();
    let listing = crate::archive::unpack(archive_path, dir, limits, crate::archive::Policy::StopAtFirstError)
        .map_err(|e| LoadError::Read { path: path.clone(), message: e.to_string() })?;
    match listing.first_error() {
        None => Ok(()),
        Some(issue) => Err(match &issue.entry {
            Some(entry) => LoadError::UnsafeEntry { path, entry: entry.clone(), why: issue.message.clone() },
            None => LoadError::Archive { path, message: issue.message.clone() },
        }),
    }
}

/// The binary rust-fmi will load: `binaries/linux64/<id>.so`, present and
/// a shared object for this machine, or a message saying what is there.
fn check_binary(root: &Path, model_identifier: &str) -> Result<(), String> {
    let platform = crate::archive::PLATFORM;
    let rel = format!("binaries/{platform}/{model_identifier}.so");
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
        let held = if found.is_empty() { "the FMU has no binaries/ folder".to_string() } else { format!("it holds {}", found.join(" ")) };
        return Err(format!("no binary for this platform: {rel} is missing ({held})"));
    }
    let problems = crate::archive::elf_problems(&path);
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("{rel} cannot be loaded here: {}", problems.join("; ")))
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
    /// Unpack and parse an FMU (default archive limits, [`Limits::from_env`]).
    pub fn open(path: &Path) -> Result<Arc<Fmu>, LoadError> {
        Self::open_with(path, &Limits::from_env())
    }

    /// Unpack and parse an FMU with the given archive limits.
    pub fn open_with(path: &Path, limits: &Limits) -> Result<Arc<Fmu>, LoadError> {
        let shown = path.display().to_string();
        if !path.is_file() {
            return Err(LoadError::Read { path: shown, message: "no such file".into() });
        }
        let dir = tempfile::Builder::new()
            .prefix("mgfmu-fmu-")
            .tempdir()
            .map_err(|e| LoadError::Read { path: shown.clone(), message: format!("cannot create a temporary folder: {e}") })?;
        unpack_zip_with(path, dir.path(), limits)?;
        let xml_path = dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path).map_err(|e| LoadError::Description {
            path: shown.clone(),
            message: format!("no readable modelDescription.xml: {e}"),
        })?;
        crate::archive::refuse_dtd(xml.as_bytes())
            .map_err(|m| LoadError::Description { path: shown.clone(), message: format!("modelDescription.xml {m}") })?;
        // fmi-schema reads any fmiVersion into FMI 2.0 structures (or fails
        // with a parser message); say what the version is before that.
        if let Some(v) = fmi_version_attr(&xml) {
            if !v.starts_with("2.") {
                return Err(LoadError::Description {
                    path: shown,
                    message: format!("fmiVersion=\"{v}\": this is not an FMI 2.0 FMU (the master runs FMI 2.0 co-simulation FMUs)"),
                });
            }
        }
        let import = Fmi2Import::new(dir, &xml)
            .map_err(|e| LoadError::Description { path: shown.clone(), message: format!("modelDescription.xml: {e}") })?;
        let md = import.model_description();
        if !md.fmi_version.starts_with("2.") {
            return Err(LoadError::Description {
                path: shown,
                message: format!("fmiVersion {} is not FMI 2.0", md.fmi_version),
            });
        }
        let Some(cs) = md.co_simulation.as_ref() else {
            return Err(LoadError::NotCoSimulation { path: shown });
        };
        check_binary(import.archive_path(), &cs.model_identifier).map_err(|message| LoadError::Binary { path: shown.clone(), message })?;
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
        let inst_err = |message: String, detail: String| LoadError::Instantiate {
            instance: instance_name.to_string(),
            path: self.path.display().to_string(),
            message,
            detail,
        };
        let md = self.import.model_description();
        let cs = md.co_simulation.as_ref().ok_or_else(|| LoadError::NotCoSimulation { path: self.path.display().to_string() })?;
        let binding = self.import.binding(&cs.model_identifier).map_err(|e| inst_err(e.to_string(), String::new()))?;
        let missing: Vec<&str> = [
            ("fmi2Instantiate", binding.fmi2Instantiate.is_ok()),
            ("fmi2FreeInstance", binding.fmi2FreeInstance.is_ok()),
            ("fmi2SetupExperiment", binding.fmi2SetupExperiment.is_ok()),
            ("fmi2EnterInitializationMode", binding.fmi2EnterInitializationMode.is_ok()),
            ("fmi2ExitInitializationMode", binding.fmi2ExitInitializationMode.is_ok()),
            ("fmi2Terminate", binding.fmi2Terminate.is_ok()),
            ("fmi2DoStep", binding.fmi2DoStep.is_ok()),
            ("fmi2GetReal", binding.fmi2GetReal.is_ok()),
            ("fmi2SetReal", binding.fmi2SetReal.is_ok()),
            ("fmi2GetInteger", binding.fmi2GetInteger.is_ok()),
            ("fmi2SetInteger", binding.fmi2SetInteger.is_ok()),
            ("fmi2GetBoolean", binding.fmi2GetBoolean.is_ok()),
            ("fmi2SetBoolean", binding.fmi2SetBoolean.is_ok()),
        ]
        .into_iter()
        .filter(|(_, ok)| !ok)
        .map(|(n, _)| n)
        .collect();
        if !missing.is_empty() {
            return Err(inst_err(format!("the binary does not export {}", missing.join(", ")), String::new()));
        }
        let c = |s: &str, what: &str| CString::new(s).map_err(|_| inst_err(format!("the {what} contains a NUL byte"), String::new()));
        let name_c = c(instance_name, "instance name")?;
        let guid_c = c(&md.guid, "GUID")?;
        let resources_c = c(&self.import.canonical_resource_path_string(), "resource location")?;
        let log = LogEnv::new(None);
        let callbacks = Box::new(log.callbacks());
        let guard_idx = super::guard::register_instance(instance_name);
        super::guard::note_call(guard_idx, "fmi2Instantiate", 0.0);
        // SAFETY: the strings and the callback struct outlive the call; the
        // callback struct and `log` (its componentEnvironment) are kept in
        // the Slave for as long as the instance lives, as FMI 2.0 requires.
        let component = unsafe {
            binding.fmi2Instantiate(
                name_c.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                guid_c.as_ptr(),
                resources_c.as_ptr(),
                &*callbacks as *const binding::fmi2CallbackFunctions,
                0,
                i32::from(logging_on),
            )
        };
        super::guard::note_return();
        let messages: Vec<FmuMessage> = log.take().into_iter().map(|r| message(instance_name, r)).collect();
        if component.is_null() {
            return Err(inst_err(
                "fmi2Instantiate returned NULL".into(),
                detail_text(&messages.iter().map(|m| m.message.clone()).collect::<Vec<_>>()),
            ));
        }
        Ok(Slave {
            binding: ManuallyDrop::new(binding),
            component,
            _callbacks: ManuallyDrop::new(callbacks),
            log: ManuallyDrop::new(log),
            fmu: Arc::clone(self),
            name: instance_name.to_string(),
            guard_idx,
            time: 0.0,
            failed: false,
            fatal: false,
            messages,
        })
    }
}

fn message(instance: &str, r: LogRecord) -> FmuMessage {
    let level = match r.status {
        0 => ::log::Level::Info,
        1 | 2 => ::log::Level::Warn,
        _ => ::log::Level::Error,
    };
    // The FMU names itself in the record; an FMU that passes NULL or
    // another name is still shown under the instance the master made.
    let _ = r.instance;
    FmuMessage { instance: instance.to_string(), level, message: r.message }
}

/// One FMU instance, driven through the FMU's own fmi2 functions (loaded by
/// rust-fmi). Its callbacks are the crate's importer logger
/// ([`crate::import_log`]): a C shim that formats the variadic message
/// safely (NULL strings included) and hands it back with this instance's
/// componentEnvironment, so messages never mix between instances or runs.
/// Drop frees the instance before the callbacks, the log and the FMU (and
/// its unpacked folder) go.
pub struct Slave {
    binding: ManuallyDrop<binding::Fmi2Binding>,
    component: binding::fmi2Component,
    _callbacks: ManuallyDrop<Box<binding::fmi2CallbackFunctions>>,
    log: ManuallyDrop<Box<LogEnv>>,
    fmu: Arc<Fmu>,
    name: String,
    /// This instance in the process guard's flight recorder.
    guard_idx: usize,
    /// The time of the last communication point, for error messages.
    time: f64,
    /// After fmi2Error/fmi2Fatal only fmi2FreeInstance (and, for Error,
    /// fmi2Reset) is allowed; the master must not call fmi2Terminate then.
    failed: bool,
    /// After fmi2Fatal no function of the FMU may be called at all.
    fatal: bool,
    /// Messages the FMU logged, until the master takes them.
    messages: Vec<FmuMessage>,
}

impl Drop for Slave {
    fn drop(&mut self) {
        if self.fatal {
            // FMI 2.0 (2.1.3, fmi2Fatal): "it is not possible to call any
            // other function for any of the FMU instances". The instance,
            // its callbacks and its library are leaked, not freed/unloaded.
            return;
        }
        // SAFETY: `component` came from fmi2Instantiate of this binding and
        // is freed exactly once (fmi2FreeInstance is allowed in every state
        // but after fmi2Fatal); only then do the callbacks, the log and the
        // library go, each exactly once.
        super::guard::note_call(self.guard_idx, "fmi2FreeInstance", self.time);
        unsafe {
            self.binding.fmi2FreeInstance(self.component);
            ManuallyDrop::drop(&mut self._callbacks);
            ManuallyDrop::drop(&mut self.log);
            ManuallyDrop::drop(&mut self.binding);
        }
    }
}

// SAFETY: an FMI 2.0 instance may be used from any thread as long as calls
// on it are not concurrent (FMI 2.0 leaves threading to the environment and
// only forbids simultaneous calls on one instance). Every call on `Slave`
// takes `&mut self`, so no two threads can call into the instance at once;
// the function table and the log environment (a Mutex) are thread-safe.
unsafe impl Send for Slave {}

fn status_name(status: binding::fmi2Status) -> &'static str {
    match status {
        binding::fmi2Status_fmi2OK => "fmi2OK",
        binding::fmi2Status_fmi2Warning => "fmi2Warning",
        binding::fmi2Status_fmi2Discard => "fmi2Discard",
        binding::fmi2Status_fmi2Error => "fmi2Error",
        binding::fmi2Status_fmi2Fatal => "fmi2Fatal",
        binding::fmi2Status_fmi2Pending => "fmi2Pending (asynchronous steps are not supported)",
        _ => "an invalid fmi2Status",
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

    /// The messages the FMU logged since the last call of this.
    pub fn take_messages(&mut self) -> Vec<FmuMessage> {
        std::mem::take(&mut self.messages)
    }

    /// Run one fmi2 call: collect the messages it logged and turn a failing
    /// status into an [`FmuCallError`] that carries them.
    fn call(&mut self, call: &str, f: impl FnOnce(&binding::Fmi2Binding, binding::fmi2Component) -> binding::fmi2Status) -> Result<(), FmuCallError> {
        super::guard::note_call(self.guard_idx, call, self.time);
        let status = f(&self.binding, self.component);
        super::guard::note_return();
        let messages: Vec<FmuMessage> = self.log.take().into_iter().map(|r| message(&self.name, r)).collect();
        let ok = matches!(status, binding::fmi2Status_fmi2OK | binding::fmi2Status_fmi2Warning);
        let out = if ok {
            Ok(())
        } else {
            if matches!(status, binding::fmi2Status_fmi2Error | binding::fmi2Status_fmi2Fatal) {
                self.failed = true;
            }
            if status == binding::fmi2Status_fmi2Fatal {
                self.fatal = true;
            }
            Err(FmuCallError {
                instance: self.name.clone(),
                call: call.to_string(),
                time: self.time,
                status: status_name(status).into(),
                detail: messages.iter().filter(|m| m.level <= ::log::Level::Warn).map(|m| m.message.clone()).collect(),
            })
        };
        self.messages.extend(messages);
        out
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

    // SAFETY (all calls below): `c` is this slave's live component; slices
    // are passed with their own lengths, checked equal first.

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), FmuCallError> {
        self.time = start;
        let (defined, stop) = (i32::from(stop.is_some()), stop.unwrap_or(0.0));
        self.call("fmi2SetupExperiment", |b, c| unsafe { b.fmi2SetupExperiment(c, 0, 0.0, start, defined, stop) })
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), FmuCallError> {
        self.call("fmi2EnterInitializationMode", |b, c| unsafe { b.fmi2EnterInitializationMode(c) })
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), FmuCallError> {
        self.call("fmi2ExitInitializationMode", |b, c| unsafe { b.fmi2ExitInitializationMode(c) })
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), FmuCallError> {
        self.time = t;
        self.call("fmi2DoStep", |b, c| unsafe { b.fmi2DoStep(c, t, h, 1) })?;
        self.time = t + h;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), FmuCallError> {
        self.call("fmi2Terminate", |b, c| unsafe { b.fmi2Terminate(c) })
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2GetReal", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2GetReal", |b, c| unsafe { b.fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2SetReal", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2SetReal", |b, c| unsafe { b.fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2GetInteger", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2GetInteger", |b, c| unsafe { b.fmi2GetInteger(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2SetInteger", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2SetInteger", |b, c| unsafe { b.fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2GetBoolean", vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2GetBoolean", |b, c| unsafe { b.fmi2GetBoolean(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmuCallError> {
        self.check_lengths("fmi2SetBoolean", vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.call("fmi2SetBoolean", |b, c| unsafe { b.fmi2SetBoolean(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    /// Set one variable of any numeric type from an f64 (Booleans: 0/1,
    /// Integers: must be integral).
    pub fn set_value(&mut self, var: &VarInfo, value: f64) -> Result<(), FmuCallError> {
        match var.var_type {
            VarType::Real => self.set_real(&[var.vr], &[value]),
            VarType::Integer | VarType::Enumeration => self.set_integer(&[var.vr], &[value as i32]),
            VarType::Boolean => self.set_boolean(&[var.vr], &[i32::from(value != 0.0)]),
            VarType::String => Err(FmuCallError {
                instance: self.name.clone(),
                call: "fmi2SetString".into(),
                time: self.time,
                status: "not called".into(),
                detail: vec![format!("`{}` is a String; the master sets numbers only", var.name)],
            }),
        }
    }
}
