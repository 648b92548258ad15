//! The electrical network of the plant: validation of `[electrical]`,
//! the per-unit-free data both fidelities use, and the sparse solves.
//!
//! Topology: each DG's filter capacitor (its output voltage v_o) reaches its
//! bus through the coupling inductor Lc (rLc) in series with its feeder;
//! nothing else connects between them, so the two are one series R-L
//! branch. Lines are series R-L between buses; loads are series R-L to
//! ground. There is no shunt capacitance at the buses, so with the DG
//! voltages known, the bus voltages follow from KCL alone.

use crate::config::{Electrical, PowerConvention};
use crate::sparse::{Ldl, C64};
use mgfmu_model::ModelError;
use serde::{Deserialize, Serialize};

/// Inner-loop and filter data of one averaged inverter (Pogaku et al. 2007).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Inverter {
    pub(crate) lf: f64,
    pub(crate) cf: f64,
    pub(crate) rlf: f64,
    pub(crate) omega_c: f64,
    pub(crate) kpv: f64,
    pub(crate) kiv: f64,
    pub(crate) kpc: f64,
    pub(crate) kic: f64,
    pub(crate) f_ff: f64,
    /// Nominal frequency used in the decoupling terms (omega*).
    pub(crate) omega_nom: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct DgSite {
    /// 0-based bus.
    pub(crate) bus: usize,
    /// Coupling inductor plus feeder, in series (ohm, H).
    pub(crate) r: f64,
    pub(crate) l: f64,
    pub(crate) m_p: f64,
    pub(crate) n_q: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct LineSite {
    pub(crate) from: usize,
    pub(crate) to: usize,
    pub(crate) r: f64,
    pub(crate) l: f64,
}

/// A constant-impedance load; at scale s its impedance is (r + j w l)/s.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct LoadSite {
    pub(crate) bus: usize,
    pub(crate) r: f64,
    pub(crate) l: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Network {
    pub n_bus: usize,
    pub(crate) dg: Vec<DgSite>,
    pub(crate) line: Vec<LineSite>,
    pub(crate) load: Vec<LoadSite>,
    pub(crate) inv: Inverter,
    pub(crate) omega_star: f64,
    pub(crate) v_ref: f64,
    pub(crate) convention: PowerConvention,
}

fn positive(what: String, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(format!("plant: {what} = {v} must be positive and finite")))
    }
}

fn non_negative(what: String, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ModelError::new(format!("plant: {what} = {v} must be non-negative and finite")))
    }
}

