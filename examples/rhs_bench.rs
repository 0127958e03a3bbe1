//! Micro-benchmark of the model's right-hand side (the integrator's hot loop).
//!
//!     cargo run --release --example rhs_bench
//!
//! Prints one JSON object: nanoseconds per evaluation for the paper's case (varying
//! stiffness: one sin and one sqrt per helix), with transmission error (one sin_cos per
//! helix), with constant stiffness (no transcendental function) and the event functions.
//! The product's budget is about 40 ns per evaluation (the default case of docs/model.md
//! section 8 at <= 0.04 s CPU per simulated second with ~330 evaluations per mesh period).

use double_helical_gear::model::{GearModel, GearSystem, Params, TorqueRamp, Torques};
use double_helical_gear::solver::OdeSystem;
use std::hint::black_box;
use std::time::Instant;

fn bench_rhs(params: Params, n: usize) -> f64 {
    let model = GearModel::new(params).unwrap();
    let t = Torques::default();
    let mut y = model.initial_state(t).unwrap();
    let sys = GearSystem::new(&model, TorqueRamp::constant(t), 0.0, &y);
    let mut dy = [0.0; 24];
    let h = 1e-7;
    let mut time = 0.0;
    // Warm-up.
    for _ in 0..n / 10 {
        sys.rhs(black_box(time), black_box(&y), &mut dy);
    }
    let start = Instant::now();
    for _ in 0..n {
        sys.rhs(black_box(time), black_box(&y), &mut dy);
        // Move along like an integrator would, so that nothing can be hoisted.
        time += h;
        for k in 0..24 {
            y[k] += 1e-12 * dy[k];
        }
        y[2] += h * y[14];
        y[5] += h * y[17];
        black_box(&dy);
    }
    let el = start.elapsed().as_secs_f64();
    // Subtract the cost of the loop's own state update, measured alone.
    let start = Instant::now();
    for _ in 0..n {
        time = black_box(time + h);
        for k in 0..24 {
            y[k] += 1e-12 * dy[k];
        }
        y[2] += h * y[14];
        y[5] += h * y[17];
        black_box(&mut dy);
        black_box(&y);
    }
    let overhead = start.elapsed().as_secs_f64();
    ((el - overhead).max(0.0) / n as f64) * 1e9
}

fn bench_events(params: Params, n: usize) -> f64 {
    let model = GearModel::new(params).unwrap();
    let t = Torques::default();
    let y = model.initial_state(t).unwrap();
    let sys = GearSystem::new(&model, TorqueRamp::constant(t), 0.0, &y);
    let mut g = [0.0; 6];
    let start = Instant::now();
    for k in 0..n {
        sys.events(black_box(k as f64 * 1e-7), black_box(&y), &mut g);
        black_box(&g);
    }
    start.elapsed().as_secs_f64() / n as f64 * 1e9
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000_000);
    let paper = Params::default();
    let best = |f: &dyn Fn() -> f64| (0..5).map(|_| f()).fold(f64::INFINITY, f64::min);
    let ns_paper = best(&|| bench_rhs(paper.clone(), n));
    let te = Params {
        e_a_l: 1e-6,
        e_a_r: 1e-6,
        phi_e_r: 1.0,
        ..paper.clone()
    };
    let ns_te = best(&|| bench_rhs(te.clone(), n));
    let constant = Params {
        k_ma: 0.0,
        ..paper.clone()
    };
    let ns_const = best(&|| bench_rhs(constant.clone(), n));
    let time_mode = Params {
        mesh_phase: double_helical_gear::model::MeshPhase::Time,
        ..paper.clone()
    };
    let ns_time = best(&|| bench_rhs(time_mode.clone(), n));
    let ns_events = best(&|| bench_events(paper.clone(), n));
    println!(
        "{{\"evaluations\": {n}, \"rhs_ns\": {{\"paper\": {ns_paper:.2}, \
         \"transmission_error\": {ns_te:.2}, \"constant_stiffness\": {ns_const:.2}, \
         \"time_phase\": {ns_time:.2}}}, \"events_ns\": {ns_events:.2}, \"budget_ns\": 40}}"
    );
}
