//! The attack FMU's variables: their declarations (names, units,
//! descriptions, starts) and the reading and validation of its parameters.
//! docs/attack-ports.md documents the same scheme for users.

use super::lti::LtiParams;
use super::slot::{AttackKind, Fixed, Tunable};
use super::time::before;
use crate::fmu::{ModelError, VarSpec, Values, VariableTable, Vr};
use crate::system::System;
use serde::{Deserialize, Serialize};

/// `t_stop` default: the attack never stops.
pub const NEVER: f64 = 1e300;

/// Defaults of `lti.omega.t_start` and `lti.mP_P.t_start`: the paper's
/// cases 1 and 2 (Section VI) start the frequency attack at 10 s and the
/// power attack at 30 s, from d = 0 (the paper gives no d(t_start) there).
pub const DEFAULT_T_START_OMEGA: f64 = 10.0;
pub const DEFAULT_T_START_P: f64 = 30.0;

/// The two signals every DG transmits over Sigma.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Signal {
    Omega,
    MpP,
}

impl Signal {
    pub const BOTH: [Signal; 2] = [Signal::Omega, Signal::MpP];

    /// The name part in the variable names.
    pub fn name(self) -> &'static str {
        match self {
            Signal::Omega => "omega",
            Signal::MpP => "mP_P",
        }
    }

    fn what(self, j: usize) -> String {
        match self {
            Signal::Omega => format!("frequency omega_{j} of DG{j}"),
            Signal::MpP => format!("droop-scaled active power m_P,{j}*P_{j} of DG{j}"),
        }
    }
}

/// The value references of one attack slot's parameters, with the prefix
/// of their names (`link[1,2].omega`, `sender[2].omega`) for messages.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SlotPorts {
    pub prefix: String,
    kind: Vr,
    t_start: Vr,
    t_stop: Vr,
    magnitude: Vr,
    rate: Vr,
    frequency: Vr,
    phase: Vr,
    period: Vr,
    delay: Vr,
    t_rec: Vr,
    window: Vr,
    seed: Vr,
}

/// The LTI attack's value references for one signal.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LtiPorts {
    prefix: String,
    m: usize,
    n: usize,
    t_start: Vr,
    t_stop: Vr,
    d0: Vec<Vr>,
    on: Vec<Vr>,
    f: Vec<Vr>,
    g: Vec<Vr>,
    /// Outputs: the state d[k].
    pub d: Vec<Vr>,
}

/// Everything of one signal.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SignalPorts {
    pub signal: Signal,
    /// Inputs, per DG.
    pub tx: Vec<Vr>,
    /// Outputs, per directed link.
    pub rx: Vec<Vr>,
    /// Outputs rx - tx, per directed link.
    pub delta: Vec<Vr>,
    pub sender: Vec<SlotPorts>,
    pub link: Vec<SlotPorts>,
    pub lti: LtiPorts,
}

/// Where the LTI attack's defaults come from in the system file.
struct LtiDefaults<'a> {
    f: &'a [Vec<f64>],
    g: &'a [Vec<f64>],
    t_start: f64,
}

fn table_err(e: crate::fmu::variables::TableError) -> ModelError {
    ModelError::new(format!("attack model: {e}"))
}

