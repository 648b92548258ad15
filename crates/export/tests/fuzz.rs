//! Random fmi2 call sequences against each of our FMUs, in process, through
//! the C functions of its loaded binary (proptest). Any function, in any state, with random
//! arguments: NULL pointers, unknown and wrong-type value references, NaN,
//! infinite and huge values, zero, negative, huge and tiny steps, wrong
//! communication points, FMU states that are stale, freed, corrupted or
//! foreign, stale and garbage instance handles.
//!
//! An oracle written here (not the library's table) tracks the state of
//! FMI 2.0 figure 4.2.4, the time, and the value of every parameter and
//! input, and after every call checks:
//!
//! * no fmi2Fatal (the FFI layer turns a caught panic into it) and no crash
//!   (a panic crossing `extern "C"` aborts this test binary);
//! * fmi2Error comes with at least one error line, and a call the state
//!   does not allow with exactly one that names the function; fmi2OK with
//!   none; fmi2Discard only from the status queries, for a status kind a
//!   synchronous slave does not have (they log nothing: FMI 2.0 section
//!   2.1.3 would like a line when debug logging is on);
//! * a call from a bad handle logs nothing (there is no logger) and answers
//!   fmi2Error;
//! * parameters and inputs change only through accepted sets, fmi2Reset
//!   and fmi2SetFMUstate; a rejected call changes no value at all;
//! * the state and time are what the accepted calls made them;
//! * a legal set or get is accepted;
//! * afterwards the instance is still usable: fmi2Reset and a fresh legal
//!   run give bit for bit what a new instance gives.
//!
//! CI runs a few dozen sequences per FMU. Many more, with a summary:
//!
//! ```text
//! FUZZ_CASES=20000 cargo test -p mgfmu-export --test tests fuzz -- --ignored --nocapture
//! ```
//!
//! (`FUZZ_CI_CASES` changes the CI run's count.) proptest stops at the
//! first failure and prints the shrunk sequence.

use mgfmu_testkit::fmi::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestError};
use std::ffi::c_char;
use std::ptr::{null, null_mut};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Debug, Clone)]
enum VrPick {
    /// A variable of the call's type (index taken modulo their number).
    OfType(usize),
    /// Any variable, usually of another type.
    Any(usize),
    /// Past the end of the table, or u32::MAX.
    Unknown(u32),
}

#[derive(Debug, Clone)]
enum ValPick {
    /// Near the variable's start value.
    Near(f64),
    Special(usize),
    Bits(u64),
}

#[derive(Debug, Clone)]
enum TimePick {
    Current,
    /// The current time off by rounding, as masters compute it.
    Rounded,
    Ahead,
    Behind,
    Nan,
    Inf,
}

#[derive(Debug, Clone)]
enum StatePick {
    Slot(usize),
    Null,
    Garbage,
}

#[derive(Debug, Clone)]
enum Corrupt {
    Intact,
    Truncate(usize),
    Flip(usize, u8),
    WrongSize,
}

#[derive(Debug, Clone)]
enum BadHandle {
    Null,
    /// A freed instance (of this sequence, else a freshly freed one).
    Stale,
    Garbage(usize),
}

#[derive(Debug, Clone)]
enum Op {
    DebugLogging { on: bool, cats: Vec<usize>, null_array: bool },
    Setup { tol: Option<f64>, start: f64, stop: Option<f64> },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get { ty: Ty, vrs: Vec<VrPick>, null_vr: bool, null_value: bool },
    Set { ty: Ty, vrs: Vec<(VrPick, ValPick)>, null_vr: bool, null_value: bool },
    Step { t: TimePick, h: f64 },
    GetState { slot: usize, reuse: bool, null: bool },
    SetState(StatePick),
    FreeState(StatePick),
    Serialize { slot: usize, corrupt: Corrupt },
    Unsupported(usize),
    Status { which: usize, kind: i32, null_value: bool },
    Bad { handle: BadHandle, call: usize },
    Reinstantiate,
}

const SLOTS: usize = 4;
const REAL_SPECIALS: [f64; 14] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN,
    5e-324,
    1e-300,
    1.0,
    -1.0,
    1e6,
];
const INT_SPECIALS: [i32; 13] = [0, 1, 2, 3, 4, 5, 6, 7, -1, i32::MIN, i32::MAX, 8, 100];
const CATEGORIES: [&str; 7] =
    ["logStatusWarning", "logStatusError", "logStatusFatal", "logEvents", "logCalls", "logAll", "noSuchCategory"];
const UNSUPPORTED: usize = 14;
const BAD_CALLS: usize = 10;

fn ty() -> impl Strategy<Value = Ty> {
    prop_oneof![6 => Just(Ty::Real), 2 => Just(Ty::Integer), 2 => Just(Ty::Boolean), 1 => Just(Ty::String)]
}

fn vr_pick() -> impl Strategy<Value = VrPick> {
    prop_oneof![
        12 => any::<usize>().prop_map(VrPick::OfType),
        1 => any::<usize>().prop_map(VrPick::Any),
        1 => any::<u32>().prop_map(VrPick::Unknown),
    ]
}

fn val_pick() -> impl Strategy<Value = ValPick> {
    prop_oneof![
        8 => (-0.05f64..0.05).prop_map(ValPick::Near),
        3 => any::<usize>().prop_map(ValPick::Special),
        1 => any::<u64>().prop_map(ValPick::Bits),
    ]
}