impl Network {
    /// Validate the `[electrical]` section and derive the branch data.
    pub(crate) fn new(omega_star: f64, e: &Electrical) -> Result<Network, ModelError> {
        let nb = e.buses;
        if nb == 0 {
            return Err(ModelError::new("plant: electrical.buses = 0, the network has no bus"));
        }
        if e.dg.is_empty() {
            return Err(ModelError::new("plant: the network has no DG"));
        }
        let bus_of = |what: String, b: usize| -> Result<usize, ModelError> {
            if b == 0 || b > nb {
                Err(ModelError::new(format!("plant: {what} is on bus {b}, which is not one of the buses 1..={nb}")))
            } else {
                Ok(b - 1)
            }
        };
        let omega_star = positive("omega_star".into(), omega_star)?;
        let inv = Inverter {
            lf: positive("electrical.lf".into(), e.lf)?,
            cf: positive("electrical.cf".into(), e.cf)?,
            rlf: non_negative("electrical.rlf".into(), e.rlf)?,
            omega_c: positive("electrical.omega_c".into(), e.omega_c)?,
            kpv: non_negative("electrical.kpv".into(), e.kpv)?,
            kiv: positive("electrical.kiv".into(), e.kiv)?,
            kpc: non_negative("electrical.kpc".into(), e.kpc)?,
            kic: positive("electrical.kic".into(), e.kic)?,
            f_ff: non_negative("electrical.f_ff".into(), e.f_ff)?,
            omega_nom: omega_star,
        };
        let lc = positive("electrical.lc".into(), e.lc)?;
        let rlc = non_negative("electrical.rlc".into(), e.rlc)?;
        let v_ref = positive("electrical.v_ref".into(), e.v_ref)?;
        let v_ll = positive("electrical.v_rated_ll".into(), e.v_rated_ll)?;
        let mut dg = Vec::with_capacity(e.dg.len());
        for (i, d) in e.dg.iter().enumerate() {
            let who = format!("DG{} ({})", i + 1, d.name);
            let fname =
                if d.feeder.name.is_empty() { "feeder".to_string() } else { format!("feeder {}", d.feeder.name) };
            dg.push(DgSite {
                bus: bus_of(who.clone(), d.bus)?,
                r: rlc + positive(format!("{who} {fname} resistance r"), d.feeder.r)?,
                l: lc + positive(format!("{who} {fname} inductance l"), d.feeder.l)?,
                m_p: positive(format!("{who} droop m_p"), d.m_p)?,
                n_q: non_negative(format!("{who} droop n_q"), d.n_q)?,
            });
        }
        let mut line = Vec::with_capacity(e.line.len());
        for (k, l) in e.line.iter().enumerate() {
            let who = format!("line {} ({})", k + 1, l.name);
            let from = bus_of(format!("{who} end `from`"), l.from)?;
            let to = bus_of(format!("{who} end `to`"), l.to)?;
            if from == to {
                return Err(ModelError::new(format!("plant: {who} connects bus {} to itself", l.from)));
            }
            line.push(LineSite {
                from,
                to,
                r: positive(format!("{who} resistance r"), l.r)?,
                l: positive(format!("{who} inductance l"), l.l)?,
            });
        }
        let mut load = Vec::with_capacity(e.load.len());
        for (k, l) in e.load.iter().enumerate() {
            let who = format!("load {} ({})", k + 1, l.name);
            let bus = bus_of(who.clone(), l.bus)?;
            // A series R-L branch needs both parts: a load with q = 0 would
            // be an algebraic branch the dq model cannot carry.
            let p = positive(format!("{who} active power p (series R-L needs p > 0)"), l.p)?;
            let q = positive(format!("{who} reactive power q (series R-L needs q > 0)"), l.q)?;
            // Z = V_ll^2 / conj(S) for the three-phase rated power.
            let z = v_ll * v_ll / (p * p + q * q);
            load.push(LoadSite { bus, r: z * p, l: z * q / omega_star });
        }
        let net = Network { n_bus: nb, dg, line, load, inv, omega_star, v_ref, convention: e.power_convention };
        net.check_connected()?;
        Ok(net)
    }

    fn check_connected(&self) -> Result<(), ModelError> {
        let mut root: Vec<usize> = (0..self.n_bus).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        for l in &self.line {
            let (a, b) = (find(&mut root, l.from), find(&mut root, l.to));
            root[a] = b;
        }
        let r0 = find(&mut root, 0);
        let cut: Vec<String> =
            (0..self.n_bus).filter(|&b| find(&mut root, b) != r0).map(|b| (b + 1).to_string()).collect();
        if !cut.is_empty() {
            let shown: Vec<&str> = cut.iter().take(10).map(|s| s.as_str()).collect();
            return Err(ModelError::new(format!(
                "plant: the network is disconnected: bus(es) {}{} cannot be reached from bus 1 over the lines",
                shown.join(", "),
                if cut.len() > 10 { ", ..." } else { "" }
            )));
        }
        Ok(())
    }

    pub fn n_dg(&self) -> usize {
        self.dg.len()
    }

    /// The off-diagonal pattern of every bus matrix (admittance and inductance).
    fn bus_pattern(&self) -> Vec<(usize, usize)> {
        self.line.iter().map(|l| (l.from, l.to)).collect()
    }

    pub fn analyse(&self) -> Ldl {
        Ldl::analyse(self.n_bus, &self.bus_pattern())
    }
}

/// Storage slots of every branch's entries in a bus matrix factor.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Stamps {
    dg: Vec<usize>,
    /// (from, from), (to, to), (from, to)
    line: Vec<[usize; 3]>,
    load: Vec<usize>,
}

