//! The FMU's logger: categories switched by `fmi2SetDebugLogging`, messages
//! delivered to the importer's callback with its `componentEnvironment`.

use crate::abi::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use mgfmu_fmi2::Status;
use std::ffi::CString;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Category {
    Warning,
    Error,
    Fatal,
    Events,
    Calls,
}

impl Category {
    const ALL: [Category; 5] = [Category::Warning, Category::Error, Category::Fatal, Category::Events, Category::Calls];

    fn name(self) -> &'static str {
        match self {
            Category::Warning => "logStatusWarning",
            Category::Error => "logStatusError",
            Category::Fatal => "logStatusFatal",
            Category::Events => "logEvents",
            Category::Calls => "logCalls",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// A Rust-side message sink, for tests and in-process use.
type RustSink = Box<dyn FnMut(Status, &str, &str) + Send>;

enum Sink {
    C { callback: fmi2CallbackLogger, env: fmi2ComponentEnvironment },
    Rust(RustSink),
}

pub struct Logger {
    sink: Sink,
    instance_name: CString,
    logging_on: bool,
    enabled: [bool; 5],
}

// SAFETY: the callback and `componentEnvironment` belong to the master, which
// may call the instance from any thread (FMI 2.0 section 2.1.5 leaves thread
// use to the master); we only ever hand `env` back to the master's callback,
// and every access is serialized by the instance's mutex.
unsafe impl Send for Logger {}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

impl Logger {
    pub(crate) fn c(
        instance_name: &str,
        callback: fmi2CallbackLogger,
        env: fmi2ComponentEnvironment,
        logging_on: bool,
    ) -> Self {
        Self::with_sink(instance_name, Sink::C { callback, env }, logging_on)
    }

    pub fn rust(instance_name: &str, sink: RustSink, logging_on: bool) -> Self {
        Self::with_sink(instance_name, Sink::Rust(sink), logging_on)
    }

    fn with_sink(instance_name: &str, sink: Sink, logging_on: bool) -> Self {
        // Call tracing is opt-in: it is one line per fmi2 call.
        let enabled = Category::ALL.map(|c| c != Category::Calls);
        Logger { sink, instance_name: c_string(instance_name), logging_on, enabled }
    }

    /// fmi2SetDebugLogging: no categories means all of them.
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut chosen = Vec::new();
        for &name in categories {
            if name == "logAll" {
                chosen.extend(Category::ALL);
            } else if let Some(c) = Category::ALL.into_iter().find(|c| c.name() == name) {
                chosen.push(c);
            } else {
                let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                return Err(format!("unknown log category `{name}` (known: {}, logAll)", known.join(", ")));
            }
        }
        if categories.is_empty() {
            self.logging_on = on;
            self.enabled = [on; 5];
        } else {
            for c in chosen {
                self.enabled[c.index()] = on;
            }
            self.logging_on = self.enabled.iter().any(|&e| e);
        }
        Ok(())
    }

    pub(crate) fn enabled(&self, category: Category) -> bool {
        self.logging_on && self.enabled[category.index()]
    }

    /// Errors always reach the master (it needs them to report a failure);
    /// everything else only when its category is on.
    pub(crate) fn log(&mut self, status: Status, category: Category, message: &str) {
        let always = matches!(category, Category::Error | Category::Fatal);
        if !always && !self.enabled(category) {
            return;
        }
        match &mut self.sink {
            Sink::C { callback: Some(cb), env } => {
                let cat = c_string(category.name());
                let msg = c_string(message);
                // SAFETY: the callback was supplied by the master in
                // fmi2Instantiate with the standard's signature; "%s" keeps
                // any '%' in the message from being read as a format.
                unsafe {
                    cb(
                        *env,
                        self.instance_name.as_ptr(),
                        status as crate::abi::fmi2Status,
                        cat.as_ptr(),
                        c"%s".as_ptr(),
                        msg.as_ptr(),
                    );
                }
            }
            Sink::Rust(f) => f(status, category.name(), message),
            Sink::C { callback: None, .. } => {}
        }
    }
}
