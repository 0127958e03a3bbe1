//! Sliding friction at the teeth (docs/model.md section 12) as pure functions: the loss
//! of quasi-static rolling against Ohlendorf's loss factor (ISO/TR 14179-2) and the
//! even-load value of a helical gear of integer overlap, the sign change at the pitch
//! point, the closed-form integrals against sampling, and the refused inputs.

use double_helical_gear::model::friction::{Friction, SpurLines};
use double_helical_gear::model::involute::Involute;
use double_helical_gear::model::{FrictionLaw, GearModel, Params};
use double_helical_gear::pair::Pair;
use std::f64::consts::PI;

const MU: f64 = 0.05;

fn constant(p: Params) -> Params {
    Params {
        friction_law: FrictionLaw::Constant,
        mu: MU,
        ..p
    }
}

/// The mean loss of quasi-static rolling (rigid speeds, a constant normal force per helix)
/// over one mesh period, as a fraction of mu T_p w_p: the midpoint rule over the phase.
fn loss_factor(p: &Params) -> f64 {
    let friction = Friction::new(p);
    let g = Involute::new(p);
    let (w_p, force) = (100.0, 1000.0);
    let w_g = w_p * g.r_b[0] / g.r_b[1];
    let n = 200_000;
    let mut loss = 0.0;
    for k in 0..n {
        let sigma = (k as f64 + 0.5) / n as f64;
        let lines = friction.spur_lines_at(sigma, w_p, w_g);
        let f = friction.frictions(
            [sigma; 2],
            Pair::splat(force),
            Pair::splat(w_p),
            Pair::splat(w_g),
            &[lines; 2],
        );
        loss += f.loss.to_array()[0] / n as f64;
    }
    // One helix carries F: its share of the pinion torque, as the model's equations take
    // it (docs/model.md section 4), F cos(beta) r_b.
    let t_p = force * p.beta.cos() * g.r_b[0];
    loss / (MU * t_p * w_p)
}

/// Ohlendorf's terms: u, eps_1 and eps_2 (the path before and after the pitch point over
/// p_bt) and the prefactor pi (u + 1) / (z_p u cos(beta_b)).
fn ohlendorf(p: &Params) -> (f64, f64, f64, f64) {
    let g = Involute::new(p);
    let u = f64::from(p.z_g) / f64::from(p.z_p);
    let tangents = g.a_w * g.alpha_wt.sin();
    let pitch = tangents * g.r_b[0] / (g.r_b[0] + g.r_b[1]);
    let eps_1 = (pitch - g.flank_start[0]) / g.p_bt;
    let eps_2 = g.eps_alpha - eps_1;
    let prefactor = PI * (u + 1.0) / (f64::from(p.z_p) * u * g.beta_b.cos());
    (prefactor, eps_1, eps_2, g.eps_alpha)
}

#[test]
fn quasi_static_loss_of_a_spur_gear_is_ohlendorfs() {
    let p = constant(Params {
        beta: 0.0,
        ..Params::default()
    });
    let (prefactor, e1, e2, ea) = ohlendorf(&p);
    let h_v = prefactor * (1.0 - ea + e1 * e1 + e2 * e2);
    let ours = loss_factor(&p);
    println!("spur: H_V = {h_v:.6} (eps_1 {e1:.4}, eps_2 {e2:.4}), the model's mean loss / (mu T_p w_p) = {ours:.6}");
    assert!((ours / h_v - 1.0).abs() < 0.01, "{ours} against {h_v}");
}

#[test]
fn quasi_static_loss_of_a_helical_gear_of_integer_overlap_is_the_even_load_value() {
    let base = Params::default();
    // eps_beta = b sin(beta) / (pi m_n) = 1 for one helix.
    let b = PI * base.m_n / base.beta.sin();
    let p = constant(Params {
        face_width: 2.0 * b,
        ..base
    });
    let g = Involute::new(&p);
    assert!((g.eps_beta - 1.0).abs() < 1e-12, "{}", g.eps_beta);
    let (prefactor, e1, e2, ea) = ohlendorf(&p);
    let even = prefactor * (e1 * e1 + e2 * e2) / ea;
    let ours = loss_factor(&p);
    println!("helical, eps_beta = 1: even load {even:.6}, the model's {ours:.6}");
    assert!((ours / even - 1.0).abs() < 0.01, "{ours} against {even}");
}

