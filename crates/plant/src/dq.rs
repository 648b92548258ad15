//! Averaged dq fidelity (Pogaku, Prodanovic, Green, IEEE TPEL 2007).
//!
//! Per DG, in its own frame turning at omega_i: angle delta_i against the
//! common frame, filtered P and Q, voltage PI (phi_d, phi_q), current PI
//! (gamma_d, gamma_q), filter inductor current i_l and capacitor voltage
//! v_o; 11 states. Every series R-L branch (each DG's coupling inductor
//! plus feeder, every line, every load) carries its current as a state in
//! the common frame (DG1's, omega_com = omega_1):
//!   L_k i_k' = v_a - v_b - R_k i_k - j omega_com L_k i_k.
//!
//! Why no virtual node resistor: with no shunt element at a bus, KCL
//! (sum of branch currents = 0) is a linear invariant of the currents, and
//! requiring its derivative to vanish gives the bus voltages from
//!   (A Gamma A^T) v_bus = A (rho + j omega_com) i - (terms of the known DG voltages),
//! Gamma = diag(1/L_k), rho = R_k/L_k: a real SPD "inverse-inductance
//! Laplacian" of the bus graph, constant except when a load scale changes,
//! factored once and solved per stage. This is the exact limit of the
//! virtual-resistor model for r_N -> infinity without its 1e6 rad/s modes.
//! RK4 conserves linear invariants, so KCL stays satisfied to round-off.
//! Load scale s enters as Gamma = s/L0 at fixed rho = R0/L0, so s = 0 is
//! an open load, not a division by zero.

use crate::exchange::{Known, StateInfo};
use crate::integrate::{substeps, Rk4, RosW, SolverCounts, Structure};
use crate::network::{y_rl, Network, Stamps};
use crate::powerflow::OperatingPoint;
use crate::sparse::{Ldl, C64};
use crate::{Inputs, Outputs};
use mgfmu_model::ModelError;
use serde::{Deserialize, Serialize};

/// States per DG.
const NX_DG: usize = 11;
/// Networks of at most this many buses solve for the bus voltages with a
/// dense M^-1 (n_bus^2 real products per evaluation) instead of the sparse
/// complex LDL factors.
const DENSE_BUS_MAX: usize = 16;
const DELTA: usize = 0;
const PF: usize = 1;
const QF: usize = 2;
const PHI_D: usize = 3;
const PHI_Q: usize = 4;
const GAM_D: usize = 5;
const GAM_Q: usize = 6;
const IL_D: usize = 7;
const IL_Q: usize = 8;
const VO_D: usize = 9;
const VO_Q: usize = 10;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Dq {
    /// DG blocks of NX_DG states, then (re, im) of every branch current:
    /// DG feeders, lines, loads.
    pub(crate) x: Vec<f64>,
    m: Ldl,
    stamps: Stamps,
    m_scale: Option<Vec<f64>>,
    /// M^-1 (real, column-major) on networks of at most DENSE_BUS_MAX buses,
    /// else empty: at the reference's 5 buses the product is several times
    /// faster than the complex sparse solves (10 % of the plant's time).
    /// Derived from `m`: rebuilt with it, and after a restore.
    #[serde(skip)]
    m_inv: Vec<f64>,
    rhs: Vec<C64>,
    work: Vec<C64>,
    v_src: Vec<C64>,
    p_inst: Vec<f64>,
    rk: Rk4,
    /// Boxed: its scratch vectors would make Fidelity::Dq much larger than Phasor.
    ros: Box<RosW>,
    /// Each state's magnitude scale for the error control and the Jacobian's
    /// perturbations: the largest |x| of its kind at the start (d and q
    /// axes together, all branch currents together).
    nominal: Vec<f64>,
    /// Reciprocals of the inductances and capacitances, so an evaluation of
    /// f multiplies instead of dividing (some 50 divisions per evaluation on
    /// the reference system). Derived from the network: rebuilt when empty.
    #[serde(skip)]
    coef: Coef,
    /// dx/dt at x as of the last `outputs` (what Model Exchange reports).
    pub(crate) dx: Vec<f64>,
    /// Kirchhoff's current law at every bus, for the d and q axes: linear
    /// invariants of f over the branch currents (see `kcl`).
    kcl: Vec<Vec<(usize, f64)>>,
}

