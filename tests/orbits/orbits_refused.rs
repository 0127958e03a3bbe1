//! The options the orbits refuse (docs/orbits.md section 1): sliding friction, which
//! decelerates the rolling under constant torques; the flow's derivative takes it under
//! `frictionLaw = constant` on a helical gear only.

use crate::support::*;
use double_helical_gear::model::{ContactLaw, FrictionLaw, GearModel, Params, Torques};
use double_helical_gear::orbits::{flow, Continuation, ContinuationSettings, OrbitError, Shooting};

/// Every friction law but `none`, helical (the paper's gear) and spur (beta = 0, whose
/// lines are held between switches): shooting and the continuation answer
/// `Unsupported` naming `frictionLaw` and the law; the bare flow (with its derivative)
/// takes `constant` on the helical gear and refuses `iso14179` and the spur gear; `none`
/// is accepted everywhere.
#[test]
fn friction_is_refused() {
    let torques = Torques::default();
    let flow_refused = OrbitError::Unsupported(
        "the flow's derivative has the friction of frictionLaw = constant on a helical \
         gear only (not iso14179, nor a spur gear's held lines)"
            .into(),
    );
    for law in [FrictionLaw::Constant, FrictionLaw::Iso14179] {
        for beta in [Params::default().beta, 0.0] {
            let p = Params {
                friction_law: law,
                mu: 0.05,
                beta,
                ..paper(6700.0, ContactLaw::Paper)
            };
            let model = GearModel::loaded(p.clone(), Some(torques.motor)).unwrap();
            let name = format!("{law:?}").to_lowercase();
            let expected = OrbitError::Unsupported(format!(
                "frictionLaw = {name}: the friction decelerates the rolling under constant \
                 torques, so there is no periodic orbit at the nominal speed; the orbits \
                 need frictionLaw = none"
            ));
            let shooting = Shooting::new(&model, torques).map(|_| ()).unwrap_err();
            assert_eq!(shooting, expected, "{law:?}, beta = {beta}");
            let continuation = Continuation::new(p, torques, ContinuationSettings::default())
                .map(|_| ())
                .unwrap_err();
            assert_eq!(continuation, expected, "{law:?}, beta = {beta}");
            assert!(expected.to_string().contains("frictionLaw = "));
            let y0 = model.initial_state(torques).unwrap();
            let bare = flow(&model, torques, 0.0, &y0, 1e-4, 1e-9).map(|_| ());
            if law == FrictionLaw::Constant && beta != 0.0 {
                assert_eq!(bare, Ok(()), "{law:?}, beta = {beta}");
            } else {
                assert_eq!(bare, Err(flow_refused.clone()), "{law:?}, beta = {beta}");
            }
        }
    }
    let none = GearModel::loaded(paper(6700.0, ContactLaw::Paper), Some(torques.motor));
    assert!(Shooting::new(&none.unwrap(), torques).is_ok());
}

/// Why the orbits refuse the friction: it takes its
/// power from the rolling (docs/model.md section 12), so under the constant torques of
/// the orbits layer, balanced without friction, the pair decelerates and has no
/// periodic orbit at its speed. The reduced angular momentum L = sum_i (J_pi w_pi +
/// J_gi (r_b / R_b) w_gi) at mesh periods 100 and 200 (6700 rpm, the paper's torques):
/// without friction it stays to 1e-11 of itself per period (check 4); with `constant`,
/// mu = 0.05,
/// it falls by more than 1e-6 of itself per mesh period (measured 3e-17 and -1.32e-5).
#[test]
fn friction_decelerates_the_rolling() {
    use double_helical_gear::model::{GEAR, N_DOF, PINION, ROTATION};
    use double_helical_gear::simulation::{Simulation, SolverOptions};
    let drift = |law: FrictionLaw| {
        let p = Params {
            friction_law: law,
            mu: 0.05,
            ..paper(6700.0, ContactLaw::Paper)
        };
        let options = SolverOptions {
            rtol: 1e-10,
            ..SolverOptions::default()
        };
        let mut sim = Simulation::new(p, options, Torques::default(), 0.0).unwrap();
        let g = *sim.geometry();
        let t = mesh_period(&sim);
        let mut momentum = |periods: f64| {
            sim.advance_to(periods * t).unwrap();
            let y = sim.state();
            (0..2)
                .map(|i| {
                    g.j_pinion_half * y[N_DOF + PINION[i] + ROTATION]
                        + g.j_gear_half * g.ratio() * y[N_DOF + GEAR[i] + ROTATION]
                })
                .sum::<f64>()
        };
        let (a, b) = (momentum(100.0), momentum(200.0));
        (b - a) / a / 100.0
    };
    let (none, constant) = (drift(FrictionLaw::None), drift(FrictionLaw::Constant));
    println!("L per mesh period: {none:.2e} without friction, {constant:.2e} with mu = 0.05");
    assert!(none.abs() < 1e-11, "{none:e}");
    assert!(constant < -1e-6, "{constant:e}");
}
