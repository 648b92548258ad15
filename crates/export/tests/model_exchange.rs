//! Model Exchange through the C interface of the plant and controller
//! binaries: the calling-sequence table of FMI 2.0 section 3.2.3 (every
//! function in every state of the Model Exchange machine), the values the
//! vector functions hand out, and the attack FMU's refusal.

use mgfmu_testkit::fmi::*;
use std::ptr::{null, null_mut};

type Call<'a> = Box<dyn Fn(fmi2Component) -> fmi2Status + 'a>;

/// The plant and the controller: the FMUs that offer Model Exchange.
fn me_fmus() -> Vec<Fmu> {
    [Kind::Plant, Kind::Controller].into_iter().map(Fmu::export).collect()
}

/// The FMI 2.0 section 3.2.3 calling-sequence table for Model Exchange,
/// written out here independently of the library's table (and checked
/// against the Reference FMUs' state masks): (function, the states it is
/// allowed in, its status there, the call). `I N V C T E` = Instantiated,
/// Initialization Mode, Event Mode, Continuous-Time Mode, Terminated,
/// Error. The co-simulation functions are refused in every state.
fn me_calling_sequence_table(fmu: &Fmu) -> Vec<(&'static str, &'static str, fmi2Status, Call<'_>)> {
    let f = fmu.c();
    let (input, value) = fmu.real_input();
    let output = fmu.first(Causality::Output, BaseType::Real);
    let (nx, nz) = fmu.me_sizes();
    vec![
        ("fmi2SetDebugLogging", "INVCTE", OK, Box::new(move |c| unsafe { f.fmi2SetDebugLogging(c, 1, 0, null()) })),
        ("fmi2SetupExperiment", "I", OK, Box::new(move |c| unsafe { f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) })),
        ("fmi2EnterInitializationMode", "I", OK, Box::new(move |c| unsafe { f.fmi2EnterInitializationMode(c) })),
        ("fmi2ExitInitializationMode", "N", OK, Box::new(move |c| unsafe { f.fmi2ExitInitializationMode(c) })),
        ("fmi2Terminate", "VC", OK, Box::new(move |c| unsafe { f.fmi2Terminate(c) })),
        ("fmi2Reset", "INVCTE", OK, Box::new(move |c| unsafe { f.fmi2Reset(c) })),
        (
            "fmi2GetReal",
            "NVCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 0.0;
                f.fmi2GetReal(c, &output, 1, &mut v)
            }),
        ),
        ("fmi2GetInteger", "NVCTE", OK, Box::new(move |c| unsafe { f.fmi2GetInteger(c, null(), 0, null_mut()) })),
        ("fmi2GetBoolean", "NVCTE", OK, Box::new(move |c| unsafe { f.fmi2GetBoolean(c, null(), 0, null_mut()) })),
        ("fmi2GetString", "NVCTE", OK, Box::new(move |c| unsafe { f.fmi2GetString(c, null(), 0, null_mut()) })),
        // A continuous Real input: settable in Continuous-Time Mode too.
        ("fmi2SetReal", "INVC", OK, Box::new(move |c| unsafe { f.fmi2SetReal(c, &input, 1, &value) })),
        ("fmi2SetInteger", "INV", OK, Box::new(move |c| unsafe { f.fmi2SetInteger(c, null(), 0, null()) })),
        ("fmi2SetBoolean", "INV", OK, Box::new(move |c| unsafe { f.fmi2SetBoolean(c, null(), 0, null()) })),
        ("fmi2SetString", "INV", OK, Box::new(move |c| unsafe { f.fmi2SetString(c, null(), 0, null()) })),
        (
            "fmi2GetFMUstate",
            "INVCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut s: fmi2FMUstate = null_mut();
                let a = f.fmi2GetFMUstate(c, &mut s);
                free_state(fmu, c, s);
                a
            }),
        ),
        (
            "fmi2SetFMUstate+Free",
            "INVCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut s: fmi2FMUstate = null_mut();
                let a = f.fmi2GetFMUstate(c, &mut s);
                let b = f.fmi2SetFMUstate(c, s);
                let d = f.fmi2FreeFMUstate(c, &mut s);
                a.max(b).max(d)
            }),
        ),
        (
            "fmi2SerializeFMUstate",
            "INVCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut s: fmi2FMUstate = null_mut();
                let mut size = 0usize;
                let a = f.fmi2GetFMUstate(c, &mut s);
                let b = f.fmi2SerializedFMUstateSize(c, s, &mut size);
                let mut buf = vec![0 as fmi2Byte; size];
                let d = f.fmi2SerializeFMUstate(c, s, buf.as_mut_ptr(), size);
                let mut s2: fmi2FMUstate = null_mut();
                let e = f.fmi2DeSerializeFMUstate(c, buf.as_ptr(), size, &mut s2);
                free_state(fmu, c, s);
                free_state(fmu, c, s2);
                a.max(b).max(d).max(e)
            }),
        ),
        // providesDirectionalDerivative="false": refused in every state.
        (
            "fmi2GetDirectionalDerivative",
            "",
            OK,
            Box::new(move |c| unsafe { f.fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()) }),
        ),
        ("fmi2EnterEventMode", "VC", OK, Box::new(move |c| unsafe { f.fmi2EnterEventMode(c) })),
        (
            "fmi2NewDiscreteStates",
            "V",
            OK,
            Box::new(move |c| unsafe {
                let mut info = std::mem::zeroed::<fmi2EventInfo>();
                f.fmi2NewDiscreteStates(c, &mut info)
            }),
        ),
        ("fmi2EnterContinuousTimeMode", "V", OK, Box::new(move |c| unsafe { f.fmi2EnterContinuousTimeMode(c) })),
        (
            "fmi2CompletedIntegratorStep",
            "C",
            OK,
            Box::new(move |c| unsafe {
                let (mut event, mut stop) = (1, 1);
                f.fmi2CompletedIntegratorStep(c, 1, &mut event, &mut stop)
            }),
        ),
        ("fmi2SetTime", "VC", OK, Box::new(move |c| unsafe { f.fmi2SetTime(c, 0.0) })),
        (
            "fmi2SetContinuousStates",
            "C",
            OK,
            // Any finite vector of the right length is accepted (the model
            // is evaluated at the next getter).
            Box::new(move |c| unsafe { f.fmi2SetContinuousStates(c, vec![1.0; nx].as_ptr(), nx) }),
        ),
        (
            "fmi2GetDerivatives",
            "VCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut dx = vec![0.0; nx];
                f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx)
            }),
        ),
        (
            "fmi2GetEventIndicators",
            "NVCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut z = vec![0.0; nz];
                f.fmi2GetEventIndicators(c, z.as_mut_ptr(), nz)
            }),
        ),
        (
            "fmi2GetContinuousStates",
            "NVCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut x = vec![0.0; nx];
                f.fmi2GetContinuousStates(c, x.as_mut_ptr(), nx)
            }),
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            "IVCTE",
            OK,
            Box::new(move |c| unsafe {
                let mut x = vec![0.0; nx];
                f.fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), nx)
            }),
        ),
        // Co-simulation only: refused everywhere.
        (
            "fmi2SetRealInputDerivatives",
            "",
            OK,
            Box::new(move |c| unsafe { f.fmi2SetRealInputDerivatives(c, null(), 0, null(), null()) }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            "",
            OK,
            Box::new(move |c| unsafe { f.fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()) }),
        ),
        ("fmi2DoStep", "", OK, Box::new(move |c| unsafe { f.fmi2DoStep(c, 0.0, 1e-3, 1) })),
        ("fmi2CancelStep", "", OK, Box::new(move |c| unsafe { f.fmi2CancelStep(c) })),
        (
            "fmi2GetStatus",
            "",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 0;
                f.fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut v)
            }),
        ),
        (
            "fmi2GetRealStatus",
            "",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 0.0;
                f.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v)
            }),
        ),
        (
            "fmi2GetIntegerStatus",
            "",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 0;
                f.fmi2GetIntegerStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut v)
            }),
        ),
        (
            "fmi2GetBooleanStatus",
            "",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 1;
                f.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut v)
            }),
        ),
        (
            "fmi2GetStringStatus",
            "",
            OK,
            Box::new(move |c| unsafe {
                let mut v: fmi2String = null();
                f.fmi2GetStringStatus(c, fmi2StatusKind_fmi2PendingStatus, &mut v)
            }),
        ),
    ]
}

