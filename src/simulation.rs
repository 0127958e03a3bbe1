//! A model with its integrator and its torque inputs: the one object the FMU, the
//! examples and the tests advance in time. No FMI here.

use crate::model::{Outputs, ParamError, Params, Torques};

/// Solver settings exposed to users (FMI parameters `solver.*`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverOptions {
    /// Relative tolerance; each state's error is measured against rtol times its
    /// natural scale (b_n for displacements, b_n w_n for velocities, ...).
    pub rtol: f64,
    /// Largest step (s); 0 means no limit beyond the solver's own.
    pub h_max: f64,
    /// Most steps one `advance_to` may take before it gives up (0: no limit).
    pub max_steps_per_call: u64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions { rtol: 1e-6, h_max: 0.0, max_steps_per_call: 0 }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A parameter breaks a rule; nothing was built.
    Param(ParamError),
    /// A solver option breaks a rule (names it).
    Option { option: &'static str, message: String },
    /// The initial state could not be computed (singular equilibrium, ...).
    Initial(String),
    /// A non-finite or otherwise unusable input (names it).
    Input { input: &'static str, message: String },
    /// The integrator could not reach the requested time; the simulation stays at the
    /// last accepted state, at `last_time`.
    Solver { last_time: f64, message: String },
    /// A saved state that is not ours (bad magic, version, length or content).
    State(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Param(e) => write!(f, "{e}"),
            SimError::Option { option, message } => write!(f, "solver option {option}: {message}"),
            SimError::Initial(m) => write!(f, "initial state: {m}"),
            SimError::Input { input, message } => write!(f, "input {input}: {message}"),
            SimError::Solver { last_time, message } => {
                write!(f, "solver stopped at t = {last_time} s: {message}")
            }
            SimError::State(m) => write!(f, "FMU state: {m}"),
        }
    }
}

impl std::error::Error for SimError {}

/// A change of contact state of one helix, located by the integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEvent {
    pub time: f64,
    /// 0 left, 1 right.
    pub helix: usize,
    /// Contact state before and after (1 drive side, 0 separated, -1 back side).
    pub from: i32,
    pub to: i32,
}

/// Counters of the integrator since the start.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    pub steps: u64,
    pub rejected: u64,
    pub rhs_evals: u64,
    pub events: u64,
}

#[derive(Clone, Debug)]
pub struct Simulation {
    // filled in by the implementation
}

impl Simulation {
    /// Validates `params` and `options`, builds the model and its initial state
    /// (MODEL.md section 5) at t = `t_start` under the start torques.
    pub fn new(
        _params: Params,
        _options: SolverOptions,
        _torques: Torques,
        _t_start: f64,
    ) -> Result<Self, SimError> {
        todo!()
    }

    pub fn time(&self) -> f64 {
        todo!()
    }

    pub fn params(&self) -> &Params {
        todo!()
    }

    pub fn geometry(&self) -> &crate::model::Geometry {
        todo!()
    }

    /// Sets the torques from now on and clears any ramp rates (non-finite: `Input` error,
    /// nothing changes).
    pub fn set_torques(&mut self, _torques: Torques) -> Result<(), SimError> {
        todo!()
    }

    /// First derivatives of the torques (N m/s), applied from the current time until the
    /// end of the next `advance_to`: the torques ramp linearly within that step and end
    /// at their ramped values, after which the rates are cleared.
    pub fn set_torque_rates(&mut self, _rates: Torques) -> Result<(), SimError> {
        todo!()
    }

    /// The torques now.
    pub fn torques(&self) -> Torques {
        todo!()
    }

    /// Integrates exactly to `t_end` (> time()). Returns the contact changes it located.
    /// On failure the simulation stays at its last accepted state (`SimError::Solver`).
    pub fn advance_to(&mut self, _t_end: f64) -> Result<Vec<ContactEvent>, SimError> {
        todo!()
    }

    /// All outputs of MODEL.md section 7 at the current time.
    pub fn outputs(&self) -> Outputs {
        todo!()
    }

    /// The 24 states now (coordinates then velocities, SI).
    pub fn state(&self) -> [f64; 24] {
        todo!()
    }

    pub fn stats(&self) -> Stats {
        todo!()
    }

    /// Everything needed to continue bit-exactly (time, states, torques and rates, step
    /// size, counters), as versioned bytes. Parameters are not included: a state is
    /// restored into a simulation built from the same parameters.
    pub fn save(&self) -> Vec<u8> {
        todo!()
    }

    /// Restores a `save()`; a foreign, truncated or non-finite buffer is refused with
    /// `SimError::State` and nothing changes.
    pub fn restore(&mut self, _bytes: &[u8]) -> Result<(), SimError> {
        todo!()
    }
}
