//! Every function of the FMI 2.0 standard's `fmi2Functions.h`, and the only
//! `extern "C"` code of the crate.
//!
//! Each function's signature is checked at compile time against the
//! standard's function-pointer typedef from `fmi-sys` (the `const _` items
//! below). Components are handles into a registry, never raw pointers to
//! Rust memory, so a NULL, stale or foreign `fmi2Component` is answered with
//! fmi2Error instead of a crash; each instance has its own mutex, so
//! instances may be used from different threads. No panic crosses the C
//! boundary: a panic inside a model is caught, the instance goes to the
//! Fatal state, and the call answers fmi2Fatal.

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use super::instance::{Call, Instance, State, Status};
use super::logger::{Category, Logger};
use crate::fmu::VarType;
use fmi_sys::fmi2::*;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex, OnceLock, RwLock};

type Shared = Arc<Mutex<Instance>>;

/// Live instances in slots; a handle encodes (slot, generation), so a
/// freed handle never reaches the instance that later reuses its slot.
struct Registry {
    slots: Vec<(u32, Option<Shared>)>,
    free: Vec<usize>,
}

fn registry() -> &'static RwLock<Registry> {
    static REG: OnceLock<RwLock<Registry>> = OnceLock::new();
    REG.get_or_init(|| RwLock::new(Registry { slots: Vec::new(), free: Vec::new() }))
}

/// Handles are never NULL and never small (so a master that passes an
/// integer by mistake does not hit slot 0): 0x1000 + 16 * (generation << 24 | slot).
const HANDLE_BASE: usize = 0x1000;
const SLOT_BITS: usize = 24;

fn decode(c: fmi2Component) -> Option<(usize, u32)> {
    let k = (c as usize).checked_sub(HANDLE_BASE)?;
    if k % 16 != 0 {
        return None;
    }
    let k = k / 16;
    Some((k & ((1 << SLOT_BITS) - 1), (k >> SLOT_BITS) as u32))
}

/// Generations come from one counter, not one per slot, so the slot table
/// can be handed back to the allocator when the last instance is freed
/// without a stale handle ever matching a later instance. Memory that a
/// static holds when the importer dlcloses the library is lost for good
/// (valgrind: 96 bytes per load of the FMU).
static GENERATION: AtomicU32 = AtomicU32::new(0);

fn register(instance: Instance) -> Option<fmi2Component> {
    let mut reg = registry().write().unwrap_or_else(|p| p.into_inner());
    let slot = match reg.free.pop() {
        Some(s) => s,
        None if reg.slots.len() < (1 << SLOT_BITS) => {
            reg.slots.push((0, None));
            reg.slots.len() - 1
        }
        None => return None,
    };
    let entry = &mut reg.slots[slot];
    entry.0 = GENERATION.fetch_add(1, Ordering::Relaxed).wrapping_add(1) & 0xff_ffff;
    entry.1 = Some(Arc::new(Mutex::new(instance)));
    Some((HANDLE_BASE + 16 * (((entry.0 as usize) << SLOT_BITS) | slot)) as fmi2Component)
}

fn lookup(c: fmi2Component) -> Option<Shared> {
    let (slot, generation) = decode(c)?;
    let reg = registry().read().unwrap_or_else(|p| p.into_inner());
    match reg.slots.get(slot) {
        Some((g, Some(shared))) if *g == generation => Some(Arc::clone(shared)),
        _ => None,
    }
}

