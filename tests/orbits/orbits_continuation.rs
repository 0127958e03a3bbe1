//! Pseudo-arclength continuation in speed (`orbits::Continuation`, docs/orbits.md
//! "Continuation"): the tangent of the linear branch against the derivative of its
//! harmonic solution, a fold located where a multiplier is 1, a period doubling
//! located where a multiplier is -1 and the period-2 branch born there.

use crate::support::*;
use double_helical_gear::model::{ContactLaw, Params, Torques};
use double_helical_gear::orbits::{
    BifurcationKind, Continuation, ContinuationSettings, SPEED_UNIT,
};
use double_helical_gear::simulation::{Simulation, SolverOptions};

/// The linear case (K_ma = 0, e_a = 1 um, permanent contact) from 4000 to 4300 rpm:
/// every point equals the harmonic solution at its speed to 1e-8 (state scales), the
/// tangent's direction dr/ds equals the derivative of the harmonic solution in s
/// (central difference of it, +-0.01 rpm) to 1e-5 relative, and no bifurcation is
/// reported.
#[test]
fn linear_branch_tangent_is_the_harmonic_derivative() {
    let rpm = RPM;
    let base = Params {
        k_ma: 0.0,
        e_a_l: 1e-6,
        e_a_r: 1e-6,
        ..paper(4000.0, ContactLaw::Paper)
    };
    let torques = Torques::default();
    let settings = ContinuationSettings {
        from: 4000.0 * rpm,
        to: 4300.0 * rpm,
        ds: 0.05,
        ..ContinuationSettings::default()
    };
    let continuation = Continuation::new(base, torques, settings).unwrap();
    let guess = continuation.settled(4000.0 * rpm).unwrap();
    let first = continuation
        .first_point(&guess, 4000.0 * rpm, 1, true)
        .unwrap();
    let branch = continuation.follow(first, 1);
    assert!(branch.points.len() >= 4, "{}", branch.end);
    assert!(branch.bifurcations.is_empty(), "{:?}", branch.bifurcations);
    let c = &continuation.coordinates;
    let at = |s: f64| {
        let model = continuation.model(s).unwrap();
        harmonic(&model, c, torques).0
    };
    let (mut worst_point, mut worst_tangent) = (0.0f64, 0.0f64);
    for p in &branch.points {
        let s = p.speed / SPEED_UNIT;
        worst_point = worst_point.max((&p.orbit.coordinates - at(s)).amax());
        let h = 1e-5;
        let derivative = (at(s + h) - at(s - h)) / (2.0 * h);
        let n = derivative.len();
        let t = &p.tangent;
        let along = t.rows(0, n) / t[n];
        worst_tangent = worst_tangent.max((along - &derivative).amax() / derivative.amax());
    }
    println!(
        "{} points to {:.1} rpm: points {worst_point:.2e}, tangent {worst_tangent:.2e}",
        branch.points.len(),
        branch.points.last().unwrap().speed / rpm
    );
    assert!(worst_point < 1e-8, "{worst_point:e}");
    assert!(worst_tangent < 1e-5, "{worst_tangent:e}");
}

/// The paper's case from 6000 rpm up: the period-1 branch turns at a fold near
/// 6094 rpm (the contact-loss jump of docs/sweeps.md), located where the tangent's
/// speed component vanishes; there a multiplier, computed independently from the
/// monodromy, is 1 to 1e-4, and the branch is stable before it and unstable after.
#[test]
fn fold_is_located_where_a_multiplier_is_one() {
    let rpm = RPM;
    let branch = paper_branch(6000.0, 6200.0, 60);
    let fold = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::Fold)
        .expect("a fold");
    let point = fold.point.as_ref().expect("located");
    let nearest = point
        .orbit
        .multipliers
        .iter()
        .map(|m| (m - nalgebra::Complex::new(1.0, 0.0)).norm())
        .fold(f64::INFINITY, f64::min);
    let n = point.tangent.len() - 1;
    println!(
        "fold at {:.4} rpm: |mu - 1| = {nearest:.2e}, t_s = {:.2e}; branch: {}",
        fold.speed / rpm,
        point.tangent[n],
        branch.end
    );
    assert!(
        (fold.speed / rpm - 6094.2).abs() < 0.5,
        "{}",
        fold.speed / rpm
    );
    assert!(nearest < 1e-4, "{nearest:e}");
    assert!(point.tangent[n].abs() < 1e-4);
    let before = &branch.points[fold.after - 1];
    let after = &branch.points[fold.after];
    assert!(before.orbit.mu_max() < 1.0 && after.orbit.mu_max() > 1.0);
}

