//! Parameter values at the ends of the f64 range, found by the call-sequence property
//! test: each initialization must answer (fmi2OK or fmi2Error with a message), never hang.

use crate::fmu_support::*;
use fmi_sys::fmi2 as raw;

const OK: raw::fmi2Status = raw::fmi2Status_fmi2OK;
const ERROR: raw::fmi2Status = raw::fmi2Status_fmi2Error;
/// An initialization takes milliseconds; one still running after this never returns (the
/// test then fails instead of hanging the suite; the stuck thread ends with the process).
const HANG: std::time::Duration = std::time::Duration::from_secs(30);

/// `exit_initialization_with` in a thread, or None if it did not return within `HANG`.
fn answered(name: &'static str, value: f64) -> Option<(raw::fmi2Status, Vec<String>)> {
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || sender.send(exit_initialization_with(name, value)));
    receiver.recv_timeout(HANG).ok()
}

/// Initializes with `name = value` and returns the status of fmi2ExitInitializationMode
/// with the errors it logged.
fn exit_initialization_with(name: &str, value: f64) -> (raw::fmi2Status, Vec<String>) {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = raw.instantiate("extreme", &raw.guid(), false);
    unsafe {
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert_eq!(b.fmi2SetReal(c, &raw.vr(name), 1, &value), OK, "{name}");
        raw.take_log();
        let status = b.fmi2ExitInitializationMode(c);
        let errors = raw.take_log().into_iter().map(|l| l.message).collect();
        b.fmi2FreeInstance(c);
        (status, errors)
    }
}

#[test]
fn the_largest_normal_module_is_refused_at_initialization() {
    let answer = answered("m_n", f64::MAX);
    let (status, errors) = answer.expect("fmi2ExitInitializationMode did not return");
    assert_eq!(status, ERROR, "{errors:?}");
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].contains("m_n"), "{errors:?}");
}

/// fmi2ExitInitializationMode with `name = value`, then every Real output: an instance that
/// answered OK must give finite outputs.
fn outputs_after_initialization_with(
    name: &str,
    value: f64,
) -> (raw::fmi2Status, Vec<(String, f64)>) {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = raw.instantiate("extreme", &raw.guid(), false);
    let names = output_names(&raw.import);
    let vrs: Vec<u32> = names.iter().map(|n| raw.vr(n)).collect();
    let mut values = vec![f64::NAN; vrs.len()];
    unsafe {
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert_eq!(b.fmi2SetReal(c, &raw.vr(name), 1, &value), OK, "{name}");
        let status = b.fmi2ExitInitializationMode(c);
        if status == OK {
            assert_eq!(
                b.fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()),
                OK
            );
        }
        b.fmi2FreeInstance(c);
        let bad = names
            .into_iter()
            .zip(values)
            .filter(|(_, v)| !v.is_finite())
            .collect();
        (status, if status == OK { bad } else { Vec::new() })
    }
}

#[test]
fn the_largest_nominal_speed_is_refused_or_gives_finite_outputs() {
    let (status, non_finite) = outputs_after_initialization_with("speed", f64::MAX);
    assert!(
        status == ERROR || non_finite.is_empty(),
        "status {status}: {non_finite:?}"
    );
}