fn step_size(huge_weight: u32) -> impl Strategy<Value = f64> {
    prop_oneof![
        16 => Just(1e-3),
        2 => Just(1e-4),
        2 => Just(2.5e-3),
        1 => Just(0.01),
        1 => Just(0.1),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(-1e-3),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(5e-324),
        1 => Just(1e-300),
        // Huge steps cost the controller its 1e6-substep cap (~0.3 s).
        huge_weight => prop_oneof![Just(1e300), Just(f64::MAX), Just(1e30)],
    ]
}

fn time_pick() -> impl Strategy<Value = TimePick> {
    prop_oneof![
        12 => Just(TimePick::Current),
        2 => Just(TimePick::Rounded),
        1 => Just(TimePick::Ahead),
        1 => Just(TimePick::Behind),
        1 => Just(TimePick::Nan),
        1 => Just(TimePick::Inf),
    ]
}

fn state_pick() -> impl Strategy<Value = StatePick> {
    prop_oneof![6 => (0..SLOTS).prop_map(StatePick::Slot), 1 => Just(StatePick::Null), 1 => Just(StatePick::Garbage)]
}

fn maybe_time() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => Just(0.0),
        1 => Just(1.5),
        1 => Just(-1.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(1e300),
    ]
}

fn op(huge_weight: u32) -> impl Strategy<Value = Op> {
    let rare = any::<bool>().prop_map(|b| b); // a coin for NULL flags, weighted below
    let null = prop_oneof![15 => Just(false), 1 => Just(true)];
    prop_oneof![
        1 => (
            any::<bool>(),
            prop::collection::vec(0..CATEGORIES.len() + 1, 0..3),
            prop_oneof![9 => Just(false), 1 => Just(true)],
        )
            .prop_map(|(on, cats, null_array)| Op::DebugLogging { on, cats, null_array }),
        2 => (
            prop::option::weighted(0.2, prop_oneof![Just(1e-6), Just(-1.0), Just(f64::NAN)]),
            maybe_time(),
            prop::option::weighted(0.3, prop_oneof![Just(1.0), Just(100.0), Just(-5.0), Just(f64::NAN), Just(0.0)]),
        )
            .prop_map(|(tol, start, stop)| {
                let stop = stop.map(|s| if s.is_finite() && s > 0.0 { start + s } else { s });
                Op::Setup { tol, start, stop }
            }),
        4 => Just(Op::EnterInit),
        4 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        4 => (ty(), prop::collection::vec(vr_pick(), 0..6), null.clone(), null.clone())
            .prop_map(|(ty, vrs, null_vr, null_value)| Op::Get { ty, vrs, null_vr, null_value }),
        8 => (ty(), prop::collection::vec((vr_pick(), val_pick()), 0..5), null.clone(), null.clone())
            .prop_map(|(ty, vrs, null_vr, null_value)| Op::Set { ty, vrs, null_vr, null_value }),
        10 => (time_pick(), step_size(huge_weight)).prop_map(|(t, h)| Op::Step { t, h }),
        2 => (0..SLOTS, any::<bool>(), null.clone()).prop_map(|(slot, reuse, null)| Op::GetState { slot, reuse, null }),
        2 => state_pick().prop_map(Op::SetState),
        1 => state_pick().prop_map(Op::FreeState),
        1 => (0..SLOTS, prop_oneof![
                6 => Just(Corrupt::Intact),
                1 => any::<usize>().prop_map(Corrupt::Truncate),
                2 => (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Corrupt::Flip(i, b)),
                1 => Just(Corrupt::WrongSize),
            ]).prop_map(|(slot, corrupt)| Op::Serialize { slot, corrupt }),
        1 => (0..UNSUPPORTED).prop_map(Op::Unsupported),
        1 => (0usize..5, prop_oneof![4 => 0i32..4, 1 => any::<i32>()], null.clone())
            .prop_map(|(which, kind, null_value)| Op::Status { which, kind, null_value }),
        1 => (
            prop_oneof![Just(BadHandle::Null), Just(BadHandle::Stale), any::<usize>().prop_map(BadHandle::Garbage)],
            0..BAD_CALLS,
        )
            .prop_map(|(handle, call)| Op::Bad { handle, call }),
        1 => rare.prop_filter_map("rare", |b| b.then_some(Op::Reinstantiate)),
    ]
}

/// What the oracle expects of a saved FMU state.
#[derive(Debug, Clone)]
struct Snapshot {
    st: St,
    time: f64,
    start: f64,
    known: Vec<f64>,
}

/// The oracle: FMI state, time, and the value of every parameter and
/// input (indexed by value reference; NaN for computed variables).
struct Oracle {
    st: St,
    time: f64,
    start: f64,
    known: Vec<f64>,
    slots: [Option<(fmi2FMUstate, Snapshot)>; SLOTS],
}

fn is_known(v: &Variable) -> bool {
    matches!(v.causality, Causality::Parameter | Causality::Input)
}

/// A variable's start value as a number (0 without one).
fn start_of(v: &Variable) -> f64 {
    v.start.as_ref().and_then(Start::as_f64).unwrap_or(0.0)
}

impl Oracle {
    fn new(fmu: &Fmu) -> Oracle {
        let known = fmu.table.iter().map(|v| if is_known(v) { start_of(v) } else { f64::NAN }).collect();
        Oracle { st: St::Instantiated, time: 0.0, start: 0.0, known, slots: Default::default() }
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot { st: self.st, time: self.time, start: self.start, known: self.known.clone() }
    }
}

/// FMI 2.0 section 4.2.4 for a synchronous co-simulation slave, by the
/// letters of `St::letter` (as in fmi_export.rs's table).
fn allowed(function: &str, st: St) -> bool {
    let letters = match function {
        "fmi2SetDebugLogging"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => "INSTE",
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => "I",
        "fmi2ExitInitializationMode" => "N",
        "fmi2Terminate" | "fmi2DoStep" => "S",
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => "NSTE",
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => "INS",
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => "ST",
        _ => "",
    };
    letters.contains(st.letter())
}

