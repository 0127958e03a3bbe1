//! `Simulation` on the gear model: save/restore bit-exactness, refusal of foreign
//! buffers, option and input validation, contact events, torque ramps.

use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{SimError, Simulation, SolverOptions};
use std::f64::consts::PI;

fn paper() -> Simulation {
    Simulation::new(
        Params::default(),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .unwrap()
}

fn bits(y: &[f64; 24]) -> [u64; 24] {
    y.map(f64::to_bits)
}

/// Advances in communication steps of `dt` to `t_end`.
fn run(sim: &mut Simulation, t_end: f64, dt: f64) {
    while sim.time() < t_end {
        sim.advance_to((sim.time() + dt).min(t_end)).unwrap();
    }
}

#[test]
fn save_run_restore_run_gives_bit_identical_states() {
    let mut sim = paper();
    run(&mut sim, 0.010, 1e-4);
    let saved = sim.save();
    run(&mut sim, 0.020, 1e-4);
    let (first, first_stats, first_time) = (sim.state(), sim.stats(), sim.time());

    sim.restore(&saved).unwrap();
    assert_eq!(sim.time(), 0.010);
    run(&mut sim, 0.020, 1e-4);
    assert_eq!(sim.time().to_bits(), first_time.to_bits());
    assert_eq!(bits(&sim.state()), bits(&first));
    assert_eq!(sim.stats(), first_stats);

    // Into another simulation built from the same parameters, and into a clone.
    let mut other = paper();
    other.restore(&saved).unwrap();
    let mut copy = other.clone();
    run(&mut other, 0.020, 1e-4);
    run(&mut copy, 0.020, 1e-4);
    assert_eq!(bits(&other.state()), bits(&first));
    assert_eq!(bits(&copy.state()), bits(&first));
}

#[test]
fn foreign_truncated_and_non_finite_buffers_are_refused_and_change_nothing() {
    let mut sim = paper();
    run(&mut sim, 0.002, 1e-3);
    let saved = sim.save();
    run(&mut sim, 0.003, 1e-3);
    let (state, time, stats) = (sim.state(), sim.time(), sim.stats());
    let refuse = |sim: &mut Simulation, bytes: &[u8], what: &str| match sim.restore(bytes) {
        Err(SimError::State(m)) => assert!(m.contains(what), "expected '{what}' in '{m}'"),
        other => panic!("expected a State error containing '{what}', got {other:?}"),
    };
    refuse(&mut sim, &saved[..saved.len() - 1], "truncated");
    refuse(&mut sim, &saved[..30], "truncated");
    refuse(&mut sim, b"", "magic");
    refuse(
        &mut sim,
        b"not a state at all, but long enough to be one maybe",
        "magic",
    );
    let mut version = saved.clone();
    version[8] = 7;
    refuse(&mut sim, &version, "version 7");
    // The motor torque of the saved ramp (after magic, version, fingerprint, t0).
    let mut nan_torque = saved.clone();
    nan_torque[28..36].copy_from_slice(&f64::NAN.to_bits().to_le_bytes());
    refuse(&mut sim, &nan_torque, "not finite");
    // A state of the integrator: y[0], after the simulation's 118-byte header (66 before
    // the friction's spur lines, 2 x 25 bytes, the flag of the last call's work and the
    // byte of the solver method), the integrator's magic, version, N, t, h and controller
    // memory.
    let mut nan_state = saved.clone();
    let y0 = 118 + 16 + 24;
    nan_state[y0..y0 + 8].copy_from_slice(&f64::INFINITY.to_bits().to_le_bytes());
    refuse(&mut sim, &nan_state, "state 0 is inf");
    // A simulation with other parameters.
    let mut stiffer = Simulation::new(
        Params {
            k_mn: 7e8,
            ..Params::default()
        },
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .unwrap();
    refuse(&mut stiffer, &saved, "other parameters");

    assert_eq!(bits(&sim.state()), bits(&state));
    assert_eq!((sim.time(), sim.stats()), (time, stats));
}

#[test]
fn options_and_inputs_are_checked_by_name() {
    let build = |options: SolverOptions| {
        Simulation::new(Params::default(), options, Torques::default(), 0.0)
            .err()
            .unwrap()
    };
    for (rtol, ok) in [
        (0.0, false),
        (-1e-6, false),
        (0.2, false),
        (f64::NAN, false),
        (0.1, true),
    ] {
        let r = Simulation::new(
            Params::default(),
            SolverOptions {
                rtol,
                ..SolverOptions::default()
            },
            Torques::default(),
            0.0,
        );
        match r {
            Ok(_) => assert!(ok, "rtol {rtol} accepted"),
            Err(SimError::Option { option, message }) => {
                assert!(!ok, "rtol {rtol} refused: {message}");
                assert_eq!(option, "rtol");
            }
            Err(e) => panic!("{e}"),
        }
    }
    let e = build(SolverOptions {
        h_max: -1.0,
        ..SolverOptions::default()
    });
    assert!(
        matches!(
            e,
            SimError::Option {
                option: "h_max",
                ..
            }
        ),
        "{e}"
    );
    let e = Simulation::new(
        Params::default(),
        SolverOptions::default(),
        Torques {
            motor: f64::NAN,
            load: 900.0,
        },
        0.0,
    )
    .err()
    .unwrap();
    assert!(
        matches!(
            e,
            SimError::Input {
                input: "motorTorque",
                ..
            }
        ),
        "{e}"
    );
    let e = Simulation::new(
        Params {
            z_p: 0,
            ..Params::default()
        },
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .err()
    .unwrap();
    assert!(matches!(e, SimError::Param(_)), "{e}");

    let mut sim = paper();
    let before = sim.save();
    assert!(matches!(
        sim.set_torques(Torques {
            motor: 300.0,
            load: f64::INFINITY
        }),
        Err(SimError::Input {
            input: "loadTorque",
            ..
        })
    ));
    assert!(matches!(
        sim.set_torque_rates(Torques {
            motor: f64::NAN,
            load: 0.0
        }),
        Err(SimError::Input {
            input: "motorTorque rate",
            ..
        })
    ));
    assert!(matches!(
        sim.advance_to(-1.0),
        Err(SimError::Input { input: "t_end", .. })
    ));
    assert_eq!(sim.save(), before, "refused inputs change nothing");
}

#[test]
fn a_step_limit_stops_at_the_last_accepted_state() {
    let options = SolverOptions {
        max_steps_per_call: 10,
        ..SolverOptions::default()
    };
    let mut sim = Simulation::new(Params::default(), options, Torques::default(), 0.0).unwrap();
    match sim.advance_to(0.01) {
        Err(SimError::Solver { last_time, message }) => {
            assert!(last_time > 0.0 && last_time < 0.01, "{last_time}");
            assert_eq!(sim.time(), last_time);
            assert!(message.contains("10 step attempts"), "{message}");
        }
        other => panic!("expected a Solver error, got {other:?}"),
    }
    assert!(sim.state().iter().all(|v| v.is_finite()));
}

#[test]
fn torque_rates_ramp_within_one_call_and_are_cleared_after_it() {
    let mut sim = paper();
    run(&mut sim, 0.001, 1e-3);
    sim.set_torque_rates(Torques {
        motor: 1000.0,
        load: 3000.0,
    })
    .unwrap();
    sim.advance_to(0.003).unwrap();
    // 2 ms at 1000 and 3000 N m/s.
    let t = sim.torques();
    assert!(
        (t.motor - 302.0).abs() < 1e-9 && (t.load - 906.0).abs() < 1e-9,
        "{t:?}"
    );
    sim.advance_to(0.004).unwrap();
    assert_eq!(sim.torques(), t, "the rates end with the call");
    sim.set_torques(Torques {
        motor: 310.0,
        load: 930.0,
    })
    .unwrap();
    assert_eq!(
        sim.torques(),
        Torques {
            motor: 310.0,
            load: 930.0
        }
    );
}

#[test]
fn contact_loss_at_6700_rpm_is_reported_as_pairs_of_changes_per_helix() {
    let params = Params {
        speed: 6700.0 * PI / 30.0,
        ..Params::default()
    };
    let mut sim =
        Simulation::new(params, SolverOptions::default(), Torques::default(), 0.0).unwrap();
    let mut events = Vec::new();
    for k in 1..=200 {
        events.extend(sim.advance_to(k as f64 * 1e-4).unwrap());
    }
    assert!(!events.is_empty(), "6700 rpm must lose contact");
    assert_eq!(sim.stats().events, events.len() as u64);
    // Per helix, each change starts from the state the previous one ended in, and the
    // states are the model's own at the end.
    let mut contact = [1, 1];
    for e in &events {
        assert!(e.helix < 2);
        assert_eq!(e.from.contact(), contact[e.helix], "{e:?}");
        assert_eq!((e.from.contact() - e.to.contact()).abs(), 1, "{e:?}");
        contact[e.helix] = e.to.contact();
    }
    let mut times: Vec<f64> = events.iter().map(|e| e.time).collect();
    times.dedup();
    assert!(
        times.windows(2).all(|w| w[0] <= w[1]),
        "events in time order"
    );
    let out = sim.outputs();
    assert_eq!([out.mesh[0].contact, out.mesh[1].contact], contact);
}