/// Which Model Exchange state an instance is in, from calls whose verdicts
/// tell the states apart (each undone through a throw-away FMU state):
/// SetupExperiment only in Instantiated, ExitInitializationMode only in
/// Initialization Mode, NewDiscreteStates only in Event Mode,
/// CompletedIntegratorStep only in Continuous-Time Mode, GetDerivatives in
/// those two and Terminated and Error. Terminated and Error allow the same
/// functions (section 3.2.3), so the probe names the pair.
fn me_state_of(fmu: &Fmu, env: &LogEnv, c: fmi2Component) -> &'static str {
    let f = fmu.c();
    let kind = fmu.kind.name();
    let (nx, _) = fmu.me_sizes();
    let found = unsafe {
        let mut saved: fmi2FMUstate = null_mut();
        assert_eq!(f.fmi2GetFMUstate(c, &mut saved), OK, "{kind}: GetFMUstate refused: {:?}", env.take());
        let probe = |call: &dyn Fn() -> fmi2Status| {
            let accepted = call() == OK;
            assert_eq!(f.fmi2SetFMUstate(c, saved), OK, "{kind}: {:?}", env.take());
            accepted
        };
        let verdicts = [
            probe(&|| f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)),
            probe(&|| f.fmi2ExitInitializationMode(c)),
            probe(&|| {
                let mut info = std::mem::zeroed::<fmi2EventInfo>();
                f.fmi2NewDiscreteStates(c, &mut info)
            }),
            probe(&|| {
                let (mut a, mut b) = (0, 0);
                f.fmi2CompletedIntegratorStep(c, 1, &mut a, &mut b)
            }),
            probe(&|| {
                let mut dx = vec![0.0; nx];
                f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx)
            }),
        ];
        assert_eq!(f.fmi2FreeFMUstate(c, &mut saved), OK);
        match verdicts {
            [true, false, false, false, false] => "I",
            [false, true, false, false, false] => "N",
            [false, false, true, false, true] => "V",
            [false, false, false, true, true] => "C",
            [false, false, false, false, true] => "TE",
            other => panic!("{kind}: verdicts {other:?} fit no Model Exchange state"),
        }
    };
    env.take();
    found
}

