//! The system file: the microgrid, its communication graph, the attack
//! model and the controller defaults, in one TOML document. The paper's
//! reference system (`systems/reference.toml`) is embedded and is the default
//! everywhere.
//!
//! Each section's type belongs to the model that reads it (`[electrical]` to
//! the plant, `[communication]` and `[controller]` to the controller,
//! `[attack]` to the attack model); this crate checks what ties them
//! together and [`resolve`]s a system into each model's configuration,
//! with every start value computed, which is what an FMU carries.
//!
//! * `generate`: synthetic systems of any size for tests and benchmarks.
//! * [`toml_error`]: TOML errors with file, line and field.

mod generate;
pub mod ports;
pub mod resolve;
pub mod toml_error;

pub use generate::generated_system;
pub use mgfmu_attack::AttackSpec;
pub use mgfmu_controller::{Communication, ControllerSpec};
pub use mgfmu_plant::{Dg, Electrical, Impedance, Line, Load, PowerConvention};
pub use resolve::{Kind, ModelConfig};

use serde::{Deserialize, Serialize};
use std::path::Path;

/// The embedded reference system (shared/REFERENCE-SYSTEM.md).
pub const REFERENCE_TOML: &str = include_str!("../../../systems/reference.toml");

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct System {
    pub name: String,
    /// Frequency reference omega* (rad/s).
    pub omega_star: f64,
    pub electrical: Electrical,
    pub communication: Communication,
    pub attack: AttackSpec,
    pub controller: ControllerSpec,
}

#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    #[error("cannot read system file {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("system file {path}: {message}")]
    Parse { path: String, message: String },
    #[error("system `{system}`: {message}")]
    Invalid { system: String, message: String },
}

impl System {
    /// The embedded reference system.
    pub fn reference() -> System {
        // The embedded file is checked by a unit test, so this cannot fail
        // for a built binary.
        Self::from_toml(REFERENCE_TOML, "<embedded reference system>").expect("embedded reference system parses")
    }

    fn from_toml(text: &str, origin: &str) -> Result<System, SystemError> {
        let system: System = toml::from_str(text)
            .map_err(|e| SystemError::Parse { path: origin.to_string(), message: toml_error::describe(text, &e) })?;
        // A failed check names a field; say where it is in the file.
        system.validate().map_err(|e| match e {
            SystemError::Invalid { system, message } => match toml_error::locate_message(text, &message) {
                Some((field, line)) => SystemError::Parse {
                    path: origin.to_string(),
                    message: format!("line {line}, field `{field}`: {message}"),
                },
                None => SystemError::Invalid { system, message },
            },
            other => other,
        })?;
        Ok(system)
    }

    pub fn from_file(path: &Path) -> Result<System, SystemError> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| SystemError::Read { path: path.display().to_string(), source })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    pub fn n_dg(&self) -> usize {
        self.electrical.dg.len()
    }

    fn invalid(&self, message: String) -> SystemError {
        SystemError::Invalid { system: self.name.clone(), message }
    }

    /// Checks that every model needs: sizes agree and DG numbers are in
    /// range. Each model validates its own section further (the network's
    /// connectivity, the graph's leaders) when it is built.
    fn validate(&self) -> Result<(), SystemError> {
        let n = self.n_dg();
        if n == 0 {
            return Err(self.invalid("the system has no DG".into()));
        }
        if !(self.omega_star.is_finite() && self.omega_star > 0.0) {
            return Err(self.invalid(format!("omega_star = {} must be positive", self.omega_star)));
        }
        let c = &self.communication;
        if c.pinning.len() != n {
            return Err(self.invalid(format!("communication.pinning has {} entries for {n} DGs", c.pinning.len())));
        }
        if let Some(w) = &c.weights {
            if w.len() != c.edges.len() {
                return Err(self.invalid(format!(
                    "communication.weights has {} entries for {} edges",
                    w.len(),
                    c.edges.len()
                )));
            }
        }
        for (k, &[a, b]) in c.edges.iter().enumerate() {
            if a == 0 || b == 0 || a > n || b > n {
                return Err(self.invalid(format!("communication.edges[{k}] = [{a}, {b}] names a DG outside 1..={n}")));
            }
        }
        let a = &self.attack;
        let m = a.links.len();
        let links = c.directed_links();
        for (k, &[s, r]) in a.links.iter().enumerate() {
            if !links.contains(&(r, s)) {
                return Err(
                    self.invalid(format!("attack.links[{k}] = [{s}, {r}] is not a link of the communication graph"))
                );
            }
        }
        for (name, mat, cols) in
            [("f_omega", &a.f_omega, m), ("g_omega", &a.g_omega, n), ("f_p", &a.f_p, m), ("g_p", &a.g_p, n)]
        {
            if mat.len() != m || mat.iter().any(|row| row.len() != cols) {
                return Err(self.invalid(format!("attack.{name} must be {m} x {cols}")));
            }
            if mat.iter().flatten().any(|v| !v.is_finite()) {
                return Err(self.invalid(format!("attack.{name} has a non-finite entry")));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_system_parses_and_round_trips() {
        let s = System::reference();
        assert_eq!(s.n_dg(), 4);
        assert_eq!(s.communication.directed_links().len(), 8);
        let again = System::from_toml(&s.to_toml(), "round trip").unwrap();
        assert_eq!(s, again);
    }

    #[test]
    fn an_attack_cut_to_fewer_components_is_still_a_valid_system() {
        let mut s = generated_system(64, 7);
        assert!(s.attack.links.len() > 3);
        let first = s.attack.links[..3].to_vec();
        s.attack.keep_components(3);
        assert_eq!(s.attack.links, first);
        assert!(s.attack.f_omega.iter().chain(&s.attack.f_p).all(|row| row.len() == 3));
        assert_eq!((s.attack.f_omega.len(), s.attack.g_omega.len(), s.attack.g_p.len()), (3, 3, 3));
        s.validate().unwrap();
        // Through the file format too: what the bench writes, a user can run.
        System::from_toml(&s.to_toml(), "cut.toml").unwrap();
    }

    #[test]
    fn errors_name_the_field_and_line() {
        let bad = REFERENCE_TOML.replace("beta = 2.0", "beta = \"two\"");
        let e = System::from_toml(&bad, "bad.toml").unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("beta") && e.contains("line"), "{e}");
        let bad = REFERENCE_TOML.replace("pinning = [1.0, 0.0, 0.0, 0.0]", "pinning = [1.0]");
        let e = System::from_toml(&bad, "x").unwrap_err().to_string();
        assert!(e.contains("pinning has 1 entries for 4 DGs"), "{e}");
    }
}
