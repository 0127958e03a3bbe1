//! Shooting (`orbits::Shooting`, docs/orbits.md "Shooting"): the linear branch against
//! its harmonic solution and its multipliers against exp(lambda T); periodicity of
//! orbits with contact loss, simulated afresh with `Simulation`.

use crate::support::*;
use double_helical_gear::model::{GearModel, Params, Torques, N_STATES};
use double_helical_gear::orbits::{Orbit, Shooting};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use nalgebra::Complex;

fn shoot(p: &Params, torques: Torques, period: usize, settle: usize) -> (GearModel, Orbit) {
    let (_, guess) = settled(p, torques, settle);
    let model = GearModel::loaded(p.clone(), Some(torques.motor)).unwrap();
    let orbit = Shooting::new(&model, torques)
        .unwrap()
        .solve(&guess, period)
        .unwrap();
    (model, orbit)
}

/// Permanent contact under a light transmission error (e_a = 1 um, K_ma = 0, 5000 rpm):
/// the system is linear and time-invariant in its mode, x' = A x + b0 + b1 cos(w_h t) +
/// b2 sin(w_h t). The shot orbit equals its harmonic solution
/// x(0) = -A^-1 b0 + Re((i w_h - A)^-1 (b1 - i b2)) to 1e-8 in the state scales (b_n
/// for a displacement), and its 18 multipliers equal exp(lambda T) of A's eigenvalues
/// (in the vibration coordinates) to 1e-8; the 6 trivial ones are 1 to 1e-6 (two by
/// two Jordan blocks: a shift and a drift, whose computed eigenvalues split as the
/// square root of the rounding). Measured: 6.7e-13 and 1.3e-10.
#[test]
fn linear_branch_is_the_harmonic_solution() {
    let p = Params {
        k_ma: 0.0,
        e_a_l: 1e-6,
        e_a_r: 1e-6,
        ..paper(5000.0, crate::support::LAWS[0])
    };
    let torques = Torques::default();
    let (model, orbit) = shoot(&p, torques, 1, 20);
    assert!(orbit.flow.switches.is_empty(), "permanent contact expected");
    let shooting = Shooting::new(&model, torques).unwrap();
    let c = &shooting.coordinates;
    let period = shooting.mesh_period();
    let (harmonic, a) = harmonic(&model, c, torques);
    assert_eq!((c.dimension(), c.trivial_directions()), (18, 3));
    let error = (&orbit.coordinates - &harmonic).amax();
    println!(
        "orbit against the harmonic solution: {error:.2e} (of {:.3})",
        harmonic.amax()
    );
    assert!(error < 1e-8, "{error:e}");

    let mut expected: Vec<Complex<f64>> = a
        .complex_eigenvalues()
        .iter()
        .map(|l| {
            let m = (l.re * period).exp();
            Complex::new(m * (l.im * period).cos(), m * (l.im * period).sin())
        })
        .collect();
    let mut worst = 0.0f64;
    for mu in &orbit.multipliers {
        let (k, d) = expected
            .iter()
            .enumerate()
            .map(|(k, e)| (k, (e - mu).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        worst = worst.max(d);
        expected.remove(k);
    }
    println!(
        "multipliers against exp(lambda T): {worst:.2e}, mu_max {:.6}",
        orbit.mu_max()
    );
    assert!(worst < 1e-8, "{worst:e}");
    assert_eq!(orbit.trivial.len(), 6);
    for mu in &orbit.trivial {
        assert!((mu - Complex::new(1.0, 0.0)).norm() < 1e-6, "trivial {mu}");
    }
}

/// An orbit returns to its state after its period, simulated afresh with `Simulation`
/// at rtol 1e-12 from the orbit's start (rigid rolling included): y(kT) minus the rigid
/// rolling at kT equals the start minus the rigid rolling at 0 to 1e-8 in the state
/// scales (b_n for a displacement), every law, with contact loss (measured 1e-12 to 4e-12),
/// and the unstable orbit of `noTension` at 4750 rpm too (mu_max 1.53).
#[test]
fn orbits_are_periodic_when_simulated_afresh() {
    let mut cases: Vec<(Params, &str)> = LAWS
        .iter()
        .map(|&law| (paper(6700.0, law), "6700 rpm"))
        .collect();
    cases.push((paper(4750.0, LAWS[2]), "4750 rpm"));
    for (p, name) in cases {
        let torques = Torques::default();
        let (model, orbit) = shoot(&p, torques, 1, 200);
        assert!(
            !orbit.flow.switches.is_empty(),
            "{name}: contact loss expected"
        );
        let shooting = Shooting::new(&model, torques).unwrap();
        let t = shooting.mesh_period() * orbit.period as f64;
        let options = SolverOptions {
            rtol: 1e-12,
            ..SolverOptions::default()
        };
        let mut sim =
            Simulation::from_state(p.clone(), options, torques, 0.0, orbit.start).unwrap();
        sim.advance_to(t).unwrap();
        let end = sim.state();
        let c = &shooting.coordinates;
        let (r0, r1) = (c.rigid_rolling(p.speed, 0.0), c.rigid_rolling(p.speed, t));
        let scale = model.state_scales();
        let gap = (0..N_STATES)
            .map(|k| ((end[k] - r1[k]) - (orbit.start[k] - r0[k])).abs() / scale[k])
            .fold(0.0, f64::max);
        println!(
            "{name} {:?}: {} switches, mu_max {:.6}, gap after the period {gap:.2e}",
            p.contact_law,
            orbit.flow.switches.len(),
            orbit.mu_max()
        );
        assert!(gap < 1e-8, "{name} {:?}: {gap:e}", p.contact_law);
    }
}

/// The trivial directions follow the supports (docs/model.md section 5, check 2): 3 with
/// the defaults (two rolling chains and the float), 2 with an axial support of the
/// pinion or a torsional coupling of one wheel, 1 with both wheels coupled. The
/// coordinates round-trip (reduce of vibration_state is the identity to 1e-12), the
/// rigid rolling reduces to zero (1e-10 of its size), and an orbit is shot in each case
/// (6700 rpm, with contact loss) with as many trivial multipliers, all 1 to 1e-6.
#[test]
fn vibration_coordinates_follow_the_supports() {
    use double_helical_gear::orbits::VibrationCoordinates;
    let base = paper(6700.0, crate::support::LAWS[0]);
    for (name, p, trivial) in [
        ("defaults", base.clone(), 3),
        (
            "k_pz",
            Params {
                k_pz: 1e8,
                ..base.clone()
            },
            2,
        ),
        (
            "k_pt",
            Params {
                k_pt: 1e5,
                ..base.clone()
            },
            2,
        ),
        (
            "k_pt and k_gt",
            Params {
                k_pt: 1e5,
                k_gt: 1e6,
                ..base.clone()
            },
            1,
        ),
    ] {
        let torques = Torques::default();
        let model = GearModel::loaded(p.clone(), Some(torques.motor)).unwrap();
        let c = VibrationCoordinates::new(&model).unwrap();
        let scale = model.state_scales();
        assert_eq!(c.trivial_directions(), trivial, "{name}");
        assert_eq!(c.dimension(), 24 - 2 * trivial, "{name}");
        let r = nalgebra::DVector::from_fn(c.dimension(), |k, _| (k as f64 * 0.37).sin());
        let back = c.reduce(&c.vibration_state(&r));
        let round = (back - &r).amax();
        assert!(round < 1e-12, "{name}: {round:e}");
        // Relative to the rolling's own size in the state scales; the trivial directions
        // come from an SVD of the scaled stiffness and damping, whose conditioning (the
        // axial coupling against the axial support, 2e4) costs digits: 1e-10.
        let rolling = c.rigid_rolling(p.speed, 1e-3);
        let size = (0..24)
            .map(|k| (rolling[k] / scale[k]).abs())
            .fold(0.0, f64::max);
        let left = c.reduce(&rolling).amax() / size;
        assert!(left < 1e-10, "{name}: {left:e}");
        let (_, orbit) = shoot(&p, torques, 1, 200);
        assert_eq!(orbit.trivial.len(), 2 * trivial, "{name}");
        for mu in &orbit.trivial {
            assert!((mu - Complex::new(1.0, 0.0)).norm() < 1e-6, "{name}: {mu}");
        }
        println!(
            "{name}: {trivial} trivial directions, {} switches, mu_max {:.6}",
            orbit.flow.switches.len(),
            orbit.mu_max()
        );
    }
}

/// `Simulation::from_state` from the state `Simulation::new` starts in takes the same
/// trajectory to the bit (20 mesh periods with contact loss, every law): the periodicity
/// and finite-difference tests simulate afresh with it.
#[test]
fn from_state_is_new_from_its_state() {
    for law in LAWS {
        let p = paper(6700.0, law);
        let torques = Torques::default();
        let options = SolverOptions {
            rtol: 1e-9,
            ..SolverOptions::default()
        };
        let mut a = Simulation::new(p.clone(), options, torques, 0.0).unwrap();
        let mut b = Simulation::from_state(p, options, torques, 0.0, a.state()).unwrap();
        let t = 20.0 * mesh_period(&a);
        let (ea, eb) = (a.advance_to(t).unwrap(), b.advance_to(t).unwrap());
        assert_eq!(ea, eb, "{law:?}");
        assert!(!ea.is_empty(), "{law:?}: contact loss expected");
        assert_eq!(
            a.state().map(f64::to_bits),
            b.state().map(f64::to_bits),
            "{law:?}"
        );
    }
}
