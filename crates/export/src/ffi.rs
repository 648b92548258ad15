//! What each function of `fmi2Functions.h` does with its C arguments; the
//! `#[no_mangle]` symbols themselves are written by [`crate::export_fmu!`]
//! in the model's cdylib crate, and forward here.
//!
//! Components are handles into a registry, never raw pointers to Rust
//! memory, so a NULL, stale or foreign `fmi2Component` is answered with
//! fmi2Error instead of a crash; each instance has its own mutex, so
//! instances may be used from different threads. No panic crosses the C
//! boundary: a panic inside a model is caught, the instance goes to the
//! Fatal state, and the call answers fmi2Fatal.

#![allow(clippy::missing_safety_doc)]

use crate::abi::*;
use crate::instance::{CBool, CValue, Instance};
use crate::logger::{Category, Logger};
use mgfmu_fmi2::{Call, Interface, State, Status};
use mgfmu_model::SimModel;
use std::ffi::{c_char, CStr, CString};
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
        // SAFETY: the caller passes a NUL-terminated string.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// A C array as a slice; `None` for NULL with a non-zero length.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes n elements at p.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes room for n elements at p.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

fn null_argument(inst: &mut Instance, function: Call, what: &str) -> Status {
    inst.error(function, format!("{what} is NULL"))
}

// ---------------------------------------------------------------------------
// Common functions

pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe fn set_debug_logging(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: Call = Call::SetDebugLogging;
    with_instance(c, F, |inst| {
        if let Err(s) = inst.check_state(F) {
            return s;
        }
        // SAFETY: the importer passes n category pointers (or NULL with n = 0).
        let Some(ptrs) = (unsafe { slice(categories, n) }) else {
            return null_argument(inst, F, "categories");
        };
        let mut names = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            // SAFETY: each is NULL or a NUL-terminated string of the importer's.
            match unsafe { c_str(p) } {
                Some(s) => names.push(s),
                None => return inst.error(F, "a category is NULL or not UTF-8"),
            }
        }
        match inst.logger.set_debug_logging(on != 0, &names) {
            Ok(()) => Status::Ok,
            Err(msg) => inst.error(F, msg),
        }
    })
}

pub unsafe fn instantiate<M: SimModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // The callbacks are copied: the standard lets the importer free the
        // struct after this call in FMI 2.0.1+.
        // SAFETY: NULL or the importer's callback struct.
        let callbacks = unsafe { functions.as_ref() }?;
        // SAFETY: NULL or a NUL-terminated string (all three below).
        let name = unsafe { c_str(instance_name) }.unwrap_or("?").to_string();
        let mut logger = Logger::c(&name, callbacks.logger, callbacks.componentEnvironment, logging_on != 0);
        let mut fail = |msg: String| {
            logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
        };
        if instance_name.is_null() {
            fail("instanceName is NULL".into());
            return None;
        }
        let interface = match fmu_type {
            t if t == fmi2CoSimulation => Interface::CoSimulation,
            t if t == fmi2ModelExchange => Interface::ModelExchange,
            other => {
                fail(format!("fmuType = {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"));
                return None;
            }
        };
        let Some(guid) = (unsafe { c_str(guid) }) else {
            fail("fmuGUID is NULL".into());
            return None;
        };
        let Some(location) = (unsafe { c_str(resource_location) }) else {
            fail("fmuResourceLocation is NULL: the model is configured from the FMU's resources/".into());
            return None;
        };
        // An error is already logged by instantiate.
        let instance = crate::instantiate::<M>(&name, guid, location, interface, logger).ok()?;
        register(instance)
    }));
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

pub fn free_instance(c: fmi2Component) {
    // Freeing is allowed in every state, Fatal included, so memory is
    // always recoverable; the registry drops the instance.
    let _ = catch_unwind(AssertUnwindSafe(|| drop(unregister(c))));
}

pub fn setup_experiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    with_instance(c, Call::SetupExperiment, |inst| {
        inst.setup_experiment((tolerance_defined != 0).then_some(tolerance), start, (stop_defined != 0).then_some(stop))
    })
}

pub fn enter_initialization_mode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::EnterInitializationMode, |inst| inst.enter_initialization_mode())
}

pub fn exit_initialization_mode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::ExitInitializationMode, |inst| inst.exit_initialization_mode())
}

pub fn terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::Terminate, |inst| inst.terminate())
}

pub fn reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::Reset, |inst| inst.reset())
}

// ---------------------------------------------------------------------------
// Getting and setting values

