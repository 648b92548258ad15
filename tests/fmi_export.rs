//! The FMI 2.0 export layer through its C interface, on the exported attack
//! FMU: instantiation checks, the state machine, hostile arguments, FMU
//! states, threads, and the shared library's symbol table.

mod common;

use fmi_sys::fmi2::*;
use mgfmu::export::ffi::*;
use mgfmu::import_log::{LogEnv, LogRecord};
use mgfmu::models::Kind;
use std::ffi::CString;
use std::path::PathBuf;
use std::ptr::{null, null_mut};

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;

struct Unpacked {
    _dir: tempfile::TempDir,
    root: PathBuf,
    xml: String,
    guid: String,
}

impl Unpacked {
    fn resource_uri(&self) -> String {
        format!("file://{}/resources", self.root.display())
    }
    fn vr(&self, name: &str) -> u32 {
        common::value_reference(&self.xml, name)
    }
}

fn attack_fmu() -> Unpacked {
    let (dir, fmus) = common::export(&[Kind::Attack]);
    let root = common::unpack(&fmus[0], &dir.path().join("unpacked"));
    let xml = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
    let guid = common::xml_attr(&xml, "guid");
    Unpacked { _dir: dir, root, xml, guid }
}

fn cstr(s: &str) -> CString {
    CString::new(s).unwrap()
}

/// Instantiate with a capturing logger; the LogEnv must outlive the instance.
fn instantiate(_fmu: &Unpacked, env: &LogEnv, guid: &str, location: &str) -> fmi2Component {
    let callbacks = env.callbacks();
    let (name, guid, location) = (cstr("attack1"), cstr(guid), cstr(location));
    unsafe {
        fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), location.as_ptr(), &callbacks, 0, 0)
    }
}

fn ready(fmu: &Unpacked, env: &LogEnv) -> fmi2Component {
    let c = instantiate(fmu, env, &fmu.guid, &fmu.resource_uri());
    assert!(!c.is_null(), "instantiate failed: {:?}", env.take());
    c
}

fn initialized(fmu: &Unpacked, env: &LogEnv) -> fmi2Component {
    let c = ready(fmu, env);
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
    c
}

fn errors(records: &[LogRecord]) -> Vec<&str> {
    records.iter().filter(|r| r.status == ERROR as i32).map(|r| r.message.as_str()).collect()
}

fn get_real(c: fmi2Component, vr: u32) -> f64 {
    let mut v = f64::NAN;
    assert_eq!(unsafe { fmi2GetReal(c, &vr, 1, &mut v) }, OK);
    v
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
    unsafe {
        let me = fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2ModelExchange, guid.as_ptr(), loc.as_ptr(), &callbacks, 0, 0);
        assert!(me.is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("Co-Simulation only")));
        assert!(fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, null(), loc.as_ptr(), &callbacks, 0, 0).is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("fmuGUID is NULL")));
        assert!(fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), null(), &callbacks, 0, 0).is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("fmuResourceLocation is NULL")));
        assert!(fmi2Instantiate(null(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), loc.as_ptr(), &callbacks, 0, 0).is_null());
        assert!(errors(&env.take()).iter().any(|m| m.contains("instanceName is NULL")));
        // No callbacks at all: nothing to log to, and no crash.
        assert!(fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), loc.as_ptr(), null(), 0, 0).is_null());
    }
    let missing = instantiate(&fmu, &env, &fmu.guid, "file:///nonexistent/resources");
    assert!(missing.is_null());
    assert!(errors(&env.take()).iter().any(|m| m.contains("cannot read") && m.contains("mgfmu.toml")));
}

#[test]
fn resource_location_is_a_percent_encoded_file_uri() {
    let fmu = attack_fmu();
    let odd = fmu.root.parent().unwrap().join("with space%and#hash");
    std::fs::rename(&fmu.root, &odd).unwrap();
    let encoded = odd.display().to_string().replace('%', "%25").replace(' ', "%20").replace('#', "%23");
    let env = LogEnv::new(None);
    for uri in [format!("file://{encoded}/resources"), format!("file:{encoded}/resources/"), format!("file://localhost{encoded}/resources")] {
        let c = instantiate(&fmu, &env, &fmu.guid, &uri);
        assert!(!c.is_null(), "{uri}: {:?}", env.take());
        unsafe { fmi2FreeInstance(c) };
    }
}

