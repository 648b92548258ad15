//! Monte Carlo of the attack detector on the reference system: how often
//! an attack is detected, how fast, and how often a clean link alarms, as a
//! function of the attack's size relative to the detection threshold.
//!
//! Each run is an execution of the master over the three models in this
//! process (behind the export layer, so under the FMUs' rules), coupled by
//! the port convention: plant (phasor fidelity) -> sensors -> attack
//! (Sigma) -> controller (Sigma + Pi, detection), stepped Gauss-Seidel
//! with the reference macro step, as `mgfmu run` does; a metrics observer
//! reads the alarms, the attacked link's corruption and the frequencies. Drawn per run: the attacked
//! directed link and signal (omega or m_P P), the attack kind (bias, ramp,
//! sinusoid, noise, the paper's LTI attack, replay, DoS, delay), its
//! magnitude as a multiple r of the threshold (log-uniform), its onset, and
//! 0-3 load steps. A fraction of the runs has no attack.
//!
//! **Noise, and where it enters.**
//! * *Measurement noise* at each DG's sensors: omega_j and m_P,j P_j as
//!   measured carry independent uniform noise (a new draw every step). One
//!   measurement feeds DG j's own loop, what Pi carries and what j transmits
//!   over Sigma, so the same noisy value goes to the controller's `dg[j].*`
//!   and the attack model's `tx[j].*`.
//! * *Channel noise* on Sigma only: the attack model's sender-stage noise on
//!   every DG and signal, below the threshold, so every link carries a small
//!   corruption the detector must tolerate.
//!
//! The detector compares what Sigma delivered with the Pi estimate of one
//! or two steps ago (`lag_steps` = 1); with white measurement noise the
//! older estimate differs by the noise increment, so an attack slightly
//! above the threshold can be masked step by step: the tables show it.
//!
//! **Beyond the paper's assumption** ([`Experiment::Evasion`]): the
//! attacker also corrupts what the auxiliary layer carries. Pi is internal
//! to the controller FMU and carries DG j's own measurement, so the
//! corruption is applied to that measurement (the controller's `dg[j].omega`
//! and `tx[j].omega` alike): upstream of both layers, on every link leaving
//! j and in j's own loop. omega_hat then follows the corruption and the
//! residual is zero. The same corruption on Sigma only is run as the
//! control.

mod sensor;
#[cfg(test)]
mod tests;

use mgfmu_import::ssp::ConnectionDef;
use mgfmu_master::observer::{Observer, ObserverError};
use mgfmu_master::scenario::{Event, EventValue, Scenario};
use mgfmu_master::system::{CheckedSystem, Component, Connection, InProcessFactory, Source};
use mgfmu_master::{NoHooks, RunOptions};
use mgfmu_model::SimModel;
use mgfmu_system::System;
use sensor::{Corruption, Sensor, SensorConfig, Shape};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// The attack kinds drawn, in table order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum AttackKind {
    Bias,
    Ramp,
    Sinusoid,
    Noise,
    Lti,
    Replay,
    Dos,
    Delay,
}

