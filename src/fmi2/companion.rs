//! The FMI 2.0 Co-Simulation functions of a companion FMU (docs/drivetrain.md,
//! "Companion FMUs"), generic over its `CompanionModel`: each checks its C arguments
//! (NULL, counts, fmi2Boolean) and calls the core `crate::fmi::companion` through
//! `with_guarded` (NULL instance, state machine, panics). `fmi2_companion_exports!`
//! (companion_exports.rs) exports them under their names for one model, in the
//! companion's own cdylib. Model Exchange, FMU states, input and output derivatives,
//! directional derivatives and cancelling are not provided: they answer fmi2Error.

use super::guard::status;
use super::lifecycle;
pub use super::lifecycle::InstantiateArgs;
use crate::fmi::companion::{CompanionInstance, CompanionModel};
use crate::fmi::{self, Interface, Status};
use crate::fmi::{ModelState, ANY_BUT_FATAL, GET_VALUES, INIT, SETUP, SET_VALUES, STATUS};
use crate::fmi::{STEPPING, TERMINATE};
use fmi_sys::fmi2::*;
use std::ffi::CStr;

type Instance<M> = CompanionInstance<M>;

unsafe fn with<M: CompanionModel>(
    c: fmi2Component,
    function: &str,
    allowed: fmi::Allowed,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    status(unsafe { fmi::with_guarded::<Instance<M>>(c, function, allowed, body) })
}

/// Logs `message` as `function`'s error and answers Error.
fn refuse_with<M>(instance: &Instance<M>, function: &str, message: &str) -> Status {
    instance.host.error(&format!("{function}: {message}"));
    Status::Error
}

pub unsafe fn instantiate<M: CompanionModel>(args: InstantiateArgs) -> fmi2Component {
    let interface_of = |fmu_type| match fmu_type == fmi2Type_fmi2CoSimulation {
        true => Ok(Interface::CoSimulation),
        false => Err(format!(
            "fmi2Instantiate: fmuType {fmu_type}: {} is Co-Simulation (1) only",
            M::MODEL_NAME
        )),
    };
    let make = |host, _| {
        Instance::<M>::starting(host).map(|i| Box::into_raw(Box::new(i)) as fmi2Component)
    };
    unsafe { lifecycle::instantiate(args, M::GUID, interface_of, make) }
}

pub unsafe fn free_instance<M: CompanionModel>(c: fmi2Component) {
    if !c.is_null() {
        let _ = fmi::catch(|| drop(unsafe { Box::from_raw(c as *mut Instance<M>) }));
    }
}

pub unsafe fn set_debug_logging<M: CompanionModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    unsafe {
        with::<M>(c, F, ANY_BUT_FATAL, |instance| {
            let Some(names) = fmi::slice(categories, n) else {
                return refuse_with(instance, F, "categories is NULL");
            };
            let names: Vec<_> = names
                .iter()
                .map(|&p| (!p.is_null()).then(|| CStr::from_ptr(p).to_str().unwrap_or("")))
                .collect();
            match instance.host.set_debug_logging(logging_on != 0, &names) {
                Ok(()) => Status::Ok,
                Err(message) => refuse_with(instance, F, &message),
            }
        })
    }
}

pub unsafe fn setup_experiment<M: CompanionModel>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    unsafe {
        with::<M>(c, F, SETUP, |instance| {
            let stop = (stop_time_defined != 0).then_some(stop_time);
            match instance.setup_experiment(start_time, stop) {
                Ok(()) => Status::Ok,
                Err(message) => refuse_with(instance, F, &message),
            }
        })
    }
}

pub unsafe fn enter_initialization_mode<M: CompanionModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2EnterInitializationMode", SETUP, |instance| {
            instance.state = ModelState::InitializationMode;
            Status::Ok
        })
    }
}

pub unsafe fn exit_initialization_mode<M: CompanionModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    unsafe {
        with::<M>(c, F, INIT, |instance| {
            match instance.exit_initialization() {
                Ok(()) => Status::Ok,
                Err(message) => refuse_with(instance, F, &message),
            }
        })
    }
}

pub unsafe fn terminate<M: CompanionModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2Terminate", TERMINATE, |instance| {
            instance.state = ModelState::Terminated;
            Status::Ok
        })
    }
}

pub unsafe fn reset<M: CompanionModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with::<M>(c, "fmi2Reset", ANY_BUT_FATAL, |instance| {
            instance.reset();
            Status::Ok
        })
    }
}

pub unsafe fn get_real<M: CompanionModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetReal";
    unsafe {
        with::<M>(c, F, GET_VALUES, |instance| {
            let (Some(vrs), Some(out)) = (fmi::slice(vr, n), fmi::slice_mut(value, n)) else {
                return refuse_with(instance, F, "vr or value is NULL");
            };
            match instance.get_real(vrs, out) {
                Ok(()) => Status::Ok,
                Err(message) => refuse_with(instance, F, &message),
            }
        })
    }
}

pub unsafe fn set_real<M: CompanionModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetReal";
    unsafe {
        with::<M>(c, F, SET_VALUES, |instance| {
            let (Some(vrs), Some(values)) = (fmi::slice(vr, n), fmi::slice(value, n)) else {
                return refuse_with(instance, F, "vr or value is NULL");
            };
            match instance.set_real(vrs, values) {
                Ok(()) => Status::Ok,
                Err(message) => refuse_with(instance, F, &message),
            }
        })
    }
}

/// Get or set of a type the companion has no variable of: no reference is valid (an
/// empty call succeeds). `allowed`: the mask of the get or set.
pub unsafe fn no_variables_of_type<M: CompanionModel>(
    c: fmi2Component,
    function: &'static str,
    allowed: fmi::Allowed,
    n: usize,
) -> fmi2Status {
    unsafe {
        with::<M>(c, function, allowed, |instance| match n {
            0 => Status::Ok,
            _ => {
                let message = format!("{} has Real variables only", M::MODEL_NAME);
                refuse_with(instance, function, &message)
            }
        })
    }
}

pub unsafe fn do_step<M: CompanionModel>(c: fmi2Component, t: fmi2Real, h: fmi2Real) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    unsafe {
        with::<M>(c, F, STEPPING, |instance| match instance.do_step(t, h) {
            Ok(()) => Status::Ok,
            Err((discarded, message)) => {
                if discarded {
                    instance.state = ModelState::StepFailed;
                    let message = format!("{F}: step discarded: {message}");
                    instance
                        .host
                        .log(Status::Discard, fmi::Category::StatusWarning, &message);
                    Status::Discard
                } else {
                    refuse_with(instance, F, &message)
                }
            }
        })
    }
}

/// A function the companion does not provide: fmi2Error with `message`.
pub unsafe fn not_provided<M: CompanionModel>(
    c: fmi2Component,
    function: &'static str,
    message: &'static str,
) -> fmi2Status {
    unsafe {
        with::<M>(c, function, ANY_BUT_FATAL, |i| {
            refuse_with(i, function, message)
        })
    }
}

/// fmi2GetRealStatus(fmi2LastSuccessfulTime), the one status query provided.
pub unsafe fn get_real_status<M: CompanionModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    unsafe {
        with::<M>(c, F, STATUS, |instance| {
            if kind != fmi2StatusKind_fmi2LastSuccessfulTime {
                return refuse_with(
                    instance,
                    F,
                    &format!("status kind {kind}: only fmi2LastSuccessfulTime"),
                );
            }
            if value.is_null() {
                return refuse_with(instance, F, "value is NULL");
            }
            *value = instance.time;
            Status::Ok
        })
    }
}
