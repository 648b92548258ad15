//! One attack slot: the attack on one signal (omega or mP_P) of one sender
//! (all its outgoing links) or of one directed link. A slot is a signal
//! operator: it is fed the samples its input takes at the communication
//! points ([`Slot::commit`]) and answers what it outputs at any time
//! ([`Slot::eval`]), without changing its state there, so the same answer
//! comes back however often it is asked.

use crate::time::{before, in_window, reached};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The attack kinds, by the value of the `.kind` Integer parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) enum AttackKind {
    None = 0,
    Bias = 1,
    Ramp = 2,
    Sinusoid = 3,
    Noise = 4,
    Replay = 5,
    DenialOfService = 6,
    Delay = 7,
}

impl AttackKind {
    pub(crate) const ALL: [AttackKind; 8] = [
        AttackKind::None,
        AttackKind::Bias,
        AttackKind::Ramp,
        AttackKind::Sinusoid,
        AttackKind::Noise,
        AttackKind::Replay,
        AttackKind::DenialOfService,
        AttackKind::Delay,
    ];

    pub(crate) fn from_code(code: i32) -> Option<AttackKind> {
        Self::ALL.into_iter().find(|k| *k as i32 == code)
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            AttackKind::None => "none",
            AttackKind::Bias => "bias",
            AttackKind::Ramp => "ramp",
            AttackKind::Sinusoid => "sinusoid",
            AttackKind::Noise => "noise",
            AttackKind::Replay => "replay",
            AttackKind::DenialOfService => "denial of service",
            AttackKind::Delay => "delay",
        }
    }

    /// "0 none, 1 bias, ..." for descriptions and error messages.
    /// "0 none, 1 bias, ...": in the description of every `kind` variable
    /// (two per Sigma link), so made once.
    pub(crate) fn legend() -> &'static str {
        static LEGEND: std::sync::OnceLock<String> = std::sync::OnceLock::new();
        LEGEND.get_or_init(|| {
            Self::ALL.iter().map(|k| format!("{} {}", *k as i32, k.name())).collect::<Vec<_>>().join(", ")
        })
    }
}

/// The parameters of a slot that may change in Step Mode (FMI tunable);
/// they are read from the variables at every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tunable {
    pub(crate) kind: AttackKind,
    pub(crate) t_start: f64,
    pub(crate) t_stop: f64,
    pub(crate) magnitude: f64,
    pub(crate) rate: f64,
    pub(crate) frequency: f64,
    pub(crate) phase: f64,
    pub(crate) period: f64,
}

impl Tunable {
    /// A stage without attack.
    pub(crate) const NONE: Tunable = Tunable {
        kind: AttackKind::None,
        t_start: 0.0,
        t_stop: 0.0,
        magnitude: 0.0,
        rate: 0.0,
        frequency: 0.0,
        phase: 0.0,
        period: 0.0,
    };

    /// Is the attack in force at time `t` (t_start <= t < t_stop)?
    fn in_force(&self, t: f64) -> bool {
        self.kind != AttackKind::None && reached(t, self.t_start) && !reached(t, self.t_stop)
    }
}

/// The parameters that shape the slot's memory; fixed after initialization.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Fixed {
    /// Transport delay (s); 0 keeps no history.
    pub(crate) delay: f64,
    /// Start of the replay recording window (s).
    pub(crate) t_rec: f64,
    /// Length of the replay recording window (s); 0 records nothing.
    pub(crate) window: f64,
    pub(crate) seed: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Slot {
    fixed: Fixed,
    /// (time, value) samples of the input, as far back as `delay` needs.
    history: VecDeque<(f64, f64)>,
    /// (time, value) samples of the input inside the replay window.
    record: Vec<(f64, f64)>,
    /// The last input sample committed while no denial of service was in
    /// force; `None` before the first sample.
    held: Option<f64>,
}

impl Slot {
    pub(crate) fn new(fixed: Fixed) -> Slot {
        Slot { fixed, history: VecDeque::new(), record: Vec::new(), held: None }
    }

    pub(crate) fn fixed(&self) -> &Fixed {
        &self.fixed
    }

    /// Take the input's value `u` at communication point `t`. Samples must
    /// come in time order; a second sample at the same time replaces the
    /// first (the master may set the inputs again after initialization).
    pub(crate) fn commit(&mut self, p: &Tunable, t: f64, u: f64) {
        let f = self.fixed;
        if f.delay > 0.0 {
            push_sample(&mut self.history, t, u);
            // Keep one sample at or before the oldest time a later query can
            // ask for (t - delay), so it can still be interpolated.
            while self.history.len() > 1 && self.history[1].0 <= t - f.delay {
                self.history.pop_front();
            }
        }
        if f.window > 0.0 && in_window(t, f.t_rec, f.t_rec + f.window) {
            match self.record.last_mut() {
                Some(last) if !before(last.0, t) => *last = (t, u),
                _ => self.record.push((t, u)),
            }
        }
        if !(p.kind == AttackKind::DenialOfService && p.in_force(t)) || self.held.is_none() {
            self.held = Some(u);
        }
    }