impl AttackKind {
    pub const ALL: [AttackKind; 8] = [
        AttackKind::Bias,
        AttackKind::Ramp,
        AttackKind::Sinusoid,
        AttackKind::Noise,
        AttackKind::Lti,
        AttackKind::Replay,
        AttackKind::Dos,
        AttackKind::Delay,
    ];
    pub fn name(self) -> &'static str {
        match self {
            AttackKind::Bias => "bias",
            AttackKind::Ramp => "ramp",
            AttackKind::Sinusoid => "sinusoid",
            AttackKind::Noise => "noise",
            AttackKind::Lti => "LTI",
            AttackKind::Replay => "replay",
            AttackKind::Dos => "DoS",
            AttackKind::Delay => "delay",
        }
    }
    /// Does the kind have a magnitude of its own (else it is a time shift
    /// of the true signal and its size depends on how the signal moves)?
    pub fn has_magnitude(self) -> bool {
        !matches!(self, AttackKind::Replay | AttackKind::Dos | AttackKind::Delay)
    }
    /// The attack model's `kind` code (docs/attack-ports.md).
    fn code(self) -> i64 {
        match self {
            AttackKind::Bias => 1,
            AttackKind::Ramp => 2,
            AttackKind::Sinusoid => 3,
            AttackKind::Noise => 4,
            AttackKind::Replay => 5,
            AttackKind::Dos => 6,
            AttackKind::Delay => 7,
            AttackKind::Lti => 0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    Omega,
    MpP,
}

impl Signal {
    fn name(self) -> &'static str {
        match self {
            Signal::Omega => "omega",
            Signal::MpP => "mP_P",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Experiment {
    /// The paper's threat model: only Sigma is attacked.
    Sigma,
    /// Beyond it: DG j's omega corrupted upstream of Sigma and Pi alike.
    Evasion,
    /// The control for [`Experiment::Evasion`]: the same corruption of
    /// omega_j on Sigma only (every link leaving j).
    SenderSigmaOnly,
    /// No attack and no load step: the frequency error of noise alone.
    Quiet,
}

#[derive(Debug, Clone)]
pub struct Config {
    pub runs: usize,
    /// Simulated seconds per run.
    pub horizon: f64,
    /// Macro step (s).
    pub step: f64,
    pub threads: usize,
    pub seed: u64,
    /// Fraction of the runs without an attack.
    pub no_attack_fraction: f64,
    /// Bounds of the uniform measurement noise on omega and m_P P (rad/s).
    pub sensor_noise_omega: f64,
    pub sensor_noise_mp_p: f64,
    /// Bound of the Sigma channel noise (sender stage, every DG and signal).
    pub channel_noise: f64,
    /// Runs of the evasion experiment (each also run Sigma-only).
    pub evasion_runs: usize,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            runs: 1000,
            horizon: 20.0,
            step: 1e-3,
            threads: 2,
            seed: 1,
            no_attack_fraction: 0.2,
            sensor_noise_omega: 0.05,
            sensor_noise_mp_p: 0.05,
            channel_noise: 0.02,
            evasion_runs: 60,
        }
    }
}

/// One drawn attack.
#[derive(Debug, Clone)]
pub struct Attack {
    pub kind: AttackKind,
    /// Index into `Communication::directed_links()`.
    pub link: usize,
    /// (receiver, sender), 1-based.
    pub receiver_sender: (usize, usize),
    pub signal: Signal,
    /// Nominal magnitude / threshold (bias value, ramp after 1 s,
    /// sinusoid amplitude, noise bound, LTI d0); NaN for replay, DoS, delay.
    pub ratio: f64,
    pub onset: f64,
    /// Signed magnitude (rad/s; rad/s per s for the ramp).
    pub magnitude: f64,
    pub frequency: f64,
    pub phase: f64,
    pub period: f64,
    pub delay: f64,
    pub t_rec: f64,
    pub window: f64,
    /// For the LTI attack: the component of `attack.links`.
    pub lti_component: usize,
}

#[derive(Debug, Clone)]
pub struct RunSpec {
    pub index: usize,
    /// Every directed Sigma link (receiver, sender), in port order.
    pub links: Vec<(usize, usize)>,
    pub experiment: Experiment,
    pub attack: Option<Attack>,
    /// (time, load index 0-based, scale).
    pub loads: Vec<(f64, usize, f64)>,
    pub seed: u64,
}

#[derive(Debug, Clone)]
pub struct RunResult {
    pub spec: RunSpec,
    /// First alarm rise on the attacked link at or after the onset (s).
    pub t_detect: Option<f64>,
    /// Alarm rises on links that carry no attack, and on the attacked link
    /// before the onset.
    pub false_alarms: usize,
    /// Seconds of link time without attack (summed over links).
    pub clean_link_seconds: f64,
    /// Largest |rx - tx| on the attacked link after the onset (rad/s),
    /// channel noise included.
    pub peak_corruption: f64,
    /// Largest corruption held for the detector's dwell: max over windows
    /// of dwell/h steps of min |rx - tx| (rad/s).
    pub sustained_corruption: f64,
    /// Largest |omega_i - omega*| of the true plant over the last 5 s.
    pub freq_dev_end: f64,
}

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        (splitmix64(&mut self.0) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    fn log_range(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.uniform()).exp()
    }
    fn index(&mut self, n: usize) -> usize {
        ((self.uniform() * n as f64) as usize).min(n - 1)
    }
    fn sign(&mut self) -> f64 {
        if self.uniform() < 0.5 {
            -1.0
        } else {
            1.0
        }
    }
}

pub const THRESHOLD: f64 = mgfmu_controller::detection::DEFAULT.threshold_omega;

/// Draw run `index` (deterministic in (seed, index)).
pub fn draw(system: &System, config: &Config, index: usize, experiment: Experiment) -> RunSpec {
    let mut rng = Rng(config.seed.wrapping_mul(0x2545_F491_4F6C_DD1D)
        ^ (index as u64).wrapping_mul(0x9E37_79B9)
        ^ (experiment as u64) << 60);
    let seed = splitmix64(&mut rng.0);
    let links = system.communication.directed_links();
    let t_end = config.horizon;
    // The evasion pairs have no load steps, so their frequency error is the attack's.
    let n_loads = if experiment == Experiment::Sigma { rng.index(4) } else { 0 };
    let loads = (0..n_loads)
        .map(|_| (rng.range(1.0, t_end - 1.0), rng.index(system.electrical.load.len()), rng.range(0.5, 1.5)))
        .collect();
    let no_attack = experiment == Experiment::Quiet
        || (experiment == Experiment::Sigma && rng.uniform() < config.no_attack_fraction);
    let attack = if no_attack {
        None
    } else {
        let kind = match experiment {
            Experiment::Sigma => AttackKind::ALL[rng.index(8)],
            _ => [AttackKind::Bias, AttackKind::Ramp, AttackKind::Sinusoid][rng.index(3)],
        };
        let mut link = rng.index(links.len());
        let mut lti_component = 0;
        if kind == AttackKind::Lti {
            // The paper's LTI attack corrupts the links of `attack.links` only.
            lti_component = rng.index(system.attack.links.len());
            let [s, r] = system.attack.links[lti_component];
            link = links.iter().position(|&l| l == (r, s)).unwrap_or(0);
        }
        let signal = if experiment != Experiment::Sigma || rng.uniform() < 0.5 { Signal::Omega } else { Signal::MpP };
        // Onset late enough for a replay window, early enough to leave 40 %
        // of the horizon for detection.
        let onset = rng.range(0.2 * t_end, 0.6 * t_end);
        let (ratio, magnitude) = if kind.has_magnitude() {
            let r = if experiment == Experiment::Sigma { rng.log_range(0.25, 20.0) } else { rng.log_range(1.0, 20.0) };
            (r, rng.sign() * r * THRESHOLD)
        } else {
            (f64::NAN, 0.0)
        };
        let window = rng.range(0.2, 0.5 * onset.min(4.0));
        Some(Attack {
            kind,
            link,
            receiver_sender: links[link],
            signal,
            ratio,
            onset,
            magnitude,
            frequency: rng.log_range(0.1, 10.0),
            phase: rng.range(0.0, std::f64::consts::TAU),
            period: rng.log_range(1e-3, 50e-3),
            delay: rng.log_range(2e-3, 0.5),
            t_rec: rng.range(0.5, onset - window),
            window,
            lti_component,
        })
    };
    RunSpec { index, links, experiment, attack, loads, seed }
}

