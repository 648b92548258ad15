//! The FMI 2.0 export layer through its C interface, on the exported FMUs:
//! instantiation checks, the state machine (every function in every state,
//! for each of the three FMUs), hostile arguments, FMU states, threads, and
//! the binaries' symbol tables. Each FMU is its own binary, loaded by
//! mgfmu-testkit's `Fmu` (`fmu.c()` is its function table); random call
//! sequences are in fuzz.rs.

use mgfmu_testkit::fmi::*;
use std::ptr::{null, null_mut};

fn attack_fmu() -> Fmu {
    Fmu::export(Kind::Attack)
}

#[test]
fn wrong_guid_is_refused_with_a_log_line() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = instantiate(&fmu, &env, "{00000000-0000-0000-0000-000000000000}", &fmu.resource_uri());
    assert!(c.is_null());
    let log = env.take();
    let errs = errors(&log);
    assert!(errs.iter().any(|m| m.contains("does not match")), "{log:?}");
    // The logger got our componentEnvironment back.
    assert!(log.iter().all(|r| r.env == env.env_ptr() && r.instance == "attack1"), "{log:?}");
}

#[test]
fn instantiate_rejects_model_exchange_null_arguments_and_missing_resources() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let callbacks = env.callbacks();
    let (name, guid, loc) = (cstr("x"), cstr(&fmu.guid), cstr(&fmu.resource_uri()));
    let f = fmu.c();
    unsafe {
        let me =
            f.fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2ModelExchange, guid.as_ptr(), loc.as_ptr(), &callbacks, 0, 0);
        assert!(me.is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("Co-Simulation only")));
        assert!(f
            .fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, null(), loc.as_ptr(), &callbacks, 0, 0)
            .is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("fmuGUID is NULL")));
        assert!(f
            .fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), &callbacks, 0, 0)
            .is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("fmuResourceLocation is NULL")));
        assert!(f
            .fmi2Instantiate(null(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), loc.as_ptr(), &callbacks, 0, 0)
            .is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("instanceName is NULL")));
        // No callbacks at all: nothing to log to, and no crash.
        assert!(f
            .fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), loc.as_ptr(), null(), 0, 0)
            .is_null());
    }
    let missing = instantiate(&fmu, &env, &fmu.guid, "file:///nonexistent/resources");
    assert!(missing.is_null());
    let model_file = mgfmu_export::resources::MODEL_FILE;
    assert!(errors(&env.take()).iter().any(|m| m.contains("cannot read") && m.contains(model_file)));
}

#[test]
fn resource_location_is_a_percent_encoded_file_uri() {
    let fmu = attack_fmu();
    let odd = fmu.root.parent().unwrap().join("with space%and#hash");
    std::fs::rename(&fmu.root, &odd).unwrap();
    let encoded = odd.display().to_string().replace('%', "%25").replace(' ', "%20").replace('#', "%23");
    let env = LogEnv::new(None);
    for uri in [
        format!("file://{encoded}/resources"),
        format!("file:{encoded}/resources/"),
        format!("file://localhost{encoded}/resources"),
    ] {
        let c = instantiate(&fmu, &env, &fmu.guid, &uri);
        assert!(!c.is_null(), "{uri}: {:?}", env.take());
        unsafe { fmu.c().fmi2FreeInstance(c) };
    }
}

#[test]
fn get_types_platform_and_version() {
    for fmu in Fmu::all() {
        let f = fmu.c();
        unsafe {
            assert_eq!(std::ffi::CStr::from_ptr(f.fmi2GetTypesPlatform()).to_str().unwrap(), "default");
            assert_eq!(std::ffi::CStr::from_ptr(f.fmi2GetVersion()).to_str().unwrap(), "2.0");
        }
    }
}

/// All Real values of an instance (in a state where they can be read).
fn all_reals(fmu: &Fmu, c: fmi2Component) -> Vec<f64> {
    let vrs = fmu.vars_of(BaseType::Real);
    let mut v = vec![f64::NAN; vrs.len()];
    assert_eq!(unsafe { fmu.c().fmi2GetReal(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) }, OK);
    v
}

/// One call on a fixed instance, answering its status.
type Probe<'a> = Box<dyn Fn() -> fmi2Status + 'a>;

