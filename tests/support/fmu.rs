//! What the tests of the packaged FMU share: the import, value references by name, an
//! instance driven through the `fmi` crate, and a raw binding with a capturing logger for
//! the calls the `fmi` crate would not let a test make.
#![allow(dead_code)]

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};
use fmi_sys::fmi2 as raw;
use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::sync::Mutex;

#[path = "logger.rs"]
mod logger;
use logger::log_texts;

pub const FMU: &str = env!("DHG_FMU_PATH");

pub fn import() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(FMU)
        .unwrap_or_else(|e| panic!("cannot import {FMU}: {e} (built without DHG_SKIP_FMU?)"))
}

pub fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable {name}"))
        .value_reference
}

/// An initialized Co-Simulation instance with `reals` set in initialization mode.
pub fn initialized(import: &Fmi2Import, name: &str, reals: &[(&str, f64)]) -> InstanceCS {
    let mut instance = import
        .instantiate_cs(name, false, false)
        .expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None)
        .expect("enter initialization");
    for (var, value) in reals {
        instance
            .set_real(&[vr(import, var)], &[*value])
            .expect("set_real");
    }
    FmiInstance::exit_initialization_mode(&mut instance).expect("exit initialization");
    instance
}

pub fn get(import: &Fmi2Import, instance: &mut InstanceCS, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(import, n)).collect();
    let mut values = vec![0.0; vrs.len()];
    instance.get_real(&vrs, &mut values).expect("get_real");
    values
}

/// Steps of `h` from `t`, `n` times; returns the time reached.
pub fn run(instance: &mut InstanceCS, t: f64, h: f64, n: usize) -> f64 {
    for i in 0..n {
        instance
            .do_step(t + i as f64 * h, h, true)
            .expect("do_step");
    }
    t + n as f64 * h
}

/// Every output of the model description, by name.
pub fn output_names(import: &Fmi2Import) -> Vec<String> {
    use fmi::fmi2::schema::{Causality, ScalarVariableElement};
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .filter(|v| matches!(v.elem, ScalarVariableElement::Real(_)))
        .map(|v| v.name.clone())
        .collect()
}

/// One captured logger call.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    pub environment: usize,
    pub instance: String,
    pub status: raw::fmi2Status,
    pub category: String,
    pub format: String,
    pub message: String,
}

/// The host side of a raw instance: its log, reached through componentEnvironment.
pub struct Host {
    pub log: Mutex<Vec<LogLine>>,
}

/// The FMU calls the logger as `logger(env, name, status, category, "%s", message)`. A
/// variadic function cannot be defined in stable Rust; with exactly one pointer argument
/// after the format the C calling convention of x86-64 and AArch64 Linux passes it as
/// this sixth parameter, which is what lets the test read it as data.
unsafe extern "C" fn capture(
    environment: raw::fmi2ComponentEnvironment,
    instance: raw::fmi2String,
    status: raw::fmi2Status,
    category: raw::fmi2String,
    format: raw::fmi2String,
    argument: *const c_char,
) {
    let [instance, category, format, message] =
        unsafe { log_texts(instance, category, format, argument) };
    let host = unsafe { &*(environment as *const Host) };
    host.log.lock().unwrap().push(LogLine {
        environment: environment as usize,
        instance,
        status,
        category,
        format,
        message,
    });
}

pub struct Raw {
    pub import: Fmi2Import,
    pub binding: raw::Fmi2Binding,
    pub host: Box<Host>,
    callbacks: Box<raw::fmi2CallbackFunctions>,
}

impl Raw {
    pub fn new() -> Raw {
        let import = import();
        let binding = import.binding("DoubleHelicalGear").expect("binding");
        let host = Box::new(Host {
            log: Mutex::new(Vec::new()),
        });
        let logger: raw::fmi2CallbackLogger = Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(
                    raw::fmi2ComponentEnvironment,
                    raw::fmi2String,
                    raw::fmi2Status,
                    raw::fmi2String,
                    raw::fmi2String,
                    *const c_char,
                ),
                unsafe extern "C" fn(
                    raw::fmi2ComponentEnvironment,
                    raw::fmi2String,
                    raw::fmi2Status,
                    raw::fmi2String,
                    raw::fmi2String,
                    ...
                ),
            >(capture)
        });
        let callbacks = Box::new(raw::fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*host as *const Host as *mut std::ffi::c_void,
        });
        Raw {
            import,
            binding,
            host,
            callbacks,
        }
    }

    pub fn guid(&self) -> CString {
        CString::new(self.import.model_description().guid.clone()).unwrap()
    }

    /// A raw Co-Simulation instance; NULL if the FMU refused.
    pub fn instantiate(&self, name: &str, guid: &CStr, logging_on: bool) -> raw::fmi2Component {
        self.instantiate_as(name, guid, logging_on, raw::fmi2Type_fmi2CoSimulation)
    }

    /// A raw instance of `fmu_type` (fmi2ModelExchange or fmi2CoSimulation).
    pub fn instantiate_as(
        &self,
        name: &str,
        guid: &CStr,
        logging_on: bool,
        fmu_type: raw::fmi2Type,
    ) -> raw::fmi2Component {
        let name = CString::new(name).unwrap();
        let resources = CString::new(self.import.canonical_resource_path_string()).unwrap();
        unsafe {
            self.binding.fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                resources.as_ptr(),
                &*self.callbacks,
                0,
                logging_on as raw::fmi2Boolean,
            )
        }
    }

    pub fn vr(&self, name: &str) -> u32 {
        vr(&self.import, name)
    }

    pub fn take_log(&self) -> Vec<LogLine> {
        std::mem::take(&mut *self.host.log.lock().unwrap())
    }

    pub fn environment(&self) -> usize {
        &*self.host as *const Host as usize
    }
}
