//! The host side of the harness: callbacks whose logger records every message the FMU
//! sends, so that the harness can check each error reached the logger.

use fmi_sys::fmi2 as h;
use std::os::raw::c_char;
use std::sync::Mutex;

#[derive(Clone, Debug, PartialEq)]
pub struct Logged {
    pub instance: String,
    pub status: h::fmi2Status,
    pub category: String,
    pub format: String,
    pub message: String,
}

pub struct Host {
    log: Mutex<Vec<Logged>>,
}

/// The FMU logs as `logger(env, name, status, category, "%s", message)`: with one pointer
/// after the format, the C calling convention of x86-64 and AArch64 Linux passes it as the
/// sixth argument, which is how a non-variadic Rust function reads it (stable Rust cannot
/// define a variadic one).
unsafe extern "C" fn record(
    environment: h::fmi2ComponentEnvironment,
    instance: h::fmi2String,
    status: h::fmi2Status,
    category: h::fmi2String,
    format: h::fmi2String,
    argument: *const c_char,
) {
    let [instance, category, format, message] =
        unsafe { super::logger::log_texts(instance, category, format, argument) };
    let host = unsafe { &*(environment as *const Host) };
    host.log.lock().unwrap().push(Logged {
        instance,
        status,
        category,
        format,
        message,
    });
}

type Recorder = unsafe extern "C" fn(
    h::fmi2ComponentEnvironment,
    h::fmi2String,
    h::fmi2Status,
    h::fmi2String,
    h::fmi2String,
    *const c_char,
);
type Variadic = unsafe extern "C" fn(
    h::fmi2ComponentEnvironment,
    h::fmi2String,
    h::fmi2Status,
    h::fmi2String,
    h::fmi2String,
    ...
);

impl Host {
    pub fn new() -> Box<Host> {
        Box::new(Host {
            log: Mutex::new(Vec::new()),
        })
    }

    /// Callbacks that log into this host (`with_logger` false: a NULL logger).
    pub fn callbacks(&self, with_logger: bool) -> h::fmi2CallbackFunctions {
        let logger = with_logger
            .then(|| unsafe { std::mem::transmute::<Recorder, Variadic>(record as Recorder) });
        h::fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: self as *const Host as *mut std::ffi::c_void,
        }
    }

    pub fn take(&self) -> Vec<Logged> {
        std::mem::take(&mut *self.log.lock().unwrap())
    }
}
