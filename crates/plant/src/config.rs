//! What the plant is built from: the `[electrical]` section of a system file
//! (the same types, so the file format is defined here once), and what the
//! exporter computed for it: the secondary-controlled operating point the
//! start values hold, from which every initialization's power flow starts.

use crate::powerflow::OperatingPoint;
use serde::{Deserialize, Serialize};

/// The plant's resolved configuration, written to the FMU's resources.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantConfig {
    /// The system's name, for the model name.
    pub system: String,
    /// Frequency reference omega* (rad/s).
    pub omega_star: f64,
    pub electrical: Electrical,
    /// The secondary-controlled equilibrium at rated loads and v_n = v_ref
    /// (all omega_i = omega*, m_P P equal): the start values of `dg[i].omega_n`
    /// hold it, and it is the power flow's starting point.
    pub steady: OperatingPoint,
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
    pub(crate) fn factor(self) -> f64 {
        match self {
            PowerConvention::PeakDq => 1.0,
            PowerConvention::ThreePhase => 1.5,
        }
    }
    pub(crate) fn describe(self) -> &'static str {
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
