//! Eight instances in eight threads, each one second of simulated time under its own
//! parameters, while a ninth thread instantiates and frees instances without pause: every
//! trajectory equals its single-threaded run bit for bit.

use crate::fmu_support::*;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiInstance;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

const CASES: [[(&str, f64); 2]; 8] = [
    [("motorTorque", 300.0), ("loadTorque", 900.0)],
    [("motorTorque", 200.0), ("loadTorque", 600.0)],
    [("K_ma", 1e8), ("zeta_m", 0.05)],
    [("K_ma", 3e8), ("zeta_m", 0.1)],
    [("b_n", 0.0), ("speed", 300.0)],
    [("b_n", 2e-5), ("speed", 100.0)],
    [("e_m_l", 1e-5), ("phi_e_l", 0.5)],
    [("motorTorque", 0.0), ("loadTorque", 0.0)],
];
const OUTPUTS: [&str; 8] = [
    "mesh.left.F",
    "mesh.right.F",
    "mesh.left.delta",
    "pinion.w",
    "gear.phi",
    "mesh.Fz",
    "p[1]",
    "bearing.gear.left.Fy",
];
const STEP: f64 = 1e-3;
const STEPS: usize = 1000;

/// The outputs after every communication step of one second.
fn trajectory(case: usize) -> Vec<Vec<u64>> {
    let import = import();
    let mut instance = initialized(&import, &format!("thread{case}"), &CASES[case]);
    let vrs: Vec<u32> = OUTPUTS.iter().map(|n| vr(&import, n)).collect();
    let mut values = vec![0.0; vrs.len()];
    (0..STEPS)
        .map(|i| {
            instance
                .do_step(i as f64 * STEP, STEP, true)
                .expect("do_step");
            instance.get_real(&vrs, &mut values).expect("get_real");
            values.iter().map(|v| v.to_bits()).collect()
        })
        .collect()
}

/// Instantiates, initializes, steps and frees until told to stop; returns how many.
fn churn(stop: &AtomicBool, count: &AtomicU64) {
    let import = import();
    while !stop.load(Ordering::Relaxed) {
        let mut instance = import
            .instantiate_cs("churn", false, false)
            .expect("instantiate");
        FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).expect("enter");
        FmiInstance::exit_initialization_mode(&mut instance).expect("exit");
        instance.do_step(0.0, 1e-4, true).expect("step");
        drop(instance);
        count.fetch_add(1, Ordering::Relaxed);
    }
}

#[test]
fn eight_threads_and_a_churning_one_give_the_sequential_results() {
    let sequential: Vec<Vec<Vec<u64>>> = (0..CASES.len()).map(trajectory).collect();
    let stop = AtomicBool::new(false);
    let churned = AtomicU64::new(0);
    let parallel: Vec<Vec<Vec<u64>>> = std::thread::scope(|s| {
        let churner = s.spawn(|| churn(&stop, &churned));
        let runs: Vec<_> = (0..CASES.len())
            .map(|c| s.spawn(move || trajectory(c)))
            .collect();
        let results = runs.into_iter().map(|r| r.join().unwrap()).collect();
        stop.store(true, Ordering::Relaxed);
        churner.join().unwrap();
        results
    });
    for case in 0..CASES.len() {
        assert_eq!(parallel[case].len(), STEPS);
        let first_difference = (0..STEPS).find(|&i| parallel[case][i] != sequential[case][i]);
        assert_eq!(first_difference, None, "case {case} differs at step");
    }
    // Different parameters give different trajectories: eight runs, not one seen eight times.
    for i in 0..CASES.len() {
        for j in i + 1..CASES.len() {
            assert_ne!(sequential[i], sequential[j], "cases {i} and {j}");
        }
    }
    assert!(
        churned.load(Ordering::Relaxed) > 0,
        "the churning thread ran"
    );
}
