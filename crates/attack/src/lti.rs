//! The paper's LTI attack (Section VI): d' = F d + G x, d(t_start) = d0,
//! where component k of d corrupts the directed link `system.attack.links[k]`
//! and x is what every DG transmits (omega, or m_P*P for the power attack).
//!
//! Components switched off (`on[k]` false) are held at 0 and take no part
//! in the dynamics, so the attack on the others is the sub-system of their
//! rows and columns of F (case 4 of the paper: only link 4->1).
//!
//! Over a step the inputs x are held, so the solution is exact:
//! d(t+h) = e^{F h} d(t) + (integral_0^h e^{F s} ds) G x. Both matrices are
//! blocks of one matrix exponential, exp([[F, I], [0, 0]] h) =
//! [[e^{F h}, integral_0^h e^{F s} ds], [0, I]] (Van Loan 1978), which needs no
//! inverse of F, so singular F is fine. The result does not depend on the
//! step size beyond rounding.

use crate::time::reached;
use mgfmu_model::ModelError;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The LTI attack's parameters (all tunable), read at every step.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct LtiParams {
    pub(crate) t_start: f64,
    pub(crate) t_stop: f64,
    pub(crate) d0: Vec<f64>,
    pub(crate) on: Vec<bool>,
    /// F, m x m, row-major.
    pub(crate) f: Vec<f64>,
    /// G, m x n, row-major.
    pub(crate) g: Vec<f64>,
}

impl LtiParams {
    pub(crate) fn in_force(&self, t: f64) -> bool {
        reached(t, self.t_start) && !reached(t, self.t_stop)
    }
}

/// e^{F h} and its integral for one set of active components and one h.
#[derive(Debug, Clone, PartialEq)]
struct Transition {
    active: Vec<usize>,
    f: Vec<f64>,
    h: f64,
    phi: DMatrix<f64>,
    gamma: DMatrix<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Lti {
    m: usize,
    n: usize,
    /// The attack state; 0 for components not in force.
    d: Vec<f64>,
    /// Which components were in force at the last output time.
    on: Vec<bool>,
    /// Cache of the last regular step's transition; it is a pure function
    /// of its key, so it need not be saved with the FMU state. Shared, so
    /// the copy a step works on (see `AttackModel::do_step`) is cheap.
    #[serde(skip)]
    cache: Option<Arc<Transition>>,
}

impl Lti {
    pub(crate) fn new(m: usize, n: usize) -> Lti {
        Lti { m, n, d: vec![0.0; m], on: vec![false; m], cache: None }
    }

    /// Become a copy of `other` in the buffers already held.
    pub(crate) fn assign(&mut self, other: &Lti) {
        self.m = other.m;
        self.n = other.n;
        self.d.clone_from(&other.d);
        self.on.clone_from(&other.on);
        self.cache.clone_from(&other.cache);
    }

    pub(crate) fn d(&self) -> &[f64] {
        &self.d
    }

    /// Is component k adding its d_k to its link?
    pub(crate) fn is_on(&self, k: usize) -> bool {
        self.on[k]
    }

    /// The state at the start time `t0`: d0 on the components in force.
    pub(crate) fn reset(&mut self, p: &LtiParams, t0: f64) {
        let in_force = p.in_force(t0);
        for k in 0..self.m {
            self.on[k] = in_force && p.on[k];
            self.d[k] = if self.on[k] { p.d0[k] } else { 0.0 };
        }
    }

