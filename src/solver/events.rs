//! Location of a sign change of one event function on the dense output of a step.

/// An event the integrator located: event function `index` changed sign at `time`
/// (the end of the step it took to get there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    pub time: f64,
    pub index: usize,
    /// true when the function went from <= 0 to > 0.
    pub rising: bool,
}

/// A bracket [lo, hi] of a root: the function has its old sign at `lo` and its new sign
/// at `hi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bracket {
    pub lo: f64,
    pub hi: f64,
}

/// Narrows the bracket of a sign change of `g` on [t_lo, t_hi] until it is no wider
/// than `width`. `g_lo` must have the old sign (`rising` false: > 0; true: <= 0) and
/// `g_hi` the new one; a `g_lo` of the wrong sign (an event function sitting at round-off
/// from zero at the start of the step) is treated as zero.
///
/// Illinois regula falsi (superlinear, never leaves the bracket) with a bisection
/// whenever the secant point would fall outside the bracket or on its ends.
pub fn locate(
    mut g: impl FnMut(f64) -> f64,
    rising: bool,
    t_lo: f64,
    g_lo: f64,
    t_hi: f64,
    g_hi: f64,
    width: f64,
) -> Bracket {
    let is_new = |v: f64| (v > 0.0) == rising;
    let (mut lo, mut hi) = (t_lo, t_hi);
    let mut g_lo = if is_new(g_lo) { 0.0 } else { g_lo };
    let mut g_hi = g_hi;
    // Which end was kept in the last iteration: Illinois halves its value when the same
    // end survives twice, which keeps the regula falsi from stalling.
    let mut kept_lo_twice = 0i32;
    for _ in 0..200 {
        if hi - lo <= width {
            break;
        }
        let mut t = if g_hi != g_lo {
            hi - g_hi * (hi - lo) / (g_hi - g_lo)
        } else {
            f64::NAN
        };
        if !(t > lo && t < hi) {
            t = 0.5 * (lo + hi);
            if !(t > lo && t < hi) {
                break; // adjacent floating-point numbers
            }
        }
        let v = g(t);
        if is_new(v) {
            hi = t;
            g_hi = v;
            if kept_lo_twice >= 1 {
                g_lo *= 0.5;
            }
            kept_lo_twice = kept_lo_twice.max(0) + 1;
        } else {
            lo = t;
            g_lo = v;
            if kept_lo_twice <= -1 {
                g_hi *= 0.5;
            }
            kept_lo_twice = kept_lo_twice.min(0) - 1;
        }
    }
    Bracket { lo, hi }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_a_cubic_root_to_the_requested_width() {
        // (t - 0.3)^3 is flat at its root: the plain regula falsi would stall there.
        let b = locate(
            |t| (t - 0.3f64).powi(3),
            true,
            0.0,
            -0.027,
            1.0,
            0.343,
            1e-14,
        );
        assert!(b.hi - b.lo <= 1e-14);
        assert!(b.lo <= 0.3 + 1e-15 && b.hi >= 0.3 - 1e-15, "{b:?}");
    }

    #[test]
    fn a_start_value_of_the_wrong_sign_still_brackets_the_root() {
        // A rising event whose function reads +1e-18 at the start of the step (round-off
        // after the previous event) while the crossing that matters is at 0.5.
        let b = locate(
            |t| if t < 0.5 { -1.0 } else { 1.0 },
            true,
            0.0,
            1e-18,
            1.0,
            1.0,
            1e-12,
        );
        assert!(
            (b.lo - 0.5).abs() <= 1e-12 && (b.hi - 0.5).abs() <= 1e-12,
            "{b:?}"
        );
    }
}
