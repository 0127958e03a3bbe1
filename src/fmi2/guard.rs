//! What every FMI 2.0 export shares: the status translation, the checked instance behind
//! a component (`with_instance` of the core, with its answer as an fmi2Status) and the
//! logger callbacks as the core calls them.

use crate::fmi::{self, Allowed, Instance, Status};
use fmi_sys::fmi2::*;
use std::ffi::{CStr, CString};

pub fn status(s: Status) -> fmi2Status {
    match s {
        Status::Ok => fmi2Status_fmi2OK,
        Status::Warning => fmi2Status_fmi2Warning,
        Status::Discard => fmi2Status_fmi2Discard,
        Status::Error => fmi2Status_fmi2Error,
        Status::Fatal => fmi2Status_fmi2Fatal,
    }
}

/// The core's `with_instance` on an FMI 2.0 component.
///
/// # Safety
/// `c` is NULL or a component returned by fmi2Instantiate and not yet freed.
pub unsafe fn with_instance(
    c: fmi2Component,
    function: &str,
    allowed: Allowed,
    body: impl FnOnce(&mut Instance) -> Status,
) -> fmi2Status {
    status(unsafe { fmi::with_instance(c, function, allowed, body) })
}

/// fmi2CallbackFunctions' logger and componentEnvironment.
pub struct Logger {
    pub callback: fmi2CallbackLogger,
    pub environment: fmi2ComponentEnvironment,
}

impl fmi::Logger for Logger {
    fn log(&self, instance_name: &CStr, s: Status, category: &str, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let message = CString::new(message.replace('\0', " ")).expect("no NUL left");
        let category = CString::new(category).expect("no NUL");
        // The message goes as data behind "%s": a '%' in it is never a conversion.
        unsafe {
            callback(
                self.environment,
                instance_name.as_ptr(),
                status(s),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        };
    }
}
