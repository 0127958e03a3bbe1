//! `meshStiffness = iso6336` through the packaged FMU (docs/model.md section 11):
//! `mesh.left.k` over one mesh period against K_mean and the contact-line series, and
//! the refused geometries with their messages, the instance otherwise unchanged.

use crate::fmu3_support::*;
use crate::fmu_support::{import, vr};
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiInstance, FmiStatus};
use std::f64::consts::PI;

const WARNING: fmi_sys::fmi3::fmi3Status = fmi_sys::fmi3::fmi3Status_fmi3Warning;
const ISO6336: i32 = 2;
const TIME: i32 = 2;
/// Samples per mesh period.
const N: usize = 64;

#[test]
fn stiffness_over_a_mesh_period_is_the_series() {
    let import = import();
    let mut instance = import
        .instantiate_cs("iso6336", false, false)
        .expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).expect("init");
    instance
        .set_integer(
            &[vr(&import, "meshStiffness"), vr(&import, "meshPhase")],
            &[ISO6336, TIME],
        )
        .expect("set enumerations");
    // Balanced torques: the speed stays the nominal one.
    instance
        .set_real(&[vr(&import, "phi_k_l")], &[0.4])
        .expect("phi_k_l");
    FmiInstance::exit_initialization_mode(&mut instance).expect("exit init");
    let names = ["K_mean", "eps_alpha", "eps_beta", "w_h", "K_mn"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(&import, n)).collect();
    let mut v = [0.0; 5];
    instance.get_real(&vrs, &mut v).expect("calculated");
    let [k_mean, eps_a, eps_b, w_h, k_mn] = v;
    assert!((k_mean / k_mn - 1.1).abs() < 0.01, "K_mean {k_mean}");
    let period = 2.0 * PI / w_h;
    let h = period / N as f64;
    let k_vr = [vr(&import, "mesh.left.k")];
    let mut t = 0.0;
    // A few periods in, then one period sampled.
    for _ in 0..(3 * N) {
        instance.do_step(t, h, true).expect("do_step");
        t += h;
    }
    let mut samples = Vec::with_capacity(N);
    for _ in 0..N {
        let mut k = [0.0];
        instance.get_real(&k_vr, &mut k).expect("k");
        samples.push((t, k[0]));
        instance.do_step(t, h, true).expect("do_step");
        t += h;
    }
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / N as f64;
    assert!(
        (mean - k_mean).abs() < 1e-3 * k_mean,
        "mean {mean} vs K_mean {k_mean}"
    );
    let sinc = |u: f64| (PI * u).sin() / (PI * u);
    for k in 1..=5 {
        // c_k = (1/N) sum k(t) e^(-i k (w_h t + phi_k)); the series' c_k is
        // K_mean sinc(k eps_alpha) sinc(k eps_beta) e^(-i pi k (eps_alpha + eps_beta)).
        let (mut re, mut im) = (0.0, 0.0);
        for &(t, value) in &samples {
            let (s, c) = (k as f64 * (w_h * t + 0.4)).sin_cos();
            re += value * c / N as f64;
            im -= value * s / N as f64;
        }
        let amplitude = k_mean * sinc(k as f64 * eps_a) * sinc(k as f64 * eps_b);
        let (s, c) = (PI * k as f64 * (eps_a + eps_b)).sin_cos();
        let err = (re - amplitude * c).hypot(im + amplitude * s);
        assert!(
            err < 1e-3 * k_mean,
            "harmonic {k}: ({re}, {im}) vs {amplitude} at -{} rad",
            PI * k as f64 * (eps_a + eps_b)
        );
        if k == 1 {
            assert!((2.0 * re.hypot(im) / k_mean - 0.168).abs() < 1e-3);
        }
    }
    FmiInstance::terminate(&mut instance).expect("terminate");
}