fn readable(st: St) -> bool {
    allowed("fmi2GetReal", st)
}

/// Every value of the instance, by value reference (None if a getter fails,
/// as it may in Initialization Mode when the model's start-up fails).
fn read_all(fmu: &Fmu, c: fmi2Component) -> Option<Vec<f64>> {
    let f = fmu.c();
    let mut all = vec![f64::NAN; fmu.table.len()];
    for ty in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
        let vrs = fmu.vars_of(ty);
        let n = vrs.len();
        let s = unsafe {
            match ty {
                BaseType::Real => {
                    let mut v = vec![0.0; n];
                    let s = f.fmi2GetReal(c, vrs.as_ptr(), n, v.as_mut_ptr());
                    vrs.iter().zip(v).for_each(|(&vr, x)| all[vr as usize] = x);
                    s
                }
                BaseType::Integer => {
                    let mut v = vec![0; n];
                    let s = f.fmi2GetInteger(c, vrs.as_ptr(), n, v.as_mut_ptr());
                    vrs.iter().zip(v).for_each(|(&vr, x)| all[vr as usize] = x as f64);
                    s
                }
                BaseType::Boolean => {
                    let mut v = vec![0; n];
                    let s = f.fmi2GetBoolean(c, vrs.as_ptr(), n, v.as_mut_ptr());
                    vrs.iter().zip(v).for_each(|(&vr, x)| all[vr as usize] = (x != 0) as i32 as f64);
                    s
                }
                other => unreachable!("read_all reads no {other:?} variables"),
            }
        };
        if s != OK {
            return None;
        }
    }
    Some(all)
}

fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0 && a.is_sign_negative() == b.is_sign_negative())
}

/// Counts for the summary of the long run.
#[derive(Debug, Default, Clone)]
struct Stats {
    sequences: u64,
    calls: u64,
    ok: u64,
    error: u64,
    discard: u64,
    steps_ok: u64,
    reached_step: u64,
    reached_error: u64,
    corrupt_accepted: u64,
}

struct Ctx<'a> {
    fmu: &'a Fmu,
    env: &'a LogEnv,
    c: fmi2Component,
    o: Oracle,
    stale: Vec<fmi2Component>,
    stats: Stats,
    /// Log records an op already took from the environment.
    pending: Vec<LogRecord>,
}

/// The vr a pick names for a call of type `ty`.
fn resolve(fmu: &Fmu, ty: Ty, pick: &VrPick) -> u32 {
    let n = fmu.table.len();
    match *pick {
        VrPick::OfType(i) => {
            let of = match ty {
                Ty::Real => fmu.vars_of(BaseType::Real),
                Ty::Integer => fmu.vars_of(BaseType::Integer),
                Ty::Boolean => fmu.vars_of(BaseType::Boolean),
                Ty::String => vec![],
            };
            if of.is_empty() {
                (i % n) as u32
            } else {
                of[i % of.len()]
            }
        }
        VrPick::Any(i) => (i % n) as u32,
        VrPick::Unknown(u) if u % 7 == 0 => u32::MAX,
        VrPick::Unknown(u) => n as u32 + u % 1000,
    }
}

fn real_value(v: Option<&Variable>, pick: &ValPick) -> f64 {
    match *pick {
        ValPick::Near(x) => {
            let start = v.map_or(0.0, start_of);
            start * (1.0 + x) + x
        }
        ValPick::Special(i) => REAL_SPECIALS[i % REAL_SPECIALS.len()],
        ValPick::Bits(b) => f64::from_bits(b),
    }
}

fn int_value(v: Option<&Variable>, pick: &ValPick) -> i32 {
    match *pick {
        ValPick::Near(x) => (v.map_or(0.0, start_of) as i32).saturating_add((x * 40.0) as i32),
        ValPick::Special(i) => INT_SPECIALS[i % INT_SPECIALS.len()],
        ValPick::Bits(b) => b as i32,
    }
}

fn bool_value(v: Option<&Variable>, pick: &ValPick) -> i32 {
    match *pick {
        ValPick::Near(x) => (v.map_or(0.0, start_of) != 0.0) as i32 ^ (x > 0.03) as i32,
        ValPick::Special(i) => [0, 1, 2, -1][i % 4],
        ValPick::Bits(b) => b as i32,
    }
}

fn settable(v: &Variable, st: St) -> bool {
    match st {
        St::Instantiated => v.settable_before_init(),
        St::Init => v.settable_before_init(),
        St::Step => v.settable_during_run(),
        _ => false,
    }
}

fn fail(msg: String) -> TestCaseError {
    TestCaseError::fail(msg)
}

macro_rules! check {
    ($cond:expr, $($arg:tt)*) => {
        if !$cond {
            return Err(fail(format!($($arg)*)));
        }
    };
}

