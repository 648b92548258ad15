//! The reference network for unit tests, read from the embedded reference
//! system file (the system crate builds on this crate, so it is not used).

use crate::config::Electrical;
use crate::network::Network;

pub(crate) fn reference_electrical() -> (f64, Electrical) {
    let text = include_str!("../../../systems/reference.toml");
    let value: toml::Table = text.parse().expect("the reference system is TOML");
    let omega_star = value["omega_star"].as_float().expect("omega_star");
    let electrical: Electrical = value["electrical"].clone().try_into().expect("the [electrical] section");
    (omega_star, electrical)
}

pub(crate) fn reference_network() -> Network {
    let (omega_star, e) = reference_electrical();
    Network::new(omega_star, &e).expect("the reference network is valid")
}

/// `copies` of the reference network, each copy's bus 1 tied to the
/// next copy's in a ring: a meshed system of 4 * copies DGs.
pub(crate) fn replicated_network(copies: usize) -> Network {
    let base = reference_network();
    let mut net = base.clone();
    let nb = base.n_bus;
    net.dg.clear();
    net.line.clear();
    net.load.clear();
    net.n_bus = nb * copies;
    for c in 0..copies {
        let o = c * nb;
        net.dg.extend(base.dg.iter().map(|d| crate::network::DgSite { bus: d.bus + o, ..d.clone() }));
        net.line.extend(base.line.iter().map(|l| crate::network::LineSite {
            from: l.from + o,
            to: l.to + o,
            ..l.clone()
        }));
        net.load.extend(base.load.iter().map(|l| crate::network::LoadSite { bus: l.bus + o, ..l.clone() }));
        let tie = &base.line[c % base.line.len()];
        net.line.push(crate::network::LineSite { from: o, to: ((c + 1) % copies) * nb, r: tie.r, l: tie.l });
    }
    net
}

/// The reference plant's configuration, as the exporter resolves it.
pub(crate) fn reference_config() -> crate::PlantConfig {
    let (omega_star, electrical) = reference_electrical();
    let steady =
        crate::steady_state(omega_star, &electrical).expect("the reference network has a secondary equilibrium");
    crate::PlantConfig { system: "reference".into(), omega_star, electrical, steady }
}

type Lines = std::sync::Arc<std::sync::Mutex<Vec<String>>>;

/// The plant behind the export layer's instance, as an importer drives it.
pub(crate) struct Rig {
    pub(crate) inst: mgfmu_export::Instance,
    pub(crate) config: crate::PlantConfig,
    pub(crate) t: f64,
    log: Lines,
}

impl Rig {
    pub(crate) fn new(config: crate::PlantConfig, params: &[(&str, f64)]) -> Rig {
        let log: Lines = Default::default();
        let sink = std::sync::Arc::clone(&log);
        let logger = mgfmu_export::Logger::rust(
            "plant",
            Box::new(move |_, _, m| sink.lock().unwrap().push(m.to_string())),
            false,
        );
        let inst =
            mgfmu_export::Instance::in_process::<crate::Plant>("plant", &config, logger).expect("the plant builds");
        let mut rig = Rig { inst, config, t: 0.0, log };
        for &(name, v) in params {
            rig.set(name, v);
        }
        rig
    }

    pub(crate) fn reference(fidelity: f64) -> Rig {
        Rig::new(reference_config(), &[("fidelity", fidelity)])
    }

    fn last_error(&self) -> String {
        self.log.lock().unwrap().last().cloned().unwrap_or_default()
    }

    /// Set a variable of any numeric type, as fmi2Set* does; the FMU's
    /// message when refused.
    pub(crate) fn try_set(&mut self, name: &str, v: f64) -> Result<(), String> {
        use mgfmu_model::fmi2::{BaseType, Status};
        let var = self.inst.table().by_name(name).unwrap_or_else(|| panic!("no variable {name}")).clone();
        let status = match var.ty {
            BaseType::Real => self.inst.set(&[var.vr], &[v]),
            BaseType::Integer | BaseType::Enumeration => self.inst.set(&[var.vr], &[v as i32]),
            BaseType::Boolean => self.inst.set(&[var.vr], &[mgfmu_export::CBool(i32::from(v != 0.0))]),
            BaseType::String => panic!("{name} is a String"),
        };
        if status == Status::Ok {
            Ok(())
        } else {
            Err(self.last_error())
        }
    }

    pub(crate) fn set(&mut self, name: &str, v: f64) {
        if let Err(e) = self.try_set(name, v) {
            panic!("setting {name} = {v}: {e}");
        }
    }

    pub(crate) fn get(&mut self, name: &str) -> f64 {
        let vr = self.inst.table().by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr;
        let mut out = [f64::NAN];
        match self.inst.get(&[vr], &mut out) {
            mgfmu_model::fmi2::Status::Ok => out[0],
            s => panic!("fmi2GetReal of {name}: {s:?}"),
        }
    }

    pub(crate) fn try_init(&mut self) -> Result<(), String> {
        use mgfmu_model::fmi2::Status;
        if self.inst.state == mgfmu_model::fmi2::State::Instantiated {
            assert_eq!(self.inst.enter_initialization_mode(), Status::Ok);
        }
        match self.inst.exit_initialization_mode() {
            Status::Ok => Ok(()),
            _ => Err(self.last_error()),
        }
    }

    pub(crate) fn init(&mut self) {
        if let Err(e) = self.try_init() {
            panic!("initialization: {e}");
        }
    }

    pub(crate) fn step(&mut self, h: f64) {
        let s = self.inst.do_step(self.t, h);
        assert_eq!(s, mgfmu_model::fmi2::Status::Ok, "step at t = {}: {}", self.t, self.last_error());
        self.t += h;
    }

    pub(crate) fn plant(&mut self) -> &mut crate::Plant {
        self.inst.model_mut::<crate::Plant>().expect("the instance holds the plant")
    }

    pub(crate) fn n_dg(&self) -> usize {
        self.config.electrical.dg.len()
    }

    pub(crate) fn powers(&mut self) -> Vec<f64> {
        (1..=self.n_dg()).map(|i| self.get(&format!("dg[{i}].P"))).collect()
    }

    /// Run with a simple centralised secondary loop in the harness:
    /// integral action on omega_n that restores omega* and equalises m_P*P.
    pub(crate) fn run_secondary(&mut self, seconds: f64, h: f64) {
        let n = self.n_dg();
        let (k_w, k_p) = (4.0, 4.0);
        let steps = (seconds / h).round() as usize;
        for _ in 0..steps {
            let w: Vec<f64> = (1..=n).map(|i| self.get(&format!("dg[{i}].omega"))).collect();
            let mp: Vec<f64> = (1..=n).map(|i| self.get(&format!("dg[{i}].mP_P"))).collect();
            let mean = mp.iter().sum::<f64>() / n as f64;
            for i in 0..n {
                let name = format!("dg[{}].omega_n", i + 1);
                let wn = self.get(&name) + h * (k_w * (314.0 - w[i]) - k_p * (mp[i] - mean));
                self.set(&name, wn);
            }
            self.step(h);
        }
    }

    pub(crate) fn power_balance_error(&mut self) -> f64 {
        let gen: f64 = self.powers().iter().sum();
        let nl = self.config.electrical.load.len();
        let load: f64 = (1..=nl).map(|k| self.get(&format!("load[{k}].P"))).sum();
        let loss = self.get("network.P_loss");
        (gen - load - loss).abs() / gen
    }
}
