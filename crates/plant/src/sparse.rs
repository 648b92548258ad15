//! A small sparse LDL^T solver for complex symmetric (not Hermitian)
//! matrices, enough for network admittance and inductance matrices.
//!
//! Why no pivoting: every matrix the plant factors is Y = G + jB with G
//! symmetric positive definite (branch conductances of a connected network
//! with at least one path to a source or ground), or a real SPD inductance
//! Laplacian. A complex symmetric matrix whose real part is positive
//! definite has an LDL^T factorisation without pivoting whose growth is
//! bounded (Higham, "Factorizing complex symmetric matrices with positive
//! definite real and imaginary parts", Math. Comp. 1998, for the related
//! case; for Re(Y) > 0 every pivot has positive real part, so none is zero).
//!
//! Why minimum degree: distribution networks are trees or near-trees, for
//! which eliminating leaves first gives no fill at all, so the factor has
//! as many entries as the matrix and a solve costs O(buses).
//! The structure is analysed once; refactoring after a frequency or load
//! change is numeric only.

use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A complex number (peak phasor, admittance, ...).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(crate) struct C64 {
    pub(crate) re: f64,
    pub(crate) im: f64,
}

impl C64 {
    pub(crate) const ZERO: C64 = C64 { re: 0.0, im: 0.0 };
    pub(crate) const fn new(re: f64, im: f64) -> C64 {
        C64 { re, im }
    }
    pub(crate) fn from_polar(r: f64, theta: f64) -> C64 {
        C64::new(r * theta.cos(), r * theta.sin())
    }
    pub(crate) fn conj(self) -> C64 {
        C64::new(self.re, -self.im)
    }
    pub(crate) fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    pub(crate) fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    pub(crate) fn inv(self) -> C64 {
        let d = self.norm_sqr();
        C64::new(self.re / d, -self.im / d)
    }
    pub(crate) fn scale(self, s: f64) -> C64 {
        C64::new(self.re * s, self.im * s)
    }
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

impl Add for C64 {
    type Output = C64;
    fn add(self, o: C64) -> C64 {
        C64::new(self.re + o.re, self.im + o.im)
    }
}
impl Sub for C64 {
    type Output = C64;
    fn sub(self, o: C64) -> C64 {
        C64::new(self.re - o.re, self.im - o.im)
    }
}
impl Mul for C64 {
    type Output = C64;
    fn mul(self, o: C64) -> C64 {
        C64::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}
impl Div for C64 {
    type Output = C64;
    #[allow(clippy::suspicious_arithmetic_impl, reason = "a / b is a times the reciprocal of b")]
    fn div(self, o: C64) -> C64 {
        self * o.inv()
    }
}
impl Neg for C64 {
    type Output = C64;
    fn neg(self) -> C64 {
        C64::new(-self.re, -self.im)
    }
}
impl AddAssign for C64 {
    fn add_assign(&mut self, o: C64) {
        self.re += o.re;
        self.im += o.im;
    }
}
impl SubAssign for C64 {
    fn sub_assign(&mut self, o: C64) {
        self.re -= o.re;
        self.im -= o.im;
    }
}

/// The pattern of a symmetric n x n matrix and its LDL^T factor in a
/// fill-reducing order, with room for the numeric values.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Ldl {
    n: usize,
    /// perm[k] = original index eliminated k-th; inv[i] = position of i.
    perm: Vec<usize>,
    inv: Vec<usize>,
    /// Upper triangle (row <= col) of the permuted matrix, by column:
    /// column k holds rows a_row[a_ptr[k]..a_ptr[k+1]].
    a_ptr: Vec<usize>,
    a_row: Vec<usize>,
    /// Where each stamp (original i, j) lands in `a_val`.
    /// Sorted (i, j) with i <= j, and the index in `a_val` of that pair
    /// (a sorted vector rather than a map so the state serializes to JSON).
    entry_of: Vec<((usize, usize), usize)>,
    a_val: Vec<C64>,
    parent: Vec<usize>,
    l_ptr: Vec<usize>,
    l_row: Vec<usize>,
    l_val: Vec<C64>,
    d: Vec<C64>,
    factored: bool,
    /// Scratch of the numeric factorisation, kept to avoid allocating per call.
    #[serde(skip)]
    scratch: (Vec<C64>, Vec<usize>, Vec<usize>, Vec<usize>),
}

const NONE: usize = usize::MAX;

impl Ldl {
    /// Analyse the pattern given by the off-diagonal pairs (i, j), i != j,
    /// of an n x n symmetric matrix; every diagonal entry is assumed present.
    pub(crate) fn analyse(n: usize, offdiag: &[(usize, usize)]) -> Ldl {
        let sym = Symbolic::of(n, offdiag);
        let entry_of = sym.entries();
        let Symbolic { perm, inv, a_ptr, a_row, parent, l_ptr } = sym;
        let nnz_l = l_ptr[n];
        Ldl {
            n,
            perm,
            inv,
            a_val: vec![C64::ZERO; a_row.len()],
            a_ptr,
            a_row,
            entry_of,
            parent,
            l_ptr,
            l_row: vec![0; nnz_l],
            l_val: vec![C64::ZERO; nnz_l],
            d: vec![C64::ZERO; n],
            factored: false,
            scratch: Default::default(),
        }
    }

