//! The secondary control law of every DG and its integration over a macro
//! step.
//!
//! Frequency, leader-follower (paper eq. (u_w) in node form (attack_detection)):
//!
//! ```text
//! u_w_i = c_w ( sum_j a_ij (w_rx_ij - w_i) - g_i (w_i - w*) - beta ( sum_j a_ij (z_i - z_j) + g_i z_i ) )
//! z_i'  = c_w ( -sum_j a_ij (z_i - z_j) - g_i z_i + beta ( sum_j a_ij (w_i - w_j) + g_i (w_i - w*) ) )
//! ```
//!
//! Power sharing, leaderless (paper eq. (u_P)), x_i = m_P,i P_i:
//!
//! ```text
//! u_P_i   = c_P ( -sum_j a_ij (x_i - x_rx_ij) + beta sum_j a_ij (zeta_i - zeta_j) )
//! zeta_i' = c_P ( -sum_j a_ij (zeta_i - zeta_j) - beta sum_j a_ij (x_i - x_j) )
//! ```
//!
//! and omega_n_i' = u_w_i + u_P_i (paper eq. (nominal_frequency)).
//! w_rx, x_rx are what Sigma delivered; w_j, x_j, z_j, zeta_j in the Pi terms
//! are the true values the hidden layer carries. With the auxiliary layer
//! off every beta term is dropped and z, zeta are held (the auxiliary nodes
//! do not exist in the paper's case 1).
//!
//! Model Exchange hands the same right-hand side ([`Law::rhs`]) to the
//! importer's solver, with the inputs as the importer sets them.
//!
//! Integration: the inputs are constant over a macro step, so the state
//! y = (z, zeta, omega_n) obeys a linear ODE with constant forcing. It is
//! advanced with classical fourth-order Runge-Kutta in `n_sub` equal
//! sub-steps, chosen so that h_sub * rho <= [`RHO_H_MAX`], where rho bounds
//! the fastest internal mode (Gershgorin bound of c_w (L+G) and c_P L). The
//! RK4 error on a decaying mode exp(-rho t) is then below
//! (rho h_sub)^4 / 120 ~ 5e-8 relative; the test below shows fourth order
//! by step halving against the exact matrix exponential.

use serde::{Deserialize, Serialize};

/// Largest rho * h_sub the sub-step rule allows.
const RHO_H_MAX: f64 = 0.05;

/// One active neighbour j of node i: the weight a_ij and the index of the
/// directed link (i, j) in `Communication::directed_links()` order.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Neighbour {
    pub(crate) j: usize,
    pub(crate) a: f64,
    pub(crate) link: usize,
}

/// Active neighbours of each node (isolated edges removed).
pub(crate) type Neighbours = Vec<Vec<Neighbour>>;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Gains {
    pub(crate) beta: f64,
    pub(crate) omega_star: f64,
    pub(crate) c_omega: f64,
    pub(crate) c_p: f64,
    pub(crate) aux: bool,
}

/// The inputs held over a step: local measurements and what Sigma delivered
/// (indexed by directed link).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs<'a> {
    pub(crate) omega: &'a [f64],
    pub(crate) x: &'a [f64],
    pub(crate) rx_omega: &'a [f64],
    pub(crate) rx_x: &'a [f64],
}

/// The control law on the current graph.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Law<'a> {
    pub(crate) nb: &'a Neighbours,
    pub(crate) pinning: &'a [f64],
    pub(crate) gains: Gains,
}

