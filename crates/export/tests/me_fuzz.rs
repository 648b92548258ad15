//! Random Model Exchange call sequences against the plant and the
//! controller through their C functions (proptest): the state-machine
//! calls, time and continuous states (NaN, infinite, wrong lengths), the
//! vector getters (NULL, wrong lengths), inputs (NaN, huge, negative,
//! out-of-bounds), co-simulation calls and FMU-state round trips, in any
//! state of FMI 2.0 figure 3.2.3.
//!
//! An oracle written here tracks the state (Instantiated, Initialization,
//! Event, Continuous-Time, Terminated, Error) from the standard's table and
//! after every call checks:
//!
//! * no fmi2Fatal and no crash;
//! * a call the state does not allow answers fmi2Error with exactly one
//!   line that names the function, and leaves the state;
//! * fmi2Error otherwise comes with at least one error line; fmi2OK with
//!   none; bad arguments (NULL, wrong length, non-finite time or states,
//!   non-finite or out-of-bounds inputs) are refused and leave the state;
//! * only the calls that evaluate the model (getters, fmi2NewDiscreteStates,
//!   fmi2ExitInitializationMode) may fail on good arguments, and in Event
//!   or Continuous-Time Mode such a failure is the Error state;
//! * the state is what the accepted calls made it (probed);
//! * afterwards fmi2Reset and a fresh legal run give bit for bit what a new
//!   instance gives.
//!
//! CI runs a few dozen sequences per FMU (`FUZZ_ME_CASES` changes it).

use mgfmu_testkit::fmi::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestError};
use std::ptr::{null, null_mut};

#[derive(Debug, Clone, Copy)]
enum Num {
    Fine(f64),
    Nan,
    Inf,
    Huge,
}

impl Num {
    fn value(self, base: f64) -> f64 {
        match self {
            Num::Fine(f) => base * (1.0 + f),
            Num::Nan => f64::NAN,
            Num::Inf => f64::NEG_INFINITY,
            Num::Huge => 1e300,
        }
    }
}

#[derive(Debug, Clone)]
enum Op {
    Setup,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    EnterEvent,
    NewDiscrete {
        null: bool,
    },
    EnterContinuous,
    Completed {
        null: bool,
    },
    SetTime(Num),
    SetStates {
        len: i8,
        poison: Option<Num>,
        scale: f64,
    },
    GetDerivatives {
        len: i8,
        null: bool,
    },
    GetIndicators {
        len: i8,
    },
    GetStates {
        len: i8,
    },
    GetNominals {
        len: i8,
    },
    SetInput {
        which: usize,
        value: Num,
    },
    /// Inputs fmi2SetReal accepts but the model refuses when it evaluates.
    SetFailing,
    GetOutputs,
    DoStep,
    StateRoundTrip,
}

fn num() -> impl Strategy<Value = Num> {
    prop_oneof![8 => (-0.5f64..0.5).prop_map(Num::Fine), 1 => Just(Num::Nan), 1 => Just(Num::Inf), 1 => Just(Num::Huge)]
}

/// A length off by -1, 0 (most often) or +1.
fn len() -> impl Strategy<Value = i8> {
    prop_oneof![6 => Just(0i8), 1 => Just(-1i8), 1 => Just(1i8)]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        1 => Just(Op::Setup),
        3 => Just(Op::EnterInit),
        3 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        3 => Just(Op::EnterEvent),
        4 => prop::bool::weighted(0.15).prop_map(|null| Op::NewDiscrete { null }),
        4 => Just(Op::EnterContinuous),
        2 => prop::bool::weighted(0.2).prop_map(|null| Op::Completed { null }),
        3 => num().prop_map(Op::SetTime),
        4 => (len(), prop::option::weighted(0.2, num()), -1e-3f64..1e-3)
            .prop_map(|(len, poison, scale)| Op::SetStates { len, poison, scale }),
        4 => (len(), prop::bool::weighted(0.15)).prop_map(|(len, null)| Op::GetDerivatives { len, null }),
        3 => len().prop_map(|len| Op::GetIndicators { len }),
        2 => len().prop_map(|len| Op::GetStates { len }),
        1 => len().prop_map(|len| Op::GetNominals { len }),
        4 => (0usize..64, num()).prop_map(|(which, value)| Op::SetInput { which, value }),
        1 => Just(Op::SetFailing),
        2 => Just(Op::GetOutputs),
        1 => Just(Op::DoStep),
        1 => Just(Op::StateRoundTrip),
    ]
}