    /// Advance from t to t + h with x held.
    pub(crate) fn step(&mut self, p: &LtiParams, x: &[f64], t: f64, h: f64) -> Result<(), ModelError> {
        let tau = t + h;
        if !p.in_force(tau) {
            self.d.fill(0.0);
            self.on.fill(false);
            return Ok(());
        }
        // Components already running continue from t; components that start
        // now start from d0 at t_start when that falls inside the step.
        let t_on = if self.on.iter().any(|&o| o) { t } else { p.t_start.clamp(t, tau) };
        for k in 0..self.m {
            if p.on[k] && !self.on[k] {
                self.d[k] = p.d0[k];
            } else if !p.on[k] {
                self.d[k] = 0.0;
            }
            self.on[k] = p.on[k];
        }
        // A running attack advances by exactly h: (t + h) - t is not always
        // h in floating point, and the transition cache is keyed on it (a
        // miss costs a matrix exponential).
        let dt = if t_on == t { h } else { tau - t_on };
        if !self.on.iter().any(|&o| o) || dt <= 0.0 {
            return Ok(());
        }
        let m = self.m;
        let hit = self.cache.as_ref().is_some_and(|c| {
            c.h == dt
                && c.active.iter().copied().eq((0..m).filter(|&k| self.on[k]))
                && c.active.iter().flat_map(|&k| c.active.iter().map(move |&l| p.f[k * m + l])).eq(c.f.iter().copied())
        });
        let tr = match &self.cache {
            Some(c) if hit => Arc::clone(c),
            _ => {
                let active: Vec<usize> = (0..m).filter(|&k| self.on[k]).collect();
                let f: Vec<f64> = active.iter().flat_map(|&k| active.iter().map(move |&l| p.f[k * m + l])).collect();
                Arc::new(transition(active, f, dt)?)
            }
        };
        let active = &tr.active;
        let r = active.len();
        // d(t+h) = phi d + gamma (G x), without temporaries: r is small.
        let mut buf = [0.0f64; 32];
        let mut buf_vec;
        let buf: &mut [f64] = if 2 * r <= buf.len() {
            &mut buf[..2 * r]
        } else {
            buf_vec = vec![0.0; 2 * r];
            &mut buf_vec
        };
        let (gx, next) = buf.split_at_mut(r);
        for (g, &k) in gx.iter_mut().zip(active) {
            *g = (0..self.n).map(|j| p.g[k * self.n + j] * x[j]).sum();
        }
        for (a, out) in next.iter_mut().enumerate() {
            let (mut pd, mut gg) = (0.0, 0.0);
            for (b, &kb) in active.iter().enumerate() {
                pd += tr.phi[(a, b)] * self.d[kb];
                gg += tr.gamma[(a, b)] * gx[b];
            }
            *out = pd + gg;
        }
        for (a, &k) in active.iter().enumerate() {
            if !next[a].is_finite() {
                return Err(ModelError::new(format!(
                    "attack model: the LTI attack state d[{}] became {} at t = {tau}: the attack diverges",
                    k + 1,
                    next[a]
                )));
            }
            self.d[k] = next[a];
        }
        // Only a full step is worth keeping: the first, partial step of an
        // attack starting mid-step is not repeated.
        if dt == h {
            self.cache = Some(tr);
        }
        Ok(())
    }
}

fn transition(active: Vec<usize>, f: Vec<f64>, h: f64) -> Result<Transition, ModelError> {
    let r = active.len();
    let mut aug = DMatrix::<f64>::zeros(2 * r, 2 * r);
    for a in 0..r {
        for b in 0..r {
            aug[(a, b)] = f[a * r + b] * h;
        }
        aug[(a, r + a)] = h;
    }
    // nalgebra's Pade solve unwraps an LU solve; entries are validated finite,
    // but keep any failure of the library on this path from panicking.
    let e = std::panic::catch_unwind(|| aug.exp())
        .map_err(|_| ModelError::new("attack model: the matrix exponential of the LTI attack's F failed"))?;
    if e.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::new(format!(
            "attack model: e^(F h) of the LTI attack overflows for h = {h} s (F has too large positive eigenvalues)"
        )));
    }
    let phi = e.view((0, 0), (r, r)).into_owned();
    let gamma = e.view((0, r), (r, r)).into_owned();
    Ok(Transition { active, f, h, phi, gamma })
}
