//! The shared library: exported functions (dlopen + dlsym, with dladdr to
//! make sure a symbol is the binary's own and not a dependency's), the
//! platform and version strings, instantiation with the XML's GUID and a
//! wrong one, the logger's `componentEnvironment`, and balanced
//! allocateMemory/freeMemory.
//!
//! Everything here runs inside a probe child process (see [`super::probe`]),
//! so a crash in the FMU is reported by the parent instead of killing it.

use super::probe::{Model, Out};
use mgfmu_fmi2::md::Capabilities;
use mgfmu_fmi2::{Call, Interface, ModelDescription, Status};
use mgfmu_import::binding::{fmi2Component, Fmi2Binding};
use mgfmu_import::{file_uri, CallError, Instance, InstantiateError, Library, LogRecord, Options};
use std::collections::HashMap;
use std::ffi::{c_char, c_void, CStr};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// What one raw fmi2 call returned, as the FMU gave it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Answer {
    Status(Status),
    /// A return value that is not an fmi2Status, as text.
    NotAStatus(String),
}

impl Answer {
    /// OK or Warning: the call did what was asked.
    pub(crate) fn succeeded(&self) -> bool {
        matches!(self, Answer::Status(s) if s.succeeded())
    }

    pub(crate) fn is(&self, status: Status) -> bool {
        *self == Answer::Status(status)
    }

    pub(crate) fn name(&self) -> String {
        match self {
            Answer::Status(s) => s.name().to_string(),
            Answer::NotAStatus(text) => text.clone(),
        }
    }
}

/// Make one raw fmi2 call through the instance (flight recorder, log
/// records) and return what the FMU answered; `None` when the binary does
/// not export the function, or the instance returned fmi2Fatal before
/// (nothing may be called after that).
pub(crate) fn answer(
    instance: &mut Instance,
    call: Call,
    f: impl FnOnce(&Fmi2Binding, fmi2Component) -> Option<mgfmu_import::binding::fmi2Status>,
) -> Option<Answer> {
    if !instance.library().has(call) || instance.is_fatal() {
        return None;
    }
    match instance.status(call, f) {
        Ok(s) => Some(Answer::Status(s)),
        // Presence and fatality were ruled out above: what is left is a
        // return value outside fmi2Status.
        Err(CallError { status, .. }) => Some(Answer::NotAStatus(status)),
    }
}

/// `raw!(instance, DoStep, fmi2DoStep(t, h, 1))`: call an fmi2 function
/// with the instance's component first, through [`answer`].
macro_rules! raw {
    ($instance:expr, $call:ident, $f:ident ( $($a:expr),* $(,)? )) => {
        $crate::binary::answer($instance, mgfmu_fmi2::Call::$call, |b, c| {
            let f = b.$f.as_ref().ok()?;
            // SAFETY: the arguments follow fmi2Functions.h, `c` is the
            // instance's live component and buffers are sized by the caller.
            Some(unsafe { f(c $(, $a)*) })
        })
    };
}
pub(crate) use raw;

// ---------------------------------------------------------------------------
// Counting memory callbacks

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

static LIVE: Mutex<Option<HashMap<usize, usize>>> = Mutex::new(None);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static BAD_FREES: AtomicUsize = AtomicUsize::new(0);

unsafe extern "C" fn counting_allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc accepts any sizes.
    let p = unsafe { calloc(n, size) };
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
        // SAFETY: `p` came from calloc in counting_allocate and is freed once.
        unsafe { free(p) };
    } else {
        // Not ours: freeing it would corrupt the heap; count it instead.
        BAD_FREES.fetch_add(1, Ordering::SeqCst);
    }
}

/// (allocations made, still live, frees of pointers we never handed out).
fn memory_counts() -> (usize, usize, usize) {
    let live = LIVE.lock().unwrap_or_else(|e| e.into_inner()).as_ref().map_or(0, HashMap::len);
    (ALLOCATIONS.load(Ordering::SeqCst), live, BAD_FREES.load(Ordering::SeqCst))
}

/// After every instance of a probe is freed: the memory callbacks balance.
fn check_memory(md: &ModelDescription, out: &mut Out) {
    let (made, live, bad) = memory_counts();
    if live > 0 {
        let message = format!(
            "{live} of {made} block(s) from allocateMemory were not returned to freeMemory after fmi2FreeInstance"
        );
        out.error("FMI2 2.1.5", "allocateMemory/freeMemory", message);
    }
    if bad > 0 {
        let message = format!("freeMemory was called {bad} time(s) with a pointer allocateMemory did not return");
        out.error("FMI2 2.1.5", "allocateMemory/freeMemory", message);
    }
    let ignores = md.co_simulation.as_ref().is_some_and(|k| k.can_not_use_memory_management_functions());
    if ignores && made > 0 {
        let message = format!("declared true, but the FMU called allocateMemory {made} time(s)");
        out.warning("FMI2 4.3.1", "<CoSimulation> canNotUseMemoryManagementFunctions", message);
    }
}

