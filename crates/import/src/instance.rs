//! One FMU instance, driven through its binary's fmi2 function table. Used
//! by the master, the checker's probes, the tests and the examples alike.
//!
//! * **Callbacks**: the importer logger ([`crate::log`]): a C shim formats
//!   the variadic message safely (NULL strings included) and hands it back
//!   with this instance's `componentEnvironment`, so messages never mix
//!   between instances or runs. Memory callbacks are calloc/free unless
//!   the caller brings its own (the checker counts them).
//! * **Missing functions**: a call to a function the binary does not export
//!   is an error naming it, never a panic.
//! * **Errors**: every failing call becomes a [`CallError`] that names the
//!   instance, the call, the simulation time and what the FMU logged.
//! * **Fatal**: after fmi2Fatal no function may be called (FMI 2.0 section
//!   2.1.3); the instance is then leaked rather than freed.
//! * **Flight recorder**: with a [`CallRecorder`], every call is noted
//!   before it is made, for the crash guard.

use crate::fmu::Library;
use crate::log::{LogEnv, LogRecord};
use crate::recorder::CallRecorder;
use fmi::fmi2::binding::{
    self as b, fmi2CallbackAllocateMemory, fmi2CallbackFreeMemory, fmi2CallbackFunctions, fmi2Component, Fmi2Binding,
};
use mgfmu_fmi2::{Call, Interface, Status};
use std::ffi::CString;
use std::mem::ManuallyDrop;
use std::sync::Arc;

/// A failing fmi2 call: which instance, which call, when, what the FMU said.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{instance}: {call} at t = {time} s returned {status}{}", detail_text(.detail))]
pub struct CallError {
    pub instance: String,
    pub call: &'static str,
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

/// fmi2Instantiate returned NULL, or could not be called.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{message}{}", detail_text(.detail))]
pub struct InstantiateError {
    message: String,
    /// What the FMU logged.
    pub detail: Vec<String>,
    pub records: Vec<LogRecord>,
}

/// How to instantiate.
#[derive(Clone, Default)]
pub struct Options {
    pub interface: Option<Interface>,
    pub logging_on: bool,
    /// allocateMemory/freeMemory; calloc/free when `None`.
    pub memory: Option<(fmi2CallbackAllocateMemory, fmi2CallbackFreeMemory)>,
    pub recorder: Option<Arc<CallRecorder>>,
}

fn status_of(code: b::fmi2Status) -> Result<Status, String> {
    Status::from_code(i64::from(code)).ok_or_else(|| format!("{code} (not an fmi2Status)"))
}

pub struct Instance {
    library: Arc<Library>,
    component: fmi2Component,
    callbacks: ManuallyDrop<Box<fmi2CallbackFunctions>>,
    log: ManuallyDrop<Box<LogEnv>>,
    name: String,
    recorder: Option<(Arc<CallRecorder>, usize)>,
    /// The time of the last communication point, for error messages.
    time: f64,
    /// After fmi2Error/fmi2Fatal only fmi2FreeInstance (and, for Error,
    /// fmi2Reset) is allowed; the master must not call fmi2Terminate then.
    failed: bool,
    /// After fmi2Fatal no function of the FMU may be called at all.
    fatal: bool,
    /// What the FMU logged, until taken.
    records: Vec<LogRecord>,
}

// SAFETY: an FMI 2.0 instance may be used from any thread as long as calls
// on it are not concurrent (FMI 2.0 leaves threading to the environment and
// only forbids simultaneous calls on one instance). Every call takes
// `&mut self`, so no two threads can call into the instance at once; the
// function table and the log environment (a Mutex) are thread-safe.
unsafe impl Send for Instance {}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.fatal {
            // FMI 2.0 (2.1.3, fmi2Fatal): "it is not possible to call any
            // other function for any of the FMU instances". The instance, its
            // callbacks and its library are leaked, not freed/unloaded.
            std::mem::forget(Arc::clone(&self.library));
            return;
        }
        if let Some((r, idx)) = &self.recorder {
            r.enter(*idx, Call::FreeInstance, self.time);
        }
        if let Ok(free) = self.library.binding().fmi2FreeInstance.as_ref() {
            // SAFETY: `component` came from fmi2Instantiate of this library
            // and is freed exactly once.
            unsafe { free(self.component) };
        }
        if let Some((r, _)) = &self.recorder {
            r.leave();
        }
        // SAFETY: the instance is gone: nothing refers to its callbacks now.
        unsafe {
            ManuallyDrop::drop(&mut self.callbacks);
            ManuallyDrop::drop(&mut self.log);
        }
    }
}

