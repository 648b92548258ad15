//! A system resolved into each model's configuration: every start value the
//! models need is computed here, once per export, so that an FMU builds its
//! model from its own configuration with no other model's code (the
//! controller's `dg[i].omega_n0` come from the plant's power flow).

use crate::System;
use mgfmu_attack::{AttackConfig, AttackModel};
use mgfmu_controller::{Controller, ControllerConfig};
use mgfmu_model::{Built, ModelError, ModelInfo, SimModel, VariableTable};
use mgfmu_plant::{Plant, PlantConfig};
use serde::{Deserialize, Serialize};

/// Which model an FMU holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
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
            Kind::Attack => AttackModel::KIND,
            Kind::Controller => Controller::KIND,
            Kind::Plant => Plant::KIND,
        }
    }

    /// The FMI modelIdentifier (and binary name) of this kind.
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

/// One model's resolved configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[allow(clippy::large_enum_variant, reason = "a few per export; the plant's network is the point of the value")]
pub enum ModelConfig {
    Attack(AttackConfig),
    Controller(ControllerConfig),
    Plant(PlantConfig),
}

/// A resolution failed: which model of which system, and why.
#[derive(Debug, thiserror::Error)]
#[error("{kind} model of system `{system}`: {message}")]
pub struct ResolveError {
    pub kind: &'static str,
    pub system: String,
    pub message: String,
}

fn describe<M: SimModel>(config: &M::Config) -> Result<(ModelInfo, VariableTable), ModelError> {
    let Built { info, table, .. } = M::build(config)?;
    Ok((info, table))
}

impl ModelConfig {
    pub fn kind(&self) -> Kind {
        match self {
            ModelConfig::Attack(_) => Kind::Attack,
            ModelConfig::Controller(_) => Kind::Controller,
            ModelConfig::Plant(_) => Kind::Plant,
        }
    }

    /// The model's metadata and variable table (its modelDescription and GUID).
    pub fn describe(&self) -> Result<(ModelInfo, VariableTable), ModelError> {
        match self {
            ModelConfig::Attack(c) => describe::<AttackModel>(c),
            ModelConfig::Controller(c) => describe::<Controller>(c),
            ModelConfig::Plant(c) => describe::<Plant>(c),
        }
    }
}

/// The configurations of `kinds` for `system`, in that order. The plant's
/// secondary-controlled operating point is solved at most once.
pub fn resolve(system: &System, kinds: &[Kind]) -> Result<Vec<ModelConfig>, ResolveError> {
    let err = |kind: Kind, message: String| ResolveError { kind: kind.name(), system: system.name.clone(), message };
    let needs_steady = kinds.iter().any(|k| matches!(k, Kind::Plant | Kind::Controller));
    let steady = needs_steady.then(|| mgfmu_plant::steady_state(system.omega_star, &system.electrical));
    kinds
        .iter()
        .map(|&kind| {
            Ok(match kind {
                Kind::Attack => ModelConfig::Attack(attack(system)),
                Kind::Controller => {
                    // A system whose network has no secondary-controlled point
                    // starts its set-points at omega*: the controller may drive
                    // another tool's plant.
                    let omega_n0 = match &steady {
                        Some(Ok(op)) => op.omega_n.clone(),
                        _ => vec![system.omega_star; system.n_dg()],
                    };
                    ModelConfig::Controller(controller(system, omega_n0))
                }
                Kind::Plant => match &steady {
                    Some(Ok(op)) => ModelConfig::Plant(PlantConfig {
                        system: system.name.clone(),
                        omega_star: system.omega_star,
                        electrical: system.electrical.clone(),
                        steady: op.clone(),
                    }),
                    Some(Err(e)) => return Err(err(kind, e.to_string())),
                    None => return Err(err(kind, "no operating point".into())),
                },
            })
        })
        .collect()
}

/// The configuration of one kind.
pub fn resolve_one(system: &System, kind: Kind) -> Result<ModelConfig, ResolveError> {
    let mut v = resolve(system, &[kind])?;
    Ok(v.remove(0))
}

fn attack(system: &System) -> AttackConfig {
    AttackConfig {
        system: system.name.clone(),
        omega_star: system.omega_star,
        n_dg: system.n_dg(),
        links: system.communication.directed_links(),
        attack: system.attack.clone(),
    }
}

fn controller(system: &System, omega_n0: Vec<f64>) -> ControllerConfig {
    ControllerConfig {
        system: system.name.clone(),
        omega_star: system.omega_star,
        n_dg: system.n_dg(),
        communication: system.communication.clone(),
        controller: system.controller.clone(),
        omega_n0,
    }
}
