//! The FMI 2.0 export layer: the FMU side's only `extern "C"` code.
//!
//! * [`abi`]: the C types and function types of the standard's headers.
//! * `instance`: the state machine, value access rules, stepping and FMU
//!   states, in safe Rust; also what an in-process master drives.
//! * [`ffi`]: what each fmi2 function does with its C arguments: handles
//!   into a registry (never raw pointers), panics caught at the boundary.
//! * `logger`: categories and the importer's logger callback.
//! * [`resources`]: `fmuResourceLocation` and the model's resolved
//!   configuration in the FMU's `resources/`.
//! * [`export_fmu!`]: the 44 `#[no_mangle]` functions of `fmi2Functions.h`
//!   for one model, which a five-line cdylib crate calls.

pub mod abi;
pub mod ffi;
mod instance;
mod logger;
pub mod resources;

pub use instance::{CBool, CValue, Instance};
pub(crate) use logger::Category;
pub use logger::Logger;
pub use mgfmu_fmi2::{Interface, State, Status};

use mgfmu_model::SimModel;

/// Build an instance as `fmi2Instantiate` does: read the model's
/// configuration from the resources at `resource_location` (a `file:` URI
/// or an absolute path), build it, and check `guid` against it. Errors are
/// logged to `logger` and returned.
fn instantiate<M: SimModel>(
    name: &str,
    guid: &str,
    resource_location: &str,
    interface: Interface,
    mut logger: Logger,
) -> Result<Instance, String> {
    let result = resources::resource_dir(resource_location).and_then(|dir| resources::load_model::<M>(&dir));
    let (built, written) = match result {
        Ok(b) => b,
        Err(msg) => {
            logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
            return Err(msg);
        }
    };
    let expected = mgfmu_model::guid(&built.info, &built.table);
    let mismatch = if guid != expected {
        Some(format!(
            "fmuGUID {guid} does not match the model built from the FMU's resources ({expected}): \
             modelDescription.xml and resources/ come from different exports"
        ))
    } else if written != expected {
        Some(format!(
            "resources/{} was edited: its configuration builds the model {expected}, not {written}",
            resources::MODEL_FILE
        ))
    } else {
        None
    };
    let indicators = match (interface, built.info.model_exchange) {
        (Interface::ModelExchange, None) => Err(
            "fmuType is fmi2ModelExchange, but this FMU implements Co-Simulation only (its modelDescription has no \
             <ModelExchange>)"
                .to_string(),
        ),
        (_, me) => Ok(me.map_or(0, |m| m.event_indicators)),
    };
    let indicators = match (mismatch, indicators) {
        (None, Ok(n)) => n,
        (Some(msg), _) | (None, Err(msg)) => {
            logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
            return Err(msg);
        }
    };
    let model = Box::new(built.model);
    Ok(Instance::new(name.to_string(), expected, interface, model, built.table, indicators, logger))
}

