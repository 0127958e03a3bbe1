//! Fast sine and cosine for the mesh phase (the right-hand side's only transcendental
//! functions): measured in docs/decisions.md, "Performance".

use crate::math;
use crate::pair::Pair;

/// Largest |x| taken by the inlined reduction of `sin_cos` (k = round(32 x / pi) < 2^27,
/// so that k times each 26-bit part of pi/32 is exact); beyond it, the library's.
const FAST_TRIG_LIMIT: f64 = 1.3e7;

/// sin and cos of k pi / 32, k = 0..63 (correctly rounded).
#[allow(clippy::approx_constant)] // the entries at pi/4 are 1/sqrt(2), on purpose
static TABLE: [(f64, f64); 64] = [
    (0.0, 1.0),
    (0.0980171403295606, 0.9951847266721969),
    (0.19509032201612828, 0.9807852804032304),
    (0.2902846772544624, 0.9569403357322088),
    (0.3826834323650898, 0.9238795325112867),
    (0.47139673682599764, 0.881921264348355),
    (0.5555702330196022, 0.8314696123025452),
    (0.6343932841636455, 0.773010453362737),
    (0.7071067811865476, 0.7071067811865476),
    (0.773010453362737, 0.6343932841636455),
    (0.8314696123025452, 0.5555702330196022),
    (0.881921264348355, 0.47139673682599764),
    (0.9238795325112867, 0.3826834323650898),
    (0.9569403357322088, 0.2902846772544624),
    (0.9807852804032304, 0.19509032201612828),
    (0.9951847266721969, 0.0980171403295606),
    (1.0, 0.0),
    (0.9951847266721969, -0.0980171403295606),
    (0.9807852804032304, -0.19509032201612828),
    (0.9569403357322088, -0.2902846772544624),
    (0.9238795325112867, -0.3826834323650898),
    (0.881921264348355, -0.47139673682599764),
    (0.8314696123025452, -0.5555702330196022),
    (0.773010453362737, -0.6343932841636455),
    (0.7071067811865476, -0.7071067811865476),
    (0.6343932841636455, -0.773010453362737),
    (0.5555702330196022, -0.8314696123025452),
    (0.47139673682599764, -0.881921264348355),
    (0.3826834323650898, -0.9238795325112867),
    (0.2902846772544624, -0.9569403357322088),
    (0.19509032201612828, -0.9807852804032304),
    (0.0980171403295606, -0.9951847266721969),
    (0.0, -1.0),
    (-0.0980171403295606, -0.9951847266721969),
    (-0.19509032201612828, -0.9807852804032304),
    (-0.2902846772544624, -0.9569403357322088),
    (-0.3826834323650898, -0.9238795325112867),
    (-0.47139673682599764, -0.881921264348355),
    (-0.5555702330196022, -0.8314696123025452),
    (-0.6343932841636455, -0.773010453362737),
    (-0.7071067811865476, -0.7071067811865476),
    (-0.773010453362737, -0.6343932841636455),
    (-0.8314696123025452, -0.5555702330196022),
    (-0.881921264348355, -0.47139673682599764),
    (-0.9238795325112867, -0.3826834323650898),
    (-0.9569403357322088, -0.2902846772544624),
    (-0.9807852804032304, -0.19509032201612828),
    (-0.9951847266721969, -0.0980171403295606),
    (-1.0, 0.0),
    (-0.9951847266721969, 0.0980171403295606),
    (-0.9807852804032304, 0.19509032201612828),
    (-0.9569403357322088, 0.2902846772544624),
    (-0.9238795325112867, 0.3826834323650898),
    (-0.881921264348355, 0.47139673682599764),
    (-0.8314696123025452, 0.5555702330196022),
    (-0.773010453362737, 0.6343932841636455),
    (-0.7071067811865476, 0.7071067811865476),
    (-0.6343932841636455, 0.773010453362737),
    (-0.5555702330196022, 0.8314696123025452),
    (-0.47139673682599764, 0.881921264348355),
    (-0.3826834323650898, 0.9238795325112867),
    (-0.2902846772544624, 0.9569403357322088),
    (-0.19509032201612828, 0.9807852804032304),
    (-0.0980171403295606, 0.9951847266721969),
];

