//! Time comparisons with a tolerance. Masters reach communication points by
//! adding steps (fmpy passes 0.10000000000000003 for 0.1), so an attack set
//! to start at 10 s must start at the point the master calls 10 s.

/// Two times closer than this are the same instant.
fn tol(t: f64) -> f64 {
    1e-9 * (1.0 + t.abs())
}

/// `a` is strictly earlier than `b`, beyond the tolerance.
pub(crate) fn before(a: f64, b: f64) -> bool {
    a < b - tol(b)
}

/// `t` is at or after the instant `event`.
pub(crate) fn reached(t: f64, event: f64) -> bool {
    !before(t, event)
}

/// `t` lies in the closed interval [a, b], with the tolerance at both ends.
pub(crate) fn in_window(t: f64, a: f64, b: f64) -> bool {
    reached(t, a) && !before(b, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accumulated_steps_reach_the_instant() {
        let t = (0..10_000).fold(0.0, |t, _| t + 1e-3);
        assert_ne!(t, 10.0);
        assert!(reached(t, 10.0) && reached(10.0, t));
        assert!(!reached(10.0 - 1e-3, 10.0));
        assert!(in_window(0.1 + 0.2, 0.0, 0.3) && !in_window(0.31, 0.0, 0.3));
    }
}
