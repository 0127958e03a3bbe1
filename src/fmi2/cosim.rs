//! fmi2DoStep, the input derivatives and the status queries of Co-Simulation.

use super::guard::{self, refuse, with_instance, SET_VALUES, STATUS, STEPPING};
use super::instance::{Category, Instance, ModelState};
use super::table::{self, Kind};
use super::values;
use crate::model::Torques;
use crate::simulation::{ContactEvent, SimError};
use fmi_sys::fmi2::*;

/// currentCommunicationPoint must equal the FMU's time to this fraction of the larger of
/// |time| and h: a master that sums its step sizes drifts by round-off (about n ulps
/// after n steps), far below it, while any real mismatch is far above.
pub const TIME_TOLERANCE: f64 = 1e-9;

fn log_event(instance: &Instance, event: &ContactEvent) {
    let helix = if event.helix == 0 { "left" } else { "right" };
    let (from, to) = (event.from.contact(), event.to.contact());
    let what = if to == 0 && from != 0 {
        "contact loss"
    } else if from == 0 && to != 0 {
        "impact"
    } else {
        "contact change"
    };
    instance.log(
        fmi2Status_fmi2OK,
        Category::Events,
        &format!(
            "t = {} s: {what} on the {helix} helix ({} -> {})",
            event.time,
            event.from, event.to
        ),
    );
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    let (t, h) = (current_communication_point, communication_step_size);
    unsafe {
        with_instance(c, F, STEPPING, |instance| {
            if !(h > 0.0 && h.is_finite()) {
                let message = format!("communicationStepSize = {h}: it must be positive");
                return refuse(instance, F, &message);
            }
            if !(t + h).is_finite() {
                let message = format!(
                    "currentCommunicationPoint + communicationStepSize = {t} + {h} is not finite"
                );
                return refuse(instance, F, &message);
            }
            let Some(now) = instance.simulation.as_ref().map(|s| s.time()) else {
                return refuse(instance, F, "no simulation (not initialized)");
            };
            if !((t - now).abs() <= TIME_TOLERANCE * now.abs().max(h)) {
                let message =
                    format!("currentCommunicationPoint = {t} does not match the FMU's time {now}");
                return refuse(instance, F, &message);
            }
            instance.trace(&format!("{F}(t = {t}, h = {h})"));
            let Some(simulation) = instance.simulation.as_mut() else {
                return refuse(instance, F, "no simulation (not initialized)");
            };
            // t matches the FMU's time only to the tolerance, so at large times t + h can
            // fall short of it (h below the resolution of t): the step then ends where the
            // FMU already is.
            let result = simulation.advance_to((t + h).max(now));
            instance.rates = Torques {
                motor: 0.0,
                load: 0.0,
            };
            match result {
                Ok(events) => {
                    instance.last_successful_time = (t + h).max(now);
                    for event in &events {
                        log_event(instance, event);
                    }
                    fmi2Status_fmi2OK
                }
                Err(SimError::Solver { last_time, message }) => {
                    instance.last_successful_time = last_time;
                    instance.terminated = true;
                    instance.state = ModelState::StepFailed;
                    let status = fmi2Status_fmi2Discard;
                    let message = format!(
                        "{F}: step from {t} s to {} s discarded at {last_time} s: {message}",
                        t + h
                    );
                    instance.log(status, Category::StatusWarning, &message);
                    status
                }
                Err(other) => {
                    instance.state = ModelState::Error;
                    refuse(instance, F, &other.to_string())
                }
            }
        })
    }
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

/// First-order derivatives of the torque inputs: the torques ramp linearly within the
/// next step (given before initialization: within the first step).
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
                guard::slice(vr, nvr),
                guard::slice(order, nvr),
                guard::slice(value, nvr),
            ) else {
                return refuse(instance, F, "NULL value reference, order or value array");
            };
            let mut rates = instance.rates;
            for ((&vr, &order), &rate) in vrs.iter().zip(orders).zip(values) {
                let input = match table::lookup(vr).map(|v| (v, v.kind)) {
                    Some((_, Kind::RealInput(input))) => input,
                    Some((v, _)) => {
                        let message = format!("{} (value reference {vr}) is no input", v.name);
                        return refuse(instance, F, &message);
                    }
                    None => return refuse(instance, F, &format!("unknown value reference {vr}")),
                };
                if order != 1 {
                    let message = format!("order {order}: only first derivatives are taken");
                    return refuse(instance, F, &message);
                }
                if !rate.is_finite() {
                    return refuse(instance, F, &format!("derivative {rate} is not finite"));
                }
                values::set_input(&mut rates, input, rate);
            }
            if let (Some(simulation), true) = (
                instance.simulation.as_mut(),
                instance.state.is_initialized(),
            ) {
                if let Err(e) = simulation.set_torque_rates(rates) {
                    return refuse(instance, F, &e.to_string());
                }
            }
            instance.rates = rates;
            fmi2Status_fmi2OK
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
        with_instance(c, F, guard::GET_VALUES, |instance| {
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
            *value = instance.last_successful_time;
            fmi2Status_fmi2OK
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
            *value = instance.terminated as fmi2Boolean;
            fmi2Status_fmi2OK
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
