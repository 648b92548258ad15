//! The shared library: exported functions (dlopen + dlsym, with dladdr to
//! make sure a symbol is the binary's own and not a dependency's), the
//! platform and version strings, instantiation with the XML's GUID and a
//! wrong one, the logger's `componentEnvironment`, and balanced
//! allocateMemory/freeMemory.
//!
//! Everything here runs inside a probe child process (see [`super::probe`]),
//! so a crash in the FMU is reported by the parent instead of killing it.

use super::md::ModelDescription;
use super::probe::Out;
use crate::import_log::{LogEnv, LogRecord};
use fmi_sys::fmi2::*;
use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Which part of the standard declares a function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// FMI 2.0 section 2.1: needed by every FMU.
    Common,
    /// Section 4.2: needed when `<CoSimulation>` is declared.
    CoSimulation,
    /// Section 3.2: needed when `<ModelExchange>` is declared.
    ModelExchange,
}

/// Every function of `fmi2Functions.h`.
pub const FUNCTIONS: &[(&str, Group)] = {
    use Group::*;
    &[
        ("fmi2GetTypesPlatform", Common),
        ("fmi2GetVersion", Common),
        ("fmi2SetDebugLogging", Common),
        ("fmi2Instantiate", Common),
        ("fmi2FreeInstance", Common),
        ("fmi2SetupExperiment", Common),
        ("fmi2EnterInitializationMode", Common),
        ("fmi2ExitInitializationMode", Common),
        ("fmi2Terminate", Common),
        ("fmi2Reset", Common),
        ("fmi2GetReal", Common),
        ("fmi2GetInteger", Common),
        ("fmi2GetBoolean", Common),
        ("fmi2GetString", Common),
        ("fmi2SetReal", Common),
        ("fmi2SetInteger", Common),
        ("fmi2SetBoolean", Common),
        ("fmi2SetString", Common),
        ("fmi2GetFMUstate", Common),
        ("fmi2SetFMUstate", Common),
        ("fmi2FreeFMUstate", Common),
        ("fmi2SerializedFMUstateSize", Common),
        ("fmi2SerializeFMUstate", Common),
        ("fmi2DeSerializeFMUstate", Common),
        ("fmi2GetDirectionalDerivative", Common),
        ("fmi2EnterEventMode", ModelExchange),
        ("fmi2NewDiscreteStates", ModelExchange),
        ("fmi2EnterContinuousTimeMode", ModelExchange),
        ("fmi2CompletedIntegratorStep", ModelExchange),
        ("fmi2SetTime", ModelExchange),
        ("fmi2SetContinuousStates", ModelExchange),
        ("fmi2GetDerivatives", ModelExchange),
        ("fmi2GetEventIndicators", ModelExchange),
        ("fmi2GetContinuousStates", ModelExchange),
        ("fmi2GetNominalsOfContinuousStates", ModelExchange),
        ("fmi2SetRealInputDerivatives", CoSimulation),
        ("fmi2GetRealOutputDerivatives", CoSimulation),
        ("fmi2DoStep", CoSimulation),
        ("fmi2CancelStep", CoSimulation),
        ("fmi2GetStatus", CoSimulation),
        ("fmi2GetRealStatus", CoSimulation),
        ("fmi2GetIntegerStatus", CoSimulation),
        ("fmi2GetBooleanStatus", CoSimulation),
        ("fmi2GetStringStatus", CoSimulation),
    ]
};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;

pub fn status_name(s: fmi2Status) -> String {
    match s {
        0 => "fmi2OK".into(),
        1 => "fmi2Warning".into(),
        2 => "fmi2Discard".into(),
        3 => "fmi2Error".into(),
        4 => "fmi2Fatal".into(),
        5 => "fmi2Pending".into(),
        other => format!("{other} (not an fmi2Status)"),
    }
}

/// OK or Warning: the call did what was asked.
pub fn succeeded(s: fmi2Status) -> bool {
    s == OK || s == WARNING
}

// ---------------------------------------------------------------------------
// Counting memory callbacks

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
    fn dladdr(addr: *const c_void, info: *mut DlInfo) -> c_int;
    // The importer log shim (csrc/log_shim.c), an fmi2CallbackLogger.
    fn mgfmu_log_shim(env: fmi2ComponentEnvironment, instance: fmi2String, status: fmi2Status, category: fmi2String, format: fmi2String, ...);
}

#[repr(C)]
struct DlInfo {
    dli_fname: *const c_char,
    dli_fbase: *mut c_void,
    dli_sname: *const c_char,
    dli_saddr: *mut c_void,
}

