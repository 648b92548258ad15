//! The integrators of the co-simulation step.
//!
//! Classical RK4 with fixed substeps: the phasor fidelity (fastest modes near
//! 1e2 rad/s) and the averaged dq fidelity's accuracy reference. The dq model
//! without a virtual node resistor has its fastest modes at a few 1e3 rad/s
//! (LC filter resonance near 3.8e3 rad/s, current loop near 7.8e3 rad/s),
//! inside RK4's stability region for substeps up to ~3e-4 s; the 5e-5 s
//! reference substep keeps h*|lambda| <= 0.4, where the method is also
//! accurate. Those modes are what ROS34PW2 below takes off the step size.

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

/// The Rosenbrock-W method ROS34PW2 (Rang and Angermann, BIT 45, 2005): four
/// stages, order 3 with an embedded order-2 solution for the error estimate,
/// L-stable, stiffly accurate, and of order 3 for ANY matrix in place of the
/// Jacobian (a W-method). That last property is what makes it cheap here: the
/// Jacobian is evaluated rarely (when a load scale changes, or when a step is
/// rejected with a Jacobian that has served JACOBIAN_MIN_AGE steps) and the stage matrix
/// W = I/(gamma h) - J is inverted once per step size and reused.
///
/// Step sizes are the macro step divided by powers of two, so the few sizes a
/// run uses keep their inverses cached from one macro step to the next.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(crate) struct RosW {
    /// The step size the error controller proposes next (s); 0 before the first step.
    h_next: f64,
    /// The step a macro step starts with (s): the new inputs of each macro
    /// step start a small fast transient, much like the last one, so the
    /// first accepted step of the previous macro step (doubled when its
    /// error was small) is a better first guess than h_next, which the
    /// decayed transient at the end of the last macro step inflates.
    h_first: f64,
    /// J (column-major), finite differences of f at the state of `age` = 0.
    jac: Vec<f64>,
    /// The load scales J was evaluated at (J changes a lot with them).
    jac_key: Vec<f64>,
    /// Accepted steps since J was evaluated.
    age: u64,
    pub(crate) counts: SolverCounts,
    /// Inverses of W for the step sizes in use, derived from J: rebuilt on
    /// demand. A product with the inverse is about 4 times faster than the
    /// LU solves at the reference's 70 states (0.47 against 2.0 us:
    /// vectorized, no dependency chain), and an inverse serves many steps.
    #[serde(skip)]
    w_inv: Vec<(f64, WInverse)>,
    /// How J's sparsity splits the states into independent blocks and a
    /// border (derived from J: rebuilt with it).
    #[serde(skip)]
    partition: Option<Partition>,
    #[serde(skip)]
    work: RosWork,
}

/// What the adaptive integrator did so far (the benches print it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SolverCounts {
    pub steps: u64,
    pub rejected: u64,
    pub jacobians: u64,
    /// Inversions of W (one per step size per Jacobian).
    pub inversions: u64,
}

#[derive(Debug, Clone, Default)]
struct RosWork {
    u: [Vec<f64>; 4],
    arg: Vec<f64>,
    fx: Vec<f64>,
    rhs: Vec<f64>,
    x1: Vec<f64>,
    apply: ApplyWork,
}

/// ROS34PW2 in the transformed variables u_i = sum_j gamma_ij k_j (Hairer and
/// Wanner, Solving ODEs II, IV.7 (7.25)), which need no product with J:
///   (I/(gamma h) - J) u_i = f(x + sum_j a_ij u_j) + sum_j (c_ij/h) u_j,
///   x1 = x + sum_j m_j u_j, error estimate sum_j (m_j - m_hat_j) u_j.
struct Tableau {
    gamma: f64,
    a: [[f64; 4]; 4],
    c: [[f64; 4]; 4],
    m: [f64; 4],
    e: [f64; 4],
}

