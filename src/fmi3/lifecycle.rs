//! Instantiation (Model Exchange and Co-Simulation), the initialization sequence, event
//! and step modes, termination, reset and logging control.

use super::guard::{status, with_instance, with_result, Instance3, Logger};
use crate::fmi::{self, table, Category, Host, Instance, Interface, Status};
use crate::fmi::{StepOptions, ANY_BUT_FATAL, ENTER_EVENT, EVENT, INIT, SETUP, TERMINATE};
use fmi::Logger as _;
use fmi_sys::fmi3::*;
use std::ffi::CStr;
use std::path::PathBuf;

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3GetVersion() -> *const std::os::raw::c_char {
    c"3.0".as_ptr()
}

/// What an instantiate function was given, checked into an instance or why not.
struct Request {
    name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    interface: Interface,
    step_options: StepOptions,
    logger: Logger,
    intermediate_update: fmi3IntermediateUpdateCallback,
}

impl Request {
    /// What every instantiation is given (the instance's name, the instantiation token,
    /// the resource path; logging, the logger); the rest as for Model Exchange.
    fn new(names: (fmi3String, fmi3String, fmi3String), logging_on: bool, logger: Logger) -> Self {
        let (name, token, resource_path) = names;
        Request {
            name,
            token,
            resource_path,
            logging_on,
            interface: Interface::ModelExchange,
            step_options: StepOptions::default(),
            logger,
            intermediate_update: None,
        }
    }
}

/// The instance of `r`, or NULL with the reason sent to the host's logger.
///
/// # Safety
/// The strings of `r` are NULL or NUL-terminated.
unsafe fn instantiate(function: &str, r: Request) -> fmi3Instance {
    let result = fmi::catch(|| {
        if r.name.is_null() {
            return Err(format!("{function}: instanceName is NULL"));
        }
        let name = unsafe { CStr::from_ptr(r.name) }.to_owned();
        if r.token.is_null() {
            return Err(format!("{function}: instantiationToken is NULL"));
        }
        let token = unsafe { CStr::from_ptr(r.token) }.to_string_lossy();
        if token != table::INSTANTIATION_TOKEN {
            return Err(format!(
                "{function}: instantiationToken {token} does not match this binary's {}",
                table::INSTANTIATION_TOKEN
            ));
        }
        // FMI 3.0 gives the resource folder as a native path, not a URI; NULL when the
        // FMU has none or the importer did not extract it.
        let resource_dir = (!r.resource_path.is_null()).then(|| {
            let path = unsafe { CStr::from_ptr(r.resource_path) };
            PathBuf::from(path.to_string_lossy().into_owned())
        });
        let logger = Box::new(r.logger);
        let mut host = Host::new(name, resource_dir, logger, r.logging_on).fmi3(r.step_options);
        let starts = host
            .read_start_values()
            .map_err(|e| format!("{function}: {e}"))?;
        let note = match &host.resource_dir {
            Some(dir) => format!("resources in {}{starts}", dir.display()),
            None => "no resource path given".to_owned(),
        };
        let interface = r.interface.name();
        host.log(
            Status::Ok,
            Category::All,
            &format!("{function} ({interface}): {note}"),
        );
        Ok(Box::new(Instance3 {
            core: Instance::starting(host, r.interface).map_err(|e| format!("{function}: {e}"))?,
            intermediate_update: r.intermediate_update,
            environment: r.logger.environment,
        }))
    });
    let fail = |message: &str| {
        let name = match r.name.is_null() {
            true => c"",
            false => unsafe { CStr::from_ptr(r.name) },
        };
        r.logger
            .log(name, Status::Error, table::LOG_CATEGORIES[0], message);
        std::ptr::null_mut()
    };
    match result {
        Ok(Ok(instance)) => Box::into_raw(instance) as fmi3Instance,
        Ok(Err(message)) => fail(&message),
        Err(panic) => fail(&format!("{function}: internal error: {panic}")),
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let names = (instance_name, instantiation_token, resource_path);
    let logger = Logger::new(log_message, instance_environment);
    let r = Request::new(names, logging_on, logger);
    unsafe { instantiate("fmi3InstantiateModelExchange", r) }
}

/// `requiredIntermediateVariables` are accepted: every variable may be read inside the
/// intermediate-update callback.
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let names = (instance_name, instantiation_token, resource_path);
    let logger = Logger::new(log_message, instance_environment);
    let r = Request::new(names, logging_on, logger);
    let request = Request {
        interface: Interface::CoSimulation,
        step_options: StepOptions {
            event_mode_used,
            early_return_allowed,
        },
        intermediate_update,
        ..r
    };
    unsafe { instantiate("fmi3InstantiateCoSimulation", request) }
}

/// Scheduled Execution is not provided (no `<ScheduledExecution>` in the description).
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let logger = Logger::new(log_message, instance_environment);
    let name = match instance_name.is_null() {
        true => c"",
        false => unsafe { CStr::from_ptr(instance_name) },
    };
    let message = "fmi3InstantiateScheduledExecution: this FMU provides Model Exchange and \
                   Co-Simulation only";
    let _ = fmi::catch(|| logger.log(name, Status::Error, table::LOG_CATEGORIES[0], message));
    std::ptr::null_mut()
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
    if c.is_null() {
        return;
    }
    // An FMI 2.0 instance (a broken importer) is freed as what it is.
    if unsafe { (*(c as *const Instance)).host.version } == fmi::Version::Fmi2 {
        return unsafe { crate::fmi2::fmi2FreeInstance(c) };
    }
    // Dropping runs no model code; a panic here could only come from the allocator.
    let _ = fmi::catch(|| drop(unsafe { Box::from_raw(c as *mut Instance3) }));
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    let (f, names) = ("fmi3SetDebugLogging", (categories, n_categories));
    status(unsafe { fmi::common_calls::set_debug_logging(c, f, logging_on, names) })
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    let f = "fmi3EnterInitializationMode";
    unsafe {
        with_result(c, f, SETUP, |instance| {
            let tolerance = tolerance_defined.then_some(tolerance);
            let stop_time = stop_time_defined.then_some(stop_time);
            let run = &mut instance.run;
            run.setup_experiment(tolerance, start_time, stop_time)?;
            run.enter_initialization();
            Ok(())
        })
    }
}

fmi::instance_calls! { fmi3Instance => fmi3Status;
    /// Builds the simulation; Co-Simulation with event mode used starts in eventMode, else
    /// in stepMode; Model Exchange in eventMode.
    fmi3ExitInitializationMode(INIT) => with_instance(|instance| {
        let event_mode = instance.host.step_options.event_mode_used;
        let result = instance.run.exit_initialization_into(event_mode);
        fmi::answer_initialization(instance, "fmi3ExitInitializationMode", result)
    });
    fmi3EnterEventMode(ENTER_EVENT) => with_result(|instance| {
        let event_mode_used = instance.host.step_options.event_mode_used;
        instance.run.enter_event_mode_3(event_mode_used)
    });
    fmi3EnterStepMode(EVENT) => with_instance(|instance| {
        instance.run.enter_step_mode();
        Status::Ok
    });
    fmi3Terminate(TERMINATE) => with_instance(|instance| {
        instance.run.terminate();
        Status::Ok
    });
    fmi3Reset(ANY_BUT_FATAL) => with_instance(|instance| {
        instance.reset();
        Status::Ok
    });
}
