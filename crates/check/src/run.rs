//! Running the FMU: initialize with the defaults, read every variable,
//! step to the stop time, reset and run again; FMU state save and restore
//! where declared; and illegal call sequences, each in its own child so
//! a crash is reported (see [`super::probe`]).

use super::binary::{check_memory, status_name, succeeded, Fmu, OK};
use super::md::{BaseType, ModelDescription, ScalarVar};
use super::probe::{Out, RunSettings};
use super::report::Severity;
use fmi_sys::fmi2::*;
use std::ffi::{c_char, CStr};
use std::path::Path;

/// Call an fmi2 function if the binary exports it.
macro_rules! call {
    ($fmu:expr, $f:ident ( $($a:expr),* $(,)? )) => {
        match $fmu.lib.$f.as_ref() {
            // SAFETY: arguments follow fmi2Functions.h; buffers are sized by the caller.
            Ok(f) => Some(unsafe { f($($a),*) }),
            Err(_) => None,
        }
    };
}

/// Start, stop and step of the run.
#[derive(Debug, Clone, Copy)]
pub struct Timing {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

fn timing(md: &ModelDescription, settings: &RunSettings, out: &mut Out) -> Option<Timing> {
    let de = md.default_experiment.unwrap_or_default();
    let start = de.start_time.unwrap_or(0.0);
    let stop = match settings.stop.or(de.stop_time) {
        Some(s) => s,
        None => {
            out.skip("DefaultExperiment has no stopTime and --stop was not given: ran to startTime + 1 s");
            start + 1.0
        }
    };
    let step = match settings.step.or(de.step_size) {
        Some(h) => h,
        None => {
            out.skip("DefaultExperiment has no stepSize and --step was not given: used (stop - start) / 100");
            (stop - start) / 100.0
        }
    };
    if !(stop > start && step > 0.0 && step.is_finite() && stop.is_finite()) {
        out.error("mgfmu", "run", format!("cannot run from {start} to {stop} with step {step}"));
        return None;
    }
    Some(Timing { start, stop, step })
}

/// A value read back from the FMU.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Int(i32),
    Bool(bool),
    Str(String),
}

/// Read one variable with the getter of its type.
pub fn read(fmu: &Fmu, c: fmi2Component, v: &ScalarVar) -> Result<Value, String> {
    let (Some(vr), Some(ty)) = (v.vr, v.ty) else { return Err("no value reference or type".into()) };
    let vrs = [vr];
    let (status, value) = match ty {
        BaseType::Real => {
            let mut x = [0.0f64];
            (call!(fmu, fmi2GetReal(c, vrs.as_ptr(), 1, x.as_mut_ptr())), Value::Real(x[0]))
        }
        BaseType::Integer | BaseType::Enumeration => {
            let mut x = [0 as fmi2Integer];
            (call!(fmu, fmi2GetInteger(c, vrs.as_ptr(), 1, x.as_mut_ptr())), Value::Int(x[0]))
        }
        BaseType::Boolean => {
            let mut x = [0 as fmi2Boolean];
            (call!(fmu, fmi2GetBoolean(c, vrs.as_ptr(), 1, x.as_mut_ptr())), Value::Bool(x[0] != 0))
        }
        BaseType::String => {
            let mut x: [*const c_char; 1] = [std::ptr::null()];
            let s = call!(fmu, fmi2GetString(c, vrs.as_ptr(), 1, x.as_mut_ptr()));
            let text = if x[0].is_null() {
                String::new()
            } else {
                // SAFETY: the FMU returns a NUL-terminated string valid until the next call.
                unsafe { CStr::from_ptr(x[0]) }.to_string_lossy().into_owned()
            };
            (s, Value::Str(text))
        }
    };
    match status {
        None => Err(format!("fmi2Get{} is not exported", getter(ty))),
        Some(s) if succeeded(s) => Ok(value),
        Some(s) => Err(format!("fmi2Get{} returned {}", getter(ty), status_name(s))),
    }
}

fn getter(ty: BaseType) -> &'static str {
    match ty {
        BaseType::Real => "Real",
        BaseType::Integer | BaseType::Enumeration => "Integer",
        BaseType::Boolean => "Boolean",
        BaseType::String => "String",
    }
}