/// Declare all variables; the order is inputs, outputs, parameters.
pub fn declare(system: &System, links: &[(usize, usize)]) -> Result<(VariableTable, [SignalPorts; 2]), ModelError> {
    let n = system.n_dg();
    let a = &system.attack;
    let mut t = VariableTable::new();
    let add = |t: &mut VariableTable, spec: VarSpec| t.add(spec).map_err(table_err);

    let mut tx = [Vec::new(), Vec::new()];
    for (s, sig) in Signal::BOTH.into_iter().enumerate() {
        for j in 1..=n {
            let (start, note) = match sig {
                Signal::Omega => (system.omega_star, "start omega*"),
                Signal::MpP => (0.0, "P in the plant's power convention"),
            };
            tx[s].push(add(
                &mut t,
                VarSpec::real(
                    format!("tx[{j}].{}", sig.name()),
                    format!("{} as DG{j} transmits it over Sigma (rad/s; {note})", sig.what(j)),
                )
                .input(start)
                .unit("rad/s"),
            )?);
        }
    }
    let mut rx = [Vec::new(), Vec::new()];
    for &(i, j) in links {
        for (s, sig) in Signal::BOTH.into_iter().enumerate() {
            rx[s].push(add(
                &mut t,
                VarSpec::real(
                    format!("rx[{i},{j}].{}", sig.name()),
                    format!(
                        "{} as DG{i} receives it over the Sigma link {j}->{i} (rad/s); equals tx[{j}].{} when no attack is in force",
                        sig.what(j),
                        sig.name()
                    ),
                )
                .output()
                .unit("rad/s"),
            )?);
        }
    }
    let mut delta = [Vec::new(), Vec::new()];
    for &(i, j) in links {
        for (s, sig) in Signal::BOTH.into_iter().enumerate() {
            delta[s].push(add(
                &mut t,
                VarSpec::real(
                    format!("link[{i},{j}].{}.delta", sig.name()),
                    format!(
                        "corruption rx[{i},{j}].{0} - tx[{j}].{0} of link {j}->{i} by all attacks together (rad/s)",
                        sig.name()
                    ),
                )
                .output()
                .unit("rad/s"),
            )?);
        }
    }
    let mut lti_d = [Vec::new(), Vec::new()];
    for (s, sig) in Signal::BOTH.into_iter().enumerate() {
        for (k, &[from, to]) in a.links.iter().enumerate() {
            lti_d[s].push(add(
                &mut t,
                VarSpec::real(
                    format!("lti.{}.d[{}]", sig.name(), k + 1),
                    format!(
                        "LTI attack state d_{}[{}], added to rx[{to},{from}].{} while in force, 0 otherwise (rad/s)",
                        if sig == Signal::Omega { "omega" } else { "P" },
                        k + 1,
                        sig.name()
                    ),
                )
                .output()
                .unit("rad/s"),
            )?);
        }
    }

    let mut out = Vec::new();
    let mut ordinal = 0u32;
    for (s, sig) in Signal::BOTH.into_iter().enumerate() {
        let mut sender = Vec::new();
        for j in 1..=n {
            ordinal += 1;
            let prefix = format!("sender[{j}].{}", sig.name());
            let scope = format!("all Sigma links leaving DG{j} (before the link attacks)");
            sender.push(declare_slot(&mut t, prefix, &scope, ordinal)?);
        }
        let mut link = Vec::new();
        for &(i, j) in links {
            ordinal += 1;
            let prefix = format!("link[{i},{j}].{}", sig.name());
            let scope = format!("the Sigma link {j}->{i} (after sender[{j}].{})", sig.name());
            link.push(declare_slot(&mut t, prefix, &scope, ordinal)?);
        }
        let defaults = match sig {
            Signal::Omega => LtiDefaults { f: &a.f_omega, g: &a.g_omega, t_start: DEFAULT_T_START_OMEGA },
            Signal::MpP => LtiDefaults { f: &a.f_p, g: &a.g_p, t_start: DEFAULT_T_START_P },
        };
        let lti = declare_lti(&mut t, system, sig, &defaults, std::mem::take(&mut lti_d[s]))?;
        out.push(SignalPorts {
            signal: sig,
            tx: std::mem::take(&mut tx[s]),
            rx: std::mem::take(&mut rx[s]),
            delta: std::mem::take(&mut delta[s]),
            sender,
            link,
            lti,
        });
    }
    let [omega, mpp]: [SignalPorts; 2] = out.try_into().map_err(|_| ModelError::new("attack model: two signals expected"))?;
    Ok((t, [omega, mpp]))
}

