//! docs/fmi.md, "FMI 3.0" and "Behaviour an importer relies on": the values, FMU states,
//! reset, unsupported functions and the intermediate-update callback of the packaged FMI
//! 3.0 archive, one test per rule through its raw exports (tests/support/fmu3.rs), each
//! refusal with its status, its logged message and nothing changed.

use crate::fmu3_support::*;
use crate::refused;
use fmi_sys::fmi3 as raw;
use std::ptr::{null, null_mut};

const WATCHED: [&str; 4] = ["motorTorque", "K_ma", "mesh.left.F", "pinion.w"];

#[test]
fn n_values_must_equal_n_value_references() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    raw.initialize(c, &[]);
    let vrs = [raw.vr("mesh.left.F"), raw.vr("pinion.w")];
    let mut out = [7.0; 2];
    let m = "fmi3GetFloat64: nValues = 1 for 2 value references: every variable of this FMU \
             is a scalar";
    refused!(
        raw,
        c,
        b.fmi3GetFloat64(c, vrs.as_ptr(), 2, out.as_mut_ptr(), 1),
        m
    );
    assert_eq!(out, [7.0; 2], "nothing written");
    let before = raw.bits(c, &WATCHED);
    let m = "fmi3SetFloat64: nValues = 3 for 1 value references: every variable of this FMU \
             is a scalar";
    refused!(
        raw,
        c,
        b.fmi3SetFloat64(c, &raw.vr("motorTorque"), 1, [1.0; 3].as_ptr(), 3),
        m
    );
    let m = "fmi3GetInt64: nValues = 0 for 1 value references: every variable of this FMU is \
             a scalar";
    refused!(
        raw,
        c,
        b.fmi3GetInt64(c, &raw.vr("contactLaw"), 1, &mut 0, 0),
        m
    );
    assert_eq!(raw.bits(c, &WATCHED), before);
    raw.free(c);
}

#[test]
fn null_value_arrays_are_refused() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    raw.initialize(c, &[]);
    let m = "fmi3GetFloat64: NULL value reference or value array";
    refused!(
        raw,
        c,
        b.fmi3GetFloat64(c, &raw.vr("pinion.w"), 1, null_mut(), 1),
        m
    );
    let m = "fmi3SetFloat64: NULL value reference or value array";
    refused!(raw, c, b.fmi3SetFloat64(c, null(), 1, &300.0, 1), m);
    let m = "fmi3GetOutputDerivatives: NULL value reference, order or value array";
    let vr = raw.vr("pinion.w");
    refused!(
        raw,
        c,
        b.fmi3GetOutputDerivatives(c, &vr, 1, null(), &mut 0.0, 1),
        m
    );
    let m = "fmi3GetFMUState: FMU state pointer is NULL";
    refused!(raw, c, b.fmi3GetFMUState(c, null_mut()), m);
    raw.free(c);
}

#[test]
fn int32_and_int64_reach_only_their_own_variables() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    let (law, steps) = (raw.vr("contactLaw"), raw.vr("solver.maxSteps"));
    let m =
        format!("fmi3GetInt32: value reference {law} (contactLaw) is an Enumeration, not an Int32");
    unsafe {
        assert_eq!(
            b.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        )
    };
    raw.take_log();
    refused!(raw, c, b.fmi3GetInt32(c, &law, 1, &mut 0, 1), m);
    let m =
        format!("fmi3SetInt32: value reference {law} (contactLaw) is an Enumeration, not an Int32");
    refused!(raw, c, b.fmi3SetInt32(c, &law, 1, &2, 1), m);
    let m = format!(
        "fmi3SetInt64: value reference {steps} (solver.maxSteps) is an Int32, not an Int64 (an \
         Enumeration)"
    );
    refused!(raw, c, b.fmi3SetInt64(c, &steps, 1, &7, 1), m);
    let (mut e, mut i) = (0i64, 0i32);
    unsafe {
        assert_eq!(b.fmi3GetInt64(c, &law, 1, &mut e, 1), OK);
        assert_eq!(b.fmi3GetInt32(c, &steps, 1, &mut i, 1), OK);
    }
    let start = |name: &str| raw.variable(name).3.clone().unwrap();
    assert_eq!(
        e.to_string(),
        start("contactLaw"),
        "the refused set changed nothing"
    );
    assert_eq!(i.to_string(), start("solver.maxSteps"));
    raw.free(c);
}

