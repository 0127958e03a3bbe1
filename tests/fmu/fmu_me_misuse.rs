//! docs/fmi.md, "Model Exchange": the ME state machine and the checks of the ME functions,
//! one rule per assertion, through the raw exports of the packaged library. Every refused
//! call answers fmi2Error, logs a message naming the function and the rule, and changes
//! nothing (the states, derivatives and indicators read back bit for bit).

use crate::fmu_support::*;
use fmi_sys::fmi2 as raw;
use std::ffi::CString;

const OK: raw::fmi2Status = raw::fmi2Status_fmi2OK;
const ERROR: raw::fmi2Status = raw::fmi2Status_fmi2Error;
const ME: raw::fmi2Type = raw::fmi2Type_fmi2ModelExchange;
const NX: usize = 24;
const NI: usize = 12;

/// The single error logged since the last look.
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

/// A Model Exchange instance with `reals` and `integers` set, initialized and in
/// continuous-time mode.
fn continuous(raw: &Raw, reals: &[(&str, f64)], integers: &[(&str, i32)]) -> raw::fmi2Component {
    let c = raw.instantiate_as("me misuse", &raw.guid(), true, ME);
    assert!(!c.is_null());
    let b = &raw.binding;
    unsafe {
        assert_eq!(b.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        for (name, value) in reals {
            assert_eq!(b.fmi2SetReal(c, &raw.vr(name), 1, value), OK, "{name}");
        }
        for (name, value) in integers {
            assert_eq!(b.fmi2SetInteger(c, &raw.vr(name), 1, value), OK, "{name}");
        }
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
        let mut info = raw::fmi2EventInfo::default();
        assert_eq!(b.fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(info.newDiscreteStatesNeeded, 0);
        assert_eq!(b.fmi2EnterContinuousTimeMode(c), OK);
    }
    raw.take_log();
    c
}

/// States, derivatives and indicators now, to show that a refused call changed nothing.
fn snapshot(raw: &Raw, c: raw::fmi2Component) -> Vec<u64> {
    let b = &raw.binding;
    let (mut x, mut dx, mut g) = ([0.0; NX], [0.0; NX], [0.0; NI]);
    unsafe {
        assert_eq!(b.fmi2GetContinuousStates(c, x.as_mut_ptr(), NX), OK);
        assert_eq!(b.fmi2GetDerivatives(c, dx.as_mut_ptr(), NX), OK);
        assert_eq!(b.fmi2GetEventIndicators(c, g.as_mut_ptr(), NI), OK);
    }
    x.iter().chain(&dx).chain(&g).map(|v| v.to_bits()).collect()
}

#[test]
fn me_calls_in_the_wrong_state_are_refused() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = raw.instantiate_as("me states", &raw.guid(), true, ME);
    assert!(!c.is_null());
    let mut dx = [0.0; NX];
    let mut info = raw::fmi2EventInfo::default();
    unsafe {
        assert_eq!(b.fmi2GetDerivatives(c, dx.as_mut_ptr(), NX), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2GetDerivatives: not allowed in state instantiated"
        );
        assert_eq!(b.fmi2SetTime(c, 0.0), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetTime: not allowed in state instantiated"
        );
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert_eq!(b.fmi2NewDiscreteStates(c, &mut info), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2NewDiscreteStates: not allowed in state initializationMode"
        );
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
        // Event mode after initialization: no states set there, no integrator step.
        assert_eq!(b.fmi2SetContinuousStates(c, dx.as_ptr(), NX), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetContinuousStates: not allowed in state eventMode"
        );
        assert_eq!(b.fmi2EnterContinuousTimeMode(c), OK);
        let before = snapshot(&raw, c);
        assert_eq!(b.fmi2NewDiscreteStates(c, &mut info), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2NewDiscreteStates: not allowed in state continuousTimeMode"
        );
        assert_eq!(b.fmi2EnterContinuousTimeMode(c), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2EnterContinuousTimeMode: not allowed in state continuousTimeMode"
        );
        // The Co-Simulation functions belong to the other interface.
        assert_eq!(b.fmi2DoStep(c, 0.0, 1e-4, 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2DoStep: Co-Simulation only; this instance is Model Exchange"
        );
        let vr = raw.vr("motorTorque");
        assert_eq!(b.fmi2SetRealInputDerivatives(c, &vr, 1, &1, &1.0), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetRealInputDerivatives: Co-Simulation only; this instance is Model Exchange"
        );
        assert_eq!(snapshot(&raw, c), before);
        assert_eq!(b.fmi2Terminate(c), OK);
        assert_eq!(b.fmi2SetTime(c, 1.0), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetTime: not allowed in state terminated"
        );
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn wrong_counts_nan_and_null_are_refused_and_change_nothing() {
    let raw = Raw::new();
    let b = &raw.binding;
    // The `time` phase makes the derivatives depend on the time, so a refused
    // fmi2SetTime that changed it would show.
    let c = continuous(&raw, &[], &[("meshPhase", 2)]);
    unsafe {
        // Fixed parameters stay fixed in Model Exchange too.
        assert_eq!(b.fmi2SetInteger(c, &raw.vr("meshPhase"), 1, &1), ERROR);
        assert!(one_error(&raw).contains("meshPhase (value reference 1100) is a fixed parameter"));
    }
    let before = snapshot(&raw, c);
    let mut x = [0.0; NX];
    unsafe {
        assert_eq!(b.fmi2GetContinuousStates(c, x.as_mut_ptr(), NX), OK);
        assert_eq!(b.fmi2SetContinuousStates(c, x.as_ptr(), NX - 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetContinuousStates: nx = 23: this FMU has 24"
        );
        let mut g = [0.0; NI + 1];
        assert_eq!(b.fmi2GetEventIndicators(c, g.as_mut_ptr(), NI + 1), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2GetEventIndicators: ni = 13: this FMU has 12"
        );
        assert_eq!(g, [0.0; NI + 1], "a refused read writes nothing");
        let mut bad = x;
        bad[3] = f64::NAN;
        assert_eq!(b.fmi2SetContinuousStates(c, bad.as_ptr(), NX), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetContinuousStates: x[3] = NaN is not finite"
        );
        bad[3] = f64::INFINITY;
        assert_eq!(b.fmi2SetContinuousStates(c, bad.as_ptr(), NX), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetContinuousStates: x[3] = inf is not finite"
        );
        for t in [f64::NAN, f64::NEG_INFINITY] {
            assert_eq!(b.fmi2SetTime(c, t), ERROR);
            assert_eq!(
                one_error(&raw),
                format!("fmi2SetTime: time = {t} is not finite")
            );
        }
        assert_eq!(b.fmi2SetContinuousStates(c, std::ptr::null(), NX), ERROR);
        assert_eq!(one_error(&raw), "fmi2SetContinuousStates: x is NULL");
        assert_eq!(b.fmi2GetDerivatives(c, std::ptr::null_mut(), NX), ERROR);
        assert_eq!(one_error(&raw), "fmi2GetDerivatives: derivatives is NULL");
        let nominals = std::ptr::null_mut();
        assert_eq!(b.fmi2GetNominalsOfContinuousStates(c, nominals, NX), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2GetNominalsOfContinuousStates: x_nominal is NULL"
        );
        let mut flag = 0;
        let null = std::ptr::null_mut();
        assert_eq!(b.fmi2CompletedIntegratorStep(c, 1, &mut flag, null), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2CompletedIntegratorStep: enterEventMode or terminateSimulation is NULL"
        );
        assert_eq!(b.fmi2EnterEventMode(c), OK);
        assert_eq!(b.fmi2NewDiscreteStates(c, std::ptr::null_mut()), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2NewDiscreteStates: fmi2EventInfo is NULL"
        );
        // A state or derivative is no input: fmi2SetReal refuses it.
        let vr = raw.vr("state.pinion.left.y");
        assert_eq!(b.fmi2SetReal(c, &vr, 1, &1e-3), ERROR);
        assert!(one_error(&raw).contains("state.pinion.left.y (value reference 300) is a state"));
        // Nor is the time (fmi2SetTime sets it) or an event indicator.
        assert_eq!(b.fmi2SetReal(c, &raw.vr("time"), 1, &1e-3), ERROR);
        assert!(one_error(&raw).contains(
            "time (value reference 0) is the independent variable (SetTime in Model Exchange"
        ));
        assert_eq!(b.fmi2SetReal(c, &raw.vr("event.left.push"), 1, &1.0), ERROR);
        assert!(
            one_error(&raw).contains("event.left.push (value reference 502) is an event indicator")
        );
        assert_eq!(b.fmi2EnterContinuousTimeMode(c), OK);
    }
    assert_eq!(snapshot(&raw, c), before);
    unsafe { b.fmi2FreeInstance(c) };
}

#[test]
fn instantiation_takes_both_interfaces_and_nothing_else() {
    let raw = Raw::new();
    let guid = raw.guid();
    let c = raw.instantiate_as("me", &guid, true, ME);
    assert!(!c.is_null());
    unsafe { raw.binding.fmi2FreeInstance(c) };
    raw.take_log();
    assert!(raw.instantiate_as("other", &guid, true, 2).is_null());
    let log = raw.take_log();
    assert_eq!(log.len(), 1, "{log:#?}");
    assert_eq!(
        log[0].message,
        "fmi2Instantiate: fmuType 2 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
    );
    let wrong = CString::new("{00000000-0000-0000-0000-000000000001}").unwrap();
    assert!(raw
        .instantiate_as("me bad guid", &wrong, true, ME)
        .is_null());
}

/// A saved ME state is the run: set back (and deserialized into a fresh instance) it
/// gives the same states, derivatives and indicators; a Co-Simulation state is refused.
#[test]
fn fmu_state_round_trips_in_model_exchange() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = continuous(&raw, &[], &[]);
    let saved = snapshot(&raw, c);
    let mut state: raw::fmi2FMUstate = std::ptr::null_mut();
    let mut x = [0.0; NX];
    unsafe {
        assert_eq!(b.fmi2GetFMUstate(c, &mut state), OK);
        assert_eq!(b.fmi2GetContinuousStates(c, x.as_mut_ptr(), NX), OK);
        x[0] += 1e-5;
        assert_eq!(b.fmi2SetContinuousStates(c, x.as_ptr(), NX), OK);
        assert_eq!(b.fmi2SetTime(c, 1e-3), OK);
        assert_ne!(snapshot(&raw, c), saved);
        assert_eq!(b.fmi2SetFMUstate(c, state), OK);
        assert_eq!(snapshot(&raw, c), saved);
        let mut size = 0;
        assert_eq!(b.fmi2SerializedFMUstateSize(c, state, &mut size), OK);
        let mut bytes = vec![0 as raw::fmi2Byte; size];
        assert_eq!(
            b.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        let fresh = continuous(&raw, &[("motorTorque", 100.0)], &[]);
        assert_ne!(snapshot(&raw, fresh), saved);
        let mut copy: raw::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            b.fmi2DeSerializeFMUstate(fresh, bytes.as_ptr(), size, &mut copy),
            OK
        );
        assert_eq!(b.fmi2SetFMUstate(fresh, copy), OK);
        assert_eq!(snapshot(&raw, fresh), saved);
        // A Co-Simulation instance takes no Model Exchange state, and the reverse.
        let cs = raw.instantiate("cs", &raw.guid(), true);
        raw.take_log();
        assert_eq!(b.fmi2SetFMUstate(cs, copy), ERROR);
        assert_eq!(
            one_error(&raw),
            "fmi2SetFMUstate: the state was saved by a Model Exchange instance, this one is Co-Simulation"
        );
        assert_eq!(b.fmi2FreeFMUstate(c, &mut state), OK);
        assert_eq!(b.fmi2FreeFMUstate(fresh, &mut copy), OK);
        for i in [c, fresh, cs] {
            b.fmi2FreeInstance(i);
        }
    }
}

/// The locals `state.*` and `der(state.*)` are the continuous states and derivatives (ME),
/// and in Co-Simulation the solver's state: the coordinates equal their outputs.
#[test]
fn state_variables_are_the_continuous_states_and_derivatives() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = continuous(&raw, &[], &[]);
    let (mut x, mut dx) = ([0.0; NX], [0.0; NX]);
    let states: Vec<u32> = (300..324).collect();
    let derivatives: Vec<u32> = (400..424).collect();
    let (mut xs, mut dxs) = ([f64::NAN; NX], [f64::NAN; NX]);
    unsafe {
        assert_eq!(b.fmi2GetContinuousStates(c, x.as_mut_ptr(), NX), OK);
        x[13] += 0.25; // a velocity: the derivative of coordinate 1 follows
        assert_eq!(b.fmi2SetContinuousStates(c, x.as_ptr(), NX), OK);
        assert_eq!(b.fmi2GetDerivatives(c, dx.as_mut_ptr(), NX), OK);
        assert_eq!(b.fmi2GetReal(c, states.as_ptr(), NX, xs.as_mut_ptr()), OK);
        assert_eq!(
            b.fmi2GetReal(c, derivatives.as_ptr(), NX, dxs.as_mut_ptr()),
            OK
        );
    }
    assert_eq!(xs, x);
    assert_eq!(dxs, dx);
    assert_eq!(dx[1], x[13]);
    let cs = raw.instantiate("cs locals", &raw.guid(), true);
    let coordinates: Vec<u32> = (140..152).collect();
    let (mut q, mut q_out) = ([f64::NAN; 12], [f64::NAN; 12]);
    unsafe {
        assert_eq!(b.fmi2SetupExperiment(cs, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(b.fmi2EnterInitializationMode(cs), OK);
        assert_eq!(b.fmi2ExitInitializationMode(cs), OK);
        assert_eq!(b.fmi2DoStep(cs, 0.0, 1e-4, 1), OK);
        assert_eq!(b.fmi2GetReal(cs, states.as_ptr(), 12, q.as_mut_ptr()), OK);
        assert_eq!(
            b.fmi2GetReal(cs, coordinates.as_ptr(), 12, q_out.as_mut_ptr()),
            OK
        );
        b.fmi2FreeInstance(c);
        b.fmi2FreeInstance(cs);
    }
    assert_eq!(q, q_out);
    assert!(q.iter().any(|v| *v != 0.0));
}