/// The paper's case at high speed (the principal parametric resonance of the mesh,
/// w_h near twice a mesh mode): the period-1 branch from 13200 rpm up loses stability
/// at a period doubling near 13332 rpm, located where det(M + I) vanishes; there a
/// multiplier, computed independently, is -1 to 1e-4. The period-2 branch started there
/// (`doubled`) consists of orbits of period 2 that are not of period 1: simulated
/// afresh with `Simulation` over two mesh periods they return to 1e-8 of the state
/// scales, over one they do not (by more than 1e-3).
#[test]
fn period_doubling_is_located_and_switched() {
    let rpm = RPM;
    let settings = ContinuationSettings {
        from: 13200.0 * rpm,
        to: 13380.0 * rpm,
        max_points: 40,
        ..ContinuationSettings::default()
    };
    let torques = Torques::default();
    let base = paper(13200.0, ContactLaw::Paper);
    let continuation = Continuation::new(base.clone(), torques, settings).unwrap();
    let guess = continuation.settled(13200.0 * rpm).unwrap();
    let first = continuation
        .first_point(&guess, 13200.0 * rpm, 1, true)
        .unwrap();
    let branch = continuation.follow(first, 1);
    let pd = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .expect("a period doubling");
    let point = pd.point.as_ref().expect("located");
    let nearest = point
        .orbit
        .multipliers
        .iter()
        .map(|m| (m + nalgebra::Complex::new(1.0, 0.0)).norm())
        .fold(f64::INFINITY, f64::min);
    println!(
        "period doubling at {:.4} rpm: |mu + 1| = {nearest:.2e}",
        pd.speed / rpm
    );
    assert!((pd.speed / rpm - 13332.0).abs() < 1.0, "{}", pd.speed / rpm);
    assert!(nearest < 1e-4, "{nearest:e}");
    assert!(branch.points[pd.after - 1].orbit.mu_max() < 1.0);
    assert!(branch.points[pd.after].orbit.mu_max() > 1.0);

    let start = continuation.doubled(point, 1).unwrap();
    let doubled = continuation.follow(start, 2);
    assert!(doubled.points.len() >= 3, "{}", doubled.end);
    for p in doubled.points.iter().take(4) {
        let params = Params {
            speed: p.speed,
            ..base.clone()
        };
        let period = 2.0 * std::f64::consts::PI / (params.z_p as f64 * p.speed);
        let gap = |periods: usize| {
            let options = SolverOptions {
                rtol: 1e-12,
                ..SolverOptions::default()
            };
            let mut sim =
                Simulation::from_state(params.clone(), options, torques, 0.0, p.orbit.start)
                    .unwrap();
            let t = periods as f64 * period;
            sim.advance_to(t).unwrap();
            let end = sim.state();
            let c = &continuation.coordinates;
            let (r0, r1) = (c.rigid_rolling(p.speed, 0.0), c.rigid_rolling(p.speed, t));
            let scale = continuation
                .model(p.speed / SPEED_UNIT)
                .unwrap()
                .state_scales();
            (0..end.len())
                .map(|k| ((end[k] - r1[k]) - (p.orbit.start[k] - r0[k])).abs() / scale[k])
                .fold(0.0, f64::max)
        };
        let (one, two) = (gap(1), gap(2));
        println!(
            "period-2 orbit at {:.3} rpm: mu_max {:.4}, gap after 1 period {one:.2e}, after 2 {two:.2e}",
            p.speed / rpm,
            p.orbit.mu_max()
        );
        assert!(two < 1e-8 && one > 1e-3, "{one:e} {two:e}");
    }
}

