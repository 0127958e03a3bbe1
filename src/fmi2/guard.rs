//! What every FMI 2.0 export shares: the status translation, the checked instance behind
//! a component (`with_instance` of the core, with its answer as an fmi2Status) and the
//! logger callbacks as the core calls them.

use crate::fmi::{self, refuse, Run, Status};
use fmi_sys::fmi2::*;

pub fn status(s: Status) -> fmi2Status {
    match s {
        Status::Ok => fmi2Status_fmi2OK,
        Status::Warning => fmi2Status_fmi2Warning,
        Status::Discard => fmi2Status_fmi2Discard,
        Status::Error => fmi2Status_fmi2Error,
        Status::Fatal => fmi2Status_fmi2Fatal,
    }
}

fmi::version_wrappers!(fmi2Component, fmi2Status);

/// A Co-Simulation status query: `kind` must be `provided` (named `name`); `read` takes
/// the answer from the run.
///
/// # Safety
/// As `with_instance`; a non-NULL `value` is writable.
pub unsafe fn status_query<T>(
    c: fmi2Component,
    function: &str,
    (kind, provided, name): (fmi2StatusKind, fmi2StatusKind, &str),
    value: *mut T,
    read: impl FnOnce(&Run) -> T,
) -> fmi2Status {
    unsafe {
        with_instance(c, function, fmi::STATUS, |instance| {
            if kind != provided {
                let message = format!("status kind {kind}: only {name}");
                return refuse(instance, function, &message);
            }
            if value.is_null() {
                return refuse(instance, function, "value is NULL");
            }
            *value = read(&instance.run);
            Status::Ok
        })
    }
}

/// fmi2CallbackFunctions' logger and componentEnvironment.
pub type Logger = fmi::HostLogger<LogFunction>;

/// fmi2CallbackLogger's function.
type LogFunction = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

impl fmi::LogCallback for LogFunction {
    unsafe fn send(self, environment: fmi2ComponentEnvironment, entry: fmi::LogEntry) {
        // The message goes as data behind "%s": a '%' in it is never a conversion.
        unsafe {
            self(
                environment,
                entry.instance_name.as_ptr(),
                status(entry.status),
                entry.category.as_ptr(),
                c"%s".as_ptr(),
                entry.message.as_ptr(),
            )
        };
    }
}