/// Hostile arguments on each FMU: each is refused with fmi2Error and
/// exactly one log line, and leaves the instance as it was: a twin that
/// never saw them steps on to bit-identical values.
#[test]
fn hostile_arguments_get_error_and_a_log_line_and_leave_the_instance_intact() {
    for fmu in Fmu::all() {
        let kind = fmu.kind.name();
        let f = fmu.c();
        let env = LogEnv::new(None);
        let twin_env = LogEnv::new(None);
        let c = initialized(&fmu, &env);
        let twin = initialized(&fmu, &twin_env);
        let (input, value) = fmu.real_input();
        let output = fmu.first(Causality::Output, BaseType::Real);
        let parameter =
            fmu.table.iter().find(|v| v.causality == Causality::Parameter && !v.settable_during_run()).map(|v| v.vr);
        let unknown = fmu.table.len() as u32;
        unsafe {
            for x in [c, twin] {
                assert_eq!(f.fmi2SetReal(x, &input, 1, &value), OK);
                assert_eq!(f.fmi2DoStep(x, 0.0, 1e-3, 1), OK);
            }
            let mut cases: Vec<(&str, Probe<'_>)> = vec![
                ("NaN input", Box::new(|| f.fmi2SetReal(c, &input, 1, &f64::NAN))),
                ("infinite input", Box::new(|| f.fmi2SetReal(c, &input, 1, &f64::INFINITY))),
                ("-infinite input", Box::new(|| f.fmi2SetReal(c, &input, 1, &f64::NEG_INFINITY))),
                ("unknown vr", Box::new(|| f.fmi2SetReal(c, &unknown, 1, &1.0))),
                ("vr u32::MAX", Box::new(|| f.fmi2SetReal(c, &u32::MAX, 1, &1.0))),
                (
                    "unknown vr get",
                    Box::new(|| {
                        let mut v = 0.0;
                        f.fmi2GetReal(c, &unknown, 1, &mut v)
                    }),
                ),
                ("NULL vr", Box::new(|| f.fmi2SetReal(c, null(), 1, &1.0))),
                ("NULL value", Box::new(|| f.fmi2GetReal(c, &input, 1, null_mut()))),
                ("NULL value set", Box::new(|| f.fmi2SetReal(c, &input, 1, null()))),
                (
                    "NULL vr get integer",
                    Box::new(|| {
                        let mut v = 0;
                        f.fmi2GetInteger(c, null(), 1, &mut v)
                    }),
                ),
                ("type mismatch", Box::new(|| f.fmi2SetInteger(c, &input, 1, &1))),
                (
                    "type mismatch get",
                    Box::new(|| {
                        let mut v = 0;
                        f.fmi2GetBoolean(c, &input, 1, &mut v)
                    }),
                ),
                ("set an output", Box::new(|| f.fmi2SetReal(c, &output, 1, &1.0))),
                ("negative step", Box::new(|| f.fmi2DoStep(c, 1e-3, -1e-3, 1))),
                ("zero step", Box::new(|| f.fmi2DoStep(c, 1e-3, 0.0, 1))),
                ("-0 step", Box::new(|| f.fmi2DoStep(c, 1e-3, -0.0, 1))),
                ("NaN step", Box::new(|| f.fmi2DoStep(c, 1e-3, f64::NAN, 1))),
                ("infinite step", Box::new(|| f.fmi2DoStep(c, 1e-3, f64::INFINITY, 1))),
                ("communication point ahead", Box::new(|| f.fmi2DoStep(c, 0.5, 1e-3, 1))),
                ("communication point behind", Box::new(|| f.fmi2DoStep(c, 0.0, 1e-3, 1))),
                ("NaN communication point", Box::new(|| f.fmi2DoStep(c, f64::NAN, 1e-3, 1))),
                ("infinite communication point", Box::new(|| f.fmi2DoStep(c, f64::INFINITY, 1e-3, 1))),
                (
                    "string vr",
                    Box::new(|| {
                        let mut s: fmi2String = null();
                        f.fmi2GetString(c, &input, 1, &mut s)
                    }),
                ),
                ("unknown FMU state", Box::new(|| f.fmi2SetFMUstate(c, 12345 as fmi2FMUstate))),
                ("NULL FMU state", Box::new(|| f.fmi2SetFMUstate(c, null_mut()))),
                ("NULL FMU state pointer", Box::new(|| f.fmi2GetFMUstate(c, null_mut()))),
                ("NULL size pointer", Box::new(|| f.fmi2SerializedFMUstateSize(c, null_mut(), null_mut()))),
                (
                    "garbage serialized state",
                    Box::new(|| {
                        let junk = [b'{' as fmi2Byte, 1, 2];
                        let mut s: fmi2FMUstate = null_mut();
                        f.fmi2DeSerializeFMUstate(c, junk.as_ptr(), junk.len(), &mut s)
                    }),
                ),
                (
                    "NULL serialized state",
                    Box::new(|| {
                        let mut s: fmi2FMUstate = null_mut();
                        f.fmi2DeSerializeFMUstate(c, null(), 10, &mut s)
                    }),
                ),
                (
                    "NULL status value",
                    Box::new(|| f.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, null_mut())),
                ),
                (
                    "unknown category",
                    Box::new(|| {
                        let cat = cstr("noSuchCategory");
                        let cats = [cat.as_ptr()];
                        f.fmi2SetDebugLogging(c, 1, 1, cats.as_ptr())
                    }),
                ),
                (
                    "NULL category",
                    Box::new(|| {
                        let cats = [null()];
                        f.fmi2SetDebugLogging(c, 1, 1, cats.as_ptr())
                    }),
                ),
                ("NULL categories", Box::new(|| f.fmi2SetDebugLogging(c, 1, 3, null()))),
            ];
            if let Some(p) = parameter {
                cases.push((
                    "set a fixed parameter after initialization",
                    Box::new(move || f.fmi2SetReal(c, &p, 1, &1.0)),
                ));
            }
            if let Some(v) = fmu.table.iter().find(|v| v.min.is_some() && v.settable_during_run()) {
                let (vr, below) = (v.vr, v.min.unwrap() - 1.0);
                cases.push(match v.ty {
                    BaseType::Integer | BaseType::Enumeration => {
                        ("below min", Box::new(move || f.fmi2SetInteger(c, &vr, 1, &(below as i32))))
                    }
                    _ => ("below min", Box::new(move || f.fmi2SetReal(c, &vr, 1, &below))),
                });
            }
            let before = all_reals(&fmu, c);
            for (what, call) in &cases {
                assert_eq!(call(), ERROR, "{kind}: {what}");
                let log = env.take();
                assert_eq!(errors(&log).len(), 1, "{kind}: {what}: exactly one error line, got {log:?}");
                assert!(bit_identical(&all_reals(&fmu, c), &before), "{kind}: {what} changed a value");
            }
            // A mixed set with one bad value changes nothing.
            let vrs = [input, input];
            assert_eq!(f.fmi2SetReal(c, vrs.as_ptr(), 2, [value * 1.01, f64::NAN].as_ptr()), ERROR);
            env.take();
            for x in [c, twin] {
                assert_eq!(f.fmi2DoStep(x, 1e-3, 1e-3, 1), OK, "{kind}: still steppable");
            }
            assert!(
                bit_identical(&all_reals(&fmu, c), &all_reals(&fmu, twin)),
                "{kind}: the rejected calls left a trace"
            );
            // A stale or foreign handle is refused without touching memory.
            assert_eq!(f.fmi2DoStep(0xdead_beef as fmi2Component, 0.0, 1e-3, 1), ERROR);
            assert_eq!(f.fmi2DoStep(null_mut(), 0.0, 1e-3, 1), ERROR);
            f.fmi2FreeInstance(c);
            assert_eq!(f.fmi2DoStep(c, 2e-3, 1e-3, 1), ERROR, "freed handle");
            let mut v = 0.0;
            assert_eq!(f.fmi2GetReal(c, &output, 1, &mut v), ERROR, "freed handle");
            f.fmi2FreeInstance(c); // double free is harmless
            f.fmi2FreeInstance(null_mut());
            f.fmi2FreeInstance(twin);
        }
    }
}