/// The system one run executes: the reference system's three models in
/// process, coupled by the port convention, with the sensor model put
/// between the plant's measurements and their two consumers.
fn run_system(base: &CheckedSystem, system: &System, config: &Config, spec: &RunSpec) -> Result<CheckedSystem, String> {
    let corruption = match (&spec.attack, spec.experiment) {
        (Some(a), Experiment::Evasion | Experiment::SenderSigmaOnly) => harness(a, spec.experiment),
        _ => None,
    };
    let sensor = SensorConfig {
        n_dg: system.n_dg(),
        noise_omega: config.sensor_noise_omega,
        noise_mp_p: config.sensor_noise_mp_p,
        seed: spec.seed,
        corruption,
    };
    let built = <Sensor as SimModel>::build(&sensor).map_err(|e| e.to_string())?;
    let md = Arc::new(mgfmu_model::model_description(&built.info, &built.table));
    let make: InProcessFactory = Arc::new(move |name, logger| {
        mgfmu_export::Instance::in_process::<Sensor>(name, &sensor, logger).map_err(|e| e.0)
    });
    let mut components = base.components.clone();
    components.push(Component::new("sensor", md, Source::InProcess(make)));
    let sensor_at = components.len() - 1;
    let index =
        |name: &str| components.iter().position(|c| c.name == name).ok_or_else(|| format!("no component `{name}`"));
    let (plant, attack, controller) = (index("plant")?, index("attack")?, index("controller")?);
    let var = |c: usize, name: &str| {
        components[c].variable_index(name).ok_or_else(|| format!("`{}` has no variable `{name}`", components[c].name))
    };
    let connect = |from: usize, fv: &str, to: usize, tv: &str| -> Result<Connection, String> {
        Ok(Connection {
            def: ConnectionDef {
                start_element: components[from].name.clone(),
                start_connector: fv.into(),
                end_element: components[to].name.clone(),
                end_connector: tv.into(),
            },
            from_component: from,
            from_variable: var(from, fv)?,
            to_component: to,
            to_variable: var(to, tv)?,
        })
    };
    // The port convention's connections, with every measurement of the
    // plant routed through the sensors; the plant's own first, so the
    // Gauss-Seidel order is plant, sensors, attack, controller.
    let mut measured = Vec::new();
    let mut rest = Vec::new();
    for c in &base.connections {
        let (from, to) = (c.from_component, c.to_component);
        if from == plant && (to == attack || to == controller) {
            let signal = c.def.start_connector.rsplit('.').next().unwrap_or("");
            let k = c.def.start_connector.trim_start_matches("dg[").split(']').next().unwrap_or("");
            let into_sensor = connect(plant, &c.def.start_connector, sensor_at, &c.def.start_connector)?;
            if !measured.iter().any(|m: &Connection| m.def == into_sensor.def) {
                measured.push(into_sensor);
            }
            let out = if to == attack { format!("dg[{k}].tx_{signal}") } else { format!("dg[{k}].pi_{signal}") };
            rest.push(connect(sensor_at, &out, to, &c.def.end_connector)?);
        } else {
            rest.push(c.clone());
        }
    }
    measured.extend(rest);
    Ok(CheckedSystem {
        name: base.name.clone(),
        components,
        connections: measured,
        experiment: base.experiment.clone(),
        package: None,
    })
}

fn event(set: String, value: EventValue) -> Event {
    Event { time: 0.0, set, value, note: String::new() }
}

