//! Mechanical energy of a state (for docs/model.md section 10, check 5).
//!
//! With constant torques, constant stiffness (K_ma = 0) and no transmission error
//! excitation the system is conservative when every damping ratio is zero, and
//! `Energy::total` is its first integral: kinetic energy + support and coupling springs +
//! mesh potential 1/2 k_i f(delta_i)^2 + the potentials of the constant torques and of
//! gravity (minus their work).

use super::{GearModel, GEAR, PINION};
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
