//! Droop power flow: the steady state the plant starts in.
//!
//! At a steady state of the droop-controlled network all DGs turn at one
//! frequency omega, each DG's capacitor voltage is E_i at angle delta_i in
//! the common frame (DG1's, so delta_1 = 0), and
//!   omega = omega_n_i - m_P_i P_i      (P-f droop)
//!   E_i   = v_n_i  - n_Q_i Q_i         (Q-V droop, v_oq = 0)
//! with P_i, Q_i from the network solved at omega. Unknowns
//! x = (delta_2..delta_n, E_1..E_n, s), where s is omega when the
//! set-points omega_n are given, or the common value c = m_P_i P_i when the
//! frequency is fixed at omega* and the set-points are what is sought
//! (the secondary-controlled equilibrium; then omega_n_i = omega* + c).
//!
//! Newton's method with a finite-difference Jacobian (2n network solves)
//! and a dense LU. The Jacobian is reused (chord steps) while the residual
//! keeps falling fast, because for large n the O(n^3) LU dominates; this
//! runs once per initialization.

use crate::network::{Network, PhasorFlow, PhasorNet};
use crate::sparse::C64;
use mgfmu_model::ModelError;
use nalgebra::{DMatrix, DVector};

#[derive(Debug, Clone, Copy)]
pub(crate) enum Mode<'a> {
    /// Given set-points omega_n: find omega.
    Droop { omega_n: &'a [f64] },
    /// Frequency fixed at omega, m_P P equal for all DGs: find c.
    Secondary { omega: f64 },
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OperatingPoint {
    pub(crate) omega: f64,
    /// Angle of each DG's capacitor voltage in DG1's frame (rad).
    pub(crate) delta: Vec<f64>,
    pub(crate) e: Vec<f64>,
    pub(crate) p: Vec<f64>,
    pub(crate) q: Vec<f64>,
    /// The set-points that hold this point.
    pub omega_n: Vec<f64>,
    pub(crate) flow: PhasorFlow,
}

struct Problem<'a> {
    net: &'a Network,
    mode: Mode<'a>,
    v_n: &'a [f64],
    scale: &'a [f64],
    pn: PhasorNet,
    flow: PhasorFlow,
    e_c: Vec<C64>,
}

impl Problem<'_> {
    fn n(&self) -> usize {
        self.net.n_dg()
    }

    fn omega(&self, x: &[f64]) -> f64 {
        match self.mode {
            Mode::Droop { .. } => x[2 * self.n() - 1],
            Mode::Secondary { omega } => omega,
        }
    }

    fn unpack(&self, x: &[f64], i: usize) -> (f64, f64) {
        let n = self.n();
        (if i == 0 { 0.0 } else { x[i - 1] }, x[n - 1 + i])
    }

    /// Residuals in W (droop rows) and V (voltage rows).
    fn residual(&mut self, x: &[f64], r: &mut [f64]) -> Result<(), ModelError> {
        let n = self.n();
        let omega = self.omega(x);
        self.e_c.clear();
        for i in 0..n {
            let (d, e) = self.unpack(x, i);
            self.e_c.push(C64::from_polar(e, d));
        }
        self.pn.solve(self.net, omega, self.scale, &self.e_c, &mut self.flow)?;
        let s = x[2 * n - 1];
        for (i, dg) in self.net.dg.iter().enumerate() {
            let sp = self.e_c[i] * self.flow.i_dg[i].conj();
            let target = match self.mode {
                Mode::Droop { omega_n } => (omega_n[i] - s) / dg.m_p,
                Mode::Secondary { .. } => s / dg.m_p,
            };
            r[i] = sp.re - target;
            r[n + i] = x[n - 1 + i] - self.v_n[i] + dg.n_q * sp.im;
        }
        Ok(())
    }
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Solve the droop power flow. `v_n` and `scale` are the voltage
/// set-points and load scales; the DG data (m_P, n_Q) come from `net`.
pub(crate) fn solve(net: &Network, mode: Mode<'_>, v_n: &[f64], scale: &[f64]) -> Result<OperatingPoint, ModelError> {
    solve_from(net, mode, v_n, scale, None)
}

/// [`solve`] starting from a known operating point of the same network
/// (angles, voltages, frequency) instead of the flat start. The plant's
/// initialization starts from the secondary-controlled point it computed for
/// its start values: with those set-points it already is the solution, and
/// no Jacobian (O(n^3) at 1000 DGs) is formed. Falls back to the flat start
/// if Newton fails from the guess.
pub(crate) fn solve_from(
    net: &Network,
    mode: Mode<'_>,
    v_n: &[f64],
    scale: &[f64],
    guess: Option<&OperatingPoint>,
) -> Result<OperatingPoint, ModelError> {
    let n = net.n_dg();
    if let Some(g) = guess.filter(|g| g.delta.len() == n && g.e.len() == n && g.omega_n.len() == n && n > 0) {
        let mut x = vec![0.0; 2 * n];
        x[..n - 1].copy_from_slice(&g.delta[1..]);
        x[n - 1..2 * n - 1].copy_from_slice(&g.e);
        x[2 * n - 1] = match mode {
            Mode::Droop { .. } => g.omega,
            Mode::Secondary { .. } => g.omega_n[0] - g.omega,
        };
        if let Ok(op) = newton(net, mode, v_n, scale, x, false) {
            return Ok(op);
        }
    }
    newton(net, mode, v_n, scale, Vec::new(), true)
}

