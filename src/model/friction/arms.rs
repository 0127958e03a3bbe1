//! The friction torques' arms of one helical helix and their derivatives in the wheels'
//! speeds, for the Jacobian of the periodic orbits (docs/orbits.md section 2, docs/model.md
//! section 12): T_fp = -mu |F| P and T_fg = mu |F| G, with P and G the integrals of
//! `lines.rs` per unit of mu |F|. They depend on the line coordinate sigma (the mesh
//! position) and on the speeds w_p, w_g; the clamped ends of the lines lie at fixed
//! points x of the path when S = w_p + w_g > 0, where the sliding velocity
//! V(x) = w_p rho_p(x) - w_g rho_g(x) is linear in the speeds.

use super::Friction;

/// P and G of one helix, and their derivatives with respect to (w_p, w_g).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arms {
    pub pinion: f64,
    pub gear: f64,
    pub d_pinion: [f64; 2],
    pub d_gear: [f64; 2],
}

impl Friction {
    /// The arms of a helical helix at line coordinate `sigma` and speeds `w_p`, `w_g`
    /// (as `helical_frictions`, here in x along the path): with the sums A, B of
    /// `lines.rs` and L the lines' extent along the path, P = (w_g T1T2 A + B / 2) /
    /// (L S^2), G = (w_p T1T2 A - B / 2) / (L S^2); dV/dw_p = rho_p, dV/dw_g = -rho_g,
    /// d|V| = sign(V) dV and d(V |V|) = 2 |V| dV. Zero where nothing rolls (S <= 0) or
    /// no line lies on the path.
    pub fn helical_arms(&self, sigma: f64, w_p: f64, w_g: f64) -> Arms {
        let none = Arms {
            pinion: 0.0,
            gear: 0.0,
            d_pinion: [0.0; 2],
            d_gear: [0.0; 2],
        };
        let sum = w_p + w_g;
        if sum <= 0.0 {
            return none;
        }
        let (mut length, mut a, mut b) = (0.0, 0.0, 0.0);
        let (mut da, mut db) = ([0.0; 2], [0.0; 2]);
        let mut lead = self.p_bt * (sigma - sigma.floor());
        for _ in 0..self.lines {
            let hi = lead.min(self.path);
            let lo = (lead - self.spread).max(0.0).min(self.path);
            length += hi - lo;
            for (x, side) in [(hi, 1.0), (lo, -1.0)] {
                let rho_p = self.start + x;
                let rho_g = self.tangents - rho_p;
                let v = w_p * rho_p - w_g * rho_g;
                let dv = [rho_p, -rho_g];
                let sign = if v < 0.0 { -1.0 } else { 1.0 };
                a += side * v.abs();
                b += side * v * v.abs();
                for k in 0..2 {
                    da[k] += side * sign * dv[k];
                    db[k] += side * 2.0 * v.abs() * dv[k];
                }
            }
            lead += self.p_bt;
        }
        if length <= 0.0 {
            return none;
        }
        let per = 1.0 / (length * sum * sum);
        let ta = self.tangents * a;
        let pinion = per * (w_g * ta + 0.5 * b);
        let gear = per * (w_p * ta - 0.5 * b);
        // d(per)/dw = -2 per / S for both speeds.
        let d = |k: usize, own: f64, w: f64, half_b: f64, arm: f64| {
            per * (w * self.tangents * da[k] + own * ta + half_b * db[k]) - 2.0 * arm / sum
        };
        Arms {
            pinion,
            gear,
            d_pinion: [d(0, 0.0, w_g, 0.5, pinion), d(1, 1.0, w_g, 0.5, pinion)],
            d_gear: [d(0, 1.0, w_p, -0.5, gear), d(1, 0.0, w_p, -0.5, gear)],
        }
    }
}
