//! Mechanical energy of a state (for docs/model.md section 10, check 5).
//!
//! With constant torques, constant stiffness (K_ma = 0) and no transmission error
//! excitation the system is conservative when every damping ratio is zero, and
//! `Energy::total` is its first integral: kinetic energy + support and coupling springs +
//! mesh potential 1/2 k_i f(delta_i)^2 + the potentials of the constant torques and of
//! gravity (minus their work).

use super::friction::SpurLines;
use super::{ContactModes, GearModel, GEAR, PINION};
use super::{Torques, N_DOF, N_STATES};

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// 1/2 m (y'^2 + z'^2) + 1/2 J th'^2 over the four halves (J).
    pub kinetic: f64,
    /// Supports and couplings of the halves (J).
    pub springs: f64,
    /// 1/2 k_i f(delta_i)^2 over both helices (J).
    pub mesh: f64,
    /// Potential of the torques and of gravity: -(sum T_pi th_pi - T_gi th_gi + m g y).
    pub external: f64,
    pub total: f64,
}

impl GearModel {
    /// The energy of state `y` at time `t` under constant `torques`.
    pub fn energy(&self, t: f64, y: &[f64; N_STATES], torques: Torques) -> Energy {
        let p = self.params();
        let geo = self.geometry();
        let (mp, mg, jp, jg) = (
            geo.m_pinion_half,
            geo.m_gear_half,
            geo.j_pinion_half,
            geo.j_gear_half,
        );
        let v = N_DOF;
        let mut e = Energy::default();
        for i in 0..2 {
            let (pi, gi) = (PINION[i], GEAR[i]);
            e.kinetic += 0.5 * mp * (y[v + pi].powi(2) + y[v + pi + 1].powi(2))
                + 0.5 * jp * y[v + pi + 2].powi(2)
                + 0.5 * mg * (y[v + gi].powi(2) + y[v + gi + 1].powi(2))
                + 0.5 * jg * y[v + gi + 2].powi(2);
            e.springs += 0.5
                * (p.k_py * y[pi].powi(2)
                    + p.k_pz * y[pi + 1].powi(2)
                    + p.k_gy * y[gi].powi(2)
                    + p.k_gz * y[gi + 1].powi(2));
            let m = self.mesh(i, t, y);
            e.mesh += 0.5 * m.k * m.f * m.f;
            e.external -= 0.5 * torques.motor * y[pi + 2] - 0.5 * torques.load * y[gi + 2]
                + p.g * (mp * y[pi] + mg * y[gi]);
        }
        let (pl, pr, gl, gr) = (PINION[0], PINION[1], GEAR[0], GEAR[1]);
        e.springs += 0.5
            * (p.k_plr * (y[pl + 1] - y[pr + 1]).powi(2)
                + p.k_glr * (y[gl + 1] - y[gr + 1]).powi(2)
                + p.k_pt * (y[pl + 2] - y[pr + 2]).powi(2)
                + p.k_gt * (y[gl + 2] - y[gr + 2]).powi(2));
        e.total = e.kinetic + e.springs + e.mesh + e.external;
        e
    }
}

/// The power flows of a state in held modes (docs/model.md section 12, "Power balance"):
/// with E = `stored_energy`, dE/dt = torques - dampers - friction + excitation exactly,
/// between the switches of the contact modes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerFlows {
    /// Work rate of the torques, T_p (w_pl + w_pr) / 2 - T_g (w_gl + w_gr) / 2 (W).
    pub torques: f64,
    /// Dissipated in the supports', the couplings' and the mesh's dampers (W).
    pub dampers: f64,
    /// Dissipated by friction at the teeth (W).
    pub friction: f64,
    /// Work rate of the mesh excitation: the time-varying stiffness and the transmission
    /// error, 1/2 dk/dt f^2 (in contact) - F de/dt (W).
    pub excitation: f64,
}

