//! The communication graph shared by the control layer Sigma and the
//! auxiliary layer Pi (the paper gives Pi "the same inter-agent interaction
//! network as in Sigma"): validation, the Laplacian L and pinning matrix G,
//! and the connectivity checks that decide whether a link may be isolated.
//!
//! DG numbers are 1-based in the system file and in messages, 0-based here.

use crate::config::Communication;
use mgfmu_model::ModelError;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// One undirected edge {a, b} (0-based, a < b) with weight a_ab = a_ba.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Edge {
    a: usize,
    b: usize,
    pub(crate) weight: f64,
}

/// A validated undirected, weighted, connected graph on n nodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Graph {
    n: usize,
    edges: Vec<Edge>,
}

fn err(msg: String) -> ModelError {
    ModelError::new(format!("controller configuration: {msg}"))
}

impl Graph {
    /// The graph of `[communication]` on n DGs, rejected with a clear error if an
    /// edge names a DG that does not exist, is a self-loop, appears twice
    /// (in either orientation), has a non-positive or non-finite weight, or
    /// if the graph is not connected. Theorems 1 and 2 need an undirected
    /// connected graph; a disconnected one cannot share power at all.
    pub(crate) fn new(n: usize, c: &Communication) -> Result<Graph, ModelError> {
        if n == 0 {
            return Err(err("the system has no DG".into()));
        }
        if let Some(w) = &c.weights {
            if w.len() != c.edges.len() {
                return Err(err(format!("communication.weights has {} entries for {} edges", w.len(), c.edges.len())));
            }
        }
        let mut edges: Vec<Edge> = Vec::with_capacity(c.edges.len());
        for (k, &[i, j]) in c.edges.iter().enumerate() {
            if i == 0 || j == 0 || i > n || j > n {
                return Err(err(format!("communication.edges[{k}] = [{i}, {j}] names a DG outside 1..={n}")));
            }
            if i == j {
                return Err(err(format!("communication.edges[{k}] = [{i}, {j}] is a self-loop (DG{i} to itself)")));
            }
            let weight = c.weight(k);
            if !(weight.is_finite() && weight > 0.0) {
                return Err(err(format!(
                    "communication.weights[{k}] = {weight} for edge [{i}, {j}] must be positive and finite"
                )));
            }
            let (a, b) = (i.min(j) - 1, i.max(j) - 1);
            if let Some(first) = edges.iter().position(|e| e.a == a && e.b == b) {
                return Err(err(format!(
                    "communication.edges[{k}] = [{i}, {j}] duplicates communication.edges[{first}] \
                     (edges are undirected)"
                )));
            }
            edges.push(Edge { a, b, weight });
        }
        let g = Graph { n, edges };
        let all = vec![true; g.edges.len()];
        if let Some(unreached) = g.first_unreached(&all, &[0]) {
            return Err(err(format!(
                "the communication graph is not connected: DG{} cannot be reached from DG1",
                unreached + 1
            )));
        }
        Ok(g)
    }

    pub(crate) fn n(&self) -> usize {
        self.n
    }

    pub(crate) fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Index of the undirected edge between nodes i and j (0-based).
    pub(crate) fn edge_index(&self, i: usize, j: usize) -> Option<usize> {
        let (a, b) = (i.min(j), i.max(j));
        self.edges.iter().position(|e| e.a == a && e.b == b)
    }

    /// Weighted adjacency [a_ij] of the edges with `active[k]` true.
    fn adjacency(&self, active: &[bool]) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.n, self.n);
        for (e, _) in self.edges.iter().zip(active).filter(|(_, &on)| on) {
            m[(e.a, e.b)] = e.weight;
            m[(e.b, e.a)] = e.weight;
        }
        m
    }

    /// The Laplacian L = D - A of the active edges.
    pub(crate) fn laplacian(&self, active: &[bool]) -> DMatrix<f64> {
        let a = self.adjacency(active);
        let mut l = -a.clone();
        for i in 0..self.n {
            l[(i, i)] = a.row(i).sum();
        }
        l
    }

    /// The first node (ascending) that no path over active edges joins to
    /// any of `sources`, or `None` if every node is reached.
    fn first_unreached(&self, active: &[bool], sources: &[usize]) -> Option<usize> {
        let mut seen = vec![false; self.n];
        let mut stack: Vec<usize> = sources.to_vec();
        for &s in sources {
            seen[s] = true;
        }
        while let Some(v) = stack.pop() {
            for (e, _) in self.edges.iter().zip(active).filter(|(_, &on)| on) {
                let w = if e.a == v {
                    e.b
                } else if e.b == v {
                    e.a
                } else {
                    continue;
                };
                if !seen[w] {
                    seen[w] = true;
                    stack.push(w);
                }
            }
        }
        seen.iter().position(|&s| !s)
    }

    #[cfg(test)]
    fn is_connected(&self, active: &[bool]) -> bool {
        self.first_unreached(active, &[0]).is_none()
    }

    /// Why edge `k` must stay in the graph, or `Ok` if removing it (on top
    /// of the edges already inactive) keeps the graph connected and every
    /// node joined to a leader. For an undirected graph with a leader the
    /// second follows from the first; both are checked so the message can
    /// say which one fails.
    pub(crate) fn removal_verdict(&self, active: &[bool], pinning: &[f64], k: usize) -> Result<(), String> {
        let mut after = active.to_vec();
        after[k] = false;
        let leaders: Vec<usize> = (0..self.n).filter(|&i| pinning[i] > 0.0).collect();
        if let Some(v) = self.first_unreached(&after, &leaders) {
            return Err(format!("DG{} would lose its last path to a leader", v + 1));
        }
        if let Some(v) = self.first_unreached(&after, &[0]) {
            return Err(format!("the graph would split (DG{} cut off from DG1)", v + 1));
        }
        Ok(())
    }
}

