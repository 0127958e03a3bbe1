//! The simulation's integrator, one of two methods (`SolverMethod`, docs/model.md
//! section 9): `dopri5` on the whole right-hand side, or the exponential method on the
//! model's semilinear form (`GearModel::semilinear`), behind the operations the
//! simulation needs.

use super::{SimError, SolverMethod};
use crate::model::split::{N_INPUTS, N_READINGS};
use crate::model::{ContactModes, GearModel, TorqueRamp, N_STATES};
use crate::solver::exponential::Exponential;
use crate::solver::{Integrator, Settings, Stats};

pub(super) type ExponentialMethod = Exponential<N_STATES, N_READINGS, N_INPUTS>;

// `dopri5`'s integrator stays inline (the default's path unchanged); the exponential
// method's coefficient sets live on the heap anyway.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub(super) enum Stepper {
    Dopri5(Integrator<N_STATES>),
    Exponential(Box<ExponentialMethod>),
}

impl Stepper {
    /// The integrator of `method` on `model` from (t, y) in `modes`. The exponential
    /// method does not take the friction: its split has no friction forces.
    pub fn new(
        method: SolverMethod,
        model: &GearModel,
        settings: Settings<N_STATES>,
        t: f64,
        y: [f64; N_STATES],
        modes: ContactModes,
        inputs: TorqueRamp,
    ) -> Result<Self, SimError> {
        match method {
            SolverMethod::Dopri5 => Integrator::new(settings, t, y)
                .map(Stepper::Dopri5)
                .map_err(|e| SimError::Initial(e.to_string())),
            SolverMethod::Exponential => {
                if model.friction().on() {
                    return Err(SimError::Option {
                        option: "method",
                        message: "exponential does not take the sliding friction (frictionLaw \
                                  is not none): its linear part and inputs have no friction \
                                  forces; use dopri5"
                            .into(),
                    });
                }
                let (split, _) = model.semilinear(modes, inputs);
                Exponential::new(&split, settings, t, &y)
                    .map(|e| Stepper::Exponential(Box::new(e)))
                    .map_err(|e| SimError::Initial(e.to_string()))
            }
        }
    }

    pub fn method(&self) -> SolverMethod {
        match self {
            Stepper::Dopri5(_) => SolverMethod::Dopri5,
            Stepper::Exponential(_) => SolverMethod::Exponential,
        }
    }

    /// The time reached (with `dopri5` ahead, the time served).
    pub fn time(&self) -> f64 {
        match self {
            Stepper::Dopri5(i) => i.time(),
            Stepper::Exponential(e) => e.time(),
        }
    }

    pub fn state_at_time(&self) -> [f64; N_STATES] {
        match self {
            Stepper::Dopri5(i) => i.state_at_time(),
            Stepper::Exponential(e) => e.state(),
        }
    }

    /// The counters: the exponential method's evaluations of the right-hand side are
    /// those of its searches; its evaluations of the inputs are not counted there.
    pub fn stats(&self) -> Stats {
        match self {
            Stepper::Dopri5(i) => i.stats(),
            Stepper::Exponential(e) => {
                let s = e.stats();
                // `s.steps` counts the natural attempts, the rejected and cut ones too.
                Stats {
                    steps: (s.steps - s.rejected.min(s.steps)).saturating_sub(s.cut) + s.aimed,
                    rejected: s.rejected + s.cut,
                    rhs_evals: s.rhs_evals,
                    events: s.events,
                }
            }
        }
    }

    pub fn step_size(&self) -> f64 {
        match self {
            Stepper::Dopri5(i) => i.step_size(),
            Stepper::Exponential(e) => e.step_size(),
        }
    }

    pub fn settings(&self) -> Settings<N_STATES> {
        match self {
            Stepper::Dopri5(i) => *i.settings(),
            Stepper::Exponential(e) => *e.settings(),
        }
    }

    pub fn system_changed(&mut self) {
        match self {
            Stepper::Dopri5(i) => i.system_changed(),
            Stepper::Exponential(e) => e.system_changed(),
        }
    }
}