/// Export a model as an FMU binary: defines every function of
/// `fmi2Functions.h` with C linkage, each checked at compile time against
/// the standard's function type ([`abi::types`]). Call it once, in a cdylib
/// crate:
///
/// ```ignore
/// mgfmu_export::export_fmu!(mgfmu_plant::Plant);
/// ```
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod __mgfmu_fmi2_functions {
            use $crate::abi::types::*;
            use $crate::abi::*;
            use $crate::ffi;
            use std::ffi::c_char;

            macro_rules! checked {
                ($name:ident : $ty:ident) => {
                    const _: $ty = Some($name);
                };
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                ffi::types_platform()
            }
            checked!(fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE);

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                ffi::version()
            }
            checked!(fmi2GetVersion: fmi2GetVersionTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::set_debug_logging(c, on, n, categories) }
            }
            checked!(fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                fmu_type: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                unsafe { ffi::instantiate::<$model>(name, fmu_type, guid, resources, functions, visible, logging_on) }
            }
            checked!(fmi2Instantiate: fmi2InstantiateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                ffi::free_instance(c)
            }
            checked!(fmi2FreeInstance: fmi2FreeInstanceTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tolerance_defined: fmi2Boolean,
                tolerance: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                ffi::setup_experiment(c, tolerance_defined, tolerance, start, stop_defined, stop)
            }
            checked!(fmi2SetupExperiment: fmi2SetupExperimentTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                ffi::enter_initialization_mode(c)
            }
            checked!(fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                ffi::exit_initialization_mode(c)
            }
            checked!(fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                ffi::terminate(c)
            }
            checked!(fmi2Terminate: fmi2TerminateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                ffi::reset(c)
            }
            checked!(fmi2Reset: fmi2ResetTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::get_real(c, vr, n, value) }
            }
            checked!(fmi2GetReal: fmi2GetRealTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::get_integer(c, vr, n, value) }
            }
            checked!(fmi2GetInteger: fmi2GetIntegerTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::get_boolean(c, vr, n, value) }
            }
            checked!(fmi2GetBoolean: fmi2GetBooleanTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::get_string(c, vr, n, value) }
            }
            checked!(fmi2GetString: fmi2GetStringTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::set_real(c, vr, n, value) }
            }
            checked!(fmi2SetReal: fmi2SetRealTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::set_integer(c, vr, n, value) }
            }
            checked!(fmi2SetInteger: fmi2SetIntegerTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::set_boolean(c, vr, n, value) }
            }
            checked!(fmi2SetBoolean: fmi2SetBooleanTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::set_string(c, vr, n, value) }
            }
            checked!(fmi2SetString: fmi2SetStringTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { ffi::get_fmu_state(c, state) }
            }
            checked!(fmi2GetFMUstate: fmi2GetFMUstateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
                ffi::set_fmu_state(c, state)
            }
            checked!(fmi2SetFMUstate: fmi2SetFMUstateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { ffi::free_fmu_state(c, state) }
            }
            checked!(fmi2FreeFMUstate: fmi2FreeFMUstateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                state: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { ffi::serialized_fmu_state_size(c, state, size) }
            }
            checked!(fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                state: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { ffi::serialize_fmu_state(c, state, bytes, size) }
            }
            checked!(fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                state: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { ffi::deserialize_fmu_state(c, bytes, size, state) }
            }
            checked!(fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknowns: *const fmi2ValueReference,
                _n_unknowns: usize,
                _knowns: *const fmi2ValueReference,
                _n_knowns: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                ffi::get_directional_derivative(c)
            }
            checked!(fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                ffi::enter_event_mode(c)
            }
            checked!(fmi2EnterEventMode: fmi2EnterEventModeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
                unsafe { ffi::new_discrete_states(c, info) }
            }
            checked!(fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                ffi::enter_continuous_time_mode(c)
            }
            checked!(fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                no_set_prior: fmi2Boolean,
                enter_event_mode: *mut fmi2Boolean,
                terminate: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::completed_integrator_step(c, no_set_prior, enter_event_mode, terminate) }
            }
            checked!(fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                ffi::set_time(c, time)
            }
            checked!(fmi2SetTime: fmi2SetTimeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, n: usize) -> fmi2Status {
                unsafe { ffi::set_continuous_states(c, x, n) }
            }
            checked!(fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, dx: *mut fmi2Real, n: usize) -> fmi2Status {
                unsafe { ffi::get_derivatives(c, dx, n) }
            }
            checked!(fmi2GetDerivatives: fmi2GetDerivativesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(c: fmi2Component, z: *mut fmi2Real, n: usize) -> fmi2Status {
                unsafe { ffi::get_event_indicators(c, z, n) }
            }
            checked!(fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, n: usize) -> fmi2Status {
                unsafe { ffi::get_continuous_states(c, x, n) }
            }
            checked!(fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                unsafe { ffi::get_nominals_of_continuous_states(c, x, n) }
            }
            checked!(fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                ffi::set_real_input_derivatives(c)
            }
            checked!(fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                ffi::get_real_output_derivatives(c)
            }
            checked!(fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                _no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                ffi::do_step(c, t, h)
            }
            checked!(fmi2DoStep: fmi2DoStepTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                ffi::cancel_step(c)
            }
            checked!(fmi2CancelStep: fmi2CancelStepTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
                unsafe { ffi::get_status(c, s, value) }
            }
            checked!(fmi2GetStatus: fmi2GetStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
                unsafe { ffi::get_real_status(c, s, value) }
            }
            checked!(fmi2GetRealStatus: fmi2GetRealStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::get_integer_status(c, s, value) }
            }
            checked!(fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::get_boolean_status(c, s, value) }
            }
            checked!(fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::get_string_status(c, s, value) }
            }
            checked!(fmi2GetStringStatus: fmi2GetStringStatusTYPE);
        }
    };
}
