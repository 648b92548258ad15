//! A HELICS value federate with a deadline on everything that waits for
//! the rest of the federation: joining the broker, entering initializing
//! and executing mode, each initialization iteration, each time request,
//! leaving. The waiting calls are HELICS's asynchronous ones, polled until
//! they complete or the deadline passes, so a peer that died (or hangs)
//! and a broker that is not there give an error that names the call and
//! the time instead of a process that never returns.

use crate::api::{consts, CError, Handle, Helics};
use crate::HelicsError;
use std::ffi::{c_char, CString};
use std::time::{Duration, Instant};

/// HELICS's core types that connect processes on one or several machines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CoreType {
    #[default]
    Zmq,
    Tcp,
}

impl CoreType {
    pub fn name(self) -> &'static str {
        match self {
            CoreType::Zmq => "zmq",
            CoreType::Tcp => "tcp",
        }
    }

    pub fn from_name(s: &str) -> Option<CoreType> {
        match s {
            "zmq" => Some(CoreType::Zmq),
            "tcp" => Some(CoreType::Tcp),
            _ => None,
        }
    }
}

/// How to join a federation.
#[derive(Debug, Clone)]
pub struct Config {
    /// The federate's name in the federation (unique).
    pub name: String,
    pub core: CoreType,
    /// The broker's address (`tcp://host:port` for zmq, `host:port` for
    /// tcp); None: the local default broker.
    pub broker_address: Option<String>,
    /// The federate's period (s): it is granted only multiples of it.
    pub period: f64,
    /// The longest any call may wait for the rest of the federation.
    pub timeout: Duration,
    /// HELICS's own console messages: errors only (else warnings too).
    pub quiet: bool,
}

/// The value type of a publication (inputs are read as f64).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    Double,
    Integer,
    Boolean,
}