/// Instantiate, set up the experiment and initialize with the defaults.
fn start(fmu: &Fmu, md: &ModelDescription, t: Timing, name: &str, out: &mut Out) -> Option<fmi2Component> {
    out.at("fmi2Instantiate");
    let Some(c) = fmu.instantiate(name, &fmu.guid, false) else {
        out.skip(&format!("{name}: fmi2Instantiate failed, so nothing ran{}", fmu.recent_log()));
        return None;
    };
    let de = md.default_experiment.unwrap_or_default();
    out.at("fmi2SetupExperiment");
    let steps: [(&str, Option<fmi2Status>); 3] = [
        ("fmi2SetupExperiment", call!(fmu, fmi2SetupExperiment(c, de.tolerance.is_some() as fmi2Boolean, de.tolerance.unwrap_or(0.0), t.start, 1, t.stop))),
        ("fmi2EnterInitializationMode", {
            out.at("fmi2EnterInitializationMode");
            call!(fmu, fmi2EnterInitializationMode(c))
        }),
        ("fmi2ExitInitializationMode", {
            out.at("fmi2ExitInitializationMode");
            call!(fmu, fmi2ExitInitializationMode(c))
        }),
    ];
    for (f, s) in steps {
        match s {
            Some(s) if succeeded(s) => {}
            Some(s) => {
                out.error("FMI2 2.1.6", format!("{name}: {f}"), format!("returned {} with the default start values{}", status_name(s), fmu.recent_log()));
                fmu.free(c);
                return None;
            }
            None => {
                fmu.free(c);
                return None;
            }
        }
    }
    Some(c)
}

/// Step from `from` for `n` steps (the last shortened to `stop` when the
/// FMU handles variable steps); returns the time reached.
#[allow(clippy::too_many_arguments)]
fn step(fmu: &Fmu, md: &ModelDescription, c: fmi2Component, from: f64, n: u64, t: Timing, name: &str, out: &mut Out) -> Option<f64> {
    let variable = md.co_simulation.as_ref().is_some_and(|k| k.flag("canHandleVariableCommunicationStepSize"));
    let mut time = from;
    for k in 0..n {
        let h = if variable { (t.stop - time).min(t.step) } else { t.step };
        if h <= 0.0 {
            break;
        }
        if k == 0 {
            out.at("fmi2DoStep");
        }
        match call!(fmu, fmi2DoStep(c, time, h, 1)) {
            Some(s) if succeeded(s) => {}
            Some(s) => {
                let sev_error = s != fmi2Status_fmi2Discard;
                let msg = format!("returned {} at t = {time} (step {h}){}", status_name(s), fmu.recent_log());
                if sev_error {
                    out.error("FMI2 4.2.2", format!("{name}: fmi2DoStep"), msg);
                } else {
                    out.warning("FMI2 4.2.2", format!("{name}: fmi2DoStep"), msg);
                }
                return None;
            }
            None => return None,
        }
        time = t.start + (((time - t.start) / t.step).round() + 1.0) * t.step;
        if variable {
            time = time.min(t.stop);
        }
    }
    Some(time)
}

fn steps_to(t: Timing, from: f64) -> u64 {
    ((t.stop - from) / t.step - 1e-9).ceil().max(0.0) as u64
}

fn read_all(fmu: &Fmu, md: &ModelDescription, c: fmi2Component, when: &str, out: &mut Out) -> Vec<Option<Value>> {
    out.at(&format!("reading every variable {when}"));
    let mut values = Vec::with_capacity(md.vars.len());
    for v in &md.vars {
        match read(fmu, c, v) {
            Ok(x) => {
                if let Value::Real(r) = x {
                    if !r.is_finite() {
                        out.finding_once(Severity::Warning, "FMI2 2.1.7", v.location(), format!("is {r} {when}"));
                    }
                }
                values.push(Some(x));
            }
            Err(e) => {
                out.finding_once(Severity::Error, "FMI2 2.1.7", v.location(), format!("cannot be read {when}: {e}{}", fmu.recent_log()));
                values.push(None);
            }
        }
    }
    values
}