/// The standard's table (section 3.2.3) for the functions used here:
/// `I N V C T E`.
fn allowed(op: &Op) -> (&'static str, &'static str) {
    match op {
        Op::Setup => ("fmi2SetupExperiment", "I"),
        Op::EnterInit => ("fmi2EnterInitializationMode", "I"),
        Op::ExitInit => ("fmi2ExitInitializationMode", "N"),
        Op::Terminate => ("fmi2Terminate", "VC"),
        Op::Reset => ("fmi2Reset", "INVCTE"),
        Op::EnterEvent => ("fmi2EnterEventMode", "VC"),
        Op::NewDiscrete { .. } => ("fmi2NewDiscreteStates", "V"),
        Op::EnterContinuous => ("fmi2EnterContinuousTimeMode", "V"),
        Op::Completed { .. } => ("fmi2CompletedIntegratorStep", "C"),
        Op::SetTime(_) => ("fmi2SetTime", "VC"),
        Op::SetStates { .. } => ("fmi2SetContinuousStates", "C"),
        Op::GetDerivatives { .. } => ("fmi2GetDerivatives", "VCTE"),
        Op::GetIndicators { .. } => ("fmi2GetEventIndicators", "NVCTE"),
        Op::GetStates { .. } => ("fmi2GetContinuousStates", "NVCTE"),
        Op::GetNominals { .. } => ("fmi2GetNominalsOfContinuousStates", "IVCTE"),
        // Continuous Real inputs.
        Op::SetInput { .. } | Op::SetFailing => ("fmi2SetReal", "INVC"),
        Op::GetOutputs => ("fmi2GetReal", "NVCTE"),
        Op::DoStep => ("fmi2DoStep", ""),
        Op::StateRoundTrip => ("fmi2GetFMUstate", "INVCTE"),
    }
}

fn resize(n: usize, delta: i8) -> usize {
    (n as isize + delta as isize).max(0) as usize
}

/// The Real inputs with their bounds.
fn inputs(fmu: &Fmu) -> Vec<(u32, f64, Option<f64>, Option<f64>)> {
    fmu.table
        .iter()
        .filter(|v| v.causality == Causality::Input && v.ty == BaseType::Real)
        .map(|v| {
            let start = match v.start {
                Some(Start::Real(x)) => x,
                _ => 1.0,
            };
            (v.vr, start, v.min, v.max)
        })
        .collect()
}

