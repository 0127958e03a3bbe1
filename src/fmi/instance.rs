//! One FMU instance: its `Host` (what the importer gave at instantiation: name, logger,
//! resource folder, and the log categories it enabled) and its `Run` (everything a saved
//! FMU state holds). No globals, so instances are independent.

use super::access::{CheckedReferences, Value};
use super::cache::Cache;
use super::machine::{Interface, ModelState, Status, Version};
use super::model_exchange::Me;
use super::start_values;
use super::table::Category;
use super::table::Family;
use super::table::{self, Kind, Start};
use super::values::{self, Setup};
use crate::model::{Params, Torques};
use crate::simulation::{Simulation, SolverOptions};
use std::ffi::{CStr, CString};
use std::path::PathBuf;

/// The importer's logger callback and its environment, in the form of one interface
/// version (the core calls it only for an enabled category).
pub trait Logger {
    fn log(&self, instance_name: &CStr, status: Status, category: &str, message: &str);
}

/// An importer's log callback (`F`, the function type of one interface version) and the
/// environment it is called with.
#[derive(Clone, Copy)]
pub struct HostLogger<F> {
    pub callback: Option<F>,
    pub environment: *mut std::ffi::c_void,
}

/// How one interface version's log callback takes a message.
pub trait LogCallback: Copy {
    /// # Safety
    /// `self` is the importer's callback, `environment` the environment it gave with it.
    unsafe fn send(self, environment: *mut std::ffi::c_void, entry: LogEntry);
}

/// One message as a log callback takes it.
pub struct LogEntry<'a> {
    pub instance_name: &'a CStr,
    pub status: Status,
    pub category: &'a CStr,
    pub message: &'a CStr,
}

impl<F> HostLogger<F> {
    pub fn new(callback: Option<F>, environment: *mut std::ffi::c_void) -> Self {
        HostLogger {
            callback,
            environment,
        }
    }
}

impl<F: LogCallback> Logger for HostLogger<F> {
    fn log(&self, instance_name: &CStr, status: Status, category: &str, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let (category, message) = c_texts(category, message);
        let entry = LogEntry {
            instance_name,
            status,
            category: &category,
            message: &message,
        };
        unsafe { callback.send(self.environment, entry) };
    }
}

/// A log call's category and message as C strings (a NUL inside the message, which C
/// cannot carry, becomes a space).
pub fn c_texts(category: &str, message: &str) -> (CString, CString) {
    let category = CString::new(category.replace('\0', " ")).unwrap_or_default();
    let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
    (category, message)
}

/// What the importer gave the instance; it outlives fmi2Reset and FMU-state changes.
pub struct Host {
    pub name: CString,
    /// The resource location as a directory (None if the host gave none or no `file:`).
    pub resource_dir: Option<PathBuf>,
    /// The logger callbacks with the component environment they are called with.
    logger: Box<dyn Logger>,
    /// Enabled log categories, indexed by `Category`.
    pub categories: [bool; table::LOG_CATEGORIES.len()],
    /// The standard the instance was instantiated through (state names in messages).
    pub version: Version,
    /// FMI 3.0 Co-Simulation: what the master allowed at instantiation.
    pub step_options: StepOptions,
    /// The archive's own start values (`resources/start_values.txt`, read at
    /// instantiation: `read_start_values`), set over the built-in ones.
    pub start_values: Vec<(String, f64)>,
}

/// FMI 3.0 Co-Simulation: how `fmi3DoStep` may treat a contact change inside a step
/// (docs/fmi.md, "FMI 3.0"). All false under FMI 2.0 and Model Exchange.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepOptions {
    /// eventModeUsed: a contact change in a step asks for event mode after it.
    pub event_mode_used: bool,
    /// earlyReturnAllowed: a step may end at a contact change.
    pub early_return_allowed: bool,
}

impl Host {
    pub fn new(
        name: CString,
        resource_dir: Option<PathBuf>,
        logger: Box<dyn Logger>,
        logging_on: bool,
    ) -> Host {
        // Errors are always reported (the host needs them most); debug categories follow
        // loggingOn.
        let mut categories = [logging_on; table::LOG_CATEGORIES.len()];
        categories[Category::StatusError as usize] = true;
        Host {
            name,
            resource_dir,
            logger,
            categories,
            version: Version::Fmi2,
            step_options: StepOptions::default(),
            start_values: Vec::new(),
        }
    }

    /// Reads the archive's start values from the resources (none without the file);
    /// a message for the log, empty when there are none.
    pub fn read_start_values(&mut self) -> Result<String, String> {
        self.start_values = start_values::read(self.resource_dir.as_deref())?;
        Ok(match self.start_values.len() {
            0 => String::new(),
            n => format!("; {n} start values from {}", start_values::FILE),
        })
    }

    /// An FMI 3.0 host (`step_options`: Co-Simulation's, else the default).
    pub fn fmi3(mut self, step_options: StepOptions) -> Host {
        self.version = Version::Fmi3;
        self.step_options = step_options;
        self
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        if self.categories[category as usize] {
            let name = table::LOG_CATEGORIES[category as usize];
            self.logger.log(&self.name, status, name, message);
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::StatusError, message);
    }

