//! The continuation against the brute-force sweep (docs/orbits.md section 8): the folds
//! of the paper's case bracket the jumps of an up and a down sweep through `Simulation`,
//! each point continued from the previous one's final state by `Simulation::continue_at`,
//! as `examples/sweep` does (docs/sweeps.md), which keeps the excitation's phase w_h t
//! under the time phase.

use crate::support::*;
use double_helical_gear::orbits::{BifurcationKind, Branch};

/// The sweep's speed step (rpm).
const STEP: f64 = 10.0;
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

/// The folds of the period-1 branch continued from `from` to `to` (rpm), and the speeds
/// between which an up and a down sweep through `first..first + STEP (points - 1)` jump:
/// (the branch, its folds, [before, at] up, [before, at] down), each jump's largest dynamic factors
/// printed.
fn folds_and_jumps(
    from: f64,
    to: f64,
    first: f64,
    points: usize,
) -> (Branch, Vec<f64>, [f64; 2], [f64; 2]) {
    let branch = paper_branch(from, to, 150);
    let folds: Vec<f64> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .map(|b| b.speed / RPM)
        .collect();
    assert_eq!(folds.len(), 2, "{folds:?}; {}", branch.end);

    let up: Vec<f64> = (0..points).map(|k| first + STEP * k as f64).collect();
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
    println!(
        "folds {:.2}, {:.2} rpm; up sweep jumps between {} and {} rpm (largest dynamic \
         factor {:.3} to {:.3}), down between {} and {} rpm ({:.3} to {:.3})",
        folds[0],
        folds[1],
        up[j_up - 1],
        up[j_up],
        factors_up[j_up - 1],
        factors_up[j_up],
        down[j_down - 1],
        down[j_down],
        factors_down[j_down - 1],
        factors_down[j_down]
    );
    (
        branch,
        folds,
        [up[j_up - 1], up[j_up]],
        [down[j_down - 1], down[j_down]],
    )
}

/// The paper's case (`paper` law, time phase) from 5800 to 6220 rpm: the period-1 branch
/// continued from 5800 rpm turns at the folds of the contact-loss jump (near 6094 and
/// 5949 rpm); a sweep up and a sweep down, 10 rpm apart (5803 to 6203 rpm), jump
/// between the two sweep speeds around the corresponding fold: the up sweep at the fold
/// of the lower branch, the down sweep at the fold of the upper branch (measured: folds
/// 6094.22 and 5948.57 rpm, jumps between 6093 and 6103 rpm, largest dynamic factor
/// 1.861 to 2.925, and between 5953 and 5943 rpm, 2.784 to 1.571).
#[test]
fn folds_bracket_the_sweep_jumps() {
    let (_, folds, up, down) = folds_and_jumps(5800.0, 6220.0, 5803.0, 41);
    let (fold_up, fold_down) = (folds[0], folds[1]);
    assert!(up[0] < fold_up && fold_up <= up[1], "{fold_up} {up:?}");
    assert!(
        down[1] <= fold_down && fold_down < down[0],
        "{fold_down} {down:?}"
    );
}

/// The same near the resonance at 4750 rpm (docs/orbits.md section 8): the branch from
/// 4400 rpm folds at 4746.42 rpm (the lower branch's end) and back at 4514.64 rpm. The up
/// sweep (4403 to 4853 rpm) leaves the lower branch at the first fold, for the
/// quasi-periodic motion of the scattered band above the unstable upper branch. The down
/// sweep rides that motion, not a periodic orbit, and falls back to the lower branch where
/// it ends, above the second fold, where the upper period-1 orbit is unstable (measured:
/// up between 4743 and 4753 rpm, 1.742 to 3.513; down between 4563 and 4553 rpm, 3.383
/// to 1.436; the upper orbits around it, at 4546.24 and 4570.71 rpm, |mu_max| 1.121 and
/// 1.150).
#[test]
fn folds_bracket_the_resonance_jumps() {
    let (branch, folds, up, down) = folds_and_jumps(4400.0, 4860.0, 4403.0, 46);
    let (fold_up, fold_down) = (folds[0], folds[1]);
    assert!(up[0] < fold_up && fold_up <= up[1], "{fold_up} {up:?}");
    assert!(fold_down < down[1], "{fold_down} {down:?}");
    let upper_from = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .nth(1)
        .unwrap()
        .after;
    // The upper branch's points from the last at or below the jump's lower speed to the
    // first at or above its upper one (its speed rises from the fold).
    let upper = &branch.points[upper_from..];
    let below = upper
        .iter()
        .rposition(|p| p.speed / RPM <= down[1])
        .unwrap();
    let above = upper.iter().position(|p| p.speed / RPM >= down[0]).unwrap();
    let upper: Vec<(f64, f64)> = upper[below..=above]
        .iter()
        .map(|p| {
            let mu = p
                .orbit
                .multipliers
                .iter()
                .map(|m| m.norm())
                .fold(0.0, f64::max);
            (p.speed / RPM, mu)
        })
        .collect();
    println!("the upper branch's |mu_max| around the down sweep's jump (rpm, |mu_max|): {upper:?}");
    assert!(upper.len() >= 2);
    assert!(upper.iter().all(|&(_, mu)| mu > 1.0 + 1e-3), "{upper:?}");
}
