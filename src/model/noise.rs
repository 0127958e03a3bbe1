//! The round-off of the switching functions (docs/model.md section 3, "Contact modes"):
//! how far from zero a switching function can sit through rounding alone. An importer's
//! solver that locates a switch leaves the function within this of zero, where its sign
//! over the next instants is noise; the Model Exchange interface keeps its indicators
//! that far on the side they crossed to (docs/fmi.md, "Model Exchange").

use super::mesh::{N_SWITCHES, SWITCHES_PER_HELIX, SWITCH_BACK, SWITCH_DRIVE, SWITCH_PUSH};
use super::{GearModel, GEAR, N_DOF, N_STATES, PINION, ROTATION, TRANSLATION_Y, TRANSLATION_Z};

/// Units in the last place of the largest term, per switching function.
const ULPS: f64 = 64.0;

impl GearModel {
    /// A bound of the rounding error of each switching function at state `y`: ULPS ulps
    /// of the sum of the magnitudes of the terms of the deflection (the rotations times
    /// their base radii grow without bound, and with them the rounding), and for the
    /// contact force that times the largest stiffness plus the same of its damping term.
    pub fn switching_noise(&self, y: &[f64; N_STATES]) -> [f64; N_SWITCHES] {
        let c = &self.coeffs;
        let mut noise = [0.0; N_SWITCHES];
        for i in 0..2 {
            let h = &c.helix[i];
            let (p, g) = (PINION[i], GEAR[i]);
            let (ty, tz, th) = (TRANSLATION_Y, TRANSLATION_Z, ROTATION);
            let terms = |o: usize| {
                y[o + p + ty].abs()
                    + c.rb * y[o + p + th].abs()
                    + y[o + g + ty].abs()
                    + c.rb_g * y[o + g + th].abs()
                    + y[o + p + tz].abs()
                    + y[o + g + tz].abs()
            };
            let size = terms(0) + c.b_n + h.e_m.abs() + h.e_a.abs();
            let rate_size = terms(N_DOF) + h.e_a.abs() * c.w_h.max(c.z_p * y[N_DOF + p + th].abs());
            let deflection = ULPS * f64::EPSILON * size;
            let rate = ULPS * f64::EPSILON * rate_size;
            let k_max = c.k_mn + c.k_ma.abs();
            let damping = (c.cm * k_max).sqrt().max(c.c0);
            let base = SWITCHES_PER_HELIX * i;
            noise[base + SWITCH_DRIVE] = deflection;
            noise[base + SWITCH_BACK] = deflection;
            noise[base + SWITCH_PUSH] = k_max * deflection + damping * rate;
        }
        noise
    }
}
