//! The reference system as an SSP: the three FMUs of `mgfmu export`
//! connected plant -> attack -> controller -> plant by the port convention
//! (docs/attack-ports.md):
//!
//! * plant `dg[j].omega`, `dg[j].mP_P` -> attack `tx[j].*` and controller `dg[j].*`;
//! * attack `rx[i,j].*` -> controller `rx[i,j].*`, for every directed link;
//! * controller `dg[i].omega_n` -> plant `dg[i].omega_n`.
//!
//! Each component declares its connected inputs and all its outputs as
//! connectors: FMPy's `simulate_ssp` sets every declared input each step
//! (an unconnected one to 0.0), and reports every declared connector.

use super::loader::VarType;
use super::ssp::{ComponentDef, ConnectionDef, Connector, Experiment, Ssd, SSD_FILE};
use crate::fmu::{self, BuiltModel, Causality};
use crate::models::Kind;
use crate::package::{self, PackageError};
use crate::system::System;
use std::path::{Path, PathBuf};

/// Component names in the SSP (and so the CSV column prefixes).
pub fn instance_name(kind: Kind) -> &'static str {
    kind.name()
}

/// The FMU file of a kind, as `package::export` names it.
pub fn fmu_file(kind: Kind) -> String {
    format!("{}.fmu", kind.model_identifier())
}

fn var_type(t: fmu::VarType) -> VarType {
    match t {
        fmu::VarType::Real => VarType::Real,
        fmu::VarType::Integer => VarType::Integer,
        fmu::VarType::Boolean => VarType::Boolean,
    }
}

/// The connections of the reference system, checked against the models.
pub fn connections(system: &System, plant: &BuiltModel, attack: &BuiltModel, controller: &BuiltModel) -> Result<Vec<ConnectionDef>, String> {
    let n = system.n_dg();
    let mut out = Vec::new();
    let mut link = |from: Kind, from_model: &BuiltModel, fv: String, to: Kind, to_model: &BuiltModel, tv: String| -> Result<(), String> {
        for (kind, model, name) in [(from, from_model, &fv), (to, to_model, &tv)] {
            if model.table.by_name(name).is_none() {
                return Err(format!("the {} model has no variable `{name}` that the port convention needs", kind.name()));
            }
        }
        out.push(ConnectionDef {
            start_element: instance_name(from).into(),
            start_connector: fv,
            end_element: instance_name(to).into(),
            end_connector: tv,
        });
        Ok(())
    };
    for j in 1..=n {
        for sig in ["omega", "mP_P"] {
            link(Kind::Plant, plant, format!("dg[{j}].{sig}"), Kind::Attack, attack, format!("tx[{j}].{sig}"))?;
        }
    }
    for j in 1..=n {
        for sig in ["omega", "mP_P"] {
            link(Kind::Plant, plant, format!("dg[{j}].{sig}"), Kind::Controller, controller, format!("dg[{j}].{sig}"))?;
        }
    }
    for (i, j) in system.communication.directed_links() {
        for sig in ["omega", "mP_P"] {
            link(Kind::Attack, attack, format!("rx[{i},{j}].{sig}"), Kind::Controller, controller, format!("rx[{i},{j}].{sig}"))?;
        }
    }
    for i in 1..=n {
        link(Kind::Controller, controller, format!("dg[{i}].omega_n"), Kind::Plant, plant, format!("dg[{i}].omega_n"))?;
    }
    Ok(out)
}

/// The reference system's SSD, with FMU sources `resources/<file>`.
pub fn reference_ssd(system: &System, stop: f64) -> Result<Ssd, PackageError> {
    let plant = package::build_model(Kind::Plant, system)?;
    let attack = package::build_model(Kind::Attack, system)?;
    let controller = package::build_model(Kind::Controller, system)?;
    let conns = connections(system, &plant, &attack, &controller)
        .map_err(|message| PackageError::Model { kind: "reference SSP", system: system.name.clone(), message })?;
    let step = [&plant, &attack, &controller]
        .iter()
        .map(|m| m.info.default_experiment.step_size)
        .fold(0.0_f64, f64::max);
    let mut components = Vec::new();
    // Element order = Gauss-Seidel order = the paper's signal path.
    for (kind, model) in [(Kind::Plant, &plant), (Kind::Attack, &attack), (Kind::Controller, &controller)] {
        let name = instance_name(kind);
        let mut connectors = Vec::new();
        for v in model.table.iter() {
            let connected_input = v.causality == Causality::Input
                && conns.iter().any(|c| c.end_element == name && c.end_connector == v.name);
            if connected_input || v.causality == Causality::Output {
                connectors.push(Connector {
                    name: v.name.clone(),
                    kind: if v.causality == Causality::Input { "input" } else { "output" }.into(),
                    var_type: Some(var_type(v.ty)),
                });
            }
        }
        components.push(ComponentDef { name: name.into(), source: format!("resources/{}", fmu_file(kind)), connectors, parameters: Vec::new() });
    }
    Ok(Ssd {
        name: system.name.clone(),
        system_name: system.name.clone(),
        components,
        connections: conns,
        experiment: Experiment { start: Some(0.0), stop: Some(stop), step: Some(step) },
    })
}

/// Write `<dir>/<system>.ssp` holding the SSD and the three FMUs already
/// exported into `dir`. Returns the path written.
pub fn write_ssp(system: &System, dir: &Path) -> Result<PathBuf, PackageError> {
    let ssd = reference_ssd(system, 10.0)?;
    let mut entries = vec![(SSD_FILE.to_string(), super::ssp::write_ssd(&ssd).into_bytes())];
    for kind in [Kind::Plant, Kind::Attack, Kind::Controller] {
        let path = dir.join(fmu_file(kind));
        let bytes = std::fs::read(&path).map_err(|e| PackageError::Model {
            kind: "reference SSP",
            system: system.name.clone(),
            message: format!("cannot read the exported FMU {}: {e}", path.display()),
        })?;
        entries.push((format!("resources/{}", fmu_file(kind)), bytes));
    }
    let out = dir.join(format!("{}.ssp", system.name));
    package::write_zip(&out, &entries)?;
    Ok(out)
}
