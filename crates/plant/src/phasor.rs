//! Phasor fidelity: the network is quasi-static (solved from its admittance
//! at the common frequency at every stage), the DGs keep their droop and
//! power-measurement dynamics. Per DG:
//!   delta_i' = omega_i - omega_com,      omega_i = omega_n_i - m_P_i P_f_i
//!   P_f_i'   = omega_c (P_i - P_f_i),    Q_f_i' = omega_c (Q_i - Q_f_i)
//!   E_i      = v_n_i - n_Q_i Q_f_i        (capacitor voltage magnitude)
//! omega_com = omega_1 (Pogaku's common frame, DG1's), so a droop steady
//! state at any common frequency is a rest point. The inner voltage loop is
//! taken as ideal: the capacitor voltage is E_i at angle delta_i.

use crate::exchange::{Known, Reads, StateInfo};
use crate::integrate::{substeps, Rk4};
use crate::network::{phasor_losses_and_loads, Network, PhasorFlow, PhasorNet};
use crate::powerflow::OperatingPoint;
use crate::sparse::C64;
use crate::{Inputs, Outputs};
use mgfmu_model::ModelError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Phasor {
    /// [delta_1..n, P_f_1..n, Q_f_1..n]
    x: Vec<f64>,
    pn: PhasorNet,
    flow: PhasorFlow,
    e_c: Vec<C64>,
    rk: Rk4,
    /// dx/dt at x as of the last `outputs` (what Model Exchange reports).
    dx: Vec<f64>,
}

fn omega_com(net: &Network, inp: &Inputs<'_>, x: &[f64]) -> f64 {
    let n = net.n_dg();
    inp.omega_n[0] - net.dg[0].m_p * x[n]
}

impl Phasor {
    pub(crate) fn from_operating_point(net: &Network, op: &OperatingPoint) -> Result<Phasor, ModelError> {
        let mut x = op.delta.clone();
        x.extend_from_slice(&op.p);
        x.extend_from_slice(&op.q);
        let dx = vec![0.0; x.len()];
        Ok(Phasor {
            x,
            pn: PhasorNet::for_simulation(net)?,
            flow: PhasorFlow::default(),
            e_c: Vec::new(),
            rk: Rk4::default(),
            dx,
        })
    }

    /// Solve the network for state x; leaves the flow in `self.flow`.
    fn network(
        pn: &mut PhasorNet,
        flow: &mut PhasorFlow,
        e_c: &mut Vec<C64>,
        net: &Network,
        inp: &Inputs<'_>,
        x: &[f64],
    ) -> Result<f64, ModelError> {
        let n = net.n_dg();
        let w = omega_com(net, inp, x);
        e_c.clear();
        for (i, d) in net.dg.iter().enumerate() {
            e_c.push(C64::from_polar(inp.v_n[i] - d.n_q * x[2 * n + i], x[i]));
        }
        pn.solve(net, w, inp.scale, e_c, flow)?;
        Ok(w)
    }

    pub(crate) fn step(&mut self, net: &Network, inp: &Inputs<'_>, h: f64, h_max: f64) -> Result<(), ModelError> {
        let n = net.n_dg();
        let wc = net.inv.omega_c;
        let (pn, flow, e_c) = (&mut self.pn, &mut self.flow, &mut self.e_c);
        self.rk.advance(&mut self.x, h, substeps(h, h_max), |x, dx| {
            let w = Self::network(pn, flow, e_c, net, inp, x)?;
            for (i, d) in net.dg.iter().enumerate() {
                let s = e_c[i] * flow.i_dg[i].conj();
                dx[i] = inp.omega_n[i] - d.m_p * x[n + i] - w;
                dx[n + i] = wc * (s.re - x[n + i]);
                dx[2 * n + i] = wc * (s.im - x[2 * n + i]);
            }
            Ok(())
        })
    }

    pub(crate) fn outputs(&mut self, net: &Network, inp: &Inputs<'_>, out: &mut Outputs) -> Result<(), ModelError> {
        let n = net.n_dg();
        let x = &self.x;
        let w = Self::network(&mut self.pn, &mut self.flow, &mut self.e_c, net, inp, x)?;
        let wc = net.inv.omega_c;
        self.dx.resize(x.len(), 0.0);
        out.clear();
        for (i, d) in net.dg.iter().enumerate() {
            // The right-hand side of `step`, at the state itself.
            let s = self.e_c[i] * self.flow.i_dg[i].conj();
            self.dx[i] = inp.omega_n[i] - d.m_p * x[n + i] - w;
            self.dx[n + i] = wc * (s.re - x[n + i]);
            self.dx[2 * n + i] = wc * (s.im - x[2 * n + i]);
            out.omega.push(inp.omega_n[i] - d.m_p * x[n + i]);
            out.p.push(x[n + i]);
            out.q.push(x[2 * n + i]);
            out.p_inst.push((self.e_c[i] * self.flow.i_dg[i].conj()).re);
            out.v_dg.push(self.e_c[i].abs());
            out.delta.push(x[i]);
        }
        out.v_bus.extend(self.flow.v_bus.iter().map(|v| v.abs()));
        out.p_loss = phasor_losses_and_loads(net, w, inp.scale, &self.flow, &mut out.p_load);
        Ok(())
    }
}

impl Phasor {
    pub(crate) fn x(&self) -> &[f64] {
        &self.x
    }

    pub(crate) fn x_mut(&mut self) -> &mut [f64] {
        &mut self.x
    }

    pub(crate) fn dx(&self) -> &[f64] {
        &self.dx
    }
}

/// The states of x in order, for Model Exchange: what each is, and what
/// its derivative reads.
pub(crate) fn state_layout(net: &Network) -> Vec<StateInfo> {
    let n = net.n_dg();
    let everything_the_network_sees: Vec<Known> = (0..n)
        .flat_map(|k| [Known::State(k), Known::State(2 * n + k), Known::VN(k)])
        .chain([Known::State(n), Known::OmegaN(0)])
        .chain((0..net.load.len()).map(Known::Scale))
        .collect();
    let mut states = Vec::with_capacity(3 * n);
    for i in 0..n {
        // delta_1' = omega_1 - omega_com is identically 0: DG1 is the frame.
        let reads = if i == 0 {
            vec![]
        } else {
            vec![Known::OmegaN(i), Known::State(n + i), Known::OmegaN(0), Known::State(n)]
        };
        let what = format!("angle of DG{}'s voltage against DG1's (rad)", i + 1);
        states.push(StateInfo::new(format!("dg[{}].delta", i + 1), "rad", "rad/s", what, reads));
    }
    for (k, (name, unit, der, what)) in
        [("P_f", "W", "W/s", "filtered active power"), ("Q_f", "var", "var/s", "filtered reactive power")]
            .into_iter()
            .enumerate()
    {
        for i in 0..n {
            let reads = Reads::extended(&everything_the_network_sees, Known::State((k + 1) * n + i));
            let what = format!("{what} of DG{} (peak-dq {unit}, whatever power_convention says)", i + 1);
            states.push(StateInfo::new(format!("dg[{}].{name}", i + 1), unit, der, what, reads));
        }
    }
    states
}
