//! Grazing onset (docs/orbits.md section 9): where the continuation finds contact loss
//! beginning and ending, against the permanent-contact prediction of docs/model.md
//! section 10 (check 6's no-impact boundary, here of the full model): the teeth first
//! separate where the least deflection of the permanent-contact orbit reaches b_n.

use crate::support::*;
use double_helical_gear::model::mesh::{N_SWITCHES, SWITCHES_PER_HELIX, SWITCH_DRIVE};
use double_helical_gear::model::{ContactLaw, ContactMode, GearModel, Params, Torques};
use double_helical_gear::orbits::{
    BifurcationKind, Continuation, ContinuationSettings, VibrationCoordinates,
};
use nalgebra::Complex;

/// The linear case: constant stiffness (K_ma = 0) and a transmission error of amplitude
/// `e_a` on both helices, the `paper` law, the time phase.
fn linear(rpm: f64, e_a: f64) -> Params {
    Params {
        k_ma: 0.0,
        e_a_l: e_a,
        e_a_r: e_a,
        ..paper(rpm, ContactLaw::Paper)
    }
}

/// The least of delta_i - b_n over the mesh period of the permanent-contact orbit (the
/// harmonic solution of the linear case, `harmonic_parts`), the smaller of the two
/// helices, over b_n. The switching function g_i = delta_i - b_n is affine in the state
/// and the transmission error harmonic, so along the orbit g_i(t) = m_i + a_i cos(w_h t)
/// + b_i sin(w_h t), read at 0, T/4 and T/2; its least value is m_i - sqrt(a_i^2 + b_i^2).
fn least_margin(p: &Params, torques: Torques, c: &VibrationCoordinates) -> f64 {
    let model = GearModel::loaded(p.clone(), Some(torques.motor)).unwrap();
    let (steady, z, _) = harmonic_parts(&model, c, torques);
    let w = model.geometry().w_h;
    let period = 2.0 * std::f64::consts::PI / w;
    let g = |t: f64| {
        let phase = Complex::new(0.0, w * t).exp();
        let x = &steady + z.map(|v| (v * phase).re);
        let y = c.vibration_state(&x);
        let mut g = [0.0; N_SWITCHES];
        model.switching_functions(t, &y, [ContactMode::Drive; 2], &mut g);
        [0, 1].map(|i| g[SWITCHES_PER_HELIX * i + SWITCH_DRIVE])
    };
    let (g0, g1, g2) = (g(0.0), g(0.25 * period), g(0.5 * period));
    let least = (0..2)
        .map(|i| {
            let m = 0.5 * (g0[i] + g2[i]);
            let (a, b) = (0.5 * (g0[i] - g2[i]), g1[i] - m);
            m - a.hypot(b)
        })
        .fold(f64::INFINITY, f64::min);
    least / p.b_n
}

/// The speed (rpm) in [lo, hi] where `margin` changes sign, by bisection to 1e-12.
fn root(margin: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let below = margin(lo) < 0.0;
    while hi - lo > 1e-12 * hi {
        let mid = 0.5 * (lo + hi);
        if (margin(mid) < 0.0) == below {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The linear case with the transmission error that puts the permanent-contact
/// prediction's onset of contact loss at 4300 rpm (the margin is the mean deflection's
/// over b_n less an amplitude linear in e_a). The prediction: the least margin of the
/// harmonic orbit changes sign at s1 (contact loss begins, scanning up from 3600 rpm in
/// 1 rpm steps) and back at s2 (it ends). The period-1 branch continued from 3600 rpm
/// to s2 + 400 rpm locates a grazing at each, within 1e-4 relative of s1 and s2
/// (measured 4.7e-8 and 6.9e-8: e_a = 6.656 um, s1 = 4300.0000, s2 = 5119.6690 rpm);
/// its orbits before the first grazing and after the last have no switch, and some
/// between have.
#[test]
fn grazings_are_the_permanent_contact_boundary() {
    let torques = Torques::default();
    let probe = linear(4300.0, 1e-6);
    let model = GearModel::loaded(probe.clone(), Some(torques.motor)).unwrap();
    let c = VibrationCoordinates::new(&model).unwrap();
    let unit = least_margin(&linear(4300.0, 0.0), torques, &c);
    let per_um = unit - least_margin(&probe, torques, &c);
    let e_a = 1e-6 * unit / per_um;
    let margin = |rpm: f64| least_margin(&linear(rpm, e_a), torques, &c);
    let mut rpm = 3600.0;
    assert!(margin(rpm) > 0.0, "permanent contact at 3600 rpm");
    while margin(rpm + 1.0) > 0.0 {
        rpm += 1.0;
        assert!(rpm < 4400.0, "no onset below 4400 rpm");
    }
    let s1 = root(&margin, rpm, rpm + 1.0);
    rpm += 1.0;
    while margin(rpm + 1.0) < 0.0 {
        rpm += 1.0;
        assert!(rpm < 9000.0, "contact loss up to 9000 rpm");
    }
    let s2 = root(&margin, rpm, rpm + 1.0);
    println!(
        "e_a = {:.4} um: contact loss predicted from {s1:.4} to {s2:.4} rpm",
        e_a * 1e6
    );
    assert!((s1 - 4300.0).abs() < 1e-3, "{s1}");

    let settings = ContinuationSettings {
        from: 3600.0 * RPM,
        to: (s2 + 400.0) * RPM,
        max_points: 400,
        ..ContinuationSettings::default()
    };
    let cont = Continuation::new(linear(3600.0, e_a), torques, settings).unwrap();
    let branch = &cont.diagram(1, &mut |_| {}).unwrap()[0];
    let grazings: Vec<f64> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Grazing && b.point.is_some())
        .map(|b| b.speed / RPM)
        .collect();
    println!(
        "{} points, grazings located at {grazings:?} rpm; {}",
        branch.points.len(),
        branch.end
    );
    for s in [s1, s2] {
        let nearest = grazings
            .iter()
            .copied()
            .min_by(|a, b| (a - s).abs().total_cmp(&(b - s).abs()))
            .expect("a located grazing");
        let error = (nearest - s).abs() / s;
        println!("predicted {s:.4} rpm, continuation {nearest:.4} rpm: {error:.2e} relative");
        assert!(error < 1e-4, "{s} against {nearest}: {error:e}");
    }
    // Along the branch: no switch before the first grazing and after the last (between
    // them the contact-loss branch bends back below s1: the softening of docs/orbits.md
    // section 8).
    let located: Vec<usize> = branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Grazing && b.point.is_some())
        .map(|b| b.after)
        .collect();
    let (first, last) = (located[0], *located.last().unwrap());
    for (k, p) in branch.points.iter().enumerate() {
        if k < first || k >= last {
            let rpm = p.speed / RPM;
            assert!(p.orbit.flow.switches.is_empty(), "{rpm} rpm: contact loss");
        }
    }
    assert!(branch
        .points
        .iter()
        .any(|p| !p.orbit.flow.switches.is_empty()));
}