/// The run's parameters and timed changes, as a scenario.
fn run_scenario(config: &Config, spec: &RunSpec, n: usize) -> Scenario {
    let h = config.step;
    let mut events = vec![
        event("plant.fidelity".into(), EventValue::Int(1)),
        event("controller.aux_layer".into(), EventValue::Bool(true)),
        event("controller.isolate".into(), EventValue::Bool(false)),
    ];
    // Channel noise on Sigma: every sender, both signals.
    if config.channel_noise > 0.0 {
        for j in 1..=n {
            for (s, sig) in ["omega", "mP_P"].iter().enumerate() {
                let slot = format!("attack.sender[{j}].{sig}");
                events.push(event(format!("{slot}.kind"), EventValue::Int(4)));
                events.push(event(format!("{slot}.magnitude"), EventValue::Real(config.channel_noise)));
                events.push(event(format!("{slot}.period"), EventValue::Real(h)));
                let seed = (spec.seed >> 8) % 1_000_000 * 16 + (2 * j + s) as u64;
                events.push(event(format!("{slot}.seed"), EventValue::Int(seed as i64)));
            }
        }
    }
    if let (Some(a), Experiment::Sigma) = (&spec.attack, spec.experiment) {
        let (i, j) = a.receiver_sender;
        if a.kind == AttackKind::Lti {
            let k = a.lti_component + 1;
            let l = format!("attack.lti.{}", a.signal.name());
            events.push(event(format!("{l}.t_start"), EventValue::Real(a.onset)));
            events.push(event(format!("{l}.on[{k}]"), EventValue::Bool(true)));
            events.push(event(format!("{l}.d0[{k}]"), EventValue::Real(a.magnitude)));
        } else {
            let slot = format!("attack.link[{i},{j}].{}", a.signal.name());
            let mut set = |field: &str, value: EventValue| events.push(event(format!("{slot}.{field}"), value));
            set("kind", EventValue::Int(a.kind.code()));
            set("t_start", EventValue::Real(a.onset));
            match a.kind {
                AttackKind::Bias => set("magnitude", EventValue::Real(a.magnitude)),
                AttackKind::Noise => set("magnitude", EventValue::Real(a.magnitude.abs())),
                AttackKind::Ramp => set("rate", EventValue::Real(a.magnitude)),
                AttackKind::Sinusoid => {
                    set("magnitude", EventValue::Real(a.magnitude.abs()));
                    set("frequency", EventValue::Real(a.frequency));
                    set("phase", EventValue::Real(a.phase));
                }
                _ => {}
            }
            if a.kind == AttackKind::Noise {
                set("period", EventValue::Real(a.period));
                set("seed", EventValue::Int((spec.seed % 1_000_000) as i64));
            }
            if a.kind == AttackKind::Delay {
                set("delay", EventValue::Real(a.delay));
            }
            if a.kind == AttackKind::Replay {
                set("t_rec", EventValue::Real(a.t_rec));
                set("window", EventValue::Real(a.window));
            }
        }
    }
    for &(time, load, scale) in &spec.loads {
        events.push(Event {
            time,
            set: format!("plant.load[{}].scale", load + 1),
            value: EventValue::Real(scale),
            note: String::new(),
        });
    }
    Scenario { name: format!("detection-mc-{}", spec.index), events, ..Default::default() }
}

/// What one run measures, row by row: alarm rises (on the attacked link
/// after the onset: detection; elsewhere: false alarms), the corruption the
/// attacked link carries, the frequency error at the end.
struct Metrics<'a> {
    config: &'a Config,
    spec: &'a RunSpec,
    omega_star: f64,
    /// Column indices.
    alarm_cols: Vec<usize>,
    delta_col: Option<usize>,
    omega_cols: Vec<usize>,
    attacked_links: Vec<usize>,
    dwell_steps: usize,
    rows: usize,
    alarm: Vec<bool>,
    t_detect: Option<f64>,
    false_alarms: usize,
    window: std::collections::VecDeque<f64>,
    peak: f64,
    sustained: f64,
    freq_dev_end: f64,
}

impl Observer for Metrics<'_> {
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        let find = |name: &str| names.iter().position(|n| n == name);
        let links = &self.spec.links;
        self.alarm_cols = links.iter().filter_map(|(i, j)| find(&format!("controller.rx[{i},{j}].alarm"))).collect();
        self.omega_cols =
            names.iter().enumerate().filter(|(_, n)| n.starts_with("plant.dg[")).map(|(k, _)| k).collect();
        self.delta_col = match (&self.spec.attack, self.spec.experiment) {
            (Some(a), Experiment::Sigma) => {
                let (i, j) = a.receiver_sender;
                find(&format!("attack.link[{i},{j}].{}.delta", a.signal.name()))
            }
            _ => None,
        };
        self.alarm = vec![false; self.alarm_cols.len()];
        Ok(())
    }

    fn row(&mut self, t1: f64, values: &[f64]) -> Result<(), ObserverError> {
        self.rows += 1;
        // The first row is the start: no step has been taken.
        if self.rows == 1 {
            return Ok(());
        }
        let onset = self.spec.attack.as_ref().map(|a| a.onset);
        for (l, &col) in self.alarm_cols.iter().enumerate() {
            let a = values[col] > 0.5;
            if a && !self.alarm[l] {
                let is_attacked = self.attacked_links.contains(&l) && onset.is_some_and(|o| t1 >= o - 1e-9);
                if is_attacked {
                    if self.t_detect.is_none() {
                        self.t_detect = Some(t1);
                    }
                } else {
                    self.false_alarms += 1;
                }
            }
            self.alarm[l] = a;
        }
        // The corruption the attacked link carries: its peak, and the
        // largest value held for a whole dwell.
        let corruption = match (self.delta_col, onset) {
            (Some(col), Some(o)) if t1 >= o => Some(values[col].abs()),
            _ => match (&self.spec.attack, self.spec.experiment) {
                (Some(a), Experiment::Evasion | Experiment::SenderSigmaOnly) if t1 >= a.onset => {
                    harness_corruption(a, self.spec.experiment, t1).map(f64::abs)
                }
                _ => None,
            },
        };
        if let Some(d) = corruption {
            self.peak = self.peak.max(d);
            self.window.push_back(d);
            if self.window.len() > self.dwell_steps {
                self.window.pop_front();
            }
            if self.window.len() == self.dwell_steps {
                self.sustained = self.sustained.max(self.window.iter().cloned().fold(f64::INFINITY, f64::min));
            }
        }
        if t1 >= self.config.horizon - 5.0 {
            for &col in &self.omega_cols {
                self.freq_dev_end = self.freq_dev_end.max((values[col] - self.omega_star).abs());
            }
        }
        Ok(())
    }
}

