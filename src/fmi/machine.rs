//! The state machine of an instance, the masks of the states each function may be called
//! in (named by role), the statuses a call answers and the log categories.

/// The states of the FMI 2.0 Co-Simulation state machine this FMU can be in (no
/// asynchronous steps, so no stepInProgress or stepCanceled).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl ModelState {
    /// The state's name in the FMI 2.0 standard, as messages show it.
    pub fn name(self) -> &'static str {
        match self {
            ModelState::Instantiated => "instantiated",
            ModelState::InitializationMode => "initializationMode",
            ModelState::StepComplete => "stepComplete",
            ModelState::StepFailed => "stepFailed",
            ModelState::Terminated => "terminated",
            ModelState::Error => "error",
            ModelState::Fatal => "fatal",
        }
    }

    /// After fmi2ExitInitializationMode: a simulation exists.
    pub fn is_initialized(self) -> bool {
        matches!(
            self,
            ModelState::StepComplete | ModelState::StepFailed | ModelState::Terminated
        )
    }
}

/// The states in which a function may be called (docs/fmi.md, "State machine").
pub type Allowed = &'static [ModelState];

use ModelState::*;
/// The FMU-state functions, logging control, reset and the refusals of what is not provided.
pub const ANY_BUT_FATAL: Allowed = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
/// Setting up the experiment and entering initialization.
pub const SETUP: Allowed = &[Instantiated];
/// Leaving initialization.
pub const INIT: Allowed = &[InitializationMode];
/// Taking a step.
pub const STEPPING: Allowed = &[StepComplete];
/// Setting values and input derivatives.
pub const SET_VALUES: Allowed = &[Instantiated, InitializationMode, StepComplete];
/// Getting values.
pub const GET_VALUES: Allowed = &[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
/// Terminating.
pub const TERMINATE: Allowed = &[StepComplete, StepFailed];
/// The status queries of Co-Simulation.
pub const STATUS: Allowed = &[StepComplete, StepFailed, Terminated];

/// What a call answers; each interface version translates it to its own status type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// The log categories of variables.toml, in the order of `table::LOG_CATEGORIES`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusError = 0,
    StatusWarning = 1,
    Events = 2,
    All = 3,
}
