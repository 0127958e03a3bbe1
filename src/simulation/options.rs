//! The solver options a user sets and the errors a simulation reports.

use crate::model::ParamError;

/// The integrator of a simulation (docs/model.md section 9).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum SolverMethod {
    /// Dormand and Prince's explicit 5(4) method with its dense output and the step taken
    /// ahead for short calls.
    #[default]
    Dopri5,
    /// The exponential method: the linear part's flow exact in its modal form, the mesh
    /// by Hochbruck and Ostermann's fourth-order stages. Not with friction.
    Exponential,
}

/// Solver settings exposed to users (FMI parameters `solver.*`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverOptions {
    /// The integrator (`solver.method`).
    #[serde(default)]
    pub method: SolverMethod,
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
        SolverOptions {
            method: SolverMethod::Dopri5,
            rtol: 1e-6,
            h_max: 0.0,
            max_steps_per_call: 0,
        }
    }
}

impl SolverOptions {
    /// Checks every option, naming the first that breaks its rule.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |option, message| Err(SimError::Option { option, message });
        if !(self.rtol > 0.0 && self.rtol <= 0.1) {
            return bad("rtol", format!("must be in (0, 0.1], got {}", self.rtol));
        }
        if !(self.h_max.is_finite() && self.h_max >= 0.0) {
            return bad(
                "h_max",
                format!("must be finite and >= 0 (0: no limit), got {}", self.h_max),
            );
        }
        Ok(())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A parameter breaks a rule; nothing was built.
    Param(ParamError),
    /// A solver option breaks a rule (names it).
    Option {
        option: &'static str,
        message: String,
    },
    /// The initial state could not be computed (singular equilibrium, ...).
    Initial(String),
    /// A non-finite or otherwise unusable input (names it).
    Input {
        input: &'static str,
        message: String,
    },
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