/// The corruption of DG j's frequency measurement for the experiments
/// beyond the paper's threat model (the draws use bias, ramp, sinusoid).
fn harness(a: &Attack, experiment: Experiment) -> Option<Corruption> {
    let shape = match a.kind {
        AttackKind::Ramp => Shape::Ramp,
        AttackKind::Sinusoid => Shape::Sinusoid,
        AttackKind::Bias => Shape::Bias,
        _ => return None,
    };
    Some(Corruption {
        sender: a.receiver_sender.1 - 1,
        shape,
        magnitude: a.magnitude,
        frequency: a.frequency,
        phase: a.phase,
        onset: a.onset,
        on_pi: experiment == Experiment::Evasion,
    })
}

/// What the sensor model adds at time t.
fn harness_corruption(a: &Attack, experiment: Experiment, t: f64) -> Option<f64> {
    Some(harness(a, experiment).map_or(0.0, |c| c.at(t)))
}

/// Run one drawn case: an execution of the run's system with the metrics
/// observer.
fn run_one(base: &CheckedSystem, system: &System, config: &Config, spec: &RunSpec) -> Result<RunResult, String> {
    let links = system.communication.directed_links();
    let checked = run_system(base, system, config, spec)?;
    let mut outputs: Vec<String> = vec!["controller.rx[*].alarm".into(), "plant.dg[*].omega".into()];
    if let (Some(a), Experiment::Sigma) = (&spec.attack, spec.experiment) {
        let (i, j) = a.receiver_sender;
        outputs.push(format!("attack.link[{i},{j}].{}.delta", a.signal.name()));
    }
    let opts = RunOptions {
        start: Some(0.0),
        stop: Some(config.horizon),
        step: Some(config.step),
        outputs,
        fmu_logging: false,
        ..Default::default()
    };
    let attacked_links: Vec<usize> = match (&spec.attack, spec.experiment) {
        (None, _) => vec![],
        (Some(a), Experiment::Sigma) => vec![a.link],
        (Some(a), _) => (0..links.len()).filter(|&l| links[l].1 == a.receiver_sender.1).collect(),
    };
    let dwell = mgfmu_controller::detection::DEFAULT.dwell;
    let mut metrics = Metrics {
        config,
        spec,
        omega_star: system.omega_star,
        alarm_cols: Vec::new(),
        delta_col: None,
        omega_cols: Vec::new(),
        attacked_links: attacked_links.clone(),
        dwell_steps: (dwell / config.step).round().max(1.0) as usize,
        rows: 0,
        alarm: Vec::new(),
        t_detect: None,
        false_alarms: 0,
        window: Default::default(),
        peak: 0.0,
        sustained: 0.0,
        freq_dev_end: 0.0,
    };
    let scenario = run_scenario(config, spec, system.n_dg());
    mgfmu_master::run_checked(&checked, &scenario, &opts, &mut metrics, &mut NoHooks, None)
        .map_err(|e| e.to_string())?;
    let onset = spec.attack.as_ref().map(|a| a.onset);
    let clean = links.len() as f64 * config.horizon
        - match (&spec.attack, onset) {
            (Some(_), Some(o)) => attacked_links.len() as f64 * (config.horizon - o),
            _ => 0.0,
        };
    Ok(RunResult {
        spec: spec.clone(),
        t_detect: metrics.t_detect,
        false_alarms: metrics.false_alarms,
        clean_link_seconds: clean,
        peak_corruption: metrics.peak,
        sustained_corruption: metrics.sustained,
        freq_dev_end: metrics.freq_dev_end,
    })
}

/// Run `specs` on `threads` threads; results in spec order.
pub fn run_all(system: &System, config: &Config, specs: &[RunSpec]) -> Result<Vec<RunResult>, String> {
    let base = mgfmu_master::system::in_process(system)?;
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<Result<RunResult, String>>>> = Mutex::new(vec![None; specs.len()]);
    std::thread::scope(|s| {
        for _ in 0..config.threads.max(1) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= specs.len() {
                    break;
                }
                let r = run_one(&base, system, config, &specs[i]);
                out.lock().unwrap_or_else(|p| p.into_inner())[i] = Some(r);
            });
        }
    });
    out.into_inner()
        .unwrap_or_else(|p| p.into_inner())
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.unwrap_or_else(|| Err(format!("run {i} did not finish"))))
        .collect()
}

/// The draws of a whole study: `runs` Sigma runs, then the evasion pairs.
pub fn specs(system: &System, config: &Config) -> Vec<RunSpec> {
    let mut v: Vec<RunSpec> = (0..config.runs).map(|i| draw(system, config, i, Experiment::Sigma)).collect();
    for i in 0..config.evasion_runs {
        let e = draw(system, config, i, Experiment::Evasion);
        let mut c = e.clone();
        c.experiment = Experiment::SenderSigmaOnly;
        v.push(e);
        v.push(c);
    }
    if config.evasion_runs > 0 {
        v.extend((0..5).map(|i| draw(system, config, i, Experiment::Quiet)));
    }
    v
}

// ---------------------------------------------------------------- report

/// Bin edges of r = magnitude / threshold.
pub const BINS: [f64; 11] = [0.25, 0.5, 0.8, 1.0, 1.25, 1.6, 2.0, 3.0, 5.0, 10.0, 20.0];

