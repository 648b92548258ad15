//! The three mgfmu models and the registry that builds one from a system.
//!
//! Each model is plain Rust: a builder that declares its variables from the
//! system file, and a state struct implementing [`SimModel`](crate::fmu::SimModel).

pub mod attack;
pub mod controller;
pub mod plant;

use crate::fmu::{BuiltModel, ModelError};
use crate::system::System;
use serde::{Deserialize, Serialize};

/// Which model an FMU holds. One shared library serves all of them; the
/// FMU's `resources/mgfmu.toml` names the kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Attack,
    Controller,
    Plant,
}

impl Kind {
    pub const ALL: [Kind; 3] = [Kind::Attack, Kind::Controller, Kind::Plant];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Attack => "attack",
            Kind::Controller => "controller",
            Kind::Plant => "plant",
        }
    }

    /// The FMI modelIdentifier (and shared-library name) of this kind.
    pub fn model_identifier(self) -> &'static str {
        match self {
            Kind::Attack => "mgfmu_attack",
            Kind::Controller => "mgfmu_controller",
            Kind::Plant => "mgfmu_plant",
        }
    }

    pub fn from_name(s: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// Build the model of this kind for a system.
pub fn build(kind: Kind, system: &System) -> Result<BuiltModel, ModelError> {
    match kind {
        Kind::Attack => attack::build(system),
        Kind::Controller => controller::build(system),
        Kind::Plant => plant::build(system),
    }
}
