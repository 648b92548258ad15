//! The Model Exchange run probe: instantiate for Model Exchange, initialize
//! with the defaults, run the event iteration, then integrate from start to
//! stop with an integrator of the checker's own (classical fourth-order
//! Runge-Kutta, the default experiment's step size), watching the event
//! indicators, landing on time events and handling each event with the
//! event iteration. At the stop time the state variables must read what
//! fmi2GetContinuousStates hands out, and the derivative variables what
//! fmi2GetDerivatives hands out.

use super::binary::{check_memory_after, instantiate_log, raw, recent_log, Answer, Loaded};
use super::probe::{Model, Out, RunSettings};
use mgfmu_fmi2::{Call, Interface, ModelDescription};
use mgfmu_import::binding::fmi2EventInfo;
use mgfmu_import::Instance;
use std::path::Path;

/// At most this many fmi2NewDiscreteStates passes at one event.
const MAX_EVENT_PASSES: usize = 100;

/// At most this many steps (a smaller default step is stretched to it).
const MAX_STEPS: u64 = 100_000;

const RULE: &str = "FMI2 3.2";

struct Me<'a> {
    instance: Instance,
    out: &'a mut Out,
    nx: usize,
    nz: usize,
}

impl Me<'_> {
    /// A call that must succeed; Err(()) after reporting it.
    fn must(&mut self, call: Call, answer: Option<Answer>, when: f64) -> Result<(), ()> {
        match answer {
            Some(a) if a.succeeded() => Ok(()),
            Some(a) => {
                let message = format!("returned {} at t = {when}{}", a.name(), recent_log(&mut self.instance));
                self.out.error(RULE, format!("Model Exchange: {call}"), message);
                Err(())
            }
            // Missing function: the binary probe reports it.
            None => Err(()),
        }
    }

    fn derivatives(&mut self, t: f64) -> Result<Vec<f64>, ()> {
        let mut dx = vec![0.0; self.nx];
        let (p, n) = (dx.as_mut_ptr(), self.nx);
        let a = raw!(&mut self.instance, GetDerivatives, fmi2GetDerivatives(p, n));
        self.must(Call::GetDerivatives, a, t)?;
        if let Some(k) = dx.iter().position(|v| !v.is_finite()) {
            let message = format!("derivative {} is {} at t = {t} with finite states", k + 1, dx[k]);
            self.out.error(RULE, "Model Exchange: fmi2GetDerivatives", message);
            return Err(());
        }
        Ok(dx)
    }

    fn set_states(&mut self, t: f64, x: &[f64]) -> Result<(), ()> {
        let a = raw!(&mut self.instance, SetTime, fmi2SetTime(t));
        self.must(Call::SetTime, a, t)?;
        if self.nx == 0 {
            return Ok(());
        }
        let (p, n) = (x.as_ptr(), x.len());
        let a = raw!(&mut self.instance, SetContinuousStates, fmi2SetContinuousStates(p, n));
        self.must(Call::SetContinuousStates, a, t)
    }

    fn states(&mut self, t: f64) -> Result<Vec<f64>, ()> {
        let mut x = vec![0.0; self.nx];
        let (p, n) = (x.as_mut_ptr(), self.nx);
        let a = raw!(&mut self.instance, GetContinuousStates, fmi2GetContinuousStates(p, n));
        self.must(Call::GetContinuousStates, a, t)?;
        Ok(x)
    }

    fn indicators(&mut self, t: f64) -> Result<Vec<f64>, ()> {
        let mut z = vec![0.0; self.nz];
        if self.nz == 0 {
            return Ok(z);
        }
        let (p, n) = (z.as_mut_ptr(), self.nz);
        let a = raw!(&mut self.instance, GetEventIndicators, fmi2GetEventIndicators(p, n));
        self.must(Call::GetEventIndicators, a, t)?;
        Ok(z)
    }

    /// The event iteration at t (the instance is in Event Mode); returns
    /// (terminate, next time event).
    fn event_iteration(&mut self, t: f64) -> Result<(bool, Option<f64>), ()> {
        for _ in 0..MAX_EVENT_PASSES {
            // SAFETY: a plain C struct of integers and a double.
            let mut info: fmi2EventInfo = unsafe { std::mem::zeroed() };
            let p = &mut info as *mut fmi2EventInfo;
            let a = raw!(&mut self.instance, NewDiscreteStates, fmi2NewDiscreteStates(p));
            self.must(Call::NewDiscreteStates, a, t)?;
            if info.terminateSimulation != 0 {
                return Ok((true, None));
            }
            if info.newDiscreteStatesNeeded == 0 {
                let next = (info.nextEventTimeDefined != 0).then_some(info.nextEventTime);
                if let Some(te) = next.filter(|&te| !(te > t)) {
                    let message = format!("nextEventTime = {te} is not after the event at t = {t}");
                    self.out.error(RULE, "Model Exchange: fmi2NewDiscreteStates", message);
                    return Err(());
                }
                return Ok((false, next));
            }
        }
        let message = format!("the event iteration at t = {t} did not end after {MAX_EVENT_PASSES} passes");
        self.out.error(RULE, "Model Exchange: fmi2NewDiscreteStates", message);
        Err(())
    }

    fn enter_continuous(&mut self, t: f64) -> Result<(), ()> {
        let a = raw!(&mut self.instance, EnterContinuousTimeMode, fmi2EnterContinuousTimeMode());
        self.must(Call::EnterContinuousTimeMode, a, t)
    }

    /// An event at t from Continuous-Time Mode; back in it afterwards.
    fn event(&mut self, t: f64) -> Result<(bool, Option<f64>), ()> {
        let a = raw!(&mut self.instance, EnterEventMode, fmi2EnterEventMode());
        self.must(Call::EnterEventMode, a, t)?;
        let r = self.event_iteration(t)?;
        if !r.0 {
            self.enter_continuous(t)?;
        }
        Ok(r)
    }

    /// One RK4 step of size h from (t, x).
    fn rk4(&mut self, t: f64, x: &[f64], h: f64) -> Result<Vec<f64>, ()> {
        let at = |x: &[f64], k: &[f64], c: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + c * b).collect() };
        let k1 = self.derivatives(t)?;
        let x2 = at(x, &k1, h / 2.0);
        self.set_states(t + h / 2.0, &x2)?;
        let k2 = self.derivatives(t + h / 2.0)?;
        let x3 = at(x, &k2, h / 2.0);
        self.set_states(t + h / 2.0, &x3)?;
        let k3 = self.derivatives(t + h / 2.0)?;
        let x4 = at(x, &k3, h);
        self.set_states(t + h, &x4)?;
        let k4 = self.derivatives(t + h)?;
        let x1: Vec<f64> = (0..x.len()).map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect();
        self.set_states(t + h, &x1)?;
        Ok(x1)
    }
}

