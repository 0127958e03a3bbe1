//! Quantities derived once from the parameters (MODEL.md section 2).

use super::Params;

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
    pub fn new(_params: &Params) -> Self {
        todo!()
    }
}