#[test]
fn get_types_platform_and_version() {
    unsafe {
        assert_eq!(std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(), "default");
        assert_eq!(std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
    }
}

#[test]
fn hostile_arguments_get_error_and_a_log_line_and_leave_the_instance_intact() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let tx = fmu.vr("tx[1].omega");
    let rx = fmu.vr("rx[2,1].omega");
    unsafe {
        assert_eq!(fmi2SetReal(c, &tx, 1, &313.5), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), OK);
        assert_eq!(get_real(c, rx), 313.5);
        let cases: Vec<(&str, Box<dyn Fn() -> fmi2Status>)> = vec![
            ("NaN input", Box::new(|| fmi2SetReal(c, &tx, 1, &f64::NAN))),
            ("infinite input", Box::new(|| fmi2SetReal(c, &tx, 1, &f64::INFINITY))),
            ("unknown vr", Box::new(|| fmi2SetReal(c, &999_999, 1, &1.0))),
            ("unknown vr get", Box::new(|| {
                let mut v = 0.0;
                fmi2GetReal(c, &999_999, 1, &mut v)
            })),
            ("NULL vr", Box::new(|| fmi2SetReal(c, null(), 1, &1.0))),
            ("NULL value", Box::new(|| fmi2GetReal(c, &tx, 1, null_mut()))),
            ("type mismatch", Box::new(|| fmi2SetInteger(c, &tx, 1, &1))),
            ("set an output", Box::new(|| fmi2SetReal(c, &rx, 1, &1.0))),
            ("negative step", Box::new(|| fmi2DoStep(c, 1e-3, -1e-3, 1))),
            ("zero step", Box::new(|| fmi2DoStep(c, 1e-3, 0.0, 1))),
            ("NaN step", Box::new(|| fmi2DoStep(c, 1e-3, f64::NAN, 1))),
            ("wrong communication point", Box::new(|| fmi2DoStep(c, 0.5, 1e-3, 1))),
            ("string vr", Box::new(|| {
                let mut s: fmi2String = null();
                fmi2GetString(c, &tx, 1, &mut s)
            })),
            ("NULL FMU state", Box::new(|| fmi2SetFMUstate(c, 12345 as fmi2FMUstate))),
            ("unknown category", Box::new(|| {
                let cat = cstr("noSuchCategory");
                let cats = [cat.as_ptr()];
                fmi2SetDebugLogging(c, 1, 1, cats.as_ptr())
            })),
        ];
        for (what, call) in &cases {
            assert_eq!(call(), ERROR, "{what}");
            let log = env.take();
            assert_eq!(errors(&log).len(), 1, "{what}: exactly one error line, got {log:?}");
        }
        // A mixed set with one bad value changes nothing.
        let vrs = [tx, fmu.vr("tx[2].omega")];
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 2, [1.0, f64::NAN].as_ptr()), ERROR);
        env.take();
        assert_eq!(fmi2DoStep(c, 1e-3, 1e-3, 1), OK, "still steppable");
        assert_eq!(get_real(c, rx), 313.5, "the rejected values did not reach the model");
        // A stale or foreign handle is refused without touching memory.
        assert_eq!(fmi2DoStep(0xdead_beef as fmi2Component, 0.0, 1e-3, 1), ERROR);
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 1e-3, 1), ERROR);
        fmi2FreeInstance(c);
        assert_eq!(fmi2DoStep(c, 2e-3, 1e-3, 1), ERROR, "freed handle");
        fmi2FreeInstance(c); // double free is harmless
    }
}

