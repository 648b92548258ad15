//! What the attack model is built from: the `[attack]` section of a system
//! file (the same type, so the file format is defined here once), and the
//! Sigma links the exporter read off the communication graph.

use serde::{Deserialize, Serialize};

/// The attack model's resolved configuration, written to the FMU's resources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttackConfig {
    /// The system's name, for the model name.
    pub system: String,
    /// Frequency reference omega* (rad/s): the start of `tx[j].omega`.
    pub omega_star: f64,
    pub n_dg: usize,
    /// Every directed Sigma link (receiver i, sender j), 1-based, in port
    /// order: receivers ascending, then senders ascending.
    pub links: Vec<(usize, usize)>,
    pub attack: AttackSpec,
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

impl AttackSpec {
    /// Keep the first `m` components of the LTI attack vector (their links
    /// and the matching rows and columns of F and G): the benches and the
    /// scale tests cut a generated system's attack to a few components, so
    /// that its m^2 + m n parameters do not dominate the model description.
    pub fn keep_components(&mut self, m: usize) {
        let m = m.min(self.links.len());
        self.links.truncate(m);
        for f in [&mut self.f_omega, &mut self.f_p] {
            f.truncate(m);
            f.iter_mut().for_each(|row| row.truncate(m));
        }
        for g in [&mut self.g_omega, &mut self.g_p] {
            g.truncate(m);
        }
    }
}