fn unregister(c: fmi2Component) -> Option<Shared> {
    let (slot, generation) = decode(c)?;
    let mut reg = registry().write().unwrap_or_else(|p| p.into_inner());
    let shared = match reg.slots.get_mut(slot) {
        Some((g, entry)) if *g == generation => entry.take(),
        _ => None,
    }?;
    reg.free.push(slot);
    if reg.free.len() == reg.slots.len() {
        // Nothing live (every slot is free): release the tables.
        reg.slots = Vec::new();
        reg.free = Vec::new();
    }
    Some(shared)
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Run one fmi2 call on a live instance: unknown handles get fmi2Error,
/// calls are traced under `logCalls`, panics become fmi2Fatal.
fn with_instance(c: fmi2Component, function: Call, f: impl FnOnce(&mut Instance) -> Status) -> fmi2Status {
    let Some(shared) = lookup(c) else {
        // No instance means no logger to tell; the status says it.
        return Status::Error as fmi2Status;
    };
    let mut guard = shared.lock().unwrap_or_else(|p| p.into_inner());
    let inst: &mut Instance = &mut guard;
    if inst.logger.enabled(Category::Calls) {
        let t = inst.time();
        inst.logger.log(Status::Ok, Category::Calls, &format!("{function} (state {:?}, t = {t})", inst.state));
    }
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(s) => s as fmi2Status,
        Err(p) => {
            inst.state = State::Fatal;
            let msg = format!("{function}: internal error, the instance is unusable: {}", panic_message(p.as_ref()));
            inst.logger.log(Status::Fatal, Category::Fatal, &msg);
            Status::Fatal as fmi2Status
        }
    }
}

unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

/// A C array as a slice; `None` for NULL with a non-zero length.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

fn null_argument(inst: &mut Instance, function: Call, what: &str) -> Status {
    inst.error(function, format!("{what} is NULL"))
}

// ---------------------------------------------------------------------------
// Common functions

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: Call = Call::SetDebugLogging;
    with_instance(c, F, |inst| {
        if let Err(s) = inst.check_state(F) {
            return s;
        }
        let Some(ptrs) = slice(categories, nCategories) else {
            return null_argument(inst, F, "categories");
        };
        let mut names = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            match c_str(p) {
                Some(s) => names.push(s),
                None => return inst.error(F, "a category is NULL or not UTF-8"),
            }
        }
        match inst.logger.set_debug_logging(loggingOn != 0, &names) {
            Ok(()) => Status::Ok,
            Err(msg) => inst.error(F, msg),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // The callbacks are copied: the standard lets the master free the
        // struct after this call in FMI 2.0.1+.
        let callbacks = functions.as_ref()?;
        let name = c_str(instanceName).unwrap_or("?").to_string();
        let mut logger = Logger::c(&name, callbacks.logger, callbacks.componentEnvironment, loggingOn != 0);
        let mut fail = |msg: String| {
            logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
        };
        if instanceName.is_null() {
            fail("instanceName is NULL".into());
            return None;
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            fail("this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)".into());
            return None;
        }
        let Some(guid) = c_str(fmuGUID) else {
            fail("fmuGUID is NULL".into());
            return None;
        };
        let Some(location) = c_str(fmuResourceLocation) else {
            fail("fmuResourceLocation is NULL: the model is configured from the FMU's resources/".into());
            return None;
        };
        // An error is already logged by instantiate.
        let instance = super::instantiate(&name, guid, location, logger).ok()?;
        register(instance)
    }));
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // Freeing is allowed in every state, Fatal included, so memory is
    // always recoverable; the registry drops the instance.
    let _ = catch_unwind(AssertUnwindSafe(|| drop(unregister(c))));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::SetupExperiment, |inst| {
        inst.setup_experiment(
            (toleranceDefined != 0).then_some(tolerance),
            startTime,
            (stopTimeDefined != 0).then_some(stopTime),
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::EnterInitializationMode, |inst| inst.enter_initialization_mode())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::ExitInitializationMode, |inst| inst.exit_initialization_mode())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::Terminate, |inst| inst.terminate())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::Reset, |inst| inst.reset())
}

// ---------------------------------------------------------------------------
// Getting and setting values

unsafe fn get_values<T>(
    c: fmi2Component,
    function: Call,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    convert: impl Fn(f64) -> T,
) -> fmi2Status {
    with_instance(c, function, |inst| {
        let Some(vrs) = slice(vr, nvr) else { return null_argument(inst, function, "vr") };
        let Some(out) = slice_mut(value, nvr) else { return null_argument(inst, function, "value") };
        inst.get(function, ty, vrs, out, &convert)
    })
}