impl GearModel {
    /// Kinetic energy, the supports' and couplings' springs, gravity's potential and the
    /// elastic energy of the meshes that carry their spring force in `modes`, 1/2 k f^2
    /// (J): no potential of the torques, whose work `PowerFlows::torques` counts.
    pub fn stored_energy(&self, modes: ContactModes, t: f64, y: &[f64; N_STATES]) -> f64 {
        let e = self.energy(t, y, Torques::ZERO);
        let b = self.branches(modes);
        let m = self.meshes(t, y, modes);
        let elastic: f64 = (0..2)
            .map(|i| b.active[i] * b.spring[i] * 0.5 * m.k[i] * m.f[i] * m.f[i])
            .sum();
        e.kinetic + e.springs + e.external + elastic
    }

    /// The power flows of `y` at `t` in `modes` with the friction's `spur` lines, under
    /// `torques` (docs/model.md section 12).
    pub fn power_flows(
        &self,
        modes: ContactModes,
        spur: [SpurLines; 2],
        t: f64,
        y: &[f64; N_STATES],
        torques: Torques,
    ) -> PowerFlows {
        let geo = self.geometry();
        let c = &self.coeffs;
        let v = N_DOF;
        let (mp, mg) = (geo.m_pinion_half, geo.m_gear_half);
        let mut dampers = 0.0;
        let mut rate = 0.0;
        for i in 0..2 {
            let (pi, gi) = (PINION[i], GEAR[i]);
            rate += 0.5 * torques.motor * y[v + pi + 2] - 0.5 * torques.load * y[v + gi + 2];
            dampers += mp * (c.cpy * y[v + pi].powi(2) + c.cpz * y[v + pi + 1].powi(2))
                + mg * (c.cgy * y[v + gi].powi(2) + c.cgz * y[v + gi + 1].powi(2));
        }
        let (pl, pr, gl, gr) = (PINION[0], PINION[1], GEAR[0], GEAR[1]);
        // The couplings' dampers act on the relative axial velocity, on each half.
        dampers += mp * c.cplr * (y[v + pl + 1] - y[v + pr + 1]).powi(2)
            + mg * c.cglr * (y[v + gl + 1] - y[v + gr + 1]).powi(2);
        let b = self.branches(modes);
        let m = self.meshes(t, y, modes);
        let (_, _, de) = self.excitations_of(t, y);
        let k_rate = self.stiffness_rates(t, y);
        let mut excitation = 0.0;
        for i in 0..2 {
            dampers += b.active[i] * m.c[i] * m.rate[i] * m.rate[i];
            excitation +=
                b.active[i] * b.spring[i] * 0.5 * k_rate[i] * m.f[i] * m.f[i] - m.force[i] * de[i];
        }
        let loss = self.mesh_powers(modes, spur, t, y, torques).losses;
        PowerFlows {
            torques: rate,
            dampers,
            friction: loss[0] + loss[1],
            excitation,
        }
    }
}

impl GearModel {
    /// dk_i/dt along the motion (docs/model.md section 12, the power balance): the phase's
    /// rate times the derivative of the law in the phase. Not on the hot path.
    pub fn stiffness_rates(&self, t: f64, y: &[f64; N_STATES]) -> [f64; 2] {
        let c = &self.coeffs;
        if !c.varying_k {
            return [0.0; 2];
        }
        let (phase, dphase) = self.phases(t, y);
        let lines = self.geometry.contact_lines(&self.params);
        [0, 1].map(|i| {
            let psi = phase[i] + c.helix[i].phi_k;
            if c.iso {
                let slope: f64 = (0..lines.n)
                    .map(|j| {
                        let (a, b) = lines.harmonics[j];
                        let k = (j + 1) as f64;
                        let (s, co) = crate::math::sin_cos(k * psi);
                        k * (b * co - a * s)
                    })
                    .sum();
                c.k_mn * slope * dphase[i]
            } else {
                c.k_ma * crate::math::cos(psi) * dphase[i]
            }
        })
    }
}