/// sin(x) and cos(x) together, inlined and short in latency (the right-hand side is a
/// chain of dependent evaluations): x = k pi/32 + r with a three-part Cody-Waite
/// reduction (|r| <= pi/64), Taylor polynomials of sin r and cos r to r^9 and r^8
/// (truncation below 1e-19) evaluated in Estrin form, and the table of sin, cos (k pi/32).
/// Within 2 ulp of the library for |x| < 1.3e7 (the mesh phase of 14 minutes at
/// 5000 rpm); beyond that it calls `f64::sin_cos`.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN takes the library path
pub fn sin_cos(x: f64) -> (f64, f64) {
    const INV_STEP: f64 = 10.185916357881302; // 32 / pi
    const STEP_1: f64 = 0.09817477129399776; // pi / 32 in three parts of 26, 26, 53 bits
    const STEP_2: f64 = -8.69316729712466e-10;
    const STEP_3: f64 = 3.827021247335479e-18;
    // 1.5 * 2^52: adding it rounds to an integer, held in the low mantissa bits.
    const SHIFT: f64 = 6755399441055744.0;
    if !(x.abs() < FAST_TRIG_LIMIT) {
        return math::sin_cos(x);
    }
    let shifted = x * INV_STEP + SHIFT;
    let index = (shifted.to_bits() & 63) as usize;
    let k = shifted - SHIFT;
    let r = ((x - k * STEP_1) - k * STEP_2) - k * STEP_3;
    let z = r * r;
    let z2 = z * z;
    // sin r = r (1 - z/6 + z^2/120 - z^3/5040 + z^4/362880)
    let sp =
        (1.0 - z * (1.0 / 6.0)) + z2 * ((1.0 / 120.0 - z * (1.0 / 5040.0)) + z2 * (1.0 / 362880.0));
    let sr = r * sp;
    // cos r = 1 - z/2 + z^2/24 - z^3/720 + z^4/40320
    let cp = (z2 * (1.0 / 24.0 - z * (1.0 / 720.0)) + z2 * z2 * (1.0 / 40320.0)) - z * 0.5;
    let (sk, ck) = TABLE[index];
    // cos r = 1 + cp: sin x = sk + (sk cp + ck sr), cos x = ck + (ck cp - sk sr).
    (sk + (sk * cp + ck * sr), ck + (ck * cp - sk * sr))
}

/// `sin_cos` of two arguments (the two helices) at once, lane by lane the same
/// operations, so bit-identical to two calls: one SSE2 pair (`Pair`) for both.
#[inline(always)]
pub fn sin_cos2(x: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let (s, c) = sin_cos_pair(Pair::from_array(x));
    (s.to_array(), c.to_array())
}

/// `sin_cos2` on a pair.
#[inline(always)]
pub(crate) fn sin_cos_pair(x: Pair) -> (Pair, Pair) {
    const INV_STEP: f64 = 10.185916357881302; // 32 / pi
    const STEP_1: f64 = 0.09817477129399776;
    const STEP_2: f64 = -8.69316729712466e-10;
    const STEP_3: f64 = 3.827021247335479e-18;
    const SHIFT: f64 = 6755399441055744.0;
    // NaN takes the library path.
    if !x.abs_below(FAST_TRIG_LIMIT) {
        let [x0, x1] = x.to_array();
        let (a, b) = (sin_cos(x0), sin_cos(x1));
        return (Pair::new(a.0, b.0), Pair::new(a.1, b.1));
    }
    let k = Pair::splat;
    let shifted = x * k(INV_STEP) + k(SHIFT);
    let n = shifted - k(SHIFT);
    let r = ((x - n * k(STEP_1)) - n * k(STEP_2)) - n * k(STEP_3);
    let z = r * r;
    let z2 = z * z;
    let sp = (k(1.0) - z * k(1.0 / 6.0))
        + z2 * ((k(1.0 / 120.0) - z * k(1.0 / 5040.0)) + z2 * k(1.0 / 362880.0));
    let sr = r * sp;
    let cp = (z2 * (k(1.0 / 24.0) - z * k(1.0 / 720.0)) + z2 * z2 * k(1.0 / 40320.0)) - z * k(0.5);
    let entry = |s: f64| TABLE[(s.to_bits() & 63) as usize];
    let [s0, s1] = shifted.to_array();
    let (t0, t1) = (entry(s0), entry(s1));
    let sk = Pair::new(t0.0, t1.0);
    let ck = Pair::new(t0.1, t1.1);
    (sk + (sk * cp + ck * sr), ck + (ck * cp - sk * sr))
}

/// sin(x), as `sin_cos(x).0` (the cosine's polynomial is dropped by the optimiser).
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inlined_trig_matches_the_library() {
        let mut worst: f64 = 0.0;
        let mut x: f64 = -2e7;
        let mut state: u64 = 0x9e3779b97f4a7c15;
        // Dense near zero and the quadrant boundaries, sparse far out, and random.
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (se, ce) = x.sin_cos();
            let e = (s - se).abs().max((c - ce).abs());
            worst = worst.max(e);
            assert!(e <= 4.5e-16, "x = {x}: ({s}, {c}) vs ({se}, {ce})");
        };
        for k in -2000..=2000 {
            let q = k as f64 * std::f64::consts::FRAC_PI_4;
            for d in [-1e-9, 0.0, 1e-9, 0.3, -0.3] {
                check(q + d);
            }
        }
        while x < 2e7 {
            check(x);
            x += 9771.23456789;
        }
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            check((u - 0.5) * 2e5);
            check((u - 0.5) * 20.0);
        }
        for x in [0.0, -0.0, 1e-300, 1.6e6, -1.7e6, 1.29e7, -1.31e7, 1e10] {
            check(x);
        }
        assert!(sin_cos(f64::NAN).0.is_nan());
        for x in [0.3, -2.0, 1.6e6, 1.31e7, f64::NAN] {
            let (s2, c2) = sin_cos2([x, 0.7 - x]);
            for (j, xj) in [x, 0.7 - x].into_iter().enumerate() {
                let (s1, c1) = sin_cos(xj);
                assert!(s2[j].to_bits() == s1.to_bits() || s1.is_nan(), "{xj}");
                assert!(c2[j].to_bits() == c1.to_bits() || c1.is_nan(), "{xj}");
            }
        }
        assert!(worst < 4.5e-16);
    }
}