fn declare_slot(t: &mut VariableTable, prefix: String, scope: &str, seed: u32) -> Result<SlotPorts, ModelError> {
    let kind = t
        .add(
            VarSpec::integer(
                format!("{prefix}.kind"),
                format!("attack on {scope}: {}; see docs/attack-ports.md", AttackKind::legend()),
            )
            .tunable(0.0)
            .min(0.0)
            .max((AttackKind::ALL.len() - 1) as f64),
        )
        .map_err(table_err)?;
    let mut real_p = |field: &str, start: f64, tunable: bool, unit: &str, desc: &str, min: Option<f64>| {
        let mut spec = VarSpec::real(format!("{prefix}.{field}"), format!("{desc} ({unit})"));
        spec = if tunable { spec.tunable(start) } else { spec.parameter(start) };
        spec = spec.unit(unit);
        if let Some(m) = min {
            spec = spec.min(m);
        }
        t.add(spec).map_err(table_err)
    };
    let t_start = real_p("t_start", 0.0, true, "s", "time the attack starts (in force for t_start <= t < t_stop)", None)?;
    let t_stop = real_p("t_stop", NEVER, true, "s", "time the attack stops; default 1e300 = never", None)?;
    let magnitude = real_p(
        "magnitude",
        0.0,
        true,
        "rad/s",
        "bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4)",
        None,
    )?;
    let rate = real_p("rate", 0.0, true, "rad/s2", "ramp slope: added value rate*(t - t_start) (kind 2)", None)?;
    let frequency = real_p(
        "frequency",
        1.0,
        true,
        "Hz",
        "sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3)",
        None,
    )?;
    let phase = real_p("phase", 0.0, true, "rad", "sinusoid phase at t_start (kind 3)", None)?;
    let period = real_p(
        "period",
        1e-3,
        true,
        "s",
        "noise sample period: a new independent value every period from t_start (kind 4), > 0",
        None,
    )?;
    let delay = real_p(
        "delay",
        0.0,
        false,
        "s",
        "transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay > 0",
        Some(0.0),
    )?;
    let t_rec = real_p("t_rec", 0.0, false, "s", "start of the replay recording window (kind 5)", None)?;
    let window = real_p(
        "window",
        0.0,
        false,
        "s",
        "length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start >= t_rec+T (kind 5); 0 records nothing",
        Some(0.0),
    )?;
    let seed = t
        .add(
            VarSpec::integer(format!("{prefix}.seed"), "seed of the noise (kind 4); the sequence depends on it only")
                .parameter(seed as f64)
                .min(0.0),
        )
        .map_err(table_err)?;
    Ok(SlotPorts { prefix, kind, t_start, t_stop, magnitude, rate, frequency, phase, period, delay, t_rec, window, seed })
}

