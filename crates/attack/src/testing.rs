//! The reference attack model for unit tests, from the embedded reference
//! system file (the system crate builds on this crate, so it is not used),
//! and a harness that drives it through the export layer's instance.

use crate::{AttackConfig, AttackModel, AttackSpec};
use mgfmu_export::{CBool, Instance, Logger};
use mgfmu_model::fmi2::{BaseType, State, Status};
use std::sync::{Arc, Mutex};

/// The directed links of an undirected edge list, receivers ascending
/// then senders ascending (the order the port convention fixes).
pub(crate) fn directed(edges: &[[usize; 2]]) -> Vec<(usize, usize)> {
    let mut links: Vec<(usize, usize)> = edges.iter().flat_map(|&[a, b]| [(a, b), (b, a)]).collect();
    links.sort_unstable();
    links.dedup();
    links
}

pub(crate) fn reference_config() -> AttackConfig {
    let text = include_str!("../../../systems/reference.toml");
    let value: toml::Table = text.parse().expect("the reference system is TOML");
    let attack: AttackSpec = value["attack"].clone().try_into().expect("the [attack] section");
    let edges: Vec<[usize; 2]> = value["communication"]["edges"].clone().try_into().expect("communication.edges");
    let n_dg = value["electrical"]["dg"].as_array().map_or(0, |a| a.len());
    AttackConfig {
        system: "reference".into(),
        omega_star: value["omega_star"].as_float().expect("omega_star"),
        n_dg,
        links: directed(&edges),
        attack,
    }
}

type Lines = Arc<Mutex<Vec<String>>>;

/// An attack model instance, stepped like a master would: inputs set at
/// the communication point, then fmi2DoStep.
pub(crate) struct Run {
    pub(crate) inst: Instance,
    pub(crate) config: AttackConfig,
    pub(crate) t: f64,
    log: Lines,
}

impl Run {
    pub(crate) fn new() -> Run {
        Self::with(reference_config())
    }

    pub(crate) fn with(config: AttackConfig) -> Run {
        let log: Lines = Default::default();
        let sink = Arc::clone(&log);
        let logger = Logger::rust("attack", Box::new(move |_, _, m| sink.lock().unwrap().push(m.to_string())), false);
        let inst = Instance::in_process::<AttackModel>("attack", &config, logger).expect("attack model builds");
        Run { inst, config, t: 0.0, log }
    }

    fn last_error(&self) -> String {
        self.log.lock().unwrap().last().cloned().unwrap_or_default()
    }

    /// Set a variable of any type from an f64, as fmi2Set* does; the FMU's
    /// message when refused.
    pub(crate) fn try_set(&mut self, name: &str, v: f64) -> Result<(), String> {
        let var = self.inst.table().by_name(name).unwrap_or_else(|| panic!("no variable `{name}`")).clone();
        let status = match var.ty {
            BaseType::Real => self.inst.set(&[var.vr], &[v]),
            BaseType::Integer | BaseType::Enumeration => self.inst.set(&[var.vr], &[v as i32]),
            BaseType::Boolean => self.inst.set(&[var.vr], &[CBool(i32::from(v != 0.0))]),
            BaseType::String => panic!("{name} is a String"),
        };
        if status == Status::Ok {
            Ok(())
        } else {
            Err(self.last_error())
        }
    }

    pub(crate) fn set(&mut self, name: &str, v: f64) -> &mut Self {
        if let Err(e) = self.try_set(name, v) {
            panic!("setting {name} = {v}: {e}");
        }
        self
    }

    pub(crate) fn get(&self, name: &str) -> f64 {
        let vr = self.inst.table().by_name(name).unwrap_or_else(|| panic!("no variable `{name}`")).vr;
        self.inst.value(vr).unwrap_or(f64::NAN)
    }

    pub(crate) fn init(&mut self, t0: f64) -> Result<(), String> {
        self.t = t0;
        assert_eq!(self.inst.state, State::Instantiated, "init once");
        assert_eq!(self.inst.setup_experiment(None, t0, None), Status::Ok);
        assert_eq!(self.inst.enter_initialization_mode(), Status::Ok);
        match self.inst.exit_initialization_mode() {
            Status::Ok => Ok(()),
            _ => Err(self.last_error()),
        }
    }

    pub(crate) fn step(&mut self, h: f64) -> Result<(), String> {
        match self.inst.do_step(self.t, h) {
            Status::Ok => {
                self.t += h;
                Ok(())
            }
            _ => Err(self.last_error()),
        }
    }

    pub(crate) fn set_inputs(&mut self, k: usize) {
        for j in 1..=4 {
            self.set(&format!("tx[{j}].omega"), omega_in(j, k));
            self.set(&format!("tx[{j}].mP_P"), mpp_in(j, k));
        }
    }

    /// Initialize at 0 with the inputs of index 0, then take `steps` steps of
    /// `h` with the inputs of index k at communication point k*h. Returns the
    /// value of `name` after each step (index q-1 holds the value at q*h).
    pub(crate) fn trace(&mut self, h: f64, steps: usize, name: &str) -> Vec<f64> {
        self.set_inputs(0);
        self.init(0.0).unwrap();
        (0..steps)
            .map(|k| {
                self.set_inputs(k);
                self.step(h).unwrap();
                self.get(name)
            })
            .collect()
    }

    /// Another instance in this one's state, through the FMU-state path
    /// (fmi2GetFMUstate, fmi2SerializeFMUstate, fmi2DeSerializeFMUstate,
    /// fmi2SetFMUstate).
    pub(crate) fn fork(&mut self) -> Run {
        let id = self.inst.new_state_handle().expect("fmi2GetFMUstate");
        let bytes = self.inst.serialize_state(id).expect("fmi2SerializeFMUstate");
        assert_eq!(self.inst.free_state(id), Status::Ok);
        let mut other = Run::with(self.config.clone());
        let restored = other.inst.deserialize_state(&bytes).expect("fmi2DeSerializeFMUstate");
        assert_eq!(other.inst.set_state(restored), Status::Ok);
        other.t = self.t;
        other
    }

    pub(crate) fn model(&mut self) -> &mut AttackModel {
        self.inst.model_mut::<AttackModel>().expect("the instance holds the attack model")
    }
}

/// Test inputs: distinct per DG and per communication point.
pub(crate) fn omega_in(j: usize, k: usize) -> f64 {
    314.0 + 0.1 * j as f64 + 0.3 * (0.7 * k as f64 + j as f64).sin()
}

pub(crate) fn mpp_in(j: usize, k: usize) -> f64 {
    13.4 + 0.05 * j as f64 + 0.5 * (0.3 * k as f64 - j as f64).cos()
}
