//! The steady-state bounds of Theorems 1 and 2:
//!
//! ```text
//! eps_w = lambda_max(L) D_w / (lambda_min(L+G) sqrt(1 + beta^2))
//! eps_P = lambda_max(L) D_P / (lambda_2(L)     sqrt(1 + beta^2))
//! ```
//!
//! for attacks with ||d_w|| <= D_w and ||d_P|| <= D_P. beta = 0 gives the
//! same expressions without the auxiliary layer (the Theorem's proof with
//! beta = 0). The paper's model injects the attack as L d; see the
//! controller's module documentation for how that relates to per-link
//! corruption.

use crate::config::Communication;
use crate::graph::{pinning_matrix, validate_pinning, Graph};
use mgfmu_model::ModelError;
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    n: usize,
    beta: f64,
    d_omega: f64,
    d_p: f64,
    lambda_max_l: f64,
    lambda_min_lg: f64,
    /// The Fiedler eigenvalue lambda_2(L).
    lambda_2_l: f64,
    pub eps_omega: f64,
    pub eps_p: f64,
}

/// Eigenvalues of L and L + G of the communication graph on n DGs, and the
/// bounds for gain `beta` and attack bounds `d_omega` (rad/s), `d_p`
/// (rad/s, on m_P P).
pub fn bounds(
    n: usize,
    communication: &Communication,
    beta: f64,
    d_omega: f64,
    d_p: f64,
) -> Result<Bounds, ModelError> {
    for (name, v) in [("beta", beta), ("d_omega", d_omega), ("d_p", d_p)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(ModelError::new(format!("bounds: {name} = {v} must be finite and >= 0")));
        }
    }
    let graph = Graph::new(n, communication)?;
    let pinning = &communication.pinning;
    validate_pinning(pinning, graph.n())?;
    let active = vec![true; graph.edges().len()];
    let l = graph.laplacian(&active);
    let lg = &l + pinning_matrix(pinning);
    let mut el: Vec<f64> = l.symmetric_eigenvalues().iter().copied().collect();
    el.sort_by(f64::total_cmp);
    let lambda_min_lg = lg.symmetric_eigenvalues().iter().copied().fold(f64::INFINITY, f64::min);
    let n = graph.n();
    let lambda_max_l = el[n - 1];
    // A single DG has no Fiedler value; power sharing is then trivial.
    let lambda_2_l = if n > 1 { el[1] } else { f64::NAN };
    let s = (1.0 + beta * beta).sqrt();
    Ok(Bounds {
        n,
        beta,
        d_omega,
        d_p,
        lambda_max_l,
        lambda_min_lg,
        lambda_2_l,
        eps_omega: lambda_max_l * d_omega / (lambda_min_lg * s),
        eps_p: if n > 1 { lambda_max_l * d_p / (lambda_2_l * s) } else { 0.0 },
    })
}

impl fmt::Display for Bounds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Theorem 1 and 2 bounds ({} DGs, beta = {})", self.n, self.beta)?;
        writeln!(f, "  lambda_max(L)     = {:.6}", self.lambda_max_l)?;
        writeln!(f, "  lambda_min(L + G) = {:.6}", self.lambda_min_lg)?;
        writeln!(f, "  lambda_2(L)       = {:.6}", self.lambda_2_l)?;
        writeln!(f, "  1/sqrt(1+beta^2)  = {:.6}", 1.0 / (1.0 + self.beta * self.beta).sqrt())?;
        writeln!(
            f,
            "  eps_w = lambda_max(L) D_w / (lambda_min(L+G) sqrt(1+beta^2)) = {:.6} rad/s  (D_w = {} rad/s)",
            self.eps_omega, self.d_omega
        )?;
        write!(
            f,
            "  eps_P = lambda_max(L) D_P / (lambda_2(L) sqrt(1+beta^2))     = {:.6} rad/s  (D_P = {} rad/s, on m_P P)",
            self.eps_p, self.d_p
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_ring_eigenvalues_and_bounds() {
        let c = crate::testing::reference_communication();
        let b = bounds(4, &c, 2.0, 1.0, 1.0).unwrap();
        // Ring of 4: L has eigenvalues 0, 2, 2, 4.
        assert!((b.lambda_max_l - 4.0).abs() < 1e-12 && (b.lambda_2_l - 2.0).abs() < 1e-12, "{b}");
        // L + G with g = (1,0,0,0): smallest root of the characteristic
        // polynomial, checked against the eigenvalues computed independently
        // (numpy: 0.18639350).
        assert!((b.lambda_min_lg - 0.186_393_5).abs() < 1e-7, "{b}");
        let s5 = 5f64.sqrt();
        assert!((b.eps_omega - 4.0 / (b.lambda_min_lg * s5)).abs() < 1e-12);
        assert!((b.eps_p - 4.0 / (2.0 * s5)).abs() < 1e-12);
        let text = b.to_string();
        assert!(text.contains("lambda_min(L + G) = 0.186393") && text.contains("eps_P"), "{text}");
        assert!(bounds(4, &c, -1.0, 1.0, 1.0).is_err());
        let mut c = c;
        c.pinning = vec![0.0; 4];
        assert!(bounds(4, &c, 1.0, 1.0, 1.0).unwrap_err().to_string().contains("no leader"));
    }
}
