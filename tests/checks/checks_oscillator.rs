//! docs/model.md section 10, check 6: the reduced oscillator.
//!
//! `torsionalOnly` with symmetric halves, constant stiffness (K_ma = 0), the time phase
//! and a transmission error e_i = E cos(w_h t) (phi_e,i = pi/2) reduces each helix to
//! the single-degree-of-freedom gear oscillator. With q = cos(beta) (r_b th_p - R_b th_g),
//! delta = q - e, the two rotation equations give
//!
//!     (m_e / cos^2 beta) delta'' + c delta' + K_mn f(delta) = F_i,eq - (m_e / cos^2 beta) e''
//!
//! (F_i,eq the equilibrium mesh force, F_st,i for balanced torques). With x = delta / b_n,
//! Omega = w_n cos(beta), tau = Omega t:
//!
//!     x'' + 2 zeta x' + f(x) = F_m + F_a omega^2 cos(omega tau)
//!
//! zeta = zeta_m cos(beta), F_m = F_st,i / (K_mn b_n), F_a = E / b_n,
//! omega = w_h / Omega, f the dead zone of unit half-backlash. Its linear steady state is
//! x = 1 + F_m + A cos(omega tau - psi), A = F_a omega^2 / sqrt((1 - omega^2)^2 +
//! (2 zeta omega)^2): the teeth never separate while A < F_m, and do as soon as A > F_m
//! (the exact no-impact boundary). Past it the contact loss softens the mesh: on an
//! up-sweep near the resonance the amplitude jumps up at the boundary, and a down-sweep
//! keeps the impacting branch below it (hysteresis).

use double_helical_gear::model::{GearModel, GearSystem, MeshPhase, Params, TorqueRamp, Torques};
use double_helical_gear::solver::{Integrator, Settings};
use std::f64::consts::{FRAC_PI_2, PI};

fn base() -> Params {
    Params {
        torsional_only: true,
        mesh_phase: MeshPhase::Time,
        k_ma: 0.0,
        phi_e_l: FRAC_PI_2,
        phi_e_r: FRAC_PI_2,
        ..Params::default()
    }
}

struct Reduced {
    omega_n: f64,
    zeta: f64,
    f_m: f64,
}

fn reduced() -> Reduced {
    let p = base();
    let m = GearModel::new(p.clone()).unwrap();
    let cb = p.beta.cos();
    Reduced {
        omega_n: m.geometry().w_n * cb,
        zeta: p.zeta_m * cb,
        f_m: m.static_force(Torques::default()) / (p.k_mn * p.b_n),
    }
}

fn linear_amplitude(r: &Reduced, w: f64, f_a: f64) -> f64 {
    f_a * w * w / ((1.0 - w * w).powi(2) + (2.0 * r.zeta * w).powi(2)).sqrt()
}

/// Steady response at one frequency, continuing from `from` (time, state, excitation
/// phase at that time), or from the equilibrium.
struct Response {
    amplitude: f64,
    x_min: f64,
    x_max: f64,
    separations: usize,
    t: f64,
    y: [f64; 24],
    /// Phase of the excitation at `t`: w_h t + phi_e.
    phase: f64,
}

