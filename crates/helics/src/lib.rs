//! HELICS (GMLC's co-simulation framework) for mgfmu: a value federate over
//! the C API of a libhelics opened at run time.
//!
//! * `api`: the functions of `helics.h` that are used, resolved from the
//!   library after checking it is HELICS 3 ([`Helics::open`]).
//! * `find`: where the library is: `--helics-lib`, `$MGFMU_HELICS_LIB`, or
//!   the `helics` Python package (the PyPI wheel) ([`locate`]).
//! * `federate`: [`Federate`], a value federate whose every wait has a
//!   deadline.
//!
//! Nothing here links against HELICS: a build without it works, and only
//! the code that joins a federation needs the library.

mod api;
mod federate;
mod find;

pub use api::{Helics, SUPPORTED_MAJOR};
pub use federate::{Config, CoreType, Federate, ValueType};
pub use find::{broker_beside, locate, LIB_ENV, PYTHON_ENV};

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum HelicsError {
    #[error("cannot load libhelics {}: {message}", path.display())]
    Load { path: PathBuf, message: String },
    #[error(
        "{} is HELICS {found}; mgfmu needs HELICS {SUPPORTED_MAJOR}.x (tested with 3.6.1, `pip install helics==3.6.1`)",
        path.display()
    )]
    Version { path: PathBuf, found: String },
    #[error("no libhelics found: {0}")]
    NotFound(String),
    #[error("{0}")]
    Argument(String),
    /// A HELICS call that reported an error; `when` is empty or ends in a space.
    #[error("HELICS federate `{federate}`: {call} {when}failed: {message} (HELICS error code {code})")]
    Call { federate: String, call: &'static str, when: String, code: i32, message: String },
    #[error("HELICS federate `{federate}`: {call} {when}got no answer within {seconds} s: {hint}")]
    Timeout { federate: String, call: &'static str, when: String, seconds: f64, hint: String },
}

/// End the process now, without running the exit handlers. After a HELICS
/// call timed out, libhelics' static destructors wait for that call (for
/// ever, if the peer is dead): a federate that gives up must leave this
/// way, once its results and messages are written.
pub fn exit_immediately(code: i32) -> ! {
    use std::io::Write;
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    extern "C" {
        // C's `_exit` (POSIX, and the Windows CRT): no atexit handlers.
        fn _exit(code: std::ffi::c_int) -> !;
    }
    // SAFETY: `_exit` takes any status and does not return.
    unsafe { _exit(code) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn a_missing_or_foreign_library_is_an_error_that_says_which() {
        let missing = Path::new("/nonexistent/libhelics.so");
        let e = locate(Some(missing)).unwrap_err().to_string();
        assert!(e.contains("/nonexistent/libhelics.so (from --helics-lib) is not a file"), "{e}");
        // A file that is not a shared library at all.
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
        match Helics::open(&manifest) {
            Err(HelicsError::Load { path, .. }) => assert_eq!(path, manifest),
            Err(e) => panic!("{e}"),
            Ok(_) => panic!("Cargo.toml opened as libhelics"),
        }
    }

    #[test]
    fn core_types_by_name() {
        assert_eq!(CoreType::from_name("zmq"), Some(CoreType::Zmq));
        assert_eq!(CoreType::from_name("tcp").map(CoreType::name), Some("tcp"));
        assert_eq!(CoreType::from_name("mpi"), None);
    }
}
