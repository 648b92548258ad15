//! Running the FMU: initialize with the defaults, read every variable,
//! step to the stop time, reset and run again; FMU state save and restore
//! where declared; and illegal call sequences, each in its own child so
//! a crash is reported (see [`super::probe`]).
//!
//! Every call goes through [`mgfmu_import::Instance::status`], so a status
//! is reported as the FMU gave it.

use super::binary::{check_memory_after, instantiate_log, raw, recent_log, Answer, Loaded};
use super::md::start_text;
use super::probe::{Model, Out, RunSettings};
use super::report::Severity;
use mgfmu_fmi2::md::Capabilities;
use mgfmu_fmi2::{BaseType, Call, Causality, Initial, ModelDescription, Status};
use mgfmu_import::binding::{fmi2Byte, fmi2FMUstate, fmi2Integer};
use mgfmu_import::Instance;
use std::ffi::{c_char, CStr};
use std::path::Path;

/// Start, stop and step of the run.
#[derive(Debug, Clone, Copy)]
struct Timing {
    start: f64,
    stop: f64,
    step: f64,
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

/// Why the run's times are unusable, when they are: the probes that run
/// the experiment would each report it again.
pub(crate) fn unusable_times(md: &ModelDescription, settings: &RunSettings) -> Option<String> {
    let de = md.default_experiment.unwrap_or_default();
    let start = de.start_time.unwrap_or(0.0);
    let stop = settings.stop.or(de.stop_time).unwrap_or(start + 1.0);
    let step = settings.step.or(de.step_size).unwrap_or((stop - start) / 100.0);
    let ok = stop > start && step > 0.0 && step.is_finite() && stop.is_finite();
    (!ok).then(|| {
        format!(
            "not run: no experiment from startTime = {start} to stopTime = {stop} with step {step} \
             (the DefaultExperiment's error under FMI2 2.2.5, or --stop/--step)"
        )
    })
}

/// A value read back from the FMU.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    Real(f64),
    Int(i32),
    Bool(bool),
    Str(String),
}

