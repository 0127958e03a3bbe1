//! docs/fmi.md, "Output derivatives": fmi2GetRealOutputDerivatives (FMI 2.0
//! Co-Simulation, maxOutputDerivativeOrder = 1) answers the first derivatives of every
//! Real output, the same bits as fmi3GetOutputDerivatives of an FMI 3.0 instance on the
//! same schedule; order 2, an input and a Model Exchange instance are refused.

use crate::fmu3_support::Raw3;
use crate::fmu_misuse::{initialized, one_error, ERROR, OK};
use crate::fmu_support::Raw;
use double_helical_gear::fmi::table::{Kind, VARIABLES};
use fmi_sys::fmi2 as raw;

/// Every Real output's name and value reference (the Integer contact states are none).
fn real_outputs() -> Vec<(&'static str, u32)> {
    VARIABLES
        .iter()
        .filter(|v| matches!(v.kind, Kind::RealOutput(_)))
        .map(|v| (v.name, v.vr))
        .collect()
}

#[test]
fn fmi2_output_derivatives_equal_fmi3s() {
    let raw = Raw::new();
    let b = &raw.binding;
    let outputs = real_outputs();
    assert!(outputs.len() > 40, "{} Real outputs", outputs.len());
    let vrs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
    let c2 = initialized(&raw, &[]);
    let raw3 = Raw3::new();
    let c3 = raw3.instantiate_cs(Default::default());
    raw3.initialize(c3, &[]);
    let (step, steps) = (1e-4, 30);
    for n in 0..steps {
        let t = n as f64 * step;
        assert_eq!(unsafe { b.fmi2DoStep(c2, t, step, 1) }, OK);
        assert_eq!(raw3.step(c3, t, step), OK);
    }
    let mut fmi2 = vec![f64::NAN; vrs.len()];
    let mut fmi3 = vec![f64::NAN; vrs.len()];
    let orders = vec![1; vrs.len()];
    unsafe {
        let status = b.fmi2GetRealOutputDerivatives(
            c2,
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            fmi2.as_mut_ptr(),
        );
        assert_eq!(status, OK, "{:?}", raw.take_log());
        let status = raw3.binding.fmi3GetOutputDerivatives(
            c3,
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            fmi3.as_mut_ptr(),
            vrs.len(),
        );
        assert_eq!(status, OK, "{:?}", raw3.take_log());
    }
    for (i, (name, _)) in outputs.iter().enumerate() {
        assert!(fmi2[i].is_finite(), "{name}: {}", fmi2[i]);
        assert_eq!(
            fmi2[i].to_bits(),
            fmi3[i].to_bits(),
            "{name}: {} vs {}",
            fmi2[i],
            fmi3[i]
        );
    }
    // Not all zero: the mesh force moves at 5000 rpm.
    let at = outputs.iter().position(|o| o.0 == "mesh.left.F").unwrap();
    println!(
        "{} Real outputs' derivatives equal in FMI 2.0 and 3.0; d(mesh.left.F)/dt = {:e} N/s",
        outputs.len(),
        fmi2[at]
    );
    assert!(fmi2[at] != 0.0);
    unsafe { b.fmi2FreeInstance(c2) };
    raw3.free(c3);
}

#[test]
fn fmi2_output_derivatives_refuse_order_2_inputs_and_model_exchange() {
    let raw = Raw::new();
    let b = &raw.binding;
    let c = initialized(&raw, &[]);
    let force = raw.vr("mesh.left.F");
    let mut value = 0.0;
    unsafe {
        assert_eq!(
            b.fmi2GetRealOutputDerivatives(c, &force, 1, &2, &mut value),
            ERROR
        );
        assert_eq!(
            one_error(&raw),
            "fmi2GetRealOutputDerivatives: mesh.left.F: order 2, but maxOutputDerivativeOrder = 1"
        );
        let torque = raw.vr("motorTorque");
        assert_eq!(
            b.fmi2GetRealOutputDerivatives(c, &torque, 1, &1, &mut value),
            ERROR
        );
        assert!(one_error(&raw).contains("motorTorque (value reference 1) is no Real output"));
        assert_eq!(
            b.fmi2GetRealOutputDerivatives(c, &force, 1, &1, &mut value),
            OK
        );
        b.fmi2FreeInstance(c);
        let me = raw.instantiate_as("me", &raw.guid(), true, raw::fmi2Type_fmi2ModelExchange);
        assert!(!me.is_null());
        raw.take_log();
        assert_eq!(
            b.fmi2GetRealOutputDerivatives(me, &force, 1, &1, &mut value),
            ERROR
        );
        assert_eq!(
            one_error(&raw),
            "fmi2GetRealOutputDerivatives: Co-Simulation only; this instance is Model Exchange"
        );
        b.fmi2FreeInstance(me);
    }
}
