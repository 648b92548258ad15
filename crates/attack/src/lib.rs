//! The attackable communication layer Sigma as an FMU: what each DG
//! transmits goes in, what each receiver gets over each directed link comes
//! out, corrupted by the attacks configured through parameters. With no
//! attack in force every output is its input, bit for bit.
//!
//! # Port convention
//!
//! Another tool's FMU replaces this one when it has these ports (FMI 2.0
//! structured names, 1-based DG numbers, all Real, unit rad/s, continuous):
//!
//! | name | causality | meaning |
//! |---|---|---|
//! | `tx[j].omega` | input | frequency omega_j that DG j transmits |
//! | `tx[j].mP_P` | input | droop-scaled power m_P,j*P_j that DG j transmits (P in the plant's power convention) |
//! | `rx[i,j].omega` | output | what DG i receives from DG j over the link j->i |
//! | `rx[i,j].mP_P` | output | the same for m_P*P |
//!
//! One `tx` pair per DG j = 1..n. One `rx` pair per directed link, that is
//! per ordered pair (receiver i, sender j) of neighbours in the undirected
//! Sigma graph (`communication.edges`); `Communication::directed_links()`
//! lists them receivers ascending, then senders ascending, which is also the
//! order of their value references here (for the reference ring 1-2-3-4-1:
//! [1,2] [1,4] [2,1] [2,3] [3,2] [3,4] [4,1] [4,3]). Masters connect by name:
//! `plant.dg[j].omega -> attack.tx[j].omega`, `attack.rx[i,j].omega ->
//! controller.rx[i,j].omega`, likewise for `mP_P`.
//!
//! Timing: inputs set at communication point t are held until t + h; the
//! outputs after `fmi2DoStep(t, h)` are the values at t + h.
//!
//! The LTI attack vector d has one component per entry of
//! `system.attack.links`; component k (1-based in names) corrupts the link
//! `links[k] = [sender, receiver]`; in the reference system 1->2, 2->3,
//! 3->4, 4->1, i.e. `rx[2,1]`, `rx[3,2]`, `rx[4,3]`, `rx[1,4]`.
//!
//! # Attacks and how they combine
//!
//! For every signal (omega, mP_P) a value travels
//! `tx[j] -> sender[j] stage -> link[i,j] stage -> + LTI components -> rx[i,j]`.
//! The sender stage acts at DG j's transmitter, so it reaches every link
//! leaving j alike (one noise draw, one held value for all of them); the
//! link stage acts on that stage's output on one link only; the LTI
//! components of the link are added last. Each stage has one `kind`:
//! 0 none, 1 bias, 2 ramp, 3 sinusoid, 4 bounded uniform noise, 5 replay,
//! 6 denial of service (hold), 7 transport delay, in force for
//! t_start <= t < t_stop. docs/attack-ports.md lists every parameter.

mod config;
mod lti;
mod ports;
mod slot;
mod time;

#[cfg(test)]
mod testing;
#[cfg(test)]
mod tests;

pub use config::{AttackConfig, AttackSpec};

use lti::{Lti, LtiParams};
use mgfmu_model::{Built, DefaultExperiment, Log, ModelError, ModelInfo, SimModel, Values};
use ports::SignalPorts;
use serde::{Deserialize, Serialize};
use slot::{Slot, Tunable};

/// One signal's attack machinery: a slot per sender, a slot per link, the
/// LTI attack.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Layer {
    ports: SignalPorts,
    sender: Vec<Slot>,
    link: Vec<Slot>,
    lti: Lti,
    /// Scratch buffers, refilled at every step.
    #[serde(skip)]
    scratch: Scratch,
}

#[derive(Debug, Clone, Default)]
struct Scratch {
    sender_p: Vec<Tunable>,
    link_p: Vec<Tunable>,
    lti_p: LtiParams,
    x: Vec<f64>,
    /// Sender-stage outputs at the communication point and at its end.
    v_now: Vec<f64>,
    v_next: Vec<f64>,
}