fn respond(r: &Reduced, w: f64, f_a: f64, from: Option<&Response>, settle: f64) -> Response {
    let b_n = base().b_n;
    let w_h = w * r.omega_n;
    let (t0, phase0) = from.map(|s| (s.t, s.phase)).unwrap_or((0.0, FRAC_PI_2));
    // Keep the excitation continuous across a change of frequency.
    let phi_e = phase0 - w_h * t0;
    let p = Params {
        speed: w_h / 30.0,
        e_a_l: f_a * b_n,
        e_a_r: f_a * b_n,
        phi_e_l: phi_e,
        phi_e_r: phi_e,
        ..base()
    };
    let m = GearModel::new(p).unwrap();
    let t = Torques::default();
    let y0 = from
        .map(|s| s.y)
        .unwrap_or_else(|| m.initial_state(t).unwrap());
    let settings = Settings {
        rtol: 1e-8,
        scale: m.state_scales(),
        h_max: 0.0,
        h_min: 1e-9 / m.geometry().w_n,
        max_steps_per_call: 0,
    };
    let mut integ = Integrator::new(settings, t0, y0).unwrap();
    let mut sys = GearSystem::new(&m, TorqueRamp::constant(t), t0, &y0);
    let period = 2.0 * PI / w_h;
    integ
        .advance_to(&mut sys, t0 + settle * period, &mut |_, _| {})
        .unwrap();
    let (mut x_min, mut x_max, mut separations) = (f64::INFINITY, f64::NEG_INFINITY, 0);
    let n = 20 * 64;
    let t1 = t0 + settle * period;
    for k in 1..=n {
        integ
            .advance_to(
                &mut sys,
                t1 + 20.0 * period * k as f64 / n as f64,
                &mut |e, _| {
                    if e.index % 3 == 0 && !e.rising {
                        separations += 1;
                    }
                },
            )
            .unwrap();
        let y = integ.y();
        for i in 0..2 {
            let x = m.mesh(i, integ.time(), y).delta / b_n;
            x_min = x_min.min(x);
            x_max = x_max.max(x);
        }
        assert_eq!(
            m.mesh(0, integ.time(), y).delta,
            m.mesh(1, integ.time(), y).delta
        );
    }
    let t_end = integ.time();
    Response {
        amplitude: 0.5 * (x_max - x_min),
        x_min,
        x_max,
        separations,
        t: t_end,
        y: *integ.y(),
        phase: w_h * t_end + phi_e,
    }
}

/// An independent integration of the reduced oscillator (classical RK4, fixed step).
fn reduced_trajectory(r: &Reduced, w: f64, f_a: f64, tau_end: f64, x0: f64, v0: f64) -> Vec<f64> {
    let f = |x: f64| {
        if x > 1.0 {
            x - 1.0
        } else if x < -1.0 {
            x + 1.0
        } else {
            0.0
        }
    };
    let acc =
        |tau: f64, x: f64, v: f64| r.f_m + f_a * w * w * (w * tau).cos() - 2.0 * r.zeta * v - f(x);
    let h = 2.0 * PI / w / 4000.0;
    let steps = (tau_end / h).round() as usize;
    let (mut x, mut v, mut tau) = (x0, v0, 0.0);
    let mut out = vec![x];
    for _ in 0..steps {
        let (k1x, k1v) = (v, acc(tau, x, v));
        let (k2x, k2v) = (
            v + 0.5 * h * k1v,
            acc(tau + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v),
        );
        let (k3x, k3v) = (
            v + 0.5 * h * k2v,
            acc(tau + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v),
        );
        let (k4x, k4v) = (v + h * k3v, acc(tau + h, x + h * k3x, v + h * k3v));
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        tau += h;
        out.push(x);
    }
    out
}

#[test]
fn each_helix_is_the_reduced_oscillator() {
    // Past the boundary (impacts): the 24-state model's delta / b_n follows the reduced
    // equation integrated independently, over 10 excitation periods from the equilibrium.
    let r = reduced();
    let w = 0.91;
    let f_a = 1.2 * r.f_m / linear_amplitude(&r, w, 1.0);
    let b_n = base().b_n;
    let w_h = w * r.omega_n;
    let p = Params {
        speed: w_h / 30.0,
        e_a_l: f_a * b_n,
        e_a_r: f_a * b_n,
        ..base()
    };
    let m = GearModel::new(p).unwrap();
    let t = Torques::default();
    let y0 = m.initial_state(t).unwrap();
    // The equilibrium is taken with e = e_m: at t = 0 the deflection is 1 + F_m - F_a.
    let x0 = m.mesh(0, 0.0, &y0).delta / b_n;
    let v0 = m.mesh(0, 0.0, &y0).rate / (b_n * r.omega_n);
    assert!((x0 - (1.0 + r.f_m - f_a)).abs() < 1e-9);
    let periods = 10.0;
    let tau_end = periods * 2.0 * PI / w;
    let reference = reduced_trajectory(&r, w, f_a, tau_end, x0, v0);
    let settings = Settings {
        rtol: 1e-10,
        scale: m.state_scales(),
        h_max: 0.0,
        h_min: 1e-9 / m.geometry().w_n,
        max_steps_per_call: 0,
    };
    let mut integ = Integrator::new(settings, 0.0, y0).unwrap();
    let mut sys = GearSystem::new(&m, TorqueRamp::constant(t), 0.0, &y0);
    let mut separations = 0;
    let mut worst: f64 = 0.0;
    let stride = 40;
    for (k, x_ref) in reference.iter().enumerate().skip(stride).step_by(stride) {
        let tau = k as f64 * (tau_end / (reference.len() - 1) as f64);
        integ
            .advance_to(&mut sys, tau / r.omega_n, &mut |e, _| {
                if e.index == 0 && !e.rising {
                    separations += 1;
                }
            })
            .unwrap();
        let x = m.mesh(0, integ.time(), integ.y()).delta / b_n;
        worst = worst.max((x - x_ref).abs());
    }
    assert!(separations >= 5, "the case should separate ({separations})");
    assert!(
        worst < 1e-5,
        "24-state model vs reduced oscillator: {worst:e}"
    );
}

