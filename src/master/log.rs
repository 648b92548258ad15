//! FMU log messages as the master shows them. Each
//! [`Slave`](super::loader::Slave) receives its FMU's messages through its
//! own componentEnvironment (`crate::import_log`) and hands them on with
//! the instance name, so parallel runs never see each other's messages.

/// One message an FMU sent to its logger.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuMessage {
    pub instance: String,
    /// Info for fmi2OK, Warn for fmi2Warning and fmi2Discard, Error for
    /// fmi2Error and fmi2Fatal.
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