    /// A call's trace line, formatted only when the category is on: a master steps
    /// millions of times with logging off.
    #[inline(always)]
    pub fn trace(&self, message: std::fmt::Arguments) {
        if self.categories[Category::All as usize] {
            self.trace_now(message);
        }
    }

    #[cold]
    fn trace_now(&self, message: std::fmt::Arguments) {
        self.log(Status::Ok, Category::All, &message.to_string());
    }

    /// Turns the named categories (none: all) on or off; an unknown or missing (None)
    /// name changes nothing.
    pub fn set_debug_logging(&mut self, on: bool, names: &[Option<&str>]) -> Result<(), String> {
        let mut indices = Vec::with_capacity(names.len());
        for &name in names {
            let name = name.ok_or("a category name is NULL")?;
            match table::LOG_CATEGORIES.iter().position(|c| *c == name) {
                Some(i) => indices.push(i),
                None => {
                    let known = table::LOG_CATEGORIES.join(", ");
                    return Err(format!("unknown log category {name:?} (known: {known})"));
                }
            }
        }
        if indices.is_empty() {
            self.categories = [on; table::LOG_CATEGORIES.len()];
        }
        for i in indices {
            self.categories[i] = on;
        }
        Ok(())
    }
}

/// Everything a saved FMU state holds: a get is a clone, a set puts the clone back, and
/// fmi2Reset is `Run::default()`.
#[derive(Clone)]
pub struct Run {
    /// The interface of the instance (kept by fmi2Reset; a saved state goes back only
    /// into an instance of the same interface).
    pub(super) interface: Interface,
    pub(super) state: ModelState,
    pub(super) setup: Setup,
    pub(super) start_time: f64,
    /// Input derivatives given since the last step (N m/s), applied to the next step.
    pub(super) rates: Torques,
    /// Built from `setup` at the first read in initialization mode, or at
    /// fmi2ExitInitializationMode; dropped whenever the setup changes before that.
    pub(super) simulation: Option<Simulation>,
    /// F_st at the motor torque the simulation was built with.
    pub(super) static_force: f64,
    pub(super) last_successful_time: f64,
    /// Set when a step was discarded: the FMU cannot continue from there.
    pub(super) terminated: bool,
    /// The values of this state, computed at the first read after a change.
    pub(super) cache: Cache,
    /// The references the last read checked (not part of the state: only a shortcut).
    pub(super) checked: CheckedReferences,
    /// Model Exchange, once initialized: the importer's time, states and inputs, the
    /// contact modes and the indicator signs of the last event (docs/fmi.md, "Model
    /// Exchange"). None in Co-Simulation.
    pub(super) me: Option<Me>,
}

impl Default for Run {
    /// Just instantiated, with the start values.
    fn default() -> Run {
        Run {
            interface: Interface::CoSimulation,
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
            cache: Cache::default(),
            checked: CheckedReferences::default(),
            me: None,
        }
    }
}

impl Run {
    pub fn state(&self) -> ModelState {
        self.state
    }

    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    pub fn terminated(&self) -> bool {
        self.terminated
    }

    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// Just instantiated for `interface`, with the start values.
    pub fn new(interface: Interface) -> Run {
        Run {
            interface,
            ..Run::default()
        }
    }

    /// The simulation, built from the setup if there is none yet.
    pub(super) fn simulation(&mut self) -> Result<&mut Simulation, String> {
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

    /// The setup changed: the simulation built from it (if not initialized yet) and
    /// every cached value are stale.
    pub(super) fn setup_changed(&mut self) {
        self.simulation = None;
        self.cache = Cache::default();
    }

    /// The simulation's time, states or inputs changed: its cached values are stale.
    pub(super) fn simulation_changed(&mut self) {
        self.cache.forget_simulation();
    }
}

pub struct Instance {
    pub host: Host,
    pub run: Run,
}

impl Instance {
    /// A Co-Simulation instance.
    pub fn new(host: Host) -> Instance {
        Instance::for_interface(host, Interface::CoSimulation)
    }

    pub fn for_interface(host: Host, interface: Interface) -> Instance {
        Instance {
            host,
            run: Run::new(interface),
        }
    }

    /// A new instance with the archive's start values (`Host::start_values`) set over
    /// the built-in ones; an unknown name or a value the variable refuses is an error.
    pub fn starting(host: Host, interface: Interface) -> Result<Instance, String> {
        let mut instance = Instance::for_interface(host, interface);
        instance.apply_start_values()?;
        Ok(instance)
    }

    fn apply_start_values(&mut self) -> Result<(), String> {
        let file = start_values::FILE;
        for (name, value) in &self.host.start_values {
            let v = (table::VARIABLES.iter().find(|v| v.name == name))
                .ok_or_else(|| format!("{file}: {name} is no variable of this FMU"))?;
            let version = self.host.version;
            (self
                .run
                .set(version, Family::Real, &[v.vr], &[*value], Value::Real))
            .map_err(|e| format!("{file}: {e}"))?;
        }
        Ok(())
    }

    /// fmi2Reset: back to the just-instantiated state with the start values (the
    /// archive's, checked at instantiation); the host (name, logger, logging categories)
    /// and the interface stay.
    pub fn reset(&mut self) {
        self.run = Run::new(self.run.interface);
        let _ = self.apply_start_values();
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
