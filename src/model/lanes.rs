//! The right-hand side's coefficients as two-lane pairs (lane j = helix j), derived once
//! with the model: a pair in memory is an operand of a packed instruction as it stands,
//! where a scalar coefficient took one more instruction per use to broadcast, and a
//! coefficient of each helix two to gather (docs/decisions.md, "Performance").

use super::contact_lines::{ContactLines, MAX_HARMONICS, POLYNOMIAL_HARMONICS};
use super::gear::Coeffs;
use crate::pair::Pair;

#[derive(Clone, Copy, Debug)]
pub(super) struct LaneCoeffs {
    // The mesh (`Coeffs` has the meaning of each).
    pub(super) rb: Pair,
    pub(super) rb_g: Pair,
    pub(super) cos_b: Pair,
    pub(super) ssb: Pair,
    pub(super) k_mn: Pair,
    pub(super) k_ma: Pair,
    pub(super) cm: Pair,
    pub(super) c0: Pair,
    pub(super) z_p: Pair,
    pub(super) phi_k: Pair,
    pub(super) e_m: Pair,
    // The accelerations.
    pub(super) g: Pair,
    pub(super) pinion: BodyLanes,
    pub(super) gear: BodyLanes,
    /// Angular accelerations per N m of (motor, load): `tp`, `tg`.
    pub(super) torque: Pair,
    // `iso6336` (after the rest: the `given` coefficients stay together).
    /// sin, cos of phi_k,i and of phi_e,i, and e_a,i (the `iso6336` excitation).
    pub(super) sin_k: Pair,
    pub(super) cos_k: Pair,
    pub(super) sin_e: Pair,
    pub(super) cos_e: Pair,
    pub(super) e_a: Pair,
    /// Up to `POLYNOMIAL_HARMONICS` harmonics (`polynomial`): k = P(cos) + sin Q(cos),
    /// the coefficients of P (K_mean included) and Q times K_mean.
    pub(super) polynomial: bool,
    pub(super) p: [Pair; 9],
    pub(super) q: [Pair; 8],
    /// `iso6336`: the contact-line series times K_mean, (a_k, b_k) of harmonic k in both
    /// lanes, two harmonics an entry ([2j + 1, 2j + 2]), zero beyond `meshHarmonics`;
    /// `pairs` entries used (docs/model.md section 11).
    pub(super) series: [[(Pair, Pair); 2]; MAX_HARMONICS / 2],
    pub(super) pairs: usize,
}

/// One body's acceleration coefficients (`Coeffs` has the meaning of each: `a_y` is
/// `a_py` for the pinion, `a_gy` for the gear, and so on).
#[derive(Clone, Copy, Debug)]
pub(super) struct BodyLanes {
    pub(super) a_y: Pair,
    pub(super) a_z: Pair,
    pub(super) a_th: Pair,
    pub(super) ky: Pair,
    pub(super) cy: Pair,
    pub(super) kz: Pair,
    pub(super) cz: Pair,
    pub(super) klr: Pair,
    pub(super) clr: Pair,
    pub(super) kt: Pair,
}

impl LaneCoeffs {
    /// `lines` and `k_mean`: the `iso6336` stiffness (used only under it).
    pub(super) fn new(c: &Coeffs, lines: &ContactLines, k_mean: f64) -> Self {
        let k = Pair::splat;
        let h = &c.helix;
        let polynomial = if lines.n <= POLYNOMIAL_HARMONICS {
            let (mut p, q) = lines.polynomials();
            p[0] += 1.0;
            (p.map(|x| k(k_mean * x)), q.map(|x| k(k_mean * x)))
        } else {
            ([k(0.0); 9], [k(0.0); 8])
        };
        let helices = |f: fn(&super::gear::HelixCoeffs) -> f64| Pair::new(f(&h[0]), f(&h[1]));
        // [a_y, a_th], a_z (per helix), [k_y, c_y, k_z, c_z, k_lr, c_lr, k_t].
        let body =
            |[a_y, a_th]: [f64; 2], a_z, [ky, cy, kz, cz, klr, clr, kt]: [f64; 7]| BodyLanes {
                a_y: k(a_y),
                a_z,
                a_th: k(a_th),
                ky: k(ky),
                cy: k(cy),
                kz: k(kz),
                cz: k(cz),
                klr: k(klr),
                clr: k(clr),
                kt: k(kt),
            };
        LaneCoeffs {
            rb: k(c.rb),
            rb_g: k(c.rb_g),
            cos_b: k(c.cos_b),
            ssb: helices(|h| h.ssb),
            k_mn: k(c.k_mn),
            k_ma: k(c.k_ma),
            cm: k(c.cm),
            c0: k(c.c0),
            z_p: k(c.z_p),
            phi_k: helices(|h| h.phi_k),
            e_m: helices(|h| h.e_m),
            sin_k: helices(|h| h.sin_k),
            cos_k: helices(|h| h.cos_k),
            sin_e: helices(|h| h.sin_e),
            cos_e: helices(|h| h.cos_e),
            e_a: helices(|h| h.e_a),
            series: std::array::from_fn(|j| {
                [0, 1].map(|i| {
                    let (a, b) = lines.harmonics[2 * j + i];
                    (k(k_mean * a), k(k_mean * b))
                })
            }),
            pairs: lines.n.div_ceil(2),
            polynomial: lines.n <= POLYNOMIAL_HARMONICS,
            p: polynomial.0,
            q: polynomial.1,
            g: k(c.g),
            pinion: body(
                [c.a_py, c.a_pth],
                helices(|h| h.a_pz),
                [c.kpy, c.cpy, c.kpz, c.cpz, c.kplr, c.cplr, c.kpt],
            ),
            gear: body(
                [c.a_gy, c.a_gth],
                helices(|h| h.a_gz),
                [c.kgy, c.cgy, c.kgz, c.cgz, c.kglr, c.cglr, c.kgt],
            ),
            torque: Pair::new(c.tp, c.tg),
        }
    }
}