/// Steps far outside any sensible size: each FMU answers in bounded time,
/// with fmi2OK and finite outputs, or fmi2Error and one line saying why.
#[test]
fn huge_and_tiny_steps_end_in_a_defined_status() {
    for fmu in Fmu::all() {
        let kind = fmu.kind.name();
        let f = fmu.c();
        for h in [1e300, f64::MAX, 1e30, f64::MIN_POSITIVE, 5e-324, 1e-300] {
            let env = LogEnv::new(None);
            let c = initialized(&fmu, &env);
            let start = std::time::Instant::now();
            let s = unsafe { f.fmi2DoStep(c, 0.0, h, 1) };
            let took = start.elapsed();
            let log = env.take();
            assert!(took.as_secs_f64() < 5.0, "{kind}: h = {h:e} took {took:?}");
            match s {
                OK => {
                    assert!(errors(&log).is_empty(), "{kind}: {log:?}");
                    assert!(
                        all_reals(&fmu, c).iter().all(|v| v.is_finite()),
                        "{kind}: h = {h:e}: fmi2OK with a non-finite value"
                    );
                    assert_eq!(last_time(&fmu, c), Some(h), "{kind}: time advanced by h");
                }
                ERROR => {
                    assert_eq!(errors(&log).len(), 1, "{kind}: h = {h:e}: {log:?}");
                    assert_eq!(last_time(&fmu, c), None, "{kind}: Error state: no step status");
                }
                other => panic!("{kind}: h = {h:e}: status {other}, log {log:?}"),
            }
            unsafe { f.fmi2FreeInstance(c) };
        }
    }
}

#[test]
fn communication_point_is_compared_with_a_tolerance() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let f = fmu.c();
    unsafe {
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(f.fmi2DoStep(c, t, 0.01, 1), OK);
            t += 0.01;
        }
        // fmpy computes t = k*h and passes 0.10000000000000003 here.
        assert_eq!(f.fmi2DoStep(c, 0.10000000000000003, 0.01, 1), OK, "{:?}", env.take());
        assert_eq!(f.fmi2DoStep(c, 0.2, 0.01, 1), ERROR, "a real gap is refused");
        f.fmi2FreeInstance(c);
    }
}

#[test]
fn stop_time_is_enforced() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = ready(&fmu, &env);
    let f = fmu.c();
    unsafe {
        assert_eq!(f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 0.01), OK);
        assert_eq!(f.fmi2EnterInitializationMode(c), OK);
        assert_eq!(f.fmi2ExitInitializationMode(c), OK);
        assert_eq!(f.fmi2DoStep(c, 0.0, 0.01, 1), OK);
        assert_eq!(f.fmi2DoStep(c, 0.01, 0.01, 1), ERROR);
        assert!(errors(&env.take()).iter().any(|m| m.contains("stopTime")));
        f.fmi2FreeInstance(c);
    }
}

