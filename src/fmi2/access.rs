//! fmi2Get/fmi2Set of Real, Integer, Boolean and String values: the arrays checked and
//! translated, the values read from and written through the core.

use super::guard::{with_instance, with_instance_hot};
use crate::fmi::{self, refuse, Cache, Family, Value, GET_VALUES, SET_VALUES};
use fmi_sys::fmi2::*;

/// One fmi2GetXxx: the arrays checked, then the core reads (all or nothing).
unsafe fn get<T>(
    c: fmi2Component,
    function: &'static str,
    family: Family,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut T,
    pick: impl Fn(&Cache, usize) -> T,
) -> fmi2Status {
    unsafe {
        with_instance_hot(c, function, GET_VALUES, |instance| {
            let (Some(vrs), Some(out)) = (fmi::slice(vr, nvr), fmi::slice_mut(out, nvr)) else {
                return refuse(instance, function, "NULL value reference or value array");
            };
            let result = instance.run.get(family, vrs, out, pick);
            fmi::answer(instance, function, result)
        })
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    let pick = |cache: &Cache, slot: usize| cache.real_at(slot);
    unsafe { get(c, "fmi2GetReal", Family::Real, vr, nvr, value, pick) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let pick = |cache: &Cache, slot: usize| cache.integer_at(slot);
    unsafe { get(c, "fmi2GetInteger", Family::Integer, vr, nvr, value, pick) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let pick = |cache: &Cache, slot: usize| cache.boolean_at(slot) as fmi2Boolean;
    unsafe { get(c, "fmi2GetBoolean", Family::Boolean, vr, nvr, value, pick) }
}

/// No variable is a String: every reference is refused before `pick` is reached.
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let pick = |_: &Cache, _: usize| -> fmi2String { std::ptr::null() };
    unsafe { get(c, "fmi2GetString", Family::String, vr, nvr, value, pick) }
}

/// One fmi2SetXxx: the arrays checked, then the core sets (all checked before any).
unsafe fn set<T: Copy>(
    c: fmi2Component,
    function: &'static str,
    family: Family,
    vr: *const fmi2ValueReference,
    nvr: usize,
    values: *const T,
    convert: fn(T) -> Value,
) -> fmi2Status {
    unsafe {
        with_instance_hot(c, function, SET_VALUES, |instance| {
            let (Some(vrs), Some(values)) = (fmi::slice(vr, nvr), fmi::slice(values, nvr)) else {
                return refuse(instance, function, "NULL value reference or value array");
            };
            let result = instance
                .run
                .set(instance.host.version, family, vrs, values, convert);
            fmi::answer(instance, function, result)
        })
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { set(c, "fmi2SetReal", Family::Real, vr, nvr, value, Value::Real) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    let convert = |i: fmi2Integer| Value::Integer(i64::from(i));
    unsafe {
        set(
            c,
            "fmi2SetInteger",
            Family::Integer,
            vr,
            nvr,
            value,
            convert,
        )
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    let convert = |b: fmi2Boolean| Value::Boolean(b != 0);
    unsafe {
        set(
            c,
            "fmi2SetBoolean",
            Family::Boolean,
            vr,
            nvr,
            value,
            convert,
        )
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    unsafe {
        with_instance(c, F, SET_VALUES, |instance| {
            let (Some(vrs), Some(_)) = (fmi::slice(vr, nvr), fmi::slice(value, nvr)) else {
                return refuse(instance, F, "NULL value reference or value array");
            };
            fmi::answer(instance, F, fmi::refuse_strings(vrs))
        })
    }
}