#[test]
fn communication_point_is_compared_with_a_tolerance() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    unsafe {
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(fmi2DoStep(c, t, 0.01, 1), OK);
            t += 0.01;
        }
        // fmpy computes t = k*h and passes 0.10000000000000003 here.
        assert_eq!(fmi2DoStep(c, 0.10000000000000003, 0.01, 1), OK, "{:?}", env.take());
        assert_eq!(fmi2DoStep(c, 0.2, 0.01, 1), ERROR, "a real gap is refused");
        fmi2FreeInstance(c);
    }
}

#[test]
fn stop_time_is_enforced() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = ready(&fmu, &env);
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 0.01), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, 1), OK);
        assert_eq!(fmi2DoStep(c, 0.01, 0.01, 1), ERROR);
        assert!(errors(&env.take()).iter().any(|m| m.contains("stopTime")));
        fmi2FreeInstance(c);
    }
}

/// The states a synchronous slave reaches through the C interface.
#[derive(Debug, Clone, Copy, PartialEq)]
enum St {
    Instantiated,
    Init,
    Step,
    Terminated,
}

fn reach(fmu: &Unpacked, env: &LogEnv, st: St) -> fmi2Component {
    let c = ready(fmu, env);
    unsafe {
        if st != St::Instantiated {
            assert_eq!(fmi2EnterInitializationMode(c), OK);
        }
        if matches!(st, St::Step | St::Terminated) {
            assert_eq!(fmi2ExitInitializationMode(c), OK);
        }
        if st == St::Terminated {
            assert_eq!(fmi2Terminate(c), OK);
        }
    }
    env.take();
    c
}

