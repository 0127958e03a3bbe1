//! The state machine of an instance, the masks of the states each function may be called
//! in (named by role), the interface each function belongs to, the statuses a call
//! answers and the log categories.

/// The states of the FMI 2.0 and FMI 3.0 Co-Simulation and Model Exchange state machines
/// this FMU can be in (no asynchronous steps, so no stepInProgress or stepCanceled; no
/// structural parameters, so no configuration modes). A Co-Simulation instance is in
/// eventMode only under FMI 3.0 with event mode used, and never in continuousTimeMode; a
/// Model Exchange instance never in stepComplete or stepFailed (docs/fmi.md, "Model
/// Exchange", "FMI 3.0").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelState {
    Instantiated,
    InitializationMode,
    /// FMI 2.0's stepComplete, FMI 3.0's stepMode.
    StepComplete,
    /// A step was discarded: only values, FMU states and termination remain.
    StepFailed,
    EventMode,
    ContinuousTimeMode,
    /// FMI 3.0: inside the intermediate-update callback of a step (values may be read).
    IntermediateUpdate,
    Terminated,
    Error,
    Fatal,
}

/// The version of the standard an instance was instantiated through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub fn name(self) -> &'static str {
        match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        }
    }

    /// The exported functions' prefix.
    pub fn prefix(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }
}

/// The interface an instance was instantiated for (fmi2Instantiate's fmuType).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}

/// The functions of one interface only (FMI 2.0 names, without the `fmi2` prefix): a call
/// of one of them on an instance of the other interface is refused, whatever its state.
const CO_SIMULATION_ONLY: [&str; 9] = [
    "DoStep",
    "CancelStep",
    "SetRealInputDerivatives",
    "GetRealOutputDerivatives",
    "GetStatus",
    "GetRealStatus",
    "GetIntegerStatus",
    "GetBooleanStatus",
    "GetStringStatus",
];
const MODEL_EXCHANGE_ONLY: [&str; 10] = [
    "SetTime",
    "SetContinuousStates",
    "GetDerivatives",
    "GetEventIndicators",
    "GetContinuousStates",
    "GetNominalsOfContinuousStates",
    "EnterEventMode",
    "NewDiscreteStates",
    "EnterContinuousTimeMode",
    "CompletedIntegratorStep",
];

/// The same for FMI 3.0, where event mode and the discrete-state update belong to both.
const CO_SIMULATION_ONLY_3: [&str; 3] = ["DoStep", "EnterStepMode", "GetOutputDerivatives"];
const MODEL_EXCHANGE_ONLY_3: [&str; 10] = [
    "SetTime",
    "SetContinuousStates",
    "GetContinuousStateDerivatives",
    "GetEventIndicators",
    "GetContinuousStates",
    "GetNominalsOfContinuousStates",
    "GetNumberOfEventIndicators",
    "GetNumberOfContinuousStates",
    "EnterContinuousTimeMode",
    "CompletedIntegratorStep",
];

/// The interface `function` (an exported name such as `fmi2DoStep` or `fmi3DoStep`)
/// belongs to alone, or None for the functions both share.
#[inline(always)]
pub fn interface_of(function: &str) -> Option<Interface> {
    let (cs, me): (&[&str], &[&str]) = match function.strip_prefix("fmi3") {
        Some(_) => (&CO_SIMULATION_ONLY_3, &MODEL_EXCHANGE_ONLY_3),
        None => (&CO_SIMULATION_ONLY, &MODEL_EXCHANGE_ONLY),
    };
    let name = function
        .strip_prefix("fmi3")
        .or_else(|| function.strip_prefix("fmi2"))
        .unwrap_or(function);
    if cs.contains(&name) {
        Some(Interface::CoSimulation)
    } else if me.contains(&name) {
        Some(Interface::ModelExchange)
    } else {
        None
    }
}