unsafe fn set_values<T: Copy>(
    c: fmi2Component,
    function: Call,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: impl Fn(T) -> f64,
) -> fmi2Status {
    with_instance(c, function, |inst| {
        let Some(vrs) = slice(vr, nvr) else { return null_argument(inst, function, "vr") };
        let Some(vals) = slice(value, nvr) else { return null_argument(inst, function, "value") };
        inst.set(function, ty, vrs, vals, &convert)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_values(c, Call::GetReal, VarType::Real, vr, nvr, value, |v| v)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_values(c, Call::GetInteger, VarType::Integer, vr, nvr, value, |v| v as fmi2Integer)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_values(c, Call::GetBoolean, VarType::Boolean, vr, nvr, value, |v| (v != 0.0) as fmi2Boolean)
}

/// These FMUs declare no String variables: any value reference is unknown.
fn no_strings(inst: &mut Instance, function: Call, vrs: &[fmi2ValueReference]) -> Status {
    if let Err(s) = inst.check_state(function) {
        return s;
    }
    match vrs.first() {
        None => Status::Ok,
        Some(vr) => inst.error(function, format!("unknown value reference {vr}: this FMU has no String variables")),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: Call = Call::GetString;
    with_instance(c, F, |inst| {
        let Some(vrs) = slice(vr, nvr) else { return null_argument(inst, F, "vr") };
        if value.is_null() && nvr > 0 {
            return null_argument(inst, F, "value");
        }
        no_strings(inst, F, vrs)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_values(c, Call::SetReal, VarType::Real, vr, nvr, value, |v| v)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_values(c, Call::SetInteger, VarType::Integer, vr, nvr, value, |v| v as f64)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_values(c, Call::SetBoolean, VarType::Boolean, vr, nvr, value, |v| if v != 0 { 1.0 } else { 0.0 })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: Call = Call::SetString;
    with_instance(c, F, |inst| {
        let Some(vrs) = slice(vr, nvr) else { return null_argument(inst, F, "vr") };
        if value.is_null() && nvr > 0 {
            return null_argument(inst, F, "value");
        }
        no_strings(inst, F, vrs)
    })
}

// ---------------------------------------------------------------------------
// FMU state

fn state_key(s: fmi2FMUstate) -> usize {
    s as usize
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: Call = Call::GetFMUstate;
    with_instance(c, F, |inst| {
        if FMUstate.is_null() {
            return null_argument(inst, F, "FMUstate");
        }
        let existing = state_key(*FMUstate);
        if existing != 0 && inst.has_state(existing) {
            return inst.update_state(existing);
        }
        match inst.new_state_handle() {
            Ok(id) => {
                *FMUstate = id as fmi2FMUstate;
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with_instance(c, Call::SetFMUstate, |inst| inst.set_state(state_key(FMUstate)))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: Call = Call::FreeFMUstate;
    with_instance(c, F, |inst| {
        if FMUstate.is_null() {
            return null_argument(inst, F, "FMUstate");
        }
        // Freeing NULL is a no-op, as free(NULL) is.
        if (*FMUstate).is_null() {
            return Status::Ok;
        }
        let s = inst.free_state(state_key(*FMUstate));
        if s == Status::Ok {
            *FMUstate = std::ptr::null_mut();
        }
        s
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: Call = Call::SerializedFMUstateSize;
    with_instance(c, F, |inst| {
        if size.is_null() {
            return null_argument(inst, F, "size");
        }
        match inst.serialize_state(state_key(FMUstate)) {
            Ok(bytes) => {
                *size = bytes.len();
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: Call = Call::SerializeFMUstate;
    with_instance(c, F, |inst| {
        let bytes = match inst.serialize_state(state_key(FMUstate)) {
            Ok(b) => b,
            Err(s) => return s,
        };
        if bytes.len() != size {
            return inst.error(F, format!("size = {size}, but the state needs {} bytes", bytes.len()));
        }
        let Some(out) = slice_mut(serializedState as *mut u8, size) else {
            return null_argument(inst, F, "serializedState");
        };
        out.copy_from_slice(&bytes);
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: Call = Call::DeSerializeFMUstate;
    with_instance(c, F, |inst| {
        if FMUstate.is_null() {
            return null_argument(inst, F, "FMUstate");
        }
        let Some(bytes) = slice(serializedState as *const u8, size) else {
            return null_argument(inst, F, "serializedState");
        };
        match inst.deserialize_state(bytes) {
            Ok(id) => {
                *FMUstate = id as fmi2FMUstate;
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

// ---------------------------------------------------------------------------
// Declared unsupported by the modelDescription's capability flags

fn unsupported(c: fmi2Component, function: Call, why: &str) -> fmi2Status {
    with_instance(c, function, |inst| {
        if let Err(s) = inst.check_state(function) {
            return s;
        }
        inst.error(function, why)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    unsupported(c, Call::GetDirectionalDerivative, "not provided (providesDirectionalDerivative=\"false\")")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsupported(c, Call::SetRealInputDerivatives, "inputs are held constant (canInterpolateInputs=\"false\")")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsupported(c, Call::GetRealOutputDerivatives, "no output derivatives (maxOutputDerivativeOrder=\"0\")")
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, Call::DoStep, |inst| inst.do_step(currentCommunicationPoint, communicationStepSize))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Allowed only while an asynchronous step is pending, which never happens here.
    with_instance(c, Call::CancelStep, |inst| match inst.check_state(Call::CancelStep) {
        Err(s) => s,
        Ok(()) => Status::Ok,
    })
}

fn status_query<T>(c: fmi2Component, function: Call, value: *mut T, answer: impl FnOnce(&Instance) -> Option<T>) -> fmi2Status {
    with_instance(c, function, |inst| {
        if let Err(s) = inst.check_state(function) {
            return s;
        }
        if value.is_null() {
            return null_argument(inst, function, "value");
        }
        match answer(inst) {
            Some(v) => {
                // SAFETY: checked non-NULL; the master passes room for one value.
                unsafe { *value = v };
                Status::Ok
            }
            // Discard: the status kind has no meaning for a synchronous slave.
            None => Status::Discard,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, _s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    status_query(c, Call::GetStatus, value, |_| None)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    status_query(c, Call::GetRealStatus, value, |inst| {
        (s == fmi2StatusKind_fmi2LastSuccessfulTime).then(|| inst.time())
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    status_query(c, Call::GetIntegerStatus, value, |_| None)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // The slave never asks to end the simulation early.
    status_query(c, Call::GetBooleanStatus, value, |_| (s == fmi2StatusKind_fmi2Terminated).then_some(0))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    status_query(c, Call::GetStringStatus, value, |_| None)
}

// ---------------------------------------------------------------------------
// Model Exchange: not offered; each answers fmi2Error and says so.

const ME_ONLY: &str = "is a Model Exchange function; this FMU implements Co-Simulation only";

fn model_exchange(c: fmi2Component, function: Call) -> fmi2Status {
    with_instance(c, function, |inst| inst.error(function, ME_ONLY))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    model_exchange(c, Call::EnterEventMode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, _eventInfo: *mut fmi2EventInfo) -> fmi2Status {
    model_exchange(c, Call::NewDiscreteStates)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    model_exchange(c, Call::EnterContinuousTimeMode)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    _enterEventMode: *mut fmi2Boolean,
    _terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    model_exchange(c, Call::CompletedIntegratorStep)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    model_exchange(c, Call::SetTime)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, _x: *const fmi2Real, _nx: usize) -> fmi2Status {
    model_exchange(c, Call::SetContinuousStates)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, _derivatives: *mut fmi2Real, _nx: usize) -> fmi2Status {
    model_exchange(c, Call::GetDerivatives)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _eventIndicators: *mut fmi2Real,
    _ni: usize,
) -> fmi2Status {
    model_exchange(c, Call::GetEventIndicators)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, _x: *mut fmi2Real, _nx: usize) -> fmi2Status {
    model_exchange(c, Call::GetContinuousStates)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x_nominal: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    model_exchange(c, Call::GetNominalsOfContinuousStates)
}

// ---------------------------------------------------------------------------
// Compile-time check of every signature against the standard's typedefs.

macro_rules! check_signatures {
    ($($name:ident: $ty:ident),* $(,)?) => {
        $( const _: $ty = Some($name); )*
        /// The names of every exported fmi2 function, for the symbol test.
        pub const EXPORTED_FUNCTIONS: &[&str] = &[$(stringify!($name)),*];
    };
}

check_signatures! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2EnterEventMode: fmi2EnterEventModeTYPE,
    fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE,
    fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE,
    fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE,
    fmi2SetTime: fmi2SetTimeTYPE,
    fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE,
    fmi2GetDerivatives: fmi2GetDerivativesTYPE,
    fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE,
    fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE,
    fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
}