fn tableau() -> &'static Tableau {
    static T: std::sync::OnceLock<Tableau> = std::sync::OnceLock::new();
    T.get_or_init(|| {
        let g = 4.358_665_215_084_59e-1;
        // alpha_ij, gamma_ij (diagonal gamma), b_i and the embedded b_hat_i.
        let alpha = [
            [0.0, 0.0, 0.0, 0.0],
            [8.717_330_430_169_18e-1, 0.0, 0.0, 0.0],
            [8.445_706_001_536_942e-1, -1.129_906_423_648_418e-1, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        let gam = [
            [g, 0.0, 0.0, 0.0],
            [-8.717_330_430_169_18e-1, g, 0.0, 0.0],
            [-9.033_805_701_304_408e-1, 5.418_067_238_809_533e-2, g, 0.0],
            [2.421_238_070_609_535e-1, -1.223_250_583_904_515, 5.452_602_553_351_021e-1, g],
        ];
        let b = [2.421_238_070_609_535e-1, -1.223_250_583_904_515, 1.545_260_255_335_102, g];
        let b_hat = [3.781_090_314_581_937e-1, -9.604_229_221_242_318e-2, 0.5, 2.179_332_607_542_295e-1];
        // Inverse of the lower-triangular Gamma, by forward substitution.
        let mut gi = [[0.0; 4]; 4];
        for col in 0..4 {
            for i in col..4 {
                let mut s = if i == col { 1.0 } else { 0.0 };
                for k in col..i {
                    s -= gam[i][k] * gi[k][col];
                }
                gi[i][col] = s / gam[i][i];
            }
        }
        let mut t = Tableau { gamma: g, a: [[0.0; 4]; 4], c: [[0.0; 4]; 4], m: [0.0; 4], e: [0.0; 4] };
        for i in 0..4 {
            for j in 0..4 {
                t.a[i][j] = (0..4).map(|k| alpha[i][k] * gi[k][j]).sum();
                t.c[i][j] = if i == j { 1.0 / g } else { 0.0 } - gi[i][j];
            }
            t.m[i] = (0..4).map(|k| b[k] * gi[k][i]).sum();
            t.e[i] = t.m[i] - (0..4).map(|k| b_hat[k] * gi[k][i]).sum::<f64>();
        }
        t
    })
}

/// The finest step: the macro step over 2^MAX_LEVEL.
const MAX_LEVEL: u32 = 40;
/// A rejected step renews J only if J has served this many steps: a W-method
/// keeps its order with any J, and most rejections are the controller trying
/// a larger step, which a fresher J would not change.
const JACOBIAN_MIN_AGE: u64 = 1000;
/// Step sizes whose inverse of W is kept.
const CACHED_SIZES: usize = 8;
/// Attempts (accepted or rejected steps) one macro step may take.
const MAX_ATTEMPTS: u64 = 10_000_000;

/// LU factors with partial pivoting of a column-major n x n matrix, in
/// place: L (unit diagonal) below, U on and above the diagonal.
#[derive(Debug, Clone)]
struct Lu {
    n: usize,
    a: Vec<f64>,
    perm: Vec<usize>,
}

impl Lu {
    /// Err(column) when a pivot is zero or not finite.
    fn factor(mut a: Vec<f64>, n: usize) -> Result<Lu, usize> {
        let mut perm: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let col = &a[k * n..(k + 1) * n];
            let p = (k..n).max_by(|&p, &q| col[p].abs().total_cmp(&col[q].abs())).unwrap_or(k);
            let pv = col[p];
            if pv == 0.0 || !pv.is_finite() {
                return Err(k);
            }
            if p != k {
                perm.swap(p, k);
                for j in 0..n {
                    a.swap(j * n + p, j * n + k);
                }
            }
            let inv_p = 1.0 / pv;
            for v in &mut a[k * n + k + 1..(k + 1) * n] {
                *v *= inv_p;
            }
            let (left, right) = a.split_at_mut((k + 1) * n);
            let lk = &left[k * n + k + 1..(k + 1) * n];
            for cj in right.chunks_exact_mut(n) {
                let u = cj[k];
                if u != 0.0 {
                    for (v, &l) in cj[k + 1..].iter_mut().zip(lk) {
                        *v -= l * u;
                    }
                }
            }
        }
        Ok(Lu { n, a, perm })
    }

    /// y = A^-1 b (column sweeps: contiguous, vectorized).
    fn solve(&self, b: &[f64], y: &mut [f64]) {
        let n = self.n;
        for (yi, &p) in y.iter_mut().zip(&self.perm) {
            *yi = b[p];
        }
        for k in 0..n {
            let v = y[k];
            if v != 0.0 {
                let col = &self.a[k * n + k + 1..(k + 1) * n];
                for (yi, &l) in y[k + 1..].iter_mut().zip(col) {
                    *yi -= l * v;
                }
            }
        }
        for k in (0..n).rev() {
            let col = &self.a[k * n..k * n + k + 1];
            y[k] /= col[k];
            let v = y[k];
            if v != 0.0 {
                for (yi, &u) in y[..k].iter_mut().zip(col) {
                    *yi -= u * v;
                }
            }
        }
    }
}

/// y += A v for a column-major A of y.len() rows and v.len() columns:
/// column sweeps (contiguous, each y[i] a sum in column order, so the AVX
/// and the baseline paths give the same bits). The products with W^-1 are
/// most of the adaptive integrator's time; the callers run them under
/// `with_avx`. No FMA, which would round differently.
#[inline(always)]
fn mat_vec_add(a: &[f64], v: &[f64], y: &mut [f64]) {
    let n = y.len();
    debug_assert_eq!(a.len(), n * v.len());
    // Four columns per sweep of y (a quarter of the loads and stores of y),
    // added in column order as one column per sweep would.
    let mut cols = a.chunks_exact(4 * n);
    let mut vs = v.chunks_exact(4);
    for (block, vj) in (&mut cols).zip(&mut vs) {
        let (c0, rest) = block.split_at(n);
        let (c1, rest) = rest.split_at(n);
        let (c2, c3) = rest.split_at(n);
        let (v0, v1, v2, v3) = (vj[0], vj[1], vj[2], vj[3]);
        for i in 0..n {
            y[i] = y[i] + c0[i] * v0 + c1[i] * v1 + c2[i] * v2 + c3[i] * v3;
        }
    }
    for (col, &vj) in cols.remainder().chunks_exact(n).zip(vs.remainder()) {
        for (y, &aij) in y.iter_mut().zip(col) {
            *y += aij * vj;
        }
    }
}

/// Runs `f` compiled for AVX when the CPU has it (checked at run time: the
/// FMU binaries target baseline x86-64): four lanes instead of two.
#[inline(always)]
fn with_avx<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        #[target_feature(enable = "avx")]
        unsafe fn avx<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: the CPU has AVX, checked on the line above.
        return unsafe { avx(f) };
    }
    f()
}

