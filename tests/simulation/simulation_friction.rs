//! Sliding friction at the teeth (docs/model.md section 12) as the integrator sees it:
//! the spur gear's jump at the pitch point located as an event, mu = 0 against no
//! friction, the efficiency over a communication step, saved states, early returns (the
//! power balance: `simulation_power_balance`).

use double_helical_gear::model::mesh::N_SWITCHES;
use double_helical_gear::model::{
    FrictionLaw, GearModel, GearSystem, Params, TorqueRamp, Torques, N_STATES, WITH_SPUR_LINES,
};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use double_helical_gear::solver::{Integrator, Settings};
use std::f64::consts::PI;

/// The spur gear (beta = 0) with friction: its friction torque jumps where a line passes
/// the pitch point, located as an event.
#[test]
fn a_spur_gears_jump_at_the_pitch_point_is_located_to_a_nanosecond() {
    let params = Params {
        beta: 0.0,
        friction_law: FrictionLaw::Constant,
        ..Params::default()
    };
    let torques = Torques::default();
    let model = GearModel::new(params).unwrap();
    assert!(model.spur_friction());
    let y0 = model.initial_state(torques).unwrap();
    let settings = Settings {
        rtol: 1e-6,
        scale: model.error_scales(torques),
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    let mut integrator = Integrator::new(settings, 0.0, y0).unwrap();
    let mut sys = GearSystem::new(&model, TorqueRamp::constant(torques), 0.0, &y0)
        .with_events::<WITH_SPUR_LINES, true>();
    let mut events = Vec::new();
    integrator
        .advance_to(&mut sys, 2e-3, &mut |e, y| events.push((*e, *y)))
        .unwrap();
    let friction = model.friction();
    let mut pitch = 0;
    for (e, y) in &events {
        let k = e.index - N_SWITCHES;
        let (helix, kind) = (k / 3, k % 3);
        let sigma = model.line_coordinates(e.time, y)[helix];
        let (w_p, w_g) = (
            y[N_STATES / 2 + 2 + 3 * helix],
            y[N_STATES / 2 + 8 + 3 * helix],
        );
        let c = friction.spur_coordinates(sigma, w_p, w_g)[kind];
        // The coordinates move at about w_h / (2 pi) per second.
        let rate = model.geometry().w_h / (2.0 * PI);
        let miss = (c - c.round()).abs() / rate;
        assert!(miss < 1e-9, "{e:?}: {miss:e} s from the crossing");
        if kind == 2 {
            pitch += 1;
        }
    }
    // 2 ms at 2500 Hz: five mesh periods, in each a line of each helix entering, passing
    // the pitch point and leaving (the start, exactly at an entry, is inside its cell:
    // the cells overlap, `CELL_OVERLAP`).
    let periods = 2e-3 * model.geometry().w_h / (2.0 * PI);
    assert_eq!(pitch, 2 * periods.round() as usize, "pitch crossings");
    assert_eq!(events.len(), 6 * periods.round() as usize, "events");
}

/// The friction torque of a spur helix jumps at a pitch crossing (its lines' sides held
/// before and switched after), and only there among its switches moves sign per line.
#[test]
fn the_spur_friction_torque_jumps_at_the_pitch_point() {
    let params = Params {
        beta: 0.0,
        friction_law: FrictionLaw::Constant,
        ..Params::default()
    };
    let torques = Torques::default();
    let mut sim = Simulation::new(params, SolverOptions::default(), torques, 0.0).unwrap();
    let mut previous = sim.outputs().mesh[0].friction_pinion_torque;
    let mut jumps = 0;
    let h = 1e-7;
    for k in 1..=4000 {
        sim.advance_to(k as f64 * h).unwrap();
        let tp = sim.outputs().mesh[0].friction_pinion_torque;
        // A continuous torque moves by at most about mu F rho w_h h per step.
        if (tp - previous).abs() > 1.0 {
            jumps += 1;
        }
        previous = tp;
    }
    // 0.4 ms: one mesh period, one pitch crossing and an entry and an exit per helix.
    assert!((2..=4).contains(&jumps), "{jumps} jumps");
}

fn outputs_over(params: Params, t_end: f64, h: f64) -> Vec<[f64; 4]> {
    let mut sim =
        Simulation::new(params, SolverOptions::default(), Torques::default(), 0.0).unwrap();
    let n = (t_end / h).round() as usize;
    (1..=n)
        .map(|k| {
            sim.advance_to(k as f64 * h).unwrap();
            let o = sim.outputs();
            [
                o.mesh[0].force,
                o.mesh[1].force,
                o.pinion_speed,
                o.mesh[0].deflection,
            ]
        })
        .collect()
}

#[test]
fn mu_zero_is_exactly_no_friction_and_a_small_mu_moves_the_forces_smoothly() {
    let at = |law, mu| Params {
        speed: 6700.0 * PI / 30.0,
        friction_law: law,
        mu,
        ..Params::default()
    };
    let none = outputs_over(at(FrictionLaw::None, 0.05), 0.01, 1e-4);
    let zero = outputs_over(at(FrictionLaw::Constant, 0.0), 0.01, 1e-4);
    let bits = |v: &Vec<[f64; 4]>| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&none), bits(&zero), "mu = 0 is not the none law");
    let f_st = GearModel::new(at(FrictionLaw::None, 0.0))
        .unwrap()
        .static_force(Torques::default());
    let tiny = outputs_over(at(FrictionLaw::Constant, 1e-6), 0.01, 1e-4);
    let twice = outputs_over(at(FrictionLaw::Constant, 2e-6), 0.01, 1e-4);
    let worst = |a: &Vec<[f64; 4]>| {
        a.iter()
            .zip(&zero)
            .map(|(x, z)| (x[0] - z[0]).abs().max((x[1] - z[1]).abs()) / f_st)
            .fold(0.0, f64::max)
    };
    let (d1, d2) = (worst(&tiny), worst(&twice));
    println!("mu = 1e-6: {d1:.3e} F_st, 2e-6: {d2:.3e} F_st from mu = 0");
    // Small and linear in mu: no jump between 0 and 1e-6.
    assert!(d1 < 1e-3, "{d1:e}");
    assert!((d2 / d1 - 2.0).abs() < 0.2, "{d1:e}, {d2:e}");
}

