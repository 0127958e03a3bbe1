//! Cases shared by the orbit tests: the paper's gear under `meshPhase = time`.

use double_helical_gear::model::{ContactLaw, MeshPhase, Params, Torques, N_STATES};
use double_helical_gear::simulation::{Simulation, SolverOptions};

pub const RPM: f64 = std::f64::consts::PI / 30.0;

/// The paper's parameters in the time phase at `rpm`, under `law`.
pub fn paper(rpm: f64, law: ContactLaw) -> Params {
    Params {
        speed: rpm * RPM,
        mesh_phase: MeshPhase::Time,
        contact_law: law,
        ..Params::default()
    }
}

pub const LAWS: [ContactLaw; 3] = [
    ContactLaw::Paper,
    ContactLaw::KelvinVoigt,
    ContactLaw::NoTension,
];

/// The state after `periods` mesh periods from the equilibrium (a point near the
/// attractor), at t = periods T.
pub fn settled(params: &Params, torques: Torques, periods: usize) -> (f64, [f64; N_STATES]) {
    let mut sim = Simulation::new(
        params.clone(),
        SolverOptions {
            rtol: 1e-9,
            ..SolverOptions::default()
        },
        torques,
        0.0,
    )
    .unwrap();
    let t = periods as f64 * mesh_period(&sim);
    sim.advance_to(t).unwrap();
    (t, sim.state())
}

pub fn mesh_period(sim: &Simulation) -> f64 {
    2.0 * std::f64::consts::PI / sim.geometry().w_h
}