/// Every fmi2 function in every reachable state, against the FMI 2.0
/// section 4.2.4 calling-sequence table written out here independently of
/// the library's own table. `I N S T` = Instantiated, Initialization Mode,
/// Step Complete, Terminated; the letter means "allowed".
#[test]
fn every_function_in_every_state() {
    let fmu = attack_fmu();
    let tx = fmu.vr("tx[1].omega");
    let rx = fmu.vr("rx[2,1].omega");
    type Call = Box<dyn Fn(fmi2Component) -> fmi2Status>;
    // (function, allowed states, status when allowed, the call)
    let table: Vec<(&str, &str, fmi2Status, Call)> = vec![
        ("fmi2SetDebugLogging", "INST", OK, Box::new(|c| unsafe { fmi2SetDebugLogging(c, 1, 0, null()) })),
        ("fmi2SetupExperiment", "I", OK, Box::new(|c| unsafe { fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) })),
        ("fmi2EnterInitializationMode", "I", OK, Box::new(|c| unsafe { fmi2EnterInitializationMode(c) })),
        ("fmi2ExitInitializationMode", "N", OK, Box::new(|c| unsafe { fmi2ExitInitializationMode(c) })),
        ("fmi2Terminate", "S", OK, Box::new(|c| unsafe { fmi2Terminate(c) })),
        ("fmi2Reset", "INST", OK, Box::new(|c| unsafe { fmi2Reset(c) })),
        ("fmi2GetReal", "NST", OK, Box::new(move |c| unsafe {
            let mut v = 0.0;
            fmi2GetReal(c, &rx, 1, &mut v)
        })),
        ("fmi2GetInteger", "NST", OK, Box::new(|c| unsafe { fmi2GetInteger(c, null(), 0, null_mut()) })),
        ("fmi2GetBoolean", "NST", OK, Box::new(|c| unsafe { fmi2GetBoolean(c, null(), 0, null_mut()) })),
        ("fmi2GetString", "NST", OK, Box::new(|c| unsafe { fmi2GetString(c, null(), 0, null_mut()) })),
        ("fmi2SetReal", "INS", OK, Box::new(move |c| unsafe { fmi2SetReal(c, &tx, 1, &314.0) })),
        ("fmi2SetInteger", "INS", OK, Box::new(|c| unsafe { fmi2SetInteger(c, null(), 0, null()) })),
        ("fmi2SetBoolean", "INS", OK, Box::new(|c| unsafe { fmi2SetBoolean(c, null(), 0, null()) })),
        ("fmi2SetString", "INS", OK, Box::new(|c| unsafe { fmi2SetString(c, null(), 0, null()) })),
        ("fmi2GetFMUstate", "INST", OK, Box::new(|c| unsafe {
            let mut s: fmi2FMUstate = null_mut();
            fmi2GetFMUstate(c, &mut s)
        })),
        ("fmi2SetFMUstate+Free", "INST", OK, Box::new(|c| unsafe {
            let mut s: fmi2FMUstate = null_mut();
            let a = fmi2GetFMUstate(c, &mut s);
            let b = fmi2SetFMUstate(c, s);
            let d = fmi2FreeFMUstate(c, &mut s);
            a.max(b).max(d)
        })),
        ("fmi2SerializeFMUstate", "INST", OK, Box::new(|c| unsafe {
            let mut s: fmi2FMUstate = null_mut();
            let mut size = 0usize;
            let a = fmi2GetFMUstate(c, &mut s);
            let b = fmi2SerializedFMUstateSize(c, s, &mut size);
            let mut buf = vec![0 as fmi2Byte; size];
            let d = fmi2SerializeFMUstate(c, s, buf.as_mut_ptr(), size);
            let mut s2: fmi2FMUstate = null_mut();
            let e = fmi2DeSerializeFMUstate(c, buf.as_ptr(), size, &mut s2);
            a.max(b).max(d).max(e)
        })),
        ("fmi2GetDirectionalDerivative", "", OK, Box::new(|c| unsafe {
            fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut())
        })),
        ("fmi2SetRealInputDerivatives", "", OK, Box::new(|c| unsafe { fmi2SetRealInputDerivatives(c, null(), 0, null(), null()) })),
        ("fmi2GetRealOutputDerivatives", "", OK, Box::new(|c| unsafe { fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()) })),
        ("fmi2DoStep", "S", OK, Box::new(|c| unsafe { fmi2DoStep(c, 0.0, 1e-3, 1) })),
        ("fmi2CancelStep", "", OK, Box::new(|c| unsafe { fmi2CancelStep(c) })),
        ("fmi2GetStatus", "ST", DISCARD, Box::new(|c| unsafe {
            let mut v = 0;
            fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut v)
        })),
        ("fmi2GetRealStatus", "ST", OK, Box::new(|c| unsafe {
            let mut v = 0.0;
            fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v)
        })),
        ("fmi2GetIntegerStatus", "ST", DISCARD, Box::new(|c| unsafe {
            let mut v = 0;
            fmi2GetIntegerStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut v)
        })),
        ("fmi2GetBooleanStatus", "ST", OK, Box::new(|c| unsafe {
            let mut v = 1;
            fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut v)
        })),
        ("fmi2GetStringStatus", "ST", DISCARD, Box::new(|c| unsafe {
            let mut v: fmi2String = null();
            fmi2GetStringStatus(c, fmi2StatusKind_fmi2PendingStatus, &mut v)
        })),
        // Model Exchange only: refused everywhere.
        ("fmi2EnterEventMode", "", OK, Box::new(|c| unsafe { fmi2EnterEventMode(c) })),
        ("fmi2NewDiscreteStates", "", OK, Box::new(|c| unsafe { fmi2NewDiscreteStates(c, null_mut()) })),
        ("fmi2EnterContinuousTimeMode", "", OK, Box::new(|c| unsafe { fmi2EnterContinuousTimeMode(c) })),
        ("fmi2CompletedIntegratorStep", "", OK, Box::new(|c| unsafe { fmi2CompletedIntegratorStep(c, 1, null_mut(), null_mut()) })),
        ("fmi2SetTime", "", OK, Box::new(|c| unsafe { fmi2SetTime(c, 0.0) })),
        ("fmi2SetContinuousStates", "", OK, Box::new(|c| unsafe { fmi2SetContinuousStates(c, null(), 0) })),
        ("fmi2GetDerivatives", "", OK, Box::new(|c| unsafe { fmi2GetDerivatives(c, null_mut(), 0) })),
        ("fmi2GetEventIndicators", "", OK, Box::new(|c| unsafe { fmi2GetEventIndicators(c, null_mut(), 0) })),
        ("fmi2GetContinuousStates", "", OK, Box::new(|c| unsafe { fmi2GetContinuousStates(c, null_mut(), 0) })),
        ("fmi2GetNominalsOfContinuousStates", "", OK, Box::new(|c| unsafe { fmi2GetNominalsOfContinuousStates(c, null_mut(), 0) })),
    ];
    let env = LogEnv::new(None);
    let mut checked = 0;
    for (name, allowed, ok_status, call) in &table {
        for (letter, st) in [('I', St::Instantiated), ('N', St::Init), ('S', St::Step), ('T', St::Terminated)] {
            let c = reach(&fmu, &env, st);
            let status = call(c);
            let log = env.take();
            if allowed.contains(letter) {
                assert_eq!(status, *ok_status, "{name} in {st:?} should be accepted; log {log:?}");
                assert!(errors(&log).is_empty(), "{name} in {st:?}: {log:?}");
            } else {
                assert_eq!(status, ERROR, "{name} in {st:?} must be refused");
                let errs = errors(&log);
                assert_eq!(errs.len(), 1, "{name} in {st:?}: one log line saying why, got {log:?}");
                assert!(errs[0].starts_with(name.split('+').next().unwrap()), "{name}: {}", errs[0]);
            }
            unsafe { fmi2FreeInstance(c) };
            checked += 1;
        }
    }
    assert_eq!(checked, table.len() * 4);
}