/// The dense inverse of a column-major n x n matrix, or Err(column) where
/// it is singular.
fn invert(a: Vec<f64>, n: usize) -> Result<Vec<f64>, usize> {
    let lu = Lu::factor(a, n)?;
    let mut inv = vec![0.0; n * n];
    let mut e = vec![0.0; n];
    for (j, col) in inv.chunks_exact_mut(n).enumerate() {
        e[j] = 1.0;
        lu.solve(&e, col);
        e[j] = 0.0;
    }
    Ok(inv)
}

/// Independent blocks of states and a border: with W ordered as
/// [A B; C D] (blocks first), A is block diagonal (no state of a block
/// appears in another block's derivative) and B, C hold what the blocks and
/// the border read of each other. On the dq plant the blocks are the DGs'
/// controller and filter states and the border the branch currents (which
/// every DG voltage reaches through the bus voltages) plus DG1's filtered P
/// (the common frame's frequency, which every DG angle reads). The states
/// keep their order: a block is a range of it, with holes where a state
/// moved to the border, so that the product needs no permutation.
#[derive(Debug, Clone)]
struct Partition {
    /// The blocks' ranges, consecutive from state 0.
    size: usize,
    count: usize,
    /// inner[s]: state s stays in its block (else it is in the border).
    inner: Vec<bool>,
    /// Linear invariants of f over border states (see `Structure`).
    invariants: Vec<Vec<(usize, f64)>>,
}

/// What a model tells the integrator about its states.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Structure<'a> {
    /// (size, count): leading blocks of states that the model expects to be
    /// coupled only through the rest (checked on J; see `Partition::of`).
    pub(crate) blocks: (usize, usize),
    /// Linear invariants of f: each a list of (state, coefficient) whose sum
    /// of coefficient * f_state is 0 at every x (to round-off), such as
    /// Kirchhoff's current law at a bus without a shunt element. Then
    /// K J = 0 and K W^-1 v = 0 for every v with K v = 0, so that W^-1
    /// needs to be applied on the independent states only (see
    /// `Bordered::of`).
    pub(crate) invariants: &'a [Vec<(usize, f64)>],
}

impl Partition {
    /// From J (column-major n x n) and the blocks the model proposes
    /// (`count` blocks of `size` states from state 0): a proposed state
    /// stays in its block unless the derivative of another block's state
    /// reads it (moved to the border, all such reads are of the border,
    /// which A does not hold). Exact zeros are what counts: f does not read
    /// the other block's states, so the differences are 0 to the bit.
    fn of(jac: &[f64], n: usize, size: usize, count: usize) -> Partition {
        let count = n.checked_div(size).map_or(0, |fit| count.min(fit));
        let block_of = |s: usize| if s < size * count { Some(s / size) } else { None };
        let read_elsewhere = |s: usize| {
            let b = block_of(s);
            (0..n).any(|r| block_of(r).is_some() && block_of(r) != b && jac[s * n + r] != 0.0)
        };
        let inner = (0..n).map(|s| block_of(s).is_some() && !read_elsewhere(s)).collect();
        Partition { size, count, inner, invariants: Vec::new() }
    }

    fn with_invariants(mut self, invariants: &[Vec<(usize, f64)>]) -> Partition {
        self.invariants = invariants.to_vec();
        self
    }

    /// Every state in the border: W^-1 dense.
    #[cfg(test)]
    fn none(n: usize) -> Partition {
        Partition { size: 0, count: 0, inner: vec![false; n], invariants: Vec::new() }
    }
}

/// W^-1 for one step size, in the form whose product is cheaper.
#[derive(Debug, Clone)]
enum WInverse {
    /// Column-major n x n.
    Dense(Vec<f64>),
    /// By blocks: y = W^-1 v is
    ///   z = A^-1 v_a, y_b = S^-1 (v_b - C z), y_a = z - (A^-1 B) y_b,
    /// with the Schur complement S = D - C A^-1 B. The same W inverted in
    /// another order: rounding aside, the same W-method. On the reference
    /// system some 2000 products in place of 4900.
    Bordered(Bordered),
}

#[derive(Debug, Clone)]
struct Bordered {
    /// (first state, A_k^-1) of each block: size x size column-major, the
    /// rows and columns of the block's border states zero.
    a_inv: Vec<(usize, Vec<f64>)>,
    size: usize,
    /// The border's states, in the order of S.
    border: Vec<usize>,
    /// -C restricted to its nonzero columns (a border's length each), and
    /// which block states they are.
    minus_c: Vec<f64>,
    c_cols: Vec<usize>,
    /// -(A^-1 B) by blocks: for each block, its rows of the columns of B
    /// that reach it (size x cols column-major) and which border positions
    /// those columns are. A^-1 is block diagonal, so a border state that
    /// one block reads (a DG's feeder current) costs that block's rows only.
    minus_a_inv_b: Vec<(Vec<f64>, Vec<usize>)>,
    /// S^-1, column-major.
    s_inv: Vec<f64>,
    /// The border states that the invariants determine, each from the
    /// independent border states.
    dependent: Vec<Dependent>,
}

/// A border state that the invariants determine: (state, [(independent
/// state, coefficient)]).
type Dependent = (usize, Vec<(usize, f64)>);