type Call<'a> = Box<dyn Fn(fmi2Component) -> fmi2Status + 'a>;

/// The FMI 2.0 section 4.2.4 calling-sequence table for co-simulation,
/// written out here independently of the library's own table (and checked
/// against the Modelica Association's Reference FMUs' state masks):
/// (function, the states it is allowed in, its status there, the call).
/// `I N S T E` = Instantiated, Initialization Mode, Step Complete,
/// Terminated, Error; the letter means "allowed".
fn calling_sequence_table(fmu: &Fmu) -> Vec<(&'static str, &'static str, fmi2Status, Call<'_>)> {
    let f = fmu.c();
    let (input, value) = fmu.real_input();
    let output = fmu.first(Causality::Output, BaseType::Real);
    vec![
        ("fmi2SetDebugLogging", "INSTE", OK, Box::new(move |c| unsafe { f.fmi2SetDebugLogging(c, 1, 0, null()) })),
        ("fmi2SetupExperiment", "I", OK, Box::new(move |c| unsafe { f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) })),
        ("fmi2EnterInitializationMode", "I", OK, Box::new(move |c| unsafe { f.fmi2EnterInitializationMode(c) })),
        ("fmi2ExitInitializationMode", "N", OK, Box::new(move |c| unsafe { f.fmi2ExitInitializationMode(c) })),
        ("fmi2Terminate", "S", OK, Box::new(move |c| unsafe { f.fmi2Terminate(c) })),
        ("fmi2Reset", "INSTE", OK, Box::new(move |c| unsafe { f.fmi2Reset(c) })),
        (
            "fmi2GetReal",
            "NSTE",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 0.0;
                f.fmi2GetReal(c, &output, 1, &mut v)
            }),
        ),
        ("fmi2GetInteger", "NSTE", OK, Box::new(move |c| unsafe { f.fmi2GetInteger(c, null(), 0, null_mut()) })),
        ("fmi2GetBoolean", "NSTE", OK, Box::new(move |c| unsafe { f.fmi2GetBoolean(c, null(), 0, null_mut()) })),
        ("fmi2GetString", "NSTE", OK, Box::new(move |c| unsafe { f.fmi2GetString(c, null(), 0, null_mut()) })),
        ("fmi2SetReal", "INS", OK, Box::new(move |c| unsafe { f.fmi2SetReal(c, &input, 1, &value) })),
        ("fmi2SetInteger", "INS", OK, Box::new(move |c| unsafe { f.fmi2SetInteger(c, null(), 0, null()) })),
        ("fmi2SetBoolean", "INS", OK, Box::new(move |c| unsafe { f.fmi2SetBoolean(c, null(), 0, null()) })),
        ("fmi2SetString", "INS", OK, Box::new(move |c| unsafe { f.fmi2SetString(c, null(), 0, null()) })),
        (
            "fmi2GetFMUstate",
            "INSTE",
            OK,
            Box::new(move |c| unsafe {
                let mut s: fmi2FMUstate = null_mut();
                f.fmi2GetFMUstate(c, &mut s)
            }),
        ),
        (
            "fmi2SetFMUstate+Free",
            "INSTE",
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
            "INSTE",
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
                a.max(b).max(d).max(e)
            }),
        ),
        // Declared unsupported by the capability flags: refused in every state.
        (
            "fmi2GetDirectionalDerivative",
            "",
            OK,
            Box::new(move |c| unsafe { f.fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()) }),
        ),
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
        ("fmi2DoStep", "S", OK, Box::new(move |c| unsafe { f.fmi2DoStep(c, 0.0, 1e-3, 1) })),
        // Only while an asynchronous step is pending, which never happens.
        ("fmi2CancelStep", "", OK, Box::new(move |c| unsafe { f.fmi2CancelStep(c) })),
        (
            "fmi2GetStatus",
            "ST",
            DISCARD,
            Box::new(move |c| unsafe {
                let mut v = 0;
                f.fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut v)
            }),
        ),
        (
            "fmi2GetRealStatus",
            "ST",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 0.0;
                f.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v)
            }),
        ),
        (
            "fmi2GetIntegerStatus",
            "ST",
            DISCARD,
            Box::new(move |c| unsafe {
                let mut v = 0;
                f.fmi2GetIntegerStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut v)
            }),
        ),
        (
            "fmi2GetBooleanStatus",
            "ST",
            OK,
            Box::new(move |c| unsafe {
                let mut v = 1;
                f.fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut v)
            }),
        ),
        (
            "fmi2GetStringStatus",
            "ST",
            DISCARD,
            Box::new(move |c| unsafe {
                let mut v: fmi2String = null();
                f.fmi2GetStringStatus(c, fmi2StatusKind_fmi2PendingStatus, &mut v)
            }),
        ),
        // Model Exchange only: refused everywhere.
        ("fmi2EnterEventMode", "", OK, Box::new(move |c| unsafe { f.fmi2EnterEventMode(c) })),
        ("fmi2NewDiscreteStates", "", OK, Box::new(move |c| unsafe { f.fmi2NewDiscreteStates(c, null_mut()) })),
        ("fmi2EnterContinuousTimeMode", "", OK, Box::new(move |c| unsafe { f.fmi2EnterContinuousTimeMode(c) })),
        (
            "fmi2CompletedIntegratorStep",
            "",
            OK,
            Box::new(move |c| unsafe { f.fmi2CompletedIntegratorStep(c, 1, null_mut(), null_mut()) }),
        ),
        ("fmi2SetTime", "", OK, Box::new(move |c| unsafe { f.fmi2SetTime(c, 0.0) })),
        ("fmi2SetContinuousStates", "", OK, Box::new(move |c| unsafe { f.fmi2SetContinuousStates(c, null(), 0) })),
        ("fmi2GetDerivatives", "", OK, Box::new(move |c| unsafe { f.fmi2GetDerivatives(c, null_mut(), 0) })),
        ("fmi2GetEventIndicators", "", OK, Box::new(move |c| unsafe { f.fmi2GetEventIndicators(c, null_mut(), 0) })),
        ("fmi2GetContinuousStates", "", OK, Box::new(move |c| unsafe { f.fmi2GetContinuousStates(c, null_mut(), 0) })),
        (
            "fmi2GetNominalsOfContinuousStates",
            "",
            OK,
            Box::new(move |c| unsafe { f.fmi2GetNominalsOfContinuousStates(c, null_mut(), 0) }),
        ),
    ]
}

