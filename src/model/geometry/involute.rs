//! The involute geometry of one helix (ISO 21771, docs/model.md section 11): working
//! pressure angle and centre distance, path of contact, contact and overlap ratios, and
//! the checks that refuse a geometry that does not mesh.

use crate::math;
use crate::model::{ParamError, Params};
use std::f64::consts::PI;

/// The involute function inv(a) = tan(a) - a.
pub fn inv(a: f64) -> f64 {
    math::tan(a) - a
}

/// The angle a in [0, pi/2) with inv(a) = value >= 0 (Newton from a cube-root start:
/// inv(a) ~ a^3 / 3 near zero; d inv / da = tan^2(a)).
pub fn inv_inverse(value: f64) -> f64 {
    if value <= 0.0 {
        return 0.0;
    }
    let mut a = (3.0 * value).cbrt().min(1.4);
    for _ in 0..60 {
        let t = math::tan(a);
        let step = (t - a - value) / (t * t);
        a = (a - step).clamp(1e-9, 1.5);
        if step.abs() < 1e-15 * a {
            break;
        }
    }
    a
}

/// One helix's involute geometry (lengths in m, angles in rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Involute {
    /// Transverse pressure angle alpha_t and transverse working pressure angle alpha_wt.
    pub alpha_t: f64,
    pub alpha_wt: f64,
    /// Base helix angle beta_b.
    pub beta_b: f64,
    /// Working centre distance a_w.
    pub a_w: f64,
    /// Reference, base and tip radii of the pinion (r, r_b, r_a) and the gear (R, R_b, R_a).
    pub r: [f64; 2],
    pub r_b: [f64; 2],
    pub r_a: [f64; 2],
    /// Transverse base pitch p_bt and length of the path of contact g_alpha.
    pub p_bt: f64,
    pub g_alpha: f64,
    /// Face width of one helix b = B / 2.
    pub b: f64,
    /// Transverse contact ratio eps_alpha = g_alpha / p_bt, overlap ratio
    /// eps_beta = b sin(beta) / (pi m_n).
    pub eps_alpha: f64,
    pub eps_beta: f64,
    /// Transverse tooth thickness at the tip, pinion and gear (m; <= 0: pointed).
    pub tip_thickness: [f64; 2],
    /// Distance along the line of action from each wheel's base-circle tangent point to
    /// the start of its active flank (m; < 0: the mating tip reaches below the base
    /// circle, root interference).
    pub flank_start: [f64; 2],
    /// Smallest profile shift of the pinion without undercut by the generating rack.
    pub x_min_pinion: f64,
}

impl Involute {
    /// docs/model.md section 11, "Geometry of one helix".
    pub fn new(p: &Params) -> Self {
        let cos_beta = math::cos(p.beta);
        let tan_n = math::tan(p.alpha_n);
        let alpha_t = math::atan(tan_n / cos_beta);
        let z = [f64::from(p.z_p), f64::from(p.z_g)];
        let x = [p.x_p, p.x_g];
        let inv_wt = inv(alpha_t) + 2.0 * tan_n * (x[0] + x[1]) / (z[0] + z[1]);
        let alpha_wt = inv_inverse(inv_wt);
        let r = z.map(|z| p.m_n * z / (2.0 * cos_beta));
        let r_b = r.map(|r| r * math::cos(alpha_t));
        let r_a = [0, 1].map(|i| r[i] + p.m_n * (p.h_ap + x[i]));
        let a_w = (r[0] + r[1]) * math::cos(alpha_t) / math::cos(alpha_wt);
        let beta_b = math::atan(math::tan(p.beta) * math::cos(alpha_t));
        let p_bt = PI * p.m_n * math::cos(alpha_t) / cos_beta;
        // The tip end of each wheel's part of the path, from its own base tangent point.
        let tip = [0, 1].map(|i| (r_a[i] * r_a[i] - r_b[i] * r_b[i]).max(0.0).sqrt());
        let path = a_w * math::sin(alpha_wt);
        let g_alpha = tip[0] + tip[1] - path;
        let b = p.face_width / 2.0;
        // Transverse tooth thickness at the reference circle, then at the tip.
        let m_t = p.m_n / cos_beta;
        let tip_thickness = [0, 1].map(|i| {
            let s_t = m_t * (PI / 2.0 + 2.0 * x[i] * tan_n);
            let alpha_at = math::acos((r_b[i] / r_a[i]).clamp(-1.0, 1.0));
            2.0 * r_a[i] * (s_t / (2.0 * r[i]) + inv(alpha_t) - inv(alpha_at))
        });
        Involute {
            alpha_t,
            alpha_wt,
            beta_b,
            a_w,
            r,
            r_b,
            r_a,
            p_bt,
            g_alpha,
            b,
            eps_alpha: g_alpha / p_bt,
            eps_beta: b * math::sin(p.beta) / (PI * p.m_n),
            tip_thickness,
            flank_start: [path - tip[1], path - tip[0]],
            x_min_pinion: p.h_ap - z[0] * math::sin(alpha_t).powi(2) / (2.0 * cos_beta),
        }
    }

