//! docs/fmi.md, "Behaviour an importer relies on": the rules of a run (a discarded step,
//! logging, events, reset, instantiation, the functions not provided, input derivatives),
//! one test per rule, through the raw exports of the packaged library.

use super::{get_real, initialized, one_error, ERROR, OK};
use crate::fmu_support::*;
use fmi_sys::fmi2 as raw;
use std::ffi::CString;

#[test]
fn a_step_the_solver_cannot_finish_is_discarded() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = raw.instantiate("misuse", &raw.guid(), true);
    unsafe {
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert_eq!(b.fmi2SetInteger(c, &raw.vr("solver.maxSteps"), 1, &3), OK);
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-6, 1), OK);
        raw.take_log();
        assert_eq!(b.fmi2DoStep(c, 1e-6, 1e-2, 1), raw::fmi2Status_fmi2Discard);
        let warnings: Vec<LogLine> = raw
            .take_log()
            .into_iter()
            .filter(|l| l.category == "logStatusWarning")
            .collect();
        assert_eq!(warnings.len(), 1);
        assert!(
            warnings[0]
                .message
                .starts_with("fmi2DoStep: step from 0.000001 s to"),
            "{:?}",
            warnings[0]
        );
        let (mut last, mut terminated) = (f64::NAN, 0);
        assert_eq!(
            b.fmi2GetRealStatus(c, raw::fmi2StatusKind_fmi2LastSuccessfulTime, &mut last),
            OK
        );
        assert_eq!(
            b.fmi2GetBooleanStatus(c, raw::fmi2StatusKind_fmi2Terminated, &mut terminated),
            OK
        );
        assert!(
            (1e-6..1e-6 + 1e-2).contains(&last),
            "last successful time {last}"
        );
        assert_eq!(terminated, 1);
        assert!(get_real(&raw, c, "pinion.w").is_finite());
        assert_eq!(b.fmi2DoStep(c, last, 1e-4, 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2DoStep: not allowed in state stepFailed"
        );
        assert_eq!(b.fmi2Terminate(c), OK);
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn logger_gets_name_environment_and_message_as_data() {
    let raw = Raw::new();
    let b = &raw.binding;
    let mut name = String::from("host name");
    let c = raw.instantiate(&name, &raw.guid(), false);
    name.replace_range(.., "overwritten");
    let category = CString::new("%s%n no such category").unwrap();
    unsafe {
        assert_eq!(b.fmi2SetDebugLogging(c, 1, 1, &category.as_ptr()), ERROR);
        let log = raw.take_log();
        assert_eq!(log.len(), 1);
        assert_eq!(log[0].instance, "host name");
        assert_eq!(log[0].environment, raw.environment());
        assert_eq!(log[0].format, "%s");
        assert!(log[0]
            .message
            .starts_with("fmi2SetDebugLogging: unknown log category \"%s%n no such category\""));
        // Logging was off at instantiation: no logAll lines, errors only.
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert!(raw.take_log().is_empty());
        let all = CString::new("logAll").unwrap();
        assert_eq!(b.fmi2SetDebugLogging(c, 1, 1, &all.as_ptr()), OK);
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
        let log = raw.take_log();
        assert!(log
            .iter()
            .any(|l| l.category == "logAll" && l.message == "fmi2ExitInitializationMode"));
        // All categories off: even a refused call stays silent.
        assert_eq!(b.fmi2SetDebugLogging(c, 0, 0, std::ptr::null()), OK);
        raw.take_log();
        assert_eq!(b.fmi2DoStep(c, 5.0, 1e-4, 1), ERROR);
        assert!(raw.take_log().is_empty());
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn contact_changes_are_logged_as_events() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = raw.instantiate("events", &raw.guid(), true);
    unsafe {
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        // No load and the paper's stiffness variation: the teeth separate and impact.
        for (name, value) in [("motorTorque", 0.0), ("loadTorque", 0.0)] {
            assert_eq!(b.fmi2SetReal(c, &raw.vr(name), 1, &value), OK);
        }
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
        raw.take_log();
        let mut t = 0.0;
        for _ in 0..100 {
            assert_eq!(b.fmi2DoStep(c, t, 1e-4, 1), OK);
            t += 1e-4;
        }
        let events: Vec<LogLine> = raw
            .take_log()
            .into_iter()
            .filter(|l| l.category == "logEvents")
            .collect();
        assert!(
            events.iter().any(|l| l.message.contains("contact loss")),
            "{events:#?}"
        );
        assert!(
            events.iter().any(|l| l.message.contains("impact")),
            "{events:#?}"
        );
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn reset_returns_to_the_start_values() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = initialized(&raw, &[("motorTorque", 100.0), ("K_ma", 1e8)]);
    unsafe {
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-4, 1), OK);
        assert_eq!(b.fmi2Reset(c), OK);
        assert_eq!(b.fmi2DoStep(c, 1e-4, 1e-4, 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2DoStep: not allowed in state instantiated"
        );
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
        assert_eq!(get_real(&raw, c, "motorTorque"), 300.0);
        assert_eq!(get_real(&raw, c, "K_ma"), 2e8);
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-4, 1), OK);
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn instantiation_checks_guid_and_type() {
    let raw = Raw::new();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000001}").unwrap();
    assert!(raw.instantiate("bad guid", &wrong, true).is_null());
    let log = raw.take_log();
    assert_eq!(log.len(), 1);
    assert!(log[0].message.starts_with(
        "fmi2Instantiate: GUID {00000000-0000-0000-0000-000000000001} does not match"
    ));
    assert_eq!(log[0].instance, "bad guid");
}

#[test]
fn unsupported_functions_answer_error() {
    let raw = Raw::new();
    let c = initialized(&raw, &[]);
    let b = &raw.binding;
    unsafe {
        let mut x = [0.0; 24];
        assert_eq!(b.fmi2GetDerivatives(c, x.as_mut_ptr(), 24), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2GetDerivatives: Model Exchange only; this instance is Co-Simulation"
        );
        let vr = raw.vr("pinion.w");
        assert_eq!(
            b.fmi2GetDirectionalDerivative(c, &vr, 1, &vr, 1, x.as_ptr(), x.as_mut_ptr()),
            ERROR
        );
        assert!(one_error(&raw).starts_with("fmi2GetDirectionalDerivative: not provided"));
        // fmi2GetRealOutputDerivatives is provided (fmu_output_derivatives).
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn input_derivatives_ramp_the_torques_within_the_step() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = initialized(&raw, &[]);
    let vrs = [raw.vr("motorTorque"), raw.vr("loadTorque")];
    unsafe {
        assert_eq!(
            b.fmi2SetRealInputDerivatives(c, vrs.as_ptr(), 2, [1, 1].as_ptr(), [1e4, 3e4].as_ptr()),
            OK
        );
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-3, 1), OK);
        // The torques end the step at their ramped values: 300 + 1e4 * 1e-3, 900 + 30.
        assert!((get_real(&raw, c, "motorTorque") - 310.0).abs() < 1e-9);
        assert!((get_real(&raw, c, "loadTorque") - 930.0).abs() < 1e-9);
        assert_eq!(
            b.fmi2SetRealInputDerivatives(c, vrs.as_ptr(), 1, &2, &1.0),
            ERROR
        );
        assert_eq!(
            one_error(&raw),
            "fmi2SetRealInputDerivatives: order 2: only first derivatives are taken"
        );
        assert_eq!(
            b.fmi2SetRealInputDerivatives(c, &raw.vr("K_mn"), 1, &1, &1.0),
            ERROR
        );
        assert!(one_error(&raw).contains("K_mn (value reference 1011) is no input"));
        b.fmi2FreeInstance(c);
    }
}