impl Instance {
    /// fmi2Instantiate.
    pub fn new(
        library: &Arc<Library>,
        name: &str,
        guid: &str,
        resource_uri: &str,
        options: &Options,
    ) -> Result<Instance, InstantiateError> {
        let fail = |message: String, records: Vec<LogRecord>| InstantiateError {
            message,
            detail: records.iter().map(|r| r.message.clone()).collect(),
            records,
        };
        let Ok(instantiate) = library.binding().fmi2Instantiate.as_ref() else {
            return Err(fail("the binary does not export fmi2Instantiate".into(), Vec::new()));
        };
        let c = |s: &str, what: &str| {
            CString::new(s).map_err(|_| fail(format!("the {what} contains a NUL byte"), Vec::new()))
        };
        let name_c = c(name, "instance name")?;
        let guid_c = c(guid, "GUID")?;
        let resources_c = c(resource_uri, "resource location")?;
        let log = LogEnv::new(None);
        let mut callbacks = Box::new(log.callbacks());
        if let Some((allocate, free)) = options.memory {
            callbacks.allocateMemory = allocate;
            callbacks.freeMemory = free;
        }
        let fmu_type = match options.interface.unwrap_or(Interface::CoSimulation) {
            Interface::ModelExchange => b::fmi2Type_fmi2ModelExchange,
            _ => b::fmi2Type_fmi2CoSimulation,
        };
        let recorder = options.recorder.as_ref().map(|r| (Arc::clone(r), r.register(name)));
        if let Some((r, idx)) = &recorder {
            r.enter(*idx, Call::Instantiate, 0.0);
        }
        // SAFETY: the strings and the callback struct outlive the call; the
        // callbacks and `log` (their componentEnvironment) are kept in the
        // instance for as long as it lives, as FMI 2.0 requires.
        let component = unsafe {
            instantiate(
                name_c.as_ptr(),
                fmu_type,
                guid_c.as_ptr(),
                resources_c.as_ptr(),
                &*callbacks as *const fmi2CallbackFunctions,
                0,
                i32::from(options.logging_on),
            )
        };
        if let Some((r, _)) = &recorder {
            r.leave();
        }
        let records = log.take();
        if component.is_null() {
            return Err(fail("fmi2Instantiate returned NULL".into(), records));
        }
        Ok(Instance {
            library: Arc::clone(library),
            component,
            callbacks: ManuallyDrop::new(callbacks),
            log: ManuallyDrop::new(log),
            name: name.to_string(),
            recorder,
            time: 0.0,
            failed: false,
            fatal: false,
            records,
        })
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn library(&self) -> &Arc<Library> {
        &self.library
    }

    /// The componentEnvironment this instance was given.
    pub fn environment(&self) -> usize {
        self.log.env_ptr()
    }

    pub fn has_failed(&self) -> bool {
        self.failed
    }

    pub fn is_fatal(&self) -> bool {
        self.fatal
    }

    /// The messages the FMU logged since the last call of this.
    pub fn take_records(&mut self) -> Vec<LogRecord> {
        self.records.extend(self.log.take());
        std::mem::take(&mut self.records)
    }

    /// Run one fmi2 call: note it in the flight recorder, collect what the
    /// FMU logged, and return the status as the FMU gave it (or an error for
    /// a missing function or a status that is not an fmi2Status). After
    /// fmi2Fatal nothing is called.
    pub fn status(
        &mut self,
        call: Call,
        f: impl FnOnce(&Fmi2Binding, fmi2Component) -> Option<b::fmi2Status>,
    ) -> Result<Status, CallError> {
        if self.fatal {
            return Err(self.refused(call, "not called", "the instance returned fmi2Fatal earlier"));
        }
        if let Some((r, idx)) = &self.recorder {
            r.enter(*idx, call, self.time);
        }
        let code = f(self.library.binding(), self.component);
        if let Some((r, _)) = &self.recorder {
            r.leave();
        }
        self.records.extend(self.log.take());
        let Some(code) = code else {
            return Err(self.refused(call, "not called", &format!("the binary does not export {call}")));
        };
        let status = status_of(code)
            .map_err(|s| self.refused(call, &s, "the FMU returned a value that is not an fmi2Status"))?;
        if matches!(status, Status::Error | Status::Fatal) {
            self.failed = true;
        }
        if status == Status::Fatal {
            self.fatal = true;
        }
        Ok(status)
    }

    fn refused(&self, call: Call, status: &str, why: &str) -> CallError {
        CallError {
            instance: self.name.clone(),
            call: call.name(),
            time: self.time,
            status: status.into(),
            detail: vec![why.into()],
        }
    }

    /// As [`Instance::status`], with anything but OK and Warning an error
    /// carrying the FMU's error and warning messages of the call.
    fn check(
        &mut self,
        call: Call,
        f: impl FnOnce(&Fmi2Binding, fmi2Component) -> Option<b::fmi2Status>,
    ) -> Result<(), CallError> {
        let before = self.records.len();
        let status = self.status(call, f)?;
        if status.succeeded() {
            return Ok(());
        }
        let status = match status {
            Status::Pending => "fmi2Pending (asynchronous steps are not supported)".to_string(),
            s => s.name().to_string(),
        };
        let detail = self.records[before..].iter().filter(|r| r.status >= 1).map(|r| r.message.clone()).collect();
        Err(CallError { instance: self.name.clone(), call: call.name(), time: self.time, status, detail })
    }

    fn check_lengths(&self, call: Call, vrs: usize, values: usize) -> Result<(), CallError> {
        if vrs == values {
            Ok(())
        } else {
            Err(self.refused(call, "not called", &format!("{vrs} value references but {values} values")))
        }
    }

    // SAFETY (all calls below): `c` is this instance's live component;
    // slices are passed with their own lengths, checked equal first.

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<(), CallError> {
        self.time = start;
        let (td, tol) = (i32::from(tolerance.is_some()), tolerance.unwrap_or(0.0));
        let (sd, stop) = (i32::from(stop.is_some()), stop.unwrap_or(0.0));
        self.check(Call::SetupExperiment, |b, c| {
            Some(unsafe { (b.fmi2SetupExperiment.as_ref().ok()?)(c, td, tol, start, sd, stop) })
        })
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        self.check(Call::EnterInitializationMode, |b, c| {
            Some(unsafe { (b.fmi2EnterInitializationMode.as_ref().ok()?)(c) })
        })
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        self.check(Call::ExitInitializationMode, |b, c| {
            Some(unsafe { (b.fmi2ExitInitializationMode.as_ref().ok()?)(c) })
        })
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        self.time = t;
        self.check(Call::DoStep, |b, c| Some(unsafe { (b.fmi2DoStep.as_ref().ok()?)(c, t, h, 1) }))?;
        self.time = t + h;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        self.check(Call::Terminate, |b, c| Some(unsafe { (b.fmi2Terminate.as_ref().ok()?)(c) }))
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        self.check_lengths(Call::GetReal, vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.check(Call::GetReal, |b, c| {
            Some(unsafe { (b.fmi2GetReal.as_ref().ok()?)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
        })
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        self.check_lengths(Call::SetReal, vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.check(Call::SetReal, |b, c| {
            Some(unsafe { (b.fmi2SetReal.as_ref().ok()?)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
        })
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        self.check_lengths(Call::GetInteger, vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.check(Call::GetInteger, |b, c| {
            Some(unsafe { (b.fmi2GetInteger.as_ref().ok()?)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
        })
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        self.check_lengths(Call::SetInteger, vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.check(Call::SetInteger, |b, c| {
            Some(unsafe { (b.fmi2SetInteger.as_ref().ok()?)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
        })
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        self.check_lengths(Call::GetBoolean, vrs.len(), out.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.check(Call::GetBoolean, |b, c| {
            Some(unsafe { (b.fmi2GetBoolean.as_ref().ok()?)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) })
        })
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        self.check_lengths(Call::SetBoolean, vrs.len(), values.len())?;
        if vrs.is_empty() {
            return Ok(());
        }
        self.check(Call::SetBoolean, |b, c| {
            Some(unsafe { (b.fmi2SetBoolean.as_ref().ok()?)(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
        })
    }
}