    /// The slot's output at time `t` when its input is `u` there (the input
    /// is held between communication points, so at t + h it is still the
    /// value committed at t). No attack in force returns `u` itself.
    pub(crate) fn eval(&self, p: &Tunable, t: f64, u: f64) -> f64 {
        if !p.in_force(t) {
            return u;
        }
        let since = t - p.t_start;
        match p.kind {
            AttackKind::None => u,
            AttackKind::Bias => u + p.magnitude,
            AttackKind::Ramp => u + p.rate * since,
            AttackKind::Sinusoid => {
                u + p.magnitude * (2.0 * std::f64::consts::PI * p.frequency * since + p.phase).sin()
            }
            AttackKind::Noise => {
                // Counter-based, so the value depends only on (seed, t) and not on
                // how often or with which steps the slot was evaluated.
                let index = (since / p.period + 1e-9).floor().max(0.0) as u64;
                u + p.magnitude * (2.0 * unit_uniform(self.fixed.seed, index) - 1.0)
            }
            AttackKind::Replay => {
                let w = self.fixed.window;
                let mut phase = since - (since / w + 1e-9).floor() * w;
                if phase < 0.0 {
                    phase = 0.0;
                }
                sample_at(self.record.len(), |k| self.record[k], self.fixed.t_rec + phase).unwrap_or(u)
            }
            AttackKind::DenialOfService => self.held.unwrap_or(u),
            AttackKind::Delay => {
                if self.fixed.delay == 0.0 {
                    return u;
                }
                // The present value at t is the newest point of the delay line
                // (it replaces a sample committed at t itself).
                let h = &self.history;
                let past = h.len() - usize::from(h.back().is_some_and(|s| !before(s.0, t)));
                let at = |k: usize| if k < past { h[k] } else { (t, u) };
                sample_at(past + 1, at, t - self.fixed.delay).unwrap_or(u)
            }
        }
    }
}

fn push_sample(buf: &mut VecDeque<(f64, f64)>, t: f64, u: f64) {
    match buf.back_mut() {
        Some(last) if !before(last.0, t) => *last = (t, u),
        _ => buf.push_back((t, u)),
    }
}

/// The value at `q` of the signal sampled at `at(0..len)` (times
/// increasing): a sample's own value when `q` is (within the time
/// tolerance) its time, linear interpolation between samples, the first or
/// last value outside them. `None` when there is no sample.
fn sample_at(len: usize, at: impl Fn(usize) -> (f64, f64), q: f64) -> Option<f64> {
    if len == 0 {
        return None;
    }
    // First sample not before q.
    let (mut lo, mut hi) = (0, len);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if before(at(mid).0, q) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    if lo == len {
        return Some(at(len - 1).1);
    }
    let (t1, v1) = at(lo);
    if lo == 0 || !before(q, t1) {
        return Some(v1);
    }
    let (t0, v0) = at(lo - 1);
    Some(v0 + (v1 - v0) * ((q - t0) / (t1 - t0)))
}

/// A uniform number in [0, 1) from (seed, index): the SplitMix64 finaliser
/// applied to a combination of both (Steele, Lea, Flood 2014).
fn unit_uniform(seed: u64, index: u64) -> f64 {
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(index.wrapping_add(1).wrapping_mul(0xD1B5_4A32_D192_ED03));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_snaps_to_samples_and_holds_outside() {
        let s = [(0.0, 1.0), (0.1, 3.0), (0.2, -1.0), (0.3, 5.0)];
        let at = |k: usize| s[k];
        assert_eq!(sample_at(4, at, 0.1 + 1e-15), Some(3.0));
        assert_eq!(sample_at(4, at, 0.1 - 1e-15), Some(3.0));
        assert_eq!(sample_at(4, at, 0.05), Some(2.0));
        assert_eq!(sample_at(4, at, 0.25), Some(2.0));
        assert_eq!(sample_at(4, at, -1.0), Some(1.0));
        assert_eq!(sample_at(4, at, 5.0), Some(5.0));
        assert_eq!(sample_at(0, at, 5.0), None);
    }

    #[test]
    fn uniform_is_in_range_and_spread() {
        let v: Vec<f64> = (0..10_000).map(|i| unit_uniform(7, i)).collect();
        assert!(v.iter().all(|&x| (0.0..1.0).contains(&x)));
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        assert!((mean - 0.5).abs() < 0.02, "mean {mean}");
        let below = v.iter().filter(|&&x| x < 0.1).count();
        assert!((800..1200).contains(&below), "{below} of 10000 below 0.1");
        assert_ne!(unit_uniform(7, 0), unit_uniform(8, 0));
    }
}
