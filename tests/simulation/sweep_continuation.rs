//! `Simulation::continue_at`, the step from one sweep point to the next: it must keep
//! every displacement and vibratory velocity and change only the rigid rolling speed.

use double_helical_gear::model::{MeshPhase, MeshStiffness, Params, Torques, GEAR, N_DOF, PINION};
use double_helical_gear::simulation::{SimError, Simulation, SolverOptions};
use std::f64::consts::PI;

fn rpm(value: f64) -> f64 {
    value * PI / 30.0
}

fn running_at(speed_rpm: f64) -> Simulation {
    let params = Params {
        speed: rpm(speed_rpm),
        ..Params::default()
    };
    let mut sim = Simulation::new(params, SolverOptions::default(), Torques::default(), 0.0)
        .expect("paper case builds");
    // 20 mesh periods: the state carries vibration, not just the equilibrium.
    sim.advance_to(20.0 * 2.0 * PI / (30.0 * rpm(speed_rpm)))
        .expect("paper case runs");
    sim
}

#[test]
fn continue_at_shifts_only_the_rolling_speeds() {
    let sim = running_at(5000.0);
    let before = sim.state();
    let d_omega = rpm(5300.0) - rpm(5000.0);
    let next = sim
        .continue_at(Params {
            speed: rpm(5300.0),
            ..Params::default()
        })
        .expect("continuation at 5300 rpm");
    let after = next.state();
    let ratio = next.geometry().rb_pinion / next.geometry().rb_gear;
    assert_eq!(next.time(), sim.time());
    assert_eq!(next.stats(), sim.stats(), "the counters carry over");
    assert_eq!(next.torques(), sim.torques());
    assert_eq!(
        after[..N_DOF],
        before[..N_DOF],
        "every displacement is kept"
    );
    for k in 0..N_DOF {
        let expected_shift = if PINION.iter().any(|&p| k == p + 2) {
            d_omega
        } else if GEAR.iter().any(|&g| k == g + 2) {
            d_omega * ratio
        } else {
            0.0
        };
        let shift = after[N_DOF + k] - before[N_DOF + k];
        assert!(
            (shift - expected_shift).abs() <= 1e-12 * before[N_DOF + k].abs().max(1.0),
            "velocity {k}: shifted by {shift}, expected {expected_shift}"
        );
    }
    // Same vibratory state: the mesh deflections do not jump.
    let (a, b) = (sim.outputs(), next.outputs());
    for i in 0..2 {
        assert_eq!(a.mesh[i].deflection, b.mesh[i].deflection);
    }
    assert!((b.pinion_speed - a.pinion_speed - d_omega).abs() < 1e-9 * a.pinion_speed);
}

#[test]
fn continued_simulation_holds_the_new_speed() {
    let sim = running_at(5000.0);
    let mut next = sim
        .continue_at(Params {
            speed: rpm(6000.0),
            ..Params::default()
        })
        .expect("continuation at 6000 rpm");
    let t0 = next.time();
    next.advance_to(t0 + 0.02).expect("runs at 6000 rpm");
    // Balanced torques: the rigid pair keeps its speed, so the mean pinion speed is the
    // new nominal one up to the vibration (a few hundredths of a percent).
    let speed = next.outputs().pinion_speed;
    assert!(
        (speed - rpm(6000.0)).abs() < 1e-3 * rpm(6000.0),
        "pinion at {} rpm after 20 ms, expected 6000",
        speed * 30.0 / PI
    );
}

#[test]
fn continue_at_refuses_bad_parameters_by_name() {
    let sim = running_at(5000.0);
    let bad = Params {
        k_ma: 7e8,
        ..Params::default()
    };
    match sim.continue_at(bad) {
        Err(SimError::Param(e)) => assert_eq!(e.parameter, "K_ma"),
        other => panic!("expected a K_ma parameter error, got {other:?}"),
    }
}

/// A sweep under `meshStiffness = iso6336` (docs/model.md section 11): the next point
/// keeps the stiffness of the geometry (the same K_mean at the same torques) and the
/// vibratory state, and runs on.
#[test]
fn continue_at_in_iso6336() {
    let iso = |speed_rpm: f64| Params {
        speed: rpm(speed_rpm),
        mesh_stiffness: MeshStiffness::Iso6336,
        ..Params::default()
    };
    let mut sim = Simulation::new(
        iso(5000.0),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .unwrap();
    sim.advance_to(20.0 * 2.0 * PI / (30.0 * rpm(5000.0)))
        .unwrap();
    let mut next = sim
        .continue_at(iso(5300.0))
        .expect("continuation at 5300 rpm");
    assert_eq!(next.geometry().k_mean, sim.geometry().k_mean);
    assert!(next.geometry().k_mean > 1.09 * Params::default().k_mn);
    for i in 0..2 {
        assert_eq!(
            next.outputs().mesh[i].deflection,
            sim.outputs().mesh[i].deflection
        );
        assert_eq!(
            next.outputs().mesh[i].stiffness,
            sim.outputs().mesh[i].stiffness
        );
    }
    let t0 = next.time();
    next.advance_to(t0 + 0.01).expect("runs at 5300 rpm");
    let speed = next.outputs().pinion_speed;
    assert!((speed - rpm(5300.0)).abs() < 1e-3 * rpm(5300.0));
}

/// Under `meshPhase = time` the excitation is a function of the time alone, w_h t: the
/// step to a new speed keeps its phase (the clock moves to t w_h,old / w_h,new), so the
/// stiffness does not jump (the force does, a little: the transmission error's rate
/// scales with w_h), and the time phase's sweep stays on
/// its branch (docs/sweeps.md). Before, the phase jumped by (w_h,new - w_h,old) t.
#[test]
fn continue_at_keeps_the_time_phase_of_the_excitation() {
    let timed = |speed_rpm: f64| Params {
        speed: rpm(speed_rpm),
        mesh_phase: MeshPhase::Time,
        e_a_l: 2e-6,
        e_a_r: 2e-6,
        ..Params::default()
    };
    let mut sim = Simulation::new(
        timed(5000.0),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .unwrap();
    // 20.3 mesh periods: mid-period, where a phase slip changes the stiffness.
    sim.advance_to(20.3 * 2.0 * PI / (30.0 * rpm(5000.0)))
        .unwrap();
    let next = sim.continue_at(timed(5300.0)).expect("continuation");
    let ratio = next.geometry().w_h / sim.geometry().w_h;
    assert!((ratio - 5300.0 / 5000.0).abs() < 1e-15);
    assert!(
        (next.time() * next.geometry().w_h - sim.time() * sim.geometry().w_h).abs()
            <= 1e-12 * sim.time() * sim.geometry().w_h,
        "phase {} against {}",
        next.time() * next.geometry().w_h,
        sim.time() * sim.geometry().w_h
    );
    let (a, b) = (sim.outputs(), next.outputs());
    for i in 0..2 {
        assert_eq!(a.mesh[i].deflection, b.mesh[i].deflection);
        assert!(
            (a.mesh[i].stiffness - b.mesh[i].stiffness).abs() <= 1e-9 * a.mesh[i].stiffness,
            "helix {i}: stiffness {} against {}",
            b.mesh[i].stiffness,
            a.mesh[i].stiffness
        );
    }
    // Another parameter at the same speed keeps the time.
    let same_speed = sim
        .continue_at(Params {
            k_ma: 0.3 * Params::default().k_mn,
            ..timed(5000.0)
        })
        .unwrap();
    assert_eq!(same_speed.time(), sim.time());
}