/// The invariants solved for some border states: Gauss-Jordan elimination
/// of K (rows over the border), each pivot in a column that no block reads
/// (so that B, the blocks' reads of the border, keeps its columns), the
/// largest there. None when an invariant reaches a block state or the
/// unread columns do not have the invariants' rank.
fn eliminate(invariants: &[Vec<(usize, f64)>], border: &[usize], unread: &[bool]) -> Option<Vec<Dependent>> {
    let nb = border.len();
    let position = |s: usize| border.iter().position(|&b| b == s);
    let mut k = vec![vec![0.0; nb]; invariants.len()];
    for (row, inv) in k.iter_mut().zip(invariants) {
        for &(s, c) in inv {
            row[position(s)?] += c;
        }
    }
    let mut pivots: Vec<usize> = Vec::with_capacity(k.len());
    for i in 0..k.len() {
        let scale = k[i].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let p = (0..nb)
            .filter(|&c| unread[c] && !pivots.contains(&c))
            .max_by(|&a, &b| k[i][a].abs().total_cmp(&k[i][b].abs()))?;
        if !(k[i][p].abs() > 1e-12 * scale) {
            return None;
        }
        let d = k[i][p];
        k[i].iter_mut().for_each(|v| *v /= d);
        let pivot_row = k[i].clone();
        for (r, row) in k.iter_mut().enumerate() {
            let f = row[p];
            if r != i && f != 0.0 {
                row.iter_mut().zip(&pivot_row).for_each(|(v, q)| *v -= f * q);
                row[p] = 0.0;
            }
        }
        pivots.push(p);
    }
    // Row i: x_p + sum over the other columns = 0 (the other pivots' are 0).
    Some(
        pivots
            .iter()
            .zip(&k)
            .map(|(&p, row)| {
                let terms = (0..nb).filter(|&c| row[c] != 0.0 && !pivots.contains(&c)).map(|c| (border[c], -row[c]));
                (border[p], terms.collect())
            })
            .collect(),
    )
}

/// Scratch of the bordered product.
#[derive(Debug, Clone, Default)]
struct ApplyWork {
    v: Vec<f64>,
    y: Vec<f64>,
    gather: Vec<f64>,
}

impl WInverse {
    /// W^-1 of W (column-major n x n, consumed): by blocks when the
    /// partition makes the product cheaper, else dense (also when a block
    /// or the Schur complement is singular but W need not be: the dense LU
    /// pivots over all of W). Err(column) where W is singular.
    fn of(w: Vec<f64>, n: usize, part: &Partition) -> Result<WInverse, usize> {
        match Bordered::of(&w, n, part) {
            Some(b) => Ok(WInverse::Bordered(b)),
            None => invert(w, n).map(WInverse::Dense),
        }
    }

    /// y = W^-1 v.
    fn apply(&self, v: &[f64], y: &mut [f64], work: &mut ApplyWork) {
        with_avx(
            #[inline(always)]
            || {
                y.iter_mut().for_each(|y| *y = 0.0);
                match self {
                    WInverse::Dense(a) => mat_vec_add(a, v, y),
                    WInverse::Bordered(b) => b.apply(v, y, work),
                }
            },
        )
    }
}