impl Stamps {
    pub(crate) fn new(net: &Network, ldl: &Ldl) -> Result<Stamps, ModelError> {
        let slot = |i: usize, j: usize| {
            ldl.slot(i, j).ok_or_else(|| {
                ModelError::new(format!("plant: bus pair ({}, {}) missing from the matrix pattern", i + 1, j + 1))
            })
        };
        Ok(Stamps {
            dg: net.dg.iter().map(|d| slot(d.bus, d.bus)).collect::<Result<_, _>>()?,
            line: net
                .line
                .iter()
                .map(|l| Ok([slot(l.from, l.from)?, slot(l.to, l.to)?, slot(l.from, l.to)?]))
                .collect::<Result<_, ModelError>>()?,
            load: net.load.iter().map(|l| slot(l.bus, l.bus)).collect::<Result<_, _>>()?,
        })
    }

    /// Assemble sum over branches of y_k e e^T, given each branch's admittance.
    pub(crate) fn assemble(
        &self,
        ldl: &mut Ldl,
        dg: impl Iterator<Item = C64>,
        line: impl Iterator<Item = C64>,
        load: impl Iterator<Item = C64>,
    ) {
        ldl.clear();
        for (&s, y) in self.dg.iter().zip(dg) {
            ldl.add(s, y);
        }
        for (s, y) in self.line.iter().zip(line) {
            ldl.add(s[0], y);
            ldl.add(s[1], y);
            ldl.add(s[2], -y);
        }
        for (&s, y) in self.load.iter().zip(load) {
            ldl.add(s, y);
        }
    }
}

/// Admittance of a series R-L branch at frequency omega.
pub(crate) fn y_rl(r: f64, l: f64, omega: f64) -> C64 {
    C64::new(r, omega * l).inv()
}

/// The quasi-static network at one frequency: bus admittance matrix with
/// the DGs' series branches to their (known) source voltages, factored.
///
/// With a `near_budget` (the phasor plant above [`NEAR_FREQUENCY_ABOVE_DGS`]
/// DGs, where a factorization costs many solves), a solve at a frequency
/// omega other than the factor's omega_f (same load scales) does not
/// refactor: it iterates v <- Y(omega_f)^-1 (b - dY v), dY = Y(omega) -
/// Y(omega_f) applied branch by branch, to round-off. The common frequency
/// moves a little between RK4 stages, so |dY| / |Y| is about
/// |omega - omega_f| / omega and about three solves replace a factorization
/// (at 10,000 DGs the factorization costs 19 solves; at 1024 DGs 1.3, where
/// it is not worth it). Off, every new frequency is refactored: the small
/// systems' results (the recorded case studies) stay the same to the last
/// bit.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct PhasorNet {
    ldl: Ldl,
    stamps: Stamps,
    /// (omega, load scales) of the current factorisation.
    key: Option<(f64, Vec<f64>)>,
    work: Vec<C64>,
    rhs: Vec<C64>,
    /// Iterations a near-frequency solve may take before the factor is
    /// renewed at the next new frequency; 0: never solve near a frequency.
    #[serde(default)]
    near_budget: usize,
    /// The last near-frequency solve exceeded the budget: refactor at the
    /// next new frequency.
    #[serde(default)]
    stale: bool,
    #[serde(skip)]
    near: NearScratch,
}

/// Above this many DGs the phasor plant solves near the factor's frequency
/// by iteration (the power flow's sparse Newton starts at the same size).
pub(crate) const NEAR_FREQUENCY_ABOVE_DGS: usize = 16;

/// An iteration (a solve and a sweep over the branches) costs about 1.5
/// solves, and a near-frequency solve may spend half a factorization: the
/// budget is a third of the factorization's cost in solves. Typical solves
/// take three iterations (|omega - omega_f| / omega about 1e-5 between
/// stages), so a smaller budget turns the iteration off.
const NEAR_MIN_BUDGET: usize = 3;
/// Beyond this, or when the iteration contracts by less than
/// [`NEAR_SLOW_CONTRACTION`] per step, the solve is abandoned for a
/// refactorization.
const NEAR_MAX_ITERATIONS: usize = 12;
const NEAR_SLOW_CONTRACTION: f64 = 0.3;

