//! The continuation against the brute-force sweep (docs/orbits.md section 8): the folds
//! of the paper's case bracket the jumps of an up and a down sweep through `Simulation`,
//! each point continued from the previous one's final state (the state of
//! `Simulation::continue_at`, as `examples/sweep` does, docs/sweeps.md), with the clock
//! set back to 0 at a mesh period's end so that the excitation's phase w_h t carries on
//! (under the time phase a new w_h at the same t would shift it by dw_h t).

use crate::support::*;
use double_helical_gear::model::{ContactLaw, Torques};
use double_helical_gear::orbits::{BifurcationKind, Continuation, ContinuationSettings};

/// The sweep's speed step (rpm), its first speed and its number of points.
const STEP: f64 = 10.0;
const FIRST: f64 = 5803.0;
const POINTS: usize = 41;
/// The index of the largest change of `factors` between neighbours: the jump is between
/// `index - 1` and `index`.
fn jump(factors: &[f64]) -> usize {
    (1..factors.len())
        .max_by(|&a, &b| {
            let (da, db) = (
                (factors[a] - factors[a - 1]).abs(),
                (factors[b] - factors[b - 1]).abs(),
            );
            da.total_cmp(&db)
        })
        .unwrap()
}

/// The paper's case (`paper` law, time phase) from 5800 to 6200 rpm: the period-1 branch
/// continued from 5800 rpm turns at the folds of the contact-loss jump (near 6094 and
/// 5949 rpm); a sweep up and a sweep down, 10 rpm apart (5803 to 6203 rpm), jump
/// between the two sweep speeds around the corresponding fold: the up sweep at the fold
/// of the lower branch, the down sweep at the fold of the upper branch (measured: folds
/// 6094.22 and 5948.57 rpm, jumps between 6093 and 6103 rpm, largest dynamic factor
/// 1.861 to 2.925, and between 5953 and 5943 rpm, 2.784 to 1.571).
#[test]
fn folds_bracket_the_sweep_jumps() {
    let rpm = RPM;
    let settings = ContinuationSettings {
        from: 5800.0 * rpm,
        to: 6220.0 * rpm,
        max_points: 150,
        ..ContinuationSettings::default()
    };
    let continuation = Continuation::new(
        paper(5800.0, ContactLaw::Paper),
        Torques::default(),
        settings,
    )
    .unwrap();
    let guess = continuation.settled(5800.0 * rpm).unwrap();
    let first = continuation
        .first_point(&guess, 5800.0 * rpm, 1, true)
        .unwrap();
    let branch = continuation.follow(first, 1);
    let folds: Vec<f64> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .map(|b| b.speed / rpm)
        .collect();
    assert_eq!(folds.len(), 2, "{folds:?}; {}", branch.end);
    let (fold_up, fold_down) = (folds[0], folds[1]);

    let up: Vec<f64> = (0..POINTS).map(|k| FIRST + STEP * k as f64).collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    let factors = |speeds: &[f64]| -> Vec<f64> {
        let points = sweep(speeds, 1000, 300, 50);
        points.iter().map(|p| p.largest_factor).collect()
    };
    let (factors_up, factors_down) = std::thread::scope(|scope| {
        let up = scope.spawn(|| factors(&up));
        let down = scope.spawn(|| factors(&down));
        (up.join().unwrap(), down.join().unwrap())
    });
    let (j_up, j_down) = (jump(&factors_up), jump(&factors_down));
    let (before_up, at_up) = (up[j_up - 1], up[j_up]);
    let (before_down, at_down) = (down[j_down - 1], down[j_down]);
    println!(
        "folds {fold_up:.2}, {fold_down:.2} rpm; up sweep jumps between {before_up} and \
         {at_up} rpm (largest dynamic factor {:.3} to {:.3}), down between {before_down} and \
         {at_down} rpm ({:.3} to {:.3})",
        factors_up[j_up - 1],
        factors_up[j_up],
        factors_down[j_down - 1],
        factors_down[j_down]
    );
    assert!(before_up < fold_up && fold_up <= at_up, "{fold_up} {at_up}");
    assert!(
        at_down <= fold_down && fold_down < before_down,
        "{fold_down} {at_down}"
    );
}