#[test]
fn the_papers_gear_lies_between_the_two() {
    let p = constant(Params::default());
    let (prefactor, e1, e2, ea) = ohlendorf(&p);
    let h_v = prefactor * (1.0 - ea + e1 * e1 + e2 * e2);
    let even = prefactor * (e1 * e1 + e2 * e2) / ea;
    let ours = loss_factor(&p);
    println!(
        "the paper's gear (eps_alpha {ea:.4}, eps_beta {:.4}): the model's {ours:.6}, spur H_V {h_v:.6}, even load {even:.6}",
        Involute::new(&p).eps_beta
    );
    let (lo, hi) = (h_v.min(even), h_v.max(even));
    assert!(ours > lo && ours < hi, "{ours} outside {lo}..{hi}");
}

#[test]
fn the_friction_of_a_line_changes_sign_exactly_at_the_pitch_point() {
    let p = constant(Params {
        beta: 0.0,
        ..Params::default()
    });
    let friction = Friction::new(&p);
    let g = Involute::new(&p);
    let (w_p, w_g) = (523.0, 523.0 * g.r_b[0] / g.r_b[1] * 1.003);
    // The pitch point of these speeds: w_p rho_p = w_g rho_g, rho_p + rho_g = T1T2.
    let tangents = g.a_w * g.alpha_wt.sin();
    let rho_pitch = w_g * tangents / (w_p + w_g);
    // Line 0 at rho_p = start + p_bt sigma: at the pitch point for sigma*.
    let sigma_pitch = (rho_pitch - g.flank_start[0]) / g.p_bt;
    let torque = |sigma: f64| {
        let lines = friction.spur_lines_at(sigma, w_p, w_g);
        let one = SpurLines {
            left: lines.entered - 1,
            ..lines
        };
        let f = friction.frictions(
            [sigma; 2],
            Pair::splat(1000.0),
            Pair::splat(w_p),
            Pair::splat(w_g),
            &[one; 2],
        );
        (f.pinion_torque.to_array()[0], f.force.to_array()[0])
    };
    let eps = 1e-12;
    let (before, after) = (torque(sigma_pitch - eps), torque(sigma_pitch + eps));
    println!(
        "at the pitch point -+ 1e-12 p_bt: T_fp {:.4} / {:.4} N m, F_f {:.3} / {:.3} N",
        before.0, after.0, before.1, after.1
    );
    // Approach: the pinion's flank slower, friction drives the pinion; recess: brakes it.
    assert!(before.0 > 0.0 && after.0 < 0.0);
    assert!(before.1 < 0.0 && after.1 > 0.0);
    assert!((before.1 + after.1).abs() < 1e-9 * MU * 1000.0);
}

