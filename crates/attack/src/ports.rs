//! The attack FMU's variables: their declarations (names, units,
//! descriptions, starts) and the reading and validation of its parameters.
//! docs/attack-ports.md documents the same scheme for users.

use crate::config::AttackConfig;
use crate::lti::LtiParams;
use crate::slot::{AttackKind, Fixed, Tunable};
use crate::time::before;
use mgfmu_model::{group, Declare, ModelError, Values, VariableTable, Vr};
use serde::{Deserialize, Serialize};

/// `t_stop` default: the attack never stops.
const NEVER: f64 = 1e300;

/// Defaults of `lti.omega.t_start` and `lti.mP_P.t_start`: the paper's
/// cases 1 and 2 (Section VI) start the frequency attack at 10 s and the
/// power attack at 30 s, from d = 0 (the paper gives no d(t_start) there).
const DEFAULT_T_START_OMEGA: f64 = 10.0;
const DEFAULT_T_START_P: f64 = 30.0;

/// The two signals every DG transmits over Sigma.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
enum Signal {
    Omega,
    MpP,
}

impl Signal {
    const BOTH: [Signal; 2] = [Signal::Omega, Signal::MpP];

    /// The name part in the variable names.
    fn name(self) -> &'static str {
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

group! {
    /// The parameters of one attack stage (`sender[j].omega.*`, `link[i,j].mP_P.*`, ...).
    struct SlotVars(scope: &str, seed: i32) {
        kind: i32 = integer("kind", format!("attack on {scope}: {}; see docs/attack-ports.md", AttackKind::legend()))
            .tunable(0).min(0.0).max((AttackKind::ALL.len() - 1) as f64);
        t_start: f64 = real("t_start", "time the attack starts (in force for t_start <= t < t_stop) (s)").tunable(0.0).unit("s");
        t_stop: f64 = real("t_stop", "time the attack stops; default 1e300 = never (s)").tunable(NEVER).unit("s");
        magnitude: f64 = real("magnitude",
            "bias value (kind 1), sinusoid amplitude (kind 3), noise bound: uniform in [-magnitude, magnitude) (kind 4) (rad/s)")
            .tunable(0.0).unit("rad/s");
        rate: f64 = real("rate", "ramp slope: added value rate*(t - t_start) (kind 2) (rad/s2)").tunable(0.0).unit("rad/s2");
        frequency: f64 = real("frequency",
            "sinusoid frequency: added value magnitude*sin(2*pi*frequency*(t - t_start) + phase) (kind 3) (Hz)")
            .tunable(1.0).unit("Hz");
        phase: f64 = real("phase", "sinusoid phase at t_start (kind 3) (rad)").tunable(0.0).unit("rad");
        period: f64 = real("period", "noise sample period: a new independent value every period from t_start (kind 4), > 0 (s)")
            .tunable(1e-3).unit("s");
        delay: f64 = real("delay",
            "transport delay: output = input at t - delay, linear between communication points (kind 7); its history is kept whenever delay > 0 (s)")
            .parameter(0.0).unit("s").min(0.0);
        t_rec: f64 = real("t_rec", "start of the replay recording window (kind 5) (s)").parameter(0.0).unit("s");
        window: f64 = real("window",
            "length T of the replay recording window [t_rec, t_rec+T], played back in a loop from t_start >= t_rec+T (kind 5); 0 records nothing (s)")
            .parameter(0.0).unit("s").min(0.0);
        seed: i32 = integer("seed", "seed of the noise (kind 4); the sequence depends on it only").parameter(seed).min(0.0);
    }
}

/// One attack stage's parameters with the prefix of their names
/// (`link[1,2].omega`, `sender[2].omega`) for messages.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct SlotPorts {
    prefix: String,
    vars: SlotVars,
}

/// The LTI attack's value references for one signal.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct LtiPorts {
    prefix: String,
    m: usize,
    n: usize,
    t_start: Vr<f64>,
    t_stop: Vr<f64>,
    d0: Vec<Vr<f64>>,
    on: Vec<Vr<bool>>,
    f: Vec<Vr<f64>>,
    g: Vec<Vr<f64>>,
    /// Outputs: the state d[k].
    pub(crate) d: Vec<Vr<f64>>,
}

/// Everything of one signal.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct SignalPorts {
    signal: Signal,
    /// Inputs, per DG.
    pub(crate) tx: Vec<Vr<f64>>,
    /// Outputs, per directed link.
    pub(crate) rx: Vec<Vr<f64>>,
    /// Outputs rx - tx, per directed link.
    pub(crate) delta: Vec<Vr<f64>>,
    pub(crate) sender: Vec<SlotPorts>,
    pub(crate) link: Vec<SlotPorts>,
    pub(crate) lti: LtiPorts,
}

/// Where the LTI attack's defaults come from in the system file.
struct LtiDefaults<'a> {
    f: &'a [Vec<f64>],
    g: &'a [Vec<f64>],
    t_start: f64,
}

