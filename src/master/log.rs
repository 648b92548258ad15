//! FMU log messages. rust-fmi gives every FMU the same C logger, which
//! forwards each message to the `log` crate with the instance name as the
//! target. We install a `log::Log` that keeps those messages in a
//! thread-local buffer: FMI 2.0 co-simulation calls are synchronous, so the
//! messages an FMU logs during a call arrive on the thread that made the
//! call, and the [`Slave`](super::loader::Slave) that made it collects them.
//! Parallel runs (tests) therefore never see each other's messages.

use std::cell::RefCell;
use std::sync::OnceLock;

/// One message an FMU sent to its logger.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuMessage {
    pub instance: String,
    /// Info for fmi2OK, Warn for fmi2Warning, Error for fmi2Error and
    /// fmi2Fatal, Trace for fmi2Discard (rust-fmi's mapping).
    pub level: log::Level,
    pub message: String,
}

impl std::fmt::Display for FmuMessage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let level = match self.level {
            log::Level::Error => "error",
            log::Level::Warn => "warning",
            log::Level::Info => "info",
            log::Level::Debug | log::Level::Trace => "debug",
        };
        write!(f, "[{}] {level}: {}", self.instance, self.message)
    }
}

thread_local! {
    static PENDING: RefCell<Vec<FmuMessage>> = const { RefCell::new(Vec::new()) };
}

struct MasterLogger;

/// rust-fmi's logger (fmi-sys `callback_log`) marks FMU messages with this
/// module path.
const FMU_MODULE: &str = "logger";

impl log::Log for MasterLogger {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() == Some(FMU_MODULE) {
            let message = FmuMessage {
                instance: record.target().to_string(),
                level: record.level(),
                message: record.args().to_string(),
            };
            PENDING.with(|p| p.borrow_mut().push(message));
        } else if record.level() <= log::Level::Warn {
            // rust-fmi's own complaints (e.g. a null FMU state).
            eprintln!("{}: {}", record.target(), record.args());
        }
    }

    fn flush(&self) {}
}

static INSTALLED: OnceLock<bool> = OnceLock::new();

/// Install the logger once per process. Returns false if another `log`
/// logger was installed first (then FMU messages go there instead).
pub fn install() -> bool {
    *INSTALLED.get_or_init(|| {
        static LOGGER: MasterLogger = MasterLogger;
        let ok = log::set_logger(&LOGGER).is_ok();
        if ok {
            log::set_max_level(log::LevelFilter::Trace);
        }
        ok
    })
}

/// The messages FMUs logged on this thread since the last call.
pub fn take_thread_messages() -> Vec<FmuMessage> {
    PENDING.with(|p| std::mem::take(&mut *p.borrow_mut()))
}
