//! The system file: the microgrid, its communication graph, the attack
//! model and the controller defaults, in one TOML document. The paper's
//! reference system (`systems/reference.toml`) is embedded and is the default
//! everywhere. Every FMU carries the system it was exported from in its
//! `resources/`, and builds its model from it at `fmi2Instantiate`.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// The embedded reference system (shared/REFERENCE-SYSTEM.md).
pub const REFERENCE_TOML: &str = include_str!("../systems/reference.toml");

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

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Electrical {
    /// Voltage reference, peak phase (V).
    pub v_ref: f64,
    /// Line-to-line RMS voltage at which the loads are rated (V).
    pub v_rated_ll: f64,
    pub power_convention: PowerConvention,
    pub lf: f64,
    pub cf: f64,
    pub lc: f64,
    pub rlf: f64,
    pub rlc: f64,
    pub omega_c: f64,
    pub kpv: f64,
    pub kiv: f64,
    pub kpc: f64,
    pub kic: f64,
    pub f_ff: f64,
    /// Number of buses, numbered 1..=buses.
    pub buses: usize,
    pub dg: Vec<Dg>,
    pub line: Vec<Line>,
    pub load: Vec<Load>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PowerConvention {
    /// P = v_od*i_od + v_oq*i_oq with amplitude-invariant (peak) dq values:
    /// 2/3 of the three-phase power. The paper's figures use it.
    PeakDq,
    /// The true three-phase power, 3/2 (v_od*i_od + v_oq*i_oq).
    ThreePhase,
}

impl PowerConvention {
    /// Factor from v_od*i_od + v_oq*i_oq (peak dq) to the reported power.
    pub fn factor(self) -> f64 {
        match self {
            PowerConvention::PeakDq => 1.0,
            PowerConvention::ThreePhase => 1.5,
        }
    }
    pub fn describe(self) -> &'static str {
        match self {
            PowerConvention::PeakDq => "peak-dq convention v_od*i_od+v_oq*i_oq (2/3 of three-phase power)",
            PowerConvention::ThreePhase => "true three-phase power 3/2*(v_od*i_od+v_oq*i_oq)",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dg {
    pub name: String,
    /// 1-based bus the DG's feeder ends at.
    pub bus: usize,
    /// P-f droop coefficient (rad/s/W).
    pub m_p: f64,
    /// Q-V droop coefficient (V/var, peak volts).
    pub n_q: f64,
    pub feeder: Impedance,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Impedance {
    #[serde(default)]
    pub name: String,
    /// Series resistance (ohm).
    pub r: f64,
    /// Series inductance (H).
    pub l: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Line {
    pub name: String,
    pub from: usize,
    pub to: usize,
    pub r: f64,
    pub l: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    pub name: String,
    pub bus: usize,
    /// Rated active power at `v_rated_ll` (W, true three-phase).
    pub p: f64,
    /// Rated reactive power at `v_rated_ll` (var, true three-phase).
    pub q: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Communication {
    /// Undirected edges [i, j] of Sigma (and Pi), 1-based DG numbers.
    pub edges: Vec<[usize; 2]>,
    /// Edge weights a_ij (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
    /// Pinning gains g_i, one per DG; g_i > 0 makes DG i a leader.
    pub pinning: Vec<f64>,
}

impl Communication {
    /// Every directed Sigma link (receiver i, sender j) in a fixed order:
    /// receivers ascending, then senders ascending. 1-based.
    pub fn directed_links(&self) -> Vec<(usize, usize)> {
        let mut links: Vec<(usize, usize)> =
            self.edges.iter().flat_map(|&[a, b]| [(a, b), (b, a)]).collect();
        links.sort_unstable();
        links.dedup();
        links
    }

    pub fn weight(&self, edge_index: usize) -> f64 {
        self.weights.as_ref().and_then(|w| w.get(edge_index).copied()).unwrap_or(1.0)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttackSpec {
    /// The directed links [sender, receiver] the LTI attack vector's
    /// components corrupt, in component order.
    pub links: Vec<[usize; 2]>,
    pub f_omega: Vec<Vec<f64>>,
    pub g_omega: Vec<Vec<f64>>,
    pub f_p: Vec<Vec<f64>>,
    pub g_p: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    pub beta: f64,
    pub c_omega: f64,
    pub c_p: f64,
    pub aux_layer: bool,
    pub seed: u64,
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

    pub fn from_toml(text: &str, origin: &str) -> Result<System, SystemError> {
        let system: System = toml::from_str(text)
            .map_err(|e| SystemError::Parse { path: origin.to_string(), message: crate::toml_error::describe(text, &e) })?;
        // A failed check names a field; say where it is in the file.
        system.validate().map_err(|e| match e {
            SystemError::Invalid { system, message } => match crate::toml_error::locate_message(text, &message) {
                Some((field, line)) => {
                    SystemError::Parse { path: origin.to_string(), message: format!("line {line}, field `{field}`: {message}") }
                }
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
    pub fn validate(&self) -> Result<(), SystemError> {
        let n = self.n_dg();
        if n == 0 {
            return Err(self.invalid("the system has no DG".into()));
        }
        if !(self.omega_star.is_finite() && self.omega_star > 0.0) {
            return Err(self.invalid(format!("omega_star = {} must be positive", self.omega_star)));
        }
        let c = &self.communication;
        if c.pinning.len() != n {
            return Err(self.invalid(format!(
                "communication.pinning has {} entries for {n} DGs",
                c.pinning.len()
            )));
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
                return Err(self.invalid(format!(
                    "attack.links[{k}] = [{s}, {r}] is not a link of the communication graph"
                )));
            }
        }
        for (name, mat, cols) in [
            ("f_omega", &a.f_omega, m),
            ("g_omega", &a.g_omega, n),
            ("f_p", &a.f_p, m),
            ("g_p", &a.g_p, n),
        ] {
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
    fn errors_name_the_field_and_line() {
        let bad = REFERENCE_TOML.replace("beta = 2.0", "beta = \"two\"");
        let e = System::from_toml(&bad, "bad.toml").unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("beta") && e.contains("line"), "{e}");
        let bad = REFERENCE_TOML.replace("pinning = [1.0, 0.0, 0.0, 0.0]", "pinning = [1.0]");
        let e = System::from_toml(&bad, "x").unwrap_err().to_string();
        assert!(e.contains("pinning has 1 entries for 4 DGs"), "{e}");
    }
}