impl Bordered {
    /// W^-1 by blocks, or None where it does not pay (more products than
    /// the dense n^2) or a block or S is singular.
    fn of(w: &[f64], n: usize, part: &Partition) -> Option<Bordered> {
        let (size, count) = (part.size, part.count);
        let span = size * count;
        let at = |r: usize, c: usize| w[c * n + r];
        let border: Vec<usize> = (0..n).filter(|&s| !part.inner[s]).collect();
        let inner: Vec<usize> = (0..span).filter(|&s| part.inner[s]).collect();
        let read_by_blocks = |s: usize| inner.iter().any(|&r| at(r, s) != 0.0);
        // With invariants, W is applied to the independent border states
        // and the dependent ones follow: rows of the dependent states
        // dropped, their columns folded into the others' (D' = E D T).
        let dependent = if part.invariants.is_empty() {
            Vec::new()
        } else {
            let unread: Vec<bool> = border.iter().map(|&b| !read_by_blocks(b)).collect();
            eliminate(&part.invariants, &border, &unread).unwrap_or_default()
        };
        let border: Vec<usize> = border.into_iter().filter(|s| !dependent.iter().any(|(d, _)| d == s)).collect();
        let nb = border.len();
        // W' (r, c) for a border column c: its own column and the dependent
        // states' that it determines.
        let mut folded: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        for (d, terms) in &dependent {
            for &(c, t) in terms {
                folded[c].push((*d, t));
            }
        }
        let at_folded = |r: usize, c: usize| folded[c].iter().fold(at(r, c), |sum, &(d, t)| sum + at(r, d) * t);
        let b_cols: Vec<usize> = (0..nb).filter(|&j| read_by_blocks(border[j])).collect();
        let c_cols: Vec<usize> = inner.iter().copied().filter(|&c| border.iter().any(|&r| at(r, c) != 0.0)).collect();
        // The border positions each block reads.
        let reads: Vec<Vec<usize>> = (0..count)
            .map(|k| {
                let rows: Vec<usize> = (k * size..(k + 1) * size).filter(|&r| part.inner[r]).collect();
                b_cols.iter().copied().filter(|&j| rows.iter().any(|&r| at(r, border[j]) != 0.0)).collect()
            })
            .collect();
        let a_inv_b_cost: usize = reads.iter().map(|c| size * c.len()).sum();
        let dependent_cost: usize = dependent.iter().map(|(_, t)| t.len()).sum();
        let bordered_cost = count * size * size + nb * (c_cols.len() + nb) + a_inv_b_cost + 3 * nb + dependent_cost;
        if inner.is_empty() || bordered_cost >= n * n {
            return None;
        }
        // A_k^-1 on the block's inner states, spread to size x size.
        let mut a_inv = Vec::with_capacity(count);
        for k in 0..count {
            let first = k * size;
            let states: Vec<usize> = (first..first + size).filter(|&s| part.inner[s]).collect();
            let m = states.len();
            let block: Vec<f64> = (0..m * m).map(|q| at(states[q % m], states[q / m])).collect();
            let inv = invert(block, m).ok()?;
            let mut spread = vec![0.0; size * size];
            for (j, &c) in states.iter().enumerate() {
                for (i, &r) in states.iter().enumerate() {
                    spread[(c - first) * size + (r - first)] = inv[j * m + i];
                }
            }
            a_inv.push((first, spread));
        }
        // A^-1 B on B's nonzero columns, over the blocks' range.
        let mut a_inv_b = vec![0.0; span * b_cols.len()];
        for (j, &b) in b_cols.iter().enumerate() {
            let col = &mut a_inv_b[j * span..(j + 1) * span];
            for (first, inv) in &a_inv {
                let rows = *first..first + size;
                let b_col: Vec<f64> =
                    rows.clone().map(|r| if part.inner[r] { at(r, border[b]) } else { 0.0 }).collect();
                mat_vec_add(inv, &b_col, &mut col[rows]);
            }
        }
        // S = D - C A^-1 B, inverted.
        let minus_c: Vec<f64> = c_cols.iter().flat_map(|&c| border.iter().map(move |&r| -at(r, c))).collect();
        let mut s: Vec<f64> = (0..nb * nb).map(|q| at_folded(border[q % nb], border[q / nb])).collect();
        for (j, &b) in b_cols.iter().enumerate() {
            let gathered: Vec<f64> = c_cols.iter().map(|&c| a_inv_b[j * span + c]).collect();
            mat_vec_add(&minus_c, &gathered, &mut s[b * nb..(b + 1) * nb]);
        }
        let s_inv = invert(s, nb).ok()?;
        // A^-1 B is zero in the rows of a block that does not read the
        // column (A^-1 is block diagonal): keep each block's own columns.
        let minus_a_inv_b = reads
            .into_iter()
            .enumerate()
            .map(|(k, cols)| {
                let sub: Vec<f64> = cols
                    .iter()
                    .flat_map(|&b| {
                        let j = b_cols.iter().position(|&c| c == b).expect("a column of B");
                        a_inv_b[j * span + k * size..j * span + (k + 1) * size].iter().map(|v| -v)
                    })
                    .collect();
                (sub, cols)
            })
            .collect();
        Some(Bordered { a_inv, size, border, minus_c, c_cols, minus_a_inv_b, s_inv, dependent })
    }

    /// y = W^-1 v, y zero on entry.
    #[inline(always)]
    fn apply(&self, v: &[f64], y: &mut [f64], work: &mut ApplyWork) {
        let size = self.size;
        let ApplyWork { v: vb, y: yb, gather } = work;
        // z = A^-1 v_a, block by block, in y (0 at the border states: their
        // rows of A^-1 are zero).
        for (first, inv) in &self.a_inv {
            mat_vec_add(inv, &v[*first..first + size], &mut y[*first..first + size]);
        }
        // v_b - C z, then y_b = S^-1 (v_b - C z). The scratch keeps its
        // lengths from one product to the next (no clear and refill).
        let nb = self.border.len();
        vb.resize(nb, 0.0);
        yb.resize(nb, 0.0);
        gather.resize(self.c_cols.len().max(size), 0.0);
        for (d, &s) in vb.iter_mut().zip(&self.border) {
            *d = v[s];
        }
        let c_gather = &mut gather[..self.c_cols.len()];
        for (g, &c) in c_gather.iter_mut().zip(&self.c_cols) {
            *g = y[c];
        }
        mat_vec_add(&self.minus_c, c_gather, vb);
        yb.iter_mut().for_each(|y| *y = 0.0);
        mat_vec_add(&self.s_inv, vb, yb);
        // y_a = z - (A^-1 B) y_b block by block (each y a sum in the
        // order of the border as before: only exact zeros are skipped),
        // then the border's values.
        for (k, (sub, cols)) in self.minus_a_inv_b.iter().enumerate() {
            let b_gather = &mut gather[..cols.len()];
            for (g, &b) in b_gather.iter_mut().zip(cols) {
                *g = yb[b];
            }
            mat_vec_add(sub, b_gather, &mut y[k * size..(k + 1) * size]);
        }
        for (&s, &yi) in self.border.iter().zip(yb.iter()) {
            y[s] = yi;
        }
        for (d, terms) in &self.dependent {
            y[*d] = terms.iter().fold(0.0, |sum, &(c, t)| sum + t * y[c]);
        }
    }
}

/// y += a u, under AVX when the CPU has it.
fn axpy(a: f64, u: &[f64], y: &mut [f64]) {
    with_avx(
        #[inline(always)]
        || {
            for (y, u) in y.iter_mut().zip(u) {
                *y += a * u;
            }
        },
    )
}