fn bin_of(r: f64) -> Option<usize> {
    (0..BINS.len() - 1)
        .find(|&b| r >= BINS[b] && (r < BINS[b + 1] || (b == BINS.len() - 2 && r <= BINS[b + 1] * 1.0001)))
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

fn latency_ms(r: &RunResult) -> Option<f64> {
    Some((r.t_detect? - r.spec.attack.as_ref()?.onset) * 1e3)
}

/// Summary figures a test can check.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    pub runs: usize,
    pub no_attack_runs: usize,
    pub no_attack_false_alarms: usize,
    pub no_attack_hours: f64,
    pub clean_link_false_alarms: usize,
    pub clean_link_hours: f64,
    /// Smallest bin edge m such that every Sigma attack with a magnitude of
    /// its own and r >= m was detected (None: even the top bin missed some).
    pub detected_above: Option<f64>,
    /// Same on the sustained corruption / threshold, every kind.
    pub detected_above_sustained: Option<f64>,
    pub evasion_detected: usize,
    pub evasion_runs: usize,
    pub control_detected: usize,
    pub control_runs: usize,
}

pub fn summarize(results: &[RunResult], config: &Config) -> Summary {
    let sigma: Vec<&RunResult> = results.iter().filter(|r| r.spec.experiment == Experiment::Sigma).collect();
    let mut s = Summary { runs: sigma.len(), ..Default::default() };
    for r in &sigma {
        if r.spec.attack.is_none() {
            s.no_attack_runs += 1;
            s.no_attack_false_alarms += r.false_alarms;
            s.no_attack_hours += config.horizon / 3600.0;
        }
        s.clean_link_false_alarms += r.false_alarms;
        s.clean_link_hours += r.clean_link_seconds / 3600.0;
    }
    let above = |metric: &dyn Fn(&RunResult) -> Option<f64>| -> Option<f64> {
        let mut best = None;
        for &edge in BINS.iter().rev() {
            let all = sigma
                .iter()
                .filter_map(|r| metric(r).map(|m| (m, r)))
                .filter(|(m, _)| *m >= edge)
                .all(|(_, r)| r.t_detect.is_some());
            if all {
                best = Some(edge);
            } else {
                break;
            }
        }
        best
    };
    s.detected_above = above(&|r| r.spec.attack.as_ref().filter(|a| a.kind.has_magnitude()).map(|a| a.ratio));
    s.detected_above_sustained = above(&|r| r.spec.attack.as_ref().map(|_| r.sustained_corruption / THRESHOLD));
    for r in results {
        match r.spec.experiment {
            Experiment::Evasion => {
                s.evasion_runs += 1;
                s.evasion_detected += usize::from(r.t_detect.is_some());
            }
            Experiment::SenderSigmaOnly => {
                s.control_runs += 1;
                s.control_detected += usize::from(r.t_detect.is_some());
            }
            Experiment::Sigma | Experiment::Quiet => {}
        }
    }
    s
}

/// (detected, total) over a set of runs.
trait CountDetected {
    fn count_detected(self) -> (usize, usize);
}

impl<'a, I: Iterator<Item = &'a &'a RunResult>> CountDetected for I {
    fn count_detected(self) -> (usize, usize) {
        self.fold((0, 0), |(d, n), r| (d + r.t_detect.is_some() as usize, n + 1))
    }
}

/// The cells of one rate-table row: one per kind, then all kinds together.
fn push_rate_cells(out: &mut String, kinds: &[AttackKind], detected_of: impl Fn(AttackKind) -> (usize, usize)) {
    let (mut da, mut na) = (0, 0);
    for &k in kinds {
        let (d, n) = detected_of(k);
        da += d;
        na += n;
        out.push_str(&format!("{} | ", fmt_rate(d, n)));
    }
    out.push_str(&format!("{} |\n", fmt_rate(da, na)));
}

fn fmt_rate(det: usize, n: usize) -> String {
    if n == 0 {
        "".into()
    } else {
        format!("{:.0} % ({det}/{n})", 100.0 * det as f64 / n as f64)
    }
}

fn bin_label(b: usize) -> String {
    format!("[{}, {})", BINS[b], BINS[b + 1])
}

/// The tables, in markdown.
pub fn report(results: &[RunResult], config: &Config) -> String {
    let s = summarize(results, config);
    let sigma: Vec<&RunResult> = results.iter().filter(|r| r.spec.experiment == Experiment::Sigma).collect();
    let mut out = String::new();
    push_setup(&mut out, &s, config);
    push_false_alarms(&mut out, &s);
    push_rate_by_magnitude(&mut out, &sigma);
    push_rate_by_sustained_corruption(&mut out, &sigma);
    push_latency(&mut out, &sigma);
    push_conclusion(&mut out, &s);
    if s.evasion_runs > 0 {
        push_evasion(&mut out, results);
    }
    out
}

/// What was run: the runs, the detector, the noise.
fn push_setup(out: &mut String, s: &Summary, config: &Config) {
    let th = THRESHOLD;
    out.push_str(&format!(
        "{} runs of {} s (h = {} s, phasor plant), threshold {th} rad/s on both signals, dwell {} s, lag_steps {}; \
         measurement noise +-{} rad/s (omega) and +-{} rad/s (m_P P) per step at every DG's sensors; Sigma channel noise \
         +-{} rad/s on every sender; {} runs without attack; 0-3 load steps (scale 0.5-1.5) per run.\n\n",
        s.runs,
        config.horizon,
        config.step,
        mgfmu_controller::detection::DEFAULT.dwell,
        mgfmu_controller::detection::DEFAULT.lag_steps,
        config.sensor_noise_omega,
        config.sensor_noise_mp_p,
        config.channel_noise,
        s.no_attack_runs
    ));
}