/// [`check_memory`] once the probe's instance is gone; an instance that
/// returned fmi2Fatal is never freed, so its blocks say nothing.
pub(crate) fn check_memory_after(instance: Instance, md: &ModelDescription, out: &mut Out) {
    let fatal = instance.is_fatal();
    drop(instance);
    if fatal {
        out.skip("memory callbacks: an instance returned fmi2Fatal, so it was not freed");
    } else {
        check_memory(md, out);
    }
}

// ---------------------------------------------------------------------------
// Loading and instantiating

/// A loaded FMU binary with what every instantiation of a probe needs.
pub(crate) struct Loaded {
    library: Arc<Library>,
    pub(crate) guid: String,
    resource_uri: String,
}

impl Loaded {
    pub(crate) fn load(binary: &Path, root: &Path, md: &ModelDescription) -> Result<Loaded, String> {
        let library = Library::open(binary)?;
        Ok(Loaded { library, guid: md.guid.clone(), resource_uri: file_uri(&root.join("resources")) })
    }

    /// fmi2Instantiate for co-simulation, with the counting memory callbacks.
    pub(crate) fn instantiate(&self, name: &str, guid: &str, logging_on: bool) -> Result<Instance, InstantiateError> {
        self.instantiate_as(Interface::CoSimulation, name, guid, logging_on)
    }

    /// fmi2Instantiate for either interface, with the counting memory callbacks.
    pub(crate) fn instantiate_as(
        &self,
        interface: Interface,
        name: &str,
        guid: &str,
        logging_on: bool,
    ) -> Result<Instance, InstantiateError> {
        let options = Options {
            interface: Some(interface),
            logging_on,
            memory: Some((Some(counting_allocate), Some(counting_free))),
            recorder: None,
        };
        Instance::new(&self.library, name, guid, &self.resource_uri, &options)
    }
}

/// "; the FMU logged: a | b | c" with the last three messages, for a
/// finding's text.
fn log_note<'m>(messages: impl IntoIterator<Item = &'m str>) -> String {
    let all: Vec<&str> = messages.into_iter().collect();
    let tail = &all[all.len().saturating_sub(3)..];
    if tail.is_empty() {
        String::new()
    } else {
        format!("; the FMU logged: {}", tail.join(" | "))
    }
}

/// The messages logged since the last look, as a [`log_note`].
pub(crate) fn recent_log(instance: &mut Instance) -> String {
    let records = instance.take_records();
    log_note(records.iter().map(|r| r.message.as_str()))
}

/// The messages of a failed fmi2Instantiate, as a [`log_note`].
pub(crate) fn instantiate_log(e: &InstantiateError) -> String {
    log_note(e.detail.iter().map(String::as_str))
}