/// Start, stop, step of the default experiment (or the command line's).
fn timing(md: &ModelDescription, settings: &RunSettings) -> (f64, f64, f64) {
    let de = md.default_experiment.unwrap_or_default();
    let start = de.start_time.unwrap_or(0.0);
    let stop = settings.stop.or(de.stop_time).unwrap_or(start + 1.0);
    let step = settings.step.or(de.step_size).unwrap_or((stop - start) / 100.0);
    (start, stop, step.max((stop - start) / MAX_STEPS as f64))
}

/// The Model Exchange probe (`mgfmu __check-probe me DIR`).
pub(crate) fn me_probe(model: &Model, binary: &Path, root: &Path, settings: &RunSettings, out: &mut Out) {
    let md = &model.md;
    let loaded = match Loaded::load(binary, root, md) {
        Ok(f) => f,
        Err(e) => return out.skip(&format!("Model Exchange: cannot load the binary: {e}")),
    };
    let (start, stop, h) = timing(md, settings);
    if !(stop > start && h > 0.0 && stop.is_finite()) {
        return out.error("mgfmu", "Model Exchange", format!("cannot run from {start} to {stop} with step {h}"));
    }
    out.at("fmi2Instantiate (fmi2ModelExchange)");
    let instance = match loaded.instantiate_as(Interface::ModelExchange, "me", &loaded.guid, false) {
        Ok(i) => i,
        Err(e) => {
            let message = format!("fmi2Instantiate for Model Exchange failed{}", instantiate_log(&e));
            return out.error(RULE, "Model Exchange: fmi2Instantiate", message);
        }
    };
    let nx = md.model_structure.derivatives().len();
    let nz = md.number_of_event_indicators.unwrap_or(0) as usize;
    let mut me = Me { instance, out, nx, nz };
    let result = run(&mut me, model, start, stop, h);
    let Me { instance, out, .. } = me;
    if let Ok(summary) = result {
        out.checked(&format!(
            "Model Exchange: {nx} states, {nz} event indicators, RK4 {start} -> {stop} s, step {h}: {summary}"
        ));
    }
    out.at("fmi2FreeInstance (Model Exchange)");
    check_memory_after(instance, md, out);
}