/// Run one op: (status, bad arguments, evaluates the model).
fn call(fmu: &Fmu, c: fmi2Component, st: char, op: &Op) -> (fmi2Status, bool, bool) {
    let f = fmu.c();
    let (nx, nz) = fmu.me_sizes();
    unsafe {
        match op {
            Op::Setup => (f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), false, false),
            Op::EnterInit => (f.fmi2EnterInitializationMode(c), false, false),
            Op::ExitInit => (f.fmi2ExitInitializationMode(c), false, true),
            Op::Terminate => (f.fmi2Terminate(c), false, false),
            Op::Reset => (f.fmi2Reset(c), false, false),
            Op::EnterEvent => (f.fmi2EnterEventMode(c), false, false),
            Op::NewDiscrete { null } => {
                let mut info = std::mem::zeroed::<fmi2EventInfo>();
                let p = if *null { null_mut() } else { &mut info as *mut fmi2EventInfo };
                (f.fmi2NewDiscreteStates(c, p), *null, true)
            }
            Op::EnterContinuous => (f.fmi2EnterContinuousTimeMode(c), false, false),
            Op::Completed { null } => {
                let (mut a, mut b) = (0, 0);
                let p = if *null { null_mut() } else { &mut a as *mut i32 };
                (f.fmi2CompletedIntegratorStep(c, 1, p, &mut b), *null, false)
            }
            Op::SetTime(t) => {
                let t = t.value(0.5);
                (f.fmi2SetTime(c, t), !t.is_finite(), false)
            }
            Op::SetStates { len, poison, scale } => {
                // Near the states the instance has, where it may be asked.
                let mut x = vec![1.0; nx];
                if st == 'C' {
                    assert_eq!(f.fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), OK);
                }
                let mut x: Vec<f64> = x.iter().map(|v| v * (1.0 + scale) + scale).collect();
                if let (Some(p), Some(last)) = (poison, x.last_mut()) {
                    *last = p.value(*last);
                }
                let n = resize(nx, *len);
                x.resize(n, 0.0);
                let bad = n != nx || x.iter().any(|v| !v.is_finite());
                (f.fmi2SetContinuousStates(c, x.as_ptr(), n), bad, false)
            }
            Op::GetDerivatives { len, null } => {
                let n = resize(nx, *len);
                let mut dx = vec![0.0; n];
                let p = if *null { null_mut() } else { dx.as_mut_ptr() };
                (f.fmi2GetDerivatives(c, p, n), n != nx || *null, true)
            }
            Op::GetIndicators { len } => {
                let n = resize(nz, *len);
                let mut z = vec![0.0; n];
                (f.fmi2GetEventIndicators(c, z.as_mut_ptr(), n), n != nz, true)
            }
            Op::GetStates { len } => {
                let n = resize(nx, *len);
                let mut x = vec![0.0; n];
                (f.fmi2GetContinuousStates(c, x.as_mut_ptr(), n), n != nx, true)
            }
            Op::GetNominals { len } => {
                let n = resize(nx, *len);
                let mut x = vec![0.0; n];
                (f.fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), n), n != nx, false)
            }
            Op::SetInput { which, value } => {
                let ins = inputs(fmu);
                let (vr, start, lo, hi) = ins[which % ins.len()];
                let x = value.value(start);
                let bad = !x.is_finite() || lo.is_some_and(|lo| x < lo) || hi.is_some_and(|hi| x > hi);
                (f.fmi2SetReal(c, &vr, 1, &x), bad, false)
            }
            Op::SetFailing => {
                let sets = fmu.failing_step_inputs().expect("failing inputs");
                (set_typed(fmu, c, &sets), false, false)
            }
            Op::GetOutputs => {
                let vrs: Vec<u32> = fmu
                    .table
                    .iter()
                    .filter(|v| v.causality == Causality::Output && v.ty == BaseType::Real)
                    .map(|v| v.vr)
                    .collect();
                let mut v = vec![0.0; vrs.len()];
                (f.fmi2GetReal(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()), false, true)
            }
            Op::DoStep => (f.fmi2DoStep(c, 0.0, 1e-3, 1), false, false),
            Op::StateRoundTrip => {
                let mut s: fmi2FMUstate = null_mut();
                let a = f.fmi2GetFMUstate(c, &mut s);
                if a != OK {
                    return (a, false, false);
                }
                let b = f.fmi2SetFMUstate(c, s);
                let d = f.fmi2FreeFMUstate(c, &mut s);
                (a.max(b).max(d), false, false)
            }
        }
    }
}

