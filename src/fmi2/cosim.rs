//! fmi2DoStep, the input derivatives and the status queries of Co-Simulation.

use super::guard::{refused, status_query, with_instance, with_instance_hot};
use crate::fmi::{self, refuse, Run, OUTPUT_DERIVATIVES, SET_VALUES, STATUS, STEPPING};
use fmi_sys::fmi2::*;

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    let (t, h) = (current_communication_point, communication_step_size);
    unsafe { with_instance_hot(c, F, STEPPING, |instance| instance.do_step(F, t, h)) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    let message = "steps are synchronous (canRunAsynchronuously = false)";
    unsafe { refused(c, "fmi2CancelStep", STATUS, message) }
}

/// First-order derivatives of the torque inputs (docs/fmi.md, "State machine").
#[cfg_attr(feature = "gear-fmu", no_mangle)]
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

/// First derivatives of the Real outputs at the state reached (maxOutputDerivativeOrder
/// = 1; docs/fmi.md, "Output derivatives"): the values of fmi3GetOutputDerivatives.
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    unsafe {
        with_instance(c, F, OUTPUT_DERIVATIVES, |instance| {
            let (Some(vrs), Some(orders), Some(out)) = (
                fmi::slice(vr, nvr),
                fmi::slice(order, nvr),
                fmi::slice_mut(value, nvr),
            ) else {
                return refuse(instance, F, "NULL value reference, order or value array");
            };
            let result = instance.run.output_derivatives(vrs, orders, out, "Real");
            fmi::answer(instance, F, result)
        })
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    let message = "fmi2DoStepStatus is only for asynchronous steps, never taken";
    unsafe { refused(c, "fmi2GetStatus", STATUS, message) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let kind = (
        s,
        fmi2StatusKind_fmi2LastSuccessfulTime,
        "fmi2LastSuccessfulTime",
    );
    unsafe {
        status_query(
            c,
            "fmi2GetRealStatus",
            kind,
            value,
            Run::last_successful_time,
        )
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    let message = format!("status kind {s}: FMI 2.0 defines no Integer status");
    unsafe { refused(c, "fmi2GetIntegerStatus", STATUS, &message) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let kind = (s, fmi2StatusKind_fmi2Terminated, "fmi2Terminated");
    let read = |run: &Run| run.terminated() as fmi2Boolean;
    unsafe { status_query(c, "fmi2GetBooleanStatus", kind, value, read) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    let message = "fmi2PendingStatus is only for asynchronous steps, never taken";
    unsafe { refused(c, "fmi2GetStringStatus", STATUS, message) }
}
