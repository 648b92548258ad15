//! The part of HELICS's C API (`helics/helics.h`, HELICS 3) that mgfmu
//! calls, as a table of function pointers resolved from a libhelics opened
//! at run time. Each signature below is copied from `helics.h` 3.6.1; the
//! handle types there are all `void*`, `HelicsTime` is `double`,
//! `HelicsBool` and the enums are `int`.

use std::ffi::{c_char, c_int, c_void, CStr};
use std::path::{Path, PathBuf};

use crate::HelicsError;

pub(crate) type Handle = *mut c_void;

/// `HelicsError`: a code (0 = ok) and a message owned by the library,
/// valid until the next call on the same object; copied at once.
#[repr(C)]
pub(crate) struct CError {
    pub(crate) error_code: i32,
    pub(crate) message: *const c_char,
}

impl CError {
    pub(crate) fn new() -> CError {
        CError { error_code: 0, message: std::ptr::null() }
    }

    pub(crate) fn take(&self) -> Option<(i32, String)> {
        if self.error_code == 0 {
            return None;
        }
        let message = if self.message.is_null() {
            String::from("(no message)")
        } else {
            // SAFETY: HELICS sets a NUL-terminated message with the code.
            unsafe { CStr::from_ptr(self.message) }.to_string_lossy().into_owned()
        };
        Some((self.error_code, message))
    }
}

/// From `helics_enums.h`.
pub(crate) mod consts {
    pub(crate) const PROPERTY_TIME_PERIOD: i32 = 140;
    pub(crate) const PROPERTY_INT_LOG_LEVEL: i32 = 271;
    pub(crate) const FLAG_UNINTERRUPTIBLE: i32 = 1;
    pub(crate) const HANDLE_OPTION_CONNECTION_REQUIRED: i32 = 397;
    pub(crate) const DATA_TYPE_DOUBLE: i32 = 1;
    pub(crate) const DATA_TYPE_INT: i32 = 2;
    pub(crate) const DATA_TYPE_BOOLEAN: i32 = 7;
    pub(crate) const ITERATION_REQUEST_NO_ITERATION: i32 = 0;
    pub(crate) const ITERATION_REQUEST_FORCE_ITERATION: i32 = 1;
    pub(crate) const ITERATION_RESULT_ERROR: i32 = 1;
    pub(crate) const ITERATION_RESULT_HALTED: i32 = 2;
    pub(crate) const ITERATION_RESULT_ITERATING: i32 = 3;
    pub(crate) const ERROR_USER_ABORT: i32 = 130;
    pub(crate) const LOG_LEVEL_ERROR: i32 = 0;
    pub(crate) const LOG_LEVEL_WARNING: i32 = 3;
}

type InfoSetString = unsafe extern "C" fn(Handle, *const c_char, *mut CError);

macro_rules! api {
    ($($field:ident = $symbol:literal: $ty:ty;)*) => {
        /// The functions, resolved once.
        pub(crate) struct Api {
            $(pub(crate) $field: $ty,)*
        }

        impl Api {
            /// # Safety
            /// `lib` must be a libhelics whose exported functions have the
            /// signatures above (checked by the version, see [`Helics::open`]).
            unsafe fn resolve(lib: &libloading::Library, path: &Path) -> Result<Api, HelicsError> {
                Ok(Api {
                    $($field: {
                        // SAFETY: the caller vouches for the signature.
                        let f = unsafe { lib.get::<$ty>(concat!($symbol, "\0").as_bytes()) }.map_err(|e| {
                            HelicsError::Load { path: path.to_path_buf(), message: format!("no function {}: {e}", $symbol) }
                        })?;
                        *f
                    },)*
                })
            }
        }
    };
}