/// The state, probed (as in model_exchange.rs): `I N V C` or `TE`.
fn probe(fmu: &Fmu, c: fmi2Component) -> &'static str {
    let f = fmu.c();
    let (nx, _) = fmu.me_sizes();
    unsafe {
        let mut saved: fmi2FMUstate = null_mut();
        assert_eq!(f.fmi2GetFMUstate(c, &mut saved), OK);
        let probe = |call: &dyn Fn() -> fmi2Status| {
            let accepted = call() == OK;
            assert_eq!(f.fmi2SetFMUstate(c, saved), OK);
            accepted
        };
        // None of these evaluates the model, so none fails for its sake.
        let verdicts = [
            probe(&|| f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)),
            probe(&|| f.fmi2SetInteger(c, null(), 0, null())),
            probe(&|| f.fmi2EnterContinuousTimeMode(c)),
            probe(&|| {
                let (mut a, mut b) = (0, 0);
                f.fmi2CompletedIntegratorStep(c, 1, &mut a, &mut b)
            }),
            probe(&|| {
                let mut x = vec![0.0; nx];
                f.fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), nx)
            }),
        ];
        assert_eq!(f.fmi2FreeFMUstate(c, &mut saved), OK);
        match verdicts {
            [true, true, false, false, true] => "I",
            [false, true, false, false, false] => "N",
            [false, true, true, false, true] => "V",
            [false, false, false, true, true] => "C",
            [false, false, false, false, true] => "TE",
            other => panic!("verdicts {other:?} fit no Model Exchange state"),
        }
    }
}

fn fail(msg: String) -> TestCaseError {
    TestCaseError::fail(msg)
}

/// A legal run from Instantiated: initialize, event iteration, ten explicit
/// Euler steps of 1 ms; the states, derivatives and outputs at the end.
fn fresh_run(fmu: &Fmu, c: fmi2Component) -> Vec<f64> {
    let f = fmu.c();
    let (nx, nz) = fmu.me_sizes();
    let mut out = Vec::new();
    unsafe {
        assert_eq!(f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(f.fmi2EnterInitializationMode(c), OK);
        assert_eq!(f.fmi2ExitInitializationMode(c), OK);
        let mut info = std::mem::zeroed::<fmi2EventInfo>();
        assert_eq!(f.fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(f.fmi2EnterContinuousTimeMode(c), OK);
        let (mut x, mut dx, mut z) = (vec![0.0; nx], vec![0.0; nx], vec![0.0; nz]);
        assert_eq!(f.fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), OK);
        for k in 1..=10 {
            assert_eq!(f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx), OK);
            x.iter_mut().zip(&dx).for_each(|(x, d)| *x += 1e-3 * d);
            assert_eq!(f.fmi2SetTime(c, k as f64 * 1e-3), OK);
            assert_eq!(f.fmi2SetContinuousStates(c, x.as_ptr(), nx), OK);
        }
        assert_eq!(f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx), OK);
        assert_eq!(f.fmi2GetEventIndicators(c, z.as_mut_ptr(), nz), OK);
        out.extend(&x);
        out.extend(&dx);
        out.extend(&z);
    }
    out
}

