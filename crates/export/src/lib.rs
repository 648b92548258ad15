//! The FMI 2.0 Co-Simulation export layer: the one place with `extern "C"`.
//!
//! * [`ffi`]: every function of `fmi2Functions.h`, signatures checked at
//!   compile time against `fmi-sys`' typedefs.
//! * [`instance`]: the state machine, value access rules, stepping and FMU
//!   states, in safe Rust.
//! * [`logger`]: categories and the master's logger callback.
//! * [`resources`]: `fmuResourceLocation` and the model configuration in
//!   the FMU's `resources/`.

pub mod ffi;
pub mod instance;
pub mod logger;
pub mod resources;

pub use instance::{Instance, State, Status};
pub use logger::{Category, Logger};

use crate::fmu::xml;

/// Build an instance as `fmi2Instantiate` does: read the model from the
/// resources at `resource_location` (a `file:` URI or an absolute path) and
/// check `guid` against it. Errors are logged to `logger` and returned.
pub fn instantiate(name: &str, guid: &str, resource_location: &str, mut logger: Logger) -> Result<Instance, String> {
    let result = resources::resource_dir(resource_location).and_then(|dir| resources::load_model(&dir));
    let built = match result {
        Ok(b) => b,
        Err(msg) => {
            logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
            return Err(msg);
        }
    };
    let expected = xml::guid(&built.info, &built.table);
    if guid != expected {
        let msg = format!(
            "fmuGUID {guid} does not match the model built from the FMU's resources ({expected}): \
             modelDescription.xml and resources/ come from different exports"
        );
        logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
        return Err(msg);
    }
    Ok(Instance::new(name.to_string(), expected, built.model, built.table, logger))
}