/// Work vectors of the near-frequency solve (per-branch admittance changes,
/// the right-hand side, the iterate).
#[derive(Debug, Clone, Default)]
struct NearScratch {
    dy_dg: Vec<C64>,
    dy_line: Vec<C64>,
    dy_load: Vec<C64>,
    b: Vec<C64>,
    v: Vec<C64>,
    /// The branches' admittances at the factor's frequency (loads unscaled),
    /// and that frequency: a near solve computes only those at its own
    /// (at 10,000 DGs, 35,000 complex inversions a solve fewer). Derived
    /// from the factor's key: rebuilt when its frequency differs.
    at: Option<f64>,
    y_f_dg: Vec<C64>,
    y_f_line: Vec<C64>,
    y_f_load: Vec<C64>,
}

impl NearScratch {
    fn admittances_at(&mut self, net: &Network, omega_f: f64) {
        if self.at == Some(omega_f) {
            return;
        }
        self.y_f_dg.clear();
        self.y_f_dg.extend(net.dg.iter().map(|d| y_rl(d.r, d.l, omega_f)));
        self.y_f_line.clear();
        self.y_f_line.extend(net.line.iter().map(|l| y_rl(l.r, l.l, omega_f)));
        self.y_f_load.clear();
        self.y_f_load.extend(net.load.iter().map(|l| y_rl(l.r, l.l, omega_f)));
        self.at = Some(omega_f);
    }
}

fn max_abs(v: &[C64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.re.abs()).max(x.im.abs()))
}

/// Network quantities at one instant (peak phasors in the common frame).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct PhasorFlow {
    pub(crate) v_bus: Vec<C64>,
    /// Current from each DG's capacitor into its feeder.
    pub(crate) i_dg: Vec<C64>,
}

impl PhasorNet {
    pub(crate) fn new(net: &Network) -> Result<PhasorNet, ModelError> {
        let ldl = net.analyse();
        let stamps = Stamps::new(net, &ldl)?;
        Ok(PhasorNet {
            ldl,
            stamps,
            key: None,
            work: Vec::new(),
            rhs: vec![C64::ZERO; net.n_bus],
            near_budget: 0,
            stale: false,
            near: NearScratch::default(),
        })
    }

    /// As [`PhasorNet::new`], solving near the factor's frequency by
    /// iteration when the network has more than
    /// [`NEAR_FREQUENCY_ABOVE_DGS`] DGs and its factorization is costly.
    pub(crate) fn for_simulation(net: &Network) -> Result<PhasorNet, ModelError> {
        let mut pn = PhasorNet::new(net)?;
        let budget = (pn.ldl.factor_cost_in_solves() / 3.0).floor() as usize;
        if net.n_dg() > NEAR_FREQUENCY_ABOVE_DGS && budget >= NEAR_MIN_BUDGET {
            pn.near_budget = budget.min(NEAR_MAX_ITERATIONS);
        }
        Ok(pn)
    }

    /// The factor's frequency, when it can serve `omega` by iteration.
    fn near_factor(&self, omega: f64, scale: &[f64]) -> Option<f64> {
        let (w, s) = self.key.as_ref()?;
        let usable = self.near_budget > 0
            && !self.stale
            && *w != omega
            && s.as_slice() == scale
            && self.ldl.is_factored()
            && (omega - w).abs() <= 1e-2 * w.abs();
        usable.then_some(*w)
    }