fn newton(
    net: &Network,
    mode: Mode<'_>,
    v_n: &[f64],
    scale: &[f64],
    start: Vec<f64>,
    flat: bool,
) -> Result<OperatingPoint, ModelError> {
    let mut pb =
        Problem { net, mode, v_n, scale, pn: PhasorNet::new(net)?, flow: PhasorFlow::default(), e_c: Vec::new() };
    let x = if flat { pb.flat_start()? } else { start };
    let x = pb.converge(x)?;
    pb.operating_point(&x)
}

/// Converged at 1 uW of droop mismatch (m_P*P to ~1e-9 rad/s) and 1 nV of
/// voltage mismatch, far below anything a test resolves: the residual in
/// those units, converged below 1.
fn scaled_mismatch(r: &[f64], n: usize) -> f64 {
    let p = norm_inf(&r[..n]) / 1e-6;
    let v = norm_inf(&r[n..]) / 1e-9;
    p.max(v)
}

impl Problem<'_> {
    /// Flat start: all angles 0, E = v_n; then s from the total power drawn
    /// at the flat start, which the DGs share by their droop.
    fn flat_start(&mut self) -> Result<Vec<f64>, ModelError> {
        let (net, mode) = (self.net, self.mode);
        let n = self.n();
        let dim = 2 * n;
        let mut r = vec![0.0; dim];
        let mut x = vec![0.0; dim];
        x[n - 1..n - 1 + n].copy_from_slice(self.v_n);
        let inv_m: f64 = net.dg.iter().map(|d| 1.0 / d.m_p).sum();
        x[dim - 1] = match mode {
            Mode::Droop { .. } => net.omega_star,
            Mode::Secondary { .. } => 0.0,
        };
        self.residual(&x, &mut r)?;
        let p_total: f64 = (0..n)
            .map(|i| {
                r[i] + match mode {
                    Mode::Droop { omega_n } => (omega_n[i] - x[dim - 1]) / net.dg[i].m_p,
                    Mode::Secondary { .. } => 0.0,
                }
            })
            .sum();
        x[dim - 1] = match mode {
            Mode::Droop { omega_n } => {
                (net.dg.iter().zip(omega_n).map(|(d, w)| w / d.m_p).sum::<f64>() - p_total) / inv_m
            }
            Mode::Secondary { .. } => p_total / inv_m,
        };
        Ok(x)
    }

    /// Newton from `x` to the solution: damped steps, the Jacobian reused
    /// while the residual falls fast (chord steps) and rebuilt when a stale
    /// one finds no descent.
    fn converge(&mut self, mut x: Vec<f64>) -> Result<Vec<f64>, ModelError> {
        let n = self.n();
        let dim = 2 * n;
        let mut r = vec![0.0; dim];
        self.residual(&x, &mut r)?;
        let mut res = scaled_mismatch(&r, n);
        let mut lu = None;
        let mut fresh = false;
        let mut r_trial = vec![0.0; dim];
        let mut x_trial = vec![0.0; dim];
        for _iter in 0..60 {
            if res < 1.0 {
                break;
            }
            if lu.is_none() {
                lu = Some(jacobian(self, &x, &r)?.lu());
                fresh = true;
            }
            let rhs = DVector::from_column_slice(&r);
            let dx = lu
                .as_ref()
                .and_then(|f| f.solve(&rhs))
                .ok_or_else(|| ModelError::new("plant: the power-flow Jacobian is singular"))?;
            match self.line_search(&x, &dx, res, &mut x_trial, &mut r_trial) {
                Some((res_trial, t)) => {
                    let fast = res_trial < 0.25 * res;
                    x.copy_from_slice(&x_trial);
                    r.copy_from_slice(&r_trial);
                    res = res_trial;
                    fresh = false;
                    if !fast || t < 1.0 {
                        lu = None;
                    }
                }
                // A stale Jacobian: rebuild it at x and try again.
                None if !fresh => lu = None,
                None => break,
            }
        }
        if res >= 1.0 {
            return Err(ModelError::new(format!(
                "plant: the droop power flow did not converge (mismatch {:.3e} W, {:.3e} V); \
                 the loads may exceed what the DGs can supply at these set-points",
                norm_inf(&r[..n]),
                norm_inf(&r[n..])
            )));
        }
        Ok(x)
    }

    /// Steps x - t dx, t = 1, 1/2, ... (12 tries), until the scaled residual
    /// falls below `res`: then that residual and t, with the point and its
    /// residual in `x_trial` and `r_trial`. None: no descent.
    fn line_search(
        &mut self,
        x: &[f64],
        dx: &DVector<f64>,
        res: f64,
        x_trial: &mut [f64],
        r_trial: &mut [f64],
    ) -> Option<(f64, f64)> {
        let mut t = 1.0;
        for _ in 0..12 {
            for k in 0..x.len() {
                x_trial[k] = x[k] - t * dx[k];
            }
            if self.residual(x_trial, r_trial).is_ok() {
                let res_trial = scaled_mismatch(r_trial, self.n());
                if res_trial.is_finite() && res_trial < res {
                    return Some((res_trial, t));
                }
            }
            t *= 0.5;
        }
        None
    }

    /// The operating point at the solution `x`, with the set-points that hold it.
    fn operating_point(&mut self, x: &[f64]) -> Result<OperatingPoint, ModelError> {
        let n = self.n();
        let mut r = vec![0.0; 2 * n];
        self.residual(x, &mut r)?;
        let omega = self.omega(x);
        let mut op = OperatingPoint {
            omega,
            delta: Vec::with_capacity(n),
            e: Vec::with_capacity(n),
            p: Vec::with_capacity(n),
            q: Vec::with_capacity(n),
            omega_n: Vec::with_capacity(n),
            flow: self.flow.clone(),
        };
        for i in 0..n {
            let (d, e) = self.unpack(x, i);
            let s = self.e_c[i] * self.flow.i_dg[i].conj();
            op.delta.push(d);
            op.e.push(e);
            op.p.push(s.re);
            op.q.push(s.im);
            op.omega_n.push(omega + self.net.dg[i].m_p * s.re);
        }
        Ok(op)
    }
}