/// Values of exact variables must be their start values after initialization.
fn check_exact_starts(md: &ModelDescription, values: &[Option<Value>], out: &mut Out) {
    use crate::fmu::{Causality, Initial};
    for (v, x) in md.vars.iter().zip(values) {
        let (Some(x), Some(start)) = (x, &v.start) else { continue };
        let exact = v.initial() == Some(Initial::Exact) && v.causality() != Some(Causality::Output);
        if !(exact || v.causality() == Some(Causality::Input)) {
            continue;
        }
        let same = match x {
            Value::Real(r) => start.trim().parse::<f64>().is_ok_and(|s| (s - r).abs() <= 1e-12 * s.abs().max(1.0)),
            Value::Int(i) => start.trim().parse::<i64>().is_ok_and(|s| s == *i as i64),
            Value::Bool(b) => matches!((start.trim(), b), ("true" | "1", true) | ("false" | "0", false)),
            Value::Str(s) => s == start,
        };
        if !same {
            out.warning("FMI2 2.2.7", v.location(), format!("reads {x:?} after initialization, but nothing was set and start=\"{start}\" is exact"));
        }
    }
}

/// The run probe: defaults, every variable, step to stop, reset, again.
pub fn run_probe(md: &ModelDescription, binary: &Path, root: &Path, settings: &RunSettings, out: &mut Out) {
    let fmu = match Fmu::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => return out.skip(&format!("run: cannot load the binary: {e}")),
    };
    let Some(t) = timing(md, settings, out) else { return };
    let Some(c) = start(&fmu, md, t, "run", out) else { return };
    out.checked("initialization");
    let values = read_all(&fmu, md, c, "after initialization", out);
    check_exact_starts(md, &values, out);
    capability_calls(&fmu, md, c, out);
    let n = steps_to(t, t.start);
    out.checked(&format!("run {} -> {} s, step {} ({n} steps)", t.start, t.stop, t.step));
    let reached = step(&fmu, md, c, t.start, n, t, "run", out);
    if reached.is_some() {
        read_all(&fmu, md, c, &format!("at t = {}", t.stop), out);
        out.at("fmi2Terminate");
        if let Some(s) = call!(fmu, fmi2Terminate(c)).filter(|s| !succeeded(*s)) {
            out.error("FMI2 4.2.4", "run: fmi2Terminate", format!("returned {}{}", status_name(s), fmu.recent_log()));
        }
        out.at("fmi2Reset");
        match call!(fmu, fmi2Reset(c)) {
            Some(s) if succeeded(s) => {
                out.checked("reset");
                let de = md.default_experiment.unwrap_or_default();
                let again = [
                    call!(fmu, fmi2SetupExperiment(c, de.tolerance.is_some() as fmi2Boolean, de.tolerance.unwrap_or(0.0), t.start, 1, t.stop)),
                    call!(fmu, fmi2EnterInitializationMode(c)),
                    call!(fmu, fmi2ExitInitializationMode(c)),
                ];
                if again.iter().any(|s| s.is_some_and(|s| !succeeded(s))) {
                    out.error("FMI2 2.1.6", "run: fmi2Reset", format!("after fmi2Reset the FMU cannot be initialized again{}", fmu.recent_log()));
                } else if md.co_simulation.as_ref().is_some_and(|k| k.flag("canHandleVariableCommunicationStepSize")) && n >= 2 {
                    // Declared variable steps: a half step, then a full one.
                    out.at("fmi2DoStep with half the step size");
                    let half = Timing { step: t.step / 2.0, ..t };
                    if let Some(s) = call!(fmu, fmi2DoStep(c, t.start, half.step, 1)).filter(|s| !succeeded(*s)) {
                        out.error("FMI2 4.3.1", "<CoSimulation> canHandleVariableCommunicationStepSize", format!("declared true, but a step of {} after one of {} returned {}{}", half.step, t.step, status_name(s), fmu.recent_log()));
                    } else if let Some(s) = call!(fmu, fmi2DoStep(c, t.start + half.step, t.step, 1)).filter(|s| !succeeded(*s)) {
                        out.error("FMI2 4.3.1", "<CoSimulation> canHandleVariableCommunicationStepSize", format!("declared true, but a step of {} after one of {} returned {}{}", t.step, half.step, status_name(s), fmu.recent_log()));
                    } else {
                        out.checked("variable communication step size");
                    }
                } else {
                    step(&fmu, md, c, t.start, 1.min(n), t, "run after fmi2Reset", out);
                }
            }
            Some(s) => out.error("FMI2 2.1.6", "run: fmi2Reset", format!("returned {} after fmi2Terminate{}", status_name(s), fmu.recent_log())),
            None => {}
        }
    }
    out.at("fmi2FreeInstance");
    fmu.free(c);
    check_memory(md, out);
}

