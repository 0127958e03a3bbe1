//! fmi3Get/fmi3Set of every FMI 3.0 type: Float64, Int32, Boolean and the Enumerations
//! (through Int64, as FMI 3.0 has it) are this FMU's variables; every other type has none,
//! so a reference to it is refused. The arrays are checked and translated, the values read
//! from and written through the core. Every variable is a scalar: nValues = nValueReferences.

use super::guard::with_instance_hot;
use crate::fmi::table::{self, Kind};
use crate::fmi::{self, refuse, Cache, Family, Value, GET_VALUES, SET_VALUES};
use fmi_sys::fmi3::*;

/// Which variables of the core's family an FMI 3.0 type reaches: Int32 the Integers,
/// Int64 the Enumerations (both are the core's Integer family).
#[derive(Clone, Copy)]
enum Type {
    Float64,
    Int32,
    Int64,
    Boolean,
}

impl Type {
    fn family(self) -> Family {
        match self {
            Type::Float64 => Family::Real,
            Type::Int32 | Type::Int64 => Family::Integer,
            Type::Boolean => Family::Boolean,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Type::Float64 => "Float64",
            Type::Int32 => "Int32",
            Type::Int64 => "Int64",
            Type::Boolean => "Boolean",
        }
    }

    /// A reference to a variable of another type is refused here, naming both types as
    /// FMI 3.0 does (an unknown reference is left to the core).
    fn check(self, vrs: &[u32]) -> Result<(), String> {
        for &vr in vrs {
            let Some(v) = table::lookup(vr) else { continue };
            let is = type_of(v.kind);
            let reached = match self {
                Type::Int64 => is == "Enumeration",
                _ => is == self.name(),
            };
            if !reached {
                // Int64 is this FMU's type of the Enumerations.
                let asked = match self {
                    Type::Int64 => "an Int64 (an Enumeration)".to_owned(),
                    _ => with_article(self.name()),
                };
                return Err(format!(
                    "value reference {vr} ({}) is {}, not {asked}",
                    v.name,
                    with_article(is),
                ));
            }
        }
        Ok(())
    }
}

/// A variable's FMI 3.0 type (an Enumeration's values go through Int64).
pub fn type_of(kind: Kind) -> &'static str {
    match Family::of(kind) {
        Family::Real => Type::Float64.name(),
        Family::Boolean => Type::Boolean.name(),
        Family::Integer if matches!(kind, Kind::EnumerationParameter(_)) => "Enumeration",
        Family::Integer => Type::Int32.name(),
        Family::String => "String",
    }
}

fn with_article(type_name: &str) -> String {
    let article = if type_name.starts_with(['I', 'E']) {
        "an"
    } else {
        "a"
    };
    format!("{article} {type_name}")
}

/// `nValues` must equal `nValueReferences`: every variable is a scalar.
fn check_counts(nvr: usize, n_values: usize) -> Result<(), String> {
    if nvr == n_values {
        Ok(())
    } else {
        Err(format!(
            "nValues = {n_values} for {nvr} value references: every variable of this FMU is \
             a scalar"
        ))
    }
}

/// One fmi3GetXxx: the arrays checked, then the core reads (all or nothing).
unsafe fn get<T>(
    c: fmi3Instance,
    function: &'static str,
    ty: Type,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (out, n_values): (*mut T, usize),
    pick: impl Fn(&Cache, usize) -> T,
) -> fmi3Status {
    unsafe {
        with_instance_hot(c, function, GET_VALUES, |instance| {
            if let Err(message) = check_counts(nvr, n_values) {
                return refuse(instance, function, &message);
            }
            let (Some(vrs), Some(out)) = (fmi::slice(vr, nvr), fmi::slice_mut(out, nvr)) else {
                return refuse(instance, function, "NULL value reference or value array");
            };
            let result = ty
                .check(vrs)
                .and_then(|()| instance.run.get(ty.family(), vrs, out, pick));
            fmi::answer(instance, function, result)
        })
    }
}

/// One fmi3SetXxx: the arrays checked, then the core sets (all checked before any).
unsafe fn set<T: Copy>(
    c: fmi3Instance,
    function: &'static str,
    ty: Type,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*const T, usize),
    convert: fn(T) -> Value,
) -> fmi3Status {
    unsafe {
        with_instance_hot(c, function, SET_VALUES, |instance| {
            if let Err(message) = check_counts(nvr, n_values) {
                return refuse(instance, function, &message);
            }
            let (Some(vrs), Some(values)) = (fmi::slice(vr, nvr), fmi::slice(values, nvr)) else {
                return refuse(instance, function, "NULL value reference or value array");
            };
            let result = ty.check(vrs).and_then(|()| {
                instance
                    .run
                    .set(instance.host.version, ty.family(), vrs, values, convert)
            });
            fmi::answer(instance, function, result)
        })
    }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    let pick = |cache: &Cache, slot: usize| cache.real_at(slot);
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { get(c, "fmi3GetFloat64", Type::Float64, r, v, pick) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    let pick = |cache: &Cache, slot: usize| cache.integer_at(slot);
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { get(c, "fmi3GetInt32", Type::Int32, r, v, pick) }
}

/// The Enumerations.
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    let pick = |cache: &Cache, slot: usize| i64::from(cache.integer_at(slot));
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { get(c, "fmi3GetInt64", Type::Int64, r, v, pick) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    let pick = |cache: &Cache, slot: usize| cache.boolean_at(slot);
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { get(c, "fmi3GetBoolean", Type::Boolean, r, v, pick) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { set(c, "fmi3SetFloat64", Type::Float64, r, v, Value::Real) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    let convert = |i: fmi3Int32| Value::Integer(i64::from(i));
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { set(c, "fmi3SetInt32", Type::Int32, r, v, convert) }
}

/// The Enumerations.
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { set(c, "fmi3SetInt64", Type::Int64, r, v, Value::Integer) }
}

#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    let (r, v) = ((vr, nvr), (values, n_values));
    unsafe { set(c, "fmi3SetBoolean", Type::Boolean, r, v, Value::Boolean) }
}