impl Ctx<'_> {
    fn kind(&self) -> &'static str {
        self.fmu.kind.name()
    }

    /// Run one op; returns (function name, status) of its main call, with
    /// the oracle updated for what the call did.
    unsafe fn exec(&mut self, op: &Op) -> Result<(&'static str, fmi2Status), TestCaseError> {
        unsafe {
            let c = self.c;
            let fmu = self.fmu;
            let f = fmu.c();
            let st = self.o.st;
            // SAFETY: `c` is this sequence's live instance of `fmu`, or a handle
            // the FMU must refuse; every pointer passed is NULL or valid.
            Ok(match op {
                Op::DebugLogging { on, cats, null_array } => {
                    let owned: Vec<Option<std::ffi::CString>> =
                        cats.iter().map(|&i| CATEGORIES.get(i).map(|s| cstr(s))).collect();
                    let ptrs: Vec<*const c_char> =
                        owned.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
                    let p = if *null_array { null() } else { ptrs.as_ptr() };
                    ("fmi2SetDebugLogging", f.fmi2SetDebugLogging(c, *on as fmi2Boolean, ptrs.len(), p))
                }
                Op::Setup { tol, start, stop } => {
                    let s = f.fmi2SetupExperiment(
                        c,
                        tol.is_some() as i32,
                        tol.unwrap_or(0.0),
                        *start,
                        stop.is_some() as i32,
                        stop.unwrap_or(0.0),
                    );
                    if s == OK {
                        self.o.start = *start;
                        self.o.time = *start;
                    }
                    ("fmi2SetupExperiment", s)
                }
                Op::EnterInit => {
                    let s = f.fmi2EnterInitializationMode(c);
                    if s == OK {
                        self.o.st = St::Init;
                    }
                    ("fmi2EnterInitializationMode", s)
                }
                Op::ExitInit => {
                    let s = f.fmi2ExitInitializationMode(c);
                    if s == OK {
                        self.o.st = St::Step;
                        self.o.time = self.o.start;
                    }
                    ("fmi2ExitInitializationMode", s)
                }
                Op::Terminate => {
                    let s = f.fmi2Terminate(c);
                    if s == OK {
                        self.o.st = St::Terminated;
                    }
                    ("fmi2Terminate", s)
                }
                Op::Reset => {
                    let s = f.fmi2Reset(c);
                    if s == OK {
                        let slots = std::mem::take(&mut self.o.slots);
                        self.o = Oracle::new(fmu);
                        self.o.slots = slots; // FMU states survive a reset
                    }
                    ("fmi2Reset", s)
                }
                Op::Get { ty, vrs, null_vr, null_value } => {
                    let vr: Vec<u32> = vrs.iter().map(|p| resolve(fmu, *ty, p)).collect();
                    let n = vr.len();
                    let vp = if *null_vr { null() } else { vr.as_ptr() };
                    let (name, s) = match ty {
                        Ty::Real => {
                            let mut v = vec![0.0; n];
                            let p = if *null_value { null_mut() } else { v.as_mut_ptr() };
                            ("fmi2GetReal", f.fmi2GetReal(c, vp, n, p))
                        }
                        Ty::Integer => {
                            let mut v = vec![0; n];
                            let p = if *null_value { null_mut() } else { v.as_mut_ptr() };
                            ("fmi2GetInteger", f.fmi2GetInteger(c, vp, n, p))
                        }
                        Ty::Boolean => {
                            let mut v = vec![0; n];
                            let p = if *null_value { null_mut() } else { v.as_mut_ptr() };
                            ("fmi2GetBoolean", f.fmi2GetBoolean(c, vp, n, p))
                        }
                        Ty::String => {
                            let mut v: Vec<fmi2String> = vec![null(); n];
                            let p = if *null_value { null_mut() } else { v.as_mut_ptr() };
                            ("fmi2GetString", f.fmi2GetString(c, vp, n, p))
                        }
                    };
                    let legal = allowed(name, st)
                        && (n == 0 || (!null_vr && !null_value))
                        && vr.iter().all(|&r| fmu.table.get(r).is_some_and(|v| ty_of(v) == *ty));
                    if legal && s != OK {
                        let log = self.env.take();
                        let init_failed =
                            st == St::Init && errors(&log).iter().all(|m| m.contains("initialization failed"));
                        check!(init_failed, "{}: legal {name} of {vr:?} in {st:?} refused: {log:?}", self.kind());
                        self.stash(log);
                    }
                    (name, s)
                }
                Op::Set { ty, vrs, null_vr, null_value } => {
                    let vr: Vec<u32> = vrs.iter().map(|(p, _)| resolve(fmu, *ty, p)).collect();
                    let vars: Vec<Option<&Variable>> = vr.iter().map(|&r| fmu.table.get(r)).collect();
                    let n = vr.len();
                    let vp = if *null_vr { null() } else { vr.as_ptr() };
                    // What the FMU should store for each value, if accepted.
                    let (name, s, stored): (&str, fmi2Status, Vec<f64>) = match ty {
                        Ty::Real => {
                            let v: Vec<f64> = vrs.iter().zip(&vars).map(|((_, x), var)| real_value(*var, x)).collect();
                            let p = if *null_value { null() } else { v.as_ptr() };
                            ("fmi2SetReal", f.fmi2SetReal(c, vp, n, p), v)
                        }
                        Ty::Integer => {
                            let v: Vec<i32> = vrs.iter().zip(&vars).map(|((_, x), var)| int_value(*var, x)).collect();
                            let p = if *null_value { null() } else { v.as_ptr() };
                            ("fmi2SetInteger", f.fmi2SetInteger(c, vp, n, p), v.iter().map(|&i| i as f64).collect())
                        }
                        Ty::Boolean => {
                            let v: Vec<i32> = vrs.iter().zip(&vars).map(|((_, x), var)| bool_value(*var, x)).collect();
                            let p = if *null_value { null() } else { v.as_ptr() };
                            (
                                "fmi2SetBoolean",
                                f.fmi2SetBoolean(c, vp, n, p),
                                v.iter().map(|&b| (b != 0) as i32 as f64).collect(),
                            )
                        }
                        Ty::String => {
                            let strings: Vec<fmi2String> = vec![c"x".as_ptr(); n];
                            let p = if *null_value { null() } else { strings.as_ptr() };
                            ("fmi2SetString", f.fmi2SetString(c, vp, n, p), vec![])
                        }
                    };
                    let legal = allowed(name, st)
                        && (n == 0 || (!null_vr && !null_value && *ty != Ty::String))
                        && vars.iter().zip(&stored).all(|(v, &x)| {
                            v.is_some_and(|v| {
                                ty_of(v) == *ty
                                    && settable(v, st)
                                    && x.is_finite()
                                    && v.min.is_none_or(|m| x >= m)
                                    && v.max.is_none_or(|m| x <= m)
                            })
                        });
                    if legal {
                        check!(
                            s == OK,
                            "{}: legal {name} {vr:?} = {stored:?} in {st:?} refused: {:?}",
                            self.kind(),
                            self.env.take()
                        );
                    }
                    if s == OK {
                        for (&r, &x) in vr.iter().zip(&stored) {
                            self.o.known[r as usize] = x;
                        }
                    }
                    (name, s)
                }
                Op::Step { t, h } => {
                    let now = self.o.time;
                    let t = match t {
                        TimePick::Current => now,
                        TimePick::Rounded => now + now.abs() * 4.0 * f64::EPSILON,
                        TimePick::Ahead => now + 0.5,
                        TimePick::Behind => now - 0.5,
                        TimePick::Nan => f64::NAN,
                        TimePick::Inf => f64::INFINITY,
                    };
                    let s = f.fmi2DoStep(c, t, *h, 1);
                    if st == St::Step {
                        if s == OK {
                            self.o.time = t + h;
                            self.stats.steps_ok += 1;
                        } else if last_time(fmu, c).is_none() {
                            // The model failed the step: the Error state.
                            self.o.st = St::Error;
                        }
                    }
                    ("fmi2DoStep", s)
                }
                Op::GetState { slot, reuse, null } => {
                    let existing = self.o.slots[*slot].as_ref().map(|(h, _)| *h);
                    let mut handle: fmi2FMUstate = if *reuse { existing.unwrap_or(null_mut()) } else { null_mut() };
                    let p = if *null { null_mut() } else { &mut handle as *mut fmi2FMUstate };
                    let s = f.fmi2GetFMUstate(c, p);
                    if s == OK {
                        if !reuse {
                            if let Some(old) = existing {
                                free_state(fmu, c, old);
                            }
                        }
                        self.o.slots[*slot] = Some((handle, self.o.snapshot()));
                    }
                    ("fmi2GetFMUstate", s)
                }
                Op::SetState(pick) => {
                    let (handle, snap) = self.pick(pick);
                    let s = f.fmi2SetFMUstate(c, handle);
                    if s == OK {
                        let snap =
                            snap.ok_or_else(|| fail(format!("{}: SetFMUstate accepted {handle:?}", self.kind())))?;
                        self.o.st = snap.st;
                        self.o.time = snap.time;
                        self.o.start = snap.start;
                        self.o.known = snap.known;
                    }
                    ("fmi2SetFMUstate", s)
                }
                Op::FreeState(pick) => {
                    let (mut handle, _) = self.pick(pick);
                    let s = f.fmi2FreeFMUstate(c, &mut handle);
                    if s == OK {
                        check!(handle.is_null(), "{}: FreeFMUstate left the handle", self.kind());
                        if let StatePick::Slot(i) = pick {
                            self.o.slots[*i] = None;
                        }
                    }
                    ("fmi2FreeFMUstate", s)
                }
                Op::Serialize { slot, corrupt } => self.serialize(*slot, corrupt)?,
                Op::Unsupported(i) => unsupported(f, c, *i),
                Op::Status { which, kind, null_value } => {
                    let k = *kind as fmi2StatusKind;
                    let (name, s) = match which {
                        0 => {
                            let mut v = 0;
                            ("fmi2GetStatus", f.fmi2GetStatus(c, k, if *null_value { null_mut() } else { &mut v }))
                        }
                        1 => {
                            let mut v = 0.0;
                            let s = f.fmi2GetRealStatus(c, k, if *null_value { null_mut() } else { &mut v });
                            if s == OK && k == fmi2StatusKind_fmi2LastSuccessfulTime {
                                check!(
                                    same_bits(v, self.o.time),
                                    "{}: LastSuccessfulTime {v} != {}",
                                    self.kind(),
                                    self.o.time
                                );
                            }
                            ("fmi2GetRealStatus", s)
                        }
                        2 => {
                            let mut v = 0;
                            (
                                "fmi2GetIntegerStatus",
                                f.fmi2GetIntegerStatus(c, k, if *null_value { null_mut() } else { &mut v }),
                            )
                        }
                        3 => {
                            let mut v = 0;
                            (
                                "fmi2GetBooleanStatus",
                                f.fmi2GetBooleanStatus(c, k, if *null_value { null_mut() } else { &mut v }),
                            )
                        }
                        _ => {
                            let mut v: fmi2String = null();
                            (
                                "fmi2GetStringStatus",
                                f.fmi2GetStringStatus(c, k, if *null_value { null_mut() } else { &mut v }),
                            )
                        }
                    };
                    (name, s)
                }
                Op::Bad { handle, call } => {
                    let h = match handle {
                        BadHandle::Null => null_mut(),
                        BadHandle::Stale => match self.stale.last() {
                            Some(&h) => h,
                            None => {
                                let h = ready(fmu, self.env);
                                f.fmi2FreeInstance(h);
                                self.env.take();
                                self.stale.push(h);
                                h
                            }
                        },
                        // Never 16-aligned past 0x1000 with a live generation:
                        // odd, or below the handle base.
                        BadHandle::Garbage(g) => (if g % 2 == 0 { g % 0x1000 } else { *g | 1 }) as fmi2Component,
                    };
                    let s = bad_call(f, h, *call);
                    check!(s == ERROR, "{}: bad handle {h:?}, call {call}: status {s}", self.kind());
                    let log = self.env.take();
                    check!(log.is_empty(), "{}: a bad handle logged {log:?}", self.kind());
                    ("(bad handle)", OK)
                }
                Op::Reinstantiate => {
                    f.fmi2FreeInstance(c);
                    self.stale.push(c);
                    self.env.take();
                    self.c = ready(fmu, self.env);
                    self.o = Oracle::new(fmu);
                    ("fmi2Instantiate", OK)
                }
            })
        }
    }

    fn pick(&self, pick: &StatePick) -> (fmi2FMUstate, Option<Snapshot>) {
        match pick {
            StatePick::Slot(i) => match &self.o.slots[*i] {
                Some((h, snap)) => (*h, Some(snap.clone())),
                None => (0x7777_0001usize as fmi2FMUstate, None),
            },
            StatePick::Null => (null_mut(), None),
            StatePick::Garbage => (0xdead_beefusize as fmi2FMUstate, None),
        }
    }

    unsafe fn serialize(
        &mut self,
        slot: usize,
        corrupt: &Corrupt,
    ) -> Result<(&'static str, fmi2Status), TestCaseError> {
        unsafe {
            let c = self.c;
            let f = self.fmu.c();
            let Some((handle, snap)) = self.o.slots[slot].clone() else {
                let mut size = 0usize;
                return Ok((
                    "fmi2SerializedFMUstateSize",
                    f.fmi2SerializedFMUstateSize(c, 0x7777_0001usize as fmi2FMUstate, &mut size),
                ));
            };
            let mut size = 0usize;
            let s = f.fmi2SerializedFMUstateSize(c, handle, &mut size);
            if s != OK {
                return Ok(("fmi2SerializedFMUstateSize", s));
            }
            let mut bytes = vec![0 as fmi2Byte; size];
            let claimed = if matches!(corrupt, Corrupt::WrongSize) { size + 1 } else { size };
            if matches!(corrupt, Corrupt::WrongSize) {
                bytes.push(0);
            }
            let s = f.fmi2SerializeFMUstate(c, handle, bytes.as_mut_ptr(), claimed);
            if s != OK {
                check!(
                    matches!(corrupt, Corrupt::WrongSize),
                    "{}: SerializeFMUstate refused: {:?}",
                    self.kind(),
                    self.env.take()
                );
                return Ok(("fmi2SerializeFMUstate", s));
            }
            // Serialization has no side effect on the instance; log cleanly.
            let log = self.env.take();
            check!(errors(&log).is_empty(), "{}: {log:?}", self.kind());
            let mut data = bytes.clone();
            match corrupt {
                Corrupt::Truncate(n) => data.truncate(n % size.max(1)),
                Corrupt::Flip(i, b) => {
                    let i = i % size.max(1);
                    data[i] ^= (*b).max(1) as fmi2Byte;
                }
                _ => {}
            }
            let mut restored: fmi2FMUstate = null_mut();
            let s = f.fmi2DeSerializeFMUstate(c, data.as_ptr(), data.len(), &mut restored);
            if s == OK {
                if matches!(corrupt, Corrupt::Intact) {
                    // Into a free slot, with the source's expectations.
                    match self.o.slots.iter().position(|s| s.is_none()) {
                        Some(free) => self.o.slots[free] = Some((restored, snap)),
                        None => free_state(self.fmu, c, restored),
                    }
                } else {
                    // A flipped digit can still parse: a different, valid state
                    // the oracle knows nothing of. Counted, and freed.
                    self.stats.corrupt_accepted += 1;
                    free_state(self.fmu, c, restored);
                }
            } else {
                check!(restored.is_null(), "{}: a refused deserialization returned a handle", self.kind());
                check!(
                    !matches!(corrupt, Corrupt::Intact),
                    "{}: own bytes refused: {:?}",
                    self.kind(),
                    self.env.take()
                );
            }
            Ok(("fmi2DeSerializeFMUstate", s))
        }
    }

    /// Log records already examined by an op, for the common checks.
    fn stash(&mut self, log: Vec<LogRecord>) {
        self.pending.extend(log);
    }
}