    /// Entries in the factor L (excluding the unit diagonal): the fill.
    pub fn factor_nnz(&self) -> usize {
        self.l_ptr[self.n]
    }

    /// Multiply-adds of one numeric factorization over those of one solve:
    /// what a solve that avoids a refactorization may spend. Column j of L
    /// with c_j entries costs about c_j (c_j + 3) / 2 to factor, 2 c_j to
    /// solve through.
    pub(crate) fn factor_cost_in_solves(&self) -> f64 {
        let (mut factor, mut solve) = (0.0, self.n as f64);
        for j in 0..self.n {
            let c = (self.l_ptr[j + 1] - self.l_ptr[j]) as f64;
            factor += c * (c + 3.0) / 2.0;
            solve += 2.0 * c;
        }
        factor / solve
    }

    pub(crate) fn clear(&mut self) {
        self.a_val.iter_mut().for_each(|v| *v = C64::ZERO);
        self.factored = false;
    }

    /// Where entry (i, j) (and (j, i)) is stored, if it is in the pattern.
    /// Assembly looks slots up once and adds through [`Ldl::add`], because a
    /// lookup per stamp would cost more than the factorisation.
    pub(crate) fn slot(&self, i: usize, j: usize) -> Option<usize> {
        let key = (i.min(j), i.max(j));
        self.entry_of.binary_search_by(|e| e.0.cmp(&key)).ok().map(|k| self.entry_of[k].1)
    }

    /// Add `v` to the entry stored at `slot` (from [`Ldl::slot`]).
    pub(crate) fn add(&mut self, slot: usize, v: C64) {
        self.a_val[slot] += v;
        self.factored = false;
    }

    /// Add `v` to entry (i, j) and, for i != j, to (j, i). The pair must
    /// have been declared to [`Ldl::analyse`].
    #[cfg(test)]
    fn stamp(&mut self, i: usize, j: usize, v: C64) {
        if let Some(p) = self.slot(i, j) {
            self.add(p, v);
        } else {
            // A pattern mismatch is a bug in the caller's assembly, caught by the tests.
            debug_assert!(false, "entry ({i}, {j}) is not in the analysed pattern");
        }
    }

