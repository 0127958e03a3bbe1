//! Following a branch of period-k orbits step by step (docs/orbits.md,
//! "Continuation"), and the bifurcations met on the way: folds (the tangent's speed
//! component changes sign), period doublings (det(M + I) changes sign: a real multiplier
//! crosses -1), Neimark-Sacker points (a complex pair leaves or enters the unit circle)
//! and grazings (the sequence of contact switches changes). Folds and period doublings
//! are located by regula falsi on the arclength; at a period doubling the branch of
//! period 2k starts along the null vector of M + I.

use super::continuation::{Continuation, Point};
use super::test_functions::{
    branching_test, critical, doubling_test, fold_test, outer_torus_test, ranked_torus_test, tests,
    torus_test,
};
use super::OrbitError;
use nalgebra::{Complex, DMatrix, DVector};

/// The least cosine between the tangents of consecutive points.
const MIN_TANGENT_COSINE: f64 = 0.98;

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub enum BifurcationKind {
    Fold,
    PeriodDoubling,
    NeimarkSacker,
    Grazing,
    /// det(P' - I) changes sign without a fold: another branch crosses this one (on a
    /// branch of period 2k, the period-k branch at its period doubling; else a
    /// symmetry-breaking pitchfork of the two helices).
    BranchPoint,
}

/// A bifurcation met between two points of a branch.
#[derive(Clone, Debug)]
pub struct Bifurcation {
    pub kind: BifurcationKind,
    /// The parameter's value (rad/s or the torque level): of the located point, else
    /// the mean of the two points around it.
    pub value: f64,
    /// The speed there (rad/s; the fixed one of a torque-level continuation).
    pub speed: f64,
    /// The located point (folds and period doublings), else `None`.
    pub point: Option<Point>,
    /// The critical multiplier (at the located point, else at the later point).
    pub multiplier: Complex<f64>,
    /// Index of the point after it in the branch.
    pub after: usize,
}

/// A branch of period-k orbits.
#[derive(Clone, Debug)]
pub struct Branch {
    pub period: usize,
    pub points: Vec<Point>,
    pub bifurcations: Vec<Bifurcation>,
    /// Why the continuation stopped.
    pub end: String,
    /// The parameter's value where a branch of period 2k came back to the period-k
    /// branch.
    pub returned: Option<f64>,
    /// Where a branch of period 2k was born (`Continuation::diagram`): the index of its
    /// period-k branch and of the period doubling among that branch's bifurcations.
    pub born_at: Option<(usize, usize)>,
}

impl Continuation {
    /// Follows the branch of period `period` from `start` along its tangent until it
    /// leaves the parameter's range, the step falls below `ds_min` or `max_points` are reached.
    pub fn follow(&self, start: Point, period: usize) -> Branch {
        let s = &self.settings;
        let mut branch = Branch {
            period,
            points: vec![start],
            bifurcations: Vec::new(),
            end: format!("{} points", s.max_points),
            returned: None,
            born_at: None,
        };
        let mut ds = s.ds;
        while branch.points.len() < s.max_points {
            let last = branch.points.last().expect("a start");
            let predicted = last.unknowns() + &last.tangent * ds;
            let next = match self.correct_from(&predicted, &last.tangent, period, &last.jacobian) {
                Ok(p) => p,
                Err(e) => {
                    ds *= 0.5;
                    if ds < s.ds_min {
                        branch.end = format!(
                            "step below {} at {}: {e}",
                            s.ds_min,
                            self.describe(self.value(last))
                        );
                        break;
                    }
                    continue;
                }
            };
            // A step that turns the tangent much may have stepped over a fold pair or
            // a knee: taken again shorter.
            if next.tangent.dot(&last.tangent) < MIN_TANGENT_COSINE && ds > s.ds_min * 2.0 {
                ds *= 0.5;
                continue;
            }
            let found = self.detect(last, &next, ds, period, branch.points.len());
            // A branch of period 2k that comes back to the branch of period k (at a
            // period doubling) would go on along its own orbits shifted by k periods,
            // or along the period-k branch itself: it stops at the first point that is
            // an orbit of period k (to 1e-6; where a grazing hides the branch point, the
            // sign test alone would miss it).
            let returned = period.is_multiple_of(2) && self.is_periodic(&next, period / 2, 1e-6);
            let at = found
                .iter()
                .filter(|f| f.kind == BifurcationKind::BranchPoint)
                .map(|f| f.value)
                .next()
                .unwrap_or(self.value(&next));
            branch.bifurcations.extend(found);
            if returned {
                branch.returned = Some(at);
                branch.end = format!(
                    "back on the period-{} branch at {}",
                    period / 2,
                    self.describe(at)
                );
                // Not kept: an orbit of period k is no point of this branch.
                break;
            }
            let value = self.value(&next);
            branch.points.push(next);
            if !(s.from..=s.to).contains(&value) {
                branch.end = format!("left the range at {}", self.describe(value));
                break;
            }
            ds = (ds * 1.5).min(s.ds_max);
        }
        branch
    }

