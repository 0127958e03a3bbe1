//! fmi2Get/fmi2Set of Real, Integer, Boolean and String values through the table.

use super::guard::{self, refuse, with_instance, GET_VALUES, SET_VALUES};
use super::instance::Instance;
use super::table::{self, Causality, Kind, Variable};
use super::values;
use crate::model::Outputs;
use fmi_sys::fmi2::*;

/// Reads values for one fmi2GetXxx call; the outputs are computed once per call.
struct Reader<'a> {
    instance: &'a mut Instance,
    outputs: Option<Outputs>,
}

impl Reader<'_> {
    fn outputs(&mut self) -> Result<&Outputs, String> {
        if self.outputs.is_none() {
            self.outputs = Some(self.instance.simulation()?.outputs());
        }
        Ok(self.outputs.as_ref().expect("computed above"))
    }

    fn real(&mut self, v: &Variable) -> Result<f64, String> {
        Ok(match v.kind {
            Kind::RealInput(var) => {
                let torques = match &self.instance.simulation {
                    Some(s) if self.instance.state.is_initialized() => s.torques(),
                    _ => self.instance.setup.torques,
                };
                values::input(&torques, var)
            }
            Kind::RealOutput(var) => values::output(self.outputs()?, var),
            Kind::RealParameter(var) => values::real_parameter(&self.instance.setup, var),
            Kind::RealCalculated(var) => {
                let geometry = *self.instance.simulation()?.geometry();
                values::calculated(&geometry, self.instance.static_force, var)
            }
            _ => return Err(wrong_type(v, "Real")),
        })
    }

    fn integer(&mut self, v: &Variable) -> Result<i32, String> {
        let wide = match v.kind {
            Kind::IntegerOutput(var) => i64::from(values::integer_output(self.outputs()?, var)),
            Kind::IntegerParameter(var) => values::integer_parameter(&self.instance.setup, var),
            Kind::EnumerationParameter(var) => {
                values::enumeration_parameter(&self.instance.setup, var)
            }
            _ => return Err(wrong_type(v, "Integer")),
        };
        Ok(wide.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32)
    }

    fn boolean(&mut self, v: &Variable) -> Result<fmi2Boolean, String> {
        match v.kind {
            Kind::BooleanParameter(var) => {
                Ok(values::boolean_parameter(&self.instance.setup, var) as fmi2Boolean)
            }
            _ => Err(wrong_type(v, "Boolean")),
        }
    }
}

fn wrong_type(v: &Variable, asked: &str) -> String {
    format!(
        "value reference {} ({}) is a{} {}, not a{} {asked}",
        v.vr,
        v.name,
        if table::type_name(v.kind) == "Integer" {
            "n"
        } else {
            ""
        },
        table::type_name(v.kind),
        if asked == "Integer" { "n" } else { "" },
    )
}

fn variable(vr: u32) -> Result<&'static Variable, String> {
    table::lookup(vr).ok_or_else(|| format!("unknown value reference {vr}"))
}

