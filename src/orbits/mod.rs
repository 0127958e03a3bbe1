//! Periodic orbits of the gear pair and their stability (docs/orbits.md): under
//! `meshPhase = time` the forcing is periodic in time with the mesh period
//! T = 2 pi / w_h, and a period-k orbit is a fixed point of the flow over k T, in the
//! vibration coordinates (the state without its rigid rolling and free axial float).
//! Built on the model and the solver; knows nothing of FMI.
//!
//! The pieces are named as in COCO's `hspo` toolbox: segments between contact switches,
//! a transfer matrix per segment, a saltation matrix per switch, the monodromy as
//! their product (`flow`).

mod branch;
mod continuation;
mod diagram;
mod flow;
mod locate;
mod saltation;
mod shooting;
mod test_functions;
mod variational;
mod vibration;

pub use branch::{Bifurcation, BifurcationKind, Branch};
pub use continuation::{tangent, Continuation, ContinuationSettings, Parameter, Point, SPEED_UNIT};
pub use flow::{flow, Flow, Segment};
pub use saltation::{Matrix, Switch, Vector};
pub use shooting::{Orbit, Shooting};
pub use vibration::VibrationCoordinates;

/// Why an orbit computation could not go on.
#[derive(Clone, Debug, PartialEq)]
pub enum OrbitError {
    /// The model's options leave the orbits undefined here (named in the message).
    Unsupported(String),
    /// The integrator failed.
    Solver(String),
    /// Newton's iteration did not converge.
    NoConvergence(String),
}

impl std::fmt::Display for OrbitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OrbitError::Unsupported(m) => write!(f, "unsupported: {m}"),
            OrbitError::Solver(m) => write!(f, "integration failed: {m}"),
            OrbitError::NoConvergence(m) => write!(f, "no convergence: {m}"),
        }
    }
}

impl std::error::Error for OrbitError {}

/// Refuses a model with sliding friction for the orbits (docs/orbits.md section 1): the
/// friction takes its power from the rolling, so under constant torques balanced
/// without it the pair decelerates and has no periodic orbit at the nominal speed (the
/// flow and its derivative, `flow`, do take `frictionLaw = constant` on a helical gear).
fn refuse_friction(model: &crate::model::GearModel) -> Result<(), OrbitError> {
    let law = model.params().friction_law;
    if law == crate::model::FrictionLaw::None {
        return Ok(());
    }
    Err(OrbitError::Unsupported(format!(
        "frictionLaw = {}: the friction decelerates the rolling under constant torques, \
         so there is no periodic orbit at the nominal speed; the orbits need \
         frictionLaw = none",
        format!("{law:?}").to_lowercase()
    )))
}