fn first(md: &ModelDescription, causality: crate::fmu::Causality) -> Option<u32> {
    md.vars.iter().find(|v| v.causality() == Some(causality) && v.ty == Some(BaseType::Real)).and_then(|v| v.vr)
}

/// Declared capabilities that are single calls: they must work.
fn capability_calls(fmu: &Fmu, md: &ModelDescription, c: fmi2Component, out: &mut Out) {
    use crate::fmu::Causality;
    let Some(cs) = &md.co_simulation else { return };
    let (input, output) = (first(md, Causality::Input), first(md, Causality::Output));
    if cs.flag("providesDirectionalDerivative") {
        if let (Some(i), Some(o)) = (input, output) {
            out.at("fmi2GetDirectionalDerivative");
            let (known, unknown, dv) = ([i], [o], [1.0]);
            let mut res = [0.0];
            if let Some(s) = call!(fmu, fmi2GetDirectionalDerivative(c, unknown.as_ptr(), 1, known.as_ptr(), 1, dv.as_ptr(), res.as_mut_ptr())).filter(|s| *s != OK) {
                out.error("FMI2 2.1.9", "<CoSimulation> providesDirectionalDerivative", format!("declared true, but fmi2GetDirectionalDerivative returned {}{}", status_name(s), fmu.recent_log()));
            }
        }
    }
    if cs.flag("canInterpolateInputs") {
        if let Some(i) = input {
            out.at("fmi2SetRealInputDerivatives");
            let (vr, order, value) = ([i], [1 as fmi2Integer], [0.0]);
            if let Some(s) = call!(fmu, fmi2SetRealInputDerivatives(c, vr.as_ptr(), 1, order.as_ptr(), value.as_ptr())).filter(|s| *s != OK) {
                out.error("FMI2 4.2.1", "<CoSimulation> canInterpolateInputs", format!("declared true, but fmi2SetRealInputDerivatives returned {}", status_name(s)));
            }
        }
    }
    if cs.uint("maxOutputDerivativeOrder") >= 1 {
        if let Some(o) = output {
            out.at("fmi2GetRealOutputDerivatives");
            let (vr, order) = ([o], [1 as fmi2Integer]);
            let mut value = [0.0];
            if let Some(s) = call!(fmu, fmi2GetRealOutputDerivatives(c, vr.as_ptr(), 1, order.as_ptr(), value.as_mut_ptr())).filter(|s| *s != OK) {
                out.error("FMI2 4.2.1", "<CoSimulation> maxOutputDerivativeOrder", format!("declared {}, but fmi2GetRealOutputDerivatives of order 1 returned {}", cs.uint("maxOutputDerivativeOrder"), status_name(s)));
            }
        }
    }
}

