//! The port convention that couples the three models (docs/attack-ports.md),
//! written once for the reference SSP and for in-process executions:
//!
//! * plant `dg[j].omega`, `dg[j].mP_P` -> attack `tx[j].*` and controller `dg[j].*`;
//! * attack `rx[i,j].*` -> controller `rx[i,j].*`, for every directed link;
//! * controller `dg[i].omega_n` -> plant `dg[i].omega_n`.

use crate::{Kind, System};
use mgfmu_model::VariableTable;

/// One connection: output `from` of one model feeds input `to` of another.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Link {
    pub from: Kind,
    pub from_var: String,
    pub to: Kind,
    pub to_var: String,
}

/// The connections of the reference wiring, checked against the models'
/// variable tables.
pub fn connections(
    system: &System,
    plant: &VariableTable,
    attack: &VariableTable,
    controller: &VariableTable,
) -> Result<Vec<Link>, String> {
    let n = system.n_dg();
    let table = |k: Kind| match k {
        Kind::Plant => plant,
        Kind::Attack => attack,
        Kind::Controller => controller,
    };
    let mut out = Vec::new();
    let mut link = |from: Kind, from_var: String, to: Kind, to_var: String| -> Result<(), String> {
        for (kind, name) in [(from, &from_var), (to, &to_var)] {
            if table(kind).by_name(name).is_none() {
                return Err(format!(
                    "the {} model has no variable `{name}` that the port convention needs",
                    kind.name()
                ));
            }
        }
        out.push(Link { from, from_var, to, to_var });
        Ok(())
    };
    for j in 1..=n {
        for sig in ["omega", "mP_P"] {
            link(Kind::Plant, format!("dg[{j}].{sig}"), Kind::Attack, format!("tx[{j}].{sig}"))?;
        }
    }
    for j in 1..=n {
        for sig in ["omega", "mP_P"] {
            link(Kind::Plant, format!("dg[{j}].{sig}"), Kind::Controller, format!("dg[{j}].{sig}"))?;
        }
    }
    for (i, j) in system.communication.directed_links() {
        for sig in ["omega", "mP_P"] {
            link(Kind::Attack, format!("rx[{i},{j}].{sig}"), Kind::Controller, format!("rx[{i},{j}].{sig}"))?;
        }
    }
    for i in 1..=n {
        link(Kind::Controller, format!("dg[{i}].omega_n"), Kind::Plant, format!("dg[{i}].omega_n"))?;
    }
    Ok(out)
}