/// Pinning gains g_i: finite, non-negative, and at least one leader (g_i > 0),
/// without which L + G is singular and omega* never enters the loop.
pub(crate) fn validate_pinning(pinning: &[f64], n: usize) -> Result<(), ModelError> {
    if pinning.len() != n {
        return Err(err(format!("{} pinning gains for {n} DGs", pinning.len())));
    }
    for (i, &g) in pinning.iter().enumerate() {
        if !(g.is_finite() && g >= 0.0) {
            return Err(err(format!("pinning gain dg[{}].g = {g} must be finite and >= 0", i + 1)));
        }
    }
    if pinning.iter().all(|&g| g == 0.0) {
        return Err(err("no leader: every pinning gain g_i is 0, so no DG receives omega_star".into()));
    }
    Ok(())
}

/// The pinning matrix G = diag(g).
pub(crate) fn pinning_matrix(pinning: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(pinning))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system_with(edges: Vec<[usize; 2]>, weights: Option<Vec<f64>>) -> Communication {
        let mut c = crate::testing::reference_communication();
        c.edges = edges;
        c.weights = weights;
        c
    }

    fn build_err(c: &Communication) -> String {
        Graph::new(4, c).unwrap_err().to_string()
    }

    #[test]
    fn reference_ring_laplacian() {
        let g = Graph::new(4, &crate::testing::reference_communication()).unwrap();
        let l = g.laplacian(&[true; 4]);
        let expect =
            DMatrix::from_row_slice(4, 4, &[2., -1., 0., -1., -1., 2., -1., 0., 0., -1., 2., -1., -1., 0., -1., 2.]);
        assert_eq!(l, expect, "the paper's Laplacian of Section VI");
        assert_eq!(g.edge_index(3, 0), Some(3));
        assert_eq!(g.edge_index(0, 2), None);
    }

    #[test]
    fn invalid_graphs_are_rejected_with_the_reason() {
        let e = build_err(&system_with(vec![[1, 2], [3, 4]], None));
        assert!(e.contains("not connected") && e.contains("DG3"), "{e}");
        let e = build_err(&system_with(vec![[1, 2], [2, 2], [2, 3], [3, 4]], None));
        assert!(e.contains("self-loop") && e.contains("edges[1]"), "{e}");
        let e = build_err(&system_with(vec![[1, 2], [2, 3], [3, 4], [2, 1]], None));
        assert!(e.contains("duplicates") && e.contains("edges[3]") && e.contains("edges[0]"), "{e}");
        let e = build_err(&system_with(vec![[1, 2], [2, 3], [3, 4]], Some(vec![1.0, 0.0, 1.0])));
        assert!(e.contains("weights[1]") && e.contains("positive"), "{e}");
        let e = build_err(&system_with(vec![[1, 2], [2, 3], [3, 4]], Some(vec![1.0, -2.0, 1.0])));
        assert!(e.contains("weights[1] = -2"), "{e}");
        let e = build_err(&system_with(vec![[1, 2], [2, 3], [3, 4]], Some(vec![1.0, f64::NAN, 1.0])));
        assert!(e.contains("weights[1]"), "{e}");
        let e = build_err(&system_with(vec![[1, 5]], None));
        assert!(e.contains("outside 1..=4"), "{e}");
        let e = validate_pinning(&[0.0; 4], 4).unwrap_err().to_string();
        assert!(e.contains("no leader"), "{e}");
        let e = validate_pinning(&[1.0, -1.0, 0.0, 0.0], 4).unwrap_err().to_string();
        assert!(e.contains("dg[2].g"), "{e}");
        assert!(validate_pinning(&[0.0, 0.0, 2.0, 0.0], 4).is_ok());
    }

    #[test]
    fn isolation_rules() {
        let g = Graph::new(4, &crate::testing::reference_communication()).unwrap();
        let pin = [1.0, 0.0, 0.0, 0.0];
        let mut active = vec![true; 4];
        // The ring minus one edge is a path: still connected, may go.
        let k14 = g.edge_index(0, 3).unwrap();
        assert_eq!(g.removal_verdict(&active, &pin, k14), Ok(()));
        active[k14] = false;
        assert!(g.is_connected(&active));
        // On the path 1-2-3-4 every edge is a bridge.
        for (i, j) in [(0, 1), (1, 2), (2, 3)] {
            let k = g.edge_index(i, j).unwrap();
            let why = g.removal_verdict(&active, &pin, k).unwrap_err();
            assert!(why.contains("leader"), "{why}");
        }
        // Cutting {3,4} cuts DG4 off from the leader DG1.
        let k34 = g.edge_index(2, 3).unwrap();
        assert_eq!(g.removal_verdict(&active, &pin, k34).unwrap_err(), "DG4 would lose its last path to a leader");
        // With leaders on both sides the split is caught by connectivity.
        let both = [1.0, 0.0, 0.0, 1.0];
        let why = g.removal_verdict(&active, &both, k34).unwrap_err();
        assert!(why.contains("split") && why.contains("DG4"), "{why}");
    }
}
