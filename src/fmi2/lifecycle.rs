//! Instantiation, the initialization sequence, termination, reset and logging control.

use super::guard::{status, with_instance, with_result, Logger};
use crate::fmi::{self, table, Category, Host, Instance, Interface, Status};
use crate::fmi::{ANY_BUT_FATAL, INIT, SETUP, TERMINATE};
use fmi::Logger as _;
use fmi_sys::fmi2::*;
use std::ffi::CStr;
use std::path::PathBuf;

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const std::os::raw::c_char {
    c"default".as_ptr()
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetVersion() -> *const std::os::raw::c_char {
    c"2.0".as_ptr()
}

/// The directory of a `file:` URI in the running platform's path syntax (Unix:
/// `file:///dir`; Windows: `file:///C:/dir` or `file://server/share`), percent-encoded
/// bytes decoded, or why it is none (`crate::resource_uri`, docs/platforms.md).
pub fn parse_file_uri(uri: &str) -> Result<PathBuf, String> {
    let bytes =
        crate::resource_uri::file_uri_to_path_bytes(uri, crate::resource_uri::PathStyle::NATIVE)?;
    #[cfg(unix)]
    let path = <std::ffi::OsString as std::os::unix::ffi::OsStringExt>::from_vec(bytes);
    #[cfg(not(unix))]
    let path =
        String::from_utf8(bytes).map_err(|_| format!("resource location {uri:?} is not UTF-8"))?;
    Ok(PathBuf::from(path))
}

/// fmi2Instantiate's arguments, as the host gave them.
pub struct InstantiateArgs {
    pub instance_name: fmi2String,
    pub fmu_type: fmi2Type,
    pub fmu_guid: fmi2String,
    pub fmu_resource_location: fmi2String,
    pub functions: *const fmi2CallbackFunctions,
    pub logging_on: fmi2Boolean,
}

/// fmi2Instantiate for any model of this library (the gear, a companion FMU): the name,
/// the interface (`interface_of` the fmuType, or why not), the GUID against `guid`, the
/// resource location, the logger; `make` builds the instance from its `Host`. Before an
/// instance exists, errors go straight to the host's callback; NULL is returned then.
///
/// # Safety
/// The strings of `args` are NULL or NUL-terminated; `functions` NULL or valid.
pub unsafe fn instantiate(
    args: InstantiateArgs,
    guid: &str,
    interface_of: impl FnOnce(fmi2Type) -> Result<Interface, String>,
    make: impl FnOnce(Host, Interface) -> Result<fmi2Component, String>,
) -> fmi2Component {
    if args.functions.is_null() {
        return std::ptr::null_mut();
    }
    let functions = unsafe { &*args.functions };
    let logger = || Logger::new(functions.logger, functions.componentEnvironment);
    let result = fmi::catch(|| {
        if args.instance_name.is_null() {
            return Err("fmi2Instantiate: instanceName is NULL".to_owned());
        }
        let name = unsafe { CStr::from_ptr(args.instance_name) }.to_owned();
        let interface = interface_of(args.fmu_type)?;
        if args.fmu_guid.is_null() {
            return Err("fmi2Instantiate: fmuGUID is NULL".to_owned());
        }
        let given = unsafe { CStr::from_ptr(args.fmu_guid) }.to_string_lossy();
        if given != guid {
            return Err(format!(
                "fmi2Instantiate: GUID {given} does not match this binary's {guid}"
            ));
        }
        let location = args.fmu_resource_location;
        let resource = if location.is_null() {
            Err("no resource location given".to_owned())
        } else {
            parse_file_uri(&unsafe { CStr::from_ptr(location) }.to_string_lossy())
        };
        let mut host = Host::new(
            name,
            resource.as_ref().ok().cloned(),
            Box::new(logger()),
            args.logging_on != 0,
        );
        let starts = host
            .read_start_values()
            .map_err(|e| format!("fmi2Instantiate: {e}"))?;
        let note = match (&resource, &host.resource_dir) {
            (Err(message), _) => message.clone(),
            (Ok(_), Some(dir)) => format!("resources in {}{starts}", dir.display()),
            (Ok(_), None) => String::new(),
        };
        let message = format!("fmi2Instantiate ({}): {note}", interface.name());
        host.log(Status::Ok, Category::All, &message);
        make(host, interface).map_err(|e| format!("fmi2Instantiate: {e}"))
    });
    let fail = |message: &str| {
        let name = match args.instance_name.is_null() {
            true => c"",
            false => unsafe { CStr::from_ptr(args.instance_name) },
        };
        logger().log(name, Status::Error, table::LOG_CATEGORIES[0], message);
        std::ptr::null_mut()
    };
    match result {
        Ok(Ok(instance)) => instance,
        Ok(Err(message)) => fail(&message),
        Err(panic) => fail(&format!("fmi2Instantiate: internal error: {panic}")),
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let args = InstantiateArgs {
        instance_name,
        fmu_type,
        fmu_guid,
        fmu_resource_location,
        functions,
        logging_on,
    };
    let interface_of = |fmu_type| match fmu_type {
        t if t == fmi2Type_fmi2CoSimulation => Ok(Interface::CoSimulation),
        t if t == fmi2Type_fmi2ModelExchange => Ok(Interface::ModelExchange),
        _ => Err(format!(
            "fmi2Instantiate: fmuType {fmu_type} is neither fmi2ModelExchange (0) nor \
             fmi2CoSimulation (1)"
        )),
    };
    let make = |host, interface| {
        let instance = Instance::starting(host, interface)?;
        Ok(Box::into_raw(Box::new(instance)) as fmi2Component)
    };
    unsafe { instantiate(args, table::GUID, interface_of, make) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // An FMI 3.0 instance (a broken importer) is freed as what it is.
    if unsafe { (*(c as *const Instance)).host.version } == fmi::Version::Fmi3 {
        return unsafe { crate::fmi3::fmi3FreeInstance(c) };
    }
    // Dropping runs no model code; a panic here could only come from the allocator.
    let _ = fmi::catch(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let (f, names) = ("fmi2SetDebugLogging", (categories, n_categories));
    status(unsafe { fmi::common_calls::set_debug_logging(c, f, logging_on != 0, names) })
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        with_result(c, "fmi2SetupExperiment", SETUP, |instance| {
            let tolerance = (tolerance_defined != 0).then_some(tolerance);
            let stop_time = (stop_time_defined != 0).then_some(stop_time);
            instance
                .run
                .setup_experiment(tolerance, start_time, stop_time)
        })
    }
}

fmi::instance_calls! { fmi2Component => fmi2Status;
    fmi2EnterInitializationMode(SETUP) => with_instance(|instance| {
        instance.run.enter_initialization();
        Status::Ok
    });
    /// Builds the simulation; a parameter that breaks a rule is reported with its name and
    /// the rule, and the instance goes to `error`.
    fmi2ExitInitializationMode(INIT) => with_instance(|instance| {
        let result = instance.run.exit_initialization();
        fmi::answer_initialization(instance, "fmi2ExitInitializationMode", result)
    });
    fmi2Terminate(TERMINATE) => with_instance(|instance| {
        instance.run.terminate();
        Status::Ok
    });
    fmi2Reset(ANY_BUT_FATAL) => with_instance(|instance| {
        instance.reset();
        Status::Ok
    });
}