/// fmi2Get* of a type whose C representation `T` is (fmi2Real, fmi2Integer,
/// and fmi2Boolean as the transparent [`CBool`]): straight into the
/// importer's array, no copy.
unsafe fn get_values<T: CValue>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut T,
) -> fmi2Status {
    let function = T::CALL_GET;
    with_instance(c, function, |inst| {
        // SAFETY: the importer passes arrays of n elements (checked for NULL).
        let Some(vrs) = (unsafe { slice(vr, n) }) else { return null_argument(inst, function, "vr") };
        let Some(out) = (unsafe { slice_mut(value, n) }) else { return null_argument(inst, function, "value") };
        inst.get(vrs, out)
    })
}

unsafe fn set_values<T: CValue>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) -> fmi2Status {
    let function = T::CALL_SET;
    with_instance(c, function, |inst| {
        // SAFETY: as for get_values.
        let Some(vrs) = (unsafe { slice(vr, n) }) else { return null_argument(inst, function, "vr") };
        let Some(vals) = (unsafe { slice(value, n) }) else { return null_argument(inst, function, "value") };
        inst.set(vrs, vals)
    })
}

pub unsafe fn get_real(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: forwarded from fmi2GetReal.
    unsafe { get_values(c, vr, n, value) }
}

pub unsafe fn get_integer(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded from fmi2GetInteger.
    unsafe { get_values(c, vr, n, value) }
}

pub unsafe fn get_boolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded from fmi2GetBoolean; CBool is a transparent fmi2Boolean.
    unsafe { get_values(c, vr, n, value as *mut CBool) }
}

pub unsafe fn set_real(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded from fmi2SetReal.
    unsafe { set_values(c, vr, n, value) }
}

pub unsafe fn set_integer(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded from fmi2SetInteger.
    unsafe { set_values(c, vr, n, value) }
}

pub unsafe fn set_boolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded from fmi2SetBoolean; CBool is a transparent fmi2Boolean.
    unsafe { set_values(c, vr, n, value as *const CBool) }
}