/// Read the variable at position `k` with the getter of its type.
fn read(instance: &mut Instance, model: &Model, k: usize) -> Result<Value, String> {
    let (Some(vr), Some(ty)) = (model.value_reference(k), model.base_type(k)) else {
        return Err("no value reference or type".into());
    };
    let vrs = [vr];
    let (answer, value) = match ty {
        BaseType::Real => {
            let mut x = [0.0f64];
            let answer = raw!(instance, GetReal, fmi2GetReal(vrs.as_ptr(), 1, x.as_mut_ptr()));
            (answer, Value::Real(x[0]))
        }
        BaseType::Integer | BaseType::Enumeration => {
            let mut x = [0 as fmi2Integer];
            let answer = raw!(instance, GetInteger, fmi2GetInteger(vrs.as_ptr(), 1, x.as_mut_ptr()));
            (answer, Value::Int(x[0]))
        }
        BaseType::Boolean => {
            let mut x = [0];
            let answer = raw!(instance, GetBoolean, fmi2GetBoolean(vrs.as_ptr(), 1, x.as_mut_ptr()));
            (answer, Value::Bool(x[0] != 0))
        }
        BaseType::String => {
            let mut x: [*const c_char; 1] = [std::ptr::null()];
            let answer = raw!(instance, GetString, fmi2GetString(vrs.as_ptr(), 1, x.as_mut_ptr()));
            let text = if x[0].is_null() {
                String::new()
            } else {
                // SAFETY: the FMU returns a NUL-terminated string valid until the next call.
                unsafe { CStr::from_ptr(x[0]) }.to_string_lossy().into_owned()
            };
            (answer, Value::Str(text))
        }
    };
    match answer {
        None if instance.is_fatal() => {
            Err(format!("fmi2Get{} was not called: the instance returned fmi2Fatal before", getter(ty)))
        }
        None => Err(format!("fmi2Get{} is not exported", getter(ty))),
        Some(a) if a.succeeded() => Ok(value),
        Some(a) => Err(format!("fmi2Get{} returned {}", getter(ty), a.name())),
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

/// fmi2SetupExperiment, fmi2EnterInitializationMode and
/// fmi2ExitInitializationMode, stopping at the first that does not
/// succeed: an instance that failed a call is not driven further. The
/// error is that call and its answer (`None`: not exported).
fn initialize(
    instance: &mut Instance,
    md: &ModelDescription,
    t: Timing,
    out: &mut Out,
) -> Result<(), (Call, Option<Answer>)> {
    let de = md.default_experiment.unwrap_or_default();
    let (tolerance_defined, tolerance) = (i32::from(de.tolerance.is_some()), de.tolerance.unwrap_or(0.0));
    out.at("fmi2SetupExperiment");
    match raw!(instance, SetupExperiment, fmi2SetupExperiment(tolerance_defined, tolerance, t.start, 1, t.stop)) {
        Some(a) if a.succeeded() => {}
        other => return Err((Call::SetupExperiment, other)),
    }
    out.at("fmi2EnterInitializationMode");
    match raw!(instance, EnterInitializationMode, fmi2EnterInitializationMode()) {
        Some(a) if a.succeeded() => {}
        other => return Err((Call::EnterInitializationMode, other)),
    }
    out.at("fmi2ExitInitializationMode");
    match raw!(instance, ExitInitializationMode, fmi2ExitInitializationMode()) {
        Some(a) if a.succeeded() => Ok(()),
        other => Err((Call::ExitInitializationMode, other)),
    }
}

/// Instantiate, set up the experiment and initialize with the defaults.
fn start(loaded: &Loaded, md: &ModelDescription, t: Timing, name: &str, out: &mut Out) -> Option<Instance> {
    out.at("fmi2Instantiate");
    let mut instance = match loaded.instantiate(name, &loaded.guid, false) {
        Ok(i) => i,
        Err(e) => {
            out.skip(&format!("{name}: fmi2Instantiate failed, so nothing ran{}", instantiate_log(&e)));
            return None;
        }
    };
    match initialize(&mut instance, md, t, out) {
        Ok(()) => Some(instance),
        Err((call, Some(a))) => {
            let message = format!("returned {} with the default start values{}", a.name(), recent_log(&mut instance));
            out.error("FMI2 2.1.6", format!("{name}: {call}"), message);
            None
        }
        Err((_, None)) => None,
    }
}

fn handles_variable_steps(md: &ModelDescription) -> bool {
    md.co_simulation.as_ref().is_some_and(|k| k.can_handle_variable_communication_step_size == Some(true))
}

/// Step from `from` for `n` steps (the last shortened to `stop` when the
/// FMU handles variable steps); returns the time reached.
fn step(
    instance: &mut Instance,
    md: &ModelDescription,
    from: f64,
    n: u64,
    t: Timing,
    name: &str,
    out: &mut Out,
) -> Option<f64> {
    let variable = handles_variable_steps(md);
    let mut time = from;
    for k in 0..n {
        let h = if variable { (t.stop - time).min(t.step) } else { t.step };
        if h <= 0.0 {
            break;
        }
        if k == 0 {
            out.at("fmi2DoStep");
        }
        match raw!(instance, DoStep, fmi2DoStep(time, h, 1)) {
            Some(a) if a.succeeded() => {}
            Some(a) => {
                let message = format!("returned {} at t = {time} (step {h}){}", a.name(), recent_log(instance));
                if a.is(Status::Discard) {
                    out.warning("FMI2 4.2.2", format!("{name}: fmi2DoStep"), message);
                } else {
                    out.error("FMI2 4.2.2", format!("{name}: fmi2DoStep"), message);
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

fn read_all(instance: &mut Instance, model: &Model, when: &str, out: &mut Out) -> Vec<Option<Value>> {
    out.at(&format!("reading every variable {when}"));
    let n = model.variables().len();
    let mut values = Vec::with_capacity(n);
    for k in 0..n {
        if model.value_reference(k).is_none() || model.base_type(k).is_none() {
            // The model description's error already says why: one defect, one error.
            let what = "its valueReference or type could not be read (the model description's error)";
            out.skip(&format!("reading {}: {what}", model.location(k)));
            values.push(None);
            continue;
        }
        match read(instance, model, k) {
            Ok(x) => {
                if let Value::Real(r) = x {
                    if !r.is_finite() {
                        out.finding_once(Severity::Warning, "FMI2 2.1.7", model.location(k), format!("is {r} {when}"));
                    }
                }
                values.push(Some(x));
            }
            Err(e) => {
                let message = format!("cannot be read {when}: {e}{}", recent_log(instance));
                out.finding_once(Severity::Error, "FMI2 2.1.7", model.location(k), message);
                values.push(None);
            }
        }
    }
    values
}

/// Values of exact variables must be their start values after initialization.
fn check_exact_starts(model: &Model, values: &[Option<Value>], out: &mut Out) {
    for (k, (v, x)) in model.variables().iter().zip(values).enumerate() {
        let ty = v.ty();
        let (Some(x), Some(start)) = (x, start_text(&ty)) else { continue };
        let causality = model.causality(k);
        let exact = model.initial(k) == Some(Initial::Exact) && causality != Some(Causality::Output);
        if !(exact || causality == Some(Causality::Input)) {
            continue;
        }
        let same = match x {
            Value::Real(r) => ty
                .real
                .and_then(|t| t.start)
                .is_some_and(|s| s == *r || (s.is_nan() && r.is_nan()) || (s - r).abs() <= 1e-12 * s.abs().max(1.0)),
            Value::Int(i) => ty.integer.and_then(|t| t.start).or(ty.enumeration.and_then(|e| e.start)) == Some(*i),
            Value::Bool(b) => ty.boolean.and_then(|t| t.start) == Some(*b),
            Value::Str(s) => ty.string.and_then(|t| t.start.as_deref()) == Some(s.as_str()),
        };
        if !same {
            let message =
                format!("reads {x:?} after initialization, but nothing was set and start=\"{start}\" is exact");
            out.warning("FMI2 2.2.7", model.location(k), message);
        }
    }
}

/// The run probe: defaults, every variable, step to stop, reset, again.
pub(crate) fn run_probe(model: &Model, binary: &Path, root: &Path, settings: &RunSettings, out: &mut Out) {
    let md = &model.md;
    let loaded = match Loaded::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => return out.skip(&format!("run: cannot load the binary: {e}")),
    };
    let Some(t) = timing(md, settings, out) else { return };
    let Some(mut owned) = start(&loaded, md, t, "run", out) else { return };
    let instance = &mut owned;
    out.checked("initialization");
    let values = read_all(instance, model, "after initialization", out);
    check_exact_starts(model, &values, out);
    capability_calls(instance, model, out);
    let n = steps_to(t, t.start);
    out.checked(&format!("run {} -> {} s, step {} ({n} steps)", t.start, t.stop, t.step));
    let reached = step(instance, md, t.start, n, t, "run", out);
    if reached.is_some() {
        read_all(instance, model, &format!("at t = {}", t.stop), out);
        out.at("fmi2Terminate");
        if let Some(a) = raw!(instance, Terminate, fmi2Terminate()).filter(|a| !a.succeeded()) {
            out.error("FMI2 4.2.4", "run: fmi2Terminate", format!("returned {}{}", a.name(), recent_log(instance)));
        }
        out.at("fmi2Reset");
        match raw!(instance, Reset, fmi2Reset()) {
            Some(a) if a.succeeded() => {
                out.checked("reset");
                match initialize(instance, md, t, out) {
                    Err((_, Some(_))) => {
                        let message =
                            format!("after fmi2Reset the FMU cannot be initialized again{}", recent_log(instance));
                        out.error("FMI2 2.1.6", "run: fmi2Reset", message);
                    }
                    Err((_, None)) => {}
                    Ok(()) if handles_variable_steps(md) && n >= 2 => variable_steps(instance, t, out),
                    Ok(()) => {
                        step(instance, md, t.start, 1.min(n), t, "run after fmi2Reset", out);
                    }
                }
            }
            Some(a) => {
                let message = format!("returned {} after fmi2Terminate{}", a.name(), recent_log(instance));
                out.error("FMI2 2.1.6", "run: fmi2Reset", message);
            }
            None => {}
        }
    }
    out.at("fmi2FreeInstance");
    check_memory_after(owned, md, out);
}

/// Declared variable steps: a half step, then a full one.
fn variable_steps(instance: &mut Instance, t: Timing, out: &mut Out) {
    let at = "<CoSimulation> canHandleVariableCommunicationStepSize";
    out.at("fmi2DoStep with half the step size");
    let half = t.step / 2.0;
    if let Some(a) = raw!(instance, DoStep, fmi2DoStep(t.start, half, 1)).filter(|a| !a.succeeded()) {
        let message = format!(
            "declared true, but a step of {half} after one of {} returned {}{}",
            t.step,
            a.name(),
            recent_log(instance)
        );
        out.error("FMI2 4.3.1", at, message);
    } else if let Some(a) = raw!(instance, DoStep, fmi2DoStep(t.start + half, t.step, 1)).filter(|a| !a.succeeded()) {
        let message = format!(
            "declared true, but a step of {} after one of {half} returned {}{}",
            t.step,
            a.name(),
            recent_log(instance)
        );
        out.error("FMI2 4.3.1", at, message);
    } else {
        out.checked("variable communication step size");
    }
}

/// The value reference of the first Real variable of this causality.
fn first(model: &Model, causality: Causality) -> Option<u32> {
    let k = (0..model.variables().len())
        .find(|&k| model.causality(k) == Some(causality) && model.base_type(k) == Some(BaseType::Real))?;
    model.value_reference(k)
}

/// Declared capabilities that are single calls: they must work.
fn capability_calls(instance: &mut Instance, model: &Model, out: &mut Out) {
    let Some(cs) = &model.md.co_simulation else { return };
    let (input, output) = (first(model, Causality::Input), first(model, Causality::Output));
    if cs.provides_directional_derivative == Some(true) {
        if let (Some(i), Some(o)) = (input, output) {
            out.at("fmi2GetDirectionalDerivative");
            let (known, unknown, dv) = ([i], [o], [1.0]);
            let mut res = [0.0];
            let answer = raw!(
                instance,
                GetDirectionalDerivative,
                fmi2GetDirectionalDerivative(unknown.as_ptr(), 1, known.as_ptr(), 1, dv.as_ptr(), res.as_mut_ptr())
            );
            if let Some(a) = answer.filter(|a| !a.is(Status::Ok)) {
                let message = format!(
                    "declared true, but fmi2GetDirectionalDerivative returned {}{}",
                    a.name(),
                    recent_log(instance)
                );
                out.error("FMI2 2.1.9", "<CoSimulation> providesDirectionalDerivative", message);
            }
        }
    }
    if cs.can_interpolate_inputs == Some(true) {
        if let Some(i) = input {
            out.at("fmi2SetRealInputDerivatives");
            let (vr, order, value) = ([i], [1 as fmi2Integer], [0.0]);
            let answer = raw!(
                instance,
                SetRealInputDerivatives,
                fmi2SetRealInputDerivatives(vr.as_ptr(), 1, order.as_ptr(), value.as_ptr())
            );
            if let Some(a) = answer.filter(|a| !a.is(Status::Ok)) {
                let message = format!("declared true, but fmi2SetRealInputDerivatives returned {}", a.name());
                out.error("FMI2 4.2.1", "<CoSimulation> canInterpolateInputs", message);
            }
        }
    }
    let order = cs.max_output_derivative_order.unwrap_or(0);
    if order >= 1 {
        if let Some(o) = output {
            out.at("fmi2GetRealOutputDerivatives");
            let (vr, first_order) = ([o], [1 as fmi2Integer]);
            let mut value = [0.0];
            let answer = raw!(
                instance,
                GetRealOutputDerivatives,
                fmi2GetRealOutputDerivatives(vr.as_ptr(), 1, first_order.as_ptr(), value.as_mut_ptr())
            );
            if let Some(a) = answer.filter(|a| !a.is(Status::Ok)) {
                let message =
                    format!("declared {order}, but fmi2GetRealOutputDerivatives of order 1 returned {}", a.name());
                out.error("FMI2 4.2.1", "<CoSimulation> maxOutputDerivativeOrder", message);
            }
        }
    }
}

const STATE_FLAG: &str = "<CoSimulation> canGetAndSetFMUstate";

/// What a restored state is compared with: the values when it was saved,
/// and after stepping on from there.
struct Replay<'a> {
    model: &'a Model,
    t: Timing,
    from: f64,
    steps: u64,
    saved: &'a [Option<Value>],
    after: &'a [Option<Value>],
}

fn restore_and_compare(instance: &mut Instance, replay: &Replay<'_>, state: fmi2FMUstate, how: &str, out: &mut Out) {
    out.at(&format!("fmi2SetFMUstate ({how})"));
    match raw!(instance, SetFMUstate, fmi2SetFMUstate(state)) {
        Some(a) if a.is(Status::Ok) => {}
        Some(a) => {
            let message = format!("fmi2SetFMUstate ({how}) returned {}{}", a.name(), recent_log(instance));
            out.error("FMI2 2.1.8", STATE_FLAG, message);
            return;
        }
        None => return,
    }
    let model = replay.model;
    let restored = read_all(instance, model, &format!("after restoring ({how})"), out);
    report_differences(model, replay.saved, &restored, &format!("restoring the state ({how})"), out);
    if step(instance, &model.md, replay.from, replay.steps, replay.t, "state", out).is_some() {
        let again = read_all(instance, model, &format!("after stepping on from the restored state ({how})"), out);
        report_differences(model, replay.after, &again, &format!("stepping on from the restored state ({how})"), out);
    }
}

/// The state probe: get a state, step, restore it, step again: the values
/// must repeat; the same through serialization when declared.
pub(crate) fn state_probe(model: &Model, binary: &Path, root: &Path, settings: &RunSettings, out: &mut Out) {
    let md = &model.md;
    let Some(cs) = &md.co_simulation else { return };
    let loaded = match Loaded::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => return out.skip(&format!("state: cannot load the binary: {e}")),
    };
    let Some(t) = timing(md, settings, out) else { return };
    let Some(mut owned) = start(&loaded, md, t, "state", out) else { return };
    let instance = &mut owned;
    let total = steps_to(t, t.start);
    let (k1, k2) = ((total / 3).min(5), (total / 3).clamp(1, 5));
    let Some(t1) = step(instance, md, t.start, k1, t, "state", out) else { return };
    out.at("fmi2GetFMUstate");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    match raw!(instance, GetFMUstate, fmi2GetFMUstate(&mut state)) {
        Some(a) if a.is(Status::Ok) && !state.is_null() => {}
        Some(a) => {
            let message = format!("declared true, but fmi2GetFMUstate returned {}{}", a.name(), recent_log(instance));
            out.error("FMI2 2.1.8", STATE_FLAG, message);
            return;
        }
        None => return,
    }
    out.checked("FMU state get/set");
    let saved = read_all(instance, model, "when the state was saved", out);
    let Some(_) = step(instance, md, t1, k2, t, "state", out) else { return };
    let after = read_all(instance, model, "after stepping on", out);
    let replay = Replay { model, t, from: t1, steps: k2, saved: &saved, after: &after };
    restore_and_compare(instance, &replay, state, "fmi2GetFMUstate", out);
    if cs.can_serialize_fmu_state() {
        out.checked("FMU state serialization");
        serialize_and_restore(instance, &replay, state, out);
    }
    out.at("fmi2FreeFMUstate");
    if let Some(a) = raw!(instance, FreeFMUstate, fmi2FreeFMUstate(&mut state)).filter(|a| !a.is(Status::Ok)) {
        out.error("FMI2 2.1.8", STATE_FLAG, format!("fmi2FreeFMUstate returned {}", a.name()));
    }
    out.at("fmi2FreeInstance");
    check_memory_after(owned, md, out);
}

/// Serialize the state, deserialize the bytes, and restore that copy.
fn serialize_and_restore(instance: &mut Instance, replay: &Replay<'_>, state: fmi2FMUstate, out: &mut Out) {
    let at = "<CoSimulation> canSerializeFMUstate";
    out.at("fmi2SerializedFMUstateSize");
    let mut size = 0usize;
    match raw!(instance, SerializedFMUstateSize, fmi2SerializedFMUstateSize(state, &mut size)) {
        Some(a) if a.is(Status::Ok) => {}
        Some(a) => {
            out.error("FMI2 2.1.8", at, format!("declared true, but fmi2SerializedFMUstateSize returned {}", a.name()));
            return;
        }
        None => return,
    }
    // The size is the FMU's word: an impossible one is a finding, not an
    // abort of the probe that would read as the FMU crashing.
    let mut buf: Vec<fmi2Byte> = Vec::new();
    if buf.try_reserve_exact(size).is_err() {
        let message = format!("fmi2SerializedFMUstateSize gave {size} bytes, which cannot be allocated");
        out.error("FMI2 2.1.8", at, message);
        return;
    }
    buf.resize(size, 0);
    out.at("fmi2SerializeFMUstate");
    let answer = raw!(instance, SerializeFMUstate, fmi2SerializeFMUstate(state, buf.as_mut_ptr(), size));
    if !answer.as_ref().is_some_and(|a| a.is(Status::Ok)) {
        let shown = answer.map_or("nothing".to_string(), |a| a.name());
        out.error("FMI2 2.1.8", at, format!("fmi2SerializeFMUstate returned {shown}"));
        return;
    }
    let mut copy: fmi2FMUstate = std::ptr::null_mut();
    out.at("fmi2DeSerializeFMUstate");
    match raw!(instance, DeSerializeFMUstate, fmi2DeSerializeFMUstate(buf.as_ptr(), size, &mut copy)) {
        Some(a) if a.is(Status::Ok) && !copy.is_null() => {
            restore_and_compare(instance, replay, copy, "serialized and deserialized", out);
            // A failing free of the copy is not a finding of its own: the
            // original state's free below is checked.
            let _ = raw!(instance, FreeFMUstate, fmi2FreeFMUstate(&mut copy));
        }
        Some(a) => {
            let message = format!("fmi2DeSerializeFMUstate returned {}{}", a.name(), recent_log(instance));
            out.error("FMI2 2.1.8", at, message);
        }
        None => {}
    }
}

fn report_differences(model: &Model, a: &[Option<Value>], b: &[Option<Value>], what: &str, out: &mut Out) {
    let differ: Vec<&str> = model
        .variables()
        .iter()
        .zip(a.iter().zip(b))
        .filter(|(_, (x, y))| x.is_some() && y.is_some() && !same_value(x.as_ref(), y.as_ref()))
        .map(|(v, _)| v.name.as_str())
        .collect();
    if !differ.is_empty() {
        let shown: Vec<&str> = differ.iter().take(5).copied().collect();
        let message = format!("{what} does not reproduce {} variable(s): {}", differ.len(), shown.join(", "));
        out.error("FMI2 2.1.8", "FMU state", message);
    }
}

fn same_value(a: Option<&Value>, b: Option<&Value>) -> bool {
    match (a, b) {
        (Some(Value::Real(x)), Some(Value::Real(y))) => {
            x == y || (x.is_nan() && y.is_nan()) || (x - y).abs() <= 1e-12 * x.abs().max(y.abs())
        }
        _ => a == b,
    }
}

/// The illegal call sequences: (name, what it does, the rule it breaks).
pub(crate) const ILLEGAL: &[(&str, &str, &str)] = &[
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
pub(crate) fn illegal_probe(
    name: &str,
    model: &Model,
    binary: &Path,
    root: &Path,
    settings: &RunSettings,
    out: &mut Out,
) {
    let Some(&(_, what, rule)) = ILLEGAL.iter().find(|(n, _, _)| *n == name) else {
        return out.error("mgfmu", format!("probe illegal:{name}"), "unknown illegal sequence");
    };
    let md = &model.md;
    let loaded = match Loaded::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => return out.skip(&format!("illegal:{name}: cannot load the binary: {e}")),
    };
    let Some(t) = timing(md, settings, out) else { return };
    let n = model.variables().len();
    let any_real = (0..n).find(|&k| model.base_type(k) == Some(BaseType::Real)).and_then(|k| model.value_reference(k));
    let real_output = first(model, Causality::Output);
    let unused_vr = (0..n).filter_map(|k| model.value_reference(k)).max().map_or(0, |m| m.saturating_add(1));
    let before_init =
        matches!(name, "dostep-before-init" | "get-before-init" | "exit-init-without-enter" | "enter-init-twice");
    let mut owned = if before_init {
        out.at("fmi2Instantiate");
        match loaded.instantiate("illegal", &loaded.guid, false) {
            Ok(i) => i,
            Err(_) => return out.skip(&format!("illegal:{name}: fmi2Instantiate failed")),
        }
    } else {
        match start(&loaded, md, t, "illegal", out) {
            Some(i) => i,
            None => return,
        }
    };
    let instance = &mut owned;
    out.at(what);
    let mut x = [0.0f64];
    let answer = match name {
        "dostep-before-init" => raw!(instance, DoStep, fmi2DoStep(t.start, t.step, 1)),
        "get-before-init" => match any_real {
            Some(vr) => raw!(instance, GetReal, fmi2GetReal([vr].as_ptr(), 1, x.as_mut_ptr())),
            None => None,
        },
        "exit-init-without-enter" => raw!(instance, ExitInitializationMode, fmi2ExitInitializationMode()),
        "enter-init-twice" => match raw!(instance, EnterInitializationMode, fmi2EnterInitializationMode()) {
            Some(a) if a.succeeded() => raw!(instance, EnterInitializationMode, fmi2EnterInitializationMode()),
            _ => None,
        },
        "setup-after-init" => raw!(instance, SetupExperiment, fmi2SetupExperiment(0, 0.0, t.start, 0, 0.0)),
        "set-output-in-step" => match real_output {
            Some(vr) => raw!(instance, SetReal, fmi2SetReal([vr].as_ptr(), 1, [1.0].as_ptr())),
            None => None,
        },
        "dostep-negative-step" => raw!(instance, DoStep, fmi2DoStep(t.start, -t.step, 1)),
        "get-unknown-vr" => raw!(instance, GetReal, fmi2GetReal([unused_vr].as_ptr(), 1, x.as_mut_ptr())),
        "dostep-after-terminate" => match raw!(instance, Terminate, fmi2Terminate()) {
            Some(a) if a.succeeded() => raw!(instance, DoStep, fmi2DoStep(t.start, t.step, 1)),
            _ => None,
        },
        _ => None,
    };
    match answer {
        None => out.skip(&format!("illegal:{name}: not applicable to this FMU")),
        Some(a) => {
            out.checked(&format!("illegal:{name}"));
            if a.succeeded() {
                let message = format!("{what} was accepted ({}); a robust FMU answers fmi2Error", a.name());
                out.warning(rule, format!("probe illegal:{name}"), message);
            }
        }
    }
    // What the FMU logged about the illegal call is not a finding.
    let _ = instance.take_records();
    out.at("fmi2FreeInstance after an illegal call");
    drop(owned);
}