impl ValueType {
    fn code(self) -> i32 {
        match self {
            ValueType::Double => consts::DATA_TYPE_DOUBLE,
            ValueType::Integer => consts::DATA_TYPE_INT,
            ValueType::Boolean => consts::DATA_TYPE_BOOLEAN,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Startup,
    Initializing,
    Executing,
    Closed,
}

struct Publication {
    handle: Handle,
    ty: ValueType,
    key: String,
}

struct Input {
    handle: Handle,
    target: String,
}

/// A joined value federate.
pub struct Federate {
    h: &'static Helics,
    fed: Handle,
    name: String,
    timeout: Duration,
    broker: String,
    publications: Vec<Publication>,
    inputs: Vec<Input>,
    mode: Mode,
    /// The last granted time (s of HELICS time).
    time: f64,
    /// An asynchronous call timed out and is still pending inside HELICS:
    /// every further call on the federate would wait for it (HELICS
    /// completes a pending request first, without a deadline), so none is
    /// made.
    stuck: bool,
}

// SAFETY: a HELICS federate object may be used from any thread, one call
// at a time; `Federate` is not `Sync` and every method takes `&mut self`
// or reads only its own fields, so calls never overlap.
unsafe impl Send for Federate {}

/// The raw pointers handed to the thread that joins the broker.
struct Joining {
    info: Handle,
    name: CString,
}
// SAFETY: the federate info is used by that thread alone until it returns.
unsafe impl Send for Joining {}
struct Joined(Handle, Option<(i32, String)>);
// SAFETY: handed back once, then used by the receiving thread alone.
unsafe impl Send for Joined {}

/// A time as HELICS keeps it (integer nanoseconds), for messages: 3.518,
/// not 3.5180000000000002.
fn ns(t: f64) -> f64 {
    if t.abs() < 1e15 {
        (t * 1e9).round() / 1e9
    } else {
        t
    }
}

fn cstring(s: &str, what: &str) -> Result<CString, HelicsError> {
    CString::new(s).map_err(|_| HelicsError::Argument(format!("{what} `{s}` contains a NUL character")))
}

impl Federate {
    /// Create the federate and connect to the broker. Waits at most
    /// `config.timeout` for the broker.
    pub fn join(h: &'static Helics, config: &Config) -> Result<Federate, HelicsError> {
        let name = cstring(&config.name, "the federate name")?;
        if !(config.period.is_finite() && config.period > 0.0) {
            return Err(HelicsError::Argument(format!("the period {} s must be positive", config.period)));
        }
        let api = &h.api;
        let broker = config.broker_address.clone().unwrap_or_else(|| "the default local address".into());
        let call_error = |call: &'static str, (code, message): (i32, String)| HelicsError::Call {
            federate: config.name.clone(),
            call,
            when: String::new(),
            code,
            message,
        };
        // SAFETY: the federate info is created, filled and freed here (or
        // by the joining thread); every string outlives its call.
        unsafe {
            let info = (api.create_federate_info)();
            let mut e = CError::new();
            let core = cstring(config.core.name(), "core type")?;
            (api.federate_info_set_core_type_from_string)(info, core.as_ptr(), &mut e);
            // One federate per core (one mgfmu process); HELICS's own tick
            // (its heartbeat, two missed ones count as lost) and connection
            // timeout follow ours, so it notices a dead broker about as soon
            // as we would give up.
            let ms = config.timeout.as_millis().max(1);
            let tick = (ms / 4).clamp(100, 5000);
            let init = cstring(&format!("--federates=1 --timeout={ms}ms --tick={tick}ms"), "core options")?;
            if e.take().is_none() {
                (api.federate_info_set_core_init_string)(info, init.as_ptr(), &mut e);
            }
            if let Some(addr) = &config.broker_address {
                let addr = cstring(addr, "the broker address")?;
                if e.take().is_none() {
                    (api.federate_info_set_broker)(info, addr.as_ptr(), &mut e);
                }
            }
            if e.take().is_none() {
                (api.federate_info_set_time_property)(info, consts::PROPERTY_TIME_PERIOD, config.period, &mut e);
            }
            if e.take().is_none() {
                // Granted exactly the times requested, never earlier.
                (api.federate_info_set_flag_option)(info, consts::FLAG_UNINTERRUPTIBLE, 1, &mut e);
            }
            if e.take().is_none() {
                let level = if config.quiet { consts::LOG_LEVEL_ERROR } else { consts::LOG_LEVEL_WARNING };
                (api.federate_info_set_integer_property)(info, consts::PROPERTY_INT_LOG_LEVEL, level, &mut e);
            }
            if let Some(err) = e.take() {
                (api.federate_info_free)(info);
                return Err(call_error("helicsFederateInfoSet*", err));
            }
            // helicsCreateValueFederate connects to the broker and blocks
            // (HELICS retries for several times its own timeout); it runs on
            // a thread so that the deadline holds. On a timeout that thread
            // is left blocked and ends with the process.
            let joining = Joining { info, name };
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let joining = joining;
                let mut e = CError::new();
                let fed = (api.create_value_federate)(joining.name.as_ptr(), joining.info, &mut e);
                (api.federate_info_free)(joining.info);
                let _ = tx.send(Joined(fed, e.take()));
            });
            let joined = rx.recv_timeout(config.timeout).map_err(|_| HelicsError::Timeout {
                federate: config.name.clone(),
                call: "helicsCreateValueFederate",
                when: String::new(),
                seconds: config.timeout.as_secs_f64(),
                hint: format!(
                    "no broker answered at {broker} with core type {}: start one (`helics_broker -f N`) with the same \
                     core type (--core) and address (--broker-address)",
                    config.core.name()
                ),
            })?;
            if let Some(err) = joined.1 {
                let hint = format!(" (broker: {broker}, core type {})", config.core.name());
                let (code, message) = err;
                return Err(call_error("helicsCreateValueFederate", (code, message + &hint)));
            }
            Ok(Federate {
                h,
                fed: joined.0,
                name: config.name.clone(),
                timeout: config.timeout,
                broker,
                publications: Vec::new(),
                inputs: Vec::new(),
                mode: Mode::Startup,
                time: 0.0,
                stuck: false,
            })
        }
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// The last granted time (HELICS time, s).
    pub fn time(&self) -> f64 {
        self.time
    }

