//! The right-hand side's coefficients as two-lane pairs (lane j = helix j), derived once
//! with the model: a pair in memory is an operand of a packed instruction as it stands,
//! where a scalar coefficient took one more instruction per use to broadcast, and a
//! coefficient of each helix two to gather (docs/decisions.md, "Performance").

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
    pub(super) a_py: Pair,
    pub(super) a_pz: Pair,
    pub(super) a_pth: Pair,
    pub(super) a_gy: Pair,
    pub(super) a_gz: Pair,
    pub(super) a_gth: Pair,
    pub(super) kpy: Pair,
    pub(super) cpy: Pair,
    pub(super) kgy: Pair,
    pub(super) cgy: Pair,
    pub(super) kpz: Pair,
    pub(super) cpz: Pair,
    pub(super) kgz: Pair,
    pub(super) cgz: Pair,
    pub(super) kplr: Pair,
    pub(super) cplr: Pair,
    pub(super) kglr: Pair,
    pub(super) cglr: Pair,
    pub(super) kpt: Pair,
    pub(super) kgt: Pair,
    /// Angular accelerations per N m of (motor, load): `tp`, `tg`.
    pub(super) torque: Pair,
}

impl LaneCoeffs {
    pub(super) fn new(c: &Coeffs) -> Self {
        let k = Pair::splat;
        let h = &c.helix;
        let helices = |f: fn(&super::gear::HelixCoeffs) -> f64| Pair::new(f(&h[0]), f(&h[1]));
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
            g: k(c.g),
            a_py: k(c.a_py),
            a_pz: helices(|h| h.a_pz),
            a_pth: k(c.a_pth),
            a_gy: k(c.a_gy),
            a_gz: helices(|h| h.a_gz),
            a_gth: k(c.a_gth),
            kpy: k(c.kpy),
            cpy: k(c.cpy),
            kgy: k(c.kgy),
            cgy: k(c.cgy),
            kpz: k(c.kpz),
            cpz: k(c.cpz),
            kgz: k(c.kgz),
            cgz: k(c.cgz),
            kplr: k(c.kplr),
            cplr: k(c.cplr),
            kglr: k(c.kglr),
            cglr: k(c.cglr),
            kpt: k(c.kpt),
            kgt: k(c.kgt),
            torque: Pair::new(c.tp, c.tg),
        }
    }
}