/// Every fmi2 function that takes an instance, in every state a
/// synchronous slave reaches (Error through a step the model refuses), for
/// each of our FMUs: allowed calls succeed without an error line, refused
/// ones answer fmi2Error with exactly one line that names the function, and
/// a refused call leaves the instance in its state.
#[test]
fn every_function_in_every_state_of_every_fmu() {
    let mut checked = 0;
    for fmu in Fmu::all() {
        let kind = fmu.kind.name();
        let f = fmu.c();
        let table = calling_sequence_table(&fmu);
        let env = LogEnv::new(None);
        for (name, allowed, ok_status, call) in &table {
            for st in St::ALL {
                let c = reach(&fmu, &env, st).unwrap_or_else(|| panic!("{kind} cannot reach {st:?}"));
                let status = call(c);
                let log = env.take();
                // The controller reaches Error through an overflow that left
                // NaN in its state. FMU states are saved in a binary format
                // that keeps NaN, so the FMU-state rows hold for it as for
                // the others: the state it hands out loads back (the
                // compound rows set and deserialize it).
                if allowed.contains(st.letter()) {
                    assert_eq!(status, *ok_status, "{kind}: {name} in {st:?} should be accepted; log {log:?}");
                    assert!(errors(&log).is_empty(), "{kind}: {name} in {st:?}: {log:?}");
                } else {
                    assert_eq!(status, ERROR, "{kind}: {name} in {st:?} must be refused");
                    let errs = errors(&log);
                    assert_eq!(errs.len(), 1, "{kind}: {name} in {st:?}: one log line saying why, got {log:?}");
                    assert!(errs[0].starts_with(name.split('+').next().unwrap()), "{kind}: {name}: {}", errs[0]);
                    assert_state_is(&fmu, &env, c, st, &format!("after a refused {name}"));
                }
                unsafe { f.fmi2FreeInstance(c) };
                checked += 1;
            }
        }
    }
    // 44 functions, less the 4 without an instance (GetTypesPlatform,
    // GetVersion, Instantiate, FreeInstance: tested elsewhere), with
    // Set+FreeFMUstate in one row and the three serialization calls in one.
    assert_eq!(checked, 3 * (44 - 4 - 1 - 2) * St::ALL.len());
}

/// Probe which state an instance is in, through calls whose verdicts tell
/// the states apart: DoStep only in Step Complete, ExitInitializationMode
/// only in Initialization Mode, SetupExperiment only in Instantiated,
/// Terminate in Step Complete, GetRealStatus in Step Complete and
/// Terminated. A throw-away FMU state keeps the probe from changing it.
fn assert_state_is(fmu: &Fmu, env: &LogEnv, c: fmi2Component, st: St, when: &str) {
    let kind = fmu.kind.name();
    let f = fmu.c();
    unsafe {
        let mut saved: fmi2FMUstate = null_mut();
        // Every state can be saved, also a model spoilt by a failed step.
        assert_eq!(f.fmi2GetFMUstate(c, &mut saved), OK, "{kind} {when}: GetFMUstate refused: {:?}", env.take());
        let mut t = 0.0;
        let probe = |call: &dyn Fn() -> fmi2Status| {
            let accepted = call() == OK;
            assert_eq!(f.fmi2SetFMUstate(c, saved), OK, "{kind} {when}: {:?}", env.take());
            accepted
        };
        let verdicts = [
            probe(&|| f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)),
            probe(&|| f.fmi2ExitInitializationMode(c)),
            probe(&|| {
                let mut time = 0.0;
                f.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut time)
            }),
        ];
        let terminated = probe(&|| f.fmi2Terminate(c));
        if verdicts[2] {
            t = last_time(fmu, c).expect("time");
        }
        let steps = probe(&|| f.fmi2DoStep(c, t, 1e-3, 1));
        assert_eq!(f.fmi2FreeFMUstate(c, &mut saved), OK);
        let found = match (verdicts, terminated, steps) {
            ([true, false, false], false, false) => St::Instantiated,
            ([false, true, false], false, false) => St::Init,
            ([false, false, true], true, true) => St::Step,
            ([false, false, true], false, false) => St::Terminated,
            ([false, false, false], false, false) => St::Error,
            other => panic!("{kind} {when}: verdicts {other:?} fit no state"),
        };
        assert_eq!(found, st, "{kind} {when}");
    }
    env.take();
}