/// The sum of the branch currents leaving each bus, d and q axes apart, as
/// (state, coefficient) rows. f keeps its derivative 0 (the bus voltages
/// are solved for that), so the integrator may solve for the independent
/// currents only.
fn kcl(net: &Network) -> Vec<Vec<(usize, f64)>> {
    let n = net.n_dg();
    let off = NX_DG * n;
    let nl = net.line.len();
    let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); net.n_bus];
    for (i, d) in net.dg.iter().enumerate() {
        rows[d.bus].push((i, -1.0));
    }
    for (k, l) in net.line.iter().enumerate() {
        rows[l.from].push((n + k, 1.0));
        rows[l.to].push((n + k, -1.0));
    }
    for (k, l) in net.load.iter().enumerate() {
        rows[l.bus].push((n + nl + k, 1.0));
    }
    rows.iter()
        .flat_map(|row| (0..2).map(move |axis| row.iter().map(|&(k, c)| (off + 2 * k + axis, c)).collect()))
        .collect()
}

#[derive(Debug, Clone, Default)]
struct Coef {
    inv_lf: f64,
    inv_cf: f64,
    /// (1/L, R/L) of the DG feeders, lines, loads.
    dg: Vec<(f64, f64)>,
    line: Vec<(f64, f64)>,
    load: Vec<(f64, f64)>,
}

impl Coef {
    fn of(net: &Network) -> Coef {
        Coef {
            inv_lf: 1.0 / net.inv.lf,
            inv_cf: 1.0 / net.inv.cf,
            dg: net.dg.iter().map(|d| (1.0 / d.l, d.r / d.l)).collect(),
            line: net.line.iter().map(|l| (1.0 / l.l, l.r / l.l)).collect(),
            load: net.load.iter().map(|l| (1.0 / l.l, l.r / l.l)).collect(),
        }
    }

    fn fits(&self, net: &Network) -> bool {
        self.dg.len() == net.dg.len()
            && self.line.len() == net.line.len()
            && self.load.len() == net.load.len()
            && self.inv_lf != 0.0
    }
}

fn rot(v: C64, theta: f64) -> C64 {
    v * C64::from_polar(1.0, theta)
}

impl Dq {
    pub(crate) fn from_operating_point(net: &Network, op: &OperatingPoint, scale: &[f64]) -> Result<Dq, ModelError> {
        let n = net.n_dg();
        let inv = &net.inv;
        let w = op.omega;
        let mut x = vec![0.0; state_count(net)];
        for i in 0..n {
            let b = &mut x[NX_DG * i..NX_DG * (i + 1)];
            let io = rot(op.flow.i_dg[i], -op.delta[i]);
            let (vod, voq) = (op.e[i], 0.0);
            let (ild, ilq) = (io.re - w * inv.cf * voq, io.im + w * inv.cf * vod);
            let vid = vod + inv.rlf * ild - w * inv.lf * ilq;
            let viq = voq + inv.rlf * ilq + w * inv.lf * ild;
            let wn = inv.omega_nom;
            b[DELTA] = op.delta[i];
            b[PF] = op.p[i];
            b[QF] = op.q[i];
            b[PHI_D] = (ild - inv.f_ff * io.re + wn * inv.cf * voq) / inv.kiv;
            b[PHI_Q] = (ilq - inv.f_ff * io.im - wn * inv.cf * vod) / inv.kiv;
            b[GAM_D] = (vid + wn * inv.lf * ilq) / inv.kic;
            b[GAM_Q] = (viq - wn * inv.lf * ild) / inv.kic;
            b[IL_D] = ild;
            b[IL_Q] = ilq;
            b[VO_D] = vod;
            b[VO_Q] = voq;
        }
        let v = &op.flow.v_bus;
        let mut currents: Vec<C64> = op.flow.i_dg.clone();
        currents.extend(net.line.iter().map(|l| y_rl(l.r, l.l, w) * (v[l.from] - v[l.to])));
        currents.extend(net.load.iter().zip(scale).map(|(l, &s)| y_rl(l.r, l.l, w).scale(s) * v[l.bus]));
        let off = NX_DG * n;
        for (k, c) in currents.iter().enumerate() {
            x[off + 2 * k] = c.re;
            x[off + 2 * k + 1] = c.im;
        }
        let m = net.analyse();
        let stamps = Stamps::new(net, &m)?;
        let nominal = kind_scales(&x, n);
        Ok(Dq {
            x,
            m,
            stamps,
            m_scale: None,
            m_inv: Vec::new(),
            rhs: vec![C64::ZERO; net.n_bus],
            work: Vec::new(),
            v_src: vec![C64::ZERO; n],
            p_inst: vec![0.0; n],
            rk: Rk4::default(),
            ros: Box::default(),
            nominal,
            coef: Coef::of(net),
            dx: Vec::new(),
            kcl: kcl(net),
        })
    }

