//! docs/fmi.md, "Model Exchange" and "FMI 3.0": the FMI 3.0 Model Exchange state machine
//! and the functions of one interface called on an instance of the other, through the raw
//! exports of the packaged FMI 3.0 archive (tests/support/fmu3.rs): each refusal with its
//! status, its logged message and the serialized instance unchanged.

use crate::fmu3_support::*;
use crate::refused;
use std::ptr::null_mut;

#[test]
fn each_interface_refuses_the_other_interfaces_functions() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    raw.initialize(c, &[]);
    let (mut x, mut n, mut flag) = ([0.0; 24], 0usize, false);
    let me_only = |f: &str| format!("{f}: Model Exchange only; this instance is Co-Simulation");
    {
        refused!(raw, c, b.fmi3SetTime(c, 0.0), me_only("fmi3SetTime"));
        refused!(
            raw,
            c,
            b.fmi3SetContinuousStates(c, x.as_ptr(), 24),
            me_only("fmi3SetContinuousStates")
        );
        refused!(
            raw,
            c,
            b.fmi3GetContinuousStateDerivatives(c, x.as_mut_ptr(), 24),
            me_only("fmi3GetContinuousStateDerivatives")
        );
        refused!(
            raw,
            c,
            b.fmi3GetEventIndicators(c, x.as_mut_ptr(), 12),
            me_only("fmi3GetEventIndicators")
        );
        refused!(
            raw,
            c,
            b.fmi3GetContinuousStates(c, x.as_mut_ptr(), 24),
            me_only("fmi3GetContinuousStates")
        );
        refused!(
            raw,
            c,
            b.fmi3GetNominalsOfContinuousStates(c, x.as_mut_ptr(), 24),
            me_only("fmi3GetNominalsOfContinuousStates")
        );
        refused!(
            raw,
            c,
            b.fmi3GetNumberOfEventIndicators(c, &mut n),
            me_only("fmi3GetNumberOfEventIndicators")
        );
        refused!(
            raw,
            c,
            b.fmi3GetNumberOfContinuousStates(c, &mut n),
            me_only("fmi3GetNumberOfContinuousStates")
        );
        refused!(
            raw,
            c,
            b.fmi3EnterContinuousTimeMode(c),
            me_only("fmi3EnterContinuousTimeMode")
        );
        refused!(
            raw,
            c,
            b.fmi3CompletedIntegratorStep(c, true, &mut flag, &mut flag),
            me_only("fmi3CompletedIntegratorStep")
        );
    }
    assert_eq!(n, 0, "nothing written");
    assert_eq!(raw.step(c, 0.0, 1e-4), OK);
    raw.free(c);
    let c = raw.instantiate_me();
    raw.initialize(c, &[]);
    let cs_only = |f: &str| format!("{f}: Co-Simulation only; this instance is Model Exchange");
    let vr = raw.vr("pinion.w");
    unsafe {
        refused!(raw, c, raw.step(c, 0.0, 1e-4), cs_only("fmi3DoStep"));
        refused!(raw, c, b.fmi3EnterStepMode(c), cs_only("fmi3EnterStepMode"));
        refused!(
            raw,
            c,
            b.fmi3GetOutputDerivatives(c, &vr, 1, &1, x.as_mut_ptr(), 1),
            cs_only("fmi3GetOutputDerivatives")
        );
        assert_eq!(b.fmi3EnterContinuousTimeMode(c), OK);
    }
    raw.free(c);
}

#[test]
fn model_exchange_calls_in_wrong_states_or_with_wrong_counts_are_refused() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_me();
    let mut x = [0.0; 25];
    let mut flag = false;
    unsafe {
        let m = "fmi3SetTime: not allowed in state instantiated";
        refused!(raw, c, b.fmi3SetTime(c, 0.0), m);
        let m = "fmi3GetContinuousStates: not allowed in state instantiated";
        refused!(raw, c, b.fmi3GetContinuousStates(c, x.as_mut_ptr(), 24), m);
        raw.initialize(c, &[]);
        let m = "fmi3SetContinuousStates: not allowed in state eventMode";
        refused!(raw, c, b.fmi3SetContinuousStates(c, x.as_ptr(), 24), m);
        let m = "fmi3CompletedIntegratorStep: not allowed in state eventMode";
        refused!(
            raw,
            c,
            b.fmi3CompletedIntegratorStep(c, true, &mut flag, &mut flag),
            m
        );
        assert_eq!(b.fmi3EnterContinuousTimeMode(c), OK);
        raw.take_log();
        let m = "fmi3UpdateDiscreteStates: not allowed in state continuousTimeMode";
        refused!(raw, c, update_discrete_states(&raw, c), m);
        let m = "fmi3EnterContinuousTimeMode: not allowed in state continuousTimeMode";
        refused!(raw, c, b.fmi3EnterContinuousTimeMode(c), m);
        assert_eq!(b.fmi3GetContinuousStates(c, x.as_mut_ptr(), 24), OK);
        let m = "fmi3GetContinuousStates: nx = 25: this FMU has 24";
        refused!(raw, c, b.fmi3GetContinuousStates(c, x.as_mut_ptr(), 25), m);
        let m = "fmi3GetEventIndicators: ni = 5: this FMU has 12";
        refused!(raw, c, b.fmi3GetEventIndicators(c, x.as_mut_ptr(), 5), m);
        let m = "fmi3GetContinuousStateDerivatives: derivatives is NULL";
        refused!(
            raw,
            c,
            b.fmi3GetContinuousStateDerivatives(c, null_mut(), 24),
            m
        );
        let mut y = x;
        y[3] = f64::NAN;
        let m = "fmi3SetContinuousStates: x[3] = NaN is not finite";
        refused!(raw, c, b.fmi3SetContinuousStates(c, y.as_ptr(), 24), m);
        let m = "fmi3SetTime: time = inf is not finite";
        refused!(raw, c, b.fmi3SetTime(c, f64::INFINITY), m);
        let m = "fmi3CompletedIntegratorStep: enterEventMode or terminateSimulation is NULL";
        refused!(
            raw,
            c,
            b.fmi3CompletedIntegratorStep(c, true, null_mut(), &mut flag),
            m
        );
        assert_eq!(b.fmi3SetContinuousStates(c, x.as_ptr(), 24), OK);
    }
    raw.free(c);
}