    fn when(&self) -> String {
        match self.mode {
            Mode::Startup => "before initialization ".into(),
            Mode::Initializing => "in initialization ".into(),
            Mode::Executing | Mode::Closed => format!("at t = {} s ", ns(self.time)),
        }
    }

    fn check(&self, call: &'static str, e: &CError) -> Result<(), HelicsError> {
        match e.take() {
            None => Ok(()),
            Some((code, message)) => {
                Err(HelicsError::Call { federate: self.name.clone(), call, when: self.when(), code, message })
            }
        }
    }

    /// A global publication named `key`, e.g. `plant.dg[1].omega`.
    pub fn add_publication(&mut self, key: &str, ty: ValueType, unit: &str) -> Result<usize, HelicsError> {
        let k = cstring(key, "publication")?;
        let u = cstring(unit, "unit")?;
        let mut e = CError::new();
        // SAFETY: a live federate handle; the strings outlive the call.
        let handle =
            unsafe { (self.h.api.register_global_publication)(self.fed, k.as_ptr(), ty.code(), u.as_ptr(), &mut e) };
        self.check("helicsFederateRegisterGlobalPublication", &e)?;
        self.publications.push(Publication { handle, ty, key: key.to_string() });
        Ok(self.publications.len() - 1)
    }

    /// An input subscribed to the publication `target`; HELICS refuses to
    /// start the federation if nobody publishes it.
    pub fn add_input(&mut self, target: &str, unit: &str) -> Result<usize, HelicsError> {
        let t = cstring(target, "subscription")?;
        let u = cstring(unit, "unit")?;
        let mut e = CError::new();
        // SAFETY: a live federate handle; the strings outlive the calls.
        let handle = unsafe { (self.h.api.register_subscription)(self.fed, t.as_ptr(), u.as_ptr(), &mut e) };
        self.check("helicsFederateRegisterSubscription", &e)?;
        // SAFETY: the input handle just registered.
        unsafe {
            (self.h.api.input_set_option)(handle, consts::HANDLE_OPTION_CONNECTION_REQUIRED, 1, &mut e);
            self.check("helicsInputSetOption", &e)?;
            (self.h.api.input_set_default_double)(handle, f64::NAN, &mut e);
            self.check("helicsInputSetDefaultDouble", &e)?;
        }
        self.inputs.push(Input { handle, target: target.to_string() });
        Ok(self.inputs.len() - 1)
    }

    pub fn publication_key(&self, i: usize) -> &str {
        &self.publications[i].key
    }

    pub fn input_target(&self, i: usize) -> &str {
        &self.inputs[i].target
    }

    /// Poll the pending asynchronous call until it completes or the
    /// deadline passes. Spins briefly (a localhost grant takes tens of
    /// microseconds), then yields, then sleeps in growing steps.
    fn wait(&mut self, call: &'static str, hint: &str) -> Result<(), HelicsError> {
        let started = Instant::now();
        let mut polls = 0u32;
        loop {
            let mut e = CError::new();
            // SAFETY: a live federate handle.
            let done = unsafe { (self.h.api.is_async_operation_completed)(self.fed, &mut e) };
            self.check(call, &e)?;
            if done != 0 {
                return Ok(());
            }
            polls += 1;
            if polls < 200 {
                std::hint::spin_loop();
                continue;
            }
            let waited = started.elapsed();
            if waited > self.timeout {
                self.stuck = true;
                return Err(HelicsError::Timeout {
                    federate: self.name.clone(),
                    call,
                    when: self.when(),
                    seconds: self.timeout.as_secs_f64(),
                    hint: hint.to_string(),
                });
            }
            if waited < Duration::from_millis(5) {
                std::thread::yield_now();
            } else {
                std::thread::sleep((waited / 8).clamp(Duration::from_micros(20), Duration::from_millis(5)));
            }
        }
    }