    fn factor_m(
        m: &mut Ldl,
        m_inv: &mut Vec<f64>,
        stamps: &Stamps,
        key: &mut Option<Vec<f64>>,
        net: &Network,
        scale: &[f64],
    ) -> Result<(), ModelError> {
        let n_bus = net.n_bus;
        let dense = n_bus <= DENSE_BUS_MAX;
        if key.as_deref() == Some(scale) && m.is_factored() && (!dense || m_inv.len() == n_bus * n_bus) {
            return Ok(());
        }
        let re = |g: f64| C64::new(g, 0.0);
        stamps.assemble(
            m,
            net.dg.iter().map(|d| re(1.0 / d.l)),
            net.line.iter().map(|l| re(1.0 / l.l)),
            net.load.iter().zip(scale).map(|(l, &s)| re(s / l.l)),
        );
        m.factor()
            .map_err(|b| ModelError::new(format!("plant: the bus inductance matrix is singular at bus {}", b + 1)))?;
        m_inv.clear();
        if dense {
            // M is real: the solves of the unit vectors have real columns.
            let (mut e, mut work) = (vec![C64::ZERO; n_bus], Vec::new());
            for j in 0..n_bus {
                e.iter_mut().for_each(|v| *v = C64::ZERO);
                e[j] = C64::new(1.0, 0.0);
                m.solve(&mut e, &mut work);
                m_inv.extend(e.iter().map(|v| v.re));
            }
        }
        *key = Some(scale.to_vec());
        Ok(())
    }