#[test]
fn every_fmi2_function_is_in_the_export_list() {
    // fmi2Functions.h of FMI 2.0.
    let standard = [
        "fmi2GetTypesPlatform",
        "fmi2GetVersion",
        "fmi2SetDebugLogging",
        "fmi2Instantiate",
        "fmi2FreeInstance",
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2Terminate",
        "fmi2Reset",
        "fmi2GetReal",
        "fmi2GetInteger",
        "fmi2GetBoolean",
        "fmi2GetString",
        "fmi2SetReal",
        "fmi2SetInteger",
        "fmi2SetBoolean",
        "fmi2SetString",
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative",
        "fmi2EnterEventMode",
        "fmi2NewDiscreteStates",
        "fmi2EnterContinuousTimeMode",
        "fmi2CompletedIntegratorStep",
        "fmi2SetTime",
        "fmi2SetContinuousStates",
        "fmi2GetDerivatives",
        "fmi2GetEventIndicators",
        "fmi2GetContinuousStates",
        "fmi2GetNominalsOfContinuousStates",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2DoStep",
        "fmi2CancelStep",
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus",
        "fmi2GetStringStatus",
    ];
    assert_eq!(standard.len(), 44);
    let mut expected = standard.to_vec();
    expected.sort_unstable();
    // The call table the state machine and the importer work from names
    // the same 44.
    let mut calls: Vec<&str> = mgfmu_fmi2::Call::ALL.iter().map(|c| c.name()).collect();
    calls.sort_unstable();
    assert_eq!(calls, expected);

    // Each binary packed into an FMU exports exactly these, and nothing
    // else: every defined dynamic symbol is a function of the standard.
    for fmu in Fmu::all() {
        let so = fmu.so_path();
        let out = std::process::Command::new("nm")
            .args(["-D", "--defined-only"])
            .arg(&so)
            .output()
            .expect("nm (binutils) runs");
        assert!(out.status.success(), "nm {}: {}", so.display(), String::from_utf8_lossy(&out.stderr));
        let symbols = String::from_utf8_lossy(&out.stdout);
        let mut defined: Vec<(&str, &str)> = symbols
            .lines()
            .filter_map(|l| {
                let mut parts = l.split_whitespace().rev();
                let (name, kind) = (parts.next()?, parts.next()?);
                Some((kind, name))
            })
            .collect();
        defined.sort_unstable_by_key(|&(_, name)| name);
        let not_code: Vec<_> = defined.iter().filter(|&&(kind, _)| kind != "T").collect();
        assert!(not_code.is_empty(), "{}: symbols that are not functions: {not_code:?}", so.display());
        let names: Vec<&str> = defined.iter().map(|&(_, name)| name).collect();
        assert_eq!(names, expected, "{}: the dynamic symbol table", so.display());
        // And the loader finds every one of them.
        assert_eq!(fmu.library.missing(true, true), vec![], "{}", so.display());
    }
}

/// Each FMU's binary holds its own model and the export layer only: no
/// other model's code and none of the importer's, master's or command
/// line's crates (the cdylib crate's dependency tree, and the symbols of
/// the binary the FMU carries).
#[test]
fn each_fmu_binary_holds_its_own_model_only() {
    let foreign_crates = ["clap", "plotters", "indicatif", "zip", "fmi", "fmi-sys", "libloading", "tempfile"];
    let models = ["mgfmu_attack", "mgfmu_controller", "mgfmu_plant"];
    let others = ["mgfmu_master", "mgfmu_import", "mgfmu_check", "mgfmu_package", "mgfmu_system"];
    for fmu in Fmu::all() {
        let package = format!("mgfmu-{}-fmu", fmu.kind.name());
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let out = std::process::Command::new(cargo)
            .args(["tree", "--offline", "-e", "normal", "--prefix", "none", "-p", &package])
            .current_dir(mgfmu_testkit::workspace_root())
            .output()
            .expect("run cargo tree");
        assert!(out.status.success(), "cargo tree -p {package}: {}", String::from_utf8_lossy(&out.stderr));
        let tree = String::from_utf8_lossy(&out.stdout);
        let crates: std::collections::BTreeSet<&str> =
            tree.lines().filter_map(|l| l.split_whitespace().next()).collect();
        assert!(crates.contains(&*format!("mgfmu-{}", fmu.kind.name())), "{package}: {crates:?}");
        for c in foreign_crates.iter().chain(&["mgfmu-master", "mgfmu-import", "mgfmu-check", "mgfmu-package"]) {
            assert!(!crates.contains(c), "{package} depends on {c}: {crates:?}");
        }

        let nm = std::process::Command::new("nm").arg(fmu.so_path()).output().expect("run nm");
        assert!(nm.status.success(), "nm {}", fmu.so_path().display());
        let symbols = String::from_utf8_lossy(&nm.stdout);
        let own = format!("mgfmu_{}", fmu.kind.name());
        assert!(symbols.contains(&own), "{}: no {own} symbols", fmu.kind.name());
        for other in models.iter().filter(|m| **m != own).chain(&others) {
            assert!(!symbols.contains(other), "{}: the binary holds {other} code", fmu.kind.name());
        }
    }
}