/// The state of the attack FMU.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AttackModel {
    /// Directed links (receiver i, sender j), 1-based, in port order.
    links: Vec<(usize, usize)>,
    /// For each LTI component, the index of its link in `links`.
    lti_link: Vec<usize>,
    layers: [Layer; 2],
    /// The scratch buffers hold the validated tunable parameters of the
    /// values as they are now: set by a full read, dropped by
    /// [`SimModel::parameters_changed`] (the export layer calls it when a
    /// parameter is set) and by deserialization. While it holds, a step
    /// reads only the inputs: re-reading and re-checking some 200
    /// unchanged parameters was most of a pass-through step.
    #[serde(skip)]
    params_cached: bool,
    /// The two layers' LTI states of the step before, kept as the buffers
    /// the next step's copies are made in (not state).
    #[serde(skip)]
    spare_lti: Vec<Lti>,
}

fn info(config: &AttackConfig) -> ModelInfo {
    ModelInfo {
        kind: AttackModel::KIND,
        model_name: format!("mgfmu_attack_{}", config.system),
        model_identifier: "mgfmu_attack".to_string(),
        description: format!(
            "Attackable communication layer Sigma of the {}-DG microgrid `{}`: passes what each DG transmits \
             (tx[j].omega, tx[j].mP_P) to each receiver over the {} directed links (rx[i,j].*), with bias, ramp, \
             sinusoid, noise, replay, denial-of-service, delay and the paper's LTI attacks d' = F d + G x",
            config.n_dg,
            config.system,
            config.links.len()
        ),
        default_experiment: DefaultExperiment::SYSTEM,
        // Replay, delay and denial of service keep a history of what was
        // sent at communication points: co-simulation only.
        model_exchange: None,
    }
}