#[test]
fn no_impact_boundary_is_exact() {
    // At omega = 0.9 the teeth stay in contact with A = 0.99 F_m and the minimum
    // deflection is the linear one; with A = 1.01 F_m they separate.
    let r = reduced();
    let w = 0.9;
    let unit = linear_amplitude(&r, w, 1.0);
    let below = respond(&r, w, 0.99 * r.f_m / unit, None, 80.0);
    assert_eq!(below.separations, 0);
    let a = 0.99 * r.f_m;
    assert!(
        (below.amplitude - a).abs() < 1e-4 * a,
        "{} vs {a}",
        below.amplitude
    );
    // (sampled 64 times a period: the sampled minimum is within 1e-4 F_m of the true one)
    assert!(
        (below.x_min - (1.0 + r.f_m - a)).abs() < 1e-4 * r.f_m,
        "x_min {}",
        below.x_min
    );
    assert!(below.x_min > 1.0);
    let above = respond(&r, w, 1.01 * r.f_m / unit, None, 80.0);
    assert!(above.separations >= 20, "{} separations", above.separations);
    assert!(above.x_min < 1.0);
}

#[test]
fn softening_jump_on_the_up_sweep() {
    // The excitation puts the boundary (A = F_m) at omega_j = 0.9, below the resonance.
    let r = reduced();
    let w_j = 0.9;
    let f_a = r.f_m / linear_amplitude(&r, w_j, 1.0);
    let up = [0.86, 0.88, 0.895, 0.905, 0.92];
    let mut state: Option<Response> = None;
    let mut amplitudes = Vec::new();
    for w in up {
        let s = respond(&r, w, f_a, state.as_ref(), 100.0);
        let lin = linear_amplitude(&r, w, f_a);
        if w < w_j {
            assert_eq!(
                s.separations, 0,
                "up-sweep {w}: contact kept below the boundary"
            );
            assert!(
                (s.amplitude - lin).abs() < 1e-3 * lin,
                "{w}: {} vs {lin}",
                s.amplitude
            );
        } else {
            assert!(
                s.separations >= 20,
                "up-sweep {w}: contact loss past the boundary"
            );
            assert!(
                s.amplitude > 1.4 * lin,
                "{w}: the jump ({} vs linear {lin})",
                s.amplitude
            );
        }
        assert!(s.x_max < 1.0 + r.f_m + 2.0 * lin + 0.1);
        amplitudes.push(s.amplitude);
        state = Some(s);
    }
    // The jump: between 0.895 and 0.905 the amplitude grows far more than the linear one.
    let jump = amplitudes[3] / amplitudes[2];
    let linear = linear_amplitude(&r, 0.905, f_a) / linear_amplitude(&r, 0.895, f_a);
    assert!(
        jump > 1.5 && linear < 1.1,
        "jump {jump}, linear ratio {linear}"
    );
    // Down-sweep from the impacting branch: contact loss persists below the boundary.
    for w in [0.905, 0.895] {
        let s = respond(&r, w, f_a, state.as_ref(), 100.0);
        assert!(
            s.separations >= 20,
            "down-sweep {w}: the impacting branch persists"
        );
        state = Some(s);
    }
}