    /// Wait until every federate the broker expects has joined and
    /// entered initializing mode.
    pub fn enter_initializing_mode(&mut self) -> Result<(), HelicsError> {
        let mut e = CError::new();
        // SAFETY: a live federate handle.
        unsafe { (self.h.api.enter_initializing_mode_async)(self.fed, &mut e) };
        self.check("helicsFederateEnterInitializingModeAsync", &e)?;
        let hint = format!(
            "the broker at {} starts the federation when every federate it was started for (helics_broker -f N) has \
             joined; is each one running?",
            self.broker
        );
        self.wait("helicsFederateEnterInitializingMode", &hint)?;
        // SAFETY: completes the call just polled.
        unsafe { (self.h.api.enter_initializing_mode_complete)(self.fed, &mut e) };
        self.check("helicsFederateEnterInitializingMode", &e)?;
        self.mode = Mode::Initializing;
        Ok(())
    }

    fn enter_executing(&mut self, request: i32) -> Result<i32, HelicsError> {
        let mut e = CError::new();
        // SAFETY: a live federate handle.
        unsafe { (self.h.api.enter_executing_mode_iterative_async)(self.fed, request, &mut e) };
        self.check("helicsFederateEnterExecutingModeIterativeAsync", &e)?;
        self.wait(
            "helicsFederateEnterExecutingModeIterative",
            "a peer federate did not finish its initialization: it died, hangs, or takes longer than --timeout",
        )?;
        // SAFETY: completes the call just polled.
        let result = unsafe { (self.h.api.enter_executing_mode_iterative_complete)(self.fed, &mut e) };
        self.check("helicsFederateEnterExecutingModeIterative", &e)?;
        match result {
            consts::ITERATION_RESULT_ERROR => Err(self.halted("helicsFederateEnterExecutingModeIterative", "an error")),
            consts::ITERATION_RESULT_HALTED => Err(self.halted("helicsFederateEnterExecutingModeIterative", "a halt")),
            r => Ok(r),
        }
    }

    fn halted(&self, call: &'static str, what: &str) -> HelicsError {
        HelicsError::Call {
            federate: self.name.clone(),
            call,
            when: self.when(),
            code: 0,
            message: format!("the federation ended with {what} (a peer federate failed or left)"),
        }
    }

    /// One initialization iteration: every value published so far reaches
    /// the subscribers, and each federate that iterates waits for the
    /// others' (a forced iteration, so the rounds of all mgfmu federates
    /// stay in step).
    pub fn iterate_initialization(&mut self) -> Result<(), HelicsError> {
        match self.enter_executing(consts::ITERATION_REQUEST_FORCE_ITERATION)? {
            consts::ITERATION_RESULT_ITERATING => Ok(()),
            other => Err(HelicsError::Call {
                federate: self.name.clone(),
                call: "helicsFederateEnterExecutingModeIterative",
                when: self.when(),
                code: 0,
                message: format!("a forced initialization iteration returned {other}, not ITERATING"),
            }),
        }
    }

    /// Leave initialization; the values published in it are the inputs at
    /// time 0.
    pub fn enter_executing_mode(&mut self) -> Result<(), HelicsError> {
        self.enter_executing(consts::ITERATION_REQUEST_NO_ITERATION)?;
        self.mode = Mode::Executing;
        self.time = 0.0;
        Ok(())
    }

    /// Request time `t` and wait for its grant; anything but `t` (to a
    /// nanosecond) is an error.
    pub fn request_time(&mut self, t: f64) -> Result<(), HelicsError> {
        let mut e = CError::new();
        // SAFETY: a live federate handle.
        unsafe { (self.h.api.request_time_async)(self.fed, t, &mut e) };
        self.check("helicsFederateRequestTimeAsync", &e)?;
        let hint = format!(
            "no grant of t = {} s: a peer federate stopped advancing (it died, hangs in a step, or is slower than \
             --timeout) or the broker at {} is gone",
            ns(t),
            self.broker
        );
        self.wait("helicsFederateRequestTime", &hint)?;
        // SAFETY: completes the call just polled.
        let granted = unsafe { (self.h.api.request_time_complete)(self.fed, &mut e) };
        self.check("helicsFederateRequestTime", &e)?;
        if (granted - t).abs() > 1e-9 {
            let why = if granted >= 1e15 { " (the federation ended: every peer federate has left)" } else { "" };
            return Err(HelicsError::Call {
                federate: self.name.clone(),
                call: "helicsFederateRequestTime",
                when: format!("at t = {} s ", ns(self.time)),
                code: 0,
                message: format!("requested t = {} s, granted t = {} s{why}", ns(t), ns(granted)),
            });
        }
        self.time = t;
        Ok(())
    }