#[test]
fn debug_logging_categories_filter_messages() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let calls = cstr("logCalls");
    let cats = [calls.as_ptr()];
    let f = fmu.c();
    unsafe {
        assert_eq!(f.fmi2SetDebugLogging(c, 1, 1, cats.as_ptr()), OK);
        assert_eq!(f.fmi2DoStep(c, 0.0, 1e-3, 1), OK);
        let log = env.take();
        assert!(log.iter().any(|r| r.category == "logCalls" && r.message.starts_with("fmi2DoStep")), "{log:?}");
        assert_eq!(f.fmi2SetDebugLogging(c, 0, 0, null()), OK);
        env.take(); // the trace of the call that switched tracing off
        assert_eq!(f.fmi2DoStep(c, 1e-3, 1e-3, 1), OK);
        assert!(env.take().is_empty(), "logging off: no messages");
        // Errors still reach the master with logging off.
        assert_eq!(f.fmi2DoStep(c, 1e-3, 1e-3, 1), ERROR);
        assert_eq!(errors(&env.take()).len(), 1);
        f.fmi2FreeInstance(c);
    }
}

/// Drive an instance through a deterministic input sequence (every Real
/// input near its start value, perturbed by a signal that depends on
/// `seed`) and return every Real output after every step.
fn trajectory(fmu: &Fmu, seed: u32, steps: usize) -> Vec<f64> {
    let env = LogEnv::new(None);
    let c = initialized(fmu, &env);
    let f = fmu.c();
    let real = |causality| -> Vec<(u32, f64)> {
        fmu.table
            .iter()
            .filter(|v| v.causality == causality && v.ty == BaseType::Real)
            .map(|v| (v.vr, v.start.as_ref().and_then(Start::as_f64).unwrap_or(0.0)))
            .collect()
    };
    let inputs = real(Causality::Input);
    let outputs: Vec<u32> = real(Causality::Output).into_iter().map(|(vr, _)| vr).collect();
    let vrs: Vec<u32> = inputs.iter().map(|&(vr, _)| vr).collect();
    let mut result = Vec::with_capacity(steps * outputs.len());
    let h = 1e-3;
    let mut u = vec![0.0; inputs.len()];
    let mut y = vec![0.0; outputs.len()];
    for k in 0..steps {
        let t = k as f64 * h;
        for (j, (x, &(_, start))) in u.iter_mut().zip(&inputs).enumerate() {
            let wiggle = 1e-3 * (t * (j as f64 + 1.0) + seed as f64).sin();
            *x = start * (1.0 + wiggle) + wiggle;
        }
        unsafe {
            assert_eq!(f.fmi2SetReal(c, vrs.as_ptr(), vrs.len(), u.as_ptr()), OK, "{:?}", env.take());
            assert_eq!(f.fmi2DoStep(c, t, h, 1), OK, "{:?}", env.take());
            assert_eq!(f.fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()), OK);
        }
        result.extend_from_slice(&y);
    }
    unsafe { f.fmi2FreeInstance(c) };
    result
}