    /// Numeric factorisation (Davis' up-looking LDL numeric). Fails when a
    /// pivot vanishes (a floating network part).
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.n;
        let (mut y, mut flag, mut pattern, mut lnz) = std::mem::take(&mut self.scratch);
        y.clear();
        y.resize(n, C64::ZERO);
        flag.clear();
        flag.resize(n, NONE);
        pattern.resize(n, 0);
        lnz.clear();
        lnz.resize(n, 0);
        let result = self.factor_with(&mut y, &mut flag, &mut pattern, &mut lnz);
        self.scratch = (y, flag, pattern, lnz);
        result
    }

    fn factor_with(
        &mut self,
        y: &mut [C64],
        flag: &mut [usize],
        pattern: &mut [usize],
        lnz: &mut [usize],
    ) -> Result<(), usize> {
        let n = self.n;
        for k in 0..n {
            let top = etree_reach(&self.a_ptr, &self.a_row, &self.parent, k, flag, pattern);
            for p in self.a_ptr[k]..self.a_ptr[k + 1] {
                y[self.a_row[p]] += self.a_val[p];
            }
            let mut dk = y[k];
            y[k] = C64::ZERO;
            for &i in &pattern[top..n] {
                let yi = y[i];
                y[i] = C64::ZERO;
                let p2 = self.l_ptr[i] + lnz[i];
                for p in self.l_ptr[i]..p2 {
                    let r = self.l_row[p];
                    y[r] -= self.l_val[p] * yi;
                }
                let l_ki = yi / self.d[i];
                dk -= l_ki * yi;
                self.l_row[p2] = k;
                self.l_val[p2] = l_ki;
                lnz[i] += 1;
            }
            if !dk.is_finite() || dk.norm_sqr() == 0.0 {
                return Err(self.perm[k]);
            }
            self.d[k] = dk;
        }
        self.factored = true;
        Ok(())
    }

    pub(crate) fn is_factored(&self) -> bool {
        self.factored
    }

    /// Solve A x = b in place (b in original ordering); `work` has length n.
    pub(crate) fn solve(&self, b: &mut [C64], work: &mut Vec<C64>) {
        let n = self.n;
        work.clear();
        work.extend((0..n).map(|k| b[self.perm[k]]));
        let x = work;
        for j in 0..n {
            let xj = x[j];
            for p in self.l_ptr[j]..self.l_ptr[j + 1] {
                let r = self.l_row[p];
                x[r] -= self.l_val[p] * xj;
            }
        }
        for j in 0..n {
            x[j] = x[j] / self.d[j];
        }
        for j in (0..n).rev() {
            let mut xj = x[j];
            for p in self.l_ptr[j]..self.l_ptr[j + 1] {
                xj -= self.l_val[p] * x[self.l_row[p]];
            }
            x[j] = xj;
        }
        for i in 0..n {
            b[i] = x[self.inv[i]];
        }
    }
}

/// The symbolic analysis of a symmetric pattern, shared by [`Ldl`] and
/// [`Lu`]: a minimum-degree order, the upper triangle of the permuted
/// pattern by column, and the elimination tree with the column pointers of
/// the factor (Davis' LDL symbolic; an LU without pivoting of a matrix with
/// this pattern has L and U^T of the same pattern).
struct Symbolic {
    perm: Vec<usize>,
    inv: Vec<usize>,
    a_ptr: Vec<usize>,
    a_row: Vec<usize>,
    parent: Vec<usize>,
    l_ptr: Vec<usize>,
}