    /// Solve Y(omega) v = b with the factor of Y(omega_f) into `self.rhs`:
    /// v_0 = Y_f^-1 b, v_k+1 = Y_f^-1 (b - dY v_k). Stops when the error
    /// left, estimated from the contraction of the updates, is below
    /// round-off of v; `false` when it converges too slowly (the caller
    /// refactors).
    /// `y_dg`: the DGs' series admittances at omega.
    fn solve_near(&mut self, net: &Network, omega: f64, omega_f: f64, scale: &[f64], y_dg: &[C64]) -> bool {
        let near = &mut self.near;
        near.admittances_at(net, omega_f);
        near.dy_dg.clear();
        near.dy_dg.extend(y_dg.iter().zip(&near.y_f_dg).map(|(&y, &y_f)| y - y_f));
        near.dy_line.clear();
        near.dy_line.extend(net.line.iter().zip(&near.y_f_line).map(|(l, &y_f)| y_rl(l.r, l.l, omega) - y_f));
        near.dy_load.clear();
        near.dy_load.extend(
            net.load
                .iter()
                .zip(&near.y_f_load)
                .zip(scale)
                .map(|((l, &y_f), &s)| (y_rl(l.r, l.l, omega) - y_f).scale(s)),
        );
        near.b.clear();
        near.b.extend_from_slice(&self.rhs);
        self.ldl.solve(&mut self.rhs, &mut self.work);
        let mut previous = max_abs(&self.rhs);
        for k in 1..=NEAR_MAX_ITERATIONS {
            near.v.clear();
            near.v.extend_from_slice(&self.rhs);
            let (v, r) = (&near.v, &mut self.rhs);
            r.copy_from_slice(&near.b);
            for (d, &dy) in net.dg.iter().zip(&near.dy_dg) {
                r[d.bus] -= dy * v[d.bus];
            }
            for (l, &dy) in net.line.iter().zip(&near.dy_line) {
                let i = dy * (v[l.from] - v[l.to]);
                r[l.from] -= i;
                r[l.to] += i;
            }
            for (l, &dy) in net.load.iter().zip(&near.dy_load) {
                r[l.bus] -= dy * v[l.bus];
            }
            self.ldl.solve(r, &mut self.work);
            let size = max_abs(r);
            let update = r.iter().zip(v).fold(0.0_f64, |m, (a, b)| m.max((a.re - b.re).abs()).max((a.im - b.im).abs()));
            // The first update's ratio to v estimates the contraction
            // |Y_f^-1 dY|; later ones, the ratio of successive updates.
            let rho = update / previous;
            previous = update;
            let at_round_off = update <= 4.0 * f64::EPSILON * size;
            if update == 0.0 || at_round_off || (rho < 1.0 && rho * update / (1.0 - rho) <= f64::EPSILON * size) {
                self.stale = k > self.near_budget;
                return true;
            }
            if rho > NEAR_SLOW_CONTRACTION {
                return false;
            }
        }
        false
    }

    fn refactor(&mut self, net: &Network, omega: f64, scale: &[f64]) -> Result<(), ModelError> {
        if let Some((w, s)) = &mut self.key {
            if *w == omega && s.as_slice() == scale && self.ldl.is_factored() {
                return Ok(());
            }
        }
        self.stamps.assemble(
            &mut self.ldl,
            net.dg.iter().map(|d| y_rl(d.r, d.l, omega)),
            net.line.iter().map(|l| y_rl(l.r, l.l, omega)),
            net.load.iter().zip(scale).map(|(l, &s)| y_rl(l.r, l.l, omega).scale(s)),
        );
        self.ldl.factor().map_err(|b| {
            ModelError::new(format!(
                "plant: the network admittance is singular at bus {} (omega = {omega} rad/s)",
                b + 1
            ))
        })?;
        match &mut self.key {
            Some((w, s)) => {
                *w = omega;
                s.clear();
                s.extend_from_slice(scale);
            }
            None => self.key = Some((omega, scale.to_vec())),
        }
        Ok(())
    }

    /// Bus voltages and DG currents for DG source voltages `e` (common frame).
    pub(crate) fn solve(
        &mut self,
        net: &Network,
        omega: f64,
        scale: &[f64],
        e: &[C64],
        out: &mut PhasorFlow,
    ) -> Result<(), ModelError> {
        let near = self.near_factor(omega, scale);
        if near.is_none() {
            self.refactor(net, omega, scale)?;
        }
        self.rhs.iter_mut().for_each(|v| *v = C64::ZERO);
        // i_dg holds each DG's series admittance until the currents are known.
        out.i_dg.clear();
        for (d, &ei) in net.dg.iter().zip(e) {
            let y = y_rl(d.r, d.l, omega);
            self.rhs[d.bus] += y * ei;
            out.i_dg.push(y);
        }
        match near {
            Some(omega_f) => {
                if !self.solve_near(net, omega, omega_f, scale, &out.i_dg) {
                    // Too far from the factor: refactor here, solve directly.
                    self.rhs.copy_from_slice(&self.near.b);
                    self.refactor(net, omega, scale)?;
                    self.ldl.solve(&mut self.rhs, &mut self.work);
                }
            }
            None => {
                self.stale = false;
                self.ldl.solve(&mut self.rhs, &mut self.work);
            }
        }
        out.v_bus.clear();
        out.v_bus.extend_from_slice(&self.rhs);
        for ((d, &ei), i) in net.dg.iter().zip(e).zip(out.i_dg.iter_mut()) {
            *i = *i * (ei - out.v_bus[d.bus]);
        }
        Ok(())
    }
}