#[test]
fn every_fmi2_function_is_in_the_export_list() {
    // fmi2Functions.h of FMI 2.0.
    let standard = [
        "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
        "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
        "fmi2Reset", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
        "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
        "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative", "fmi2EnterEventMode", "fmi2NewDiscreteStates",
        "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates",
        "fmi2GetDerivatives", "fmi2GetEventIndicators", "fmi2GetContinuousStates",
        "fmi2GetNominalsOfContinuousStates", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
        "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus", "fmi2GetStringStatus",
    ];
    assert_eq!(standard.len(), 44);
    let mut exported: Vec<&str> = EXPORTED_FUNCTIONS.to_vec();
    exported.sort_unstable();
    let mut expected = standard.to_vec();
    expected.sort_unstable();
    assert_eq!(exported, expected);

    // And the shared library packed into the FMU really exports them.
    let fmu = attack_fmu();
    let so = fmu.root.join("binaries/linux64/mgfmu_attack.so");
    let out = std::process::Command::new("nm").args(["-D", "--defined-only"]).arg(&so).output().expect("nm (binutils) runs");
    assert!(out.status.success());
    let symbols = String::from_utf8_lossy(&out.stdout);
    let defined: std::collections::HashSet<&str> = symbols
        .lines()
        .filter_map(|l| {
            let mut parts = l.split_whitespace();
            let (_, kind, name) = (parts.next()?, parts.next()?, parts.next()?);
            (kind == "T").then_some(name)
        })
        .collect();
    for f in standard {
        assert!(defined.contains(f), "{f} is not exported by {}", so.display());
    }
}

#[test]
fn debug_logging_categories_filter_messages() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let calls = cstr("logCalls");
    let cats = [calls.as_ptr()];
    unsafe {
        assert_eq!(fmi2SetDebugLogging(c, 1, 1, cats.as_ptr()), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), OK);
        let log = env.take();
        assert!(log.iter().any(|r| r.category == "logCalls" && r.message.starts_with("fmi2DoStep")), "{log:?}");
        assert_eq!(fmi2SetDebugLogging(c, 0, 0, null()), OK);
        env.take(); // the trace of the call that switched tracing off
        assert_eq!(fmi2DoStep(c, 1e-3, 1e-3, 1), OK);
        assert!(env.take().is_empty(), "logging off: no messages");
        // Errors still reach the master with logging off.
        assert_eq!(fmi2DoStep(c, 1e-3, 1e-3, 1), ERROR);
        assert_eq!(errors(&env.take()).len(), 1);
        fmi2FreeInstance(c);
    }
}

