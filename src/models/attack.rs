//! The attackable communication layer Sigma (placeholder until built).
use crate::fmu::{BuiltModel, ModelError};
use crate::system::System;

pub fn build(_system: &System) -> Result<BuiltModel, ModelError> {
    Err(ModelError::new("the attack model is not built yet"))
}