unsafe fn c_text(p: *const c_char) -> Option<String> {
    // SAFETY: the caller passes NULL or a NUL-terminated string.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

#[cfg(unix)]
mod symbols {
    use std::ffi::{c_char, c_int, c_void, CStr};
    use std::path::Path;

    extern "C" {
        fn dladdr(addr: *const c_void, info: *mut DlInfo) -> c_int;
    }

    #[repr(C)]
    struct DlInfo {
        dli_fname: *const c_char,
        dli_fbase: *mut c_void,
        dli_sname: *const c_char,
        dli_saddr: *mut c_void,
    }

    /// dlopen with every symbol resolved now (a missing dependency shows
    /// here) and local to the binary, as the importer loads it.
    pub(crate) fn open(path: &Path) -> Result<libloading::Library, String> {
        use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
        // SAFETY: loading runs the library's initialisers; that is the point
        // of the probe, and it runs in a child process.
        unsafe { Library::open(Some(path), RTLD_NOW | RTLD_LOCAL) }.map(Into::into).map_err(|e| e.to_string())
    }

    /// The file that defines the symbol at `addr`, when it is not `path`
    /// (`Some("")` when it is, `None` when the loader cannot say).
    pub(crate) fn defined_in(addr: *const c_void, path: &Path) -> Option<String> {
        let mut info = DlInfo {
            dli_fname: std::ptr::null(),
            dli_fbase: std::ptr::null_mut(),
            dli_sname: std::ptr::null(),
            dli_saddr: std::ptr::null_mut(),
        };
        // SAFETY: dladdr only reads the loader's tables into `info`.
        if unsafe { dladdr(addr, &mut info) } == 0 || info.dli_fname.is_null() {
            return None;
        }
        // SAFETY: dli_fname is a NUL-terminated string owned by the loader.
        let fname = unsafe { CStr::from_ptr(info.dli_fname) }.to_string_lossy().into_owned();
        let same = std::fs::canonicalize(&fname).ok() == std::fs::canonicalize(path).ok();
        Some(if same { String::new() } else { fname })
    }
}

#[cfg(not(unix))]
mod symbols {
    use std::ffi::c_void;
    use std::path::Path;

    fn open(path: &Path) -> Result<libloading::Library, String> {
        // SAFETY: as on unix: loading runs the initialisers, in the child.
        unsafe { libloading::Library::new(path) }.map_err(|e| e.to_string())
    }

    /// No dladdr here: every symbol counts as the binary's own.
    fn defined_in(_: *const c_void, _: &Path) -> Option<String> {
        None
    }
}

/// What the FMU logged through one instantiation, with the environment
/// that instantiation passed (`None` when fmi2Instantiate failed: the
/// instance and its environment are gone).
struct Heard {
    records: Vec<LogRecord>,
    env: Option<usize>,
}

impl Heard {
    fn from_instance(mut instance: Instance) -> Heard {
        let records = instance.take_records();
        Heard { records, env: Some(instance.environment()) }
    }

    fn from_failure(e: InstantiateError) -> Heard {
        Heard { records: e.records, env: None }
    }
}

/// The binary probe.
pub(crate) fn probe(model: &Model, binary: &Path, root: &Path, preloaded: bool, out: &mut Out) {
    let md = &model.md;
    out.at("loading the binary");
    let id = md.co_simulation.as_ref().map_or("", |k| k.model_identifier.as_str());
    let at_bin = mgfmu_import::Platform::host().map_or_else(|| binary.display().to_string(), |p| p.binary_path(id));
    let symbols = match symbols::open(binary) {
        Ok(l) => l,
        Err(e) => return report_unloadable(md, &at_bin, &e, preloaded, out),
    };
    out.checked("exported functions");
    check_exports(md, &symbols, binary, &at_bin, out);
    let loaded = match Loaded::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => {
            out.error("FMI2 2.3", at_bin, format!("cannot be loaded: {e}"));
            return;
        }
    };
    out.checked("platform and version");
    check_platform_and_version(loaded.library.binding(), out);
    if !loaded.library.has(Call::Instantiate) || !loaded.library.has(Call::FreeInstance) {
        out.skip("instantiation: fmi2Instantiate or fmi2FreeInstance is missing");
        return;
    }
    out.checked("instantiation");
    let heard = check_instantiation(md, &loaded, out);
    check_log_records(&heard, out);
    check_memory(md, out);
}

/// A binary the loader refuses: an error, or a warning when the FMU says
/// it needs its tool (a plain process lacks it).
fn report_unloadable(md: &ModelDescription, at_bin: &str, e: &str, preloaded: bool, out: &mut Out) {
    let tool = md.co_simulation.as_ref().is_some_and(|k| k.needs_execution_tool());
    let hint =
        if preloaded { "" } else { "; if it needs its tool's libraries in the process, name them with --preload" };
    if tool {
        let message = format!(
            "cannot be loaded in a process without its execution tool (needsExecutionTool=\"true\"): {e}{hint}"
        );
        out.warning("FMI2 4.3.1", at_bin, message);
    } else {
        out.error("FMI2 2.3", at_bin, format!("cannot be loaded: {e}{hint}"));
    }
}

/// Every function the FMU's interfaces require is exported, and each
/// exported one is the binary's own (not resolved to another library).
fn check_exports(md: &ModelDescription, symbols: &libloading::Library, binary: &Path, at_bin: &str, out: &mut Out) {
    let (me, cs) = (md.model_exchange.is_some(), md.co_simulation.is_some());
    for &call in Call::ALL {
        let name = call.name();
        let rule = call.interface().rule();
        let cname = format!("{name}\0");
        // SAFETY: looking a symbol up does not call it.
        let sym = unsafe { symbols.get::<*const c_void>(cname.as_bytes()) };
        match sym {
            Err(_) if call.required(me, cs) => out.error(rule, at_bin, format!("{name} is not exported")),
            Err(_) => {}
            Ok(s) => {
                if let Some(other) = symbols::defined_in(*s, binary).filter(|o| !o.is_empty()) {
                    out.error(rule, at_bin, format!("{name} is not the binary's own: it resolves to {other}"));
                }
            }
        }
    }
}