/// The state probe: get a state, step, restore it, step again: the values
/// must repeat; the same through serialization when declared.
pub fn state_probe(md: &ModelDescription, binary: &Path, root: &Path, settings: &RunSettings, out: &mut Out) {
    let Some(cs) = &md.co_simulation else { return };
    let fmu = match Fmu::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => return out.skip(&format!("state: cannot load the binary: {e}")),
    };
    let Some(t) = timing(md, settings, out) else { return };
    let Some(c) = start(&fmu, md, t, "state", out) else { return };
    let total = steps_to(t, t.start);
    let (k1, k2) = ((total / 3).min(5), (total / 3).clamp(1, 5));
    let Some(t1) = step(&fmu, md, c, t.start, k1, t, "state", out) else { return fmu.free(c) };
    let flag_at = "<CoSimulation> canGetAndSetFMUstate";
    out.at("fmi2GetFMUstate");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    match call!(fmu, fmi2GetFMUstate(c, &mut state)) {
        Some(s) if s == OK && !state.is_null() => {}
        Some(s) => {
            out.error("FMI2 2.1.8", flag_at, format!("declared true, but fmi2GetFMUstate returned {}{}", status_name(s), fmu.recent_log()));
            return fmu.free(c);
        }
        None => return fmu.free(c),
    }
    out.checked("FMU state get/set");
    let saved = read_all(&fmu, md, c, "when the state was saved", out);
    let Some(_) = step(&fmu, md, c, t1, k2, t, "state", out) else { return fmu.free(c) };
    let after = read_all(&fmu, md, c, "after stepping on", out);
    let restore_and_compare = |state: fmi2FMUstate, how: &str, out: &mut Out| {
        out.at(&format!("fmi2SetFMUstate ({how})"));
        match call!(fmu, fmi2SetFMUstate(c, state)) {
            Some(s) if s == OK => {}
            Some(s) => {
                out.error("FMI2 2.1.8", flag_at, format!("fmi2SetFMUstate ({how}) returned {}{}", status_name(s), fmu.recent_log()));
                return;
            }
            None => return,
        }
        let restored = read_all(&fmu, md, c, &format!("after restoring ({how})"), out);
        report_differences(md, &saved, &restored, &format!("restoring the state ({how})"), out);
        if step(&fmu, md, c, t1, k2, t, "state", out).is_some() {
            let again = read_all(&fmu, md, c, &format!("after stepping on from the restored state ({how})"), out);
            report_differences(md, &after, &again, &format!("stepping on from the restored state ({how})"), out);
        }
    };
    restore_and_compare(state, "fmi2GetFMUstate", out);
    if cs.flag("canSerializeFMUstate") {
        out.checked("FMU state serialization");
        let at = "<CoSimulation> canSerializeFMUstate";
        out.at("fmi2SerializedFMUstateSize");
        let mut size = 0usize;
        match call!(fmu, fmi2SerializedFMUstateSize(c, state, &mut size)) {
            Some(s) if s == OK => {
                let mut buf = vec![0 as fmi2Byte; size];
                out.at("fmi2SerializeFMUstate");
                let s = call!(fmu, fmi2SerializeFMUstate(c, state, buf.as_mut_ptr(), size));
                if s != Some(OK) {
                    out.error("FMI2 2.1.8", at, format!("fmi2SerializeFMUstate returned {}", s.map_or("nothing".into(), status_name)));
                } else {
                    let mut copy: fmi2FMUstate = std::ptr::null_mut();
                    out.at("fmi2DeSerializeFMUstate");
                    match call!(fmu, fmi2DeSerializeFMUstate(c, buf.as_ptr(), size, &mut copy)) {
                        Some(s) if s == OK && !copy.is_null() => {
                            restore_and_compare(copy, "serialized and deserialized", out);
                            call!(fmu, fmi2FreeFMUstate(c, &mut copy));
                        }
                        Some(s) => out.error("FMI2 2.1.8", at, format!("fmi2DeSerializeFMUstate returned {}{}", status_name(s), fmu.recent_log())),
                        None => {}
                    }
                }
            }
            Some(s) => out.error("FMI2 2.1.8", at, format!("declared true, but fmi2SerializedFMUstateSize returned {}", status_name(s))),
            None => {}
        }
    }
    out.at("fmi2FreeFMUstate");
    if let Some(s) = call!(fmu, fmi2FreeFMUstate(c, &mut state)).filter(|s| *s != OK) {
        out.error("FMI2 2.1.8", flag_at, format!("fmi2FreeFMUstate returned {}", status_name(s)));
    }
    out.at("fmi2FreeInstance");
    fmu.free(c);
    check_memory(md, out);
}

fn report_differences(md: &ModelDescription, a: &[Option<Value>], b: &[Option<Value>], what: &str, out: &mut Out) {
    let differ: Vec<&str> = md
        .vars
        .iter()
        .zip(a.iter().zip(b))
        .filter(|(_, (x, y))| x.is_some() && y.is_some() && !same_value(x.as_ref(), y.as_ref()))
        .map(|(v, _)| v.name.as_str())
        .collect();
    if !differ.is_empty() {
        let shown: Vec<&str> = differ.iter().take(5).copied().collect();
        out.error("FMI2 2.1.8", "FMU state", format!("{what} does not reproduce {} variable(s): {}", differ.len(), shown.join(", ")));
    }
}

