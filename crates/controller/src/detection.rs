//! Attack detection per directed Sigma link (receiver i, sender j), paper
//! eqs. (detection) and (test).
//!
//! Frequency: over Pi node i gets zbar_ij = beta z_j and
//! wbar_ij = z_j - beta w_j (the neighbour terms of z_i' in eq.
//! (attack_detection)), and estimates w_hat_ij = (1/beta)(zbar_ij/beta - wbar_ij).
//! Power: the neighbour terms of zeta_i' are zeta_j + beta x_j (x = m_P P;
//! the sign flips because the power law couples with -beta L), so node i gets
//! zbar_ij = beta zeta_j, xbar_ij = zeta_j + beta x_j and estimates
//! x_hat_ij = (1/beta)(xbar_ij - zbar_ij/beta). Both estimates equal the
//! true w_j, x_j up to round-off; the residual r = rx - hat is the corruption.
//!
//! The test statistic tolerates the master's coupling lag: with Jacobi
//! stepping the value Sigma delivers at t_k was sent at t_{k-1} while the
//! Pi values are those of t_k, so r = w_j(t_{k-1}) - w_j(t_k) + d, which at
//! a load step is of order h * |w'| (h = 1 ms, |w'| ~ 200 rad/s^2 after a
//! 4 kW step with the 31.4 rad/s power filter: 0.2 rad/s). The statistic is
//! the distance from rx to the nearest estimate of the last `lag_steps` + 1
//! communication points, s = min_{m <= lag} |rx(t_k) - hat(t_{k-m})|; an
//! uncorrupted value delayed by up to `lag_steps` steps gives s = 0 (up to
//! round-off) at any step size, while |d| >= s for any corruption d. An
//! alarm rises after s > threshold has held for the dwell time, and falls
//! after s <= threshold has held as long.
//!
//! Model Exchange has no communication points: the statistic is the
//! instantaneous s = |rx(t) - hat(t)| (`lag_steps` does not apply; the
//! importer's solver sees every input at the time it evaluates), its
//! threshold crossings are state events ([`indicator`] changes sign), and
//! the dwell ends at a time event ([`Detector::event`]). So the alarm rises
//! `dwell` after the crossing itself, where co-simulation counts whole
//! steps from the first communication point at which s was above.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// w_hat_ij from the Pi signals zbar = beta z_j, wbar = z_j - beta w_j.
pub(crate) fn omega_hat(beta: f64, z_j: f64, omega_j: f64) -> f64 {
    let zbar = beta * z_j;
    let wbar = z_j - beta * omega_j;
    (zbar / beta - wbar) / beta
}

/// x_hat_ij (x = m_P P) from zbar = beta zeta_j, xbar = zeta_j + beta x_j.
pub(crate) fn mp_p_hat(beta: f64, zeta_j: f64, x_j: f64) -> f64 {
    let zbar = beta * zeta_j;
    let xbar = zeta_j + beta * x_j;
    (xbar - zbar / beta) / beta
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Alarm threshold on the frequency statistic (rad/s).
    pub threshold_omega: f64,
    /// Alarm threshold on the m_P P statistic (rad/s).
    pub(crate) threshold_mp_p: f64,
    /// How long the statistic must stay above (or below) threshold (s).
    pub dwell: f64,
    /// Macro steps of transport lag tolerated between Sigma and Pi.
    pub lag_steps: usize,
}

/// Defaults, chosen so that the paper's scenarios raise no false alarm and
/// the paper's detection case is caught at once. 0.1 rad/s is 1/20 of the
/// detection case's initial corruption (-2 rad/s) and 1/10 of its settled
/// value (about +1.05 rad/s), and far above round-off (~1e-13 rad/s) once the
/// lag allowance removes the coupling lag. An attack kept under it moves the
/// frequencies by at most eps_w(D = 0.1) of Theorem 1 (0.96 rad/s on the
/// reference ring with beta = 2). 5 ms dwell: five macro steps at the 1 ms
/// default (so a one-step glitch never alarms), one step at 10 ms.
pub const DEFAULT: Settings = Settings { threshold_omega: 0.1, threshold_mp_p: 0.1, dwell: 5e-3, lag_steps: 1 };

/// What changed on a link at the end of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Event {
    Rose,
    Fell,
}

/// The detector of one directed link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Detector {
    /// Estimates at the previous communication points, newest first.
    past_omega: VecDeque<f64>,
    past_x: VecDeque<f64>,
    /// How long the statistic has been continuously above / below threshold.
    above: f64,
    below: f64,
    pub(crate) alarm: bool,
    /// When the alarm first rose (s), -1 before.
    pub(crate) t_alarm: f64,
    /// Last statistics, for the log.
    pub(crate) s_omega: f64,
    pub(crate) s_x: f64,
    /// Model Exchange: which side of its threshold the statistic is on, and
    /// since when (s).
    exceeded: bool,
    since: f64,
}

