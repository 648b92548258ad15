//! Synthetic systems of any size, built from the reference system's parts,
//! for scaling tests and benchmarks.
//!
//! Network: n_dg + n_dg/4 buses on a random recursive tree (each new bus
//! hangs off a uniformly chosen earlier one, so depth grows like ln n)
//! plus one extra line per 16 buses to close meshes; line impedances are
//! the reference's Z1..Z4. Each DG sits on its own bus with the reference's
//! DG1/DG2 or DG3/DG4 data (droop, feeder) alternating in pairs, and one
//! reference load at its bus (L2/L4's 10 kW for the DG1/DG2 kind, L1's
//! 7 kW for the other): 8.5 kW per DG against the reference's 10.25 kW.
//! The remaining n/4 + 1 buses are junctions without load.
//! Communication: the ring 1-2-...-n-1, DG1 the only leader, and an attack
//! vector with one component per ring link k -> k+1 (the reference's
//! mapping), with the paper's F and G magnitudes on a band.

use crate::{AttackSpec, Communication, Dg, Electrical, Impedance, Line, Load, System};

/// xorshift64*: small, deterministic, good enough for test topologies.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A valid system with `n_dg` DGs (at least 1) derived from the reference.
pub fn generated_system(n_dg: usize, seed: u64) -> System {
    let n = n_dg.max(1);
    let reference = System::reference();
    let mut rng = Rng::new(seed);
    let n_bus = n + n / 4 + 1;
    let lines = random_lines(&mut rng, n_bus);
    // Distinct buses for the DGs: a random permutation's first n.
    let mut order: Vec<usize> = (0..n_bus).collect();
    for i in (1..n_bus).rev() {
        let j = rng.below(i + 1);
        order.swap(i, j);
    }
    let dg: Vec<Dg> = (0..n).map(|i| dg_like_reference(i, order[i] + 1)).collect();
    let loads = loads_at_dgs(&dg);
    let electrical = Electrical { buses: n_bus, dg, line: lines, load: loads, ..reference.electrical.clone() };
    System {
        name: format!("generated-{n}dg-seed{seed}"),
        omega_star: reference.omega_star,
        electrical,
        communication: ring_communication(n),
        attack: ring_attack(n),
        controller: reference.controller.clone(),
    }
}

/// A random recursive tree on `n_bus` buses, plus one extra line per 16
/// buses (where it is new) to close meshes.
fn random_lines(rng: &mut Rng, n_bus: usize) -> Vec<Line> {
    let line_types = [(1.2, 12e-3), (1.0, 10e-3)];
    let mut lines = Vec::new();
    let mut have = std::collections::BTreeSet::new();
    for b in 1..n_bus {
        let parent = rng.below(b);
        let (r, l) = line_types[rng.below(2)];
        have.insert((parent, b));
        lines.push(Line { name: format!("Z{}", lines.len() + 1), from: parent + 1, to: b + 1, r, l });
    }
    for _ in 0..n_bus / 16 {
        let (a, b) = (rng.below(n_bus), rng.below(n_bus));
        let key = (a.min(b), a.max(b));
        if a != b && have.insert(key) {
            let (r, l) = line_types[rng.below(2)];
            lines.push(Line { name: format!("Z{}", lines.len() + 1), from: a + 1, to: b + 1, r, l });
        }
    }
    lines
}

/// DG `i` (0-based) on `bus`: the reference's DG1/DG2 or DG3/DG4 data,
/// alternating in pairs.
fn dg_like_reference(i: usize, bus: usize) -> Dg {
    let big = i % 4 < 2;
    let (m_p, n_q, r, l) = if big { (2e-3, 1e-3, 0.5, 5e-3) } else { (3e-3, 1.5e-3, 0.8, 8e-3) };
    Dg { name: format!("DG{}", i + 1), bus, m_p, n_q, feeder: Impedance { name: format!("F{}", i + 1), r, l } }
}

/// Each DG bus carries a reference load sized to the DG's droop share
/// (10 kW/5 kvar for m_P = 2e-3, 7 kW/4 kvar for 3e-3: ratio 1.43 against
/// 1/m_P's 1.5), so no subtree has to import much over one line. Loads
/// placed independently of the DGs make random subtrees whose import
/// exceeds a line's transfer limit (V^2/|Z| ~ 28 kW), and there the
/// droop power flow has no solution.
fn loads_at_dgs(dg: &[Dg]) -> Vec<Load> {
    dg.iter()
        .enumerate()
        .map(|(i, d)| {
            let (p, q) = if d.m_p < 2.5e-3 { (10000.0, 5000.0) } else { (7000.0, 4000.0) };
            Load { name: format!("L{}", i + 1), bus: d.bus, p, q }
        })
        .collect()
}

/// The ring 1-2-...-n-1, DG1 the only leader.
fn ring_communication(n: usize) -> Communication {
    let mut edges: Vec<[usize; 2]> = (1..n).map(|i| [i, i + 1]).collect();
    if n > 2 {
        edges.push([n, 1]);
    }
    let mut pinning = vec![0.0; n];
    pinning[0] = 1.0;
    Communication { edges, weights: None, pinning }
}

