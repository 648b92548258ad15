//! The export layer's `parameters_changed` hook and the attack model's
//! parameter cache built on it: a tunable set between steps takes effect at
//! the next step, a bad one still fails that step, an input set does not
//! call the hook, and a restored FMU state re-reads what it holds.

use mgfmu_export::{Instance, Logger, Status};
use mgfmu_fmi2::BaseType;
use mgfmu_model::{Built, Declare, DefaultExperiment, Log, ModelError, ModelInfo, SimModel, Values, VariableTable};
use mgfmu_system::resolve::{resolve_one, ModelConfig};
use mgfmu_system::{Kind, System};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

type Lines = Arc<Mutex<Vec<String>>>;

fn logger(lines: &Lines) -> Logger {
    let sink = Arc::clone(lines);
    Logger::rust("test", Box::new(move |_s, _c, m| sink.lock().unwrap().push(m.to_string())), false)
}

static CALLS: AtomicUsize = AtomicUsize::new(0);

/// Counts the hook's calls.
#[derive(Clone, Serialize, Deserialize)]
struct Counter;

impl SimModel for Counter {
    type Config = ();
    const KIND: &'static str = "counter";

    /// An input, a tunable and a fixed parameter.
    fn build(_: &()) -> Result<Built<Counter>, ModelError> {
        let mut table = VariableTable::new();
        let mut d = Declare::new(&mut table);
        d.real("u", "an input (1)").input(0.0).add()?;
        d.real("k", "a tunable gain (1)").tunable(1.0).add()?;
        d.real("p", "a fixed parameter (1)").parameter(1.0).add()?;
        let info = ModelInfo {
            kind: "counter",
            model_name: "counter".into(),
            model_identifier: "counter".into(),
            description: "counts parameters_changed calls".into(),
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: None },
            model_exchange: None,
        };
        Ok(Built { model: Counter, table, info })
    }
    fn initialize(&mut self, _v: &mut Values, _t: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _v: &mut Values, _t: f64, _h: f64, _log: &mut dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
    fn parameters_changed(&mut self) {
        CALLS.fetch_add(1, Ordering::SeqCst);
    }
}

#[test]
fn the_hook_follows_parameter_sets_only() {
    let lines = Lines::default();
    let mut inst = Instance::in_process::<Counter>("c", &(), logger(&lines)).unwrap();
    let vr = |name: &str| inst.table().by_name(name).unwrap().vr;
    let (u, k, p) = (vr("u"), vr("k"), vr("p"));
    let set = |inst: &mut Instance, vr: u32, x: f64| inst.set(&[vr], &[x]);
    assert_eq!(set(&mut inst, p, 2.0), Status::Ok);
    assert_eq!(CALLS.load(Ordering::SeqCst), 1, "a fixed parameter before initialization");
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(set(&mut inst, u, 3.0), Status::Ok);
    assert_eq!(CALLS.load(Ordering::SeqCst), 1, "an input is not a parameter");
    assert_eq!(inst.set(&[u, k], &[1.0, 5.0]), Status::Ok);
    assert_eq!(CALLS.load(Ordering::SeqCst), 2, "one call per fmi2Set* that wrote a parameter");
    assert_eq!(set(&mut inst, p, 3.0), Status::Error, "a fixed parameter in step mode is refused");
    assert_eq!(CALLS.load(Ordering::SeqCst), 2, "a refused set changes nothing and calls nothing");
}

struct Attack {
    inst: Instance,
    table: VariableTable,
    lines: Lines,
    t: f64,
}

impl Attack {
    fn new() -> Attack {
        let Ok(ModelConfig::Attack(config)) = resolve_one(&System::reference(), Kind::Attack) else {
            panic!("the reference system resolves into an attack configuration");
        };
        let lines = Lines::default();
        let mut inst = Instance::in_process::<mgfmu_attack::AttackModel>("attack", &config, logger(&lines)).unwrap();
        let table = inst.table().clone();
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        Attack { inst, table, lines, t: 0.0 }
    }
    fn vr(&self, name: &str) -> u32 {
        self.table.by_name(name).unwrap().vr
    }
    fn set(&mut self, name: &str, x: f64) -> Status {
        let var = self.table.by_name(name).unwrap();
        match var.ty {
            BaseType::Real => self.inst.set(&[var.vr], &[x]),
            BaseType::Integer | BaseType::Enumeration => self.inst.set(&[var.vr], &[x as i32]),
            other => panic!("{name}: no {other:?} variables are set here"),
        }
    }
    fn step(&mut self) -> Status {
        let s = self.inst.do_step(self.t, 0.01);
        if s == Status::Ok {
            self.t += 0.01;
        }
        s
    }
    fn get(&mut self, name: &str) -> f64 {
        let mut out = [f64::NAN];
        let vr = self.vr(name);
        assert_eq!(self.inst.get(&[vr], &mut out), Status::Ok);
        out[0]
    }
}

#[test]
fn a_tunable_set_mid_run_reaches_the_next_step_of_the_attack_fmu() {
    let mut a = Attack::new();
    assert_eq!(a.set("tx[4].omega", 314.0), Status::Ok);
    assert_eq!(a.step(), Status::Ok);
    assert_eq!(a.get("rx[1,4].omega"), 314.0, "pass-through");
    assert_eq!(a.set("link[1,4].omega.magnitude", 0.5), Status::Ok);
    assert_eq!(a.set("link[1,4].omega.kind", 1.0), Status::Ok);
    assert_eq!(a.step(), Status::Ok);
    assert_eq!(a.get("rx[1,4].omega"), 314.5, "the bias set between steps is in force at once");
    assert_eq!(a.get("rx[2,1].omega"), 314.0, "other links untouched");
    assert_eq!(a.set("link[1,4].omega.magnitude", 1.5), Status::Ok);
    assert_eq!(a.step(), Status::Ok);
    assert_eq!(a.get("rx[1,4].omega"), 315.5, "a changed magnitude of a running attack");
    // A bad combination passes fmi2Set (each value is in range) and fails
    // the next step, leaving the time where it was.
    assert_eq!(a.set("link[1,4].omega.t_stop", -1.0), Status::Ok);
    assert_eq!(a.step(), Status::Error);
    let log = a.lines.lock().unwrap().join("\n");
    assert!(log.contains("link[1,4].omega.t_stop"), "{log}");
}

#[test]
fn a_restored_state_uses_its_own_parameters() {
    let mut a = Attack::new();
    assert_eq!(a.set("tx[1].omega", 314.0), Status::Ok);
    assert_eq!(a.step(), Status::Ok);
    let saved = a.inst.new_state_handle().unwrap();
    assert_eq!(a.set("link[2,1].omega.magnitude", 2.0), Status::Ok);
    assert_eq!(a.set("link[2,1].omega.kind", 1.0), Status::Ok);
    assert_eq!(a.step(), Status::Ok);
    assert_eq!(a.get("rx[2,1].omega"), 316.0);
    assert_eq!(a.inst.set_state(saved), Status::Ok);
    a.t = 0.01;
    assert_eq!(a.step(), Status::Ok);
    assert_eq!(a.get("rx[2,1].omega"), 314.0, "the saved values have no attack");
}