static LIVE: Mutex<Option<HashMap<usize, usize>>> = Mutex::new(None);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static BAD_FREES: AtomicUsize = AtomicUsize::new(0);

unsafe extern "C" fn counting_allocate(n: usize, size: usize) -> *mut c_void {
    let p = calloc(n, size);
    if !p.is_null() {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
        live.get_or_insert_with(HashMap::new).insert(p as usize, n.saturating_mul(size));
    }
    p
}

unsafe extern "C" fn counting_free(p: *mut c_void) {
    if p.is_null() {
        return; // free(NULL) is a no-op, as the standard's calloc/free pair implies
    }
    let known = {
        let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
        live.get_or_insert_with(HashMap::new).remove(&(p as usize)).is_some()
    };
    if known {
        free(p);
    } else {
        // Not ours: freeing it would corrupt the heap; count it instead.
        BAD_FREES.fetch_add(1, Ordering::SeqCst);
    }
}

/// (allocations made, still live, frees of pointers we never handed out).
pub fn memory_counts() -> (usize, usize, usize) {
    let live = LIVE.lock().unwrap_or_else(|e| e.into_inner()).as_ref().map_or(0, HashMap::len);
    (ALLOCATIONS.load(Ordering::SeqCst), live, BAD_FREES.load(Ordering::SeqCst))
}

/// After every instance of a probe is freed: the memory callbacks balance.
pub fn check_memory(md: &ModelDescription, out: &mut Out) {
    let (made, live, bad) = memory_counts();
    if live > 0 {
        out.error("FMI2 2.1.5", "allocateMemory/freeMemory", format!("{live} of {made} block(s) from allocateMemory were not returned to freeMemory after fmi2FreeInstance"));
    }
    if bad > 0 {
        out.error("FMI2 2.1.5", "allocateMemory/freeMemory", format!("freeMemory was called {bad} time(s) with a pointer allocateMemory did not return"));
    }
    let ignores = md.co_simulation.as_ref().is_some_and(|k| k.flag("canNotUseMemoryManagementFunctions"));
    if ignores && made > 0 {
        out.warning("FMI2 4.3.1", "<CoSimulation> canNotUseMemoryManagementFunctions", format!("declared true, but the FMU called allocateMemory {made} time(s)"));
    }
}

// ---------------------------------------------------------------------------
// Loading and instantiating

/// A loaded FMU binary with what instantiation needs.
pub struct Fmu {
    pub lib: Fmi2Binding,
    pub path: PathBuf,
    pub guid: String,
    pub resources: CString,
    pub env: Box<LogEnv>,
    pub callbacks: Box<fmi2CallbackFunctions>,
    /// Messages already taken from `env` (by [`Fmu::recent_log`]).
    seen: std::cell::RefCell<Vec<LogRecord>>,
}

/// `file://` URI of a folder (FMI 2.0 section 2.1.5), percent-encoded.
pub fn file_uri(path: &Path) -> String {
    let mut s = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

/// dlopen with every symbol resolved now, so a missing dependency shows here.
pub fn open_library(path: &Path) -> Result<libloading::Library, String> {
    use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
    // SAFETY: loading runs the library's initialisers; that is the point of
    // the probe, and it runs in a child process.
    unsafe { Library::open(Some(path), RTLD_NOW | RTLD_LOCAL) }.map(Into::into).map_err(|e| e.to_string())
}

impl Fmu {
    pub fn load(binary: &Path, root: &Path, md: &ModelDescription) -> Result<Fmu, String> {
        let library = open_library(binary)?;
        // SAFETY: the bindings only look symbols up; calls check presence first.
        let lib = unsafe { Fmi2Binding::from_library(library) }.map_err(|e| e.to_string())?;
        let env = LogEnv::new(None);
        let mut callbacks = Box::new(env.callbacks());
        callbacks.logger = Some(mgfmu_log_shim);
        callbacks.allocateMemory = Some(counting_allocate);
        callbacks.freeMemory = Some(counting_free);
        let resources = CString::new(file_uri(&root.join("resources"))).map_err(|e| e.to_string())?;
        Ok(Fmu {
            lib,
            path: binary.to_path_buf(),
            guid: md.guid().unwrap_or_default().to_string(),
            resources,
            env,
            callbacks,
            seen: Default::default(),
        })
    }

    /// fmi2Instantiate for co-simulation; NULL on failure.
    pub fn instantiate(&self, name: &str, guid: &str, logging_on: bool) -> Option<fmi2Component> {
        let f = self.lib.fmi2Instantiate.as_ref().ok()?;
        let name = CString::new(name).ok()?;
        let guid = CString::new(guid).ok()?;
        // SAFETY: all strings and the callbacks outlive the call; the
        // callbacks live as long as `self`, which outlives the instance.
        let c = unsafe {
            f(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), self.resources.as_ptr(), &*self.callbacks, 0, logging_on as fmi2Boolean)
        };
        (!c.is_null()).then_some(c)
    }

    pub fn free(&self, c: fmi2Component) {
        if let Ok(f) = self.lib.fmi2FreeInstance.as_ref() {
            // SAFETY: c came from fmi2Instantiate of this library.
            unsafe { f(c) }
        }
    }

    /// The last few messages logged since the previous call, for a finding's text.
    pub fn recent_log(&self) -> String {
        let records = self.env.take();
        let tail: Vec<String> = records.iter().rev().take(3).rev().map(|r| r.message.clone()).collect();
        self.seen.borrow_mut().extend(records);
        if tail.is_empty() {
            String::new()
        } else {
            format!("; the FMU logged: {}", tail.join(" | "))
        }
    }

    /// Every message received so far.
    pub fn all_log(&self) -> Vec<LogRecord> {
        let mut all = std::mem::take(&mut *self.seen.borrow_mut());
        all.extend(self.env.take());
        all
    }
}

