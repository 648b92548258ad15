//! The C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`, written
//! out here so the FMU side needs no binding generator. `tests/abi.rs`
//! checks each against the standard's headers as fmi-sys binds them: every
//! function typedef has the same signature (at compile time), the scalars
//! and the two structs the same types, layout and field offsets.

#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
pub type fmi2Status = c_uint;
pub type fmi2Type = c_uint;
pub type fmi2StatusKind = c_uint;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;

pub const fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2Terminated: fmi2StatusKind = 3;

pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
pub type fmi2StepFinished =
    Option<unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status)>;

#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}

/// The function types of `fmi2FunctionTypes.h`, one per fmi2 function.
pub mod types {
    use super::*;

    pub type fmi2GetTypesPlatformTYPE = Option<unsafe extern "C" fn() -> *const c_char>;
    pub type fmi2GetVersionTYPE = Option<unsafe extern "C" fn() -> *const c_char>;
    pub type fmi2SetDebugLoggingTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status>;
    pub type fmi2InstantiateTYPE = Option<
        unsafe extern "C" fn(
            fmi2String,
            fmi2Type,
            fmi2String,
            fmi2String,
            *const fmi2CallbackFunctions,
            fmi2Boolean,
            fmi2Boolean,
        ) -> fmi2Component,
    >;
    pub type fmi2FreeInstanceTYPE = Option<unsafe extern "C" fn(fmi2Component)>;
    pub type fmi2SetupExperimentTYPE = Option<
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    >;
    pub type fmi2EnterInitializationModeTYPE = Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>;
    pub type fmi2ExitInitializationModeTYPE = Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>;
    pub type fmi2TerminateTYPE = Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>;
    pub type fmi2ResetTYPE = Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>;
    pub type fmi2GetRealTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status>;
    pub type fmi2GetIntegerTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2Status>;
    pub type fmi2GetBooleanTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2Status>;
    pub type fmi2GetStringTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2Status>;
    pub type fmi2SetRealTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status>;
    pub type fmi2SetIntegerTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status>;
    pub type fmi2SetBooleanTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2Status>;
    pub type fmi2SetStringTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status>;
    pub type fmi2GetFMUstateTYPE = Option<unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status>;
    pub type fmi2SetFMUstateTYPE = Option<unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status>;
    pub type fmi2FreeFMUstateTYPE = Option<unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status>;
    pub type fmi2SerializedFMUstateSizeTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status>;
    pub type fmi2SerializeFMUstateTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status>;
    pub type fmi2DeSerializeFMUstateTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status>;
    pub type fmi2GetDirectionalDerivativeTYPE = Option<
        unsafe extern "C" fn(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *const fmi2ValueReference,
            usize,
            *const fmi2Real,
            *mut fmi2Real,
        ) -> fmi2Status,
    >;
    pub type fmi2EnterEventModeTYPE = Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>;
    pub type fmi2NewDiscreteStatesTYPE = Option<unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status>;
    pub type fmi2EnterContinuousTimeModeTYPE = Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>;
    pub type fmi2CompletedIntegratorStepTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2Boolean, *mut fmi2Boolean, *mut fmi2Boolean) -> fmi2Status>;
    pub type fmi2SetTimeTYPE = Option<unsafe extern "C" fn(fmi2Component, fmi2Real) -> fmi2Status>;
    pub type fmi2SetContinuousStatesTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status>;
    pub type fmi2GetDerivativesTYPE = Option<unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status>;
    pub type fmi2GetEventIndicatorsTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status>;
    pub type fmi2GetContinuousStatesTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status>;
    pub type fmi2GetNominalsOfContinuousStatesTYPE =
        Option<unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status>;
    pub type fmi2SetRealInputDerivativesTYPE = Option<
        unsafe extern "C" fn(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *const fmi2Integer,
            *const fmi2Real,
        ) -> fmi2Status,
    >;
    pub type fmi2GetRealOutputDerivativesTYPE = Option<
        unsafe extern "C" fn(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *const fmi2Integer,
            *mut fmi2Real,
        ) -> fmi2Status,
    >;
    pub type fmi2DoStepTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status>;
    pub type fmi2CancelStepTYPE = Option<unsafe extern "C" fn(fmi2Component) -> fmi2Status>;
    pub type fmi2GetStatusTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status>;
    pub type fmi2GetRealStatusTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status>;
    pub type fmi2GetIntegerStatusTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status>;
    pub type fmi2GetBooleanStatusTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status>;
    pub type fmi2GetStringStatusTYPE =
        Option<unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status>;
}
