//! Locating a bifurcation between two points of a branch (docs/orbits.md,
//! "Continuation"): regula falsi on the arclength for a test function's zero (folds,
//! period doublings, branch points, Neimark-Sacker points), bisection for a change of
//! the sequence of switches (grazings).

use super::continuation::{Continuation, Point};
use super::test_functions::Sequence;

/// Iterations of regula falsi at most (two complex pairs crossing within one step make
/// the ranked moduli kinked, and Illinois slower).
const LOCATE_ITERATIONS: usize = 30;

/// Bisections of a grazing's step: its location to 2^-12 of the step.
const GRAZING_BISECTIONS: usize = 12;

/// The switches of a point's orbit, per helix, as a cyclic sequence: the order between
/// the two helices' switches (simultaneous ones with symmetric helices fall either way
/// by rounding) and where the cycle starts (a switch that moves across t = 0) are no
/// grazing, so each helix's word of (from, to) is taken at its least rotation.
pub(super) fn sequence(p: &Point) -> Sequence {
    let word = |helix: usize| {
        let w: Vec<_> = p
            .orbit
            .flow
            .switches
            .iter()
            .filter(|s| s.helix == helix)
            .map(|s| (s.from.code(), s.to.code()))
            .collect();
        (0..w.len().max(1))
            .map(|k| {
                let mut r = w.clone();
                r.rotate_left(k.min(w.len().saturating_sub(1)));
                r
            })
            .min()
            .unwrap_or_default()
    };
    [word(0), word(1)]
}

impl Continuation {
    /// Regula falsi (Illinois) on the arclength from `a` for a zero of `test`, which is
    /// `ga` at `a` and `gb` at the step `ds`; `None` if a corrector fails.
    pub(super) fn locate(
        &self,
        a: &Point,
        ds: f64,
        ga: f64,
        gb: f64,
        test: &dyn Fn(&Point) -> f64,
        period: usize,
    ) -> Option<Point> {
        let u = a.unknowns();
        let (mut lo, mut glo, mut hi, mut ghi) = (0.0, ga, ds, gb);
        let mut best: Option<Point> = None;
        for _ in 0..LOCATE_ITERATIONS {
            let x = hi - ghi * (hi - lo) / (ghi - glo);
            let p = self
                .correct_from(&(&u + &a.tangent * x), &a.tangent, period, &a.jacobian)
                .ok()?;
            let g = test(&p);
            if g.signum() == glo.signum() {
                (lo, glo) = (x, g);
                ghi *= 0.5;
            } else {
                (hi, ghi) = (x, g);
                glo *= 0.5;
            }
            best = Some(p);
            if (hi - lo).abs() <= 1e-7 * ds.abs().max(1e-12) {
                break;
            }
        }
        best
    }

    /// The first point past `a` (within the step `ds`) whose sequence of switches is not
    /// `before`, by bisection; `None` if a corrector fails.
    pub(super) fn locate_grazing(
        &self,
        a: &Point,
        ds: f64,
        before: &Sequence,
        period: usize,
    ) -> Option<Point> {
        let u = a.unknowns();
        let (mut lo, mut hi) = (0.0, ds);
        let mut best = None;
        for _ in 0..GRAZING_BISECTIONS {
            let x = 0.5 * (lo + hi);
            let p = self
                .correct(&(&u + &a.tangent * x), &a.tangent, period)
                .ok()?;
            if sequence(&p) == *before {
                lo = x;
            } else {
                hi = x;
                best = Some(p);
            }
        }
        best.or_else(|| {
            self.correct(&(&u + &a.tangent * hi), &a.tangent, period)
                .ok()
        })
    }
}
