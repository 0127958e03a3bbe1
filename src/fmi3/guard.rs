//! What every FMI 3.0 export shares: the instance behind an `fmi3Instance` (the core's
//! `Instance` with the callbacks that only FMI 3.0 has), the status translation, the
//! checked call (`with_instance` of the core) and the logger callback as the core calls it.

use crate::fmi::{self, refuse, Instance, Status};
use fmi_sys::fmi3::*;

/// An FMI 3.0 instance: the core's `Instance` first (`#[repr(C)]`, so the core's
/// `with_instance` finds it at the same address) and the intermediate-update callback.
/// The callback is read out by value before it is called, never through a borrow of the
/// instance: the master calls the instance back from inside it.
#[repr(C)]
pub struct Instance3 {
    pub core: Instance,
    pub intermediate_update: fmi3IntermediateUpdateCallback,
    pub environment: fmi3InstanceEnvironment,
}

pub fn status(s: Status) -> fmi3Status {
    match s {
        Status::Ok => fmi3Status_fmi3OK,
        Status::Warning => fmi3Status_fmi3Warning,
        Status::Discard => fmi3Status_fmi3Discard,
        Status::Error => fmi3Status_fmi3Error,
        Status::Fatal => fmi3Status_fmi3Fatal,
    }
}

fmi::version_wrappers!(fmi3Instance, fmi3Status);

/// `*out = value` for a non-NULL `out`; NULL is refused naming `name`.
///
/// # Safety
/// A non-NULL `out` is writable.
pub unsafe fn write<T>(
    instance: &Instance,
    function: &str,
    (out, name): (*mut T, &str),
    value: T,
) -> Status {
    if out.is_null() {
        return refuse(instance, function, &format!("{name} is NULL"));
    }
    unsafe { *out = value };
    Status::Ok
}

/// fmi3LogMessageCallback and the instance environment it is called with.
pub type Logger = fmi::HostLogger<LogFunction>;

/// fmi3LogMessageCallback's function.
type LogFunction =
    unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

impl fmi::LogCallback for LogFunction {
    /// FMI 3.0 passes the message as a plain string (no format string) and no name.
    unsafe fn send(self, environment: fmi3InstanceEnvironment, entry: fmi::LogEntry) {
        let (category, message) = (entry.category.as_ptr(), entry.message.as_ptr());
        unsafe { self(environment, status(entry.status), category, message) };
    }
}