    /// The bifurcations between consecutive points `a` and `b` (`b` reached with step
    /// `ds` from `a`, and to be stored at index `after`).
    fn detect(
        &self,
        a: &Point,
        b: &Point,
        ds: f64,
        period: usize,
        after: usize,
    ) -> Vec<Bifurcation> {
        let (ta, tb) = (tests(a), tests(b));
        let mut found = Vec::new();
        let middle = 0.5 * (self.value(a) + self.value(b));
        let middle_speed = 0.5 * (a.speed + b.speed);
        let located = |kind, test: &dyn Fn(&Point) -> f64, ga: f64, gb: f64, target| {
            let point = self.locate(a, ds, ga, gb, test, period);
            let at = point.as_ref().unwrap_or(b);
            Bifurcation {
                kind,
                value: point.as_ref().map_or(middle, |p| self.value(p)),
                speed: point.as_ref().map_or(middle_speed, |p| p.speed),
                multiplier: critical(at, target),
                point,
                after,
            }
        };
        let fold = ta.fold.signum() != tb.fold.signum();
        let doubling = ta.doubling.signum() != tb.doubling.signum();
        if fold {
            found.push(located(
                BifurcationKind::Fold,
                &fold_test,
                ta.fold,
                tb.fold,
                Some(Complex::new(1.0, 0.0)),
            ));
        }
        if doubling {
            found.push(located(
                BifurcationKind::PeriodDoubling,
                &doubling_test,
                ta.doubling,
                tb.doubling,
                Some(Complex::new(-1.0, 0.0)),
            ));
        }
        // At a grazing the multipliers jump (the flow is not smooth there): a sign
        // change of det(P' - I) across one is the grazing's, not a branch point.
        let smooth = ta.sequence == tb.sequence;
        if !fold && smooth && ta.branching.signum() != tb.branching.signum() {
            found.push(located(
                BifurcationKind::BranchPoint,
                &branching_test,
                ta.branching,
                tb.branching,
                Some(Complex::new(1.0, 0.0)),
            ));
        }
        let crossing = critical(b, None);
        // Complex pairs that left or entered the unit circle (with symmetric helices two
        // may cross within one step, the helices' in-phase and anti-phase pairs).
        let change = ta.unstable.abs_diff(tb.unstable);
        let pairs = if change % 2 == 0 { change / 2 } else { 0 };
        if !fold && !doubling && smooth && pairs > 1 && crossing.im.abs() > 1e-9 {
            found.extend(self.pairs_crossing(a, b, ds, period, after, pairs));
        } else if !fold && !doubling && smooth && pairs > 0 && crossing.im.abs() > 1e-9 {
            let mut ns = located(
                BifurcationKind::NeimarkSacker,
                &torus_test,
                torus_test(a),
                torus_test(b),
                None,
            );
            // The nearest complex pair may change between the points (two pairs crossing
            // close together): then the largest complex pair's modulus, which crosses 1
            // at one of them; a location that does not end on the unit circle is dropped.
            let on_circle = |b: &Bifurcation| {
                b.point.as_ref().is_some_and(|p| {
                    torus_test(p).abs() <= 1e-6 || outer_torus_test(p).abs() <= 1e-6
                })
            };
            if !on_circle(&ns) {
                ns = located(
                    BifurcationKind::NeimarkSacker,
                    &outer_torus_test,
                    outer_torus_test(a),
                    outer_torus_test(b),
                    None,
                );
            }
            if !on_circle(&ns) {
                ns.point = None;
                ns.value = middle;
                ns.speed = middle_speed;
            }
            // The further pairs of the same step, not located.
            let unlocated = Bifurcation {
                point: None,
                value: middle,
                speed: middle_speed,
                ..ns.clone()
            };
            found.push(ns);
            found.extend(std::iter::repeat_n(unlocated, pairs - 1));
        }
        if !smooth {
            let point = self.locate_grazing(a, ds, &ta.sequence, period);
            found.push(Bifurcation {
                kind: BifurcationKind::Grazing,
                value: point.as_ref().map_or(middle, |p| self.value(p)),
                speed: point.as_ref().map_or(middle_speed, |p| p.speed),
                multiplier: critical(point.as_ref().unwrap_or(b), None),
                point,
                after,
            });
        }
        found
    }