unsafe fn c_text(p: *const c_char) -> Option<String> {
    (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned())
}

/// Whether the symbol at `addr` lies in the file at `path`.
fn defined_in(addr: *const c_void, path: &Path) -> Option<String> {
    let mut info = DlInfo { dli_fname: std::ptr::null(), dli_fbase: std::ptr::null_mut(), dli_sname: std::ptr::null(), dli_saddr: std::ptr::null_mut() };
    // SAFETY: dladdr only reads the loader's tables.
    if unsafe { dladdr(addr, &mut info) } == 0 || info.dli_fname.is_null() {
        return None;
    }
    // SAFETY: dli_fname is a NUL-terminated string owned by the loader.
    let fname = unsafe { CStr::from_ptr(info.dli_fname) }.to_string_lossy().into_owned();
    let same = std::fs::canonicalize(&fname).ok() == std::fs::canonicalize(path).ok();
    Some(if same { String::new() } else { fname })
}

/// The binary probe.
pub fn probe(md: &ModelDescription, binary: &Path, root: &Path, preloaded: bool, out: &mut Out) {
    out.at("loading the binary");
    let id = md.co_simulation.as_ref().and_then(|k| k.model_identifier.clone()).unwrap_or_default();
    let at_bin = format!("binaries/linux64/{id}.so");
    let symbols = match open_library(binary) {
        Ok(l) => l,
        Err(e) => {
            let tool = md.co_simulation.as_ref().is_some_and(|k| k.flag("needsExecutionTool"));
            let hint = if preloaded { "" } else { "; if it needs its tool's libraries in the process, name them with --preload" };
            if tool {
                // The FMU says it needs its tool; a plain process lacks it.
                out.warning("FMI2 4.3.1", at_bin, format!("cannot be loaded in a process without its execution tool (needsExecutionTool=\"true\"): {e}{hint}"));
            } else {
                out.error("FMI2 2.3", at_bin, format!("cannot be loaded: {e}{hint}"));
            }
            return;
        }
    };
    out.checked("exported functions");
    for &(name, group) in FUNCTIONS {
        let needed = match group {
            Group::Common => true,
            Group::CoSimulation => md.co_simulation.is_some(),
            Group::ModelExchange => md.model_exchange.is_some(),
        };
        let cname = format!("{name}\0");
        // SAFETY: looking a symbol up does not call it.
        let sym = unsafe { symbols.get::<*const c_void>(cname.as_bytes()) };
        let rule = match group {
            Group::Common => "FMI2 2.1",
            Group::CoSimulation => "FMI2 4.2",
            Group::ModelExchange => "FMI2 3.2",
        };
        match sym {
            Err(_) if needed => out.error(rule, at_bin.clone(), format!("{name} is not exported")),
            Err(_) => {}
            Ok(s) => {
                if let Some(other) = defined_in(*s, binary).filter(|o| !o.is_empty()) {
                    out.error(rule, at_bin.clone(), format!("{name} is not the binary's own: it resolves to {other}"));
                }
            }
        }
    }
    let fmu = match Fmu::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => {
            out.error("FMI2 2.3", at_bin, format!("cannot be loaded: {e}"));
            return;
        }
    };
    out.checked("platform and version");
    out.at("fmi2GetTypesPlatform");
    if let Ok(f) = fmu.lib.fmi2GetTypesPlatform.as_ref() {
        // SAFETY: no arguments; returns a static string.
        match unsafe { c_text(f()) } {
            Some(s) if s == "default" => {}
            other => out.error("FMI2 2.1.4", "fmi2GetTypesPlatform", format!("returned {other:?}, not \"default\" (fmi2TypesPlatform)")),
        }
    }
    out.at("fmi2GetVersion");
    if let Ok(f) = fmu.lib.fmi2GetVersion.as_ref() {
        // SAFETY: as above.
        match unsafe { c_text(f()) } {
            Some(s) if s == "2.0" => {}
            other => out.error("FMI2 2.1.4", "fmi2GetVersion", format!("returned {other:?}, not \"2.0\" (fmi2Version)")),
        }
    }
    if fmu.lib.fmi2Instantiate.is_err() || fmu.lib.fmi2FreeInstance.is_err() {
        out.skip("instantiation: fmi2Instantiate or fmi2FreeInstance is missing");
        return;
    }
    out.checked("instantiation");
    out.at("fmi2Instantiate with the XML's guid");
    match fmu.instantiate("check", &fmu.guid, true) {
        Some(c) => {
            out.at("fmi2FreeInstance");
            fmu.free(c);
        }
        None => out.error(
            "FMI2 2.1.5",
            "fmi2Instantiate",
            format!("failed with the modelDescription.xml guid {:?} (does the XML belong to this binary?){}", fmu.guid, fmu.recent_log()),
        ),
    }
    out.at("fmi2Instantiate with a wrong guid");
    let wrong = "{00000000-0000-0000-0000-000000000000}";
    if let Some(c) = fmu.instantiate("check", wrong, true) {
        out.warning("FMI2 2.1.5", "fmi2Instantiate", format!("accepted the wrong guid {wrong}: the FMU does not check fmuGUID against its model"));
        fmu.free(c);
    }
    if !md.co_simulation.as_ref().is_some_and(|k| k.flag("canBeInstantiatedOnlyOncePerProcess")) {
        out.at("two instances at once");
        let a = fmu.instantiate("first", &fmu.guid, false);
        let b = fmu.instantiate("second", &fmu.guid, false);
        if a.is_some() && b.is_none() {
            out.error("FMI2 4.3.1", "<CoSimulation> canBeInstantiatedOnlyOncePerProcess", format!("declared false, but a second instance could not be created while the first was alive{}", fmu.recent_log()));
        }
        for c in [a, b].into_iter().flatten() {
            fmu.free(c);
        }
    }
    check_log_records(&fmu.all_log(), fmu.env.env_ptr(), out);
    check_memory(md, out);
}