fn declare_lti(
    t: &mut VariableTable,
    system: &System,
    sig: Signal,
    def: &LtiDefaults,
    d: Vec<Vr>,
) -> Result<LtiPorts, ModelError> {
    let n = system.n_dg();
    let links = &system.attack.links;
    let m = links.len();
    let prefix = format!("lti.{}", sig.name());
    let var = match sig {
        Signal::Omega => "d_omega",
        Signal::MpP => "d_P",
    };
    let x = match sig {
        Signal::Omega => "x = tx[j].omega",
        Signal::MpP => "x = tx[j].mP_P",
    };
    let mut add = |spec: VarSpec| t.add(spec).map_err(table_err);
    let t_start = add(VarSpec::real(
        format!("{prefix}.t_start"),
        format!("time the LTI attack {var}' = F {var} + G x ({x}) starts from {var}(t_start) = d0 (s)"),
    )
    .tunable(def.t_start)
    .unit("s"))?;
    let t_stop = add(VarSpec::real(
        format!("{prefix}.t_stop"),
        format!("time the LTI attack on {} stops, {var} is 0 from then on; default 1e300 = never (s)", sig.name()),
    )
    .tunable(NEVER)
    .unit("s"))?;
    let mut d0 = Vec::new();
    let mut on = Vec::new();
    for (k, &[from, to]) in links.iter().enumerate() {
        d0.push(add(VarSpec::real(
            format!("{prefix}.d0[{}]", k + 1),
            format!("{var}[{}](t_start), the initial corruption of rx[{to},{from}].{} (rad/s)", k + 1, sig.name()),
        )
        .tunable(0.0)
        .unit("rad/s"))?);
    }
    for (k, &[from, to]) in links.iter().enumerate() {
        on.push(add(VarSpec::boolean(
            format!("{prefix}.on[{}]", k + 1),
            format!(
                "component {} of {var} (link {from}->{to}, rx[{to},{from}].{}) takes part in the attack; off components stay 0",
                k + 1,
                sig.name()
            ),
        )
        .tunable(0.0))?);
    }
    let mut f = Vec::new();
    for k in 0..m {
        for l in 0..m {
            f.push(add(VarSpec::real(
                format!("{prefix}.F[{},{}]", k + 1, l + 1),
                format!("entry ({},{}) of the LTI attack matrix F of {var}' = F {var} + G x (1/s)", k + 1, l + 1),
            )
            .tunable(def.f[k][l])
            .unit("1/s"))?);
        }
    }
    let mut g = Vec::new();
    for k in 0..m {
        for j in 0..n {
            g.push(add(VarSpec::real(
                format!("{prefix}.G[{},{}]", k + 1, j + 1),
                format!(
                    "entry ({},{}) of the LTI attack matrix G of {var}' = F {var} + G x, {x} (1/s)",
                    k + 1,
                    j + 1
                ),
            )
            .tunable(def.g[k][j])
            .unit("1/s"))?);
        }
    }
    Ok(LtiPorts { prefix, m, n, t_start, t_stop, d0, on, f, g, d })
}

fn bad(name: &str, value: f64, why: &str) -> ModelError {
    ModelError::new(format!("attack model: parameter `{name}` = {value} {why}"))
}

fn finite(values: &Values, vr: Vr, name: impl FnOnce() -> String) -> Result<f64, ModelError> {
    let v = values.get(vr);
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(&name(), v, "is not finite"))
    }
}

impl SlotPorts {
    fn name(&self, field: &str) -> String {
        format!("{}.{field}", self.prefix)
    }

    fn real(&self, values: &Values, vr: Vr, field: &str) -> Result<f64, ModelError> {
        finite(values, vr, || self.name(field))
    }

    /// The fixed parameters; read once, at initialization.
    pub fn fixed(&self, values: &Values) -> Result<Fixed, ModelError> {
        let delay = self.real(values, self.delay, "delay")?;
        if delay < 0.0 {
            return Err(bad(&self.name("delay"), delay, "must not be negative"));
        }
        let t_rec = self.real(values, self.t_rec, "t_rec")?;
        let window = self.real(values, self.window, "window")?;
        if window < 0.0 {
            return Err(bad(&self.name("window"), window, "must not be negative"));
        }
        let seed = values.get(self.seed);
        if !(seed.is_finite() && seed >= 0.0 && seed.fract() == 0.0 && seed <= u32::MAX as f64) {
            return Err(bad(&self.name("seed"), seed, "must be a non-negative Integer"));
        }
        Ok(Fixed { delay, t_rec, window, seed: seed as u64 })
    }