    /// dx = f(x); leaves the bus voltages in `rhs` and the DG powers in `p_inst`.
    #[allow(clippy::too_many_arguments)]
    fn rhs(
        c: &Coef,
        m: &Ldl,
        m_inv: &[f64],
        rhs: &mut [C64],
        work: &mut Vec<C64>,
        v_src: &mut [C64],
        p_inst: &mut [f64],
        net: &Network,
        inp: &Inputs<'_>,
        x: &[f64],
        dx: &mut [f64],
    ) {
        let n = net.n_dg();
        let inv = &net.inv;
        let wn = inv.omega_nom;
        let off = NX_DG * n;
        let w_com = inp.omega_n[0] - net.dg[0].m_p * x[PF];
        let cur = |k: usize| C64::new(x[off + 2 * k], x[off + 2 * k + 1]);
        for (i, d) in net.dg.iter().enumerate() {
            let b = &x[NX_DG * i..NX_DG * (i + 1)];
            let db = &mut dx[NX_DG * i..NX_DG * (i + 1)];
            // One sin/cos pair per DG for both rotations (DG frame <-> common
            // frame): the trigonometry was most of an evaluation. Bit for bit
            // the rot() values, as cos is even and sin odd.
            let (sin_d, cos_d) = (b[DELTA].sin(), b[DELTA].cos());
            let io = cur(i) * C64::new(cos_d, -sin_d);
            let (iod, ioq) = (io.re, io.im);
            let (vod, voq) = (b[VO_D], b[VO_Q]);
            let (ild, ilq) = (b[IL_D], b[IL_Q]);
            let p = vod * iod + voq * ioq;
            let q = voq * iod - vod * ioq;
            let w = inp.omega_n[i] - d.m_p * b[PF];
            let vod_ref = inp.v_n[i] - d.n_q * b[QF];
            let voq_ref = 0.0;
            let ild_ref = inv.f_ff * iod - wn * inv.cf * voq + inv.kpv * (vod_ref - vod) + inv.kiv * b[PHI_D];
            let ilq_ref = inv.f_ff * ioq + wn * inv.cf * vod + inv.kpv * (voq_ref - voq) + inv.kiv * b[PHI_Q];
            let vid = -wn * inv.lf * ilq + inv.kpc * (ild_ref - ild) + inv.kic * b[GAM_D];
            let viq = wn * inv.lf * ild + inv.kpc * (ilq_ref - ilq) + inv.kic * b[GAM_Q];
            db[DELTA] = w - w_com;
            db[PF] = inv.omega_c * (p - b[PF]);
            db[QF] = inv.omega_c * (q - b[QF]);
            db[PHI_D] = vod_ref - vod;
            db[PHI_Q] = voq_ref - voq;
            db[GAM_D] = ild_ref - ild;
            db[GAM_Q] = ilq_ref - ilq;
            db[IL_D] = (-inv.rlf * ild + vid - vod) * c.inv_lf + w * ilq;
            db[IL_Q] = (-inv.rlf * ilq + viq - voq) * c.inv_lf - w * ild;
            db[VO_D] = w * voq + (ild - iod) * c.inv_cf;
            db[VO_Q] = -w * vod + (ilq - ioq) * c.inv_cf;
            v_src[i] = C64::new(vod, voq) * C64::new(cos_d, sin_d);
            p_inst[i] = p;
        }
        // Bus voltages from d/dt(KCL) = 0.
        rhs.iter_mut().for_each(|v| *v = C64::ZERO);
        let jw = C64::new(0.0, w_com);
        for (i, (d, &(inv_l, r_l))) in net.dg.iter().zip(&c.dg).enumerate() {
            let f = (C64::new(r_l, w_com)) * cur(i) - v_src[i].scale(inv_l);
            rhs[d.bus] -= f;
        }
        let nl = net.line.len();
        for (k, (l, &(_, r_l))) in net.line.iter().zip(&c.line).enumerate() {
            let f = (C64::new(r_l, 0.0) + jw) * cur(n + k);
            rhs[l.from] += f;
            rhs[l.to] -= f;
        }
        for (k, (l, &(_, r_l))) in net.load.iter().zip(&c.load).enumerate() {
            rhs[l.bus] += (C64::new(r_l, 0.0) + jw) * cur(n + nl + k);
        }
        if m_inv.is_empty() {
            m.solve(rhs, work);
        } else {
            work.clear();
            work.extend_from_slice(rhs);
            rhs.iter_mut().for_each(|v| *v = C64::ZERO);
            for (col, &b) in m_inv.chunks_exact(rhs.len()).zip(work.iter()) {
                for (v, &mij) in rhs.iter_mut().zip(col) {
                    *v += b.scale(mij);
                }
            }
        }
        let v = &*rhs;
        let mut put = |k: usize, c: C64| {
            dx[off + 2 * k] = c.re;
            dx[off + 2 * k + 1] = c.im;
        };
        for (i, (d, &(inv_l, r_l))) in net.dg.iter().zip(&c.dg).enumerate() {
            put(i, (v_src[i] - v[d.bus]).scale(inv_l) - C64::new(r_l, w_com) * cur(i));
        }
        for (k, (l, &(inv_l, r_l))) in net.line.iter().zip(&c.line).enumerate() {
            put(n + k, (v[l.from] - v[l.to]).scale(inv_l) - C64::new(r_l, w_com) * cur(n + k));
        }
        for ((k, (l, &(inv_l, r_l))), &s) in net.load.iter().zip(&c.load).enumerate().zip(inp.scale) {
            put(n + nl + k, v[l.bus].scale(s * inv_l) - C64::new(r_l, w_com) * cur(n + nl + k));
        }
    }

    pub(crate) fn step(
        &mut self,
        net: &Network,
        inp: &Inputs<'_>,
        h: f64,
        solver: &DqSolver,
    ) -> Result<(), ModelError> {
        Self::factor_m(&mut self.m, &mut self.m_inv, &self.stamps, &mut self.m_scale, net, inp.scale)?;
        if !self.coef.fits(net) {
            self.coef = Coef::of(net);
        }
        let (c, m, m_inv, rhs, work, v_src, p_inst) =
            (&self.coef, &self.m, &self.m_inv, &mut self.rhs, &mut self.work, &mut self.v_src, &mut self.p_inst);
        let mut f = |x: &[f64], dx: &mut [f64]| Self::rhs(c, m, m_inv, rhs, work, v_src, p_inst, net, inp, x, dx);
        match *solver {
            DqSolver::Rk4 { h_max } => self.rk.advance(&mut self.x, h, substeps(h, h_max), |x, dx| {
                f(x, dx);
                Ok(())
            }),
            // Each DG's block reads the others only through the branch
            // currents (and DG1's frequency): W^-1 by blocks.
            DqSolver::RosW { rtol } => {
                let structure = Structure { blocks: (NX_DG, net.n_dg()), invariants: &self.kcl };
                self.ros.advance(&mut self.x, h, rtol, &self.nominal, inp.scale, structure, f)
            }
        }
    }

    /// What the adaptive integrator did so far.
    pub(crate) fn solver_counts(&self) -> SolverCounts {
        self.ros.counts
    }