fn push_false_alarms(out: &mut String, s: &Summary) {
    out.push_str("### False alarms\n\n| where | alarms | simulated hours | per hour |\n|---|---|---|---|\n");
    out.push_str(&format!(
        "| runs without attack (all 8 links) | {} | {:.3} | {:.2} |\n",
        s.no_attack_false_alarms,
        s.no_attack_hours,
        s.no_attack_false_alarms as f64 / s.no_attack_hours.max(1e-12)
    ));
    out.push_str(&format!(
        "| every link while it carries no attack (all runs; link-hours) | {} | {:.3} | {:.2} |\n\n",
        s.clean_link_false_alarms,
        s.clean_link_hours,
        s.clean_link_false_alarms as f64 / s.clean_link_hours.max(1e-12)
    ));
}

/// The head of a rate table: the first column, one per kind, then all.
fn push_rate_header(out: &mut String, first: &str, kinds: &[AttackKind]) {
    out.push_str(&format!("| {first} | "));
    for k in kinds {
        out.push_str(&format!("{} | ", k.name()));
    }
    out.push_str("all |\n|---|");
    out.push_str(&"---|".repeat(kinds.len() + 1));
    out.push('\n');
}

/// Detection rate per kind with a magnitude of its own, by bin of r.
fn push_rate_by_magnitude(out: &mut String, sigma: &[&RunResult]) {
    out.push_str("### Detection rate by nominal magnitude r = |magnitude| / threshold\n\n");
    out.push_str(
        "Nominal magnitude: bias value, ramp corruption after 1 s, sinusoid amplitude, noise bound, LTI d0.\n\n",
    );
    let mk: Vec<AttackKind> = AttackKind::ALL.iter().copied().filter(|k| k.has_magnitude()).collect();
    push_rate_header(out, "r", &mk);
    for b in 0..BINS.len() - 1 {
        out.push_str(&format!("| {} | ", bin_label(b)));
        push_rate_cells(out, &mk, |k| {
            sigma
                .iter()
                .filter(|r| r.spec.attack.as_ref().is_some_and(|a| a.kind == k && bin_of(a.ratio) == Some(b)))
                .count_detected()
        });
    }
    out.push('\n');
}

/// Detection rate per kind, by bin of the measured sustained corruption c
/// (a row below the first bin; the top bin takes everything above it).
fn push_rate_by_sustained_corruption(out: &mut String, sigma: &[&RunResult]) {
    let th = THRESHOLD;
    out.push_str(
        "### Detection rate by sustained corruption c = max over dwell windows of min |rx - tx|, / threshold\n\n",
    );
    out.push_str(
        "Measured on the attacked link from the attack model's `link[i,j].*.delta` (channel noise included), every \
         kind.\n\n",
    );
    push_rate_header(out, "c", &AttackKind::ALL);
    let below: Vec<&&RunResult> =
        sigma.iter().filter(|r| r.spec.attack.is_some() && r.sustained_corruption / th < BINS[0]).collect();
    for b in std::iter::once(None).chain((0..BINS.len() - 1).map(Some)) {
        let label = match b {
            None => format!("< {}", BINS[0]),
            Some(b) => bin_label(b),
        };
        out.push_str(&format!("| {label} | "));
        push_rate_cells(out, &AttackKind::ALL, |k| {
            sigma
                .iter()
                .filter(|r| {
                    r.spec.attack.as_ref().is_some_and(|a| a.kind == k)
                        && match b {
                            None => below.iter().any(|x| x.spec.index == r.spec.index),
                            Some(b) => {
                                bin_of(r.sustained_corruption / th) == Some(b)
                                    || (b == BINS.len() - 2 && r.sustained_corruption / th > BINS[b + 1])
                            }
                        }
                })
                .count_detected()
        });
    }
    out.push('\n');
}

/// Latency percentiles by kind, then by bin of r for the kinds whose
/// latency the magnitude sets.
fn push_latency(out: &mut String, sigma: &[&RunResult]) {
    const HEADER: &str = "| kind | detected | median | p90 | p99 | max |\n|---|---|---|---|---|---|\n";
    out.push_str("### Latency (onset to alarm, ms) of the detected attacks\n\n");
    out.push_str(HEADER);
    for k in AttackKind::ALL {
        let rs: Vec<&&RunResult> =
            sigma.iter().filter(|r| r.spec.attack.as_ref().is_some_and(|a| a.kind == k)).collect();
        out.push_str(&latency_row(k.name().into(), &rs));
    }
    out.push_str(
        "\nBy nominal magnitude, bias, sinusoid and noise (the ramp's latency is set by its rate, and the LTI attack \
         settles at -F^-1 G x whatever its d0):\n\n",
    );
    out.push_str(&HEADER.replacen("kind", "r", 1));
    for b in 0..BINS.len() - 1 {
        let rs: Vec<&&RunResult> = sigma
            .iter()
            .filter(|r| {
                r.spec.attack.as_ref().is_some_and(|a| {
                    matches!(a.kind, AttackKind::Bias | AttackKind::Sinusoid | AttackKind::Noise)
                        && bin_of(a.ratio) == Some(b)
                })
            })
            .collect();
        out.push_str(&latency_row(bin_label(b), &rs));
    }
    out.push('\n');
}

/// One latency row: the detection rate and the latency percentiles of `rs`.
fn latency_row(name: String, rs: &[&&RunResult]) -> String {
    let mut l: Vec<f64> = rs.iter().filter_map(|r| latency_ms(r)).collect();
    l.sort_by(f64::total_cmp);
    format!(
        "| {name} | {} | {:.0} | {:.0} | {:.0} | {:.0} |\n",
        fmt_rate(l.len(), rs.len()),
        percentile(&l, 50.0),
        percentile(&l, 90.0),
        percentile(&l, 99.0),
        l.last().copied().unwrap_or(f64::NAN)
    )
}