/// Declare all variables; the order is inputs, outputs, parameters.
pub(crate) fn declare(config: &AttackConfig) -> Result<(VariableTable, [SignalPorts; 2]), ModelError> {
    let n = config.n_dg;
    let a = &config.attack;
    let links = &config.links;
    let mut t = VariableTable::new();
    let mut d = Declare::new(&mut t);

    let mut tx = [Vec::new(), Vec::new()];
    for (s, sig) in Signal::BOTH.into_iter().enumerate() {
        for j in 1..=n {
            let (start, note) = match sig {
                Signal::Omega => (config.omega_star, "start omega*"),
                Signal::MpP => (0.0, "P in the plant's power convention"),
            };
            let desc = format!("{} as DG{j} transmits it over Sigma (rad/s; {note})", sig.what(j));
            tx[s].push(d.real(&format!("tx[{j}].{}", sig.name()), desc).input(start).unit("rad/s").add()?);
        }
    }
    let mut rx = [Vec::new(), Vec::new()];
    for &(i, j) in links {
        for (s, sig) in Signal::BOTH.into_iter().enumerate() {
            let desc = format!(
                "{} as DG{i} receives it over the Sigma link {j}->{i} (rad/s); equals tx[{j}].{} when no attack is in force",
                sig.what(j),
                sig.name()
            );
            rx[s].push(d.real(&format!("rx[{i},{j}].{}", sig.name()), desc).output().unit("rad/s").add()?);
        }
    }
    let mut delta = [Vec::new(), Vec::new()];
    for &(i, j) in links {
        for (s, sig) in Signal::BOTH.into_iter().enumerate() {
            let desc = format!(
                "corruption rx[{i},{j}].{0} - tx[{j}].{0} of link {j}->{i} by all attacks together (rad/s)",
                sig.name()
            );
            delta[s].push(d.real(&format!("link[{i},{j}].{}.delta", sig.name()), desc).output().unit("rad/s").add()?);
        }
    }
    let mut lti_d = [Vec::new(), Vec::new()];
    for (s, sig) in Signal::BOTH.into_iter().enumerate() {
        for (k, &[from, to]) in a.links.iter().enumerate() {
            let desc = format!(
                "LTI attack state d_{}[{}], added to rx[{to},{from}].{} while in force, 0 otherwise (rad/s)",
                if sig == Signal::Omega { "omega" } else { "P" },
                k + 1,
                sig.name()
            );
            lti_d[s].push(d.real(&format!("lti.{}.d[{}]", sig.name(), k + 1), desc).output().unit("rad/s").add()?);
        }
    }

    let mut out = Vec::new();
    let mut ordinal = 0i32;
    for (s, sig) in Signal::BOTH.into_iter().enumerate() {
        let mut sender = Vec::new();
        for j in 1..=n {
            ordinal += 1;
            let prefix = format!("sender[{j}].{}", sig.name());
            let scope = format!("all Sigma links leaving DG{j} (before the link attacks)");
            let vars = d.within(&prefix, |d| SlotVars::declare(d, &scope, ordinal))?;
            sender.push(SlotPorts { prefix, vars });
        }
        let mut link = Vec::new();
        for &(i, j) in links {
            ordinal += 1;
            let prefix = format!("link[{i},{j}].{}", sig.name());
            let scope = format!("the Sigma link {j}->{i} (after sender[{j}].{})", sig.name());
            let vars = d.within(&prefix, |d| SlotVars::declare(d, &scope, ordinal))?;
            link.push(SlotPorts { prefix, vars });
        }
        let defaults = match sig {
            Signal::Omega => LtiDefaults { f: &a.f_omega, g: &a.g_omega, t_start: DEFAULT_T_START_OMEGA },
            Signal::MpP => LtiDefaults { f: &a.f_p, g: &a.g_p, t_start: DEFAULT_T_START_P },
        };
        let lti = declare_lti(&mut d, config, sig, &defaults, std::mem::take(&mut lti_d[s]))?;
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
    let [omega, mpp]: [SignalPorts; 2] =
        out.try_into().map_err(|_| ModelError::new("attack model: two signals expected"))?;
    Ok((t, [omega, mpp]))
}

fn declare_lti(
    d: &mut Declare<'_>,
    config: &AttackConfig,
    sig: Signal,
    def: &LtiDefaults,
    outputs: Vec<Vr<f64>>,
) -> Result<LtiPorts, ModelError> {
    let n = config.n_dg;
    let links = &config.attack.links;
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
    d.within(&prefix, |d| {
        let t_start = d
            .real("t_start", format!("time the LTI attack {var}' = F {var} + G x ({x}) starts from {var}(t_start) = d0 (s)"))
            .tunable(def.t_start)
            .unit("s")
            .add()?;
        let t_stop = d
            .real(
                "t_stop",
                format!("time the LTI attack on {} stops, {var} is 0 from then on; default 1e300 = never (s)", sig.name()),
            )
            .tunable(NEVER)
            .unit("s")
            .add()?;
        let mut d0 = Vec::new();
        for (k, &[from, to]) in links.iter().enumerate() {
            let desc = format!("{var}[{}](t_start), the initial corruption of rx[{to},{from}].{} (rad/s)", k + 1, sig.name());
            d0.push(d.real(&format!("d0[{}]", k + 1), desc).tunable(0.0).unit("rad/s").add()?);
        }
        let mut on = Vec::new();
        for (k, &[from, to]) in links.iter().enumerate() {
            let desc = format!(
                "component {} of {var} (link {from}->{to}, rx[{to},{from}].{}) takes part in the attack; off components stay 0",
                k + 1,
                sig.name()
            );
            on.push(d.boolean(&format!("on[{}]", k + 1), desc).tunable(false).add()?);
        }
        let mut f = Vec::new();
        for k in 0..m {
            for l in 0..m {
                let desc =
                    format!("entry ({},{}) of the LTI attack matrix F of {var}' = F {var} + G x (1/s)", k + 1, l + 1);
                f.push(d.real(&format!("F[{},{}]", k + 1, l + 1), desc).tunable(def.f[k][l]).unit("1/s").add()?);
            }
        }
        let mut g = Vec::new();
        for k in 0..m {
            for j in 0..n {
                let desc =
                    format!("entry ({},{}) of the LTI attack matrix G of {var}' = F {var} + G x, {x} (1/s)", k + 1, j + 1);
                g.push(d.real(&format!("G[{},{}]", k + 1, j + 1), desc).tunable(def.g[k][j]).unit("1/s").add()?);
            }
        }
        Ok(LtiPorts { prefix: prefix.clone(), m, n, t_start, t_stop, d0, on, f, g, d: outputs })
    })
}

fn bad(name: &str, value: f64, why: &str) -> ModelError {
    ModelError::new(format!("attack model: parameter `{name}` = {value} {why}"))
}

fn finite(values: &Values, vr: Vr<f64>, name: impl FnOnce() -> String) -> Result<f64, ModelError> {
    let v = values[vr];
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

    fn real(&self, values: &Values, vr: Vr<f64>, field: &str) -> Result<f64, ModelError> {
        finite(values, vr, || self.name(field))
    }

    /// The fixed parameters; read once, at initialization.
    pub(crate) fn fixed(&self, values: &Values) -> Result<Fixed, ModelError> {
        let v = &self.vars;
        let delay = self.real(values, v.delay, "delay")?;
        if delay < 0.0 {
            return Err(bad(&self.name("delay"), delay, "must not be negative"));
        }
        let t_rec = self.real(values, v.t_rec, "t_rec")?;
        let window = self.real(values, v.window, "window")?;
        if window < 0.0 {
            return Err(bad(&self.name("window"), window, "must not be negative"));
        }
        let seed = values[v.seed];
        if seed < 0 {
            return Err(bad(&self.name("seed"), f64::from(seed), "must be a non-negative Integer"));
        }
        Ok(Fixed { delay, t_rec, window, seed: seed as u64 })
    }

    /// The tunable parameters, checked against the fixed ones. Unless
    /// `full`, a stage without attack (kind 0) has only its kind read: the
    /// rest is unused, and it is checked when the kind is switched.
    pub(crate) fn tunable(&self, values: &Values, fixed: &Fixed, full: bool) -> Result<Tunable, ModelError> {
        let v = &self.vars;
        let code = values[v.kind];
        let kind = AttackKind::from_code(code).ok_or_else(|| {
            bad(&self.name("kind"), f64::from(code), &format!("is not an attack kind ({})", AttackKind::legend()))
        })?;
        if kind == AttackKind::None && !full {
            return Ok(Tunable::NONE);
        }
        let p = Tunable {
            kind,
            t_start: self.real(values, v.t_start, "t_start")?,
            t_stop: self.real(values, v.t_stop, "t_stop")?,
            magnitude: self.real(values, v.magnitude, "magnitude")?,
            rate: self.real(values, v.rate, "rate")?,
            frequency: self.real(values, v.frequency, "frequency")?,
            phase: self.real(values, v.phase, "phase")?,
            period: self.real(values, v.period, "period")?,
        };
        if p.t_stop < p.t_start {
            return Err(bad(
                &self.name("t_stop"),
                p.t_stop,
                &format!("is before {} = {}", self.name("t_start"), p.t_start),
            ));
        }
        match kind {
            AttackKind::Noise if p.magnitude < 0.0 => {
                return Err(bad(
                    &self.name("magnitude"),
                    p.magnitude,
                    "must not be negative for noise (it is the bound)",
                ))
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
    pub(crate) fn check_start(&self, fixed: &Fixed, t0: f64) -> Result<(), ModelError> {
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
    pub(crate) fn read(&self, values: &Values, p: &mut LtiParams, full: bool) -> Result<(), ModelError> {
        let pre = &self.prefix;
        p.t_start = finite(values, self.t_start, || format!("{pre}.t_start"))?;
        p.t_stop = finite(values, self.t_stop, || format!("{pre}.t_stop"))?;
        if p.t_stop < p.t_start {
            return Err(bad(&format!("{pre}.t_stop"), p.t_stop, &format!("is before {pre}.t_start = {}", p.t_start)));
        }
        p.on.clear();
        p.on.extend(self.on.iter().map(|&vr| values[vr]));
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
