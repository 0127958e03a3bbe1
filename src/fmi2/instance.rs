//! One FMU instance: its state in the FMI 2.0 Co-Simulation state machine, its setup
//! (parameters, options, inputs), its simulation once initialized, and its logger.
//! Everything an instance needs is here: no globals, so instances are independent.

use super::table::{self, Kind, Start};
use super::values::{self, Setup};
use crate::model::{Params, Torques};
use crate::simulation::{Simulation, SolverOptions};
use fmi_sys::fmi2::*;
use std::ffi::CString;
use std::path::PathBuf;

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

/// The log categories of variables.toml, in the order of `table::LOG_CATEGORIES`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusError = 0,
    StatusWarning = 1,
    Events = 2,
    All = 3,
}

pub struct Instance {
    pub name: CString,
    /// The resource location as a directory (None if the host gave none or no `file:`).
    pub resource_dir: Option<PathBuf>,
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    /// Enabled log categories, indexed by `Category`.
    pub categories: [bool; 4],
    pub state: ModelState,
    pub setup: Setup,
    pub start_time: f64,
    /// Input derivatives given since the last step (N m/s), applied to the next step.
    pub rates: Torques,
    /// Built from `setup` at the first read in initialization mode, or at
    /// fmi2ExitInitializationMode; dropped whenever the setup changes before that.
    pub simulation: Option<Simulation>,
    /// F_st at the motor torque the simulation was built with.
    pub static_force: f64,
    pub last_successful_time: f64,
    /// Set when a step was discarded: the FMU cannot continue from there.
    pub terminated: bool,
}

impl Instance {
    pub fn new(
        name: CString,
        resource_dir: Option<PathBuf>,
        logger: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        logging_on: bool,
    ) -> Instance {
        Instance {
            name,
            resource_dir,
            logger,
            environment,
            // Errors are always reported (the host needs them most); debug categories
            // follow loggingOn.
            categories: [true, logging_on, logging_on, logging_on],
            state: ModelState::Instantiated,
            setup: start_setup(),
            start_time: 0.0,
            rates: Torques {
                motor: 0.0,
                load: 0.0,
            },
            simulation: None,
            static_force: f64::NAN,
            last_successful_time: 0.0,
            terminated: false,
        }
    }

    /// fmi2Reset: back to the just-instantiated state with the start values; the name,
    /// logger and logging categories stay.
    pub fn reset(&mut self) {
        self.state = ModelState::Instantiated;
        self.setup = start_setup();
        self.start_time = 0.0;
        self.rates = Torques {
            motor: 0.0,
            load: 0.0,
        };
        self.simulation = None;
        self.static_force = f64::NAN;
        self.last_successful_time = 0.0;
        self.terminated = false;
    }

    /// The simulation, built from the setup if there is none yet.
    pub fn simulation(&mut self) -> Result<&mut Simulation, String> {
        if self.simulation.is_none() {
            let s = &self.setup;
            let simulation =
                Simulation::new(s.params.clone(), s.options, s.torques, self.start_time)
                    .map_err(|e| e.to_string())?;
            self.static_force = simulation.outputs().mesh[0].static_force;
            self.simulation = Some(simulation);
        }
        Ok(self.simulation.as_mut().expect("built above"))
    }

    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        let Some(logger) = self.logger else { return };
        if !self.categories[category as usize] {
            return;
        }
        let message = CString::new(message.replace('\0', " ")).expect("no NUL left");
        let category = CString::new(table::LOG_CATEGORIES[category as usize]).expect("no NUL");
        // The message goes as data behind "%s": a '%' in it is never a conversion.
        unsafe {
            logger(
                self.environment,
                self.name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        };
    }

    pub fn error(&self, message: &str) {
        self.log(fmi2Status_fmi2Error, Category::StatusError, message);
    }

    pub fn trace(&self, message: &str) {
        self.log(fmi2Status_fmi2OK, Category::All, message);
    }
}

/// The start values of variables.toml applied to the model's defaults (a unit test
/// checks that they agree, so the XML never promises what the model does not use).
pub fn start_setup() -> Setup {
    let mut setup = Setup {
        params: Params::default(),
        options: SolverOptions::default(),
        torques: Torques::default(),
    };
    for v in &table::VARIABLES {
        match (v.kind, v.start) {
            (Kind::RealInput(var), Some(Start::Real(x))) => {
                values::set_input(&mut setup.torques, var, x)
            }
            (Kind::RealParameter(var), Some(Start::Real(x))) => {
                values::set_real_parameter(&mut setup, var, x)
            }
            (Kind::IntegerParameter(var), Some(Start::Integer(i))) => {
                values::set_integer_parameter(&mut setup, var, i)
            }
            (Kind::EnumerationParameter(var), Some(Start::Integer(i))) => {
                values::set_enumeration_parameter(&mut setup, var, i);
            }
            (Kind::BooleanParameter(var), Some(Start::Boolean(b))) => {
                values::set_boolean_parameter(&mut setup, var, b)
            }
            _ => {}
        }
    }
    setup
}
