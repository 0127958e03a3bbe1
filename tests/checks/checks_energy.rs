//! docs/model.md section 10, check 5: energy.
//!
//! With every damping ratio zero, K_ma = 0, no transmission error and constant torques
//! the model is conservative: `GearModel::energy` (kinetic + springs + mesh potential
//! 1/2 k f(delta)^2 - work potentials of the torques and gravity) must stay constant over
//! 1000 mesh periods to the solver tolerance. The integrator is not symplectic: its drift
//! grows with the number of steps and shrinks with the tolerance (like rtol^0.8 for a
//! 5th-order method, whose step count grows like rtol^-1/5). The figure: a drift below
//! 100 rtol of the vibration energy per mesh period (measured: 17 to 30), and a drift that falls at least 30
//! times from rtol = 1e-8 to 1e-10 (a model error would not shrink with the tolerance).
//! The vibration energy E_vib is the energy above the static equilibrium.

use double_helical_gear::model::{GearModel, InitialState, MeshStiffness, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};

fn conservative(p: Params) -> Params {
    Params {
        k_ma: 0.0,
        zeta_m: 0.0,
        xi_py: 0.0,
        xi_gy: 0.0,
        xi_gz: 0.0,
        xi_pz: 0.0,
        xi_plr: 0.0,
        xi_glr: 0.0,
        ..p
    }
}

const PERIODS: usize = 1000;

/// Max |E - E0| over 1000 mesh periods (sampled every period) over E_vib, and the number
/// of contact changes.
fn drift(p: Params, rtol: f64) -> (f64, usize) {
    if p.mesh_stiffness == MeshStiffness::Iso6336 {
        let m = GearModel::new(p.clone()).unwrap();
        let k = [0.0, 1e-4, 3e-4].map(|t| m.mesh(0, t, &[0.0; 24]).k);
        let k_mean = m.geometry().k_mean;
        assert!(
            k.iter().all(|k| (k - k_mean).abs() < 1e-12 * k_mean),
            "{k:?}"
        );
    }
    let t = Torques::default();
    let eq = GearModel::new(Params {
        initial_state: InitialState::Equilibrium,
        ..p.clone()
    })
    .unwrap();
    let e_eq = eq.energy(0.0, &eq.initial_state(t).unwrap(), t).total;
    let mut sim = Simulation::new(
        p,
        SolverOptions {
            rtol,
            ..Default::default()
        },
        t,
        0.0,
    )
    .unwrap();
    let e0 = sim.model().energy(0.0, &sim.state(), t).total;
    let e_vib = e0 - e_eq;
    assert!(e_vib > 0.0);
    let period = 1.0 / sim.geometry().w_h * 2.0 * std::f64::consts::PI;
    let mut worst: f64 = 0.0;
    let mut changes = 0;
    for k in 1..=PERIODS {
        changes += sim.advance_to(period * k as f64).unwrap().len();
        let e = sim.model().energy(sim.time(), &sim.state(), t).total;
        worst = worst.max((e - e0).abs());
    }
    (worst / e_vib, changes)
}

fn check(p: Params, what: &str) {
    let (d8, _) = drift(p.clone(), 1e-8);
    let (d10, changes) = drift(p.clone(), 1e-10);
    eprintln!("{what}: drift over {PERIODS} periods {d8:.3e} (rtol 1e-8), {d10:.3e} (1e-10)");
    assert!(
        d8 <= 100.0 * 1e-8 * PERIODS as f64,
        "{what}: drift {d8:e} at rtol 1e-8"
    );
    assert!(
        d10 <= 100.0 * 1e-10 * PERIODS as f64,
        "{what}: drift {d10:e} at rtol 1e-10"
    );
    assert!(
        d8 >= 30.0 * d10,
        "{what}: the drift must shrink with the tolerance ({d8:e}, {d10:e})"
    );
    if p.b_n > 0.0 && p.initial_state == InitialState::Rest {
        assert!(
            changes > 100,
            "{what}: a vibro-impact run ({changes} contact changes)"
        );
    }
}

#[test]
fn vibro_impact_from_rest_conserves_energy() {
    // From rest the teeth cross the backlash and impact; without damping they keep losing
    // and regaining contact: the dead zone and the located events are part of the check.
    check(
        conservative(Params {
            initial_state: InitialState::Rest,
            ..Params::default()
        }),
        "rest",
    );
}

#[test]
fn torsional_with_couplings_conserves_energy() {
    check(
        conservative(Params {
            initial_state: InitialState::Rest,
            torsional_only: true,
            k_pt: 2e5,
            k_gt: 2e6,
            ..Params::default()
        }),
        "torsional",
    );
}

#[test]
fn iso6336_with_constant_stiffness_conserves_energy() {
    check(
        crate::iso6336_constant(conservative(Params {
            initial_state: InitialState::Rest,
            ..Params::default()
        })),
        "iso6336",
    );
}

#[test]
fn energy_of_a_state() {
    // The pieces: at the equilibrium the mesh stores 1/2 K_mn (F_st / K_mn)^2 per helix.
    let p = conservative(Params::default());
    let m = GearModel::new(p.clone()).unwrap();
    let t = Torques::default();
    let y = m.initial_state(t).unwrap();
    let e = m.energy(0.0, &y, t);
    let f = m.static_force(t);
    let mesh = 2.0 * 0.5 * f * f / p.k_mn;
    assert!((e.mesh - mesh).abs() < 1e-9 * mesh, "{} vs {mesh}", e.mesh);
    let g = m.geometry();
    let kin = 2.0
        * 0.5
        * (g.j_pinion_half * p.speed.powi(2) + g.j_gear_half * (p.speed * g.ratio()).powi(2));
    assert!((e.kinetic - kin).abs() < 1e-12 * kin);
    assert!((e.total - (e.kinetic + e.springs + e.mesh + e.external)).abs() < 1e-9);
}
