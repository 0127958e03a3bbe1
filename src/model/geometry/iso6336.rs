//! The mean mesh stiffness of one helix by ISO 6336-1, method B (docs/model.md section
//! 11, "Mean stiffness"), and the ISO main resonance speed.

use super::involute::Involute;
use crate::math;
use crate::model::Params;
use std::f64::consts::PI;

/// C1..C9 of the regression for q' (ISO 6336-1, equation of q').
const C: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];
/// Correction factor C_M between theory and measurement.
const C_M: f64 = 0.8;
/// Young's modulus of the regression's steel, E_st (Pa).
pub const E_STEEL: f64 = 206e9;
/// Line load (N/mm) below which the single stiffness is reduced (ISO 6336-1).
const LIGHT_LOAD: f64 = 100.0;
/// Smallest line load (N/mm) taken in the light-load factor: at no load the factor
/// (w / 100)^0.25 would make the stiffness vanish (docs/decisions.md, "ISO 6336 stiffness").
pub const LIGHTEST_LOAD: f64 = 1.0;

/// ISO 6336-1 method B for one helix; stiffnesses in N/(mm um) as the standard gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsoStiffness {
    /// Theoretical single stiffness c'_th = 1 / q'.
    pub c_th: f64,
    /// Single stiffness c' = c'_th C_M C_R C_B cos(beta) (E / E_st) (light-load factor).
    pub c_prime: f64,
    /// Mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25), per mm of face width in
    /// the transverse plane.
    pub c_gamma_alpha: f64,
    /// Mean normal stiffness of one helix, c_gamma_alpha b / cos^2(beta_b) (N/m).
    pub k_mean: f64,
}

impl IsoStiffness {
    /// `line_load`: F_t / B in N/mm at the motor torque of the initialization, `None` for
    /// no light-load reduction (a full load).
    pub fn new(p: &Params, g: &Involute, line_load: Option<f64>) -> Self {
        let cos2_b = math::cos(g.beta_b).powi(2);
        let virtual_teeth = |z: u32| f64::from(z) / (cos2_b * math::cos(p.beta));
        let (zn_p, zn_g) = (virtual_teeth(p.z_p), virtual_teeth(p.z_g));
        let (x_p, x_g) = (p.x_p, p.x_g);
        let q = C[0]
            + C[1] / zn_p
            + C[2] / zn_g
            + C[3] * x_p
            + C[4] * x_p / zn_p
            + C[5] * x_g
            + C[6] * x_g / zn_g
            + C[7] * x_p * x_p
            + C[8] * x_g * x_g;
        let c_th = 1.0 / q;
        let c_b = (1.0 + 0.5 * (1.2 - p.h_fp)) * (1.0 - 0.02 * (20.0 - p.alpha_n.to_degrees()));
        let c_r = blank_factor(p, g.b);
        let e = 2.0 * p.e_p * p.e_g / (p.e_p + p.e_g);
        let light = match line_load {
            Some(w) if w < LIGHT_LOAD => math::powf(w.max(LIGHTEST_LOAD) / LIGHT_LOAD, 0.25),
            _ => 1.0,
        };
        let c_prime = c_th * C_M * c_r * c_b * math::cos(p.beta) * (e / E_STEEL) * light;
        let c_gamma_alpha = c_prime * (0.75 * g.eps_alpha + 0.25);
        let k_mean = c_gamma_alpha * (g.b * 1e3) / cos2_b * 1e6;
        IsoStiffness {
            c_th,
            c_prime,
            c_gamma_alpha,
            k_mean,
        }
    }

    /// The line load F_t / B (N/mm) of the motor torque `t_p` (N m): F_t = T_p / r for both
    /// helices together.
    pub fn line_load(p: &Params, g: &Involute, t_p: f64) -> f64 {
        (t_p / g.r[0]).abs() / (p.face_width * 1e3)
    }
}

/// C_R of the blank: 1 for a solid one (b_s or s_R zero), else
/// 1 + ln(b_s / b) / (5 exp(s_R / (5 m_n))) with b_s / b within 0.2..1.2 and s_R >= m_n
/// (ISO 6336-1 takes the limits outside that range).
fn blank_factor(p: &Params, b: f64) -> f64 {
    if p.b_s <= 0.0 || p.s_r <= 0.0 {
        return 1.0;
    }
    let ratio = (p.b_s / b).clamp(0.2, 1.2);
    let rim = p.s_r.max(p.m_n);
    1.0 + math::ln(ratio) / (5.0 * math::exp(rim / (5.0 * p.m_n)))
}

/// The ISO main resonance speed of the pinion, n_E1 = 30000 / (pi z_p)
/// sqrt(c_gamma_alpha / m_red) (rpm), with m_red = m_e / b (kg/mm): the inertias reduced
/// to the line of action per mm of face width (m_e, per helix, from the half inertias).
pub fn resonance_speed(z_p: u32, c_gamma_alpha: f64, m_e: f64, b: f64) -> f64 {
    let m_red = m_e / (b * 1e3);
    30000.0 / (PI * f64::from(z_p)) * (c_gamma_alpha / m_red).sqrt()
}
