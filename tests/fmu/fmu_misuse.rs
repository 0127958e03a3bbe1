//! docs/fmi.md, "Behaviour an importer relies on", one test per rule, through the raw exports
//! of the packaged library with a logger that captures every message.

use crate::fmu_support::*;
use fmi_sys::fmi2 as raw;
use std::ffi::CString;

const OK: raw::fmi2Status = raw::fmi2Status_fmi2OK;
const ERROR: raw::fmi2Status = raw::fmi2Status_fmi2Error;

/// An instance of `raw` in initialization mode, then initialized with `reals`.
fn initialized(raw: &Raw, reals: &[(&str, f64)]) -> raw::fmi2Component {
    let c = raw.instantiate("misuse", &raw.guid(), true);
    assert!(!c.is_null());
    let b = &raw.binding;
    unsafe {
        assert_eq!(b.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        for (name, value) in reals {
            assert_eq!(b.fmi2SetReal(c, &raw.vr(name), 1, value), OK, "{name}");
        }
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
    }
    raw.take_log();
    c
}

fn get_real(raw: &Raw, c: raw::fmi2Component, name: &str) -> f64 {
    let mut value = f64::NAN;
    assert_eq!(
        unsafe { raw.binding.fmi2GetReal(c, &raw.vr(name), 1, &mut value) },
        OK
    );
    value
}

/// The single error logged since the last look, with its category.
fn one_error(raw: &Raw) -> String {
    let errors: Vec<LogLine> = raw
        .take_log()
        .into_iter()
        .filter(|l| l.status == ERROR)
        .collect();
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert_eq!(errors[0].category, "logStatusError");
    errors[0].message.clone()
}

#[test]
fn wrong_state_is_refused_and_changes_nothing() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = raw.instantiate("misuse", &raw.guid(), true);
    unsafe {
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-4, 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2DoStep: not allowed in state instantiated"
        );
        assert_eq!(b.fmi2ExitInitializationMode(c), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2ExitInitializationMode: not allowed in state instantiated"
        );
    }
    let c2 = initialized(&raw, &[]);
    unsafe {
        assert_eq!(b.fmi2SetupExperiment(c2, 0, 0.0, 1.0, 0, 0.0), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetupExperiment: not allowed in state stepComplete"
        );
        assert_eq!(b.fmi2EnterInitializationMode(c2), ERROR);
        assert!(one_error(&raw).ends_with("not allowed in state stepComplete"));
        // Nothing changed: the instance steps on from 0.
        assert_eq!(b.fmi2DoStep(c2, 0.0, 1e-4, 1), OK);
        assert_eq!(b.fmi2Terminate(c2), OK);
        assert_eq!(b.fmi2DoStep(c2, 1e-4, 1e-4, 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2DoStep: not allowed in state terminated"
        );
        b.fmi2FreeInstance(c);
        b.fmi2FreeInstance(c2);
    }
}