impl Symbolic {
    fn of(n: usize, offdiag: &[(usize, usize)]) -> Symbolic {
        let perm = minimum_degree(n, offdiag);
        let mut inv = vec![0; n];
        for (k, &i) in perm.iter().enumerate() {
            inv[i] = k;
        }
        let mut cols: Vec<Vec<usize>> = (0..n).map(|k| vec![k]).collect();
        for &(i, j) in offdiag {
            let (a, b) = (inv[i], inv[j]);
            let (r, c) = if a < b { (a, b) } else { (b, a) };
            cols[c].push(r);
        }
        let mut a_ptr = Vec::with_capacity(n + 1);
        let mut a_row = Vec::new();
        a_ptr.push(0);
        for col in cols.iter_mut() {
            col.sort_unstable();
            col.dedup();
            a_row.extend_from_slice(col);
            a_ptr.push(a_row.len());
        }
        let mut parent = vec![NONE; n];
        let mut flag = vec![NONE; n];
        let mut lnz = vec![0usize; n];
        for k in 0..n {
            flag[k] = k;
            for p in a_ptr[k]..a_ptr[k + 1] {
                let mut i = a_row[p];
                if i < k {
                    while flag[i] != k {
                        if parent[i] == NONE {
                            parent[i] = k;
                        }
                        lnz[i] += 1;
                        flag[i] = k;
                        i = parent[i];
                    }
                }
            }
        }
        let mut l_ptr = vec![0; n + 1];
        for k in 0..n {
            l_ptr[k + 1] = l_ptr[k] + lnz[k];
        }
        Symbolic { perm, inv, a_ptr, a_row, parent, l_ptr }
    }

    /// Sorted (original i, j), i <= j, of every stored entry, and its
    /// position among the permuted upper entries.
    fn entries(&self) -> Vec<((usize, usize), usize)> {
        let mut entry_of = Vec::with_capacity(self.a_row.len());
        for c in 0..self.perm.len() {
            for p in self.a_ptr[c]..self.a_ptr[c + 1] {
                let (i, j) = (self.perm[self.a_row[p]], self.perm[c]);
                entry_of.push(((i.min(j), i.max(j)), p));
            }
        }
        entry_of.sort_unstable();
        entry_of
    }

    /// The rows i < k of row k of the factor, in topological order, at
    /// `pattern[top..n]`: the etree reach of column k's upper entries.
    fn reach(&self, k: usize, flag: &mut [usize], pattern: &mut [usize]) -> usize {
        etree_reach(&self.a_ptr, &self.a_row, &self.parent, k, flag, pattern)
    }
}

/// [`Symbolic::reach`] over the parts of a pattern ([`Ldl`] keeps them as
/// its own fields, so that it serializes): the rows i < k of row k of the
/// factor, in topological order, at `pattern[top..]`; returns `top`.
fn etree_reach(
    a_ptr: &[usize],
    a_row: &[usize],
    parent: &[usize],
    k: usize,
    flag: &mut [usize],
    pattern: &mut [usize],
) -> usize {
    let mut top = parent.len();
    flag[k] = k;
    for p in a_ptr[k]..a_ptr[k + 1] {
        let mut i = a_row[p];
        let mut len = 0;
        while flag[i] != k {
            pattern[len] = i;
            len += 1;
            flag[i] = k;
            i = parent[i];
        }
        while len > 0 {
            top -= 1;
            len -= 1;
            pattern[top] = pattern[len];
        }
    }
    top
}

/// A sparse LU without pivoting, A = L D U (L, U unit triangular), of a
/// real matrix whose pattern is symmetric and whose values need not be:
/// the power-flow Jacobian over the DG unknowns and the bus voltages. Its
/// diagonal is dominant enough by construction (each DG's P row paired
/// with its angle, Q with its voltage, each bus's KCL with its voltage), and
/// a vanishing pivot is reported rather than pivoted around.
pub(crate) struct Lu {
    sym: Symbolic,
    /// Upper (row <= col) and lower (col >= row, transposed) entries of the
    /// permuted matrix at the positions of `sym.a_row`.
    a_up: Vec<f64>,
    a_lo: Vec<f64>,
    /// Sorted (original i, j), i <= j, and their position in `a_up`.
    entry_of: Vec<((usize, usize), usize)>,
    l_row: Vec<usize>,
    /// L(row, col) and U(col, row) at the same slot of column col.
    l_val: Vec<f64>,
    u_val: Vec<f64>,
    d: Vec<f64>,
}

