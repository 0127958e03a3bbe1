//! The integrals of docs/model.md section 12 over one helix's contact lines, exact for
//! their piecewise-linear geometry: a helical line is an interval of the path of contact,
//! a spur line a point of it.

use super::{Friction, Frictions, SpurLines};
use crate::pair::Pair;

impl Friction {
    /// Helical lines, both helices in the lanes. Along the path (x from its start) the
    /// sliding velocity V(x) = w_p rho_p - w_g rho_g = S x + V(0) is linear, S = w_p + w_g,
    /// so over a line's interval [lo, hi] the integrals of sign(V) and of sign(V) V are
    /// (|V| and V |V| / 2) at its ends over S: with A = sum of |V_hi| - |V_lo| and
    /// B = sum of V_hi |V_hi| - V_lo |V_lo| over the lines and D = mu F / (L S^2),
    /// F_f = D A S, T_fp = -D (w_g T1T2 A + B / 2), T_fg = D (w_p T1T2 A - B / 2) and the
    /// loss D B S / 2 (docs/model.md section 12). No sampling, no branch, one division; a
    /// line off the path clamps to an empty interval.
    #[inline(always)]
    pub(super) fn helical_frictions(
        &self,
        sigma: [f64; 2],
        mu_f: Pair,
        w_p: Pair,
        w_g: Pair,
    ) -> Frictions {
        // Up to three lines (the paper's gear, most gears of eps_alpha + eps_beta <= 3)
        // unrolled into the right-hand side, the lines beyond `lines` contributing
        // nothing; more, out of line, so that the integrator's copy of the stages stays
        // small (docs/decisions.md, "Friction").
        if self.lines <= 3 {
            self.helical::<3>(sigma, mu_f, w_p, w_g)
        } else {
            self.helical_any(sigma, mu_f, w_p, w_g)
        }
    }

    #[inline(never)]
    fn helical_any(&self, sigma: [f64; 2], mu_f: Pair, w_p: Pair, w_g: Pair) -> Frictions {
        self.helical::<0>(sigma, mu_f, w_p, w_g)
    }

    /// `helical_frictions` over `LINES` lines (0: `lines`).
    #[inline(always)]
    fn helical<const LINES: usize>(
        &self,
        sigma: [f64; 2],
        mu_f: Pair,
        w_p: Pair,
        w_g: Pair,
    ) -> Frictions {
        let lines = if LINES == 0 { self.lines } else { LINES };
        let frac = Pair::new(sigma[0] - sigma[0].floor(), sigma[1] - sigma[1].floor());
        let (p, path) = (Pair::splat(self.p_bt), Pair::splat(self.path));
        let (spread, tangents) = (Pair::splat(self.spread), Pair::splat(self.tangents));
        let zero = Pair::splat(0.0);
        let sum = w_p + w_g;
        let at_start = sum * Pair::splat(self.start) - w_g * tangents;
        let [s0, s1] = sum.to_array();
        let (mut length_s, mut a, mut b) = (zero, zero, zero);
        if s0 > 0.0 && s1 > 0.0 {
            // V grows along the path: the lines' ends clamped in V directly, and the
            // lines' extent along the path times S is the sum of V_hi - V_lo.
            let (v_end, step) = (sum * path + at_start, sum * p);
            let v_spread = sum * spread;
            let mut v_lead = sum * (p * frac) + at_start;
            for _ in 0..lines {
                let v_hi = v_lead.min(v_end);
                let v_lo = (v_lead - v_spread).max(at_start).min(v_end);
                let (abs_hi, abs_lo) = (v_hi.abs(), v_lo.abs());
                length_s = length_s + (v_hi - v_lo);
                a = a + (abs_hi - abs_lo);
                b = b + (v_hi * abs_hi - v_lo * abs_lo);
                v_lead = v_lead + step;
            }
        } else {
            (length_s, a, b) = self.sums_in_x(lines, frac, sum, at_start, w_g);
        }
        // mu q dl over dx: the lines' inclination cancels between q = F / L and dl. S = 0
        // (no rolling) leaves A = B = 0: no friction. The geometry's part first, apart
        // from the force: off the right-hand side's chain through the mesh force.
        let per_force = Pair::splat(1.0) / (length_s * sum).max(Pair::splat(f64::MIN_POSITIVE));
        let half_b = Pair::splat(0.5) * b;
        let ta = tangents * a;
        let (force, pinion, gear) = (
            per_force * a * sum,
            per_force * (w_g * ta + half_b),
            per_force * (w_p * ta - half_b),
        );
        Frictions {
            force: mu_f * force,
            pinion_torque: zero - mu_f * pinion,
            gear_torque: mu_f * gear,
            loss: mu_f * (per_force * half_b * sum),
        }
    }

    /// The sums of `helical` along x, for a V that does not grow along the path (the
    /// wheels turning against each other: never in a gear's operation), out of line.
    #[inline(never)]
    fn sums_in_x(
        &self,
        lines: usize,
        frac: Pair,
        sum: Pair,
        at_start: Pair,
        _w_g: Pair,
    ) -> (Pair, Pair, Pair) {
        let (p, path) = (Pair::splat(self.p_bt), Pair::splat(self.path));
        let spread = Pair::splat(self.spread);
        let zero = Pair::splat(0.0);
        let (mut length_s, mut a, mut b) = (zero, zero, zero);
        // The line's leading end, which entered the path at sigma = its index.
        let mut lead = p * frac;
        for _ in 0..lines {
            let hi = lead.min(path);
            let lo = (lead - spread).max(zero).min(path);
            let (v_hi, v_lo) = (sum * hi + at_start, sum * lo + at_start);
            let (abs_hi, abs_lo) = (v_hi.abs(), v_lo.abs());
            length_s = length_s + (hi - lo) * sum;
            a = a + (abs_hi - abs_lo);
            b = b + (v_hi * abs_hi - v_lo * abs_lo);
            lead = lead + p;
        }
        (length_s, a, b)
    }

    /// Spur lines, each a point of the path carrying F / n over the n lines in contact,
    /// on the sides held in `held` (`SpurLines`). Out of line: a spur gear's system calls
    /// its right-hand side anyway.
    #[inline(never)]
    pub(super) fn spur_frictions(
        &self,
        sigma: [f64; 2],
        mu_f: Pair,
        w_p: Pair,
        w_g: Pair,
        held: &[SpurLines; 2],
    ) -> Frictions {
        let mu_f = mu_f.to_array();
        let (mut force, mut tp, mut tg) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        for i in 0..2 {
            let h = held[i];
            let sense = f64::from(h.sense);
            let (mut a0, mut ap, mut ag) = (0.0, 0.0, 0.0);
            for j in h.left + 1..=h.entered {
                let rho_p = self.start + self.p_bt * (sigma[i] - j as f64);
                let s = if j <= h.recess { sense } else { -sense };
                a0 += s;
                ap += s * rho_p;
                ag += s * (self.tangents - rho_p);
            }
            let n = h.entered - h.left;
            let k = if n > 0 { mu_f[i] / n as f64 } else { 0.0 };
            force[i] = k * a0;
            tp[i] = -k * ap;
            tg[i] = k * ag;
        }
        let (pinion_torque, gear_torque) = (Pair::from_array(tp), Pair::from_array(tg));
        Frictions {
            force: Pair::from_array(force),
            pinion_torque,
            gear_torque,
            loss: Pair::splat(0.0) - (pinion_torque * w_p + gear_torque * w_g),
        }
    }
}