fn run(me: &mut Me<'_>, model: &Model, start: f64, stop: f64, h: f64) -> Result<String, ()> {
    let md = &model.md;
    let de = md.default_experiment.unwrap_or_default();
    let (tolerance_defined, tolerance) = (i32::from(de.tolerance.is_some()), de.tolerance.unwrap_or(0.0));
    me.out.at("fmi2SetupExperiment (Model Exchange)");
    let a = raw!(&mut me.instance, SetupExperiment, fmi2SetupExperiment(tolerance_defined, tolerance, start, 1, stop));
    me.must(Call::SetupExperiment, a, start)?;
    let a = raw!(&mut me.instance, EnterInitializationMode, fmi2EnterInitializationMode());
    me.must(Call::EnterInitializationMode, a, start)?;
    let a = raw!(&mut me.instance, ExitInitializationMode, fmi2ExitInitializationMode());
    me.must(Call::ExitInitializationMode, a, start)?;
    me.out.at("the initial event iteration");
    let (mut stopped, mut next_time_event) = me.event_iteration(start)?;
    if stopped {
        return Ok("the FMU asked to terminate at the start".into());
    }
    me.enter_continuous(start)?;
    let mut nominal = vec![0.0; me.nx];
    let (p, n) = (nominal.as_mut_ptr(), me.nx);
    if n > 0 {
        let a = raw!(&mut me.instance, GetNominalsOfContinuousStates, fmi2GetNominalsOfContinuousStates(p, n));
        me.must(Call::GetNominalsOfContinuousStates, a, start)?;
    }
    if let Some(k) = nominal.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        let message = format!("the nominal of state {} is {}; nominals are positive", k + 1, nominal[k]);
        me.out.error(RULE, "Model Exchange: fmi2GetNominalsOfContinuousStates", message);
    }
    me.out.at("integrating (Model Exchange)");
    let mut t = start;
    let mut x = me.states(t)?;
    let mut z = me.indicators(t)?;
    let (mut steps, mut state_events, mut time_events, mut step_events) = (0u64, 0, 0, 0);
    // The grid start + k h (no drift from adding h), cut at time events.
    let mut k = 0u64;
    while t < stop && !stopped {
        let grid = start + (k + 1) as f64 * h;
        let mut t1 = if stop - grid <= 1e-9 * h { stop } else { grid };
        let timed = next_time_event.is_some_and(|te| te <= t1);
        match next_time_event.filter(|_| timed) {
            Some(te) if te < t1 => t1 = te,
            _ => k += 1,
        }
        x = me.rk4(t, &x, t1 - t)?;
        t = t1;
        steps += 1;
        let (mut enter, mut terminate) = (0, 0);
        let (pe, pt) = (&mut enter as *mut i32, &mut terminate as *mut i32);
        let a = raw!(&mut me.instance, CompletedIntegratorStep, fmi2CompletedIntegratorStep(1, pe, pt));
        me.must(Call::CompletedIntegratorStep, a, t)?;
        if terminate != 0 {
            stopped = true;
            break;
        }
        let z1 = me.indicators(t)?;
        let crossed = z.iter().zip(&z1).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        state_events += usize::from(crossed);
        time_events += usize::from(timed);
        step_events += usize::from(enter != 0);
        if crossed || timed || enter != 0 {
            let (s, next) = me.event(t)?;
            stopped = s;
            next_time_event = next;
            x = me.states(t)?;
            z = me.indicators(t)?;
        } else {
            z = z1;
        }
    }
    consistency(me, model, t, &x)?;
    let a = raw!(&mut me.instance, Terminate, fmi2Terminate());
    me.must(Call::Terminate, a, t)?;
    let end = if stopped { format!("the FMU asked to terminate at t = {t}") } else { format!("reached t = {t}") };
    Ok(format!(
        "{steps} steps, {state_events} state events, {time_events} time events, {step_events} step events, {end}"
    ))
}

/// At the end: each state variable (the one a `derivative` attribute names)
/// reads x, and each derivative variable reads dx/dt.
fn consistency(me: &mut Me<'_>, model: &Model, t: f64, x: &[f64]) -> Result<(), ()> {
    let md = &model.md;
    let dx = me.derivatives(t)?;
    for (k, u) in md.model_structure.derivatives().iter().enumerate() {
        let Some(d) = md.variable_at(u.index) else { continue };
        let state = d.derivative().and_then(|s| md.variable_at(s));
        let pairs = [(d, dx[k], "fmi2GetDerivatives"), (state.unwrap_or(d), x[k], "fmi2GetContinuousStates")];
        for (v, expected, from) in pairs.into_iter().take(if state.is_some() { 2 } else { 1 }) {
            let vr = v.value_reference;
            let mut got = f64::NAN;
            let (pv, pg) = (&vr as *const u32, &mut got as *mut f64);
            let a = raw!(&mut me.instance, GetReal, fmi2GetReal(pv, 1, pg));
            me.must(Call::GetReal, a, t)?;
            let close = got == expected || (got - expected).abs() <= 1e-12 * expected.abs().max(1e-300);
            if !close {
                let message = format!("fmi2GetReal reads {got} at t = {t}, {from} element {} says {expected}", k + 1);
                me.out.error(RULE, format!("Model Exchange: \"{}\"", v.name), message);
            }
        }
    }
    Ok(())
}