    /// The rows of Kirchhoff's current law the integrator reduces by.
    #[cfg(test)]
    pub(crate) fn kcl_rows(&self) -> &[Vec<(usize, f64)>] {
        &self.kcl
    }

    /// The derivative at the current state (for tests of the rest point).
    #[cfg(test)]
    pub(crate) fn derivative(&mut self, net: &Network, inp: &Inputs<'_>) -> Result<Vec<f64>, ModelError> {
        self.evaluate_dx(net, inp)?;
        Ok(self.dx.clone())
    }

    /// `dx` = f(x) at the current state, into the buffer it had (no
    /// allocation per macro step); leaves the bus voltages in `rhs`.
    fn evaluate_dx(&mut self, net: &Network, inp: &Inputs<'_>) -> Result<(), ModelError> {
        Self::factor_m(&mut self.m, &mut self.m_inv, &self.stamps, &mut self.m_scale, net, inp.scale)?;
        if !self.coef.fits(net) {
            self.coef = Coef::of(net);
        }
        self.dx.resize(self.x.len(), 0.0);
        Self::rhs(
            &self.coef,
            &self.m,
            &self.m_inv,
            &mut self.rhs,
            &mut self.work,
            &mut self.v_src,
            &mut self.p_inst,
            net,
            inp,
            &self.x,
            &mut self.dx,
        );
        Ok(())
    }

    pub(crate) fn outputs(&mut self, net: &Network, inp: &Inputs<'_>, out: &mut Outputs) -> Result<(), ModelError> {
        self.evaluated_outputs(net, inp, out)?;
        self.state_outputs(net, inp, out);
        Ok(())
    }

    /// The outputs that read the state alone: every macro step.
    pub(crate) fn state_outputs(&self, net: &Network, inp: &Inputs<'_>, out: &mut Outputs) {
        let n = net.n_dg();
        let off = NX_DG * n;
        let x = &self.x;
        let cur = |k: usize| C64::new(x[off + 2 * k], x[off + 2 * k + 1]);
        out.clear_state_part();
        for (i, d) in net.dg.iter().enumerate() {
            let b = &x[NX_DG * i..NX_DG * (i + 1)];
            out.omega.push(inp.omega_n[i] - d.m_p * b[PF]);
            out.p.push(b[PF]);
            out.q.push(b[QF]);
            out.v_dg.push(b[VO_D].hypot(b[VO_Q]));
            out.delta.push(b[DELTA]);
        }
        let mut loss = 0.0;
        for (i, d) in net.dg.iter().enumerate() {
            loss += d.r * cur(i).norm_sqr();
        }
        for (k, l) in net.line.iter().enumerate() {
            loss += l.r * cur(n + k).norm_sqr();
        }
        out.p_loss = loss;
    }

    /// The outputs that need f at the state: the algebraic bus voltages,
    /// the load powers and the dx that Model Exchange and the derivative
    /// outputs report. A model evaluation of their own, so in
    /// co-simulation they wait until one of them is read.
    pub(crate) fn evaluated_outputs(
        &mut self,
        net: &Network,
        inp: &Inputs<'_>,
        out: &mut Outputs,
    ) -> Result<(), ModelError> {
        self.evaluate_dx(net, inp)?;
        let n = net.n_dg();
        let off = NX_DG * n;
        let x = &self.x;
        let cur = |k: usize| C64::new(x[off + 2 * k], x[off + 2 * k + 1]);
        out.clear_evaluated_part();
        out.p_inst.extend_from_slice(&self.p_inst);
        let v = &self.rhs;
        out.v_bus.extend(v.iter().map(|c| c.abs()));
        let nl = net.line.len();
        out.p_load.extend(net.load.iter().enumerate().map(|(k, l)| (v[l.bus] * cur(n + nl + k).conj()).re));
        Ok(())
    }
}

/// How the averaged dq fidelity integrates in co-simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) enum DqSolver {
    /// Classical RK4, equal substeps of at most h_max (s).
    Rk4 { h_max: f64 },
    /// ROS34PW2 with error control at relative tolerance rtol.
    RosW { rtol: f64 },
}

/// The number of states of the averaged dq fidelity.
pub(crate) fn state_count(net: &Network) -> usize {
    NX_DG * net.n_dg() + 2 * (net.n_dg() + net.line.len() + net.load.len())
}

