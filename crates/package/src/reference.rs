//! The reference system as an SSP: the three FMUs of `mgfmu export`
//! connected plant -> attack -> controller -> plant by the port convention
//! ([`mgfmu_system::ports`], docs/attack-ports.md).
//!
//! Each component declares its connected inputs and all its outputs as
//! connectors: FMPy's `simulate_ssp` sets every declared input each step
//! (an unconnected one to 0.0), and reports every declared connector.

use crate::PackageError;
use mgfmu_fmi2::Causality;
use mgfmu_import::ssp::{ComponentDef, ConnectionDef, Connector, Experiment, Ssd, SSD_FILE};
use mgfmu_model::{ModelInfo, VariableTable};
use mgfmu_system::{Kind, ModelConfig, System};
use std::path::{Path, PathBuf};

type Described = (ModelInfo, VariableTable);

/// Component names in the SSP (and so the CSV column prefixes).
fn instance_name(kind: Kind) -> &'static str {
    kind.name()
}

/// The FMU file of a kind, as `package::export` names it.
pub fn fmu_file(kind: Kind) -> String {
    format!("{}.fmu", kind.model_identifier())
}

/// The connections of the reference system as SSP connections.
fn connections(
    system: &System,
    plant: &Described,
    attack: &Described,
    controller: &Described,
) -> Result<Vec<ConnectionDef>, String> {
    let links = mgfmu_system::ports::connections(system, &plant.1, &attack.1, &controller.1)?;
    Ok(links
        .into_iter()
        .map(|l| ConnectionDef {
            start_element: instance_name(l.from).into(),
            start_connector: l.from_var,
            end_element: instance_name(l.to).into(),
            end_connector: l.to_var,
        })
        .collect())
}

/// The reference system's SSD, with FMU sources `resources/<file>`, its
/// DefaultExperiment stopping at `stop`.
pub fn reference_ssd(system: &System, stop: f64) -> Result<Ssd, PackageError> {
    let configs = crate::configs(system, &[Kind::Plant, Kind::Attack, Kind::Controller])?;
    reference_ssd_of(system, &configs, Some(stop))
}

/// [`reference_ssd`] from configurations already resolved (the plant's
/// operating point is a Newton solve; an export solves it once); without
/// `stop`, the DefaultExperiment is the models' (the latest stop time of
/// the three, and the largest step).
pub(crate) fn reference_ssd_of(
    system: &System,
    configs: &[ModelConfig],
    stop: Option<f64>,
) -> Result<Ssd, PackageError> {
    let describe = |kind: Kind| -> Result<Described, PackageError> {
        let model_error =
            |message: String| PackageError::Model { kind: kind.name(), system: system.name.clone(), message };
        let config = configs.iter().find(|c| c.kind() == kind).ok_or_else(|| model_error("not resolved".into()))?;
        config.describe().map_err(|e| model_error(e.0))
    };
    let (plant, attack, controller) = (describe(Kind::Plant)?, describe(Kind::Attack)?, describe(Kind::Controller)?);
    let conns = connections(system, &plant, &attack, &controller).map_err(|message| PackageError::Model {
        kind: "reference SSP",
        system: system.name.clone(),
        message,
    })?;
    let models = [&plant, &attack, &controller];
    let step = models.iter().map(|m| m.0.default_experiment.step_size).fold(0.0_f64, f64::max);
    let stop = stop.unwrap_or_else(|| models.iter().map(|m| m.0.default_experiment.stop_time).fold(0.0_f64, f64::max));
    // (element, connector) of every connected input: a set, because a large
    // system has tens of thousands of inputs and of connections.
    let fed: std::collections::HashSet<(&str, &str)> =
        conns.iter().map(|c| (c.end_element.as_str(), c.end_connector.as_str())).collect();
    let mut components = Vec::new();
    // Element order = Gauss-Seidel order = the paper's signal path.
    for (kind, model) in [(Kind::Plant, &plant), (Kind::Attack, &attack), (Kind::Controller, &controller)] {
        let name = instance_name(kind);
        let mut connectors = Vec::new();
        for v in model.1.iter() {
            let connected_input = v.causality == Causality::Input && fed.contains(&(name, v.name.as_str()));
            if connected_input || v.causality == Causality::Output {
                connectors.push(Connector {
                    name: v.name.clone(),
                    kind: if v.causality == Causality::Input { "input" } else { "output" }.into(),
                    var_type: Some(v.ty),
                });
            }
        }
        components.push(ComponentDef {
            name: name.into(),
            source: format!("resources/{}", fmu_file(kind)),
            connectors,
            parameters: Vec::new(),
        });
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
    write_ssp_of(system, &crate::configs(system, &[Kind::Plant, Kind::Attack, Kind::Controller])?, dir)
}

pub(crate) fn write_ssp_of(system: &System, configs: &[ModelConfig], dir: &Path) -> Result<PathBuf, PackageError> {
    let ssd = reference_ssd_of(system, configs, None)?;
    let mut entries = vec![(SSD_FILE.to_string(), mgfmu_import::ssp::write_ssd(&ssd).into_bytes())];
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
    crate::write_zip(&out, &entries)?;
    Ok(out)
}