impl AttackModel {
    fn new(config: &AttackConfig) -> Result<Built<AttackModel>, ModelError> {
        let links = config.links.clone();
        let lti_link = config
            .attack
            .links
            .iter()
            .map(|&[from, to]| {
                links.iter().position(|&l| l == (to, from)).ok_or_else(|| {
                    ModelError::new(format!("attack model: attack link [{from}, {to}] is not a Sigma link"))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let (table, [omega, mpp]) = ports::declare(config)?;
        let values = table.start_values();
        let m = config.attack.links.len();
        let n = config.n_dg;
        let layer = |ports: SignalPorts| -> Result<Layer, ModelError> {
            let sender = ports.sender.iter().map(|p| p.fixed(&values).map(Slot::new)).collect::<Result<_, _>>()?;
            let link = ports.link.iter().map(|p| p.fixed(&values).map(Slot::new)).collect::<Result<_, _>>()?;
            Ok(Layer { ports, sender, link, lti: Lti::new(m, n), scratch: Scratch::default() })
        };
        let model = AttackModel {
            links,
            lti_link,
            layers: [layer(omega)?, layer(mpp)?],
            params_cached: false,
            spare_lti: Vec::new(),
        };
        Ok(Built { model, table, info: info(config) })
    }

    /// The directed links (receiver, sender) in port order.
    #[cfg(test)]
    fn links(&self) -> &[(usize, usize)] {
        &self.links
    }
}

impl Layer {
    /// Read the tunable parameters into the scratch buffers; `full` checks
    /// those of unused stages too.
    fn read(&mut self, values: &Values, full: bool) -> Result<(), ModelError> {
        self.read_params(values, full)?;
        self.read_inputs(values);
        Ok(())
    }

    fn read_params(&mut self, values: &Values, full: bool) -> Result<(), ModelError> {
        let s = &mut self.scratch;
        s.sender_p.clear();
        for (p, slot) in self.ports.sender.iter().zip(&self.sender) {
            s.sender_p.push(p.tunable(values, slot.fixed(), full)?);
        }
        s.link_p.clear();
        for (p, slot) in self.ports.link.iter().zip(&self.link) {
            s.link_p.push(p.tunable(values, slot.fixed(), full)?);
        }
        self.ports.lti.read(values, &mut s.lti_p, full)
    }

    fn read_inputs(&mut self, values: &Values) {
        let s = &mut self.scratch;
        s.x.clear();
        s.x.extend(self.ports.tx.iter().map(|&vr| values[vr]));
    }

    /// Feed the inputs at communication point `t` to every slot and
    /// evaluate the sender stage at `t` and at `tau`.
    fn commit(&mut self, links: &[(usize, usize)], t: f64, tau: f64) {
        let s = &mut self.scratch;
        s.v_now.clear();
        s.v_next.clear();
        for (j, slot) in self.sender.iter_mut().enumerate() {
            let (p, u) = (&s.sender_p[j], s.x[j]);
            slot.commit(p, t, u);
            s.v_now.push(slot.eval(p, t, u));
            s.v_next.push(slot.eval(p, tau, u));
        }
        for (l, slot) in self.link.iter_mut().enumerate() {
            let j = links[l].1 - 1;
            slot.commit(&s.link_p[l], t, s.v_now[j]);
        }
    }

    /// Write rx, delta and d at time `tau`.
    fn write(&self, links: &[(usize, usize)], lti_link: &[usize], tau: f64, values: &mut Values) {
        let s = &self.scratch;
        let d = self.lti.d();
        for (l, slot) in self.link.iter().enumerate() {
            let j = links[l].1 - 1;
            let mut rx = slot.eval(&s.link_p[l], tau, s.v_next[j]);
            for (k, &lk) in lti_link.iter().enumerate() {
                if lk == l && self.lti.is_on(k) {
                    rx += d[k];
                }
            }
            values[self.ports.rx[l]] = rx;
            values[self.ports.delta[l]] = rx - s.x[j];
        }
        for (k, &vr) in self.ports.lti.d.iter().enumerate() {
            values[vr] = d[k];
        }
    }
}

impl SimModel for AttackModel {
    type Config = AttackConfig;
    const KIND: &'static str = "attack";

    fn build(config: &AttackConfig) -> Result<Built<AttackModel>, ModelError> {
        AttackModel::new(config)
    }

    fn initialize(&mut self, values: &mut Values, t0: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        for layer in &mut self.layers {
            // Everything starts afresh from the parameters: initialize may be
            // called more than once in Initialization Mode.
            for (p, slot) in layer.ports.sender.iter().zip(layer.sender.iter_mut()) {
                *slot = Slot::new(p.fixed(values)?);
            }
            for (p, slot) in layer.ports.link.iter().zip(layer.link.iter_mut()) {
                *slot = Slot::new(p.fixed(values)?);
            }
            layer.read(values, true)?;
            for (p, slot) in layer.ports.sender.iter().zip(&layer.sender) {
                p.check_start(slot.fixed(), t0)?;
            }
            for (p, slot) in layer.ports.link.iter().zip(&layer.link) {
                p.check_start(slot.fixed(), t0)?;
            }
            layer.commit(&self.links, t0, t0);
            layer.lti.reset(&layer.scratch.lti_p, t0);
            layer.write(&self.links, &self.lti_link, t0, values);
        }
        self.params_cached = true;
        Ok(())
    }

    fn parameters_changed(&mut self) {
        self.params_cached = false;
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        let tau = t + h;
        // Everything that can fail comes first, so a failed step leaves the
        // state as it was (a master may then retry from there).
        if self.params_cached {
            for layer in &mut self.layers {
                layer.read_inputs(values);
            }
        } else {
            for layer in &mut self.layers {
                layer.read(values, false)?;
            }
            self.params_cached = true;
        }
        // Only a running LTI attack can fail (diverge); advance those on
        // copies, so a failure in the second leaves the first untouched.
        let running = |l: &Layer| l.scratch.lti_p.in_force(tau) && l.scratch.lti_p.on.iter().any(|&o| o);
        if self.layers.iter().any(running) {
            let mut next = std::mem::take(&mut self.spare_lti);
            for (k, layer) in self.layers.iter().enumerate() {
                match next.get_mut(k) {
                    Some(lti) => lti.assign(&layer.lti),
                    None => next.push(layer.lti.clone()),
                }
            }
            for (lti, layer) in next.iter_mut().zip(&self.layers) {
                lti.step(&layer.scratch.lti_p, &layer.scratch.x, t, h)?;
            }
            for (layer, lti) in self.layers.iter_mut().zip(next.iter_mut()) {
                std::mem::swap(&mut layer.lti, lti);
            }
            self.spare_lti = next;
        } else {
            for layer in &mut self.layers {
                layer.lti.step(&layer.scratch.lti_p, &layer.scratch.x, t, h)?;
            }
        }
        for layer in &mut self.layers {
            layer.commit(&self.links, t, tau);
            layer.write(&self.links, &self.lti_link, tau, values);
        }
        Ok(())
    }
}
