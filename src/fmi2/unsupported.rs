//! The function this FMU exports but does not support: the directional derivatives
//! (docs/decisions.md, "Model Exchange"). It answers fmi2Error with a message.

use super::guard::with_instance;
use crate::fmi::{refuse, ANY_BUT_FATAL};
use fmi_sys::fmi2::*;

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
    const F: &str = "fmi2GetDirectionalDerivative";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            refuse(
                instance,
                F,
                "not provided (providesDirectionalDerivative = false)",
            )
        })
    }
}