fn ty_of(v: &Variable) -> Ty {
    match v.ty {
        BaseType::Real => Ty::Real,
        BaseType::Integer | BaseType::Enumeration => Ty::Integer,
        BaseType::Boolean => Ty::Boolean,
        BaseType::String => Ty::String,
    }
}

unsafe fn unsupported(f: &Fmi2Binding, c: fmi2Component, i: usize) -> (&'static str, fmi2Status) {
    unsafe {
        match i {
            0 => (
                "fmi2GetDirectionalDerivative",
                f.fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()),
            ),
            1 => ("fmi2SetRealInputDerivatives", f.fmi2SetRealInputDerivatives(c, null(), 0, null(), null())),
            2 => ("fmi2GetRealOutputDerivatives", f.fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut())),
            3 => ("fmi2CancelStep", f.fmi2CancelStep(c)),
            4 => ("fmi2EnterEventMode", f.fmi2EnterEventMode(c)),
            5 => ("fmi2NewDiscreteStates", f.fmi2NewDiscreteStates(c, null_mut())),
            6 => ("fmi2EnterContinuousTimeMode", f.fmi2EnterContinuousTimeMode(c)),
            7 => ("fmi2CompletedIntegratorStep", f.fmi2CompletedIntegratorStep(c, 1, null_mut(), null_mut())),
            8 => ("fmi2SetTime", f.fmi2SetTime(c, 0.0)),
            9 => ("fmi2SetContinuousStates", f.fmi2SetContinuousStates(c, null(), 0)),
            10 => ("fmi2GetDerivatives", f.fmi2GetDerivatives(c, null_mut(), 0)),
            11 => ("fmi2GetEventIndicators", f.fmi2GetEventIndicators(c, null_mut(), 0)),
            12 => ("fmi2GetContinuousStates", f.fmi2GetContinuousStates(c, null_mut(), 0)),
            _ => ("fmi2GetNominalsOfContinuousStates", f.fmi2GetNominalsOfContinuousStates(c, null_mut(), 0)),
        }
    }
}

