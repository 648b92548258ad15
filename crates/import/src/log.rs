//! Receiving an FMU's log messages when importing it (the master, the
//! checker, the tests): `fmi2CallbackFunctions` whose variadic logger is the
//! C shim `csrc/log_shim.c`, and whose `componentEnvironment` points at a
//! [`LogEnv`] that the shim hands back, so every message arrives with the
//! environment pointer the FMU was given.

use fmi::fmi2::binding::{fmi2CallbackFunctions, fmi2ComponentEnvironment, fmi2Status, fmi2String};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// One message an FMU sent to its logger.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    pub instance: String,
    /// fmi2Status of the message (0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal).
    pub status: i32,
    pub category: String,
    pub message: String,
    /// The componentEnvironment the FMU passed back.
    pub env: usize,
}

type Sink = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

extern "C" {
    // Declared with the standard's types, so it is an fmi2CallbackLogger as is.
    fn mgfmu_log_shim(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        format: fmi2String,
        ...
    );
}

/// Called with each message as it arrives (e.g. to print it), besides
/// keeping it for [`LogEnv::take`].
type Echo = Box<dyn Fn(&LogRecord) + Send + Sync>;

/// The componentEnvironment: the shim reads `sink` (first member, as the C
/// struct declares it); the rest is ours.
#[repr(C)]
pub struct LogEnv {
    sink: Sink,
    records: Mutex<Vec<LogRecord>>,
    /// Set after each message is kept: [`LogEnv::take`], asked after every
    /// fmi2 call, takes the lock only when there is something to take.
    pending: AtomicBool,
    echo: Option<Echo>,
}

unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        "(null)".into()
    } else {
        // SAFETY: the shim passes NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

unsafe extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // A panic must not unwind into the FMU's C frames.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: `env` is the LogEnv we handed to fmi2Instantiate; the
        // shim only calls us with it, and with C strings.
        let env_ref = unsafe { &*(env as *const LogEnv) };
        let record = unsafe {
            LogRecord {
                instance: text(instance),
                status,
                category: text(category),
                message: text(message),
                env: env as usize,
            }
        };
        if let Some(echo) = &env_ref.echo {
            echo(&record);
        }
        env_ref.records.lock().unwrap_or_else(|p| p.into_inner()).push(record);
        env_ref.pending.store(true, Ordering::Release);
    });
}

impl LogEnv {
    /// A boxed environment (its address must not move while an FMU holds it).
    pub fn new(echo: Option<Echo>) -> Box<LogEnv> {
        Box::new(LogEnv { sink, records: Mutex::new(Vec::new()), pending: AtomicBool::new(false), echo })
    }

    /// Callbacks for `fmi2Instantiate` that log into this environment.
    pub fn callbacks(self: &LogEnv) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: Some(mgfmu_log_shim),
            allocateMemory: Some(calloc_callback),
            freeMemory: Some(free_callback),
            stepFinished: None,
            componentEnvironment: self as *const LogEnv as fmi2ComponentEnvironment,
        }
    }

    pub fn env_ptr(&self) -> usize {
        self as *const LogEnv as usize
    }

    /// Take the messages received so far. `pending` is cleared under the
    /// lock, and a message sets it after it is in the list (after the lock
    /// is released): one kept while this runs is taken now or by the next
    /// call, never left behind.
    pub fn take(&self) -> Vec<LogRecord> {
        if !self.pending.load(Ordering::Acquire) {
            return Vec::new();
        }
        let mut records = self.records.lock().unwrap_or_else(|p| p.into_inner());
        self.pending.store(false, Ordering::Relaxed);
        std::mem::take(&mut *records)
    }
}

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// The standard's allocateMemory: calloc.
///
/// # Safety
/// None beyond calloc's: any sizes; the caller frees the block with
/// [`free_callback`].
unsafe extern "C" fn calloc_callback(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc accepts any sizes.
    unsafe { calloc(n, size) }
}

/// The standard's freeMemory: free.
///
/// # Safety
/// `p` is NULL or a block from [`calloc_callback`] not freed before.
unsafe extern "C" fn free_callback(p: *mut c_void) {
    // SAFETY: the FMU frees what allocateMemory returned (or NULL).
    unsafe { free(p) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Messages from another thread (an FMU's own threads may log) while
    /// the importer takes after each call: none is lost or taken twice.
    #[test]
    fn messages_logged_while_taking_are_taken_once() {
        const N: usize = 20_000;
        let env = LogEnv::new(None);
        let address = env.env_ptr();
        let logger = std::thread::spawn(move || {
            let (instance, category) = (c"i".as_ptr(), c"logAll".as_ptr());
            for k in 0..N {
                let message = std::ffi::CString::new(k.to_string()).unwrap();
                // SAFETY: `address` is the LogEnv, alive until after the join.
                unsafe { sink(address as *mut c_void, instance, 0, category, message.as_ptr()) };
            }
        });
        let mut seen = Vec::new();
        while !logger.is_finished() {
            seen.extend(env.take().into_iter().map(|r| r.message.parse::<usize>().unwrap()));
        }
        logger.join().unwrap();
        seen.extend(env.take().into_iter().map(|r| r.message.parse::<usize>().unwrap()));
        assert_eq!(seen, (0..N).collect::<Vec<_>>());
        assert!(env.take().is_empty());
    }
}