fn run_sequence(fmu: &Fmu, reference: &[f64], ops: &[Op], visited: &mut String) -> Result<(), TestCaseError> {
    let env = LogEnv::new(None);
    let c = instantiate_me(fmu, &env);
    let mut st = 'I';
    for (k, op) in ops.iter().enumerate() {
        let (name, letters) = allowed(op);
        let (status, bad, evaluates) = call(fmu, c, st, op);
        let log = env.take();
        let errs = errors(&log);
        let at = format!("op {k} {op:?} in {st}: status {status}, log {log:?}");
        if status == FATAL {
            return Err(fail(format!("fmi2Fatal: {at}")));
        }
        let before = st;
        if !letters.contains(st) {
            if status != ERROR || errs.len() != 1 || !errs[0].starts_with(name) {
                return Err(fail(format!("a call the state does not allow: {at}")));
            }
        } else if bad {
            if status != ERROR || errs.is_empty() {
                return Err(fail(format!("bad arguments must be refused with a line: {at}")));
            }
        } else if status == OK {
            if !errs.is_empty() {
                return Err(fail(format!("fmi2OK with an error line: {at}")));
            }
            st = match (op, st) {
                (Op::EnterInit, _) => 'N',
                (Op::ExitInit, _) => 'V',
                (Op::Terminate, _) => 'T',
                (Op::Reset, _) => 'I',
                (Op::EnterEvent, _) => 'V',
                (Op::EnterContinuous, _) => 'C',
                (_, s) => s,
            };
        } else if status == ERROR && evaluates && !errs.is_empty() {
            // The model refused what it was given (an accepted but absurd
            // input, or states far from any solution).
            if matches!(st, 'V' | 'C') && !matches!(op, Op::ExitInit) {
                st = 'E';
            }
        } else {
            return Err(fail(format!("an allowed call with good arguments failed: {at}")));
        }
        let probed = probe(fmu, c);
        env.take();
        if !visited.contains(st) {
            visited.push(st);
        }
        if !probed.contains(st) {
            return Err(fail(format!("state {probed} after op {k} {op:?} (was {before}, oracle says {st})")));
        }
    }
    let f = fmu.c();
    if unsafe { f.fmi2Reset(c) } != OK {
        return Err(fail(format!("fmi2Reset refused after the sequence: {:?}", env.take())));
    }
    let again = fresh_run(fmu, c);
    unsafe { f.fmi2FreeInstance(c) };
    let same = again.len() == reference.len() && again.iter().zip(reference).all(|(a, b)| a.to_bits() == b.to_bits());
    if !same {
        return Err(fail("after fmi2Reset a legal run differs from a new instance's".into()));
    }
    Ok(())
}

fn sequences() -> impl Strategy<Value = Vec<Op>> {
    // A quarter of the sequences start from a new instance, a quarter with
    // the legal way into Continuous-Time Mode, and a quarter each go on from
    // there into Terminated, or into Error with inputs the model refuses
    // when it evaluates them: random ops alone reach those two states in
    // only some CI runs (Terminate and SetFailing are 1 op in 55 each).
    (0u8..4, prop::collection::vec(op(), 1..40)).prop_map(|(prefix, ops)| {
        let into_continuous =
            [Op::Setup, Op::EnterInit, Op::ExitInit, Op::NewDiscrete { null: false }, Op::EnterContinuous];
        let then: &[Op] = match prefix {
            2 => &[Op::Terminate],
            3 => &[Op::SetFailing, Op::GetDerivatives { len: 0, null: false }],
            _ => &[],
        };
        let start: Vec<Op> = match prefix {
            0 => vec![],
            _ => into_continuous.iter().chain(then).cloned().collect(),
        };
        start.into_iter().chain(ops).collect()
    })
}

#[test]
fn random_model_exchange_sequences_keep_every_invariant() {
    // 48 cases: each prefix is missing from all of them with probability
    // (3/4)^48 = 1e-6.
    let cases = std::env::var("FUZZ_ME_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(48);
    for kind in [Kind::Plant, Kind::Controller] {
        let fmu = Fmu::export(kind);
        let reference = {
            let env = LogEnv::new(None);
            let c = instantiate_me(&fmu, &env);
            let r = fresh_run(&fmu, c);
            unsafe { fmu.c().fmi2FreeInstance(c) };
            r
        };
        let config = Config { cases, failure_persistence: None, max_shrink_iters: 500, ..Config::default() };
        let (mut runner, seed) = crate::seeded_runner(config);
        let visited = std::cell::RefCell::new(String::new());
        let result = runner.run(&sequences(), |ops| run_sequence(&fmu, &reference, &ops, &mut visited.borrow_mut()));
        match result {
            Ok(()) => {}
            Err(TestError::Fail(why, ops)) => {
                panic!("{} (FUZZ_SEED={seed}): {why}\nminimal sequence: {ops:#?}", kind.name())
            }
            Err(e) => panic!("{} (FUZZ_SEED={seed}): {e}", kind.name()),
        }
        // The sequences reach every state of the machine.
        let visited = visited.into_inner();
        assert!(
            "INVCTE".chars().all(|s| visited.contains(s)),
            "{} (FUZZ_SEED={seed}): reached only {visited}",
            kind.name()
        );
    }
}