    /// The tunable parameters, checked against the fixed ones. Unless
    /// `full`, a stage without attack (kind 0) has only its kind read: the
    /// rest is unused, and it is checked when the kind is switched.
    pub fn tunable(&self, values: &Values, fixed: &Fixed, full: bool) -> Result<Tunable, ModelError> {
        let code = values.get(self.kind);
        let kind = AttackKind::from_code(code)
            .ok_or_else(|| bad(&self.name("kind"), code, &format!("is not an attack kind ({})", AttackKind::legend())))?;
        if kind == AttackKind::None && !full {
            return Ok(Tunable::NONE);
        }
        let p = Tunable {
            kind,
            t_start: self.real(values, self.t_start, "t_start")?,
            t_stop: self.real(values, self.t_stop, "t_stop")?,
            magnitude: self.real(values, self.magnitude, "magnitude")?,
            rate: self.real(values, self.rate, "rate")?,
            frequency: self.real(values, self.frequency, "frequency")?,
            phase: self.real(values, self.phase, "phase")?,
            period: self.real(values, self.period, "period")?,
        };
        if p.t_stop < p.t_start {
            return Err(bad(&self.name("t_stop"), p.t_stop, &format!("is before {} = {}", self.name("t_start"), p.t_start)));
        }
        match kind {
            AttackKind::Noise if p.magnitude < 0.0 => {
                return Err(bad(&self.name("magnitude"), p.magnitude, "must not be negative for noise (it is the bound)"))
            }
            AttackKind::Noise if p.period <= 0.0 => {
                return Err(bad(&self.name("period"), p.period, "must be positive for noise"))
            }
            AttackKind::Replay if fixed.window <= 0.0 => {
                return Err(bad(&self.name("window"), fixed.window, "must be positive for a replay attack"))
            }
            AttackKind::Replay if before(p.t_start, fixed.t_rec + fixed.window) => {
                return Err(bad(
                    &self.name("t_start"),
                    p.t_start,
                    &format!(
                        "is before the end of the replay recording window {} + {} = {}",
                        self.name("t_rec"),
                        self.name("window"),
                        fixed.t_rec + fixed.window
                    ),
                ))
            }
            _ => {}
        }
        Ok(p)
    }

    /// Checks that need the start time, done once at initialization.
    pub fn check_start(&self, fixed: &Fixed, t0: f64) -> Result<(), ModelError> {
        // The window is recorded whenever it is set (a scenario may switch to
        // replay mid-run), so it must lie inside the simulation.
        if fixed.window > 0.0 && before(fixed.t_rec, t0) {
            return Err(bad(
                &self.name("t_rec"),
                fixed.t_rec,
                &format!("is before the start time {t0}: the replay window cannot be recorded"),
            ));
        }
        Ok(())
    }
}

impl LtiPorts {
    /// Read and check the parameters into `p` (reusing its buffers). Unless
    /// `full`, d0, F and G are only read while some component is on.
    pub fn read(&self, values: &Values, p: &mut LtiParams, full: bool) -> Result<(), ModelError> {
        let pre = &self.prefix;
        p.t_start = finite(values, self.t_start, || format!("{pre}.t_start"))?;
        p.t_stop = finite(values, self.t_stop, || format!("{pre}.t_stop"))?;
        if p.t_stop < p.t_start {
            return Err(bad(&format!("{pre}.t_stop"), p.t_stop, &format!("is before {pre}.t_start = {}", p.t_start)));
        }
        p.on.clear();
        p.on.extend(self.on.iter().map(|&vr| values.bool(vr)));
        if !full && !p.on.iter().any(|&o| o) {
            return Ok(());
        }
        p.d0.clear();
        for (k, &vr) in self.d0.iter().enumerate() {
            p.d0.push(finite(values, vr, || format!("{pre}.d0[{}]", k + 1))?);
        }
        p.f.clear();
        for (idx, &vr) in self.f.iter().enumerate() {
            p.f.push(finite(values, vr, || format!("{pre}.F[{},{}]", idx / self.m + 1, idx % self.m + 1))?);
        }
        p.g.clear();
        for (idx, &vr) in self.g.iter().enumerate() {
            p.g.push(finite(values, vr, || format!("{pre}.G[{},{}]", idx / self.n + 1, idx % self.n + 1))?);
        }
        Ok(())
    }
}
