//! Driving an exported FMU through its C functions: export and unpack one of
//! our FMUs, load its binary, instantiate it with a capturing logger, walk it
//! into a state of the co-simulation state machine.
//!
//! The helpers take the `fmi2Component` the binary under test returned and
//! hand it back to that binary; probing what it does with bad ones is the
//! point of the tests that use them, so they are not `unsafe fn`.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

pub use mgfmu_fmi2::variables::{BaseType, Causality};
pub use mgfmu_import::binding::*;
pub use mgfmu_import::{LogEnv, LogRecord};
pub use mgfmu_model::{Start, Variable, VariableTable};
pub use mgfmu_system::{Kind, System};
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::Arc;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// One exported and unpacked FMU with its binary loaded, and its variable
/// table (built from the same system, so value references agree; the GUID
/// check at instantiation would catch a disagreement).
pub struct Fmu {
    pub kind: Kind,
    pub root: PathBuf,
    pub xml: String,
    pub guid: String,
    pub table: VariableTable,
    pub library: Arc<mgfmu_import::Library>,
    _dir: tempfile::TempDir,
}

impl Fmu {
    pub fn export(kind: Kind) -> Fmu {
        Self::export_system(kind, &System::reference())
    }

    pub fn export_system(kind: Kind, system: &System) -> Fmu {
        let (dir, fmus) = super::export_system(system, &[kind]);
        let root = super::unpack(&fmus[0], &dir.path().join("unpacked"));
        let xml = std::fs::read_to_string(root.join("modelDescription.xml")).expect("modelDescription.xml");
        let guid = super::xml_attr(&xml, "guid");
        let (_, table) = mgfmu_package::describe(kind, system).expect("model builds");
        let so = root.join(format!("binaries/linux64/{}.so", kind.model_identifier()));
        let library = mgfmu_import::Library::open(&so).unwrap_or_else(|e| panic!("load {}: {e}", so.display()));
        Fmu { kind, root, xml, guid, table, library, _dir: dir }
    }

    /// Each of our three FMUs.
    pub fn all() -> Vec<Fmu> {
        Kind::ALL.into_iter().map(Fmu::export).collect()
    }

    /// The loaded binary's fmi2 functions.
    pub fn c(&self) -> &Fmi2Binding {
        self.library.binding()
    }

    pub fn resource_uri(&self) -> String {
        format!("file://{}/resources", self.root.display())
    }

    pub fn vr(&self, name: &str) -> u32 {
        super::value_reference(&self.xml, name)
    }

    pub fn so_path(&self) -> PathBuf {
        self.root.join(format!("binaries/linux64/{}.so", self.kind.model_identifier()))
    }

    pub fn var(&self, name: &str) -> &Variable {
        self.table.by_name(name).unwrap_or_else(|| panic!("{}: no variable {name}", self.kind.name()))
    }

    pub fn vars_of(&self, ty: BaseType) -> Vec<u32> {
        self.table.iter().filter(|v| v.ty == ty).map(|v| v.vr).collect()
    }

    pub fn first(&self, causality: Causality, ty: BaseType) -> u32 {
        self.table
            .iter()
            .find(|v| v.causality == causality && v.ty == ty)
            .map(|v| v.vr)
            .unwrap_or_else(|| panic!("{}: no {causality:?} {ty:?} variable", self.kind.name()))
    }

    /// A Real input that the model reads each step, and a legal new value.
    pub fn real_input(&self) -> (u32, f64) {
        let v = self
            .table
            .iter()
            .find(|v| v.causality == Causality::Input && v.ty == BaseType::Real)
            .expect("every FMU has a Real input");
        let start = match v.start {
            Some(Start::Real(x)) => x,
            _ => 0.0,
        };
        (v.vr, start * 1.001 + 1e-3)
    }

    /// Values that fmi2Set* accepts (finite, within any declared min/max)
    /// but that make the next fmi2DoStep fail, so the instance goes to the
    /// Error state by a legitimate call sequence.
    pub fn failing_step_inputs(&self) -> Option<Vec<(u32, f64, BaseType)>> {
        match self.kind {
            // A bias attack that stops before it starts.
            Kind::Attack => Some(vec![
                (self.vr("sender[1].omega.kind"), 1.0, BaseType::Integer),
                (self.vr("sender[1].omega.t_start"), 5.0, BaseType::Real),
                (self.vr("sender[1].omega.t_stop"), 1.0, BaseType::Real),
            ]),
            // A finite but absurd frequency set-point (omega_n declares no
            // bound: any finite value is a legal input): the states leave the
            // finite numbers within the step, and the plant refuses them.
            Kind::Plant => Some(vec![(self.vr("dg[1].omega_n"), 1e308, BaseType::Real)]),
            // A finite but absurd measurement: the controller's arithmetic
            // overflows, and the export layer refuses the non-finite outputs.
            Kind::Controller => Some(vec![(self.vr("dg[1].omega"), 1e308, BaseType::Real)]),
        }
    }
}