impl Default for Detector {
    fn default() -> Self {
        Detector {
            past_omega: VecDeque::new(),
            past_x: VecDeque::new(),
            above: 0.0,
            below: 0.0,
            alarm: false,
            t_alarm: -1.0,
            s_omega: 0.0,
            s_x: 0.0,
            exceeded: false,
            since: 0.0,
        }
    }
}

/// Model Exchange: the event indicator of a link from its residuals
/// r = rx - hat: positive exactly while a statistic is above its threshold.
pub(crate) fn indicator(set: &Settings, r_omega: f64, r_x: f64) -> f64 {
    (r_omega.abs() - set.threshold_omega).max(r_x.abs() - set.threshold_mp_p)
}

fn nearest(rx: f64, now: f64, past: &VecDeque<f64>, lag: usize) -> f64 {
    past.iter().take(lag).fold((rx - now).abs(), |s, &p| s.min((rx - p).abs()))
}

impl Detector {
    /// Test the values held over [t, t + h): (what Sigma delivered, the Pi
    /// estimate at t) for omega and for m_P P. Returns the alarm change at t + h.
    pub(crate) fn step(
        &mut self,
        set: &Settings,
        (rx_omega, hat_omega): (f64, f64),
        (rx_x, hat_x): (f64, f64),
        t: f64,
        h: f64,
    ) -> Option<Event> {
        self.s_omega = nearest(rx_omega, hat_omega, &self.past_omega, set.lag_steps);
        self.s_x = nearest(rx_x, hat_x, &self.past_x, set.lag_steps);
        for (past, v) in [(&mut self.past_omega, hat_omega), (&mut self.past_x, hat_x)] {
            past.push_front(v);
            past.truncate(set.lag_steps);
        }
        // Accumulated sums of h drift by ulps; a dwell of k steps must fire
        // on the k-th step, not the (k+1)-th.
        let held = |d: f64| d >= set.dwell - 1e-9 * h;
        let exceeded = self.s_omega > set.threshold_omega || self.s_x > set.threshold_mp_p;
        if exceeded {
            self.above += h;
            self.below = 0.0;
            if !self.alarm && held(self.above) {
                self.alarm = true;
                if self.t_alarm < 0.0 {
                    self.t_alarm = t + h;
                }
                return Some(Event::Rose);
            }
        } else {
            self.below += h;
            self.above = 0.0;
            if self.alarm && held(self.below) {
                self.alarm = false;
                return Some(Event::Fell);
            }
        }
        None
    }

    /// Model Exchange, at an event at time t: the statistics of this
    /// instant. Returns the alarm change (at t), and the time at which a
    /// pending one is due if the statistic stays on its side (a time event).
    pub(crate) fn event(
        &mut self,
        set: &Settings,
        (rx_omega, hat_omega): (f64, f64),
        (rx_x, hat_x): (f64, f64),
        t: f64,
    ) -> (Option<Event>, Option<f64>) {
        self.s_omega = (rx_omega - hat_omega).abs();
        self.s_x = (rx_x - hat_x).abs();
        let exceeded = self.s_omega > set.threshold_omega || self.s_x > set.threshold_mp_p;
        if exceeded != self.exceeded {
            self.exceeded = exceeded;
            self.since = t;
        }
        let mut change = None;
        // The importer lands on the time event since + dwell up to rounding.
        if self.exceeded != self.alarm && t - self.since >= set.dwell - 1e-12 * (1.0 + t.abs()) {
            self.alarm = self.exceeded;
            change = Some(if self.alarm {
                if self.t_alarm < 0.0 {
                    self.t_alarm = t;
                }
                Event::Rose
            } else {
                Event::Fell
            });
        }
        (change, (self.exceeded != self.alarm).then_some(self.since + set.dwell))
    }

