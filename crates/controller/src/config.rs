//! What the controller is built from: the `[communication]` and
//! `[controller]` sections of a system file (the same types, so the file
//! format is defined here once), and what the exporter computed for it.

use serde::{Deserialize, Serialize};

/// The controller's resolved configuration, written to the FMU's resources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// The system's name, for the model name.
    pub system: String,
    /// Frequency reference omega* (rad/s).
    pub omega_star: f64,
    pub n_dg: usize,
    pub communication: Communication,
    pub controller: ControllerSpec,
    /// Start values of `dg[i].omega_n0`: the set-points that hold the
    /// plant's secondary-controlled equilibrium (computed by the exporter
    /// from the plant's power flow, so the reference co-simulation starts
    /// at rest), or omega* where the system has no such point.
    pub omega_n0: Vec<f64>,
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
        let mut links: Vec<(usize, usize)> = self.edges.iter().flat_map(|&[a, b]| [(a, b), (b, a)]).collect();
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
pub struct ControllerSpec {
    pub beta: f64,
    pub c_omega: f64,
    pub c_p: f64,
    pub aux_layer: bool,
    pub seed: u64,
}