unsafe fn bad_call(f: &Fmi2Binding, h: fmi2Component, i: usize) -> fmi2Status {
    unsafe {
        let vr = 0u32;
        let mut x = 0.0;
        match i {
            0 => f.fmi2DoStep(h, 0.0, 1e-3, 1),
            1 => f.fmi2GetReal(h, &vr, 1, &mut x),
            2 => f.fmi2SetReal(h, &vr, 1, &x),
            3 => f.fmi2Reset(h),
            4 => {
                f.fmi2FreeInstance(h);
                ERROR
            }
            5 => {
                let mut s: fmi2FMUstate = null_mut();
                f.fmi2GetFMUstate(h, &mut s)
            }
            6 => f.fmi2Terminate(h),
            7 => f.fmi2SetDebugLogging(h, 1, 0, null()),
            8 => f.fmi2GetRealStatus(h, fmi2StatusKind_fmi2LastSuccessfulTime, &mut x),
            _ => f.fmi2EnterInitializationMode(h),
        }
    }
}

/// The values after a fresh, legal run: instantiate, initialize, 3 steps.
fn fresh_run(fmu: &Fmu, c: fmi2Component) -> Vec<f64> {
    let f = fmu.c();
    unsafe {
        assert_eq!(f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(f.fmi2EnterInitializationMode(c), OK);
        assert_eq!(f.fmi2ExitInitializationMode(c), OK);
        for k in 0..3 {
            assert_eq!(f.fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1), OK);
        }
    }
    read_all(fmu, c).expect("readable after steps")
}