/// Every fmi2 function that takes an instance, in every state of the Model
/// Exchange machine, for the plant and the controller: allowed calls
/// succeed without an error line, refused ones answer fmi2Error with
/// exactly one line naming the function and leave the instance in its
/// state.
#[test]
fn every_function_in_every_model_exchange_state() {
    let mut checked = 0;
    for fmu in me_fmus() {
        let kind = fmu.kind.name();
        let f = fmu.c();
        let table = me_calling_sequence_table(&fmu);
        let env = LogEnv::new(None);
        for (name, allowed, ok_status, call) in &table {
            for st in MeSt::ALL {
                let c = reach_me(&fmu, &env, st);
                let before = me_state_of(&fmu, &env, c);
                assert!(before.contains(st.letter()), "{kind}: reached {before}, wanted {st:?}");
                let status = call(c);
                let log = env.take();
                if allowed.contains(st.letter()) {
                    assert_eq!(status, *ok_status, "{kind}: {name} in {st:?} should be accepted; log {log:?}");
                    assert!(errors(&log).is_empty(), "{kind}: {name} in {st:?}: {log:?}");
                } else {
                    assert_eq!(status, ERROR, "{kind}: {name} in {st:?} must be refused");
                    let errs = errors(&log);
                    assert_eq!(errs.len(), 1, "{kind}: {name} in {st:?}: one log line saying why, got {log:?}");
                    assert!(errs[0].starts_with(name.split('+').next().unwrap()), "{kind}: {name}: {}", errs[0]);
                    assert_eq!(me_state_of(&fmu, &env, c), before, "{kind}: {name} refused in {st:?}");
                }
                unsafe { f.fmi2FreeInstance(c) };
                checked += 1;
            }
        }
    }
    // 44 functions, less the 4 without an instance, with Set+FreeFMUstate in
    // one row and the three serialization calls in one.
    assert_eq!(checked, 2 * (44 - 4 - 1 - 2) * MeSt::ALL.len());
}

