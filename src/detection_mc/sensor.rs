//! The measurement layer of the Monte Carlo, as a model of its own between
//! the plant and the two consumers of what each DG measures: the attack
//! model's `tx[j].*` (what DG j transmits over Sigma) and the controller's
//! `dg[j].*` (DG j's own loop, and what Pi carries). It adds each DG's
//! sensor noise (uniform, a new draw every step; one measurement feeds
//! both) and, for the experiments beyond the paper's threat model, an
//! attacker's corruption of DG j's frequency upstream of Sigma only, or of
//! Sigma and Pi alike.

use mgfmu_model::{
    group, Built, Declare, DefaultExperiment, Log, ModelError, ModelInfo, SimModel, Values, VariableTable,
};
use serde::{Deserialize, Serialize};

/// The shape of an attacker's corruption of one DG's frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    Bias,
    Ramp,
    Sinusoid,
}

/// A corruption of what DG `sender` (0-based) measures of its frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Corruption {
    pub sender: usize,
    pub shape: Shape,
    pub magnitude: f64,
    pub frequency: f64,
    pub phase: f64,
    pub onset: f64,
    /// Corrupt what Pi carries too (an attacker beyond the paper's model).
    pub on_pi: bool,
}

impl Corruption {
    /// The value added at time `t` (0 before the onset).
    pub fn at(&self, t: f64) -> f64 {
        if t < self.onset {
            return 0.0;
        }
        let s = t - self.onset;
        match self.shape {
            Shape::Bias => self.magnitude,
            Shape::Ramp => self.magnitude * s,
            Shape::Sinusoid => self.magnitude * (std::f64::consts::TAU * self.frequency * s + self.phase).sin(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorConfig {
    pub n_dg: usize,
    /// Bounds of the uniform noise on omega and m_P P (rad/s).
    pub noise_omega: f64,
    pub noise_mp_p: f64,
    pub seed: u64,
    pub corruption: Option<Corruption>,
}

group! {
    /// One DG's measurement: the true values in, what Sigma and Pi get out.
    pub struct Measurement(k: usize) {
        omega: f64 = real("omega", format!("true frequency of DG{k} (rad/s)")).unit("rad/s").input(0.0);
        mP_P: f64 = real("mP_P", format!("true m_P*P of DG{k} (rad/s)")).unit("rad/s").input(0.0);
        tx_omega: f64 = real("tx_omega", format!("measured frequency of DG{k} as it transmits it over Sigma (rad/s)")).unit("rad/s").output();
        tx_mP_P: f64 = real("tx_mP_P", format!("measured m_P*P of DG{k} as it transmits it over Sigma (rad/s)")).unit("rad/s").output();
        pi_omega: f64 = real("pi_omega", format!("measured frequency of DG{k} in its own loop and on Pi (rad/s)")).unit("rad/s").output();
        pi_mP_P: f64 = real("pi_mP_P", format!("measured m_P*P of DG{k} in its own loop and on Pi (rad/s)")).unit("rad/s").output();
    }
}

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sensor {
    config: SensorConfig,
    dg: Vec<Measurement>,
    rng: u64,
}

impl Sensor {
    fn uniform(&mut self) -> f64 {
        (splitmix64(&mut self.rng) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Measure every DG at time `t`: one draw for omega, one for m_P P, per
    /// DG in turn.
    fn measure(&mut self, values: &mut Values, t: f64) {
        let c = self.config.clone();
        for j in 0..self.dg.len() {
            let m = self.dg[j];
            let w = values[m.omega] + c.noise_omega * (2.0 * self.uniform() - 1.0);
            let x = values[m.mP_P] + c.noise_mp_p * (2.0 * self.uniform() - 1.0);
            let (mut w_tx, mut w_pi) = (w, w);
            if let Some(a) = c.corruption.filter(|a| a.sender == j) {
                let d = a.at(t);
                w_tx += d;
                if a.on_pi {
                    w_pi += d;
                }
            }
            values[m.tx_omega] = w_tx;
            values[m.tx_mP_P] = x;
            values[m.pi_omega] = w_pi;
            values[m.pi_mP_P] = x;
        }
    }
}

const RNG_SALT: u64 = 0xA5A5_5A5A_1234_5678;

impl SimModel for Sensor {
    type Config = SensorConfig;
    const KIND: &'static str = "sensor";

    fn build(config: &SensorConfig) -> Result<Built<Sensor>, ModelError> {
        let mut table = VariableTable::new();
        let mut d = Declare::new(&mut table);
        let mut dg = Vec::with_capacity(config.n_dg);
        for k in 1..=config.n_dg {
            dg.push(d.within(format!("dg[{k}]"), |d| Measurement::declare(d, k))?);
        }
        let info = ModelInfo {
            kind: Self::KIND,
            model_name: "mgfmu sensors".into(),
            model_identifier: "mgfmu_sensor".into(),
            description: "sensor noise and an attacker's corruption at the DGs' measurements".into(),
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 10.0,
                step_size: 1e-3,
                tolerance: None,
            },
            model_exchange: None,
        };
        let model = Sensor { config: config.clone(), dg, rng: config.seed ^ RNG_SALT };
        Ok(Built { model, table, info })
    }

    /// The draws start again from the seed, so initialization may run more
    /// than once and always measures the same.
    fn initialize(&mut self, values: &mut Values, t_start: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.rng = self.config.seed ^ RNG_SALT;
        self.measure(values, t_start);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        self.measure(values, t + h);
        Ok(())
    }
}