/// Every value is computed before any is written, so an error leaves `out` untouched.
unsafe fn get<T: Copy>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut T,
    read: fn(&mut Reader, &Variable) -> Result<T, String>,
) -> fmi2Status {
    unsafe {
        with_instance(c, function, GET_VALUES, |instance| {
            let (Some(vrs), Some(out)) = (guard::slice(vr, nvr), guard::slice_mut(out, nvr)) else {
                return refuse(instance, function, "NULL value reference or value array");
            };
            let mut reader = Reader {
                instance,
                outputs: None,
            };
            let mut values = Vec::with_capacity(nvr);
            for &vr in vrs {
                match variable(vr).and_then(|v| read(&mut reader, v)) {
                    Ok(x) => values.push(x),
                    Err(message) => return refuse(reader.instance, function, &message),
                }
            }
            out.copy_from_slice(&values);
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe { get(c, "fmi2GetReal", vr, nvr, value, |r, v| r.real(v)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe { get(c, "fmi2GetInteger", vr, nvr, value, |r, v| r.integer(v)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe { get(c, "fmi2GetBoolean", vr, nvr, value, |r, v| r.boolean(v)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let no_strings = |_: &mut Reader, v: &Variable| -> Result<fmi2String, String> {
        Err(wrong_type(v, "String"))
    };
    unsafe { get(c, "fmi2GetString", vr, nvr, value, no_strings) }
}

/// A value to be set, checked against its variable.
#[derive(Clone, Copy)]
enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// Whether `v` may be set now (FMI 2.0: fixed parameters before the end of
/// initialization, inputs also while stepping).
fn check_settable(instance: &Instance, v: &Variable) -> Result<(), String> {
    let state = instance.state;
    match v.causality {
        Causality::Input => Ok(()),
        Causality::Parameter if !state.is_initialized() => Ok(()),
        Causality::Parameter => Err(format!(
            "{} (value reference {}) is a fixed parameter: it cannot be set in state {}",
            v.name,
            v.vr,
            state.name()
        )),
        Causality::Output | Causality::CalculatedParameter => Err(format!(
            "{} (value reference {}) is {}: it cannot be set",
            v.name,
            v.vr,
            if v.causality == Causality::Output {
                "an output"
            } else {
                "a calculated parameter"
            }
        )),
    }
}

/// The checks that belong to the interface: finite Reals, non-negative Integers (the
/// model's counts are unsigned) and Enumeration items. The physical rules (ranges,
/// K_ma < K_mn, ...) are the model's, reported by fmi2ExitInitializationMode.
fn check_value(v: &Variable, value: Value) -> Result<(), String> {
    match (v.kind, value) {
        (_, Value::Real(x)) if !x.is_finite() => {
            Err(format!("{} = {x}: the value must be finite", v.name))
        }
        (Kind::EnumerationParameter(_), Value::Integer(i)) => {
            if v.items.iter().any(|(_, item)| i64::from(*item) == i) {
                Ok(())
            } else {
                let items: Vec<String> =
                    v.items.iter().map(|(n, i)| format!("{i} ({n})")).collect();
                Err(format!("{} = {i}: not one of {}", v.name, items.join(", ")))
            }
        }
        (_, Value::Integer(i)) if i < 0 => {
            Err(format!("{} = {i}: the value cannot be negative", v.name))
        }
        _ => Ok(()),
    }
}

fn apply(instance: &mut Instance, v: &Variable, value: Value) -> Result<(), String> {
    use Value::*;
    if let (Kind::RealInput(var), Real(x)) = (v.kind, value) {
        if instance.state.is_initialized() {
            let simulation = instance.simulation.as_mut().ok_or("no simulation")?;
            let mut torques = simulation.torques();
            values::set_input(&mut torques, var, x);
            simulation.set_torques(torques).map_err(|e| e.to_string())?;
            // set_torques clears the ramp, and so the derivatives given so far.
            instance.rates = crate::model::Torques {
                motor: 0.0,
                load: 0.0,
            };
        } else {
            values::set_input(&mut instance.setup.torques, var, x);
            instance.simulation = None;
        }
        return Ok(());
    }
    let setup = &mut instance.setup;
    match (v.kind, value) {
        (Kind::RealParameter(var), Real(x)) => values::set_real_parameter(setup, var, x),
        (Kind::IntegerParameter(var), Integer(i)) => values::set_integer_parameter(setup, var, i),
        (Kind::EnumerationParameter(var), Integer(i)) => {
            values::set_enumeration_parameter(setup, var, i);
        }
        (Kind::BooleanParameter(var), Boolean(b)) => values::set_boolean_parameter(setup, var, b),
        _ => return Err(format!("{} cannot take this value", v.name)),
    }
    instance.simulation = None;
    Ok(())
}

fn kind_matches(kind: Kind, value: Value) -> bool {
    matches!(
        (kind, value),
        (Kind::RealInput(_) | Kind::RealOutput(_), Value::Real(_))
            | (
                Kind::RealParameter(_) | Kind::RealCalculated(_),
                Value::Real(_)
            )
            | (
                Kind::IntegerOutput(_) | Kind::IntegerParameter(_),
                Value::Integer(_)
            )
            | (Kind::EnumerationParameter(_), Value::Integer(_))
            | (Kind::BooleanParameter(_), Value::Boolean(_))
    )
}

/// All values are checked before any is set: a refused call changes nothing.
unsafe fn set<T: Copy>(
    c: fmi2Component,
    function: &'static str,
    type_name: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    values: *const T,
    convert: fn(T) -> Value,
) -> fmi2Status {
    unsafe {
        with_instance(c, function, SET_VALUES, |instance| {
            let (Some(vrs), Some(values)) = (guard::slice(vr, nvr), guard::slice(values, nvr))
            else {
                return refuse(instance, function, "NULL value reference or value array");
            };
            let mut checked = Vec::with_capacity(nvr);
            for (&vr, &value) in vrs.iter().zip(values) {
                let value = convert(value);
                let result = variable(vr).and_then(|v| {
                    if !kind_matches(v.kind, value) {
                        return Err(wrong_type(v, type_name));
                    }
                    check_settable(instance, v)?;
                    check_value(v, value)?;
                    Ok(v)
                });
                match result {
                    Ok(v) => checked.push((v, value)),
                    Err(message) => return refuse(instance, function, &message),
                }
            }
            for (v, value) in checked {
                if let Err(message) = apply(instance, v, value) {
                    return refuse(instance, function, &message);
                }
            }
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { set(c, "fmi2SetReal", "Real", vr, nvr, value, Value::Real) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    let convert = |i: fmi2Integer| Value::Integer(i64::from(i));
    unsafe { set(c, "fmi2SetInteger", "Integer", vr, nvr, value, convert) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    let convert = |b: fmi2Boolean| Value::Boolean(b != 0);
    unsafe { set(c, "fmi2SetBoolean", "Boolean", vr, nvr, value, convert) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetString", SET_VALUES, |instance| {
            let (Some(vrs), Some(_)) = (guard::slice(vr, nvr), guard::slice(value, nvr)) else {
                return refuse(
                    instance,
                    "fmi2SetString",
                    "NULL value reference or value array",
                );
            };
            match vrs.first() {
                None => fmi2Status_fmi2OK,
                Some(&vr) => {
                    let message = variable(vr)
                        .map(|v| wrong_type(v, "String"))
                        .unwrap_or_else(|e| e);
                    refuse(instance, "fmi2SetString", &message)
                }
            }
        })
    }
}
