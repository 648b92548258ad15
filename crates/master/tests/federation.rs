//! Federates (`mgfmu_master::federation`) without HELICS: two plans of the
//! reference system on threads, joined by an in-memory bus with HELICS's
//! delivery rule (a value published at a time is seen at the next
//! initialization iteration or grant), compute what Jacobi computes in one
//! execution. The HELICS processes are in the root package's
//! tests/federation.rs.

use mgfmu_master::federation::{Bus, Plan};
use mgfmu_master::observer::Recorder;
use mgfmu_master::scenario::Scenario;
use mgfmu_master::system::CheckedSystem;
use mgfmu_master::{AlgorithmKind, MasterError, NoHooks, RunOptions};
use mgfmu_package::reference;
use mgfmu_system::{Kind, System};
use mgfmu_testkit as testkit;
use std::collections::HashMap;
use std::sync::{Arc, Barrier, Mutex};

/// What every federate sees: the values delivered so far (with a count of
/// deliveries, for "updated") and what each published since the last sync.
#[derive(Default)]
struct Shared {
    visible: HashMap<String, (f64, u64)>,
    pending: Vec<(String, f64)>,
    deliveries: u64,
}

struct MemoryBus {
    shared: Arc<Mutex<Shared>>,
    sync: Arc<Barrier>,
    publications: Vec<String>,
    subscriptions: Vec<String>,
    /// The delivery count each subscription was last read at.
    seen: Vec<u64>,
}

impl MemoryBus {
    /// Everyone has published; one of them delivers; everyone reads after.
    fn sync(&mut self) {
        if self.sync.wait().is_leader() {
            let mut s = self.shared.lock().unwrap();
            s.deliveries += 1;
            let n = s.deliveries;
            for (k, v) in std::mem::take(&mut s.pending) {
                s.visible.insert(k, (v, n));
            }
        }
        self.sync.wait();
    }
}

impl Bus for MemoryBus {
    fn publish(&mut self, values: &[f64]) -> Result<(), String> {
        let mut s = self.shared.lock().unwrap();
        for (k, &v) in self.publications.iter().zip(values) {
            s.pending.retain(|(p, _)| p != k);
            s.pending.push((k.clone(), v));
        }
        Ok(())
    }

    fn receive(&mut self, values: &mut [f64], updated: &mut [bool]) -> Result<(), String> {
        let s = self.shared.lock().unwrap();
        for (i, key) in self.subscriptions.iter().enumerate() {
            let (v, n) = s.visible.get(key).copied().unwrap_or((f64::NAN, 0));
            values[i] = v;
            updated[i] = n > self.seen[i];
            self.seen[i] = n;
        }
        Ok(())
    }

    fn iterate(&mut self) -> Result<(), String> {
        self.sync();
        Ok(())
    }

    fn start(&mut self) -> Result<(), String> {
        self.sync();
        Ok(())
    }

    fn advance(&mut self, _t: f64) -> Result<(), String> {
        self.sync();
        Ok(())
    }

    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn abort(&mut self, message: &str) {
        panic!("a federate aborted: {message}");
    }
}

fn options(stop: f64) -> RunOptions {
    RunOptions { stop: Some(stop), algorithm: AlgorithmKind::Jacobi, ..Default::default() }
}

fn federated(system: &CheckedSystem, scenario: &Scenario, split: &[&[&str]], stop: f64) -> Vec<Recorder> {
    let plans: Vec<Plan> = split
        .iter()
        .map(|names| {
            let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
            Plan::new(system, &names, scenario, &options(stop)).unwrap()
        })
        .collect();
    let shared = Arc::new(Mutex::new(Shared::default()));
    let sync = Arc::new(Barrier::new(plans.len()));
    std::thread::scope(|scope| {
        let runs: Vec<_> = plans
            .iter()
            .map(|plan| {
                let bus = MemoryBus {
                    shared: Arc::clone(&shared),
                    sync: Arc::clone(&sync),
                    publications: plan.publications.iter().map(|p| p.key.clone()).collect(),
                    subscriptions: plan.subscriptions.iter().map(|p| p.key.clone()).collect(),
                    seen: vec![0; plan.subscriptions.len()],
                };
                scope.spawn(move || {
                    plan.run(Box::new(bus), &mut Recorder::default(), &mut NoHooks, None).unwrap().recorder
                })
            })
            .collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    })
}

#[test]
fn two_federates_over_a_bus_with_helics_delivery_compute_the_jacobi_run() {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).unwrap();
    let system = mgfmu_master::system::load(&ssp).unwrap();
    // Case 4's attack starts at 10 s; case 3's first 0.5 s still has the
    // initial transient, and an attack event set at 0.
    let scenario = Scenario::built_in("case3-load-steps").unwrap();
    let single =
        mgfmu_master::run_checked(&system, &scenario, &options(0.5), &mut Recorder::default(), &mut NoHooks, None)
            .unwrap()
            .recorder;
    for split in [&[&["plant", "attack"][..], &["controller"][..]][..], &[&["plant"], &["attack"], &["controller"]]] {
        let parts = federated(&system, &scenario, split, 0.5);
        for part in &parts {
            assert_eq!(part.time, single.time);
            for (name, col) in part.names.iter().zip(&part.data) {
                assert_eq!(Some(col.as_slice()), single.column(name), "{name} with the split {split:?}");
            }
        }
        let columns: usize = parts.iter().map(|p| p.names.len()).sum();
        assert_eq!(columns, single.names.len(), "the federates' columns are the whole system's");
    }
}

#[test]
fn a_plan_publishes_each_source_once_and_names_bad_splits() {
    let (dir, _) = testkit::export(&Kind::ALL);
    let ssp = reference::write_ssp(&System::reference(), dir.path()).unwrap();
    let system = mgfmu_master::system::load(&ssp).unwrap();
    let sc = Scenario::default();
    let plan = Plan::new(&system, &["plant".into(), "attack".into()], &sc, &options(1.0)).unwrap();
    let keys: Vec<&str> = plan.publications.iter().map(|p| p.key.as_str()).collect();
    // The plant's omega and mP_P go to the attack (inside) and the
    // controller (outside): published once each; the attack's rx[i,j] go out.
    assert!(keys.contains(&"plant.dg[1].omega") && keys.contains(&"attack.rx[1,4].omega"), "{keys:?}");
    assert_eq!(keys.len(), 8 + 16);
    let subs: Vec<&str> = plan.subscriptions.iter().map(|p| p.key.as_str()).collect();
    assert_eq!(
        subs,
        [
            "controller.dg[1].omega_n",
            "controller.dg[2].omega_n",
            "controller.dg[3].omega_n",
            "controller.dg[4].omega_n"
        ]
    );

    let err = |names: &[&str]| -> String {
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        match Plan::new(&system, &names, &sc, &options(1.0)) {
            Err(MasterError::Federation(m)) => m,
            Err(e) => panic!("not a federation error: {e}"),
            Ok(_) => panic!("{names:?} was accepted"),
        }
    };
    assert!(err(&["grid"]).contains("no component `grid` (components: plant, attack, controller)"));
    assert!(err(&["plant", "plant"]).contains("named twice"));
    assert!(err(&["plant", "attack", "controller"]).contains("every component"));
    assert!(err(&[]).contains("at least one component"));
}
