//! Instantiation, the initialization sequence, termination, reset and logging control.

use super::guard::{self, refuse, with_instance, ANY_BUT_FATAL, INIT, SETUP, TERMINATE};
use super::instance::{Category, Instance, ModelState};
use super::table;
use fmi_sys::fmi2::*;
use std::ffi::{CStr, CString};
use std::path::PathBuf;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const std::os::raw::c_char {
    c"default".as_ptr()
}

#[no_mangle]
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

/// Logs through the host's callbacks before an instance exists.
unsafe fn log_instantiation_error(
    functions: &fmi2CallbackFunctions,
    name: fmi2String,
    message: &str,
) {
    if let Some(logger) = functions.logger {
        let message = CString::new(message.replace('\0', " ")).expect("no NUL left");
        let name = if name.is_null() { c"".as_ptr() } else { name };
        unsafe {
            logger(
                functions.componentEnvironment,
                name,
                fmi2Status_fmi2Error,
                c"logStatusError".as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        };
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    let functions = unsafe { &*functions };
    let fail = |message: &str| {
        unsafe { log_instantiation_error(functions, instance_name, message) };
        std::ptr::null_mut()
    };
    let result = guard::catch(|| {
        if instance_name.is_null() {
            return Err("fmi2Instantiate: instanceName is NULL".to_owned());
        }
        let name = unsafe { CStr::from_ptr(instance_name) }.to_owned();
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return Err(format!(
                "fmi2Instantiate: {} is a Co-Simulation FMU only (fmuType {fmu_type} asked)",
                table::MODEL_IDENTIFIER
            ));
        }
        if fmu_guid.is_null() {
            return Err("fmi2Instantiate: fmuGUID is NULL".to_owned());
        }
        let guid = unsafe { CStr::from_ptr(fmu_guid) }.to_string_lossy();
        if guid != table::GUID {
            return Err(format!(
                "fmi2Instantiate: GUID {guid} does not match this binary's {}",
                table::GUID
            ));
        }
        let resource = if fmu_resource_location.is_null() {
            Err("no resource location given".to_owned())
        } else {
            parse_file_uri(&unsafe { CStr::from_ptr(fmu_resource_location) }.to_string_lossy())
        };
        let instance = Instance::new(
            name,
            resource.as_ref().ok().cloned(),
            functions.logger,
            functions.componentEnvironment,
            logging_on != 0,
        );
        let note = match (&resource, &instance.resource_dir) {
            (Err(message), _) => message.clone(),
            (Ok(_), Some(dir)) => format!("resources in {}", dir.display()),
            (Ok(_), None) => String::new(),
        };
        instance.log(
            fmi2Status_fmi2OK,
            Category::All,
            &format!("fmi2Instantiate: {note}"),
        );
        Ok(Box::new(instance))
    });
    match result {
        Ok(Ok(instance)) => Box::into_raw(instance) as fmi2Component,
        Ok(Err(message)) => fail(&message),
        Err(panic) => fail(&format!("fmi2Instantiate: internal error: {panic}")),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // Dropping runs no model code; a panic here could only come from the allocator.
    let _ = guard::catch(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            let Some(names) = guard::slice(categories, n_categories) else {
                return refuse(instance, F, "categories is NULL");
            };
            let on = logging_on != 0;
            let mut indices = Vec::with_capacity(names.len());
            for &name in names {
                if name.is_null() {
                    return refuse(instance, F, "a category name is NULL");
                }
                let name = CStr::from_ptr(name).to_string_lossy();
                match table::LOG_CATEGORIES.iter().position(|c| *c == name) {
                    Some(i) => indices.push(i),
                    None => {
                        let known = table::LOG_CATEGORIES.join(", ");
                        let message = format!("unknown log category {name:?} (known: {known})");
                        return refuse(instance, F, &message);
                    }
                }
            }
            if indices.is_empty() {
                instance.categories = [on; 4];
            } else {
                for i in indices {
                    instance.categories[i] = on;
                }
            }
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    unsafe {
        with_instance(c, F, SETUP, |instance| {
            if !start_time.is_finite() {
                return refuse(
                    instance,
                    F,
                    &format!("startTime = {start_time} is not finite"),
                );
            }
            if stop_time_defined != 0 && !(stop_time >= start_time) {
                let message = format!("stopTime = {stop_time} is before startTime {start_time}");
                return refuse(instance, F, &message);
            }
            if tolerance_defined != 0 {
                if !(tolerance > 0.0 && tolerance <= 0.1) {
                    let message = format!("tolerance = {tolerance}: it must be in (0, 0.1]");
                    return refuse(instance, F, &message);
                }
                // The importer's tolerance is the solver's relative tolerance; a later
                // fmi2SetReal of solver.rtol overrides it.
                instance.setup.options.rtol = tolerance;
            }
            instance.start_time = start_time;
            instance.last_successful_time = start_time;
            instance.simulation = None;
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2EnterInitializationMode", SETUP, |instance| {
            instance.state = ModelState::InitializationMode;
            fmi2Status_fmi2OK
        })
    }
}

/// Builds the simulation (parameters validated, initial state); a parameter that breaks
/// a rule is reported with its name and the rule, and the instance goes to `error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    unsafe {
        with_instance(c, F, INIT, |instance| {
            let rates = instance.rates;
            let result = instance.simulation().and_then(|simulation| {
                simulation
                    .set_torque_rates(rates)
                    .map_err(|e| e.to_string())
            });
            match result {
                Ok(()) => {
                    instance.last_successful_time = instance.start_time;
                    instance.state = ModelState::StepComplete;
                    fmi2Status_fmi2OK
                }
                Err(message) => {
                    instance.state = ModelState::Error;
                    refuse(instance, F, &message)
                }
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2Terminate", TERMINATE, |instance| {
            instance.state = ModelState::Terminated;
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2Reset", ANY_BUT_FATAL, |instance| {
            instance.reset();
            fmi2Status_fmi2OK
        })
    }
}
