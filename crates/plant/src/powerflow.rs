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
//! Newton's method. The reduced Jacobian over x is dense (every DG sees
//! every other through the network), so it is never formed: the Newton
//! system is solved over the sparse full system instead, x together with
//! the bus voltages V, whose KCL rows are exact at every iterate, so the
//! step in x is the reduced Newton step. Its matrix has the bus admittance
//! pattern plus two rows per DG; the one dense column (s: every droop row and,
//! through the reactances, every KCL row depends on omega) is a rank-one
//! update (Sherman-Morrison). Cost per Jacobian: O(buses) with the fill of
//! a near-tree network, where the finite-difference dense LU it replaced was
//! O(n^3) (2 s at 1024 DGs, out of reach at 10,000). Small systems (up to
//! [`DENSE_MAX_DG`] DGs) keep the finite-difference dense Jacobian, which
//! costs nothing there, so the recorded case studies' start points are
//! unchanged to the last bit. The Jacobian is reused (chord steps) while the
//! residual keeps falling fast.

use crate::network::{y_rl, Network, PhasorFlow, PhasorNet};
use crate::sparse::{Lu, C64};
use mgfmu_model::ModelError;
use nalgebra::{DMatrix, DVector};

/// A factored Newton matrix: dense for small systems, sparse otherwise.
enum NewtonMatrix {
    Dense(nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>),
    Sparse(Box<SparseNewton>),
}

impl NewtonMatrix {
    /// The Newton step J^-1 r; None when J is singular.
    fn solve(&mut self, r: &[f64]) -> Option<Vec<f64>> {
        match self {
            NewtonMatrix::Dense(lu) => lu.solve(&DVector::from_column_slice(r)).map(|v| v.as_slice().to_vec()),
            NewtonMatrix::Sparse(s) => s.solve(r),
        }
    }
}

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
    /// The analysed pattern of the sparse Newton matrix, built on first use.
    full: Option<Lu>,
    /// Systems of up to this many DGs use the dense Newton matrix.
    dense_max_dg: usize,
}

/// Up to this many DGs the Newton matrix is the dense finite-difference
/// Jacobian (below ~100 unknowns a dense LU is as fast as any sparse one).
const DENSE_MAX_DG: usize = 16;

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
/// no Jacobian is formed. Falls back to the flat start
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
        if let Ok(op) = newton(net, mode, v_n, scale, Some(x), DENSE_MAX_DG) {
            return Ok(op);
        }
    }
    newton(net, mode, v_n, scale, None, DENSE_MAX_DG)
}