/// fmi2GetTypesPlatform is "default" and fmi2GetVersion "2.0".
fn check_platform_and_version(binding: &Fmi2Binding, out: &mut Out) {
    out.at("fmi2GetTypesPlatform");
    if let Ok(f) = binding.fmi2GetTypesPlatform.as_ref() {
        // SAFETY: no arguments; returns a static string.
        match unsafe { c_text(f()) } {
            Some(s) if s == "default" => {}
            other => {
                let message = format!("returned {other:?}, not \"default\" (fmi2TypesPlatform)");
                out.error("FMI2 2.1.4", "fmi2GetTypesPlatform", message);
            }
        }
    }
    out.at("fmi2GetVersion");
    if let Ok(f) = binding.fmi2GetVersion.as_ref() {
        // SAFETY: as above.
        match unsafe { c_text(f()) } {
            Some(s) if s == "2.0" => {}
            other => {
                out.error("FMI2 2.1.4", "fmi2GetVersion", format!("returned {other:?}, not \"2.0\" (fmi2Version)"))
            }
        }
    }
}

/// fmi2Instantiate with the XML's guid (must work), with a wrong one
/// (should fail), and twice at once unless the FMU declares it cannot:
/// what each instantiation logged, for the logger check.
fn check_instantiation(md: &ModelDescription, loaded: &Loaded, out: &mut Out) -> Vec<Heard> {
    let mut heard = Vec::new();
    out.at("fmi2Instantiate with the XML's guid");
    match loaded.instantiate("check", &loaded.guid, true) {
        Ok(instance) => {
            out.at("fmi2FreeInstance");
            heard.push(Heard::from_instance(instance));
        }
        Err(e) => {
            let message = format!(
                "failed with the modelDescription.xml guid {:?} (does the XML belong to this binary?){}",
                loaded.guid,
                instantiate_log(&e)
            );
            out.error("FMI2 2.1.5", "fmi2Instantiate", message);
            heard.push(Heard::from_failure(e));
        }
    }
    out.at("fmi2Instantiate with a wrong guid");
    let wrong = "{00000000-0000-0000-0000-000000000000}";
    match loaded.instantiate("check", wrong, true) {
        Ok(instance) => {
            let message = format!("accepted the wrong guid {wrong}: the FMU does not check fmuGUID against its model");
            out.warning("FMI2 2.1.5", "fmi2Instantiate", message);
            heard.push(Heard::from_instance(instance));
        }
        Err(e) => heard.push(Heard::from_failure(e)),
    }
    if !md.co_simulation.as_ref().is_some_and(|k| k.can_be_instantiated_only_once_per_process()) {
        heard.extend(check_two_instances(loaded, out));
    }
    heard
}

/// Two instances alive at once (canBeInstantiatedOnlyOncePerProcess is false).
fn check_two_instances(loaded: &Loaded, out: &mut Out) -> [Heard; 2] {
    out.at("two instances at once");
    let first = loaded.instantiate("first", &loaded.guid, false);
    let second = loaded.instantiate("second", &loaded.guid, false);
    if let (Ok(_), Err(e)) = (&first, &second) {
        let message = format!(
            "declared false, but a second instance could not be created while the first was alive{}",
            instantiate_log(e)
        );
        out.error("FMI2 4.3.1", "<CoSimulation> canBeInstantiatedOnlyOncePerProcess", message);
    }
    [first, second].map(|result| match result {
        Ok(instance) => Heard::from_instance(instance),
        Err(e) => Heard::from_failure(e),
    })
}

fn check_log_records(heard: &[Heard], out: &mut Out) {
    let total: usize = heard.iter().map(|h| h.records.len()).sum();
    if total == 0 {
        out.skip("logger: the FMU sent no message (not even for the wrong guid), so componentEnvironment could not be verified");
        return;
    }
    out.checked("logger");
    let wrong_env: usize =
        heard.iter().filter_map(|h| h.env.map(|env| h.records.iter().filter(|r| r.env != env).count())).sum();
    if wrong_env > 0 {
        let message = format!(
            "{wrong_env} of {total} message(s) came back with another componentEnvironment than the one passed to fmi2Instantiate"
        );
        out.error("FMI2 2.1.5", "logger callback", message);
    }
    let records = || heard.iter().flat_map(|h| &h.records);
    if let Some(r) = records().find(|r| !(0..=4).contains(&r.status)) {
        let message = format!("status {} is not an fmi2Status (message {:?})", r.status, r.message);
        out.error("FMI2 2.1.5", "logger callback", message);
    }
    let names = ["check", "first", "second"];
    if let Some(r) = records().find(|r| !names.contains(&r.instance.as_str())) {
        let message = format!("instanceName {:?} is not the name the instance was created with", r.instance);
        out.warning("FMI2 2.1.5", "logger callback", message);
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
    fn the_last_three_messages_make_the_note() {
        assert_eq!(log_note([]), "");
        assert_eq!(log_note(["a", "b", "c", "d"]), "; the FMU logged: b | c | d");
    }
}
