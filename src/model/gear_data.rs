//! The rules of the gear data of docs/model.md section 11 (`meshStiffness = iso6336`):
//! their ranges, the geometry that must mesh, the ISO regression's validity warnings;
//! and the check of the quantities derived from every parameter.

use super::geometry::contact_lines::MAX_HARMONICS;
use super::geometry::involute::Involute;
use super::{Geometry, MeshStiffness, ParamError, Params};

fn err(parameter: &'static str, message: impl Into<String>) -> ParamError {
    ParamError {
        parameter,
        message: message.into(),
    }
}

impl Params {
    /// The gear data of docs/model.md section 11: h_aP, h_fP, E_p, E_g > 0; b_s, s_R,
    /// J_p, J_g >= 0; 1 <= meshHarmonics <= 32. Under `iso6336` the geometry must mesh
    /// (`Involute::check`).
    pub(super) fn validate_gear_data(&self) -> Result<(), ParamError> {
        for (name, value, what) in [
            ("h_aP", self.h_ap, "addendum coefficient"),
            ("h_fP", self.h_fp, "dedendum coefficient"),
            ("E_p", self.e_p, "Young's modulus"),
            ("E_g", self.e_g, "Young's modulus"),
        ] {
            if value <= 0.0 {
                return Err(err(name, format!("{what} must be > 0 (got {value})")));
            }
        }
        for (name, value) in [
            ("b_s", self.b_s),
            ("s_R", self.s_r),
            ("J_p", self.j_p),
            ("J_g", self.j_g),
        ] {
            if value < 0.0 {
                return Err(err(
                    name,
                    format!("must be >= 0, 0 for the default (got {value})"),
                ));
            }
        }
        let max = MAX_HARMONICS as u32;
        if !(1..=max).contains(&self.mesh_harmonics) {
            return Err(err(
                "meshHarmonics",
                format!("must be within 1..{max} (got {})", self.mesh_harmonics),
            ));
        }
        if self.mesh_stiffness == MeshStiffness::Iso6336 {
            let involute = Involute::new(self);
            involute.check(self)?;
            let g = Geometry::new(self);
            let lines = g.contact_lines(self);
            let minimum = lines.minimum();
            if minimum.is_nan() || minimum <= 0.0 {
                return Err(err(
                    "meshHarmonics",
                    format!(
                        "the contact-line series with {} harmonics reaches {minimum:.4} of its \
                         mean: the stiffness would not stay positive",
                        self.mesh_harmonics
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The warnings of the ISO regression's validity limits under `iso6336` (beta above
    /// 30 deg, x_p + x_g outside -0.5..2): computed all the same.
    pub fn warnings(&self) -> Vec<String> {
        match self.mesh_stiffness {
            MeshStiffness::Given => Vec::new(),
            MeshStiffness::Iso6336 => Involute::new(self).warnings(self),
        }
    }

    /// Finite inputs can still overflow what is derived from them (a module of 1e300 m
    /// makes an infinite inertia), which would hang the equilibrium solve or put
    /// infinities in the outputs: name the parameter the quantity comes from.
    pub(super) fn validate_derived(&self) -> Result<(), ParamError> {
        let g = super::Geometry::new(self);
        for (name, quantity, value) in [
            ("m_n", "reference radius r", g.r_pinion),
            ("m_n", "reference radius R", g.r_gear),
            ("m_p", "pinion half inertia J_pi", g.j_pinion_half),
            ("m_g", "gear half inertia J_gi", g.j_gear_half),
            ("m_p", "equivalent mass m_e", g.m_e),
            ("K_mn", "mean mesh stiffness K_mean", g.k_mean),
            ("K_mn", "natural frequency w_n", g.w_n),
            ("speed", "mesh frequency w_h", g.w_h),
        ] {
            let positive = value > 0.0 || (name == "speed" && value == 0.0);
            if !(value.is_finite() && positive) {
                return Err(err(
                    name,
                    format!("gives a {quantity} of {value}, which is not a finite positive number"),
                ));
            }
        }
        Ok(())
    }
}
