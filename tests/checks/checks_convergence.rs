//! docs/model.md section 10, check 7: convergence.
//!
//! Halving the tolerance changes the RMS mesh force of the paper's case by less than the
//! tolerance promises: the RMS over 100 mesh periods after the start (sampled 20 times a
//! period, both helices) at rtol = 1e-6 and 5e-7 differ by less than rtol relative, and
//! both agree with a reference at rtol = 1e-10 to better than 10 rtol.

use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};

fn rms(rtol: f64) -> f64 {
    rms_of(Params::default(), rtol)
}

fn rms_of(p: Params, rtol: f64) -> f64 {
    let mut sim = Simulation::new(
        p,
        SolverOptions {
            rtol,
            ..Default::default()
        },
        Torques::default(),
        0.0,
    )
    .unwrap();
    let t1 = 0.01;
    let t2 = 0.05;
    sim.advance_to(t1).unwrap();
    let n = ((t2 - t1) * 2500.0 * 20.0).round() as usize;
    let mut sum = 0.0;
    for k in 1..=n {
        sim.advance_to(t1 + (t2 - t1) * k as f64 / n as f64)
            .unwrap();
        let o = sim.outputs();
        sum += o.mesh[0].force.powi(2) + o.mesh[1].force.powi(2);
    }
    (sum / (2 * n) as f64).sqrt()
}

#[test]
fn halving_the_tolerance() {
    let a = rms(1e-6);
    let b = rms(5e-7);
    let r = rms(1e-10);
    let change = (a - b).abs() / b;
    eprintln!("RMS mesh force {a} (1e-6), {b} (5e-7), {r} (1e-10): change {change:e}");
    assert!(
        change < 1e-6,
        "halving rtol changed the RMS force by {change:e}"
    );
    assert!(
        (a - r).abs() / r < 1e-5,
        "rtol 1e-6 vs reference: {:e}",
        (a - r).abs() / r
    );
    assert!(
        (b - r).abs() / r < 5e-6,
        "rtol 5e-7 vs reference: {:e}",
        (b - r).abs() / r
    );
    // The paper's case: a dynamic factor of about 1.2 in RMS.
    let f_st = 150.0
        / (double_helical_gear::model::Geometry::new(&Params::default()).rb_pinion
            * 10f64.to_radians().cos());
    assert!(a / f_st > 1.0 && a / f_st < 1.5, "RMS K_v {}", a / f_st);
}

#[test]
fn halving_the_tolerance_in_iso6336() {
    let p = crate::iso6336(Params::default());
    let a = rms_of(p.clone(), 1e-6);
    let b = rms_of(p.clone(), 5e-7);
    let r = rms_of(p, 1e-10);
    let change = (a - b).abs() / b;
    eprintln!("iso6336: RMS mesh force {a} (1e-6), {b} (5e-7), {r} (1e-10)");
    assert!(
        change < 1e-6,
        "halving rtol changed the RMS force by {change:e}"
    );
    assert!((a - r).abs() / r < 1e-5, "rtol 1e-6 vs reference");
    assert!((b - r).abs() / r < 5e-6, "rtol 5e-7 vs reference");
}
