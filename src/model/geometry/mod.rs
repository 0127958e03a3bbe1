//! Quantities derived once from the parameters (docs/model.md section 2) and, from the
//! gear's geometry, its mesh stiffness (docs/model.md section 11): the involute geometry,
//! ISO 6336-1 and the contact lines, one file each.

pub mod contact_lines;
pub mod involute;
pub mod iso6336;

use super::{MeshStiffness, Params};
use crate::math;
use contact_lines::ContactLines;
use involute::Involute;
use iso6336::IsoStiffness;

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
    /// w_n = sqrt(K_mean / m_e) (rad/s).
    pub w_n: f64,
    /// Mesh frequency at the nominal speed, w_h = z_p Omega_0 (rad/s).
    pub w_h: f64,
    /// Transverse contact ratio and overlap ratio of one helix (docs/model.md section 11).
    pub eps_alpha: f64,
    pub eps_beta: f64,
    /// ISO 6336-1 method B: c'_th, c', c_gamma_alpha (N/(mm um)).
    pub c_th: f64,
    pub c_prime: f64,
    pub c_gamma_alpha: f64,
    /// The mean normal stiffness of one helix the model uses: K_mn under `given`, ISO's
    /// under `iso6336` (N/m).
    pub k_mean: f64,
    /// Working centre distance a_w (m).
    pub a_w: f64,
    /// ISO main resonance speed of the pinion n_E1 (rpm).
    pub n_e1: f64,
}

impl Geometry {
    /// docs/model.md section 2, at full load (no light-load reduction of the ISO
    /// stiffness). `params` should be valid (`Params::validate`); the formulas themselves
    /// do not check.
    pub fn new(params: &Params) -> Self {
        Geometry::loaded(params, None)
    }

    /// `new` with the ISO stiffness at the motor torque `motor` (N m) of the
    /// initialization (its light-load factor, docs/model.md section 11); `None`: full load.
    pub fn loaded(params: &Params, motor: Option<f64>) -> Self {
        let cos_beta = math::cos(params.beta);
        let alpha_t = math::atan(math::tan(params.alpha_n) / cos_beta);
        let r_pinion = params.m_n * params.z_p as f64 / (2.0 * cos_beta);
        let r_gear = params.m_n * params.z_g as f64 / (2.0 * cos_beta);
        let rb_pinion = r_pinion * math::cos(alpha_t);
        let rb_gear = r_gear * math::cos(alpha_t);
        let m_pinion_half = params.m_p / 2.0;
        let m_gear_half = params.m_g / 2.0;
        // J_p, J_g as data (each half takes half), 0: the solid disc of the reference radius.
        let j_pinion_half = if params.j_p > 0.0 {
            params.j_p / 2.0
        } else {
            m_pinion_half * r_pinion * r_pinion / 2.0
        };
        let j_gear_half = if params.j_g > 0.0 {
            params.j_g / 2.0
        } else {
            m_gear_half * r_gear * r_gear / 2.0
        };
        let m_e = 1.0 / (rb_pinion * rb_pinion / j_pinion_half + rb_gear * rb_gear / j_gear_half);
        let involute = Involute::new(params);
        let load = motor.map(|t| IsoStiffness::line_load(params, &involute, t));
        let iso = IsoStiffness::new(params, &involute, load);
        let k_mean = match params.mesh_stiffness {
            MeshStiffness::Given => params.k_mn,
            MeshStiffness::Iso6336 => iso.k_mean,
        };
        let w_n = (k_mean / m_e).sqrt();
        let w_h = params.z_p as f64 * params.speed;
        let n_e1 =
            iso6336::resonance_speed(params.z_p, iso.c_gamma_alpha, m_e, params.face_width / 2.0);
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
            eps_alpha: involute.eps_alpha,
            eps_beta: involute.eps_beta,
            c_th: iso.c_th,
            c_prime: iso.c_prime,
            c_gamma_alpha: iso.c_gamma_alpha,
            k_mean,
            a_w: involute.a_w,
            n_e1,
        }
    }

    /// The contact-line series of one helix with `meshHarmonics` harmonics
    /// (docs/model.md section 11).
    pub fn contact_lines(&self, params: &Params) -> ContactLines {
        ContactLines::new(
            self.eps_alpha,
            self.eps_beta,
            params.mesh_harmonics as usize,
        )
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