/// x1 = x + sum_j m_j u_j, and the error estimate sum_j e_j u_j over its
/// tolerance in the max norm. The ratios go through `ratio` and a lane-wise
/// maximum so that the loop vectorizes (a running f64::max is one scalar
/// dependency chain with a division per state). A NaN ratio is skipped
/// here as f64::max would; a NaN state shows in x1, which the caller checks.
fn solution_and_error(
    t: &Tableau,
    u: &[Vec<f64>; 4],
    x: &[f64],
    scale: &[f64],
    rtol: f64,
    x1: &mut [f64],
    ratio: &mut [f64],
) -> f64 {
    with_avx(
        #[inline(always)]
        || {
            let n = x.len();
            let (u0, u1, u2, u3) = (&u[0][..n], &u[1][..n], &u[2][..n], &u[3][..n]);
            let (x1, ratio, scale) = (&mut x1[..n], &mut ratio[..n], &scale[..n]);
            for i in 0..n {
                let dx = 0.0 + t.m[0] * u0[i] + t.m[1] * u1[i] + t.m[2] * u2[i] + t.m[3] * u3[i];
                let e = 0.0 + t.e[0] * u0[i] + t.e[1] * u1[i] + t.e[2] * u2[i] + t.e[3] * u3[i];
                x1[i] = x[i] + dx;
                let tol = rtol * scale[i].max(x[i].abs()).max(x1[i].abs());
                ratio[i] = e.abs() / tol;
            }
            let mut lanes = [0.0f64; 4];
            let mut chunks = ratio.chunks_exact(4);
            for c in &mut chunks {
                for (m, &r) in lanes.iter_mut().zip(c) {
                    *m = if r > *m { r } else { *m };
                }
            }
            chunks.remainder().iter().chain(&lanes).fold(0.0, |m: f64, &r| m.max(r))
        },
    )
}

impl RosW {
    /// J by forward differences of f at x; perturbations sqrt(eps) times
    /// max(|x_j|, scale_j).
    fn evaluate_jacobian<F>(&mut self, x: &[f64], scale: &[f64], key: &[f64], f: &mut F)
    where
        F: FnMut(&[f64], &mut [f64]),
    {
        let n = x.len();
        let w = &mut self.work;
        w.fx.resize(n, 0.0);
        w.rhs.resize(n, 0.0);
        w.arg.clear();
        w.arg.extend_from_slice(x);
        f(x, &mut w.fx);
        self.jac.resize(n * n, 0.0);
        for j in 0..n {
            let d = f64::EPSILON.sqrt() * x[j].abs().max(scale[j]);
            w.arg[j] = x[j] + d;
            let d = w.arg[j] - x[j];
            f(&w.arg, &mut w.rhs);
            w.arg[j] = x[j];
            for (jij, (fp, f0)) in self.jac[j * n..(j + 1) * n].iter_mut().zip(w.rhs.iter().zip(&w.fx)) {
                *jij = (fp - f0) / d;
            }
        }
        self.jac_key.clear();
        self.jac_key.extend_from_slice(key);
        self.age = 0;
        self.w_inv.clear();
        self.partition = None;
        self.counts.jacobians += 1;
    }

    /// The cached inverse of W for step hs, made if missing, by the
    /// model's `structure`.
    fn w_inverse(&mut self, hs: f64, n: usize, structure: Structure<'_>) -> Result<usize, ModelError> {
        if let Some(k) = self.w_inv.iter().position(|(h, _)| *h == hs) {
            return Ok(k);
        }
        let (size, count) = structure.blocks;
        let part = self
            .partition
            .get_or_insert_with(|| Partition::of(&self.jac, n, size, count).with_invariants(structure.invariants));
        let diag = 1.0 / (tableau().gamma * hs);
        let mut w: Vec<f64> = self.jac.iter().map(|j| -j).collect();
        for i in 0..n {
            w[i * n + i] += diag;
        }
        let inv = WInverse::of(w, n, part).map_err(|c| {
            ModelError::new(format!(
                "plant: the Rosenbrock matrix I/(gamma h) - J is singular (column {}, h = {hs} s)",
                c + 1
            ))
        })?;
        self.counts.inversions += 1;
        if self.w_inv.len() == CACHED_SIZES {
            self.w_inv.remove(0);
        }
        self.w_inv.push((hs, inv));
        Ok(self.w_inv.len() - 1)
    }

