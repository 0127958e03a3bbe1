//! The test functions of the bifurcations at a point of a branch (docs/orbits.md,
//! "Continuation"): the tangent's speed component (folds), det(P' + I) (period
//! doublings), det(P' - I) (branch points), the moduli of the complex multipliers
//! (Neimark-Sacker points) and the sequence of switches (grazings).

use super::continuation::Point;
use nalgebra::{Complex, DMatrix};

/// The test functions at a point.
pub(super) struct Tests {
    pub fold: f64,
    pub doubling: f64,
    pub branching: f64,
    pub unstable: usize,
    pub sequence: Sequence,
}

/// The switches over an orbit: per helix, the (from, to) mode codes in cyclic order
/// (`locate::sequence`).
pub(super) type Sequence = [Vec<(u8, u8)>; 2];

pub(super) fn tests(p: &Point) -> Tests {
    let m = &p.orbit.monodromy;
    let n = m.nrows();
    Tests {
        fold: p.tangent[n],
        doubling: doubling_test(p),
        branching: branching_test(p),
        unstable: p
            .orbit
            .multipliers
            .iter()
            .filter(|m| m.norm() > 1.0)
            .count(),
        sequence: super::locate::sequence(p),
    }
}

/// det(M + I) = prod (mu_i + 1): changes sign where a real multiplier crosses -1.
pub(super) fn doubling_test(p: &Point) -> f64 {
    let m = &p.orbit.monodromy;
    (m + DMatrix::identity(m.nrows(), m.ncols())).determinant()
}

/// det(M - I) = prod (mu_i - 1): changes sign where a real multiplier crosses +1.
pub(super) fn branching_test(p: &Point) -> f64 {
    let m = &p.orbit.monodromy;
    (m - DMatrix::identity(m.nrows(), m.ncols())).determinant()
}

/// |mu| - 1 of the complex multiplier nearest the unit circle (1 without one).
pub(super) fn torus_test(p: &Point) -> f64 {
    p.orbit
        .multipliers
        .iter()
        .filter(|m| m.im.abs() > 1e-9)
        .map(|m| m.norm() - 1.0)
        .min_by(|x, y| x.abs().total_cmp(&y.abs()))
        .unwrap_or(1.0)
}

/// |mu| - 1 of the largest complex multiplier (-1 without one).
pub(super) fn outer_torus_test(p: &Point) -> f64 {
    p.orbit
        .multipliers
        .iter()
        .filter(|m| m.im.abs() > 1e-9)
        .map(|m| m.norm() - 1.0)
        .fold(-1.0, f64::max)
}

/// |mu| - 1 of the complex pair of rank `rank` by modulus, the largest first (-1 where
/// there are fewer pairs): each rank's modulus is continuous along the branch, so the
/// pairs that cross within one step cross 1 one rank at a time.
pub(super) fn ranked_torus_test(p: &Point, rank: usize) -> f64 {
    let mut moduli: Vec<f64> = p
        .orbit
        .multipliers
        .iter()
        .filter(|m| m.im > 1e-9)
        .map(|m| m.norm())
        .collect();
    moduli.sort_by(|x, y| y.total_cmp(x));
    moduli.get(rank).map_or(-1.0, |m| m - 1.0)
}

pub(super) fn fold_test(p: &Point) -> f64 {
    p.tangent[p.tangent.len() - 1]
}

/// The multiplier nearest to `target` (nearest the unit circle when `None`).
pub(super) fn critical(p: &Point, target: Option<Complex<f64>>) -> Complex<f64> {
    let distance = |m: &Complex<f64>| match target {
        Some(t) => (m - t).norm(),
        None => (m.norm() - 1.0).abs(),
    };
    p.orbit
        .multipliers
        .iter()
        .copied()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .unwrap_or_default()
}