impl Lu {
    pub(crate) fn analyse(n: usize, offdiag: &[(usize, usize)]) -> Lu {
        let sym = Symbolic::of(n, offdiag);
        let entry_of = sym.entries();
        let nnz_a = sym.a_row.len();
        let nnz_l = sym.l_ptr[n];
        Lu {
            a_up: vec![0.0; nnz_a],
            a_lo: vec![0.0; nnz_a],
            entry_of,
            l_row: vec![0; nnz_l],
            l_val: vec![0.0; nnz_l],
            u_val: vec![0.0; nnz_l],
            d: vec![0.0; n],
            sym,
        }
    }

    /// Add `v` to entry (i, j), which must be in the analysed pattern.
    pub(crate) fn add(&mut self, i: usize, j: usize, v: f64) -> Result<(), (usize, usize)> {
        let key = (i.min(j), i.max(j));
        let k = self.entry_of.binary_search_by(|e| e.0.cmp(&key)).map_err(|_| (i, j))?;
        let p = self.entry_of[k].1;
        // Row <= column in the permuted order: the upper value.
        if self.sym.inv[i] <= self.sym.inv[j] {
            self.a_up[p] += v;
        } else {
            self.a_lo[p] += v;
        }
        Ok(())
    }

    pub(crate) fn clear(&mut self) {
        self.a_up.iter_mut().chain(self.a_lo.iter_mut()).for_each(|v| *v = 0.0);
    }

    /// Up-looking numeric LU: row k of L and column k of U from two sparse
    /// triangular solves over the etree reach. Fails (with the original
    /// index) when a pivot vanishes.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.d.len();
        let (mut yu, mut yl) = (vec![0.0; n], vec![0.0; n]);
        let (mut flag, mut pattern, mut lnz) = (vec![NONE; n], vec![0; n], vec![0usize; n]);
        let sym = &self.sym;
        for k in 0..n {
            let top = sym.reach(k, &mut flag, &mut pattern);
            for p in sym.a_ptr[k]..sym.a_ptr[k + 1] {
                let i = sym.a_row[p];
                yu[i] += self.a_up[p];
                if i != k {
                    yl[i] += self.a_lo[p];
                }
            }
            let mut dk = yu[k];
            yu[k] = 0.0;
            for &i in &pattern[top..n] {
                let (ui, li) = (yu[i], yl[i]);
                yu[i] = 0.0;
                yl[i] = 0.0;
                let p2 = sym.l_ptr[i] + lnz[i];
                for p in sym.l_ptr[i]..p2 {
                    let r = self.l_row[p];
                    yu[r] -= self.l_val[p] * ui;
                    yl[r] -= self.u_val[p] * li;
                }
                let di = self.d[i];
                dk -= li * ui / di;
                self.l_row[p2] = k;
                self.l_val[p2] = li / di;
                self.u_val[p2] = ui / di;
                lnz[i] += 1;
            }
            if !dk.is_finite() || dk == 0.0 {
                return Err(sym.perm[k]);
            }
            self.d[k] = dk;
        }
        Ok(())
    }

    /// Solve A x = b in place (original ordering).
    pub(crate) fn solve(&self, b: &mut [f64], work: &mut Vec<f64>) {
        let sym = &self.sym;
        let n = self.d.len();
        work.clear();
        work.extend((0..n).map(|k| b[sym.perm[k]]));
        let x = work;
        for j in 0..n {
            let xj = x[j];
            for p in sym.l_ptr[j]..sym.l_ptr[j + 1] {
                x[self.l_row[p]] -= self.l_val[p] * xj;
            }
        }
        for j in 0..n {
            x[j] /= self.d[j];
        }
        for j in (0..n).rev() {
            let mut xj = x[j];
            for p in sym.l_ptr[j]..sym.l_ptr[j + 1] {
                xj -= self.u_val[p] * x[self.l_row[p]];
            }
            x[j] = xj;
        }
        for i in 0..n {
            b[i] = x[sym.inv[i]];
        }
    }
}