/// The transitions the table does not show: Initialization ends in Event
/// Mode; fmi2EnterEventMode from Continuous-Time Mode; fmi2Terminate from
/// either; fmi2Reset back to Instantiated.
#[test]
fn model_exchange_transitions() {
    for fmu in me_fmus() {
        let f = fmu.c();
        let env = LogEnv::new(None);
        let c = reach_me(&fmu, &env, MeSt::Init);
        unsafe {
            assert_eq!(f.fmi2ExitInitializationMode(c), OK);
            assert_eq!(me_state_of(&fmu, &env, c), "V");
            assert_eq!(f.fmi2EnterContinuousTimeMode(c), OK);
            assert_eq!(me_state_of(&fmu, &env, c), "C");
            assert_eq!(f.fmi2EnterEventMode(c), OK);
            assert_eq!(me_state_of(&fmu, &env, c), "V");
            assert_eq!(f.fmi2EnterContinuousTimeMode(c), OK);
            assert_eq!(f.fmi2Terminate(c), OK);
            assert_eq!(me_state_of(&fmu, &env, c), "TE");
            assert_eq!(f.fmi2Reset(c), OK);
            assert_eq!(me_state_of(&fmu, &env, c), "I");
            f.fmi2FreeInstance(c);
        }
        assert!(errors(&env.take()).is_empty());
    }
}

/// The vector functions: wrong lengths, NULL and non-finite states are
/// refused with a line and change nothing; the states read back as set; the
/// nominals are the model description's and positive.
#[test]
fn vector_functions_check_their_arguments() {
    for fmu in me_fmus() {
        let kind = fmu.kind.name();
        let f = fmu.c();
        let env = LogEnv::new(None);
        let (nx, nz) = fmu.me_sizes();
        assert!(nx > 0, "{kind} has continuous states");
        let c = reach_me(&fmu, &env, MeSt::Continuous);
        unsafe {
            let mut x = vec![0.0; nx];
            assert_eq!(f.fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), OK);
            let mut wrong = vec![0.0; nx + 1];
            assert_eq!(f.fmi2GetContinuousStates(c, wrong.as_mut_ptr(), nx + 1), ERROR);
            assert_eq!(f.fmi2GetDerivatives(c, wrong.as_mut_ptr(), nx - 1), ERROR);
            assert_eq!(f.fmi2GetDerivatives(c, null_mut(), nx), ERROR);
            assert_eq!(f.fmi2SetContinuousStates(c, null(), nx), ERROR);
            let mut bad = x.clone();
            bad[nx - 1] = f64::NAN;
            assert_eq!(f.fmi2SetContinuousStates(c, bad.as_ptr(), nx), ERROR);
            let mut z = vec![0.0; nz + 1];
            assert_eq!(f.fmi2GetEventIndicators(c, z.as_mut_ptr(), nz + 1), ERROR);
            let log = env.take();
            assert_eq!(errors(&log).len(), 6, "{kind}: one line per refusal: {log:?}");
            assert_eq!(me_state_of(&fmu, &env, c), "C", "{kind}: argument errors leave the state");
            let mut back = vec![0.0; nx];
            assert_eq!(f.fmi2GetContinuousStates(c, back.as_mut_ptr(), nx), OK);
            assert_eq!(back, x, "{kind}: a refused fmi2SetContinuousStates changed nothing");
            // Each state reads back as set.
            let moved: Vec<f64> = x.iter().enumerate().map(|(k, v)| v + 1e-6 * (k as f64 + 1.0)).collect();
            assert_eq!(f.fmi2SetContinuousStates(c, moved.as_ptr(), nx), OK);
            assert_eq!(f.fmi2GetContinuousStates(c, back.as_mut_ptr(), nx), OK);
            assert_eq!(back, moved, "{kind}");
            let mut nominal = vec![0.0; nx];
            assert_eq!(f.fmi2GetNominalsOfContinuousStates(c, nominal.as_mut_ptr(), nx), OK);
            assert!(nominal.iter().all(|v| v.is_finite() && *v > 0.0), "{kind}: {nominal:?}");
            for (k, &(s, _)) in fmu.table.states().iter().enumerate() {
                let declared = fmu.table.get(s).and_then(|v| v.nominal).unwrap_or(1.0);
                assert_eq!(nominal[k], declared, "{kind}: nominal of state {k}");
            }
            let mut dx = vec![0.0; nx];
            assert_eq!(f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx), OK);
            assert!(dx.iter().all(|v| v.is_finite()), "{kind}");
            f.fmi2FreeInstance(c);
        }
        assert!(errors(&env.take()).is_empty());
    }
}