impl Law<'_> {
    fn n(&self) -> usize {
        self.nb.len()
    }

    /// u_w_i and u_P_i for the state y = (z, zeta, omega_n).
    pub(crate) fn controls(&self, y: &[f64], inp: &Inputs, u_omega: &mut [f64], u_p: &mut [f64]) {
        let n = self.n();
        let (z, zeta) = (&y[..n], &y[n..2 * n]);
        let Gains { beta, omega_star, c_omega, c_p, aux } = self.gains;
        let b = if aux { beta } else { 0.0 };
        for i in 0..n {
            let g = self.pinning[i];
            let (mut sig_w, mut pi_z, mut sig_x, mut pi_zeta) = (0.0, 0.0, 0.0, 0.0);
            for nb in &self.nb[i] {
                sig_w += nb.a * (inp.rx_omega[nb.link] - inp.omega[i]);
                pi_z += nb.a * (z[i] - z[nb.j]);
                sig_x += nb.a * (inp.x[i] - inp.rx_x[nb.link]);
                pi_zeta += nb.a * (zeta[i] - zeta[nb.j]);
            }
            u_omega[i] = c_omega * (sig_w - g * (inp.omega[i] - omega_star) - b * (pi_z + g * z[i]));
            u_p[i] = c_p * (-sig_x + b * pi_zeta);
        }
    }

    /// dy/dt for y = (z, zeta, omega_n); `scratch` holds 4n values.
    pub(crate) fn rhs(&self, y: &[f64], inp: &Inputs, dy: &mut [f64], scratch: &mut [f64]) {
        self.input_sums(inp, scratch);
        self.rhs_with(y, inp, scratch, dy);
    }

    /// The neighbour sums that read the inputs alone (sigma_w, sigma_x,
    /// pi_w, pi_x; n each in `sums`): held with the inputs over a step, so
    /// the RK4 stages sum only the auxiliary states' differences.
    fn input_sums(&self, inp: &Inputs, sums: &mut [f64]) {
        let n = self.n();
        let (sig_w, rest) = sums.split_at_mut(n);
        let (sig_x, rest) = rest.split_at_mut(n);
        let (pi_w, pi_x) = rest.split_at_mut(n);
        for i in 0..n {
            let (mut sw, mut sx, mut pw, mut px) = (0.0, 0.0, 0.0, 0.0);
            for nb in &self.nb[i] {
                sw += nb.a * (inp.rx_omega[nb.link] - inp.omega[i]);
                sx += nb.a * (inp.x[i] - inp.rx_x[nb.link]);
                pw += nb.a * (inp.omega[i] - inp.omega[nb.j]);
                px += nb.a * (inp.x[i] - inp.x[nb.j]);
            }
            (sig_w[i], sig_x[i], pi_w[i], pi_x[i]) = (sw, sx, pw, px);
        }
    }

    /// dy/dt with the inputs' sums from [`Law::input_sums`]; the same
    /// expressions as [`Law::controls`] for u_w and u_P.
    fn rhs_with(&self, y: &[f64], inp: &Inputs, sums: &[f64], dy: &mut [f64]) {
        let n = self.n();
        let (z, zeta) = (&y[..n], &y[n..2 * n]);
        let (sig_w, sig_x, pi_w, pi_x) = (&sums[..n], &sums[n..2 * n], &sums[2 * n..3 * n], &sums[3 * n..4 * n]);
        let Gains { beta, omega_star, c_omega, c_p, aux } = self.gains;
        let b = if aux { beta } else { 0.0 };
        for i in 0..n {
            let g = self.pinning[i];
            let (mut pi_z, mut pi_zeta) = (0.0, 0.0);
            for nb in &self.nb[i] {
                pi_z += nb.a * (z[i] - z[nb.j]);
                pi_zeta += nb.a * (zeta[i] - zeta[nb.j]);
            }
            let u_omega = c_omega * (sig_w[i] - g * (inp.omega[i] - omega_star) - b * (pi_z + g * z[i]));
            let u_p = c_p * (-sig_x[i] + b * pi_zeta);
            dy[2 * n + i] = u_omega + u_p;
            if !aux {
                dy[i] = 0.0;
                dy[n + i] = 0.0;
                continue;
            }
            dy[i] = c_omega * (-pi_z - g * z[i] + beta * (pi_w[i] + g * (inp.omega[i] - omega_star)));
            dy[n + i] = c_p * (-pi_zeta - beta * pi_x[i]);
        }
    }

    /// Gershgorin bound on the fastest internal mode (1/s); 0 when the
    /// auxiliary states are held, since omega_n' is then constant.
    fn rho(&self) -> f64 {
        if !self.gains.aux {
            return 0.0;
        }
        (0..self.n())
            .map(|i| {
                let deg: f64 = self.nb[i].iter().map(|nb| nb.a).sum();
                (self.gains.c_omega.abs() * (2.0 * deg + self.pinning[i])).max(self.gains.c_p.abs() * 2.0 * deg)
            })
            .fold(0.0, f64::max)
    }

    /// Sub-steps for a macro step h under the rule h_sub * rho <= RHO_H_MAX.
    pub(crate) fn substeps(&self, h: f64) -> usize {
        let k = (h * self.rho() / RHO_H_MAX).ceil();
        if k.is_finite() && k >= 1.0 {
            // The cap only matters for absurd steps; it keeps a step finite.
            (k as usize).min(1_000_000)
        } else {
            1
        }
    }

    /// Advance y over h with `n_sub` classical RK4 sub-steps, inputs held;
    /// `buf` is scratch.
    pub(crate) fn advance(&self, y: &mut [f64], inp: &Inputs, h: f64, n_sub: usize, buf: &mut Vec<f64>) {
        let m = y.len();
        let n_sub = n_sub.max(1);
        let hs = h / n_sub as f64;
        buf.clear();
        buf.resize(5 * m + 4 * self.n(), 0.0);
        let (k, rest) = buf.split_at_mut(4 * m);
        let (tmp, sums) = rest.split_at_mut(m);
        self.input_sums(inp, sums);
        let sums = &*sums;
        for _ in 0..n_sub {
            let (k1, rest) = k.split_at_mut(m);
            let (k2, rest) = rest.split_at_mut(m);
            let (k3, k4) = rest.split_at_mut(m);
            self.rhs_with(y, inp, sums, k1);
            for q in 0..m {
                tmp[q] = y[q] + 0.5 * hs * k1[q];
            }
            self.rhs_with(tmp, inp, sums, k2);
            for q in 0..m {
                tmp[q] = y[q] + 0.5 * hs * k2[q];
            }
            self.rhs_with(tmp, inp, sums, k3);
            for q in 0..m {
                tmp[q] = y[q] + hs * k3[q];
            }
            self.rhs_with(tmp, inp, sums, k4);
            for q in 0..m {
                y[q] += hs / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// The reference ring 1-2-3-4-1 with links in directed_links() order.
    fn ring() -> Neighbours {
        let links = [(0, 1), (0, 3), (1, 0), (1, 2), (2, 1), (2, 3), (3, 0), (3, 2)];
        let mut nb: Neighbours = vec![Vec::new(); 4];
        for (k, &(i, j)) in links.iter().enumerate() {
            nb[i].push(Neighbour { j, a: 1.0, link: k });
        }
        nb
    }

    /// The exact solution of the affine ODE y' = M y + b over h, with M, b
    /// read off the (affine) right-hand side, via the matrix exponential of
    /// the augmented matrix [[M, b], [0, 0]].
    fn exact(law: &Law, inp: &Inputs, y0: &[f64], h: f64) -> Vec<f64> {
        let m = y0.len();
        let mut scratch = vec![0.0; 4 * law.n()];
        let mut b = vec![0.0; m];
        law.rhs(&vec![0.0; m], inp, &mut b, &mut scratch);
        let mut aug = DMatrix::<f64>::zeros(m + 1, m + 1);
        for c in 0..m {
            let mut e = vec![0.0; m];
            e[c] = 1.0;
            let mut col = vec![0.0; m];
            law.rhs(&e, inp, &mut col, &mut scratch);
            for r in 0..m {
                aug[(r, c)] = col[r] - b[r];
            }
            aug[(c, m)] = b[c];
        }
        let phi = (aug * h).exp();
        let mut y = DVector::from_column_slice(y0).push(1.0);
        y = phi * y;
        y.rows(0, m).iter().copied().collect()
    }

    #[test]
    fn rk4_is_fourth_order_by_step_halving() {
        let nb = ring();
        let pinning = [1.0, 0.0, 0.0, 0.0];
        let law = Law {
            nb: &nb,
            pinning: &pinning,
            gains: Gains { beta: 2.0, omega_star: 314.0, c_omega: 1.0, c_p: 1.0, aux: true },
        };
        // A state far from equilibrium and inputs with an attack on two links.
        let omega = [313.0, 314.5, 312.2, 315.1];
        let x = [13.0, 14.2, 12.5, 13.9];
        let mut rx_omega = vec![0.0; 8];
        let mut rx_x = vec![0.0; 8];
        for i in 0..4 {
            for nbi in &nb[i] {
                rx_omega[nbi.link] = omega[nbi.j];
                rx_x[nbi.link] = x[nbi.j];
            }
        }
        rx_omega[1] -= 2.0;
        rx_x[3] += 0.7;
        let inp = Inputs { omega: &omega, x: &x, rx_omega: &rx_omega, rx_x: &rx_x };
        let y0: Vec<f64> = [0.3, -0.8, 0.5, 0.1, -0.2, 0.9, -0.4, 0.6, 314.0, 313.5, 314.2, 313.9].to_vec();
        // One macro step long enough for the error to dominate round-off.
        let h = 0.5;
        let y_ref = exact(&law, &inp, &y0, h);
        let mut errs = Vec::new();
        // From h_sub = 0.0625 s (rho h_sub ~ 0.3, the asymptotic range) down.
        for n_sub in [8usize, 16, 32, 64, 128] {
            let mut y = y0.clone();
            law.advance(&mut y, &inp, h, n_sub, &mut Vec::new());
            let e = y.iter().zip(&y_ref).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            errs.push(e);
        }
        let ratios: Vec<f64> = errs.windows(2).map(|w| w[0] / w[1]).collect();
        let fmt = |v: &[f64], p: usize| v.iter().map(|e| format!("{e:.p$e}")).collect::<Vec<_>>().join(", ");
        println!(
            "RK4 step halving, h = {h} s, 8..128 sub-steps: max errors [{}], ratios [{}]",
            fmt(&errs, 3),
            fmt(&ratios, 3)
        );
        for r in &ratios {
            assert!((14.0..18.5).contains(r), "ratio {r} is not ~16 (order 4): {ratios:?}");
        }
        // The default rule (rho h_sub <= 0.05) keeps the error a small
        // fraction of what the step changes, even for this long macro step.
        let mut y = y0.clone();
        let k = law.substeps(h);
        law.advance(&mut y, &inp, h, k, &mut Vec::new());
        let e = y.iter().zip(&y_ref).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let change = y_ref.iter().zip(&y0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        println!("default rule: {k} sub-steps, max error {e:.2e} against a change of {change:.3} over the step");
        assert!(e < 1e-7 * change, "{e}");
    }

    #[test]
    fn without_the_auxiliary_layer_the_pi_terms_vanish() {
        let nb = ring();
        let pinning = [1.0, 0.0, 0.0, 0.0];
        let mut gains = Gains { beta: 2.0, omega_star: 314.0, c_omega: 1.0, c_p: 1.0, aux: false };
        let omega = [314.0; 4];
        let x = [13.0; 4];
        let rx_omega = [314.0; 8];
        let rx_x = [13.0; 8];
        let inp = Inputs { omega: &omega, x: &x, rx_omega: &rx_omega, rx_x: &rx_x };
        let y = [0.3, -0.8, 0.5, 0.1, -0.2, 0.9, -0.4, 0.6, 314.0, 314.0, 314.0, 314.0];
        let (mut uw, mut up) = ([0.0; 4], [0.0; 4]);
        Law { nb: &nb, pinning: &pinning, gains }.controls(&y, &inp, &mut uw, &mut up);
        assert_eq!((uw, up), ([0.0; 4], [0.0; 4]), "consensus at omega* and no Pi: no action");
        gains.aux = true;
        Law { nb: &nb, pinning: &pinning, gains }.controls(&y, &inp, &mut uw, &mut up);
        // u_w_1 = -beta (sum_j (z_1 - z_j) + g_1 z_1) = -2 ((0.3+0.8) + (0.3-0.1) + 0.3)
        assert!((uw[0] + 2.0 * (1.1 + 0.2 + 0.3)).abs() < 1e-12, "{uw:?}");
        // u_P_1 = beta sum_j (zeta_1 - zeta_j) = 2 ((-0.2-0.9) + (-0.2-0.6))
        assert!((up[0] - 2.0 * (-1.1 - 0.8)).abs() < 1e-12, "{up:?}");
    }
}