pub unsafe fn get_string(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: Call = Call::GetString;
    with_instance(c, F, |inst| {
        // SAFETY: as for get_values.
        let Some(vrs) = (unsafe { slice(vr, n) }) else { return null_argument(inst, F, "vr") };
        let Some(out) = (unsafe { slice_mut(value, n) }) else { return null_argument(inst, F, "value") };
        match inst.get_strings(vrs) {
            Ok(strings) => {
                // The pointers stay valid until the next fmi2GetString on
                // this instance (FMI 2.0 section 2.1.7).
                let held = &mut strings_of(inst);
                held.clear();
                held.extend(strings.iter().map(|s| CString::new(s.replace('\0', " ")).unwrap_or_default()));
                for (o, s) in out.iter_mut().zip(held.iter()) {
                    *o = s.as_ptr();
                }
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub unsafe fn set_string(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: Call = Call::SetString;
    with_instance(c, F, |inst| {
        // SAFETY: as for get_values.
        let Some(vrs) = (unsafe { slice(vr, n) }) else { return null_argument(inst, F, "vr") };
        let Some(ptrs) = (unsafe { slice(value, n) }) else { return null_argument(inst, F, "value") };
        let mut vals = Vec::with_capacity(n);
        for &p in ptrs {
            // SAFETY: each is NULL or a NUL-terminated string of the importer's.
            match unsafe { c_str(p) } {
                Some(s) => vals.push(s.to_string()),
                None => return inst.error(F, "a value is NULL or not UTF-8"),
            }
        }
        inst.set_strings(vrs, &vals)
    })
}

/// The C strings last handed out by fmi2GetString, per instance.
fn strings_of(inst: &mut Instance) -> &mut Vec<CString> {
    &mut inst.c_strings
}

// ---------------------------------------------------------------------------
// FMU state

fn state_key(s: fmi2FMUstate) -> usize {
    s as usize
}

pub unsafe fn get_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: Call = Call::GetFMUstate;
    with_instance(c, F, |inst| {
        if state.is_null() {
            return null_argument(inst, F, "FMUstate");
        }
        // SAFETY: checked non-NULL; the importer's variable.
        let existing = state_key(unsafe { *state });
        if existing != 0 && inst.has_state(existing) {
            return inst.update_state(existing);
        }
        match inst.new_state_handle() {
            Ok(id) => {
                // SAFETY: as above.
                unsafe { *state = id as fmi2FMUstate };
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub fn set_fmu_state(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    with_instance(c, Call::SetFMUstate, |inst| inst.set_state(state_key(state)))
}

pub unsafe fn free_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: Call = Call::FreeFMUstate;
    with_instance(c, F, |inst| {
        if state.is_null() {
            return null_argument(inst, F, "FMUstate");
        }
        // SAFETY: checked non-NULL; the importer's variable.
        let key = unsafe { *state };
        // Freeing NULL is a no-op, as free(NULL) is.
        if key.is_null() {
            return Status::Ok;
        }
        let s = inst.free_state(state_key(key));
        if s == Status::Ok {
            // SAFETY: as above.
            unsafe { *state = std::ptr::null_mut() };
        }
        s
    })
}

pub unsafe fn serialized_fmu_state_size(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    const F: Call = Call::SerializedFMUstateSize;
    with_instance(c, F, |inst| {
        if size.is_null() {
            return null_argument(inst, F, "size");
        }
        match inst.serialize_state(state_key(state)) {
            Ok(bytes) => {
                // SAFETY: checked non-NULL.
                unsafe { *size = bytes.len() };
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub unsafe fn serialize_fmu_state(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: Call = Call::SerializeFMUstate;
    with_instance(c, F, |inst| {
        let bytes = match inst.serialize_state(state_key(state)) {
            Ok(b) => b,
            Err(s) => return s,
        };
        if bytes.len() != size {
            return inst.error(F, format!("size = {size}, but the state needs {} bytes", bytes.len()));
        }
        // SAFETY: the importer passes a buffer of `size` bytes.
        let Some(out) = (unsafe { slice_mut(serialized as *mut u8, size) }) else {
            return null_argument(inst, F, "serializedState");
        };
        out.copy_from_slice(&bytes);
        Status::Ok
    })
}

pub unsafe fn deserialize_fmu_state(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: Call = Call::DeSerializeFMUstate;
    with_instance(c, F, |inst| {
        if state.is_null() {
            return null_argument(inst, F, "FMUstate");
        }
        // SAFETY: the importer passes `size` bytes.
        let Some(bytes) = (unsafe { slice(serialized as *const u8, size) }) else {
            return null_argument(inst, F, "serializedState");
        };
        match inst.deserialize_state(bytes) {
            Ok(id) => {
                // SAFETY: checked non-NULL.
                unsafe { *state = id as fmi2FMUstate };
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

pub fn get_directional_derivative(c: fmi2Component) -> fmi2Status {
    unsupported(c, Call::GetDirectionalDerivative, "not provided (providesDirectionalDerivative=\"false\")")
}

pub fn set_real_input_derivatives(c: fmi2Component) -> fmi2Status {
    unsupported(c, Call::SetRealInputDerivatives, "inputs are held constant (canInterpolateInputs=\"false\")")
}

pub fn get_real_output_derivatives(c: fmi2Component) -> fmi2Status {
    unsupported(c, Call::GetRealOutputDerivatives, "no output derivatives (maxOutputDerivativeOrder=\"0\")")
}

pub fn do_step(c: fmi2Component, t: fmi2Real, h: fmi2Real) -> fmi2Status {
    with_instance(c, Call::DoStep, |inst| inst.do_step(t, h))
}

pub fn cancel_step(c: fmi2Component) -> fmi2Status {
    // Allowed only while an asynchronous step is pending, which never happens here.
    with_instance(c, Call::CancelStep, |inst| match inst.check_state(Call::CancelStep) {
        Err(s) => s,
        Ok(()) => Status::Ok,
    })
}

unsafe fn status_query<T>(
    c: fmi2Component,
    function: Call,
    value: *mut T,
    answer: impl FnOnce(&Instance) -> Option<T>,
) -> fmi2Status {
    with_instance(c, function, |inst| {
        if let Err(s) = inst.check_state(function) {
            return s;
        }
        if value.is_null() {
            return null_argument(inst, function, "value");
        }
        match answer(inst) {
            Some(v) => {
                // SAFETY: checked non-NULL; the importer passes room for one value.
                unsafe { *value = v };
                Status::Ok
            }
            // Discard: the status kind has no meaning for a synchronous slave.
            None => Status::Discard,
        }
    })
}

pub unsafe fn get_status(c: fmi2Component, _s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: forwarded from fmi2GetStatus.
    unsafe { status_query(c, Call::GetStatus, value, |_| None) }
}

pub unsafe fn get_real_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: forwarded from fmi2GetRealStatus.
    unsafe { status_query(c, Call::GetRealStatus, value, |inst| (s == fmi2LastSuccessfulTime).then(|| inst.time())) }
}

pub unsafe fn get_integer_status(c: fmi2Component, _s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
    // SAFETY: forwarded from fmi2GetIntegerStatus.
    unsafe { status_query(c, Call::GetIntegerStatus, value, |_| None) }
}

pub unsafe fn get_boolean_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    // The slave never asks to end the simulation early.
    // SAFETY: forwarded from fmi2GetBooleanStatus.
    unsafe { status_query(c, Call::GetBooleanStatus, value, |_| (s == fmi2Terminated).then_some(0)) }
}

pub unsafe fn get_string_status(c: fmi2Component, _s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
    // SAFETY: forwarded from fmi2GetStringStatus.
    unsafe { status_query(c, Call::GetStringStatus, value, |_| None) }
}

// ---------------------------------------------------------------------------
// Model Exchange (an instance of a co-simulation-only FMU refuses each
// with a line saying so)

pub fn enter_event_mode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::EnterEventMode, |inst| inst.enter_event_mode())
}

pub unsafe fn new_discrete_states(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
    const F: Call = Call::NewDiscreteStates;
    with_instance(c, F, |inst| {
        if let Err(s) = inst.check_state(F) {
            return s;
        }
        if info.is_null() {
            return null_argument(inst, F, "fmi2EventInfo");
        }
        match inst.new_discrete_states() {
            Ok(u) => {
                let b = |x: bool| if x { fmi2True } else { fmi2False };
                let out = fmi2EventInfo {
                    newDiscreteStatesNeeded: b(u.again),
                    terminateSimulation: b(u.terminate),
                    nominalsOfContinuousStatesChanged: b(u.nominals_changed),
                    valuesOfContinuousStatesChanged: b(u.states_changed),
                    nextEventTimeDefined: b(u.next_time_event.is_some()),
                    nextEventTime: u.next_time_event.unwrap_or(0.0),
                };
                // SAFETY: checked non-NULL; the importer's struct.
                unsafe { *info = out };
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub fn enter_continuous_time_mode(c: fmi2Component) -> fmi2Status {
    with_instance(c, Call::EnterContinuousTimeMode, |inst| inst.enter_continuous_time_mode())
}

pub unsafe fn completed_integrator_step(
    c: fmi2Component,
    _no_set_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate: *mut fmi2Boolean,
) -> fmi2Status {
    const F: Call = Call::CompletedIntegratorStep;
    with_instance(c, F, |inst| {
        if let Err(s) = inst.check_state(F) {
            return s;
        }
        if enter_event_mode.is_null() || terminate.is_null() {
            return null_argument(inst, F, "enterEventMode or terminateSimulation");
        }
        match inst.completed_integrator_step() {
            Ok((event, stop)) => {
                // SAFETY: both checked non-NULL; the importer's variables.
                unsafe {
                    *enter_event_mode = fmi2Boolean::from(event);
                    *terminate = fmi2Boolean::from(stop);
                }
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub fn set_time(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    with_instance(c, Call::SetTime, |inst| inst.set_time(time))
}

/// A Model Exchange vector call: the state-machine gate first (so a call
/// in the wrong state says that, whatever its arguments), then NULL.
fn me_vector<T>(
    c: fmi2Component,
    function: Call,
    what: &str,
    data: Option<T>,
    f: impl FnOnce(&mut Instance, T) -> Status,
) -> fmi2Status {
    with_instance(c, function, |inst| {
        if let Err(s) = inst.check_state(function) {
            return s;
        }
        match data {
            Some(d) => f(inst, d),
            None => null_argument(inst, function, what),
        }
    })
}

pub unsafe fn set_continuous_states(c: fmi2Component, x: *const fmi2Real, n: usize) -> fmi2Status {
    // SAFETY: the importer passes n states at x (or NULL with n = 0).
    let x = unsafe { slice(x, n) };
    me_vector(c, Call::SetContinuousStates, "x", x, |inst, x| inst.set_continuous_states(x))
}

pub unsafe fn get_derivatives(c: fmi2Component, dx: *mut fmi2Real, n: usize) -> fmi2Status {
    // SAFETY: the importer passes room for n derivatives.
    let dx = unsafe { slice_mut(dx, n) };
    me_vector(c, Call::GetDerivatives, "derivatives", dx, |inst, dx| inst.get_derivatives(dx))
}

pub unsafe fn get_event_indicators(c: fmi2Component, z: *mut fmi2Real, n: usize) -> fmi2Status {
    // SAFETY: the importer passes room for n indicators.
    let z = unsafe { slice_mut(z, n) };
    me_vector(c, Call::GetEventIndicators, "eventIndicators", z, |inst, z| inst.get_event_indicators(z))
}

pub unsafe fn get_continuous_states(c: fmi2Component, x: *mut fmi2Real, n: usize) -> fmi2Status {
    // SAFETY: the importer passes room for n states.
    let x = unsafe { slice_mut(x, n) };
    me_vector(c, Call::GetContinuousStates, "x", x, |inst, x| inst.get_continuous_states(x))
}

pub unsafe fn get_nominals_of_continuous_states(c: fmi2Component, x: *mut fmi2Real, n: usize) -> fmi2Status {
    // SAFETY: the importer passes room for n nominals.
    let x = unsafe { slice_mut(x, n) };
    me_vector(c, Call::GetNominalsOfContinuousStates, "x_nominal", x, |inst, x| inst.get_nominals(x))
}