/// The derivative variables (`der(x)`) read through fmi2GetReal are what
/// fmi2GetDerivatives hands out, and the states' variables are x.
#[test]
fn derivative_variables_match_the_vector() {
    for fmu in me_fmus() {
        let kind = fmu.kind.name();
        let f = fmu.c();
        let env = LogEnv::new(None);
        let (nx, _) = fmu.me_sizes();
        let c = reach_me(&fmu, &env, MeSt::Continuous);
        let states = fmu.table.states();
        unsafe {
            let mut x = vec![0.0; nx];
            assert_eq!(f.fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), OK);
            let moved: Vec<f64> = x.iter().map(|v| v * (1.0 + 1e-4) + 1e-5).collect();
            assert_eq!(f.fmi2SetContinuousStates(c, moved.as_ptr(), nx), OK);
            assert_eq!(f.fmi2SetTime(c, 0.25), OK);
            let mut dx = vec![0.0; nx];
            assert_eq!(f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx), OK);
            let svr: Vec<u32> = states.iter().map(|s| s.0).collect();
            let dvr: Vec<u32> = states.iter().map(|s| s.1).collect();
            let (mut xs, mut ds) = (vec![0.0; nx], vec![0.0; nx]);
            assert_eq!(f.fmi2GetReal(c, svr.as_ptr(), nx, xs.as_mut_ptr()), OK);
            assert_eq!(f.fmi2GetReal(c, dvr.as_ptr(), nx, ds.as_mut_ptr()), OK);
            assert_eq!(ds, dx, "{kind}: der(...) variables");
            // The plant's fidelity not chosen holds its states (0) with
            // derivative 0; the chosen one's read back as set.
            assert_eq!(xs, moved, "{kind}: state variables");
            assert!(dx.iter().any(|v| *v != 0.0), "{kind}: a moved state has a non-zero derivative somewhere");
            f.fmi2FreeInstance(c);
        }
        assert!(errors(&env.take()).is_empty(), "{kind}");
    }
}

#[test]
fn the_attack_fmu_is_co_simulation_only() {
    let fmu = Fmu::export(Kind::Attack);
    assert!(!fmu.has_model_exchange());
    assert!(fmu.xml.contains("numberOfEventIndicators=\"0\""));
    assert!(!fmu.xml.contains("<Derivatives>"));
    // The calls of a co-simulation instance say which interface it has.
    for fmu in me_fmus() {
        assert!(fmu.has_model_exchange() && fmu.xml.contains("<CoSimulation "), "{}", fmu.kind.name());
        let env = LogEnv::new(None);
        let c = initialized(&fmu, &env);
        unsafe {
            assert_eq!(fmu.c().fmi2SetTime(c, 0.0), ERROR);
            fmu.c().fmi2FreeInstance(c);
        }
        let log = env.take();
        assert!(errors(&log).iter().any(|m| m.contains("instantiated for Co-Simulation")), "{log:?}");
    }
}

