//! Finite inputs far outside any physical range can overflow the outputs of the very first
//! state; the simulation must then refuse them at the start (naming what overflowed)
//! rather than report infinities after an OK (found by tests/reliability/reliability_sequences.rs).

use double_helical_gear::model::{InitialState, Params, Torques};
use double_helical_gear::simulation::{SimError, Simulation, SolverOptions};

fn extreme_cases() -> Vec<(&'static str, Params, Torques)> {
    let paper = Params::default();
    let rest = Params {
        initial_state: InitialState::Rest,
        ..paper.clone()
    };
    let huge = Torques {
        motor: 1e308,
        load: 1.7e308,
    };
    vec![
        ("torques 1e308, equilibrium", paper.clone(), huge),
        ("torques 1e308, rest", rest.clone(), huge),
        (
            "zeta_m 1e300",
            Params {
                zeta_m: 1e300,
                ..rest.clone()
            },
            Torques::default(),
        ),
        (
            "k_py 1e300",
            Params {
                k_py: 1e300,
                ..rest.clone()
            },
            Torques::default(),
        ),
        (
            "b_n 1e-300",
            Params {
                b_n: 1e-300,
                ..rest.clone()
            },
            Torques::default(),
        ),
        (
            "speed 1e300",
            Params {
                speed: 1e300,
                ..rest
            },
            Torques::default(),
        ),
    ]
}

#[test]
fn extreme_inputs_are_refused_or_start_with_finite_outputs() {
    let mut refused = 0;
    for (case, params, torques) in extreme_cases() {
        match Simulation::new(params, SolverOptions::default(), torques, 0.0) {
            Ok(simulation) => assert_eq!(
                simulation.outputs().first_non_finite(),
                None,
                "{case}: accepted with a non-finite output"
            ),
            Err(SimError::Initial(message)) => {
                refused += 1;
                assert!(message.contains("out of"), "{case}: {message}");
            }
            Err(SimError::Param(e)) => {
                refused += 1;
                assert!(!e.parameter.is_empty(), "{case}: {e}");
            }
            Err(other) => panic!("{case}: unexpected error {other}"),
        }
    }
    // The huge torques overflow both starts (three cases are refused today): the check is
    // exercised, not vacuous.
    assert!(refused >= 2, "fewer than two extreme cases were refused");
}
