//! The export crate writes out the C types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` itself (src/abi.rs), so the FMU binaries need no
//! binding generator; `export_fmu!` checks every exported function against
//! those function types at compile time. Here they are checked against the
//! standard's headers as fmi-sys' bindgen output has them (re-exported by
//! mgfmu-import): the same scalar types, the same struct layouts and field
//! types, and the same signature for each of the 44 function types.
//!
//! Most checks are compile-time: a typedef that disagrees with the header
//! makes this test binary fail to build. The layout numbers are checked
//! when the tests run.

use mgfmu_export::abi::{self, types};
use mgfmu_import::binding as header;
use std::ffi::c_void;
use std::mem::{align_of, offset_of, size_of};

/// The binding's type for one of ours: the same type for scalars, the
/// bindgen struct for our copy of a struct, and so on through pointers,
/// `Option` and function signatures. Only the two structs have a binding
/// type other than themselves, so `T::Binding` is `T` with our structs
/// replaced by the header's.
trait Mirror {
    type Binding;
}

macro_rules! mirror_itself {
    ($($t:ty),* $(,)?) => {
        $(impl Mirror for $t {
            type Binding = $t;
        })*
    };
}

// Every scalar the FMI 2.0 types are made of (c_char is i8 or u8 by target).
mirror_itself!((), c_void, i8, u8, i32, u32, usize, f64);

impl Mirror for abi::fmi2CallbackFunctions {
    type Binding = header::fmi2CallbackFunctions;
}

impl Mirror for abi::fmi2EventInfo {
    type Binding = header::fmi2EventInfo;
}

impl<T: Mirror> Mirror for *const T {
    type Binding = *const T::Binding;
}

impl<T: Mirror> Mirror for *mut T {
    type Binding = *mut T::Binding;
}

impl<T: Mirror> Mirror for Option<T> {
    type Binding = Option<T::Binding>;
}

macro_rules! mirror_functions {
    ($(($($arg:ident),*)),* $(,)?) => {
        $(impl<R: Mirror, $($arg: Mirror),*> Mirror for unsafe extern "C" fn($($arg),*) -> R {
            type Binding = unsafe extern "C" fn($($arg::Binding),*) -> R::Binding;
        })*
    };
}

// Up to the seven arguments of fmi2Instantiate and fmi2GetDirectionalDerivative.
mirror_functions!((), (A), (A, B), (A, B, C), (A, B, C, D), (A, B, C, D, E), (A, B, C, D, E, F), (A, B, C, D, E, F, G));

// The logger callback: five arguments and the variadic message arguments.
impl<A: Mirror, B: Mirror, C: Mirror, D: Mirror, E: Mirror> Mirror for unsafe extern "C" fn(A, B, C, D, E, ...) {
    type Binding = unsafe extern "C" fn(A::Binding, B::Binding, C::Binding, D::Binding, E::Binding, ...);
}

/// Compiles only if `Ours`, with our structs read as the header's, is
/// exactly `Header`: every argument, pointer constness, return type and
/// calling convention.
fn agree<Ours: Mirror<Binding = Header>, Header>() {}