fn jacobian(pb: &mut Problem<'_>, x: &[f64], r0: &[f64]) -> Result<DMatrix<f64>, ModelError> {
    let dim = x.len();
    let n = pb.n();
    let mut j = DMatrix::zeros(dim, dim);
    let mut xp = x.to_vec();
    let mut rp = vec![0.0; dim];
    for k in 0..dim {
        // Angles (the first n - 1 unknowns) in rad; the rest scale with their size.
        let h = if k < n - 1 { 1e-7 } else { 1e-6 * x[k].abs().max(1.0) };
        xp[k] = x[k] + h;
        pb.residual(&xp, &mut rp)?;
        xp[k] = x[k];
        for row in 0..dim {
            j[(row, k)] = (rp[row] - r0[row]) / h;
        }
    }
    Ok(j)
}

#[cfg(test)]
mod warm_start_tests {
    use super::*;

    fn close(a: &OperatingPoint, b: &OperatingPoint) -> f64 {
        let d = |x: &[f64], y: &[f64]| x.iter().zip(y).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        d(&a.delta, &b.delta).max(d(&a.e, &b.e)).max((a.omega - b.omega).abs()).max(d(&a.p, &b.p) * 1e-3)
    }

    #[test]
    fn a_warm_start_finds_the_flat_starts_point() {
        let net = crate::testing::reference_network();
        let n = net.n_dg();
        let (v_n, scale) = (vec![net.v_ref; n], vec![1.0; net.load.len()]);
        let sec = solve(&net, Mode::Secondary { omega: net.omega_star }, &v_n, &scale).unwrap();
        let flat = solve(&net, Mode::Droop { omega_n: &sec.omega_n }, &v_n, &scale).unwrap();
        let warm = solve_from(&net, Mode::Droop { omega_n: &sec.omega_n }, &v_n, &scale, Some(&sec)).unwrap();
        assert!(close(&flat, &warm) < 1e-9, "{}", close(&flat, &warm));
        assert!((warm.omega - net.omega_star).abs() < 1e-9, "the start set-points hold omega*: {}", warm.omega);
        // A guess from other loads (L +50 %) still converges to this point.
        let heavy = vec![1.5; net.load.len()];
        let other = solve(&net, Mode::Secondary { omega: net.omega_star }, &v_n, &heavy).unwrap();
        let from_other = solve_from(&net, Mode::Droop { omega_n: &sec.omega_n }, &v_n, &scale, Some(&other)).unwrap();
        assert!(close(&flat, &from_other) < 1e-9, "{}", close(&flat, &from_other));
        // A guess of the wrong size is ignored.
        let mut bad = sec.clone();
        bad.delta.pop();
        let ignored = solve_from(&net, Mode::Droop { omega_n: &sec.omega_n }, &v_n, &scale, Some(&bad)).unwrap();
        assert!(close(&flat, &ignored) < 1e-12);
    }
}
