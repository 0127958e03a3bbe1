//! The step-size ladder of the exponential method and its controller's arithmetic
//! (docs/model.md section 9, "The exponential method").

/// Step sizes are 2^(k / 8) s: the controller's choice is rounded down onto this ladder
/// (`rung_below`), so that a run at a steady step reuses a few coefficient sets.
const RUNGS: [f64; 8] = [
    1.0,
    1.0905077326652577,
    1.189207115002721,
    1.2968395546510096,
    std::f64::consts::SQRT_2,
    1.5422108254079407,
    1.681_792_830_507_429,
    1.8340080864093424,
];

/// log2(x) for x > 0 normal, to about 1e-4: the controller's factor needs no more, and
/// this costs a few operations instead of libm's log and exp per step (docs/decisions.md).
#[inline(always)]
pub(super) fn rough_log2(x: f64) -> f64 {
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as f64 - 1023.0;
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    // log2(m) on [1, 2) through t = (m - 1)/(m + 1): 2/ln2 (t + t^3/3 + t^5/5 + t^7/7).
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    exponent + 2.0 / std::f64::consts::LN_2 * t * (1.0 + t2 * (1.0 / 3.0 + t2 * (0.2 + t2 / 7.0)))
}

/// 2^x for |x| < 1000, to about 1e-7 (`rough_log2`).
#[inline(always)]
pub(super) fn rough_exp2(x: f64) -> f64 {
    let k = x.floor();
    let f = (x - k) * std::f64::consts::LN_2;
    // e^f on [0, ln 2) by its Taylor series to f^7.
    let mut term = 1.0;
    let mut sum = 1.0;
    for j in 1..8 {
        term *= f / j as f64;
        sum += term;
    }
    sum * f64::from_bits(((k as i64 + 1023) as u64) << 52)
}

/// The largest 2^(k/8) <= h (h > 0, normal): from h's exponent and mantissa.
#[inline(always)]
pub(super) fn rung_below(h: f64) -> f64 {
    let bits = h.to_bits();
    let exponent = bits & (0x7ff << 52);
    let power = f64::from_bits(exponent);
    let mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    let j = RUNGS.iter().rposition(|&r| r <= mantissa).unwrap_or(0);
    power * RUNGS[j]
}
#[cfg(test)]
mod tests {
    use super::*;

    /// The controller's logarithm and power against libm's, and the ladder's rungs.
    #[test]
    fn rough_log2_and_exp2_are_close_enough_for_the_controller() {
        for x in [1e-4, 3.7e-3, 0.5, 0.99, 1.0, 1.7, 12.0, 3e5] {
            let e = (rough_log2(x) - x.log2()).abs();
            assert!(e < 1e-4, "log2({x}): {e:e}");
        }
        for x in [-13.2, -1.0, -0.3, 0.0, 0.7, 2.5] {
            let e = (rough_exp2(x) / x.exp2() - 1.0).abs();
            assert!(e < 1e-6, "exp2({x}): {e:e}");
        }
        for h in [1e-6, 1.6e-5, 3.14159e-5] {
            let r = rung_below(h);
            assert!(r <= h && r > h / 1.0906, "rung below {h}: {r}");
            let k = (8.0 * r.log2()).round();
            assert!(
                (r / (k / 8.0).exp2() - 1.0).abs() < 1e-15,
                "{r} is not 2^(k/8)"
            );
        }
    }
}