/// Drive an instance through a deterministic input sequence and return
/// every output after every step.
fn trajectory(fmu: &Unpacked, steps: usize) -> Vec<f64> {
    let env = LogEnv::new(None);
    let c = initialized(fmu, &env);
    let inputs: Vec<u32> = (1..=4).map(|j| fmu.vr(&format!("tx[{j}].omega"))).collect();
    let outputs: Vec<u32> = ["rx[1,2].omega", "rx[1,4].omega", "rx[2,1].omega", "rx[4,3].omega"]
        .iter()
        .map(|n| fmu.vr(n))
        .collect();
    let mut result = Vec::new();
    let h = 1e-3;
    for k in 0..steps {
        let t = k as f64 * h;
        let u: Vec<f64> = (0..4).map(|j| 314.0 + (t * (j as f64 + 1.0)).sin()).collect();
        let mut y = vec![0.0; outputs.len()];
        unsafe {
            assert_eq!(fmi2SetReal(c, inputs.as_ptr(), 4, u.as_ptr()), OK);
            assert_eq!(fmi2DoStep(c, t, h, 1), OK);
            assert_eq!(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()), OK);
        }
        result.extend(y);
    }
    unsafe { fmi2FreeInstance(c) };
    result
}

#[test]
fn two_instances_on_two_threads_match_one_after_the_other() {
    let fmu = attack_fmu();
    let sequential = (trajectory(&fmu, 2000), trajectory(&fmu, 2000));
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| trajectory(&fmu, 2000));
        let b = s.spawn(|| trajectory(&fmu, 2000));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(a.iter().zip(&sequential.0).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(b.iter().zip(&sequential.1).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(a.len(), 8000);
}

#[test]
fn fmu_state_rolls_back_and_survives_serialization() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let tx = fmu.vr("tx[4].omega");
    let rx = fmu.vr("rx[1,4].omega");
    unsafe {
        assert_eq!(fmi2SetReal(c, &tx, 1, &310.0), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), OK);
        let mut saved: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut saved), OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, saved, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr(), size), OK);
        assert_eq!(fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr(), size - 1), ERROR, "wrong size refused");
        env.take();

        assert_eq!(fmi2SetReal(c, &tx, 1, &300.0), OK);
        assert_eq!(fmi2DoStep(c, 0.5, 0.5, 1), OK);
        assert_eq!(get_real(c, rx), 300.0);

        assert_eq!(fmi2SetFMUstate(c, saved), OK);
        assert_eq!(get_real(c, rx), 310.0, "outputs rolled back");
        let mut t = 0.0;
        assert_eq!(fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t), OK);
        assert_eq!(t, 0.5, "time rolled back");
        assert_eq!(fmi2DoStep(c, 0.5, 0.5, 1), OK, "steps on from the restored time");

        // Deserialize into a second instance of the same FMU.
        let env2 = LogEnv::new(None);
        let c2 = initialized(&fmu, &env2);
        let mut restored: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(c2, bytes.as_ptr(), size, &mut restored), OK);
        assert_eq!(fmi2SetFMUstate(c2, restored), OK);
        assert_eq!(get_real(c2, rx), 310.0);
        // Garbage bytes are refused.
        let junk = [1 as fmi2Byte, 2, 3];
        let mut none: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(c2, junk.as_ptr(), 3, &mut none), ERROR);
        assert!(none.is_null());

        assert_eq!(fmi2FreeFMUstate(c, &mut saved), OK);
        assert!(saved.is_null());
        assert_eq!(fmi2SetFMUstate(c, 1 as fmi2FMUstate), ERROR, "freed state refused");
        fmi2FreeInstance(c);
        fmi2FreeInstance(c2);
    }
}

#[test]
fn reset_returns_to_start_values() {
    let fmu = attack_fmu();
    let env = LogEnv::new(None);
    let c = initialized(&fmu, &env);
    let tx = fmu.vr("tx[1].omega");
    let rx = fmu.vr("rx[2,1].omega");
    unsafe {
        assert_eq!(fmi2SetReal(c, &tx, 1, &100.0), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), OK);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        assert_eq!(get_real(c, rx), 314.0, "pass-through of the start value after reset");
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), OK, "time restarts at 0");
        fmi2FreeInstance(c);
    }
}