/// The scalar typedefs: one Rust type each, so the same size and alignment.
#[test]
fn scalar_typedefs_are_the_headers() {
    macro_rules! scalars {
        ($($t:ident),* $(,)?) => {
            $(
                agree::<abi::$t, header::$t>();
                assert_eq!(size_of::<abi::$t>(), size_of::<header::$t>(), "size of {}", stringify!($t));
                assert_eq!(align_of::<abi::$t>(), align_of::<header::$t>(), "alignment of {}", stringify!($t));
            )*
        };
    }
    scalars!(
        fmi2Component,
        fmi2ComponentEnvironment,
        fmi2FMUstate,
        fmi2ValueReference,
        fmi2Real,
        fmi2Integer,
        fmi2Boolean,
        fmi2Char,
        fmi2String,
        fmi2Byte,
        fmi2Status,
        fmi2Type,
        fmi2StatusKind,
        fmi2CallbackLogger,
        fmi2CallbackAllocateMemory,
        fmi2CallbackFreeMemory,
        fmi2StepFinished,
    );
    // The header's enumerators and macros, as our constants.
    assert_eq!(abi::fmi2True as u32, header::fmi2True);
    assert_eq!(abi::fmi2False as u32, header::fmi2False);
    assert_eq!(abi::fmi2ModelExchange, header::fmi2Type_fmi2ModelExchange);
    assert_eq!(abi::fmi2CoSimulation, header::fmi2Type_fmi2CoSimulation);
    assert_eq!(abi::fmi2DoStepStatus, header::fmi2StatusKind_fmi2DoStepStatus);
    assert_eq!(abi::fmi2PendingStatus, header::fmi2StatusKind_fmi2PendingStatus);
    assert_eq!(abi::fmi2LastSuccessfulTime, header::fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!(abi::fmi2Terminated, header::fmi2StatusKind_fmi2Terminated);
}

/// Our struct as the header's, field by field: the exhaustive pattern and
/// the struct literal compile only with the same field names, and each
/// assignment only with the same field type.
fn callbacks_as_header(ours: abi::fmi2CallbackFunctions) -> header::fmi2CallbackFunctions {
    let abi::fmi2CallbackFunctions { logger, allocateMemory, freeMemory, stepFinished, componentEnvironment } = ours;
    header::fmi2CallbackFunctions { logger, allocateMemory, freeMemory, stepFinished, componentEnvironment }
}

fn event_info_as_header(ours: abi::fmi2EventInfo) -> header::fmi2EventInfo {
    let abi::fmi2EventInfo {
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime,
    } = ours;
    header::fmi2EventInfo {
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime,
    }
}

/// Size, alignment and the offset of every field: with the field names and
/// types above, the same layout in memory.
macro_rules! same_layout {
    ($t:ident { $($field:ident),* $(,)? }) => {{
        assert_eq!(size_of::<abi::$t>(), size_of::<header::$t>(), "size of {}", stringify!($t));
        assert_eq!(align_of::<abi::$t>(), align_of::<header::$t>(), "alignment of {}", stringify!($t));
        $(
            assert_eq!(
                offset_of!(abi::$t, $field),
                offset_of!(header::$t, $field),
                "offset of {}.{}",
                stringify!($t),
                stringify!($field)
            );
        )*
    }};
}

#[test]
fn callback_and_event_structs_have_the_headers_layout() {
    same_layout!(fmi2CallbackFunctions { logger, allocateMemory, freeMemory, stepFinished, componentEnvironment });
    same_layout!(fmi2EventInfo {
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime,
    });
    agree::<abi::fmi2CallbackFunctions, header::fmi2CallbackFunctions>();
    agree::<abi::fmi2EventInfo, header::fmi2EventInfo>();

    // And values pass through unchanged.
    unsafe extern "C" fn free_memory(_: *mut c_void) {}
    let env = 0x5eed_usize as *mut c_void;
    let ours = abi::fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: Some(free_memory),
        stepFinished: None,
        componentEnvironment: env,
    };
    let theirs = callbacks_as_header(ours);
    assert!(theirs.logger.is_none() && theirs.allocateMemory.is_none() && theirs.stepFinished.is_none());
    assert_eq!(theirs.freeMemory.map(|f| f as *const ()), Some(free_memory as *const ()));
    assert_eq!(theirs.componentEnvironment, env);
    let info = abi::fmi2EventInfo { nextEventTimeDefined: abi::fmi2True, nextEventTime: 2.5, ..Default::default() };
    let theirs = event_info_as_header(info);
    assert_eq!((theirs.nextEventTimeDefined, theirs.nextEventTime, theirs.terminateSimulation), (1, 2.5, 0));
}

/// Each function type of `fmi2FunctionTypes.h`, as ours: the same
/// signature as the header's typedef, and as the header's declaration of
/// the function itself (`fmi2DoStepTYPE fmi2DoStep;`, bindgen's field of
/// the dynamic-library binding).
macro_rules! function_types {
    ($($function:ident: $ty:ident),* $(,)?) => {{
        $(
            agree::<types::$ty, header::$ty>();
            let _declared = |binding: &header::Fmi2Binding| -> <types::$ty as Mirror>::Binding {
                binding.$function.as_ref().ok().copied()
            };
        )*
        &[$(stringify!($function)),*]
    }};
}

#[test]
fn every_function_type_has_the_headers_signature() {
    let functions: &[&str] = function_types!(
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
    );
    // All 44 of the standard, each once.
    let mut listed = functions.to_vec();
    listed.sort_unstable();
    let mut standard: Vec<&str> = mgfmu_fmi2::Call::ALL.iter().map(|c| c.name()).collect();
    standard.sort_unstable();
    assert_eq!(listed.len(), 44);
    assert_eq!(listed, standard);
}
