//! Communication steps far below the solver's natural step (about 9 us at the paper's
//! case) are served from the continuous extension of one step taken ahead: the cost
//! follows the simulated time, not the number of calls, and the answers stay those of
//! long calls within the tolerance; a state saved while ahead restores bit-exactly.

use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};

fn paper() -> Simulation {
    Simulation::new(
        Params::default(),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .expect("the paper's case starts")
}

fn run_in_calls(sim: &mut Simulation, from: f64, to: f64, call: f64) {
    let calls = ((to - from) / call).round() as u64;
    for k in 1..=calls {
        sim.advance_to(from + k as f64 * call).expect("step");
    }
}

#[test]
fn one_microsecond_calls_cost_steps_not_calls_and_agree_with_long_calls() {
    let mut long = paper();
    run_in_calls(&mut long, 0.0, 2e-3, 1e-4);
    let mut short = paper();
    run_in_calls(&mut short, 0.0, 2e-3, 1e-6);
    // 2000 calls; the long run needs about 220 steps for the same 2 ms.
    let (steps_long, steps_short) = (long.stats().steps, short.stats().steps);
    assert!(
        steps_short < 3 * steps_long,
        "{steps_short} steps for 2000 calls vs {steps_long} for 20"
    );
    let (a, b) = (long.outputs(), short.outputs());
    let static_force = a.mesh[0].static_force;
    for helix in 0..2 {
        let difference = (a.mesh[helix].force - b.mesh[helix].force).abs();
        // rtol 1e-6 of the deflection scale b_n through K_mn + K_ma, with margin: the
        // same bound as the fmpy suite's communication-step test.
        assert!(
            difference < 1e-4 * static_force,
            "helix {helix}: {difference} N"
        );
    }
    assert!((short.time() - 2e-3).abs() < 1e-15);
}

#[test]
fn a_state_saved_while_ahead_restores_bit_exactly() {
    let mut sim = paper();
    run_in_calls(&mut sim, 0.0, 1e-3, 1e-6);
    let saved = sim.save();
    let mut fresh = paper();
    fresh.restore(&saved).expect("restore");
    assert_eq!(fresh.time(), sim.time());
    run_in_calls(&mut sim, 1e-3, 1.5e-3, 1e-6);
    run_in_calls(&mut fresh, 1e-3, 1.5e-3, 1e-6);
    assert_eq!(
        sim.state().map(f64::to_bits),
        fresh.state().map(f64::to_bits)
    );
    assert_eq!(sim.stats(), fresh.stats());
    // A changed torque takes the simulation back from its step ahead to its own time.
    let before = sim.time();
    sim.set_torques(Torques {
        motor: 310.0,
        load: 900.0,
    })
    .expect("torques");
    assert_eq!(sim.time(), before);
    sim.advance_to(before + 1e-6)
        .expect("step after the change");
    assert_eq!(sim.torques().motor, 310.0);
}