    /// The Neimark-Sacker points of `pairs` complex pairs that cross the unit circle
    /// within the step `ds` from `a` to `b`: each located by regula falsi on the modulus
    /// of its rank among the complex pairs (`ranked_torus_test`), kept where it ends on
    /// the circle to 1e-6; the pairs not located reported at the step's middle.
    fn pairs_crossing(
        &self,
        a: &Point,
        b: &Point,
        ds: f64,
        period: usize,
        after: usize,
        pairs: usize,
    ) -> Vec<Bifurcation> {
        let outside = |p: &Point| (0..).take_while(|&r| ranked_torus_test(p, r) > 0.0).count();
        let (na, nb) = (outside(a), outside(b));
        let mut found = Vec::new();
        for rank in na.min(nb)..na.max(nb) {
            let test = move |p: &Point| ranked_torus_test(p, rank);
            let point = self.locate(a, ds, test(a), test(b), &test, period);
            let point = point.filter(|p| test(p).abs() <= 1e-6);
            let at = point.as_ref().unwrap_or(b);
            found.push(Bifurcation {
                kind: BifurcationKind::NeimarkSacker,
                value: point
                    .as_ref()
                    .map_or(0.5 * (self.value(a) + self.value(b)), |p| self.value(p)),
                speed: point
                    .as_ref()
                    .map_or(0.5 * (a.speed + b.speed), |p| p.speed),
                multiplier: critical(at, None),
                point,
                after,
            });
        }
        while found.len() < pairs {
            let mut unlocated = found.last().cloned().expect("a pair crossed");
            unlocated.point = None;
            found.push(unlocated);
        }
        found.sort_by(|x, y| {
            (x.value - self.value(a))
                .abs()
                .total_cmp(&(y.value - self.value(a)).abs())
        });
        found
    }

    /// Whether the orbit of point `p` is already periodic over `period` mesh periods
    /// (to `tolerance` in the state scales).
    pub fn is_periodic(&self, p: &Point, period: usize, tolerance: f64) -> bool {
        let image = self.model(p.coordinate).and_then(|model| {
            self.shooting(&model, p.coordinate)
                .image(&p.orbit.coordinates, period)
        });
        image.is_ok_and(|i| (i - &p.orbit.coordinates).amax() <= tolerance)
    }

    /// The first point of the period-2k branch born at the period doubling `at` (a point
    /// of the period-k branch): along the null vector v of M + I, on the hyperplane
    /// normal to (v, 0) a step `ds` away, and not an orbit of period k.
    pub fn doubled(&self, at: &Point, period: usize) -> Result<Point, OrbitError> {
        let m = &at.orbit.monodromy;
        let n = m.nrows();
        let svd = (m + DMatrix::identity(n, n)).svd(false, true);
        let v_t = svd.v_t.expect("V requested");
        let smallest = svd.singular_values.imin();
        let mut direction = DVector::zeros(n + 1);
        direction
            .rows_mut(0, n)
            .copy_from(&v_t.row(smallest).transpose());
        let mut last = OrbitError::NoConvergence("no period-doubled orbit found".into());
        for ds in [0.05, 0.02, 0.1, 0.2] {
            let predicted = at.unknowns() + &direction * ds;
            match self.correct(&predicted, &direction, 2 * period) {
                Ok(p) if !self.is_periodic(&p, period, 1e-6) => return Ok(p),
                Ok(_) => {}
                Err(e) => last = e,
            }
        }
        Err(last)
    }
}