/// A refused geometry: the Float64 and the Integer parameters set, the message's start.
type Refusal<'a> = (&'a [(&'a str, f64)], &'a [(&'a str, i64)], &'a str);

/// Each refused geometry: fmi3ExitInitializationMode answers Error with a message naming
/// the quantity and its value; the serialized instance differs from the one before only
/// in its phase (initialization mode -> error), and it goes back to it by fmi3SetFMUState.
#[test]
fn refused_geometry_changes_nothing_but_the_phase() {
    let cases: [Refusal; 4] = [
        (
            &[("h_aP", 0.4)],
            &[],
            "parameter eps_alpha: transverse contact ratio eps_alpha = 0.7291 is below 1",
        ),
        (
            &[("x_p", 2.0)],
            &[],
            "parameter x_p: the pinion's tooth is pointed: transverse tip thickness s_at = -0.65",
        ),
        (
            &[("beta", 0.0)],
            &[("z_p", 14), ("z_g", 200)],
            "parameter x_p: root interference: the gear's tip reaches 1.2836 mm below",
        ),
        (
            &[("beta", 0.0)],
            &[("z_p", 14), ("z_g", 14)],
            "parameter x_p: the pinion is undercut: x_p = 0 is below x_min",
        ),
    ];
    let raw = Raw3::new();
    let b = &raw.binding;
    for (reals, integers, expected) in cases {
        let c = raw.instantiate_cs(Cs::default());
        unsafe {
            assert_eq!(
                b.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                OK
            );
            for (name, value) in reals {
                assert_eq!(b.fmi3SetFloat64(c, &raw.vr(name), 1, value, 1), OK);
            }
            for (name, value) in integers.iter().chain(&[("meshStiffness", 2)]) {
                let set = if *name == "meshStiffness" {
                    b.fmi3SetInt64(c, &raw.vr(name), 1, value, 1)
                } else {
                    let v = *value as i32;
                    b.fmi3SetInt32(c, &raw.vr(name), 1, &v, 1)
                };
                assert_eq!(set, OK, "{name}");
            }
            let before = raw.snapshot(c);
            let mut state: fmi_sys::fmi3::fmi3FMUState = std::ptr::null_mut();
            assert_eq!(b.fmi3GetFMUState(c, &mut state), OK);
            raw.take_log();
            assert_eq!(b.fmi3ExitInitializationMode(c), ERROR, "{expected}");
            let message = raw.one_error();
            assert!(
                message.starts_with(&format!("fmi3ExitInitializationMode: {expected}")),
                "{message}"
            );
            let after = raw.snapshot(c);
            assert_eq!(before.len(), after.len());
            let differing: Vec<usize> = (0..before.len())
                .filter(|&i| before[i] != after[i])
                .collect();
            assert_eq!(differing.len(), 1, "{expected}: {differing:?}");
            assert_eq!(b.fmi3SetFMUState(c, state), OK);
            assert!(raw.snapshot(c) == before, "{expected}: restored");
            assert_eq!(b.fmi3FreeFMUState(c, &mut state), OK);
        }
        raw.free(c);
    }
}

/// Outside the ISO regression's validity the stiffness is computed, with a warning.
#[test]
fn validity_limits_are_warnings() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    unsafe {
        assert_eq!(
            b.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            OK
        );
        let beta = 32f64.to_radians();
        assert_eq!(b.fmi3SetFloat64(c, &raw.vr("beta"), 1, &beta, 1), OK);
        assert_eq!(b.fmi3SetInt64(c, &raw.vr("meshStiffness"), 1, &2, 1), OK);
        raw.take_log();
        assert_eq!(b.fmi3ExitInitializationMode(c), WARNING);
        let log = raw.take_log();
        assert!(
            log.iter().any(|l| l.status == WARNING
                && l.category == "logStatusWarning"
                && l.message.contains("beta = 32.000 deg is above 30 deg")),
            "{log:#?}"
        );
    }
    assert!(raw.get_f64(c, "K_mean") > 0.0);
    assert_eq!(raw.step(c, 0.0, 1e-4), OK);
    raw.free(c);
}

/// FMU states under `iso6336`: the steps after fmi2SetFMUstate repeat bit for bit, and a
/// serialized state continues in a fresh instance set to `given` (the state brings its
/// parameters along).
#[test]
fn fmu_state_repeats_the_steps_in_iso6336() {
    let import = import();
    let names = ["mesh.left.F", "mesh.left.k", "gear.left.y", "pinion.w"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(&import, n)).collect();
    let read = |instance: &mut fmi::fmi2::instance::InstanceCS| {
        let mut v = [0.0; 4];
        instance.get_real(&vrs, &mut v).expect("get_real");
        v
    };
    let mut instance = import
        .instantiate_cs("iso6336 state", false, false)
        .expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).expect("init");
    instance
        .set_integer(&[vr(&import, "meshStiffness")], &[ISO6336])
        .expect("meshStiffness");
    FmiInstance::exit_initialization_mode(&mut instance).expect("exit init");
    let h = 1e-4;
    let steps = |instance: &mut fmi::fmi2::instance::InstanceCS, from: usize, n: usize| {
        for k in from..from + n {
            instance.do_step(k as f64 * h, h, true).expect("do_step");
        }
    };
    steps(&mut instance, 0, 20);
    let state = instance.get_fmu_state().expect("get_fmu_state");
    let bytes = instance.serialize_fmu_state(&state).expect("serialize");
    steps(&mut instance, 20, 15);
    let first = read(&mut instance);
    instance.set_fmu_state(&state).ok().expect("set_fmu_state");
    steps(&mut instance, 20, 15);
    assert_eq!(read(&mut instance), first);
    let mut fresh = import
        .instantiate_cs("fresh", false, false)
        .expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut fresh, None, 0.0, None).expect("init");
    FmiInstance::exit_initialization_mode(&mut fresh).expect("exit init");
    let restored = fresh.deserialize_fmu_state(&bytes).expect("deserialize");
    fresh.set_fmu_state(&restored).ok().expect("set_fmu_state");
    let mut stiffness = [0];
    fresh
        .get_integer(&[vr(&import, "meshStiffness")], &mut stiffness)
        .expect("get_integer");
    assert_eq!(stiffness, [ISO6336]);
    steps(&mut fresh, 20, 15);
    assert_eq!(read(&mut fresh), first);
}
