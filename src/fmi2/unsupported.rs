//! The functions this Co-Simulation FMU exports but does not support: those of Model
//! Exchange and the directional derivatives. Each answers fmi2Error with a message.

use super::guard::refused;
use crate::fmi::ANY_BUT_FATAL;
use fmi_sys::fmi2::*;

unsafe fn model_exchange_only(c: fmi2Component, function: &'static str) -> fmi2Status {
    let message = "Model Exchange only; this FMU is Co-Simulation";
    unsafe { refused(c, function, ANY_BUT_FATAL, message) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    let message = "not provided (providesDirectionalDerivative = false)";
    unsafe { refused(c, "fmi2GetDirectionalDerivative", ANY_BUT_FATAL, message) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2EnterEventMode") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    _event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2NewDiscreteStates") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2EnterContinuousTimeMode") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    _enter_event_mode: *mut fmi2Boolean,
    _terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2CompletedIntegratorStep") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2SetTime") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    _x: *const fmi2Real,
    _nx: usize,
) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2SetContinuousStates") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    _derivatives: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2GetDerivatives") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _event_indicators: *mut fmi2Real,
    _ni: usize,
) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2GetEventIndicators") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    _x: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2GetContinuousStates") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x_nominal: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    unsafe { model_exchange_only(c, "fmi2GetNominalsOfContinuousStates") }
}