#[test]
fn a_fixed_parameter_after_initialization_and_a_nan_input_are_refused() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    raw.initialize(c, &[]);
    let before = raw.bits(c, &WATCHED);
    let k_ma = raw.vr("K_ma");
    let snapshot = raw.snapshot(c);
    assert_eq!(unsafe { b.fmi3SetFloat64(c, &k_ma, 1, &1e8, 1) }, ERROR);
    let m = raw.one_error();
    // The state as FMI 3.0 names it (FMI 2.0's is stepComplete).
    let rule = format!(
        "fmi3SetFloat64: K_ma (value reference {k_ma}) is a fixed parameter: it cannot be \
         set in state stepMode"
    );
    assert_eq!(m, rule);
    assert!(raw.snapshot(c) == snapshot);
    let m = "fmi3SetFloat64: motorTorque = NaN: the value must be finite";
    refused!(
        raw,
        c,
        b.fmi3SetFloat64(c, &raw.vr("motorTorque"), 1, &f64::NAN, 1),
        m
    );
    let m = "fmi3SetFloat64: motorTorque = inf: the value must be finite";
    refused!(
        raw,
        c,
        b.fmi3SetFloat64(c, &raw.vr("motorTorque"), 1, &f64::INFINITY, 1),
        m
    );
    assert_eq!(raw.bits(c, &WATCHED), before);
    assert_eq!(raw.step(c, 0.0, 1e-4), OK);
    raw.free(c);
}

#[test]
fn an_unknown_value_reference_is_refused_for_every_type() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    raw.initialize(c, &[]);
    let mut out = [5.0; 2];
    let vrs = [raw.vr("pinion.w"), 99_999];
    let m = "fmi3GetFloat64: unknown value reference 99999";
    refused!(
        raw,
        c,
        b.fmi3GetFloat64(c, vrs.as_ptr(), 2, out.as_mut_ptr(), 2),
        m
    );
    assert_eq!(out, [5.0; 2], "all or nothing");
    let m = "fmi3SetFloat64: unknown value reference 99999";
    refused!(raw, c, b.fmi3SetFloat64(c, &99_999, 1, &1.0, 1), m);
    let m = "fmi3GetBoolean: unknown value reference 99999";
    refused!(raw, c, b.fmi3GetBoolean(c, &99_999, 1, &mut false, 1), m);
    let m = "fmi3GetUInt16: unknown value reference 99999";
    refused!(raw, c, b.fmi3GetUInt16(c, &99_999, 1, &mut 0, 1), m);
    raw.free(c);
}

#[test]
fn foreign_or_truncated_serialized_states_are_refused() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    raw.initialize(c, &[]);
    assert_eq!(raw.step(c, 0.0, 1e-4), OK);
    let bytes = raw.snapshot(c);
    let before = raw.bits(c, &WATCHED);
    let mut state: raw::fmi3FMUState = null_mut();
    let half = bytes.len() / 2;
    // Half the bytes end inside the body (the envelope is 24 bytes and the GUID's).
    assert!(half > 8 + 4 + 4 + double_helical_gear::fmi::table::GUID.len() + 4);
    let m = "fmi3DeserializeFMUState: refused: saved state truncated in the body".to_owned();
    refused!(
        raw,
        c,
        b.fmi3DeserializeFMUState(c, bytes.as_ptr(), half, &mut state),
        m
    );
    assert!(state.is_null());
    let foreign = b"DHGFMU9Snot a state of this FMU at all";
    let m = "fmi3DeserializeFMUState: refused: not a serialized state of this FMU (bad magic)";
    refused!(
        raw,
        c,
        b.fmi3DeserializeFMUState(c, foreign.as_ptr(), foreign.len(), &mut state),
        m
    );
    assert!(state.is_null());
    let m = "fmi3DeserializeFMUState: serialized state or FMU state is NULL";
    refused!(
        raw,
        c,
        b.fmi3DeserializeFMUState(c, null(), 10, &mut state),
        m
    );
    assert_eq!(raw.bits(c, &WATCHED), before);
    // The exact bytes are accepted, and set back give the same values.
    unsafe {
        assert_eq!(
            b.fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut state),
            OK
        );
        assert_eq!(raw.step(c, 1e-4, 1e-4), OK);
        assert_eq!(b.fmi3SetFMUState(c, state), OK);
        assert_eq!(b.fmi3FreeFMUState(c, &mut state), OK);
    }
    assert_eq!(raw.bits(c, &WATCHED), before);
    raw.free(c);
}