    /// Publish publication `i` (converted to its type: integers rounded
    /// toward zero, Booleans true unless 0).
    pub fn publish(&mut self, i: usize, value: f64) -> Result<(), HelicsError> {
        let p = &self.publications[i];
        let mut e = CError::new();
        // SAFETY: a publication handle of this live federate.
        unsafe {
            match p.ty {
                ValueType::Double => (self.h.api.publish_double)(p.handle, value, &mut e),
                ValueType::Integer => (self.h.api.publish_integer)(p.handle, value as i64, &mut e),
                ValueType::Boolean => (self.h.api.publish_boolean)(p.handle, i32::from(value != 0.0), &mut e),
            }
        }
        self.check("helicsPublicationPublish", &e)
    }

    /// Has input `i` received a value since it was last read?
    pub fn is_updated(&self, i: usize) -> bool {
        // SAFETY: an input handle of this live federate.
        unsafe { (self.h.api.input_is_updated)(self.inputs[i].handle) != 0 }
    }

    /// The HELICS time of input `i`'s last value.
    pub fn last_update_time(&self, i: usize) -> f64 {
        // SAFETY: an input handle of this live federate.
        unsafe { (self.h.api.input_last_update_time)(self.inputs[i].handle) }
    }

    /// Input `i`'s current value (NaN before any was received); clears
    /// its updated mark.
    pub fn value(&mut self, i: usize) -> Result<f64, HelicsError> {
        let mut e = CError::new();
        // SAFETY: an input handle of this live federate.
        let v = unsafe { (self.h.api.input_get_double)(self.inputs[i].handle, &mut e) };
        self.check("helicsInputGetDouble", &e)?;
        Ok(v)
    }

    /// End the federation for everyone with `message` (the peers' calls
    /// fail with it). Best effort: the federate may already be broken.
    pub fn global_error(&mut self, message: &str) {
        if self.mode == Mode::Closed || self.stuck {
            return;
        }
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let mut e = CError::new();
        // SAFETY: a live federate handle; the string outlives the call.
        unsafe {
            (self.h.api.global_error)(self.fed, consts::ERROR_USER_ABORT, text.as_ptr() as *const c_char, &mut e)
        };
    }

    /// Leave the federation (waits at most the timeout for the broker's
    /// acknowledgement).
    pub fn finalize(&mut self) -> Result<(), HelicsError> {
        if self.mode == Mode::Closed {
            return Ok(());
        }
        if self.stuck {
            return Err(HelicsError::Call {
                federate: self.name.clone(),
                call: "helicsFederateDisconnect",
                when: self.when(),
                code: 0,
                message: "not attempted: an earlier call timed out and is still pending".into(),
            });
        }
        let mut e = CError::new();
        // SAFETY: a live federate handle.
        unsafe { (self.h.api.disconnect_async)(self.fed, &mut e) };
        self.check("helicsFederateDisconnectAsync", &e)?;
        self.wait("helicsFederateDisconnect", "the broker did not acknowledge")?;
        // SAFETY: completes the call just polled.
        unsafe { (self.h.api.disconnect_complete)(self.fed, &mut e) };
        self.mode = Mode::Closed;
        self.check("helicsFederateDisconnect", &e)
    }
}

impl Drop for Federate {
    fn drop(&mut self) {
        if self.stuck {
            // Freeing it would wait for the pending call; the process is
            // ending with the error.
            return;
        }
        if self.mode != Mode::Closed {
            // Not finalized: an error path. Leave without waiting long.
            self.timeout = self.timeout.min(Duration::from_secs(2));
            if self.finalize().is_err() && self.mode != Mode::Closed {
                // A call may still be pending inside HELICS: freeing the
                // federate under it is not safe. The process is ending.
                return;
            }
        }
        // SAFETY: the handle is not used after this, and no call is pending.
        unsafe { (self.h.api.federate_free)(self.fed) };
    }
}
