//! docs/model.md section 4 through the FMU: with unbalanced torques the pair speeds up at
//! (T_p - T_g r_b / R_b) / (J_p + J_g (r_b / R_b)^2), read through pinion.w and gear.w.

use crate::fmu_support::*;
use fmi::traits::FmiInstance;

#[test]
fn torque_imbalance_accelerates_the_rigid_pair() {
    let import = import();
    let (t_p, t_g) = (300.0, 600.0);
    let mut instance = initialized(
        &import,
        "rigid",
        &[("motorTorque", t_p), ("loadTorque", t_g)],
    );
    let p = get(
        &import,
        &mut instance,
        &["r", "R", "r_b", "R_b", "m_p", "m_g"],
    );
    let (r, big_r, r_b, big_r_b, m_p, m_g) = (p[0], p[1], p[2], p[3], p[4], p[5]);
    // Whole wheels: two solid half-discs of the reference radius.
    let (j_p, j_g) = (m_p * r * r / 2.0, m_g * big_r * big_r / 2.0);
    let ratio = r_b / big_r_b;
    let reduced_torque = t_p - t_g * ratio;
    let acceleration = reduced_torque / (j_p + j_g * ratio * ratio);
    let momentum = |w: &[f64]| j_p * w[0] + j_g * ratio * w[1];

    let start = get(&import, &mut instance, &["pinion.w", "gear.w"]);
    let duration = 0.02;
    run(&mut instance, 0.0, 1e-4, 200);
    let end = get(&import, &mut instance, &["pinion.w", "gear.w"]);

    // The reduced angular momentum grows exactly at the reduced torque, whatever the
    // vibration (to the solver tolerance).
    let momentum_rate = (momentum(&end) - momentum(&start)) / duration;
    assert!(
        ((momentum_rate - reduced_torque) / reduced_torque).abs() < 1e-5,
        "momentum rate {momentum_rate} N m, expected {reduced_torque}"
    );
    // The pinion speed follows the rigid-body acceleration; the mesh vibration started
    // from the equilibrium of these torques is far below 1 % of the change.
    let speed_change = end[0] - start[0];
    let expected = acceleration * duration;
    assert!(
        ((speed_change - expected) / expected).abs() < 0.01,
        "pinion speed change {speed_change} rad/s, expected {expected}"
    );
    FmiInstance::terminate(&mut instance).expect("terminate");
}