/// One attack component per ring link k -> k+1, with the paper's F and G
/// magnitudes: F diagonal (alternating), G on a band.
fn ring_attack(n: usize) -> AttackSpec {
    let links: Vec<[usize; 2]> = if n >= 2 { (1..=n).map(|k| [k, k % n + 1]).collect() } else { vec![] };
    let m = links.len();
    let diag = |a: f64, b: f64| -> Vec<Vec<f64>> {
        (0..m)
            .map(|k| {
                (0..m)
                    .map(|c| {
                        if c != k {
                            0.0
                        } else if k % 2 == 0 {
                            a
                        } else {
                            b
                        }
                    })
                    .collect()
            })
            .collect()
    };
    let band = |vals: [f64; 4]| -> Vec<Vec<f64>> {
        (0..m)
            .map(|k| {
                let mut row = vec![0.0; n];
                for (o, v) in vals.iter().enumerate() {
                    row[(k + o) % n] += v;
                }
                row
            })
            .collect()
    };
    AttackSpec {
        links,
        f_omega: diag(-5.0, -3.0),
        g_omega: band([-0.001, -0.002, 0.003, 0.004]),
        f_p: diag(-2.5, -3.0),
        g_p: band([-0.035, -0.036, 0.037, 0.038]),
    }
}

#[cfg(test)]
mod tests {
    //! Generated systems are valid and their plant starts at rest; the
    //! plant driven behind the export layer's instance, as an importer would.

    use super::*;
    use crate::resolve::{resolve, resolve_one, Kind, ModelConfig};
    use mgfmu_export::{Instance, Logger, State, Status};
    use mgfmu_plant::{Plant, PlantConfig};
    use std::sync::{Arc, Mutex};

    fn plant_config(system: &System) -> PlantConfig {
        match resolve_one(system, Kind::Plant).expect("the plant configuration resolves") {
            ModelConfig::Plant(config) => config,
            other => panic!("resolved a {:?} configuration for the plant", other.kind()),
        }
    }

    /// The plant of a system at its start values, behind the export layer.
    struct Rig {
        inst: Instance,
        n_dg: usize,
        n_load: usize,
        t: f64,
        log: Arc<Mutex<Vec<String>>>,
    }

    impl Rig {
        fn new(system: &System) -> Rig {
            let log: Arc<Mutex<Vec<String>>> = Default::default();
            let sink = Arc::clone(&log);
            let logger =
                Logger::rust("plant", Box::new(move |_, _, m| sink.lock().unwrap().push(m.to_string())), false);
            let inst = Instance::in_process::<Plant>("plant", &plant_config(system), logger).expect("the plant builds");
            Rig { inst, n_dg: system.n_dg(), n_load: system.electrical.load.len(), t: 0.0, log }
        }
        fn last_message(&self) -> String {
            self.log.lock().unwrap().last().cloned().unwrap_or_default()
        }
        fn get(&self, name: &str) -> f64 {
            let vr = self.inst.table().by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr;
            self.inst.value(vr).unwrap_or(f64::NAN)
        }
        fn init(&mut self) {
            assert_eq!(self.inst.state, State::Instantiated);
            assert_eq!(self.inst.enter_initialization_mode(), Status::Ok, "{}", self.last_message());
            assert_eq!(self.inst.exit_initialization_mode(), Status::Ok, "{}", self.last_message());
        }
        fn step(&mut self, h: f64) {
            assert_eq!(self.inst.do_step(self.t, h), Status::Ok, "step at t = {}: {}", self.t, self.last_message());
            self.t += h;
        }
        fn power_balance_error(&self) -> f64 {
            let gen: f64 = (1..=self.n_dg).map(|i| self.get(&format!("dg[{i}].P"))).sum();
            let load: f64 = (1..=self.n_load).map(|k| self.get(&format!("load[{k}].P"))).sum();
            let loss = self.get("network.P_loss");
            (gen - load - loss).abs() / gen
        }
    }

    #[test]
    fn generated_systems_are_valid_and_start_at_rest() {
        for (n, seed) in [(1, 1), (2, 5), (16, 7), (64, 11)] {
            let s = generated_system(n, seed);
            s.validate().unwrap();
            assert_eq!(s.n_dg(), n);
            assert_eq!(s.attack.links.len(), if n >= 2 { n } else { 0 });
            let again = System::from_toml(&s.to_toml(), "generated").unwrap();
            assert_eq!(again, s);
            let wn = mgfmu_plant::steady_state(s.omega_star, &s.electrical).unwrap().omega_n;
            assert!(wn.iter().all(|w| (w - wn[0]).abs() < 1e-6), "{wn:?}");
            // Every model builds, under its kind's name and modelIdentifier.
            for config in resolve(&s, &Kind::ALL).unwrap() {
                let kind = config.kind();
                let (info, _) = config.describe().unwrap_or_else(|e| panic!("n = {n}: the {} model: {e}", kind.name()));
                assert_eq!((info.kind, info.model_identifier.as_str()), (kind.name(), kind.model_identifier()));
            }
            let mut rig = Rig::new(&s);
            rig.init();
            for _ in 0..20 {
                rig.step(1e-3);
            }
            for i in 1..=n {
                let w = rig.get(&format!("dg[{i}].omega"));
                assert!((w - 314.0).abs() < 1e-6, "n = {n}: omega_{i} = {w}");
            }
        }
    }

    #[test]
    fn power_balance_at_initialization_of_a_generated_system() {
        let mut rig = Rig::new(&generated_system(16, 3));
        rig.init();
        assert!(rig.power_balance_error() < 1e-3);
    }
}