    /// Advance x by h with error control: the error estimate of every
    /// accepted step is at most rtol times max(|x_i|, scale_i) in each
    /// component. `key` are the inputs whose change makes J worth
    /// re-evaluating at once (the load scales). `structure`: what the model
    /// knows of its states' coupling and invariants.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn advance<F>(
        &mut self,
        x: &mut [f64],
        h: f64,
        rtol: f64,
        scale: &[f64],
        key: &[f64],
        structure: Structure<'_>,
        mut f: F,
    ) -> Result<(), ModelError>
    where
        F: FnMut(&[f64], &mut [f64]),
    {
        let n = x.len();
        if self.jac.len() != n * n || self.jac_key != key {
            self.evaluate_jacobian(x, scale, key, &mut f);
        }
        {
            let w = &mut self.work;
            for u in w.u.iter_mut() {
                u.resize(n, 0.0);
            }
            for v in [&mut w.arg, &mut w.fx, &mut w.rhs, &mut w.x1] {
                v.resize(n, 0.0);
            }
        }
        let t = tableau();
        // Position in the macro step in units of h / 2^MAX_LEVEL.
        let end: u64 = 1 << MAX_LEVEL;
        let mut pos: u64 = 0;
        let guess = if self.h_first > 0.0 { self.h_first } else { self.h_next };
        let mut level: u32 =
            if guess > 0.0 && guess < h { ((h / guess).log2().ceil() as u32).min(MAX_LEVEL) } else { 0 };
        let mut first = true;
        let mut attempts = 0u64;
        while pos < end {
            attempts += 1;
            if attempts > MAX_ATTEMPTS {
                return Err(ModelError::new(format!(
                    "plant: a step of h = {h:?} s took more than {MAX_ATTEMPTS} Rosenbrock steps: take shorter \
                     communication steps"
                )));
            }
            let hs = h * 0.5f64.powi(level as i32);
            let k = self.w_inverse(hs, n, structure)?;
            let w_inv = &self.w_inv[k].1;
            let w = &mut self.work;
            for i in 0..4 {
                w.arg.copy_from_slice(x);
                for j in 0..i {
                    let a = t.a[i][j];
                    if a != 0.0 {
                        axpy(a, &w.u[j], &mut w.arg);
                    }
                }
                f(&w.arg, &mut w.fx);
                for j in 0..i {
                    axpy(t.c[i][j] / hs, &w.u[j], &mut w.fx);
                }
                let (_, rest) = w.u.split_at_mut(i);
                w_inv.apply(&w.fx, &mut rest[0], &mut w.apply);
            }
            let mut err = solution_and_error(t, &w.u, x, scale, rtol, &mut w.x1, &mut w.rhs);
            if !err.is_finite() || w.x1.iter().any(|v| !v.is_finite()) {
                err = f64::INFINITY;
            }
            // Third-order method, second-order estimate: err ~ h^3.
            // Below 0.011 the factor is at its clamp: 0.9 * 0.011^(-1/3) =
            // 4.05. Most steps of a macro step this short are there, and
            // pow was 2 % of the plant's step.
            let factor = if err < 0.011 { 4.0 } else { (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 4.0) };
            let units = 1u64 << (MAX_LEVEL - level);
            if err <= 1.0 {
                x.copy_from_slice(&w.x1);
                pos += units;
                self.age += 1;
                self.counts.steps += 1;
                self.h_next = hs * factor;
                if first {
                    self.h_first = if factor >= 1.26 { 2.0 * hs } else { hs };
                    first = false;
                }
                // Sizes come in powers of two: grow when the estimate
                // allows twice the step; an accepted error <= 1 keeps the
                // size (a halving would waste steps in a decaying transient).
                if factor >= 2.0 && level > 0 && pos.is_multiple_of(2 * units) {
                    level -= 1;
                }
            } else {
                self.counts.rejected += 1;
                if self.age >= JACOBIAN_MIN_AGE {
                    // A J from an earlier state may be what fails: renew it first.
                    self.evaluate_jacobian(x, scale, key, &mut f);
                } else {
                    level += ((1.0 / factor).log2().ceil() as u32).max(1);
                }
                self.h_next = hs * factor;
            }
            if level > MAX_LEVEL {
                return Err(ModelError::new(format!(
                    "plant: the Rosenbrock step fell below h / 2^{MAX_LEVEL} (h = {h:?} s): the integration fails \
                     to meet solver.rtol_dq"
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A J shaped like the dq plant's on the reference system: 4 blocks of
    /// 11 states coupled through a border of 26; the border reads 3 states
    /// of each block, each block 2 of the border; and state 1 (block 0) is
    /// read by the first state of every other block (it must move to the
    /// border, as DG1's filtered P does).
    fn dq_like_jacobian() -> (Vec<f64>, usize, usize, usize) {
        let (size, count, n) = (11, 4, 70);
        let mut seed = 12345u64;
        let mut rand = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let block_of = |s: usize| if s < size * count { Some(s / size) } else { None };
        let mut jac = vec![0.0; n * n];
        for c in 0..n {
            for r in 0..n {
                let coupled = match (block_of(r), block_of(c)) {
                    (Some(br), Some(bc)) => br == bc || (c == 1 && r % size == 0),
                    (None, Some(_)) => c % size == 0 || c % size >= size - 2,
                    (Some(br), None) => (c - size * count) / 2 == br,
                    (None, None) => true,
                };
                if coupled {
                    jac[c * n + r] = rand();
                }
            }
        }
        (jac, n, size, count)
    }

    /// W^-1 by blocks is the dense inverse of the same W.
    #[test]
    fn bordered_inverse_is_the_inverse() {
        let (jac, n, size, count) = dq_like_jacobian();
        let part = Partition::of(&jac, n, size, count);
        let moved: Vec<usize> = (0..size * count).filter(|&s| !part.inner[s]).collect();
        assert_eq!(moved, vec![1], "state 1 moves to the border, no other");
        let w: Vec<f64> = (0..n * n).map(|k| if k % (n + 1) == 0 { 3.0 } else { 0.0 } - jac[k]).collect();
        let all_border = Partition::none(n);
        let dense = WInverse::of(w.clone(), n, &all_border).unwrap();
        let bordered = WInverse::of(w.clone(), n, &part).unwrap();
        assert!(matches!(bordered, WInverse::Bordered(_)) && matches!(dense, WInverse::Dense(_)));
        let v: Vec<f64> = (0..n).map(|k| (k as f64 * 0.37).sin()).collect();
        let (mut y_dense, mut y_blocks) = (vec![0.0; n], vec![0.0; n]);
        let mut work = ApplyWork::default();
        dense.apply(&v, &mut y_dense, &mut work);
        bordered.apply(&v, &mut y_blocks, &mut work);
        let largest = y_dense.iter().fold(0.0f64, |m, y| m.max(y.abs()));
        for (a, b) in y_dense.iter().zip(&y_blocks) {
            assert!((a - b).abs() <= 1e-12 * largest, "{a} against {b}");
        }
        // And W y = v.
        for r in 0..n {
            let wy: f64 = (0..n).map(|c| w[c * n + r] * y_blocks[c]).sum();
            assert!((wy - v[r]).abs() <= 1e-12 * largest, "row {r}: {wy} against {}", v[r]);
        }
    }

    /// Invariants K f = 0 over border states (as KCL over branch
    /// currents): W^-1 solved for the independent border states and the
    /// dependent ones derived is W^-1 on every v with K v = 0, and the
    /// border shrinks by one state per invariant. An invariant that
    /// reaches a block state is not used (W^-1 by blocks as without it).
    #[test]
    fn invariants_shrink_the_border_and_keep_the_inverse() {
        let (mut jac, n, size, count) = dq_like_jacobian();
        // Blocks read states 44..52 of the border; the rest are unread.
        let invariants: Vec<Vec<(usize, f64)>> = vec![
            vec![(44, -1.0), (52, 1.0), (60, 1.0)],
            vec![(45, -1.0), (53, 1.0), (61, 1.0)],
            vec![(47, 1.0), (55, -1.0), (57, 2.0), (63, 0.5)],
        ];
        // K J = 0: each invariant's last row is the combination of the others.
        for inv in &invariants {
            let (&(last, c_last), rest) = inv.split_last().unwrap();
            for col in 0..n {
                let sum: f64 = rest.iter().map(|&(s, c)| c * jac[col * n + s]).sum();
                jac[col * n + last] = -sum / c_last;
            }
        }
        let w: Vec<f64> = (0..n * n).map(|k| if k % (n + 1) == 0 { 3.0 } else { 0.0 } - jac[k]).collect();
        let mut v: Vec<f64> = (0..n).map(|k| (k as f64 * 0.37).sin()).collect();
        for inv in &invariants {
            let (&(last, c_last), rest) = inv.split_last().unwrap();
            v[last] = -rest.iter().map(|&(s, c)| c * v[s]).sum::<f64>() / c_last;
        }
        let dense = WInverse::of(w.clone(), n, &Partition::none(n)).unwrap();
        let mut work = ApplyWork::default();
        let mut y_dense = vec![0.0; n];
        dense.apply(&v, &mut y_dense, &mut work);
        let largest = y_dense.iter().fold(0.0f64, |m, y| m.max(y.abs()));
        let plain = Partition::of(&jac, n, size, count);
        let border_of = |inv: &WInverse| match inv {
            WInverse::Bordered(b) => (b.border.len(), b.dependent.len()),
            WInverse::Dense(_) => panic!("by blocks expected"),
        };
        let reaching_a_block = vec![vec![(3, 1.0), (60, 1.0)]];
        for (invs, expect) in [(&invariants, (27 - 3, 3)), (&reaching_a_block, (27, 0))] {
            let reduced = WInverse::of(w.clone(), n, &plain.clone().with_invariants(invs)).unwrap();
            assert_eq!(border_of(&reduced), expect);
            let mut y = vec![0.0; n];
            reduced.apply(&v, &mut y, &mut work);
            for (a, b) in y_dense.iter().zip(&y) {
                assert!((a - b).abs() <= 1e-12 * largest, "{a} against {b}");
            }
        }
        // Unread columns of too small a rank: the invariant is not used.
        let unsolvable = vec![vec![(44, 1.0), (46, 1.0)]];
        let reduced = WInverse::of(w, n, &plain.with_invariants(&unsolvable)).unwrap();
        assert_eq!(border_of(&reduced), (27, 0));
    }

    /// Not a test: how long one product takes, dense and by blocks
    /// (`cargo test --release -p mgfmu-plant w_inverse_product_time -- --ignored --nocapture`).
    #[test]
    #[ignore]
    fn w_inverse_product_time() {
        let (jac, n, size, count) = dq_like_jacobian();
        let part = Partition::of(&jac, n, size, count);
        let w: Vec<f64> = (0..n * n).map(|k| if k % (n + 1) == 0 { 3.0 } else { 0.0 } - jac[k]).collect();
        let all_border = Partition::none(n);
        let v: Vec<f64> = (0..n).map(|k| (k as f64 * 0.37).sin()).collect();
        let (mut y, mut work) = (vec![0.0; n], ApplyWork::default());
        for (name, p) in [("dense", &all_border), ("by blocks", &part)] {
            let inv = WInverse::of(w.clone(), n, p).unwrap();
            let reps = 100_000;
            let best = (0..5)
                .map(|_| {
                    let t = std::time::Instant::now();
                    for _ in 0..reps {
                        inv.apply(std::hint::black_box(&v), &mut y, &mut work);
                    }
                    t.elapsed().as_secs_f64() / reps as f64 * 1e9
                })
                .fold(f64::INFINITY, f64::min);
            eprintln!("{name}: {best:.0} ns per product");
        }
    }
}
