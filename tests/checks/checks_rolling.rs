//! docs/model.md section 10, check 4: rigid-body rolling.
//!
//! With unbalanced torques the reduced angular momentum
//! L = sum_i (J_pi th_pi' + J_gi (r_b / R_b) th_gi') grows at exactly T_p - T_g r_b / R_b
//! (whatever the vibration: the mesh and coupling torques cancel in it), and the mean
//! pinion speed grows at (T_p - T_g r_b / R_b) / (J_p + J_g (r_b / R_b)^2).

use double_helical_gear::model::{MeshPhase, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};

fn check(p: Params, torques: Torques, what: &str) {
    let mut sim = Simulation::new(p, SolverOptions::default(), torques, 0.0).unwrap();
    let geo = *sim.geometry();
    let n_ratio = geo.ratio();
    let l = |y: &[f64; 24]| {
        geo.j_pinion_half * (y[14] + y[17]) + geo.j_gear_half * n_ratio * (y[20] + y[23])
    };
    let rate = torques.motor - torques.load * n_ratio;
    let alpha = rate / geo.reduced_inertia();
    let l0 = l(&sim.state());
    let w0 = sim.outputs().pinion_speed;
    let th0 = sim.outputs().pinion_angle;
    let t_end = 0.04;
    let n = 400;
    // Least-squares fit of the mean pinion angle to th0 + w0 t + a t^2 / 2.
    let (mut stt, mut sty) = (0.0, 0.0);
    for k in 1..=n {
        let t = t_end * k as f64 / n as f64;
        sim.advance_to(t).unwrap();
        let y = sim.state();
        let dl = l(&y) - l0;
        let expect = rate * t;
        assert!(
            (dl - expect).abs() <= 1e-9 * (rate.abs() * t).max(1e-3 * l0.abs() * 1e-6),
            "{what}: L - L0 = {dl} vs {expect} at t = {t}"
        );
        let o = sim.outputs();
        let q = 0.5 * t * t;
        stt += q * q;
        sty += q * (o.pinion_angle - th0 - w0 * t);
    }
    let a_fit = sty / stt;
    assert!(
        (a_fit - alpha).abs() <= 2e-4 * alpha.abs().max(1.0),
        "{what}: mean pinion acceleration {a_fit} vs {alpha}"
    );
    // The speed of the rigid pair, L over the reduced inertia, follows w0 + alpha t.
    let w_rigid = l(&sim.state()) / geo.reduced_inertia();
    let w_rigid0 = l0 / geo.reduced_inertia();
    assert!(
        (w_rigid - (w_rigid0 + alpha * t_end)).abs() <= 1e-9 * (alpha * t_end).abs(),
        "{what}: rigid speed {w_rigid} vs {}",
        w_rigid0 + alpha * t_end
    );
}

#[test]
fn speeding_up() {
    check(
        Params::default(),
        Torques {
            motor: 400.0,
            load: 900.0,
        },
        "400/900",
    );
}

#[test]
fn slowing_down_with_couplings_and_time_phase() {
    check(
        Params {
            k_pt: 1e5,
            k_gt: 1e6,
            mesh_phase: MeshPhase::Time,
            ..Params::default()
        },
        Torques {
            motor: 300.0,
            load: 1200.0,
        },
        "300/1200",
    );
}

#[test]
fn torsional_only_rolls_the_same() {
    check(
        Params {
            torsional_only: true,
            ..Params::default()
        },
        Torques {
            motor: 500.0,
            load: 600.0,
        },
        "torsional",
    );
}

#[test]
fn balanced_torques_keep_the_speed() {
    let mut sim = Simulation::new(
        Params::default(),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .unwrap();
    let w0 = sim.outputs().pinion_speed;
    sim.advance_to(0.02).unwrap();
    let o = sim.outputs();
    // The mean speed stays; only the vibration moves it (a fraction of a per cent).
    assert!(
        (o.pinion_speed - w0).abs() < 1e-2 * w0,
        "{} vs {w0}",
        o.pinion_speed
    );
    assert!((o.gear_speed - w0 / 3.0).abs() < 1e-2 * w0);
}

#[test]
fn iso6336_rolls_the_same() {
    check(
        crate::iso6336(Params {
            j_p: 0.004,
            j_g: 0.3,
            ..Params::default()
        }),
        Torques {
            motor: 400.0,
            load: 900.0,
        },
        "iso6336 with given inertias",
    );
}