#[test]
fn the_efficiency_is_the_loss_over_the_last_communication_step() {
    let params = Params {
        friction_law: FrictionLaw::Constant,
        ..Params::default()
    };
    let mut sim = Simulation::new(
        params.clone(),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .unwrap();
    sim.advance_to(1e-3).unwrap();
    // The same step in 1000 short calls, the loss and the input from their mean powers.
    let mut fine =
        Simulation::new(params, SolverOptions::default(), Torques::default(), 0.0).unwrap();
    let (mut loss, mut input) = (0.0, 0.0);
    let mut previous = fine.outputs();
    for k in 1..=1000 {
        fine.advance_to(k as f64 * 1e-6).unwrap();
        let o = fine.outputs();
        let power = |o: &double_helical_gear::model::Outputs| o.loss_power;
        let motor = |o: &double_helical_gear::model::Outputs| 300.0 * o.pinion_speed;
        loss += 0.5e-6 * (power(&previous) + power(&o));
        input += 0.5e-6 * (motor(&previous) + motor(&o));
        previous = o;
    }
    let efficiency = sim.outputs().efficiency;
    let work = sim.last_work().unwrap();
    println!(
        "efficiency over 1 ms: {efficiency:.8} (loss {:.5} J of {:.4} J), from 1 us samples {:.8}",
        work.loss,
        work.input,
        1.0 - loss / input
    );
    assert!(
        (work.loss / loss - 1.0).abs() < 1e-4,
        "{} J against {loss} J",
        work.loss
    );
    assert!((efficiency - (1.0 - loss / input)).abs() < 1e-6);
    assert!(efficiency < 0.999 && efficiency > 0.98, "{efficiency}");
}

#[test]
fn a_state_saved_with_spur_friction_restores_bit_exactly() {
    let params = Params {
        beta: 0.0,
        friction_law: FrictionLaw::Constant,
        ..Params::default()
    };
    let mut sim =
        Simulation::new(params, SolverOptions::default(), Torques::default(), 0.0).unwrap();
    sim.advance_to(1.23e-4).unwrap();
    let saved = sim.save();
    let run = |sim: &mut Simulation| {
        (1..=30)
            .map(|k| {
                sim.advance_to(1.23e-4 + k as f64 * 1e-5).unwrap();
                let o = sim.outputs();
                [
                    o.mesh[0].friction_pinion_torque,
                    o.mesh[1].force,
                    o.efficiency,
                ]
                .map(f64::to_bits)
            })
            .collect::<Vec<_>>()
    };
    let first = run(&mut sim);
    sim.restore(&saved).unwrap();
    assert_eq!(run(&mut sim), first);
}

/// Stopping at each contact change (FMI 3.0's early return) does not stop at a switch of
/// a spur gear's lines: a call without a contact change reaches its end, and the
/// trajectory is the one of plain calls.
#[test]
fn a_spur_gears_line_switches_do_not_end_a_call_early() {
    let params = Params {
        beta: 0.0,
        friction_law: FrictionLaw::Constant,
        ..Params::default()
    };
    let new = || {
        Simulation::new(
            params.clone(),
            SolverOptions::default(),
            Torques::default(),
            0.0,
        )
        .unwrap()
    };
    let (mut stopping, mut plain) = (new(), new());
    for k in 1..=20 {
        let t = k as f64 * 1e-4;
        let events = stopping.advance(t, true).unwrap();
        assert!(
            events.is_empty(),
            "a contact change at 5000 rpm: {events:?}"
        );
        assert_eq!(
            stopping.time(),
            t,
            "the call ended early at {}",
            stopping.time()
        );
        plain.advance_to(t).unwrap();
        assert_eq!(
            stopping.state().map(f64::to_bits),
            plain.state().map(f64::to_bits),
            "at {t}"
        );
    }
}