#[test]
fn the_helical_integrals_equal_a_sampling_of_the_lines() {
    let p = constant(Params::default());
    let friction = Friction::new(&p);
    let g = Involute::new(&p);
    let tangents = g.a_w * g.alpha_wt.sin();
    let spread = g.b * g.beta_b.tan();
    for (sigma, w_p, ratio) in [(0.13, 523.0, 1.0), (7.71, 510.0, 1.02), (3.5, 530.0, 0.97)] {
        let w_g = w_p * g.r_b[0] / g.r_b[1] * ratio;
        let f = friction.frictions(
            [sigma, sigma + 0.4],
            Pair::splat(1000.0),
            Pair::splat(w_p),
            Pair::splat(w_g),
            &[SpurLines::default(); 2],
        );
        // Sampling: each line an interval of x in [0, g_alpha], its leading end at
        // p_bt (frac(sigma) + m), the load F over the total length.
        let sampled = |s: f64| {
            let frac = s - s.floor();
            let n = 3_200_000;
            let (mut length, mut tp, mut tg, mut ff) = (0.0, 0.0, 0.0, 0.0);
            for m in 0..6 {
                let lead = g.p_bt * (frac + m as f64);
                let (lo, hi) = ((lead - spread).max(0.0), lead.min(g.g_alpha));
                if hi <= lo {
                    continue;
                }
                let dx = (hi - lo) / n as f64;
                for k in 0..n {
                    let x = lo + (k as f64 + 0.5) * dx;
                    let rho_p = g.flank_start[0] + x;
                    let rho_g = tangents - rho_p;
                    let sign = (w_p * rho_p - w_g * rho_g).signum();
                    length += dx;
                    ff += sign * dx;
                    tp -= sign * rho_p * dx;
                    tg += sign * rho_g * dx;
                }
            }
            let q = MU * 1000.0 / length;
            [ff * q, tp * q, tg * q]
        };
        for (lane, s) in [sigma, sigma + 0.4].into_iter().enumerate() {
            let want = sampled(s);
            let got = [
                f.force.to_array()[lane],
                f.pinion_torque.to_array()[lane],
                f.gear_torque.to_array()[lane],
            ];
            let scale = MU * 1000.0 * tangents;
            for (w, v) in want.iter().zip(got) {
                assert!(
                    (w - v).abs() < 1e-5 * scale,
                    "sigma {s}: {got:?} against sampled {want:?}"
                );
            }
            let loss = -(got[1] * w_p + got[2] * w_g);
            assert!((f.loss.to_array()[lane] - loss).abs() < 1e-12 * loss.abs() + 1e-12);
        }
    }
}

#[test]
fn bad_friction_inputs_are_refused_by_name() {
    type Change = fn(&mut Params);
    let cases: [(&str, Change); 8] = [
        ("mu", |p| p.mu = -0.01),
        ("mu", |p| p.mu = f64::NAN),
        ("mu", |p| p.mu = f64::INFINITY),
        ("oilViscosity", |p| p.oil_viscosity = -1e-3),
        ("oilViscosity", |p| p.oil_viscosity = f64::NAN),
        ("roughness", |p| p.roughness = -1e-7),
        ("roughness", |p| p.roughness = f64::INFINITY),
        ("lubricantFactor", |p| p.lubricant_factor = -1.0),
    ];
    for (name, bad) in cases {
        let mut p = constant(Params::default());
        bad(&mut p);
        let e = GearModel::new(p).unwrap_err();
        assert_eq!(e.parameter, name, "{e}");
        assert!(
            e.message.contains(">= 0") || e.message.contains("finite"),
            "{e}"
        );
    }
    let zero_viscosity = Params {
        friction_law: FrictionLaw::Iso14179,
        oil_viscosity: 0.0,
        ..Params::default()
    };
    assert_eq!(
        GearModel::new(zero_viscosity).unwrap_err().parameter,
        "oilViscosity"
    );
}

#[test]
fn the_iso_coefficient_follows_load_and_speed() {
    let p = Params {
        friction_law: FrictionLaw::Iso14179,
        ..Params::default()
    };
    let friction = Friction::new(&p);
    let mu = |force: f64, w: f64| {
        let g = Involute::new(&p);
        friction
            .coefficients(
                Pair::splat(force),
                Pair::splat(w),
                Pair::splat(w * g.r_b[0] / g.r_b[1]),
            )
            .to_array()[0]
    };
    let base = mu(6000.0, 523.0);
    println!("iso14179 at the paper's load and speed: mu = {base:.4}");
    assert!(base > 0.02 && base < 0.1, "{base}");
    assert!((mu(12000.0, 523.0) / base - 2f64.powf(0.2)).abs() < 1e-12);
    assert!((mu(6000.0, 1046.0) / base - 2f64.powf(-0.2)).abs() < 1e-12);
    // Below the slowest sum velocity the coefficient is held.
    assert_eq!(mu(6000.0, 1e-3), mu(6000.0, 1e-2));
}