fn run_sequence(fmu: &Fmu, reference: &[f64], ops: &[Op], stats: &mut Stats) -> Result<(), TestCaseError> {
    let env = LogEnv::new(None);
    let c = ready(fmu, &env);
    env.take();
    let mut ctx =
        Ctx { fmu, env: &env, c, o: Oracle::new(fmu), stale: vec![], stats: Stats::default(), pending: vec![] };
    let result = ctx.run(ops, reference);
    unsafe { fmu.c().fmi2FreeInstance(ctx.c) };
    ctx.stats.sequences = 1;
    stats.add(&ctx.stats);
    result
}

impl Stats {
    fn add(&mut self, o: &Stats) {
        self.sequences += o.sequences;
        self.calls += o.calls;
        self.ok += o.ok;
        self.error += o.error;
        self.discard += o.discard;
        self.steps_ok += o.steps_ok;
        self.reached_step += o.reached_step;
        self.reached_error += o.reached_error;
        self.corrupt_accepted += o.corrupt_accepted;
    }
}

impl Ctx<'_> {
    fn run(&mut self, ops: &[Op], reference: &[f64]) -> Result<(), TestCaseError> {
        let kind = self.kind();
        let (mut saw_step, mut saw_error) = (false, false);
        for (k, op) in ops.iter().enumerate() {
            let st = self.o.st;
            let before = if readable(st) { read_all(self.fmu, self.c) } else { None };
            self.env.take();
            let (name, s) = unsafe { self.exec(op)? };
            let mut log = std::mem::take(&mut self.pending);
            log.extend(self.env.take());
            let at = format!("{kind}: op {k} {op:?} in {st:?}");
            self.stats.calls += 1;
            match s {
                OK => self.stats.ok += 1,
                DISCARD => self.stats.discard += 1,
                _ => self.stats.error += 1,
            }
            check!(s != FATAL, "{at}: fmi2Fatal (a panic inside the FMU): {log:?}");
            check!(matches!(s, OK | ERROR | DISCARD), "{at}: status {s}: {log:?}");
            check!(log.iter().all(|r| r.env == self.env.env_ptr()), "{at}: a line for another environment: {log:?}");
            let errs = errors(&log);
            match s {
                OK => check!(errs.is_empty(), "{at}: fmi2OK with error lines {errs:?}"),
                DISCARD => check!(name.ends_with("Status"), "{at}: fmi2Discard from {name}"),
                _ => check!(!errs.is_empty(), "{at}: {name} answered fmi2Error without a line"),
            }
            if name.starts_with("fmi2") && name != "fmi2Instantiate" && !allowed(name, st) {
                check!(s == ERROR, "{at}: {name} is not allowed in {st:?} but answered {s}");
                check!(errs.len() == 1 && errs[0].starts_with(name), "{at}: one line naming {name}, got {errs:?}");
                check!(self.o.st == st, "{at}: oracle moved on a refused call");
            }
            // The state the oracle expects: probe what tells it cheaply.
            let probe_time = last_time(self.fmu, self.c);
            self.env.take();
            match self.o.st {
                St::Step | St::Terminated => {
                    let t = probe_time
                        .ok_or_else(|| fail(format!("{at}: expected {:?}, but no step status", self.o.st)))?;
                    check!(same_bits(t, self.o.time), "{at}: time {t:?}, expected {:?}", self.o.time);
                }
                other => check!(probe_time.is_none(), "{at}: expected {other:?}, but the step status answers"),
            }
            saw_step |= self.o.st == St::Step;
            saw_error |= self.o.st == St::Error;
            // Values: parameters and inputs as the oracle says; nothing
            // changed by a refused call.
            if readable(self.o.st) {
                if let Some(now) = read_all(self.fmu, self.c) {
                    for v in self.fmu.table.iter().filter(|v| is_known(v)) {
                        let (got, want) = (now[v.vr as usize], self.o.known[v.vr as usize]);
                        check!(same_bits(got, want), "{at}: `{}` = {got:?}, expected {want:?}", v.name);
                    }
                    if let Some(before) = before.filter(|_| s != OK && self.o.st == st && st != St::Init) {
                        let changed =
                            self.fmu.table.iter().find(|v| !same_bits(before[v.vr as usize], now[v.vr as usize]));
                        check!(
                            changed.is_none(),
                            "{at}: a refused call changed `{}`",
                            changed.map_or("", |v| v.name.as_str())
                        );
                    }
                }
                self.env.take();
            }
        }
        self.stats.reached_step += saw_step as u64;
        self.stats.reached_error += saw_error as u64;
        // Still usable: reset, and a legal run matches a new instance's.
        let s = unsafe { self.fmu.c().fmi2Reset(self.c) };
        check!(s == OK, "{kind}: fmi2Reset after the sequence: {:?}", self.env.take());
        let after = fresh_run(self.fmu, self.c);
        let differs = self.fmu.table.iter().find(|v| !same_bits(after[v.vr as usize], reference[v.vr as usize]));
        check!(
            differs.is_none(),
            "{kind}: after reset, `{}` differs from a new instance's",
            differs.map_or("", |v| v.name.as_str())
        );
        Ok(())
    }
}