/// Newton from `start` (None: the flat start).
fn newton(
    net: &Network,
    mode: Mode<'_>,
    v_n: &[f64],
    scale: &[f64],
    start: Option<Vec<f64>>,
    dense_max_dg: usize,
) -> Result<OperatingPoint, ModelError> {
    let mut pb = Problem {
        net,
        mode,
        v_n,
        scale,
        pn: PhasorNet::new(net)?,
        flow: PhasorFlow::default(),
        e_c: Vec::new(),
        full: None,
        dense_max_dg,
    };
    let x = match start {
        Some(x) => x,
        None => pb.flat_start()?,
    };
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
                lu = Some(self.newton_matrix(&x, &r)?);
                fresh = true;
            }
            let dx = lu
                .as_mut()
                .and_then(|f| f.solve(&r))
                .ok_or_else(|| ModelError::new("plant: the power-flow Jacobian is singular"))?;
            match self.line_search(&x, &dx, res, &mut x_trial, &mut r_trial) {
                Some((res_trial, t)) => {
                    let fast = res_trial < 0.25 * res;
                    x.copy_from_slice(&x_trial);
                    r.copy_from_slice(&r_trial);
                    res = res_trial;
                    fresh = false;
                    if !fast || t < 1.0 {
                        self.recycle(lu.take());
                    }
                }
                // A stale Jacobian: rebuild it at x and try again.
                None if !fresh => self.recycle(lu.take()),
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
        dx: &[f64],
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

impl Problem<'_> {
    /// The Newton matrix at `x` (whose residual is `r`), factored.
    fn newton_matrix(&mut self, x: &[f64], r: &[f64]) -> Result<NewtonMatrix, ModelError> {
        if self.n() <= self.dense_max_dg {
            return Ok(NewtonMatrix::Dense(jacobian(self, x, r)?.lu()));
        }
        self.sparse_newton(x).map(|s| NewtonMatrix::Sparse(Box::new(s)))
    }

    /// Keep the analysed sparse pattern of a Newton matrix that is dropped.
    fn recycle(&mut self, m: Option<NewtonMatrix>) {
        if let Some(NewtonMatrix::Sparse(s)) = m {
            self.full = Some(s.lu);
        }
    }

    /// The analytic Newton matrix over (x, V) at `x`. Unknown order: DG i
    /// owns positions 2i (its angle; for DG1, s) and 2i + 1 (its voltage),
    /// paired with its P and Q rows; bus b owns 2n + 2b, 2n + 2b + 1 (Re, Im
    /// of V_b), paired with the Re and Im of its KCL. The s column outside
    /// DG1's P row is the rank-one part.
    fn sparse_newton(&mut self, x: &[f64]) -> Result<SparseNewton, ModelError> {
        let mut r = vec![0.0; x.len()];
        // The flow (bus voltages, currents) at x itself.
        self.residual(x, &mut r)?;
        let (net, n, nb) = (self.net, self.n(), self.net.n_bus);
        let dim = 2 * n + 2 * nb;
        let bus = |b: usize| 2 * n + 2 * b;
        let mut lu = match self.full.take() {
            Some(lu) => lu,
            None => {
                let mut pairs = Vec::with_capacity(5 * n + nb + 4 * net.line.len());
                for (i, d) in net.dg.iter().enumerate() {
                    let (p, q, v) = (2 * i, 2 * i + 1, bus(d.bus));
                    pairs.extend([(p, q), (p, v), (p, v + 1), (q, v), (q, v + 1)]);
                }
                pairs.extend((0..nb).map(|b| (bus(b), bus(b) + 1)));
                for l in &net.line {
                    let (a, c) = (bus(l.from), bus(l.to));
                    pairs.extend([(a, c), (a, c + 1), (a + 1, c), (a + 1, c + 1)]);
                }
                Lu::analyse(dim, &pairs)
            }
        };
        lu.clear();
        let omega = self.omega(x);
        let mut u = vec![0.0; dim];
        let mut m = FullMatrix { lu: &mut lu, missing: None };
        for (i, d) in net.dg.iter().enumerate() {
            let (e_c, v, i_c) = (self.e_c[i], self.flow.v_bus[d.bus], self.flow.i_dg[i]);
            let y = y_rl(d.r, d.l, omega);
            let (p, q, vb) = (2 * i, 2 * i + 1, bus(d.bus));
            // dS for a change u_e of E_i and u_v of V_b (S = E conj(y (E - V))).
            let ds = |u_e: C64, u_v: C64| u_e * i_c.conj() + e_c * (y * (u_e - u_v)).conj();
            let (delta, _) = self.unpack(x, i);
            let mut cols = vec![(q, C64::from_polar(1.0, delta), 1.0)];
            if i > 0 {
                cols.push((p, C64::new(-e_c.im, e_c.re), 0.0));
            }
            for (col, u_e, dq_self) in cols {
                let s = ds(u_e, C64::ZERO);
                m.add(p, col, s.re);
                m.add(q, col, dq_self + d.n_q * s.im);
                m.add_c(vb, col, -(y * u_e));
            }
            for (col, u_v) in [(vb, C64::new(1.0, 0.0)), (vb + 1, C64::new(0.0, 1.0))] {
                let s = ds(C64::ZERO, u_v);
                m.add(p, col, s.re);
                m.add(q, col, d.n_q * s.im);
            }
            m.add_lin(vb, vb, y);
            // The s column.
            match self.mode {
                Mode::Droop { .. } => {
                    let dy = y * y * C64::new(0.0, -d.l);
                    let s = e_c * (dy * (e_c - v)).conj();
                    u[p] += 1.0 / d.m_p + s.re;
                    u[q] += d.n_q * s.im;
                    let f = dy * (v - e_c);
                    u[vb] += f.re;
                    u[vb + 1] += f.im;
                }
                Mode::Secondary { .. } => u[p] -= 1.0 / d.m_p,
            }
        }
        for l in &net.line {
            let y = y_rl(l.r, l.l, omega);
            let (a, c) = (bus(l.from), bus(l.to));
            m.add_lin(a, a, y);
            m.add_lin(c, c, y);
            m.add_lin(a, c, -y);
            m.add_lin(c, a, -y);
            if let Mode::Droop { .. } = self.mode {
                let f = y * y * C64::new(0.0, -l.l) * (self.flow.v_bus[l.from] - self.flow.v_bus[l.to]);
                u[a] += f.re;
                u[a + 1] += f.im;
                u[c] -= f.re;
                u[c + 1] -= f.im;
            }
        }
        for (ld, &sc) in net.load.iter().zip(self.scale) {
            let y = y_rl(ld.r, ld.l, omega).scale(sc);
            let b = bus(ld.bus);
            m.add_lin(b, b, y);
            if let Mode::Droop { .. } = self.mode {
                let f = y * y * C64::new(0.0, -ld.l) * self.flow.v_bus[ld.bus];
                // y' = d/domega (s / (r + j omega l)) = -j l s / (r + j omega l)^2 = -j l y^2 / s.
                let f = f.scale(1.0 / sc);
                u[b] += f.re;
                u[b + 1] += f.im;
            }
        }
        // DG1's P row of the s column stays in the sparse matrix (its pivot).
        m.add(0, 0, u[0]);
        u[0] = 0.0;
        if let Some((i, j)) = m.missing {
            return Err(ModelError::new(format!("plant: power-flow Jacobian entry ({i}, {j}) outside its pattern")));
        }
        lu.factor().map_err(|k| {
            ModelError::new(format!(
                "plant: the power-flow Jacobian has a vanishing pivot at unknown {k} of {dim} (the operating point \
                 is singular or the network data degenerate)"
            ))
        })?;
        let mut work = Vec::with_capacity(dim);
        lu.solve(&mut u, &mut work);
        Ok(SparseNewton { lu, w: u, work, b: vec![0.0; dim], n })
    }
}