fn check_log_records(records: &[LogRecord], env: usize, out: &mut Out) {
    if records.is_empty() {
        out.skip("logger: the FMU sent no message (not even for the wrong guid), so componentEnvironment could not be verified");
        return;
    }
    out.checked("logger");
    let wrong_env = records.iter().filter(|r| r.env != env).count();
    if wrong_env > 0 {
        out.error("FMI2 2.1.5", "logger callback", format!("{wrong_env} of {} message(s) came back with another componentEnvironment than the one passed to fmi2Instantiate", records.len()));
    }
    if let Some(r) = records.iter().find(|r| !(0..=4).contains(&r.status)) {
        out.error("FMI2 2.1.5", "logger callback", format!("status {} is not an fmi2Status (message {:?})", r.status, r.message));
    }
    let names = ["check", "first", "second"];
    if let Some(r) = records.iter().find(|r| !names.contains(&r.instance.as_str())) {
        out.warning("FMI2 2.1.5", "logger callback", format!("instanceName {:?} is not the name the instance was created with", r.instance));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_callbacks_count_leaks_and_foreign_frees() {
        // SAFETY: the callbacks are plain calloc/free wrappers.
        unsafe {
            let a = counting_allocate(4, 8);
            let b = counting_allocate(1, 16);
            assert!(!a.is_null() && !b.is_null());
            counting_free(a);
            counting_free(std::ptr::null_mut());
            let mut on_stack = 0u8;
            counting_free(&mut on_stack as *mut u8 as *mut c_void);
            assert_eq!(memory_counts(), (2, 1, 1));
            counting_free(b);
            assert_eq!(memory_counts(), (2, 0, 1));
        }
    }

    #[test]
    fn resource_uris_are_percent_encoded() {
        assert_eq!(file_uri(Path::new("/tmp/a b/resources")), "file:///tmp/a%20b/resources");
    }
}