/// The paper's case from 4500 to 4800 rpm: the resonance's hysteresis loop, with two
/// folds (near 4746 and 4515 rpm) and, on its unstable part, two Neimark-Sacker points
/// located where a complex pair of multipliers is on the unit circle to 1e-6
/// (independently of the test that located them: its modulus, recomputed); the grazing
/// where contact loss begins is located by bisection, its two sides with different
/// sequences of switches.
#[test]
fn neimark_sacker_points_and_grazing_are_located() {
    let rpm = RPM;
    let branch = paper_branch(4500.0, 4800.0, 120);
    let of = |kind| {
        branch
            .bifurcations
            .iter()
            .filter(|b| b.kind == kind)
            .collect::<Vec<_>>()
    };
    let folds = of(BifurcationKind::Fold);
    let tori = of(BifurcationKind::NeimarkSacker);
    let grazings = of(BifurcationKind::Grazing);
    println!(
        "folds {:?}, Neimark-Sacker {:?}, grazings {:?}; {}",
        folds.iter().map(|b| b.speed / rpm).collect::<Vec<_>>(),
        tori.iter()
            .map(|b| (b.speed / rpm, b.multiplier.norm()))
            .collect::<Vec<_>>(),
        grazings.iter().map(|b| b.speed / rpm).collect::<Vec<_>>(),
        branch.end
    );
    assert_eq!(folds.len(), 2);
    assert_eq!(tori.len(), 2);
    for ns in tori {
        let p = ns.point.as_ref().expect("located");
        let on_circle = p
            .orbit
            .multipliers
            .iter()
            .filter(|m| m.im.abs() > 1e-6)
            .map(|m| (m.norm() - 1.0).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(on_circle < 1e-6, "{on_circle:e}");
        assert!((4520.0..4550.0).contains(&(ns.speed / rpm)));
    }
    let first_grazing = grazings.first().expect("a grazing");
    let p = first_grazing.point.as_ref().expect("located");
    let before = &branch.points[first_grazing.after - 1];
    assert!(
        p.orbit.flow.switches.len() != before.orbit.flow.switches.len()
            || p.orbit
                .flow
                .switches
                .iter()
                .zip(&before.orbit.flow.switches)
                .any(|(x, y)| (x.helix, x.from, x.to) != (y.helix, y.from, y.to))
    );
    assert!(p.speed >= before.speed.min(branch.points[first_grazing.after].speed));
}

/// The linear case continued in the torque level at 4000 rpm, from 1 down to 0.5: each
/// point the harmonic solution at its torques to 1e-8, the tangent the derivative of the
/// harmonic solution in the level (central difference, +-1e-5) to 1e-5 relative.
#[test]
fn torque_level_branch_is_the_harmonic_solution() {
    let base = Params {
        k_ma: 0.0,
        e_a_l: 1e-6,
        e_a_r: 1e-6,
        ..paper(4000.0, ContactLaw::Paper)
    };
    let torques = Torques::default();
    let settings = ContinuationSettings {
        from: 0.5,
        to: 1.0,
        ds: 0.05,
        ..ContinuationSettings::default()
    };
    let continuation = Continuation::new(base, torques, settings)
        .unwrap()
        .in_torque_level();
    let guess = continuation.settled(1.0).unwrap();
    let first = continuation.first_point(&guess, 1.0, 1, false).unwrap();
    let branch = continuation.follow(first, 1);
    assert!(branch.points.len() >= 4, "{}", branch.end);
    assert!(branch.bifurcations.is_empty(), "{:?}", branch.bifurcations);
    let c = &continuation.coordinates;
    let at = |s: f64| {
        let model = continuation.model(s).unwrap();
        let (_, torques) = continuation.at(s);
        harmonic(&model, c, torques).0
    };
    let (mut worst_point, mut worst_tangent) = (0.0f64, 0.0f64);
    for p in &branch.points {
        let s = p.level;
        worst_point = worst_point.max((&p.orbit.coordinates - at(s)).amax());
        let h = 1e-5;
        let derivative = (at(s + h) - at(s - h)) / (2.0 * h);
        let n = derivative.len();
        let along = p.tangent.rows(0, n) / p.tangent[n];
        worst_tangent = worst_tangent.max((along - &derivative).amax() / derivative.amax());
    }
    println!(
        "{} points down to level {:.3}: points {worst_point:.2e}, tangent {worst_tangent:.2e}",
        branch.points.len(),
        branch.points.last().unwrap().level
    );
    assert!(worst_point < 1e-8, "{worst_point:e}");
    assert!(worst_tangent < 1e-5, "{worst_tangent:e}");
}

/// `diagram` records where each branch of twice the period is born: the paper's case
/// from 13200 to 13500 rpm has two period doublings (near 13332 and 13420 rpm), and each
/// period-2 branch names its period-1 branch and the doubling it starts from, its first
/// orbit within 1 rpm of that doubling (`bifurcations.json`'s `joins`, docs/orbits.md
/// section 8).
#[test]
fn the_diagram_says_where_each_doubled_branch_is_born() {
    let settings = ContinuationSettings {
        from: 13200.0 * RPM,
        to: 13500.0 * RPM,
        max_points: 60,
        ..ContinuationSettings::default()
    };
    let continuation = Continuation::new(
        paper(13200.0, ContactLaw::Paper),
        Torques::default(),
        settings,
    )
    .unwrap();
    let branches = continuation.diagram(2, &mut |_| {}).unwrap();
    assert_eq!(branches[0].born_at, None);
    let doubled: Vec<_> = branches.iter().filter(|b| b.period == 2).collect();
    assert_eq!(doubled.len(), 2, "{} branches", branches.len());
    for b in doubled {
        let (parent, k) = b.born_at.expect("born at a doubling");
        let at = &branches[parent].bifurcations[k];
        assert_eq!(branches[parent].period, 1);
        assert_eq!(at.kind, BifurcationKind::PeriodDoubling);
        let first = b.points[0].speed / RPM;
        println!(
            "period 2 from {first:.3} rpm, doubling at {:.3} rpm",
            at.speed / RPM
        );
        assert!((first - at.speed / RPM).abs() < 1.0);
    }
}
