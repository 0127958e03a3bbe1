//! Saving and restoring the integrator: bit-exact continuation, refusal of foreign bytes.

use double_helical_gear::solver::{Event, Integrator, OdeSystem, Settings, SolverState};

/// A dead-zone oscillator (events at the walls +-1) with a harmonic drive, so that the
/// steps keep changing size.
struct Driven;

impl OdeSystem<2> for Driven {
    const N_EVENTS: usize = 2;
    fn rhs(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        let spring = if y[0] > 1.0 {
            y[0] - 1.0
        } else if y[0] < -1.0 {
            y[0] + 1.0
        } else {
            0.0
        };
        dydt[0] = y[1];
        dydt[1] = -4.0 * spring - 0.05 * y[1] + 0.5 * (1.3 * t).cos();
    }
    fn events(&self, _t: f64, y: &[f64; 2], g: &mut [f64]) {
        g[0] = y[0] - 1.0;
        g[1] = y[0] + 1.0;
    }
}

fn integrator() -> Integrator<2> {
    let s = Settings {
        rtol: 1e-7,
        scale: [1.0, 2.0],
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    Integrator::new(s, 0.0, [0.0, 1.5]).unwrap()
}

fn run(ode: &mut Integrator<2>, from: f64, to: f64, calls: usize) -> Vec<Event> {
    let mut events = Vec::new();
    for k in 1..=calls {
        let t = from + (to - from) * k as f64 / calls as f64;
        ode.advance_to(&mut Driven, t, &mut |e: &Event, _: &[f64; 2]| {
            events.push(*e)
        })
        .unwrap();
    }
    events
}

#[test]
fn a_restored_state_continues_bit_exactly() {
    let mut ode = integrator();
    run(&mut ode, 0.0, 10.0, 37);
    let saved = ode.state().to_bytes();
    let first = run(&mut ode, 10.0, 20.0, 53);
    let after_first = ode.state();
    assert!(!first.is_empty(), "the second half must contain events");

    ode.set_state(&SolverState::from_bytes(&saved).unwrap())
        .unwrap();
    let second = run(&mut ode, 10.0, 20.0, 53);
    assert_eq!(first, second);
    let after_second = ode.state();
    assert_eq!(after_first.t.to_bits(), after_second.t.to_bits());
    let bits = |s: &SolverState<2>| s.y.map(f64::to_bits);
    assert_eq!(bits(&after_first), bits(&after_second));
    assert_eq!(
        after_first, after_second,
        "step size, controller, events and counters too"
    );

    // A copy continues like the original.
    let mut copy = ode.clone();
    run(&mut ode, 20.0, 25.0, 3);
    run(&mut copy, 20.0, 25.0, 3);
    assert_eq!(ode.state(), copy.state());
}

#[test]
fn the_bytes_round_trip_and_foreign_bytes_are_refused() {
    let mut ode = integrator();
    run(&mut ode, 0.0, 3.0, 1);
    let state = ode.state();
    let bytes = state.to_bytes();
    assert_eq!(bytes.len(), SolverState::<2>::BYTES);
    assert_eq!(SolverState::<2>::from_bytes(&bytes).unwrap(), state);

    let refuse = |b: &[u8], what: &str| {
        let msg = SolverState::<2>::from_bytes(b).unwrap_err();
        assert!(msg.contains(what), "expected '{what}' in '{msg}'");
    };
    refuse(&bytes[..bytes.len() - 1], "bytes long");
    refuse(&bytes[..10], "magic");
    refuse(b"", "magic");
    let mut foreign = bytes.clone();
    foreign[0] ^= 0xff;
    refuse(&foreign, "magic");
    let mut version = bytes.clone();
    version[8] = 99;
    refuse(&version, "version 99");
    // Another dimension.
    assert!(SolverState::<3>::from_bytes(&bytes)
        .unwrap_err()
        .contains("2 states, expected 3"));
    // A NaN in y[0] (after magic, version, N, t, h, err_prev).
    let mut nan = bytes.clone();
    nan[16 + 24..16 + 32].copy_from_slice(&f64::NAN.to_bits().to_le_bytes());
    refuse(&nan, "state 0 is NaN");
    // A negative step size.
    let mut negative = bytes.clone();
    negative[16 + 8..16 + 16].copy_from_slice(&(-1.0f64).to_bits().to_le_bytes());
    refuse(&negative, "step size");

    // A refused state leaves the integrator as it was.
    let mut bad = state.clone();
    bad.y[1] = f64::INFINITY;
    assert!(ode.set_state(&bad).is_err());
    assert_eq!(ode.state(), state);
}
