//! fmi2DoStep, the input derivatives and the status queries of Co-Simulation.

use super::guard::with_instance;
use crate::fmi::{self, refuse, Status, GET_VALUES, SET_VALUES, STATUS, STEPPING};
use fmi_sys::fmi2::*;

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    let (t, h) = (current_communication_point, communication_step_size);
    unsafe { with_instance(c, F, STEPPING, |instance| instance.do_step(F, t, h)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    unsafe {
        with_instance(c, F, STATUS, |instance| {
            refuse(
                instance,
                F,
                "steps are synchronous (canRunAsynchronuously = false)",
            )
        })
    }
}

/// First-order derivatives of the torque inputs (docs/fmi.md, "State machine").
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    unsafe {
        with_instance(c, F, SET_VALUES, |instance| {
            let (Some(vrs), Some(orders), Some(values)) = (
                fmi::slice(vr, nvr),
                fmi::slice(order, nvr),
                fmi::slice(value, nvr),
            ) else {
                return refuse(instance, F, "NULL value reference, order or value array");
            };
            let result = instance.run.set_input_derivatives(vrs, orders, values);
            fmi::answer(instance, F, result)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    unsafe {
        with_instance(c, F, GET_VALUES, |instance| {
            refuse(instance, F, "not provided (maxOutputDerivativeOrder = 0)")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    unsafe {
        with_instance(c, F, STATUS, |instance| {
            refuse(
                instance,
                F,
                "fmi2DoStepStatus is only for asynchronous steps, never taken",
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    unsafe {
        with_instance(c, F, STATUS, |instance| {
            if s != fmi2StatusKind_fmi2LastSuccessfulTime {
                return refuse(
                    instance,
                    F,
                    &format!("status kind {s}: only fmi2LastSuccessfulTime"),
                );
            }
            if value.is_null() {
                return refuse(instance, F, "value is NULL");
            }
            *value = instance.run.last_successful_time();
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    unsafe {
        with_instance(c, F, STATUS, |instance| {
            refuse(
                instance,
                F,
                &format!("status kind {s}: FMI 2.0 defines no Integer status"),
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    unsafe {
        with_instance(c, F, STATUS, |instance| {
            if s != fmi2StatusKind_fmi2Terminated {
                return refuse(
                    instance,
                    F,
                    &format!("status kind {s}: only fmi2Terminated"),
                );
            }
            if value.is_null() {
                return refuse(instance, F, "value is NULL");
            }
            *value = instance.run.terminated() as fmi2Boolean;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    unsafe {
        with_instance(c, F, STATUS, |instance| {
            refuse(
                instance,
                F,
                "fmi2PendingStatus is only for asynchronous steps, never taken",
            )
        })
    }
}