/// Sequences of single calls and bursts of legal steps, half of them
/// starting with the legal way into Step Complete, so that random calls
/// also meet an instance that has been running for a while.
fn sequences(huge_weight: u32, max_len: usize) -> impl Strategy<Value = Vec<Op>> {
    let burst = (1usize..30).prop_map(|n| vec![Op::Step { t: TimePick::Current, h: 1e-3 }; n]);
    let chunk = prop_oneof![12 => op(huge_weight).prop_map(|o| vec![o]), 1 => burst];
    (any::<bool>(), prop::collection::vec(chunk, 1..max_len)).prop_map(|(prefix, chunks)| {
        let start = if prefix { vec![Op::EnterInit, Op::ExitInit] } else { vec![] };
        start.into_iter().chain(chunks.into_iter().flatten()).collect()
    })
}

/// Fuzz one FMU with `cases` sequences; returns the counts, or the
/// shrunk failing sequence.
fn fuzz(fmu: &Fmu, cases: u32, huge_weight: u32, max_len: usize) -> (Stats, Option<String>) {
    let reference = {
        let env = LogEnv::new(None);
        let c = ready(fmu, &env);
        let r = fresh_run(fmu, c);
        unsafe { fmu.c().fmi2FreeInstance(c) };
        r
    };
    let config = Config { cases, failure_persistence: None, max_shrink_iters: 2000, ..Config::default() };
    let (mut runner, seed) = crate::seeded_runner(config);
    let stats = std::cell::RefCell::new(Stats::default());
    let result = runner
        .run(&sequences(huge_weight, max_len), |ops| run_sequence(fmu, &reference, &ops, &mut stats.borrow_mut()));
    let failure = match result {
        Ok(()) => None,
        Err(TestError::Fail(why, ops)) => Some(format!("FUZZ_SEED={seed}: {why}\nminimal sequence: {ops:#?}")),
        Err(e) => Some(format!("FUZZ_SEED={seed}: {e}")),
    };
    (stats.into_inner(), failure)
}

fn cases_from_env(var: &str, default: u32) -> u32 {
    std::env::var(var).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// The CI run: a few dozen sequences per FMU, a few seconds in all.
#[test]
fn random_call_sequences_keep_every_invariant() {
    let cases = cases_from_env("FUZZ_CI_CASES", 40);
    for fmu in Fmu::all() {
        let (stats, failure) = fuzz(&fmu, cases, 1, 30);
        assert!(failure.is_none(), "{}: {}", fmu.kind.name(), failure.unwrap());
        assert!(stats.sequences as u32 >= cases, "{stats:?}");
        // The sequences do reach the interesting states.
        assert!(stats.reached_step > 0 && stats.steps_ok > 0, "{}: {stats:?}", fmu.kind.name());
    }
}

/// The long run: FUZZ_CASES sequences per FMU (default 5000), summary printed.
#[test]
#[ignore = "long: run with --release --ignored --nocapture"]
fn many_random_call_sequences() {
    let cases = cases_from_env("FUZZ_CASES", 5000);
    let mut failures = 0;
    for fmu in Fmu::all() {
        let start = std::time::Instant::now();
        let (stats, failure) = fuzz(&fmu, cases, 1, 60);
        println!(
            "{:10} sequences tried {:6} calls {:8} (OK {}, Error {}, Discard {}), accepted steps {}, \
             sequences reaching StepComplete {}, Error {}, corrupted states that still parsed {}, \
             failures {} ({:.1} s)",
            fmu.kind.name(),
            stats.sequences,
            stats.calls,
            stats.ok,
            stats.error,
            stats.discard,
            stats.steps_ok,
            stats.reached_step,
            stats.reached_error,
            stats.corrupt_accepted,
            failure.is_some() as u32,
            start.elapsed().as_secs_f64()
        );
        if let Some(f) = failure {
            println!("{}: {f}", fmu.kind.name());
            failures += 1;
        }
    }
    assert_eq!(failures, 0);
}