    /// Detection disabled (no auxiliary layer): no alarm, no history, but
    /// the first alarm time is kept as a record.
    pub(crate) fn disable(&mut self) {
        let t_alarm = self.t_alarm;
        *self = Detector { t_alarm, ..Detector::default() };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Model Exchange detector: an alarm `dwell` after the crossing,
    /// a time event scheduled for it, a crossing back cancels it.
    #[test]
    fn model_exchange_events_and_dwell() {
        let set = Settings { threshold_omega: 0.1, threshold_mp_p: 0.1, dwell: 5e-3, lag_steps: 1 };
        let mut d = Detector::default();
        assert!(indicator(&set, 0.05, -0.02) < 0.0);
        assert!(indicator(&set, -0.15, 0.0) > 0.0 && indicator(&set, 0.0, 0.11) > 0.0);
        assert_eq!(d.event(&set, (314.0, 314.0), (13.0, 13.0), 0.0), (None, None));
        // The crossing at t = 1.0002: the alarm is due at 1.0052.
        let (change, due) = d.event(&set, (312.0, 314.0), (13.0, 13.0), 1.0002);
        assert_eq!(change, None);
        let due = due.expect("a time event");
        assert!((due - 1.0052).abs() < 1e-12, "{due}");
        assert_eq!(d.event(&set, (312.0, 314.0), (13.0, 13.0), due), (Some(Event::Rose), None));
        assert_eq!(d.t_alarm, due);
        // Falls after it stays below for the dwell; a return above before
        // that cancels the fall.
        let (_, fall) = d.event(&set, (314.0, 314.0), (13.0, 13.0), 2.0);
        assert!(fall.is_some());
        assert_eq!(d.event(&set, (312.0, 314.0), (13.0, 13.0), 2.001), (None, None));
        assert!(d.alarm);
        let (_, fall) = d.event(&set, (314.0, 314.0), (13.0, 13.0), 3.0);
        assert_eq!(d.event(&set, (314.0, 314.0), (13.0, 13.0), fall.unwrap()).0, Some(Event::Fell));
        assert_eq!(d.t_alarm, due, "the first alarm time is kept");
        // A zero dwell acts at the crossing itself.
        let set0 = Settings { dwell: 0.0, ..set };
        let mut d0 = Detector::default();
        assert_eq!(d0.event(&set0, (314.0, 314.0), (13.0, 13.6), 0.5), (Some(Event::Rose), None));
    }

    #[test]
    fn estimates_recover_the_true_values() {
        for beta in [0.5, 1.0, 2.0, 5.0] {
            let w = omega_hat(beta, 0.73, 313.7);
            assert!((w - 313.7).abs() < 1e-12, "{beta}: {w}");
            let x = mp_p_hat(beta, -0.41, 13.4);
            assert!((x - 13.4).abs() < 1e-12, "{beta}: {x}");
        }
    }

    #[test]
    fn dwell_and_lag() {
        let set = Settings { threshold_omega: 0.1, threshold_mp_p: 0.1, dwell: 3e-3, lag_steps: 1 };
        let h = 1e-3;
        let mut d = Detector::default();
        // A ramp delivered one step late: no alarm, statistic 0.
        for k in 0..50 {
            let w = |k: usize| 314.0 + 0.5 * k as f64;
            let rx = if k == 0 { w(0) } else { w(k - 1) };
            assert_eq!(d.step(&set, (rx, w(k)), (0.0, 0.0), k as f64 * h, h), None);
            assert!(d.s_omega < 1e-12);
        }
        // Without the lag allowance the same ramp alarms after the dwell.
        let set0 = Settings { lag_steps: 0, ..set };
        let mut d0 = Detector::default();
        let ev: Vec<_> = (1..10)
            .map(|k| d0.step(&set0, (314.0 + 0.5 * (k - 1) as f64, 314.0 + 0.5 * k as f64), (0.0, 0.0), 0.0, h))
            .collect();
        assert_eq!(ev[2], Some(Event::Rose), "{ev:?}");
        // A corruption: rises on the third step, first time kept, falls after
        // three clean steps, rises again without moving t_alarm.
        let mut evs = Vec::new();
        for k in 0..20 {
            let t = k as f64 * h;
            let corrupt = (5..10).contains(&k) || k >= 15;
            let rx = if corrupt { 312.0 } else { 314.0 };
            evs.push((k, d.step(&set, (rx, 314.0), (0.0, 0.0), t, h)));
        }
        let rises: Vec<_> = evs.iter().filter(|e| e.1 == Some(Event::Rose)).map(|e| e.0).collect();
        let falls: Vec<_> = evs.iter().filter(|e| e.1 == Some(Event::Fell)).map(|e| e.0).collect();
        assert_eq!(rises, vec![7, 17]);
        assert_eq!(falls, vec![12]);
        assert!((d.t_alarm - 8e-3).abs() < 1e-12, "{}", d.t_alarm);
        // Power statistic alone raises the link's alarm too.
        let mut dp = Detector::default();
        let ev: Vec<_> = (0..3).map(|k| dp.step(&set, (314.0, 314.0), (13.0, 13.5), k as f64 * h, h)).collect();
        assert_eq!(ev[2], Some(Event::Rose));
    }
}