/// Losses (peak-dq convention, W) in the DG series branches and the lines
/// of a phasor flow; its load powers into `loads`.
pub(crate) fn phasor_losses_and_loads(
    net: &Network,
    omega: f64,
    scale: &[f64],
    flow: &PhasorFlow,
    loads: &mut Vec<f64>,
) -> f64 {
    let mut loss = 0.0;
    for (d, i) in net.dg.iter().zip(&flow.i_dg) {
        loss += d.r * i.norm_sqr();
    }
    for l in &net.line {
        let i = y_rl(l.r, l.l, omega) * (flow.v_bus[l.from] - flow.v_bus[l.to]);
        loss += l.r * i.norm_sqr();
    }
    loads.clear();
    loads.extend(net.load.iter().zip(scale).map(|(l, &s)| {
        let v = flow.v_bus[l.bus];
        (v * (y_rl(l.r, l.l, omega).scale(s) * v).conj()).re
    }));
    loss
}

#[cfg(test)]
mod tests {
    use super::*;

    fn largest_difference(a: &PhasorFlow, b: &PhasorFlow) -> f64 {
        let scale = max_abs(&b.v_bus).max(max_abs(&b.i_dg));
        let d = |x: &[C64], y: &[C64]| x.iter().zip(y).map(|(p, q)| (*p - *q).abs()).fold(0.0, f64::max);
        d(&a.v_bus, &b.v_bus).max(d(&a.i_dg, &b.i_dg)) / scale
    }

    /// The near-frequency solve agrees with a refactorization at every
    /// frequency to round-off: small moves keep the factor, large ones and
    /// new load scales refactor; off (4 DGs) nothing changes.
    #[test]
    fn near_frequency_solves_agree_with_refactoring() {
        let net = crate::testing::replicated_network(10);
        let n = net.n_dg();
        let e: Vec<C64> =
            (0..n).map(|i| C64::from_polar(net.v_ref * (1.0 + 0.01 * i as f64 / n as f64), 0.002 * i as f64)).collect();
        // Its factorization is cheap (no budget of its own): the iteration
        // is forced on to test it.
        let mut near = PhasorNet::new(&net).unwrap();
        near.near_budget = NEAR_MAX_ITERATIONS;
        let mut direct = PhasorNet::new(&net).unwrap();
        let w0 = net.omega_star;
        let rated = vec![1.0; net.load.len()];
        let heavy = vec![1.5; net.load.len()];
        let mut kept = 0;
        for (dw, scale) in [
            (0.0, &rated),
            (1e-9, &rated),
            (1e-6, &rated),
            (-1e-4, &rated),
            (0.01, &rated),
            (0.5, &rated),
            (-2.7, &rated),
            (-2.7, &heavy),
            (-2.6, &heavy),
            (20.0, &heavy),
        ] {
            let factor_before = near.key.as_ref().map(|k| k.0);
            let (mut a, mut b) = (PhasorFlow::default(), PhasorFlow::default());
            near.solve(&net, w0 + dw, scale, &e, &mut a).unwrap();
            direct.solve(&net, w0 + dw, scale, &e, &mut b).unwrap();
            let diff = largest_difference(&a, &b);
            assert!(diff < 1e-12, "omega* + {dw}, scale {}: relative difference {diff:e}", scale[0]);
            if factor_before.is_some() && near.key.as_ref().map(|k| k.0) == factor_before {
                kept += 1;
            }
        }
        // The factor of omega* served the small moves (and the repeat after
        // the first); the 20 rad/s jump and the new scales refactored.
        assert!(kept >= 5, "the factor was kept for {kept} solves");
        assert_eq!(near.key.as_ref().map(|k| k.0), Some(w0 + 20.0));

        let small = crate::testing::reference_network();
        assert_eq!(PhasorNet::for_simulation(&small).unwrap().near_budget, 0);
    }
}