/// Assembly into the sparse Newton matrix; a pattern miss (a bug) is kept
/// and reported once.
struct FullMatrix<'a> {
    lu: &'a mut Lu,
    missing: Option<(usize, usize)>,
}

impl FullMatrix<'_> {
    fn add(&mut self, row: usize, col: usize, v: f64) {
        if let Err(at) = self.lu.add(row, col, v) {
            self.missing.get_or_insert(at);
        }
    }

    /// A complex contribution c * (real unknown `col`) to the KCL row pair at `row`.
    fn add_c(&mut self, row: usize, col: usize, c: C64) {
        self.add(row, col, c.re);
        self.add(row + 1, col, c.im);
    }

    /// A complex-linear c * V to the KCL row pair at `row`, V at `col`, `col` + 1.
    fn add_lin(&mut self, row: usize, col: usize, c: C64) {
        self.add_c(row, col, c);
        self.add_c(row, col + 1, C64::new(-c.im, c.re));
    }
}

/// The factored sparse Newton matrix M (s column only in DG1's P row) and
/// w = M^-1 u for the rest of the s column u: J = M + u e_0^T.
struct SparseNewton {
    lu: Lu,
    w: Vec<f64>,
    work: Vec<f64>,
    b: Vec<f64>,
    n: usize,
}