fn same_value(a: Option<&Value>, b: Option<&Value>) -> bool {
    match (a, b) {
        (Some(Value::Real(x)), Some(Value::Real(y))) => x == y || (x.is_nan() && y.is_nan()) || (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
        _ => a == b,
    }
}

/// The illegal call sequences: (name, what it does, the rule it breaks).
pub const ILLEGAL: &[(&str, &str, &str)] = &[
    ("dostep-before-init", "fmi2DoStep in state Instantiated", "FMI2 4.2.4"),
    ("get-before-init", "fmi2GetReal in state Instantiated", "FMI2 4.2.4"),
    ("exit-init-without-enter", "fmi2ExitInitializationMode in state Instantiated", "FMI2 4.2.4"),
    ("enter-init-twice", "fmi2EnterInitializationMode in Initialization Mode", "FMI2 4.2.4"),
    ("setup-after-init", "fmi2SetupExperiment after initialization", "FMI2 4.2.4"),
    ("set-output-in-step", "fmi2SetReal on an output after initialization", "FMI2 2.1.7"),
    ("dostep-negative-step", "fmi2DoStep with a negative communication step size", "FMI2 4.2.2"),
    ("get-unknown-vr", "fmi2GetReal with a value reference no variable has", "FMI2 2.1.7"),
    ("dostep-after-terminate", "fmi2DoStep in state Terminated", "FMI2 4.2.4"),
];

/// One illegal call sequence. Accepting it is a warning (the standard puts
/// the calling sequence on the master); crashing is an error the parent
/// reports from the child's exit status.
pub fn illegal_probe(name: &str, md: &ModelDescription, binary: &Path, root: &Path, settings: &RunSettings, out: &mut Out) {
    let Some(&(_, what, rule)) = ILLEGAL.iter().find(|(n, _, _)| *n == name) else {
        return out.error("mgfmu", format!("probe illegal:{name}"), "unknown illegal sequence");
    };
    let fmu = match Fmu::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => return out.skip(&format!("illegal:{name}: cannot load the binary: {e}")),
    };
    let Some(t) = timing(md, settings, out) else { return };
    let any_real = md.vars.iter().find(|v| v.ty == Some(BaseType::Real)).and_then(|v| v.vr);
    let real_output = first(md, crate::fmu::Causality::Output);
    let unused_vr = md.vars.iter().filter_map(|v| v.vr).max().map_or(0, |m| m.saturating_add(1));
    let before_init = matches!(name, "dostep-before-init" | "get-before-init" | "exit-init-without-enter" | "enter-init-twice");
    let c = if before_init {
        out.at("fmi2Instantiate");
        match fmu.instantiate("illegal", &fmu.guid, false) {
            Some(c) => c,
            None => return out.skip(&format!("illegal:{name}: fmi2Instantiate failed")),
        }
    } else {
        match start(&fmu, md, t, "illegal", out) {
            Some(c) => c,
            None => return,
        }
    };
    out.at(what);
    let mut x = [0.0f64];
    let status = match name {
        "dostep-before-init" => call!(fmu, fmi2DoStep(c, t.start, t.step, 1)),
        "get-before-init" => any_real.and_then(|vr| call!(fmu, fmi2GetReal(c, [vr].as_ptr(), 1, x.as_mut_ptr()))),
        "exit-init-without-enter" => call!(fmu, fmi2ExitInitializationMode(c)),
        "enter-init-twice" => match call!(fmu, fmi2EnterInitializationMode(c)) {
            Some(s) if succeeded(s) => call!(fmu, fmi2EnterInitializationMode(c)),
            _ => None,
        },
        "setup-after-init" => call!(fmu, fmi2SetupExperiment(c, 0, 0.0, t.start, 0, 0.0)),
        "set-output-in-step" => real_output.and_then(|vr| call!(fmu, fmi2SetReal(c, [vr].as_ptr(), 1, [1.0].as_ptr()))),
        "dostep-negative-step" => call!(fmu, fmi2DoStep(c, t.start, -t.step, 1)),
        "get-unknown-vr" => call!(fmu, fmi2GetReal(c, [unused_vr].as_ptr(), 1, x.as_mut_ptr())),
        "dostep-after-terminate" => match call!(fmu, fmi2Terminate(c)) {
            Some(s) if succeeded(s) => call!(fmu, fmi2DoStep(c, t.start, t.step, 1)),
            _ => None,
        },
        _ => None,
    };
    match status {
        None => out.skip(&format!("illegal:{name}: not applicable to this FMU")),
        Some(s) => {
            out.checked(&format!("illegal:{name}"));
            if s == OK || s == fmi_sys::fmi2::fmi2Status_fmi2Warning {
                out.warning(rule, format!("probe illegal:{name}"), format!("{what} was accepted ({}); a robust FMU answers fmi2Error", status_name(s)));
            }
        }
    }
    let _ = fmu.env.take();
    out.at("fmi2FreeInstance after an illegal call");
    fmu.free(c);
}