/// Largest |x| of each state kind (a DG block's d and q axes together, all
/// branch currents together), floored at a millionth of the largest state so
/// that a kind at zero (v_oq, delta_1) does not ask for absolute zero error.
fn kind_scales(x: &[f64], n_dg: usize) -> Vec<f64> {
    let off = NX_DG * n_dg;
    let overall = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let pair = |k: usize| match k {
        PHI_D | PHI_Q => [PHI_D, PHI_Q],
        GAM_D | GAM_Q => [GAM_D, GAM_Q],
        IL_D | IL_Q => [IL_D, IL_Q],
        VO_D | VO_Q => [VO_D, VO_Q],
        k => [k, k],
    };
    let block_max: Vec<f64> = (0..NX_DG)
        .map(|k| {
            let kinds = pair(k);
            (0..n_dg).flat_map(|i| kinds.map(|q| x[NX_DG * i + q].abs())).fold(0.0f64, f64::max).max(1e-6 * overall)
        })
        .collect();
    let current = x[off..].iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-6 * overall);
    (0..x.len()).map(|j| if j < off { block_max[j % NX_DG] } else { current }).collect()
}

/// The states of x in order, for Model Exchange: what each is, and what
/// its derivative reads. A DG block reads itself, its feeder current and
/// its set-points (the angle also DG1's frequency); a branch current reads
/// the bus voltages, which the KCL solve makes depend on every current,
/// every DG voltage and angle, omega_com and every load scale.
pub(crate) fn state_layout(net: &Network) -> Vec<StateInfo> {
    const BLOCK: [(&str, &str, &str, &str); NX_DG] = [
        ("delta", "rad", "rad/s", "angle of the DG frame against DG1's"),
        ("P_f", "W", "W/s", "filtered active power (peak-dq, whatever power_convention says)"),
        ("Q_f", "var", "var/s", "filtered reactive power (peak-dq)"),
        ("phi_d", "V.s", "V", "voltage PI integrator, d axis"),
        ("phi_q", "V.s", "V", "voltage PI integrator, q axis"),
        ("gamma_d", "A.s", "A", "current PI integrator, d axis"),
        ("gamma_q", "A.s", "A", "current PI integrator, q axis"),
        ("i_ld", "A", "A/s", "filter inductor current, d axis"),
        ("i_lq", "A", "A/s", "filter inductor current, q axis"),
        ("v_od", "V", "V/s", "filter capacitor voltage, d axis"),
        ("v_oq", "V", "V/s", "filter capacitor voltage, q axis"),
    ];
    let n = net.n_dg();
    let off = NX_DG * n;
    let branches = n + net.line.len() + net.load.len();
    let mut states = Vec::with_capacity(off + 2 * branches);
    for i in 0..n {
        let own: Vec<Known> = (NX_DG * i..NX_DG * (i + 1))
            .chain([off + 2 * i, off + 2 * i + 1])
            .map(Known::State)
            .chain([Known::OmegaN(i), Known::VN(i)])
            .collect();
        for (k, &(name, unit, der, what)) in BLOCK.iter().enumerate() {
            let reads = match (k, i) {
                // delta_1' = omega_1 - omega_com is identically 0.
                (DELTA, 0) => vec![],
                (DELTA, _) => vec![Known::OmegaN(i), Known::State(NX_DG * i + PF), Known::OmegaN(0), Known::State(PF)],
                _ => own.clone(),
            };
            let what = format!("{what} of DG{}", i + 1);
            states.push(StateInfo::new(format!("dg[{}].{name}", i + 1), unit, der, what, reads));
        }
    }
    let network: Vec<Known> = (off..off + 2 * branches)
        .chain((0..n).flat_map(|i| [NX_DG * i + DELTA, NX_DG * i + VO_D, NX_DG * i + VO_Q]))
        .chain([PF])
        .map(Known::State)
        .chain([Known::OmegaN(0)])
        .chain((0..net.load.len()).map(Known::Scale))
        .collect();
    let names = (1..=n)
        .map(|i| (format!("feeder[{i}]"), format!("current from DG{i} through its coupling inductor and feeder")))
        .chain((1..=net.line.len()).map(|k| (format!("line[{k}]"), format!("current of line {k}, from -> to"))))
        .chain((1..=net.load.len()).map(|k| (format!("load[{k}]"), format!("current into load L{k}"))));
    for (name, what) in names {
        for part in ["re", "im"] {
            let what = format!("{what}, {part} part in the common frame (DG1's) (A, peak phase)");
            states.push(StateInfo::new(format!("{name}.i_{part}"), "A", "A/s", what, &network[..]));
        }
    }
    states
}