pub fn cstr(s: &str) -> CString {
    CString::new(s).expect("no NUL")
}

/// Instantiate with a capturing logger; the LogEnv must outlive the instance.
pub fn instantiate(fmu: &Fmu, env: &LogEnv, guid: &str, location: &str) -> fmi2Component {
    let callbacks = env.callbacks();
    let (name, guid, location) = (cstr(&format!("{}1", fmu.kind.name())), cstr(guid), cstr(location));
    unsafe {
        fmu.c().fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            location.as_ptr(),
            &callbacks,
            0,
            0,
        )
    }
}

pub fn ready(fmu: &Fmu, env: &LogEnv) -> fmi2Component {
    let c = instantiate(fmu, env, &fmu.guid, &fmu.resource_uri());
    assert!(!c.is_null(), "{}: instantiate failed: {:?}", fmu.kind.name(), env.take());
    c
}

pub fn initialized(fmu: &Fmu, env: &LogEnv) -> fmi2Component {
    let c = ready(fmu, env);
    unsafe {
        assert_eq!(fmu.c().fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmu.c().fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmu.c().fmi2ExitInitializationMode(c), OK, "{:?}", env.take());
    }
    c
}

pub fn errors(records: &[LogRecord]) -> Vec<&str> {
    records.iter().filter(|r| r.status == ERROR as i32).map(|r| r.message.as_str()).collect()
}

pub fn get_real(fmu: &Fmu, c: fmi2Component, vr: u32) -> f64 {
    let mut v = f64::NAN;
    assert_eq!(unsafe { fmu.c().fmi2GetReal(c, &vr, 1, &mut v) }, OK);
    v
}

/// Apply typed sets; returns the worst status.
pub fn set_typed(fmu: &Fmu, c: fmi2Component, sets: &[(u32, f64, BaseType)]) -> fmi2Status {
    let mut worst = OK;
    for &(vr, x, ty) in sets {
        let s = unsafe {
            match ty {
                BaseType::Real => fmu.c().fmi2SetReal(c, &vr, 1, &x),
                BaseType::Integer => fmu.c().fmi2SetInteger(c, &vr, 1, &(x as fmi2Integer)),
                BaseType::Boolean => fmu.c().fmi2SetBoolean(c, &vr, 1, &((x != 0.0) as fmi2Boolean)),
                other => panic!("set_typed: no {other:?} variables in these sets"),
            }
        };
        worst = worst.max(s);
    }
    worst
}

/// The states of FMI 2.0 figure 4.2.4 that a synchronous slave reaches
/// through the C interface (Error through a step the model refuses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum St {
    Instantiated,
    Init,
    Step,
    Terminated,
    Error,
}

impl St {
    pub const ALL: [St; 5] = [St::Instantiated, St::Init, St::Step, St::Terminated, St::Error];

    pub fn letter(self) -> char {
        match self {
            St::Instantiated => 'I',
            St::Init => 'N',
            St::Step => 'S',
            St::Terminated => 'T',
            St::Error => 'E',
        }
    }
}

/// Walk a fresh instance into `st`; None if the FMU cannot reach it.
pub fn reach(fmu: &Fmu, env: &LogEnv, st: St) -> Option<fmi2Component> {
    let failing = if st == St::Error { Some(fmu.failing_step_inputs()?) } else { None };
    let c = ready(fmu, env);
    let f = fmu.c();
    unsafe {
        if st != St::Instantiated {
            assert_eq!(f.fmi2EnterInitializationMode(c), OK);
        }
        if matches!(st, St::Step | St::Terminated | St::Error) {
            assert_eq!(f.fmi2ExitInitializationMode(c), OK, "{:?}", env.take());
        }
        if st == St::Terminated {
            assert_eq!(f.fmi2Terminate(c), OK);
        }
        if let Some(sets) = failing {
            assert_eq!(set_typed(fmu, c, &sets), OK, "{:?}", env.take());
            env.take();
            assert_eq!(f.fmi2DoStep(c, 0.0, 1e-3, 1), ERROR, "{}: the step must fail", fmu.kind.name());
            let log = env.take();
            assert_eq!(errors(&log).len(), 1, "{}: one line saying why the step failed: {log:?}", fmu.kind.name());
        }
    }
    env.take();
    Some(c)
}