/// The sentence the study's claims rest on.
fn push_conclusion(out: &mut String, s: &Summary) {
    let fmt_opt = |x: Option<f64>| x.map(|m| format!("{m}")).unwrap_or_else(|| "none (the top bin missed some)".into());
    out.push_str(&format!(
        "**Every attack with r >= {} was detected** (kinds with a magnitude of their own); on the measured sustained \
         corruption, every attack of any kind with c >= {} x threshold was detected. False alarms in the runs without \
         attack: {}.\n\n",
        fmt_opt(s.detected_above),
        fmt_opt(s.detected_above_sustained),
        s.no_attack_false_alarms
    ));
}

/// The evasion experiment: detection and frequency deviation with the
/// corruption on Sigma only against on Sigma and Pi consistently.
fn push_evasion(out: &mut String, results: &[RunResult]) {
    out.push_str("### Beyond the assumption: the attacker also corrupts what Pi carries\n\n");
    out.push_str(
        "omega_j of one DG corrupted (bias, ramp or sinusoid, r in [1, 20]; no load steps) upstream of both layers, \
         so Sigma and Pi agree, against the same corruption on Sigma only (every link leaving j). Detected = an alarm \
         on a link leaving j.\n\n",
    );
    out.push_str(
        "| experiment | detected | median max |omega_i - omega*| over the last 5 s (rad/s) | max |\n\
         |---|---|---|---|\n",
    );
    let mut base: Vec<f64> =
        results.iter().filter(|r| r.spec.experiment == Experiment::Quiet).map(|r| r.freq_dev_end).collect();
    base.sort_by(f64::total_cmp);
    out.push_str(&format!(
        "| no attack ({} runs) | | {:.3} | {:.3} |\n",
        base.len(),
        percentile(&base, 50.0),
        base.last().copied().unwrap_or(f64::NAN)
    ));
    for (e, name) in [
        (Experiment::SenderSigmaOnly, "Sigma only (the paper's model)"),
        (Experiment::Evasion, "Sigma and Pi consistently"),
    ] {
        for kind in [None, Some(AttackKind::Bias), Some(AttackKind::Ramp), Some(AttackKind::Sinusoid)] {
            let rs: Vec<&RunResult> = results
                .iter()
                .filter(|r| {
                    r.spec.experiment == e && (kind.is_none() || r.spec.attack.as_ref().map(|a| a.kind) == kind)
                })
                .collect();
            let name = match kind {
                None => format!("{name}, all"),
                Some(k) => format!("{name}, {}", k.name()),
            };
            out.push_str(&evasion_row(&name, &rs));
        }
    }
    out.push('\n');
}

/// One evasion row: detected, and the median and max frequency deviation.
fn evasion_row(name: &str, rs: &[&RunResult]) -> String {
    let d = rs.iter().filter(|r| r.t_detect.is_some()).count();
    let mut dev: Vec<f64> = rs.iter().map(|r| r.freq_dev_end).collect();
    dev.sort_by(f64::total_cmp);
    format!(
        "| {name} | {} | {:.3} | {:.3} |\n",
        fmt_rate(d, rs.len()),
        percentile(&dev, 50.0),
        dev.last().copied().unwrap_or(f64::NAN)
    )
}

/// `mgfmu detection-mc`: the study's tables, the throughput, and a CSV of
/// every run if asked.
pub fn cli(config: &Config, csv: Option<&std::path::Path>) -> anyhow::Result<String> {
    let system = System::reference();
    let specs = specs(&system, config);
    let start = std::time::Instant::now();
    let results = run_all(&system, config, &specs).map_err(|e| anyhow::anyhow!(e))?;
    let wall = start.elapsed().as_secs_f64();
    let mut out = report(&results, config);
    let sim: f64 = specs.len() as f64 * config.horizon;
    out.push_str(&format!(
        "{} runs ({} s simulated) in {wall:.1} s wall on {} threads ({:.0} simulated s per wall s)\n",
        specs.len(),
        sim,
        config.threads,
        sim / wall
    ));
    if let Some(path) = csv {
        let mut text = String::from("index,experiment,kind,signal,receiver,sender,ratio,onset,t_detect,latency_ms,false_alarms,peak_corruption,sustained_corruption,freq_dev_end,loads\n");
        for r in &results {
            let a = r.spec.attack.as_ref();
            text.push_str(&format!(
                "{},{:?},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                r.spec.index,
                r.spec.experiment,
                a.map(|a| a.kind.name()).unwrap_or("none"),
                a.map(|a| format!("{:?}", a.signal)).unwrap_or_default(),
                a.map(|a| a.receiver_sender.0.to_string()).unwrap_or_default(),
                a.map(|a| a.receiver_sender.1.to_string()).unwrap_or_default(),
                a.map(|a| a.ratio.to_string()).unwrap_or_default(),
                a.map(|a| a.onset.to_string()).unwrap_or_default(),
                r.t_detect.map(|t| t.to_string()).unwrap_or_default(),
                r.t_detect.zip(a).map(|(t, a)| ((t - a.onset) * 1e3).to_string()).unwrap_or_default(),
                r.false_alarms,
                r.peak_corruption,
                r.sustained_corruption,
                r.freq_dev_end,
                r.spec.loads.len()
            ));
        }
        std::fs::write(path, text).map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        out.push_str(&format!("wrote {}\n", path.display()));
    }
    Ok(out)
}