#[test]
fn null_component_and_pointers_are_answered() {
    let raw = Raw::new();
    let b = &raw.binding;
    let null = std::ptr::null_mut();
    let mut value = 0.0;
    unsafe {
        assert_eq!(b.fmi2DoStep(null, 0.0, 1e-4, 1), ERROR);
        assert_eq!(b.fmi2GetReal(null, &1, 1, &mut value), ERROR);
        assert_eq!(b.fmi2Reset(null), ERROR);
        b.fmi2FreeInstance(null);
        let c = initialized(&raw, &[]);
        assert_eq!(b.fmi2GetReal(c, std::ptr::null(), 1, &mut value), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2GetReal: NULL value reference or value array"
        );
        assert_eq!(
            b.fmi2SetReal(c, &raw.vr("motorTorque"), 1, std::ptr::null()),
            ERROR
        );
        assert_eq!(
            one_error(&raw),
            "fmi2SetReal: NULL value reference or value array"
        );
        assert_eq!(
            b.fmi2GetRealStatus(
                c,
                raw::fmi2StatusKind_fmi2LastSuccessfulTime,
                std::ptr::null_mut()
            ),
            ERROR
        );
        assert_eq!(one_error(&raw), "fmi2GetRealStatus: value is NULL");
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn unknown_value_reference_is_refused() {
    let raw = Raw::new();
    let c = initialized(&raw, &[]);
    let mut values = [0.0; 2];
    let vrs = [raw.vr("pinion.w"), 99_999];
    unsafe {
        assert_eq!(
            raw.binding
                .fmi2GetReal(c, vrs.as_ptr(), 2, values.as_mut_ptr()),
            ERROR
        );
        assert_eq!(
            one_error(&raw),
            "fmi2GetReal: unknown value reference 99999"
        );
        assert_eq!(values, [0.0, 0.0], "nothing written");
        let mut i = 0;
        assert_eq!(
            raw.binding
                .fmi2GetInteger(c, &raw.vr("pinion.w"), 1, &mut i),
            ERROR
        );
        let message = one_error(&raw);
        assert!(
            message.contains("(pinion.w) is a Real, not an Integer"),
            "{message}"
        );
        raw.binding.fmi2FreeInstance(c);
    }
}

#[test]
fn fixed_parameter_cannot_be_set_after_initialization() {
    let raw = Raw::new();
    let c = initialized(&raw, &[]);
    let vr = raw.vr("K_mn");
    unsafe {
        assert_eq!(raw.binding.fmi2SetReal(c, &vr, 1, &7e8), ERROR);
        assert_eq!(
            one_error(&raw),
            format!("fmi2SetReal: K_mn (value reference {vr}) is a fixed parameter: it cannot be set in state stepComplete")
        );
        assert_eq!(get_real(&raw, c, "K_mn"), 6e8);
        assert_eq!(raw.binding.fmi2SetReal(c, &raw.vr("r_b"), 1, &0.1), ERROR);
        assert!(one_error(&raw).contains("r_b (value reference 2002) is a calculated parameter"));
        raw.binding.fmi2FreeInstance(c);
    }
}

#[test]
fn non_finite_torque_is_refused() {
    let raw = Raw::new();
    let c = initialized(&raw, &[]);
    let vrs = [raw.vr("motorTorque"), raw.vr("loadTorque")];
    unsafe {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let values = [250.0, bad];
            assert_eq!(
                raw.binding.fmi2SetReal(c, vrs.as_ptr(), 2, values.as_ptr()),
                ERROR
            );
            assert_eq!(
                one_error(&raw),
                format!("fmi2SetReal: loadTorque = {bad}: the value must be finite")
            );
        }
        // All or nothing: the finite motor torque of the refused calls was not taken.
        assert_eq!(get_real(&raw, c, "motorTorque"), 300.0);
        assert_eq!(get_real(&raw, c, "loadTorque"), 900.0);
        raw.binding.fmi2FreeInstance(c);
    }
}

#[test]
fn non_positive_step_is_refused() {
    let raw = Raw::new();
    let c = initialized(&raw, &[]);
    unsafe {
        for h in [0.0, -1e-4, f64::NAN] {
            assert_eq!(raw.binding.fmi2DoStep(c, 0.0, h, 1), ERROR);
            assert_eq!(
                one_error(&raw),
                format!("fmi2DoStep: communicationStepSize = {h}: it must be positive")
            );
        }
        assert_eq!(raw.binding.fmi2DoStep(c, 0.0, 1e-4, 1), OK);
        let mut t = 0.0;
        let kind = raw::fmi2StatusKind_fmi2LastSuccessfulTime;
        assert_eq!(raw.binding.fmi2GetRealStatus(c, kind, &mut t), OK);
        assert_eq!(t, 1e-4);
        raw.binding.fmi2FreeInstance(c);
    }
}

#[test]
fn communication_point_must_match_the_fmu_time() {
    let raw = Raw::new();
    let c = initialized(&raw, &[]);
    unsafe {
        assert_eq!(raw.binding.fmi2DoStep(c, 0.0, 1e-3, 1), OK);
        assert_eq!(raw.binding.fmi2DoStep(c, 2e-3, 1e-3, 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2DoStep: currentCommunicationPoint = 0.002 does not match the FMU's time 0.001"
        );
        // Round-off of a master that sums its steps is within the tolerance (1e-9).
        let summed = (0..10).fold(0.0, |t, _| t + 1e-4);
        assert_ne!(summed, 1e-3);
        assert_eq!(raw.binding.fmi2DoStep(c, summed, 1e-3, 1), OK);
        raw.binding.fmi2FreeInstance(c);
    }
}

/// Each parameter set breaks one rule of docs/fmi.md, "Behaviour an importer relies on";
/// fmi2ExitInitializationMode names it.
#[test]
fn nonsense_parameters_are_refused_at_initialization() {
    let cases: [(&str, f64, &str); 5] = [
        ("m_p", -5.0, "parameter m_p: pinion mass must be > 0"),
        (
            "K_ma",
            6e8,
            "parameter K_ma: stiffness amplitude must be < K_mn",
        ),
        (
            "beta",
            50f64.to_radians(),
            "parameter beta: helix angle must be in [0, 45] deg",
        ),
        ("m_g", 0.0, "parameter m_g: gear mass must be > 0"),
        ("K_ma", 7e8, "parameter K_ma"),
    ];
    let raw = Raw::new();
    let b = &raw.binding;
    for (name, value, expected) in cases {
        let c = raw.instantiate("misuse", &raw.guid(), true);
        unsafe {
            assert_eq!(b.fmi2EnterInitializationMode(c), OK);
            assert_eq!(b.fmi2SetReal(c, &raw.vr(name), 1, &value), OK);
            raw.take_log();
            assert_eq!(b.fmi2ExitInitializationMode(c), ERROR, "{name} = {value}");
            let message = one_error(&raw);
            assert!(
                message.starts_with(&format!("fmi2ExitInitializationMode: {expected}")),
                "{message}"
            );
            assert_eq!(b.fmi2DoStep(c, 0.0, 1e-4, 1), ERROR);
            assert_eq!(one_error(&raw), "fmi2DoStep: not allowed in state error");
            b.fmi2FreeInstance(c);
        }
    }
    // A tooth number below 6 (an Integer).
    let c = raw.instantiate("misuse", &raw.guid(), true);
    unsafe {
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert_eq!(b.fmi2SetInteger(c, &raw.vr("z_p"), 1, &5), OK);
        assert_eq!(b.fmi2ExitInitializationMode(c), ERROR);
        let message = one_error(&raw);
        assert!(
            message.contains("parameter z_p: tooth number must be at least 6"),
            "{message}"
        );
        b.fmi2FreeInstance(c);
    }
    // Zero backlash is allowed.
    let c = initialized(&raw, &[("b_n", 0.0)]);
    unsafe {
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-4, 1), OK);
        b.fmi2FreeInstance(c);
    }
}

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
            last >= 1e-6 && last < 1e-6 + 1e-2,
            "last successful time {last}"
        );
        assert_eq!(terminated, 1);
        assert_eq!(get_real(&raw, c, "pinion.w").is_finite(), true);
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
        assert_eq!(
            b.fmi2GetRealOutputDerivatives(c, &vr, 1, &1, x.as_mut_ptr()),
            ERROR
        );
        assert!(one_error(&raw).starts_with("fmi2GetRealOutputDerivatives: not provided"));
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