api! {
    create_federate_info = "helicsCreateFederateInfo": unsafe extern "C" fn() -> Handle;
    federate_info_free = "helicsFederateInfoFree": unsafe extern "C" fn(Handle);
    federate_info_set_core_type_from_string = "helicsFederateInfoSetCoreTypeFromString": InfoSetString;
    federate_info_set_core_init_string = "helicsFederateInfoSetCoreInitString": InfoSetString;
    federate_info_set_broker = "helicsFederateInfoSetBroker": InfoSetString;
    federate_info_set_time_property = "helicsFederateInfoSetTimeProperty":
        unsafe extern "C" fn(Handle, c_int, f64, *mut CError);
    federate_info_set_flag_option = "helicsFederateInfoSetFlagOption":
        unsafe extern "C" fn(Handle, c_int, c_int, *mut CError);
    federate_info_set_integer_property = "helicsFederateInfoSetIntegerProperty":
        unsafe extern "C" fn(Handle, c_int, c_int, *mut CError);
    create_value_federate = "helicsCreateValueFederate":
        unsafe extern "C" fn(*const c_char, Handle, *mut CError) -> Handle;
    register_global_publication = "helicsFederateRegisterGlobalPublication":
        unsafe extern "C" fn(Handle, *const c_char, c_int, *const c_char, *mut CError) -> Handle;
    register_subscription = "helicsFederateRegisterSubscription":
        unsafe extern "C" fn(Handle, *const c_char, *const c_char, *mut CError) -> Handle;
    input_set_option = "helicsInputSetOption": unsafe extern "C" fn(Handle, c_int, c_int, *mut CError);
    input_set_default_double = "helicsInputSetDefaultDouble": unsafe extern "C" fn(Handle, f64, *mut CError);
    enter_initializing_mode_async = "helicsFederateEnterInitializingModeAsync":
        unsafe extern "C" fn(Handle, *mut CError);
    enter_initializing_mode_complete = "helicsFederateEnterInitializingModeComplete":
        unsafe extern "C" fn(Handle, *mut CError);
    enter_executing_mode_iterative_async = "helicsFederateEnterExecutingModeIterativeAsync":
        unsafe extern "C" fn(Handle, c_int, *mut CError);
    enter_executing_mode_iterative_complete = "helicsFederateEnterExecutingModeIterativeComplete":
        unsafe extern "C" fn(Handle, *mut CError) -> c_int;
    request_time_async = "helicsFederateRequestTimeAsync": unsafe extern "C" fn(Handle, f64, *mut CError);
    request_time_complete = "helicsFederateRequestTimeComplete": unsafe extern "C" fn(Handle, *mut CError) -> f64;
    is_async_operation_completed = "helicsFederateIsAsyncOperationCompleted":
        unsafe extern "C" fn(Handle, *mut CError) -> c_int;
    publish_double = "helicsPublicationPublishDouble": unsafe extern "C" fn(Handle, f64, *mut CError);
    publish_integer = "helicsPublicationPublishInteger": unsafe extern "C" fn(Handle, i64, *mut CError);
    publish_boolean = "helicsPublicationPublishBoolean": unsafe extern "C" fn(Handle, c_int, *mut CError);
    input_get_double = "helicsInputGetDouble": unsafe extern "C" fn(Handle, *mut CError) -> f64;
    input_is_updated = "helicsInputIsUpdated": unsafe extern "C" fn(Handle) -> c_int;
    input_last_update_time = "helicsInputLastUpdateTime": unsafe extern "C" fn(Handle) -> f64;
    global_error = "helicsFederateGlobalError": unsafe extern "C" fn(Handle, c_int, *const c_char, *mut CError);
    disconnect_async = "helicsFederateDisconnectAsync": unsafe extern "C" fn(Handle, *mut CError);
    disconnect_complete = "helicsFederateDisconnectComplete": unsafe extern "C" fn(Handle, *mut CError);
    federate_free = "helicsFederateFree": unsafe extern "C" fn(Handle);
}

/// An opened libhelics: its functions and version. Opened once per process
/// and never closed (HELICS keeps threads and global state for the life of
/// the process).
pub struct Helics {
    pub(crate) api: Api,
    version: String,
    path: PathBuf,
}

/// The HELICS versions whose C API has the functions and meanings used
/// here (3.x; tested with 3.6.1, the PyPI wheel's).
pub const SUPPORTED_MAJOR: u32 = 3;

impl Helics {
    /// Open libhelics at `path` and check it is HELICS 3.
    pub fn open(path: &Path) -> Result<&'static Helics, HelicsError> {
        let load = |message: String| HelicsError::Load { path: path.to_path_buf(), message };
        // SAFETY: loading a shared library runs its initializers; libhelics'
        // only start its logging and thread pools.
        let lib = unsafe { libloading::Library::new(path) }.map_err(|e| load(e.to_string()))?;
        // The version first, alone: the rest of the table is only trusted
        // for a HELICS 3 library.
        // SAFETY: `helicsGetVersion` is `const char* (void)` in every HELICS.
        let version = unsafe {
            let get = lib
                .get::<unsafe extern "C" fn() -> *const c_char>(b"helicsGetVersion\0")
                .map_err(|e| load(format!("not a HELICS library (no helicsGetVersion: {e})")))?;
            let v = get();
            if v.is_null() {
                return Err(load("helicsGetVersion returned NULL".into()));
            }
            CStr::from_ptr(v).to_string_lossy().into_owned()
        };
        let major = version.split(['.', ' ']).next().and_then(|m| m.parse::<u32>().ok());
        if major != Some(SUPPORTED_MAJOR) {
            return Err(HelicsError::Version { path: path.to_path_buf(), found: version });
        }
        // SAFETY: a HELICS 3 library has these functions with the
        // signatures of its helics.h, which the table copies.
        let api = unsafe { Api::resolve(&lib, path)? };
        // Never unloaded: see the type's documentation.
        std::mem::forget(lib);
        Ok(Box::leak(Box::new(Helics { api, version, path: path.to_path_buf() })))
    }

    /// `helicsGetVersion()`, e.g. `3.6.1 (2025-02-24)`.
    pub fn version(&self) -> &str {
        &self.version
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}
