//! A step the solver cannot finish: fmi2Discard, the instance stays at the last state the
//! solver accepted, fmi2GetRealStatus(fmi2LastSuccessfulTime) says when that was, the
//! warning reaches the logger, and a saved state taken before the step recovers it.

use crate::fmu_support::*;
use fmi_sys::fmi2 as raw;

const OK: raw::fmi2Status = raw::fmi2Status_fmi2OK;
const DISCARD: raw::fmi2Status = raw::fmi2Status_fmi2Discard;
const ERROR: raw::fmi2Status = raw::fmi2Status_fmi2Error;
const COORDINATES: [&str; 12] = [
    "pinion.left.y",
    "pinion.left.z",
    "pinion.left.th",
    "pinion.right.y",
    "pinion.right.z",
    "pinion.right.th",
    "gear.left.y",
    "gear.left.z",
    "gear.left.th",
    "gear.right.y",
    "gear.right.z",
    "gear.right.th",
];

fn initialized(raw: &Raw, name: &str, reals: &[(&str, f64)], max_steps: i32) -> raw::fmi2Component {
    let c = raw.instantiate(name, &raw.guid(), true);
    assert!(!c.is_null());
    let b = &raw.binding;
    unsafe {
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        for (var, value) in reals {
            assert_eq!(b.fmi2SetReal(c, &raw.vr(var), 1, value), OK, "{var}");
        }
        assert_eq!(
            b.fmi2SetInteger(c, &raw.vr("solver.maxSteps"), 1, &max_steps),
            OK
        );
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
    }
    c
}

fn coordinates(raw: &Raw, c: raw::fmi2Component) -> Vec<f64> {
    let vrs: Vec<u32> = COORDINATES.iter().map(|n| raw.vr(n)).collect();
    let mut values = vec![f64::NAN; vrs.len()];
    let status = unsafe {
        raw.binding
            .fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
    };
    assert_eq!(status, OK);
    values
}

fn last_successful_time(raw: &Raw, c: raw::fmi2Component) -> (f64, i32) {
    let (mut last, mut terminated) = (f64::NAN, 0);
    let b = &raw.binding;
    unsafe {
        assert_eq!(
            b.fmi2GetRealStatus(c, raw::fmi2StatusKind_fmi2LastSuccessfulTime, &mut last),
            OK
        );
        assert_eq!(
            b.fmi2GetBooleanStatus(c, raw::fmi2StatusKind_fmi2Terminated, &mut terminated),
            OK
        );
    }
    (last, terminated)
}

/// The one warning of a discarded step, under logStatusWarning with the instance's name.
fn discard_warning(raw: &Raw, name: &str) -> String {
    let warnings: Vec<LogLine> = raw
        .take_log()
        .into_iter()
        .filter(|l| l.status != OK)
        .collect();
    assert_eq!(warnings.len(), 1, "{warnings:#?}");
    assert_eq!(warnings[0].status, DISCARD);
    assert_eq!(warnings[0].category, "logStatusWarning");
    assert_eq!(warnings[0].instance, name);
    warnings[0].message.clone()
}

#[test]
fn a_tolerance_below_round_off_discards_the_first_step_where_it_started() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = initialized(&raw, "unmeetable", &[("solver.rtol", 1e-300)], 0);
    let before = coordinates(&raw, c);
    raw.take_log();
    unsafe {
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-3, 1), DISCARD);
        let message = discard_warning(&raw, "unmeetable");
        assert!(
            message.starts_with("fmi2DoStep: step from 0 s to 0.001 s discarded at 0 s"),
            "{message}"
        );
        assert_eq!(last_successful_time(&raw, c), (0.0, 1));
        // Nothing was accepted: the state is the initial one, bit for bit.
        assert_eq!(coordinates(&raw, c), before);
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-3, 1), ERROR);
        assert_eq!(b.fmi2Terminate(c), OK);
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn a_tiny_maximum_step_with_a_step_budget_stops_midway_at_the_last_accepted_step() {
    const H_MAX: f64 = 1e-7;
    const BUDGET: i32 = 400;
    let raw = Raw::new();
    let b = &raw.binding;
    let c = initialized(&raw, "budget", &[("solver.hMax", H_MAX)], BUDGET);
    let mut saved: raw::fmi2FMUstate = std::ptr::null_mut();
    unsafe {
        assert_eq!(b.fmi2GetFMUstate(c, &mut saved), OK);
        raw.take_log();
        // 1 ms needs 10,000 steps of at most 0.1 us: the budget ends it after 400.
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-3, 1), DISCARD);
        let message = discard_warning(&raw, "budget");
        assert!(message.contains("discarded at"), "{message}");
        let (last, terminated) = last_successful_time(&raw, c);
        assert_eq!(terminated, 1);
        assert!(
            (last - f64::from(BUDGET) * H_MAX).abs() < 1e-12,
            "last successful time {last}"
        );
        let stopped = coordinates(&raw, c);

        // The kept state is the trajectory's at that time: a twin with no budget reaches it.
        let twin = initialized(&raw, "twin", &[("solver.hMax", H_MAX)], 0);
        assert_eq!(b.fmi2DoStep(twin, 0.0, last, 1), OK);
        let reached = coordinates(&raw, twin);
        for (k, (x, y)) in stopped.iter().zip(&reached).enumerate() {
            assert!(
                (x - y).abs() <= 1e-9 * x.abs().max(1e-9),
                "{}: {x} vs {y}",
                COORDINATES[k]
            );
        }
        let start = initialized(&raw, "start", &[], 0);
        assert_ne!(
            stopped,
            coordinates(&raw, start),
            "the budget's steps moved the state"
        );
        b.fmi2FreeInstance(start);

        // A state saved before the step recovers the instance, and a step within the
        // budget then completes.
        assert_eq!(b.fmi2SetFMUstate(c, saved), OK);
        assert_eq!(last_successful_time(&raw, c), (0.0, 0));
        assert_eq!(b.fmi2DoStep(c, 0.0, 2e-5, 1), OK);
        assert_eq!(last_successful_time(&raw, c), (2e-5, 0));
        assert_eq!(b.fmi2FreeFMUstate(c, &mut saved), OK);
        b.fmi2FreeInstance(c);
        b.fmi2FreeInstance(twin);
    }
}
