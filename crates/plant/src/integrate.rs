//! The classical fourth-order Runge-Kutta method with fixed substeps.
//!
//! Explicit RK4 suffices for both fidelities: the averaged dq model without
//! a virtual node resistor has its fastest modes at a few 1e3 rad/s (LC
//! filter resonance near 3.8e3 rad/s, current loop near 7.8e3 rad/s), inside
//! RK4's stability region for substeps up to ~3e-4 s; the default 5e-5 s
//! keeps h*|lambda| <= 0.4, where the method is also accurate. The phasor
//! model's fastest modes are near 1e2 rad/s.

use mgfmu_model::ModelError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(crate) struct Rk4 {
    #[serde(skip)]
    k: [Vec<f64>; 4],
    #[serde(skip)]
    tmp: Vec<f64>,
}

/// The most substeps one communication step may take (tens of seconds of
/// wall time on the reference system): a longer step is refused instead of
/// holding the master's thread for ever (h = 1e300 s would otherwise mean
/// usize::MAX substeps).
const MAX_SUBSTEPS: usize = 100_000_000;

/// Number of equal substeps of at most `h_max` that cover `h`.
pub(crate) fn substeps(h: f64, h_max: f64) -> usize {
    // The small slack keeps h = 2*h_max from becoming three substeps.
    ((h / h_max) * (1.0 - 1e-12)).ceil().max(1.0) as usize
}

impl Rk4 {
    /// Advance x by h in `n_sub` equal RK4 steps of dx/dt = f(x).
    pub(crate) fn advance<F>(&mut self, x: &mut [f64], h: f64, n_sub: usize, mut f: F) -> Result<(), ModelError>
    where
        F: FnMut(&[f64], &mut [f64]) -> Result<(), ModelError>,
    {
        if n_sub > MAX_SUBSTEPS {
            return Err(ModelError::new(format!(
                "plant: a step of h = {h:?} s needs {n_sub} RK4 substeps, more than {MAX_SUBSTEPS}: \
                 take shorter communication steps"
            )));
        }
        let n = x.len();
        for k in self.k.iter_mut() {
            k.resize(n, 0.0);
        }
        self.tmp.resize(n, 0.0);
        let hs = h / n_sub as f64;
        for _ in 0..n_sub {
            let [k1, k2, k3, k4] = &mut self.k;
            f(x, k1)?;
            for i in 0..n {
                self.tmp[i] = x[i] + 0.5 * hs * k1[i];
            }
            f(&self.tmp, k2)?;
            for i in 0..n {
                self.tmp[i] = x[i] + 0.5 * hs * k2[i];
            }
            f(&self.tmp, k3)?;
            for i in 0..n {
                self.tmp[i] = x[i] + hs * k3[i];
            }
            f(&self.tmp, k4)?;
            for i in 0..n {
                x[i] += hs / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            if x.iter().any(|v| !v.is_finite()) {
                return Err(ModelError::new(
                    "plant: the state became non-finite (the integration diverged; reduce the substep)",
                ));
            }
        }
        Ok(())
    }
}