/// Detection in Model Exchange: a corruption of what link 4->1 delivers,
/// switched on at an event, makes that link's event indicator (and only
/// it) positive; the event iteration schedules a time event `dwell` later,
/// where the alarm rises; switched off, the alarm falls `dwell` after.
#[test]
fn detection_through_state_and_time_events() {
    let fmu = Fmu::export(Kind::Controller);
    let f = fmu.c();
    let env = LogEnv::new(None);
    let (nx, nz) = fmu.me_sizes();
    let c = reach_me(&fmu, &env, MeSt::Continuous);
    let rx = fmu.vr("rx[1,4].omega");
    let (alarm, t_alarm) = (fmu.vr("rx[1,4].alarm"), fmu.vr("rx[1,4].t_alarm"));
    let dwell = match fmu.var("detection.dwell").start {
        Some(Start::Real(d)) => d,
        ref other => panic!("dwell start {other:?}"),
    };
    let mut t = 0.0;
    let mut x = vec![0.0; nx];
    let mut dx = vec![0.0; nx];
    let mut z = vec![0.0; nz];
    unsafe {
        assert_eq!(f.fmi2GetContinuousStates(c, x.as_mut_ptr(), nx), OK);
        // Explicit Euler to `to` in steps of at most 1 ms, landing on it.
        let mut integrate = |t: &mut f64, to: f64, x: &mut Vec<f64>| {
            while *t < to - 1e-12 {
                let h = (to - *t).min(1e-3);
                assert_eq!(f.fmi2GetDerivatives(c, dx.as_mut_ptr(), nx), OK);
                x.iter_mut().zip(&dx).for_each(|(x, d)| *x += h * d);
                *t = if to - (*t + h) < 1e-12 { to } else { *t + h };
                assert_eq!(f.fmi2SetTime(c, *t), OK);
                assert_eq!(f.fmi2SetContinuousStates(c, x.as_ptr(), nx), OK);
            }
        };
        let event = |change: Option<f64>| -> fmi2EventInfo {
            assert_eq!(f.fmi2EnterEventMode(c), OK);
            if let Some(v) = change {
                assert_eq!(f.fmi2SetReal(c, &rx, 1, &v), OK);
            }
            let mut info = std::mem::zeroed::<fmi2EventInfo>();
            assert_eq!(f.fmi2NewDiscreteStates(c, &mut info), OK);
            assert_eq!(info.newDiscreteStatesNeeded, 0);
            assert_eq!(f.fmi2EnterContinuousTimeMode(c), OK);
            info
        };
        let flag = |vr: u32| {
            let mut b = 0;
            assert_eq!(f.fmi2GetBoolean(c, &vr, 1, &mut b), OK);
            b != 0
        };
        integrate(&mut t, 0.5, &mut x);
        assert_eq!(f.fmi2GetEventIndicators(c, z.as_mut_ptr(), nz), OK);
        assert!(z.iter().all(|v| *v < 0.0), "no corruption, no positive indicator: {z:?}");
        let honest = get_real(&fmu, c, rx);
        let on = event(Some(honest + 1.0));
        assert_eq!(on.nextEventTimeDefined, 1, "the dwell is a time event");
        assert!((on.nextEventTime - (0.5 + dwell)).abs() < 1e-12, "{}", on.nextEventTime);
        assert_eq!(f.fmi2GetEventIndicators(c, z.as_mut_ptr(), nz), OK);
        assert_eq!(z.iter().filter(|v| **v > 0.0).count(), 1, "only link 4->1's indicator: {z:?}");
        assert!(!flag(alarm), "not before the dwell");
        integrate(&mut t, on.nextEventTime, &mut x);
        let risen = event(None);
        assert!(flag(alarm), "the alarm rises at the time event");
        assert_eq!(get_real(&fmu, c, t_alarm), on.nextEventTime);
        assert_eq!(risen.nextEventTimeDefined, 0, "nothing pending");
        let others: Vec<u32> = fmu.table.iter().filter(|v| v.name.ends_with(".alarm")).map(|v| v.vr).collect();
        assert_eq!(others.iter().filter(|&&vr| flag(vr)).count(), 1, "no other link alarmed");
        // Honest again at t = 1 s: the indicator crosses back at the event,
        // and the alarm falls a dwell later.
        integrate(&mut t, 1.0, &mut x);
        let off = event(Some(honest));
        assert_eq!(off.nextEventTimeDefined, 1);
        assert!((off.nextEventTime - (1.0 + dwell)).abs() < 1e-12, "{}", off.nextEventTime);
        assert!(flag(alarm), "still up during the dwell");
        integrate(&mut t, off.nextEventTime, &mut x);
        event(None);
        assert!(!flag(alarm), "the alarm falls");
        assert_eq!(get_real(&fmu, c, t_alarm), on.nextEventTime, "the first alarm time is kept");
        f.fmi2FreeInstance(c);
    }
    let log = env.take();
    assert!(errors(&log).is_empty(), "{log:?}");
}