    /// Refuses a geometry that does not mesh (docs/model.md section 11), naming the
    /// quantity and its value: a pointed tip, root interference, an undercut pinion,
    /// eps_alpha < 1.
    pub fn check(&self, p: &Params) -> Result<(), ParamError> {
        let wheels = [("pinion", "x_p"), ("gear", "x_g")];
        for (i, (wheel, shift)) in wheels.into_iter().enumerate() {
            let s_at = self.tip_thickness[i];
            if s_at.is_nan() || s_at <= 0.0 {
                return Err(refused(
                    shift,
                    format!(
                        "the {wheel}'s tooth is pointed: transverse tip thickness s_at = {:.4} mm \
                         (tip diameter {:.4} mm)",
                        self.tip_thickness[i] * 1e3,
                        2e3 * self.r_a[i]
                    ),
                ));
            }
        }
        for (i, (wheel, shift)) in wheels.into_iter().enumerate() {
            let mate = wheels[1 - i].0;
            let start = self.flank_start[i];
            if start.is_nan() || start < 0.0 {
                return Err(refused(
                    shift,
                    format!(
                        "root interference: the {mate}'s tip reaches {:.4} mm below the {wheel}'s \
                         base circle along the line of action",
                        -self.flank_start[i] * 1e3
                    ),
                ));
            }
        }
        if p.x_p < self.x_min_pinion {
            return Err(refused(
                "x_p",
                format!(
                    "the pinion is undercut: x_p = {} is below x_min = h_aP - z_p sin^2(alpha_t) \
                     / (2 cos beta) = {:.4}",
                    p.x_p, self.x_min_pinion
                ),
            ));
        }
        if self.eps_alpha.is_nan() || self.eps_alpha < 1.0 {
            return Err(refused(
                "eps_alpha",
                format!(
                    "transverse contact ratio eps_alpha = {:.4} is below 1: the teeth would lose \
                     contact by geometry",
                    self.eps_alpha
                ),
            ));
        }
        Ok(())
    }

    /// The ISO regression's validity limits (docs/model.md section 11): outside them the
    /// stiffness is computed all the same, with these warnings.
    pub fn warnings(&self, p: &Params) -> Vec<String> {
        let mut w = Vec::new();
        if p.beta > 30f64.to_radians() * (1.0 + 1e-12) {
            w.push(format!(
                "beta = {:.3} deg is above 30 deg, outside the validity of ISO 6336-1 method B",
                p.beta.to_degrees()
            ));
        }
        let sum = p.x_p + p.x_g;
        if !(-0.5..=2.0).contains(&sum) {
            w.push(format!(
                "x_p + x_g = {sum} is outside -0.5..2, the validity of ISO 6336-1 method B"
            ));
        }
        w
    }
}

fn refused(parameter: &'static str, message: String) -> ParamError {
    ParamError { parameter, message }
}