impl SparseNewton {
    fn solve(&mut self, r: &[f64]) -> Option<Vec<f64>> {
        let n = self.n;
        self.b.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            self.b[2 * i] = r[i];
            self.b[2 * i + 1] = r[n + i];
        }
        self.lu.solve(&mut self.b, &mut self.work);
        let denom = 1.0 + self.w[0];
        if !denom.is_finite() || denom.abs() < 1e-12 {
            return None;
        }
        let t = self.b[0] / denom;
        let z = |k: usize| self.b[k] - self.w[k] * t;
        let mut dx = vec![0.0; 2 * n];
        for i in 1..n {
            dx[i - 1] = z(2 * i);
        }
        for i in 0..n {
            dx[n - 1 + i] = z(2 * i + 1);
        }
        dx[2 * n - 1] = z(0);
        dx.iter().all(|v| v.is_finite()).then_some(dx)
    }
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

    fn both(net: &Network, mode: Mode<'_>, v_n: &[f64], scale: &[f64]) -> (OperatingPoint, OperatingPoint) {
        let dense = newton(net, mode, v_n, scale, None, usize::MAX).unwrap();
        let sparse = newton(net, mode, v_n, scale, None, 0).unwrap();
        (dense, sparse)
    }

    /// The analytic sparse Newton matrix gives the finite-difference dense
    /// Jacobian's steps, and both converge to one point, in both modes, on
    /// the reference network and a meshed 40-DG one.
    #[test]
    fn the_sparse_newton_matrix_is_the_jacobian() {
        for net in [crate::testing::reference_network(), crate::testing::replicated_network(10)] {
            let n = net.n_dg();
            let (v_n, scale) = (vec![net.v_ref; n], vec![1.2; net.load.len()]);
            let (d_sec, s_sec) = both(&net, Mode::Secondary { omega: net.omega_star }, &v_n, &scale);
            assert!(close(&d_sec, &s_sec) < 1e-9, "secondary, {n} DGs: {}", close(&d_sec, &s_sec));
            let mut omega_n = d_sec.omega_n.clone();
            omega_n[n - 1] += 0.5;
            let (d, s) = both(&net, Mode::Droop { omega_n: &omega_n }, &v_n, &scale);
            assert!(close(&d, &s) < 1e-9, "droop, {n} DGs: {}", close(&d, &s));
            assert!((d.omega - net.omega_star).abs() > 1e-3, "the droop case moves omega: {}", d.omega);
            // One step from the flat start, both matrices.
            for mode in [Mode::Secondary { omega: net.omega_star }, Mode::Droop { omega_n: &omega_n }] {
                let mut pb = Problem {
                    net: &net,
                    mode,
                    v_n: &v_n,
                    scale: &scale,
                    pn: PhasorNet::new(&net).unwrap(),
                    flow: PhasorFlow::default(),
                    e_c: Vec::new(),
                    full: None,
                    dense_max_dg: 0,
                };
                let x = pb.flat_start().unwrap();
                let mut r = vec![0.0; x.len()];
                pb.residual(&x, &mut r).unwrap();
                let sparse = pb.newton_matrix(&x, &r).unwrap().solve(&r).unwrap();
                pb.dense_max_dg = usize::MAX;
                let dense = pb.newton_matrix(&x, &r).unwrap().solve(&r).unwrap();
                let scale_of = |v: &[f64]| v.iter().fold(0.0f64, |m, a| m.max(a.abs()));
                for (part, range) in [("angles", 0..n - 1), ("voltages", n - 1..2 * n - 1), ("s", 2 * n - 1..2 * n)] {
                    let (a, b) = (&sparse[range.clone()], &dense[range]);
                    let diff = a.iter().zip(b).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
                    assert!(
                        diff <= 1e-4 * scale_of(b) + 1e-12,
                        "{n} DGs {mode:?} {part}: {diff:e} of {:e}",
                        scale_of(b)
                    );
                }
            }
        }
    }
}