/// The time the instance reports as its last successful communication point.
pub fn last_time(fmu: &Fmu, c: fmi2Component) -> Option<f64> {
    let mut t = f64::NAN;
    let s = unsafe { fmu.c().fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
    (s == OK).then_some(t)
}

/// Free a state handle, ignoring the status (for cleanup).
pub fn free_state(fmu: &Fmu, c: fmi2Component, mut s: fmi2FMUstate) {
    if !s.is_null() {
        unsafe { fmu.c().fmi2FreeFMUstate(c, &mut s) };
    }
}

/// Instantiate for Model Exchange (the plant and the controller offer it).
pub fn instantiate_me(fmu: &Fmu, env: &LogEnv) -> fmi2Component {
    let callbacks = env.callbacks();
    let (name, guid, location) = (cstr(&format!("{}1", fmu.kind.name())), cstr(&fmu.guid), cstr(&fmu.resource_uri()));
    let c = unsafe {
        fmu.c().fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            location.as_ptr(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "{}: Model Exchange instantiate failed: {:?}", fmu.kind.name(), env.take());
    c
}

impl Fmu {
    /// (number of continuous states, number of event indicators), from the
    /// variable table and the model description.
    pub fn me_sizes(&self) -> (usize, usize) {
        (self.table.states().len(), super::xml_attr(&self.xml, "numberOfEventIndicators").parse().expect("a count"))
    }

    /// Does the model description offer Model Exchange?
    pub fn has_model_exchange(&self) -> bool {
        self.xml.contains("<ModelExchange ")
    }
}

/// The states of the Model Exchange state machine (FMI 2.0 figure 3.2.3)
/// that an instance reaches through the C interface (Error through a model
/// evaluation that fails).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeSt {
    Instantiated,
    Init,
    Event,
    Continuous,
    Terminated,
    Error,
}

impl MeSt {
    pub const ALL: [MeSt; 6] =
        [MeSt::Instantiated, MeSt::Init, MeSt::Event, MeSt::Continuous, MeSt::Terminated, MeSt::Error];

    /// `I N V C T E`.
    pub fn letter(self) -> char {
        match self {
            MeSt::Instantiated => 'I',
            MeSt::Init => 'N',
            MeSt::Event => 'V',
            MeSt::Continuous => 'C',
            MeSt::Terminated => 'T',
            MeSt::Error => 'E',
        }
    }
}

/// Walk a fresh Model Exchange instance into `st`. Error: inputs that
/// fmi2SetReal accepts in Continuous-Time Mode but the model refuses, then
/// fmi2GetDerivatives (which evaluates the model).
pub fn reach_me(fmu: &Fmu, env: &LogEnv, st: MeSt) -> fmi2Component {
    let c = instantiate_me(fmu, env);
    let f = fmu.c();
    let (nx, _) = fmu.me_sizes();
    unsafe {
        if st != MeSt::Instantiated {
            assert_eq!(f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(f.fmi2EnterInitializationMode(c), OK);
        }
        if !matches!(st, MeSt::Instantiated | MeSt::Init) {
            assert_eq!(f.fmi2ExitInitializationMode(c), OK, "{:?}", env.take());
        }
        if matches!(st, MeSt::Continuous | MeSt::Error) {
            let mut info = std::mem::zeroed::<fmi2EventInfo>();
            assert_eq!(f.fmi2NewDiscreteStates(c, &mut info), OK, "{:?}", env.take());
            assert_eq!(f.fmi2EnterContinuousTimeMode(c), OK, "{:?}", env.take());
        }
        if st == MeSt::Terminated {
            assert_eq!(f.fmi2Terminate(c), OK);
        }
        if st == MeSt::Error {
            let sets = fmu.failing_step_inputs().expect("a failing input");
            assert_eq!(set_typed(fmu, c, &sets), OK, "{:?}", env.take());
            env.take();
            let mut dx = vec![0.0; nx];
            assert_eq!(f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx), ERROR, "{}: must fail", fmu.kind.name());
            let log = env.take();
            assert_eq!(errors(&log).len(), 1, "{}: one line saying why: {log:?}", fmu.kind.name());
        }
    }
    env.take();
    c
}