impl ModelState {
    /// The state's name in the FMI 2.0 standard, as messages show it.
    pub fn name(self) -> &'static str {
        self.name_in(Version::Fmi2)
    }

    /// The state's name in the standard of `version`.
    pub fn name_in(self, version: Version) -> &'static str {
        match (self, version) {
            (ModelState::StepComplete, Version::Fmi3) => "stepMode",
            (ModelState::StepFailed, Version::Fmi3) => "stepMode (step discarded)",
            (ModelState::Instantiated, _) => "instantiated",
            (ModelState::InitializationMode, _) => "initializationMode",
            (ModelState::StepComplete, _) => "stepComplete",
            (ModelState::StepFailed, _) => "stepFailed",
            (ModelState::IntermediateUpdate, _) => "intermediateUpdateMode",
            (ModelState::EventMode, _) => "eventMode",
            (ModelState::ContinuousTimeMode, _) => "continuousTimeMode",
            (ModelState::Terminated, _) => "terminated",
            (ModelState::Error, _) => "error",
            (ModelState::Fatal, _) => "fatal",
        }
    }

    /// After fmi2ExitInitializationMode: a simulation exists.
    pub fn is_initialized(self) -> bool {
        matches!(
            self,
            ModelState::StepComplete
                | ModelState::StepFailed
                | ModelState::EventMode
                | ModelState::ContinuousTimeMode
                | ModelState::IntermediateUpdate
                | ModelState::Terminated
        )
    }
}

/// The states in which a function may be called (docs/fmi.md, "State machine"): bit k
/// for the state of discriminant k.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Allowed(u16);

impl Allowed {
    /// Every state (`Fatal` is the last).
    pub const ALL: Allowed = Allowed((1 << (Fatal as u16 + 1)) - 1);

    pub const fn of(states: &[ModelState]) -> Allowed {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= 1 << states[i] as u16;
            i += 1;
        }
        Allowed(bits)
    }

    pub const fn without(self, states: &[ModelState]) -> Allowed {
        Allowed(self.0 & !Allowed::of(states).0)
    }

    pub fn contains(self, state: &ModelState) -> bool {
        self.0 & (1 << *state as u16) != 0
    }
}

use ModelState::*;
/// The FMU-state functions, logging control, reset and the refusals of what is not
/// provided (not from inside the intermediate-update callback).
pub const ANY_BUT_FATAL: Allowed = Allowed::ALL.without(&[IntermediateUpdate, Fatal]);
/// Setting up the experiment and entering initialization.
pub const SETUP: Allowed = Allowed::of(&[Instantiated]);
/// Leaving initialization.
pub const INIT: Allowed = Allowed::of(&[InitializationMode]);
/// Taking a step.
pub const STEPPING: Allowed = Allowed::of(&[StepComplete]);
/// Setting values and input derivatives (once initialized: inputs only).
pub const SET_VALUES: Allowed = Allowed::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    EventMode,
    ContinuousTimeMode,
]);
/// Getting values: once there are values to get, and while not fatal.
pub const GET_VALUES: Allowed = Allowed::ALL.without(&[Instantiated, Fatal]);
/// FMI 3.0 Co-Simulation: the output derivatives (of the state reached).
pub const OUTPUT_DERIVATIVES: Allowed = Allowed::of(&[
    StepComplete,
    StepFailed,
    EventMode,
    IntermediateUpdate,
    Terminated,
    Error,
]);
/// FMI 3.0: entering event mode (Co-Simulation with event mode used: between steps;
/// Model Exchange: from continuous time).
pub const ENTER_EVENT: Allowed = Allowed::of(&[StepComplete, ContinuousTimeMode]);
/// FMI 3.0: the discrete-state update, leaving event mode for steps.
pub const EVENT: Allowed = Allowed::of(&[EventMode]);
/// Terminating.
pub const TERMINATE: Allowed =
    Allowed::of(&[StepComplete, StepFailed, EventMode, ContinuousTimeMode]);
/// Model Exchange: setting the time, entering event mode.
pub const ME_TIME: Allowed = Allowed::of(&[EventMode, ContinuousTimeMode]);
/// Model Exchange: setting the states, completing an integrator step.
pub const ME_CONTINUOUS: Allowed = Allowed::of(&[ContinuousTimeMode]);
/// Model Exchange: the event iteration and leaving it.
pub const ME_EVENT: Allowed = Allowed::of(&[EventMode]);
/// Model Exchange: the derivatives.
pub const ME_DERIVATIVES: Allowed =
    Allowed::of(&[EventMode, ContinuousTimeMode, Terminated, Error]);
/// Model Exchange: the nominals (from the parameters, so also before initialization).
pub const ME_NOMINALS: Allowed = Allowed::of(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
]);
/// Model Exchange: the states and the event indicators: as the nominals, but once there
/// are states (in initialization mode: those of the initial state).
pub const ME_STATES: Allowed = ME_NOMINALS.without(&[Instantiated]);
/// The status queries of Co-Simulation.
pub const STATUS: Allowed = Allowed::of(&[StepComplete, StepFailed, Terminated]);

/// What a call answers; each interface version translates it to its own status type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}