/// Minimum-degree elimination order on the graph of the pattern, with
/// explicit fill edges. Build-time only; a bucket of degrees keeps it fast
/// on the low-degree graphs of distribution networks.
fn minimum_degree(n: usize, offdiag: &[(usize, usize)]) -> Vec<usize> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    // Sorted neighbour lists: the networks are sparse (a few neighbours per
    // bus, a few more with fill), where a binary search in a short vector
    // beats a tree. A min-heap of (degree, node) with stale entries skipped
    // pops what an ordered set of the current (degree, node) pairs would:
    // the same order, ties to the lower index.
    fn insert(list: &mut Vec<usize>, x: usize) {
        if let Err(at) = list.binary_search(&x) {
            list.insert(at, x);
        }
    }
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for &(i, j) in offdiag {
        if i != j {
            insert(&mut adj[i], j);
            insert(&mut adj[j], i);
        }
    }
    let mut eliminated = vec![false; n];
    let mut queue: BinaryHeap<Reverse<(usize, usize)>> = (0..n).map(|i| Reverse((adj[i].len(), i))).collect();
    let mut order = Vec::with_capacity(n);
    let mut nbrs = Vec::new();
    while let Some(Reverse((degree, v))) = queue.pop() {
        if eliminated[v] || degree != adj[v].len() {
            continue;
        }
        eliminated[v] = true;
        order.push(v);
        nbrs.clear();
        nbrs.append(&mut adj[v]);
        for &a in &nbrs {
            if let Ok(at) = adj[a].binary_search(&v) {
                adj[a].remove(at);
            }
        }
        for (x, &a) in nbrs.iter().enumerate() {
            for &b in &nbrs[x + 1..] {
                insert(&mut adj[a], b);
                insert(&mut adj[b], a);
            }
        }
        for &a in &nbrs {
            queue.push(Reverse((adj[a].len(), a)));
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ordering as it was computed before (ordered sets of neighbours
    /// and of (degree, node)): the reference the faster one must equal.
    fn minimum_degree_by_trees(n: usize, offdiag: &[(usize, usize)]) -> Vec<usize> {
        use std::collections::BTreeSet;
        let mut adj: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
        for &(i, j) in offdiag {
            if i != j {
                adj[i].insert(j);
                adj[j].insert(i);
            }
        }
        let mut queue: BTreeSet<(usize, usize)> = (0..n).map(|i| (adj[i].len(), i)).collect();
        let mut order = Vec::with_capacity(n);
        while let Some((_, v)) = queue.pop_first() {
            order.push(v);
            let nbrs: Vec<usize> = adj[v].iter().copied().collect();
            for &a in &nbrs {
                queue.remove(&(adj[a].len(), a));
                adj[a].remove(&v);
            }
            for (x, &a) in nbrs.iter().enumerate() {
                for &b in &nbrs[x + 1..] {
                    adj[a].insert(b);
                    adj[b].insert(a);
                }
            }
            for &a in &nbrs {
                queue.insert((adj[a].len(), a));
            }
            adj[v].clear();
        }
        order
    }

    #[test]
    fn minimum_degree_orders_as_the_ordered_set_version() {
        let mut seed = 7u64;
        let mut rand = |m: usize| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as usize % m
        };
        for n in [1usize, 2, 5, 30, 200, 2000] {
            // A random tree plus chords (meshed networks), and a denser graph.
            // (The denser graph only while its fill stays small enough for
            // the reference to be quick.)
            for chords in [0, n / 8 + 1, if n <= 200 { 3 * n } else { n / 4 }] {
                let mut edges: Vec<(usize, usize)> = (1..n).map(|i| (i, rand(i))).collect();
                for _ in 0..chords {
                    edges.push((rand(n), rand(n)));
                }
                assert_eq!(minimum_degree(n, &edges), minimum_degree_by_trees(n, &edges), "n = {n}, {chords} chords");
            }
        }
    }

    /// A random sparse complex symmetric matrix with positive definite real
    /// part: the solve must reproduce a known solution.
    #[test]
    fn solves_complex_symmetric_mesh() {
        let n = 30;
        let mut edges = Vec::new();
        for i in 1..n {
            edges.push((i, (i * 7 + 3) % i));
        }
        edges.push((5, 17));
        edges.push((9, 28));
        let mut m = Ldl::analyse(n, &edges);
        let mut dense = vec![vec![C64::ZERO; n]; n];
        for (k, &(i, j)) in edges.iter().enumerate() {
            let y = C64::new(1.0 + k as f64 * 0.1, -3.0 + 0.05 * k as f64);
            for (a, b, v) in [(i, i, y), (j, j, y), (i, j, -y)] {
                m.stamp(a, b, v);
                dense[a][b] += v;
                if a != b {
                    dense[b][a] += v;
                }
            }
        }
        for i in 0..n {
            let g = C64::new(0.01 * (i % 3) as f64 + 0.001, -0.02);
            m.stamp(i, i, g);
            dense[i][i] += g;
        }
        m.factor().unwrap();
        let x_true: Vec<C64> = (0..n).map(|i| C64::new(i as f64, 1.0 - i as f64 * 0.5)).collect();
        let mut b: Vec<C64> = (0..n).map(|i| (0..n).fold(C64::ZERO, |s, j| s + dense[i][j] * x_true[j])).collect();
        let mut w = Vec::new();
        m.solve(&mut b, &mut w);
        for i in 0..n {
            assert!((b[i] - x_true[i]).abs() < 1e-8, "{i}: {:?} vs {:?}", b[i], x_true[i]);
        }
    }

    #[test]
    fn trees_have_no_fill() {
        let n = 200;
        let edges: Vec<(usize, usize)> = (1..n).map(|i| (i, (i - 1) / 3)).collect();
        let m = Ldl::analyse(n, &edges);
        assert_eq!(m.factor_nnz(), n - 1);
    }

    /// An unsymmetric real matrix on a symmetric mesh pattern: the LU
    /// without pivoting reproduces a known solution.
    #[test]
    fn lu_solves_an_unsymmetric_matrix() {
        let n = 40;
        let mut edges: Vec<(usize, usize)> = (1..n).map(|i| (i, (i * 7 + 3) % i)).collect();
        edges.extend([(5, 17), (9, 28), (30, 2)]);
        let mut m = Lu::analyse(n, &edges);
        let mut dense = vec![vec![0.0; n]; n];
        for (k, &(i, j)) in edges.iter().enumerate() {
            let (a, b) = (-1.0 - 0.1 * k as f64, 0.5 - 0.07 * k as f64);
            for (r, c, v) in [(i, j, a), (j, i, b)] {
                m.add(r, c, v).unwrap();
                dense[r][c] += v;
            }
        }
        for i in 0..n {
            let d = 4.0 + dense[i].iter().map(|v: &f64| v.abs()).sum::<f64>();
            m.add(i, i, d).unwrap();
            dense[i][i] += d;
        }
        assert_eq!(m.add(0, 39, 1.0), Err((0, 39)), "outside the pattern");
        m.factor().unwrap();
        let x_true: Vec<f64> = (0..n).map(|i| i as f64 - 0.3 * (i * i) as f64).collect();
        let mut b: Vec<f64> = (0..n).map(|i| (0..n).map(|j| dense[i][j] * x_true[j]).sum()).collect();
        m.solve(&mut b, &mut Vec::new());
        for i in 0..n {
            assert!((b[i] - x_true[i]).abs() < 1e-9 * (1.0 + x_true[i].abs()), "{i}: {} vs {}", b[i], x_true[i]);
        }
    }
}