fn bit_identical(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// Eight instances of the three FMUs, each with its own inputs, stepped on
/// eight threads at once, give bit for bit what they give one after the
/// other: instances share no mutable state (the registry only hands out
/// handles), and the models' arithmetic does not depend on the thread.
#[test]
fn eight_instances_on_eight_threads_match_one_after_the_other() {
    let fmus = Fmu::all();
    let mix = [
        Kind::Attack,
        Kind::Controller,
        Kind::Plant,
        Kind::Controller,
        Kind::Plant,
        Kind::Attack,
        Kind::Controller,
        Kind::Plant,
    ];
    let runs: Vec<(&Fmu, u32)> =
        mix.iter().enumerate().map(|(i, &k)| (fmus.iter().find(|f| f.kind == k).unwrap(), i as u32)).collect();
    const STEPS: usize = 1000;
    let sequential: Vec<Vec<f64>> = runs.iter().map(|&(fmu, seed)| trajectory(fmu, seed, STEPS)).collect();
    let barrier = std::sync::Barrier::new(runs.len());
    let parallel: Vec<Vec<f64>> = std::thread::scope(|s| {
        let handles: Vec<_> = runs
            .iter()
            .map(|&(fmu, seed)| {
                let barrier = &barrier;
                s.spawn(move || {
                    // All eight start together, so their steps interleave.
                    barrier.wait();
                    trajectory(fmu, seed, STEPS)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("no panic")).collect()
    });
    for (i, ((fmu, seed), (p, q))) in runs.iter().zip(parallel.iter().zip(&sequential)).enumerate() {
        assert!(!q.is_empty() && q.iter().all(|v| v.is_finite()), "run {i}");
        assert!(
            bit_identical(p, q),
            "run {i} ({} seed {seed}) differs between threaded and sequential",
            fmu.kind.name()
        );
    }
    // The seeds matter: two runs of one FMU with different inputs differ,
    // so agreement above is not agreement of constant outputs.
    assert!(!bit_identical(&sequential[1], &sequential[3]), "controller runs with different inputs");
    assert!(!bit_identical(&sequential[2], &sequential[4]), "plant runs with different inputs");
    assert!(!bit_identical(&sequential[0], &sequential[5]), "attack runs with different inputs");
}

#[test]
fn fmu_state_rolls_back_and_survives_serialization() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let tx = fmu.vr("tx[4].omega");
    let rx = fmu.vr("rx[1,4].omega");
    let f = fmu.c();
    unsafe {
        assert_eq!(f.fmi2SetReal(c, &tx, 1, &310.0), OK);
        assert_eq!(f.fmi2DoStep(c, 0.0, 0.5, 1), OK);
        let mut saved: fmi2FMUstate = null_mut();
        assert_eq!(f.fmi2GetFMUstate(c, &mut saved), OK);
        let mut size = 0;
        assert_eq!(f.fmi2SerializedFMUstateSize(c, saved, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(f.fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr(), size), OK);
        assert_eq!(f.fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr(), size - 1), ERROR, "wrong size refused");
        env.take();

        assert_eq!(f.fmi2SetReal(c, &tx, 1, &300.0), OK);
        assert_eq!(f.fmi2DoStep(c, 0.5, 0.5, 1), OK);
        assert_eq!(get_real(&fmu, c, rx), 300.0);

        assert_eq!(f.fmi2SetFMUstate(c, saved), OK);
        assert_eq!(get_real(&fmu, c, rx), 310.0, "outputs rolled back");
        let mut t = 0.0;
        assert_eq!(f.fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t), OK);
        assert_eq!(t, 0.5, "time rolled back");
        assert_eq!(f.fmi2DoStep(c, 0.5, 0.5, 1), OK, "steps on from the restored time");

        // Deserialize into a second instance of the same FMU.
        let env2 = LogEnv::new(None);
        let c2 = initialized(&fmu, &env2);
        let mut restored: fmi2FMUstate = null_mut();
        assert_eq!(f.fmi2DeSerializeFMUstate(c2, bytes.as_ptr(), size, &mut restored), OK);
        assert_eq!(f.fmi2SetFMUstate(c2, restored), OK);
        assert_eq!(get_real(&fmu, c2, rx), 310.0);
        // Garbage bytes are refused.
        let junk = [1 as fmi2Byte, 2, 3];
        let mut none: fmi2FMUstate = null_mut();
        assert_eq!(f.fmi2DeSerializeFMUstate(c2, junk.as_ptr(), 3, &mut none), ERROR);
        assert!(none.is_null());

        assert_eq!(f.fmi2FreeFMUstate(c, &mut saved), OK);
        assert!(saved.is_null());
        assert_eq!(f.fmi2SetFMUstate(c, 1 as fmi2FMUstate), ERROR, "freed state refused");
        f.fmi2FreeInstance(c);
        f.fmi2FreeInstance(c2);
    }
}

#[test]
fn reset_returns_to_start_values() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let tx = fmu.vr("tx[1].omega");
    let rx = fmu.vr("rx[2,1].omega");
    let f = fmu.c();
    unsafe {
        assert_eq!(f.fmi2SetReal(c, &tx, 1, &100.0), OK);
        assert_eq!(f.fmi2DoStep(c, 0.0, 0.1, 1), OK);
        assert_eq!(f.fmi2Reset(c), OK);
        assert_eq!(f.fmi2EnterInitializationMode(c), OK);
        assert_eq!(f.fmi2ExitInitializationMode(c), OK);
        assert_eq!(get_real(&fmu, c, rx), 314.0, "pass-through of the start value after reset");
        assert_eq!(f.fmi2DoStep(c, 0.0, 0.1, 1), OK, "time restarts at 0");
        f.fmi2FreeInstance(c);
    }
}

/// A handle stays dead after its slot is reused, also when the registry
/// gave its tables back in between (no instance live).
#[test]
fn a_freed_handle_never_reaches_a_later_instance() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let f = fmu.c();
    let mut dead = Vec::new();
    for _ in 0..20 {
        let c = initialized(&fmu, &env);
        unsafe { f.fmi2FreeInstance(c) };
        dead.push(c);
    }
    let live = initialized(&fmu, &env);
    unsafe {
        for &c in &dead {
            assert_ne!(c, live);
            assert_eq!(f.fmi2DoStep(c, 0.0, 1e-3, 1), ERROR);
        }
        assert!(env.take().is_empty(), "dead handles have no logger");
        assert_eq!(f.fmi2DoStep(live, 0.0, 1e-3, 1), OK);
        f.fmi2FreeInstance(live);
    }
}
