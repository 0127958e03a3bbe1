//! Quantities derived once from the parameters (docs/model.md section 2).

use super::Params;
use crate::math;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// Transverse pressure angle alpha_t (rad).
    pub alpha_t: f64,
    /// Reference radii r (pinion), R (gear) (m).
    pub r_pinion: f64,
    pub r_gear: f64,
    /// Base radii r_b, R_b (m).
    pub rb_pinion: f64,
    pub rb_gear: f64,
    /// Mass of one half, m_pi, m_gi (kg).
    pub m_pinion_half: f64,
    pub m_gear_half: f64,
    /// Polar inertia of one half, J_pi, J_gi (kg m^2).
    pub j_pinion_half: f64,
    pub j_gear_half: f64,
    /// Equivalent mass of one helix mesh m_e (kg).
    pub m_e: f64,
    /// w_n = sqrt(K_mn / m_e) (rad/s).
    pub w_n: f64,
    /// Mesh frequency at the nominal speed, w_h = z_p Omega_0 (rad/s).
    pub w_h: f64,
}

impl Geometry {
    /// docs/model.md section 2. `params` should be valid (`Params::validate`); the formulas
    /// themselves do not check.
    pub fn new(params: &Params) -> Self {
        let cos_beta = math::cos(params.beta);
        let alpha_t = math::atan(math::tan(params.alpha_n) / cos_beta);
        let r_pinion = params.m_n * params.z_p as f64 / (2.0 * cos_beta);
        let r_gear = params.m_n * params.z_g as f64 / (2.0 * cos_beta);
        let rb_pinion = r_pinion * math::cos(alpha_t);
        let rb_gear = r_gear * math::cos(alpha_t);
        let m_pinion_half = params.m_p / 2.0;
        let m_gear_half = params.m_g / 2.0;
        let j_pinion_half = m_pinion_half * r_pinion * r_pinion / 2.0;
        let j_gear_half = m_gear_half * r_gear * r_gear / 2.0;
        let m_e = 1.0 / (rb_pinion * rb_pinion / j_pinion_half + rb_gear * rb_gear / j_gear_half);
        let w_n = (params.k_mn / m_e).sqrt();
        let w_h = params.z_p as f64 * params.speed;
        Geometry {
            alpha_t,
            r_pinion,
            r_gear,
            rb_pinion,
            rb_gear,
            m_pinion_half,
            m_gear_half,
            j_pinion_half,
            j_gear_half,
            m_e,
            w_n,
            w_h,
        }
    }

    /// Base-radius ratio r_b / R_b (= z_p / z_g): the gear turns this much per pinion
    /// radian in rigid rolling.
    pub fn ratio(&self) -> f64 {
        self.rb_pinion / self.rb_gear
    }

    /// Inertia of the rigid pair reduced to the pinion, J_p + J_g (r_b / R_b)^2, whole
    /// wheels (kg m^2).
    pub fn reduced_inertia(&self) -> f64 {
        let n = self.ratio();
        2.0 * self.j_pinion_half + 2.0 * self.j_gear_half * n * n
    }
}