#[test]
fn reset_returns_to_the_start_values() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let fresh = raw.instantiate_cs(Cs::default());
    raw.initialize(fresh, &[]);
    let c = raw.instantiate_cs(Cs::default());
    raw.initialize(c, &[("motorTorque", 500.0), ("K_ma", 1e8)]);
    assert_eq!(raw.step(c, 0.0, 1e-4), OK);
    assert_eq!(unsafe { b.fmi3Reset(c) }, OK);
    let m = "fmi3DoStep: not allowed in state instantiated";
    refused!(raw, c, raw.step(c, 1e-4, 1e-4), m);
    raw.initialize(c, &[]);
    assert_eq!(raw.bits(c, &WATCHED), raw.bits(fresh, &WATCHED));
    assert_eq!(
        raw.get_f64(c, "K_ma").to_string(),
        raw.variable("K_ma").3.clone().unwrap()
    );
    assert_eq!(raw.snapshot(c), raw.snapshot(fresh));
    raw.free(c);
    raw.free(fresh);
}

/// Steps of 1e-4 s at 6700 rpm (contact changes every few steps) until the callback ran.
fn step_until_an_update(raw: &Raw3, c: raw::fmi3Instance) {
    for k in 0..200 {
        assert_eq!(
            raw.step(c, k as f64 * 1e-4, 1e-4),
            OK,
            "{:?}",
            raw.take_log()
        );
        if !raw.host.updates.lock().unwrap().is_empty() {
            return;
        }
    }
    panic!("no intermediate update in 20 ms at 6700 rpm");
}

#[test]
fn inside_the_intermediate_update_values_are_read_but_nothing_is_set_or_stepped() {
    let raw = Raw3::new();
    let cs = Cs {
        intermediate_update: true,
        ..Cs::default()
    };
    let c = raw.instantiate_cs(cs);
    raw.initialize(c, &[("speed", 6700.0 * std::f64::consts::PI / 30.0)]);
    let (binding, component) = (&raw.binding as *const raw::Fmi3Binding as usize, c as usize);
    let (input, output) = (raw.vr("motorTorque"), raw.vr("mesh.left.F"));
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let record = seen.clone();
    raw.set_on_update(Some(Box::new(move |time, can_return_early| {
        let b = unsafe { &*(binding as *const raw::Fmi3Binding) };
        let c = component as raw::fmi3Instance;
        let (mut force, mut torque) = (f64::NAN, f64::NAN);
        let mut state: raw::fmi3FMUState = null_mut();
        let statuses = unsafe {
            [
                b.fmi3GetFloat64(c, &output, 1, &mut force, 1),
                b.fmi3GetFloat64(c, &input, 1, &mut torque, 1),
                b.fmi3SetFloat64(c, &input, 1, &900.0, 1),
                b.fmi3DoStep(
                    c, time, 1e-4, true, &mut false, &mut false, &mut false, &mut 0.0,
                ),
                b.fmi3GetFMUState(c, &mut state),
                b.fmi3EnterEventMode(c),
            ]
        };
        record
            .lock()
            .unwrap()
            .push((statuses, force, torque, can_return_early));
        (false, time)
    })));
    step_until_an_update(&raw, c);
    raw.set_on_update(None);
    let seen = seen.lock().unwrap().clone();
    assert!(!seen.is_empty());
    for (statuses, force, torque, can_return_early) in &seen {
        assert_eq!(statuses, &[OK, OK, ERROR, ERROR, ERROR, ERROR]);
        assert!(force.is_finite() && *torque == 300.0, "{force} {torque}");
        assert!(!can_return_early, "early return was not allowed");
    }
    let errors: Vec<String> = (raw.take_log().into_iter())
        .filter(|l| l.status == ERROR)
        .map(|l| l.message)
        .collect();
    let expected: Vec<String> = [
        "fmi3SetFloat64",
        "fmi3DoStep",
        "fmi3GetFMUState",
        "fmi3EnterEventMode",
    ]
    .iter()
    .map(|f| format!("{f}: not allowed in state intermediateUpdateMode"))
    .collect();
    let repeated: Vec<String> = (0..seen.len()).flat_map(|_| expected.clone()).collect();
    assert_eq!(errors, repeated);
    // Back in stepMode after the step: the input is still the start value and settable.
    assert_eq!(raw.get_f64(c, "motorTorque"), 300.0);
    let mut ok = 0.0;
    assert_eq!(
        unsafe { raw.binding.fmi3SetFloat64(c, &input, 1, &310.0, 1) },
        OK
    );
    assert_eq!(
        unsafe { raw.binding.fmi3GetFloat64(c, &input, 1, &mut ok, 1) },
        OK
    );
    assert_eq!(ok, 310.0);
    raw.free(c);
}
