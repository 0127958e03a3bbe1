//! The benchmark of the exponential integrator (`solver::exponential`, docs/decisions.md
//! "A stiff-aware integrator") against `dopri5` on the paper's case (5000 rpm in
//! permanent contact, 6700 rpm through contact loss): the mesh forces' error at the mesh
//! periods' ends against `dopri5` at rtol 1e-12, the steps per mesh period (attempts,
//! rejected ones included) and the CPU per simulated second (the best of three runs of
//! calls one mesh period long), one JSON line per method and tolerance.
//!
//!     cargo run --release --example exponential_run -- [speed_rpm] [periods]
//!
//! `STEPS=m`: the exponential method at a fixed step of T_mesh / m (its error control
//! off). `STEP_ONLY=1`: nanoseconds per step at T_mesh / 24 over 0.2 s in one call (for
//! callgrind). `INPUTS=1`, `SETS=1`: nanoseconds per evaluation of the inputs, and
//! microseconds per coefficient set. `PER_PERIOD=1`: the error every twentieth period.
//! `LOCAL=1`: the error estimate of one step of T/8 ... T/32 against its true error, from
//! eight states of a mesh period. `TIME_PHASE=1`: under `meshPhase = time`. `KEEP=1` with
//! `STEPS`: the tolerance kept, the steps capped at T/m.

use double_helical_gear::model::split::MeshInputs;
use double_helical_gear::model::{GearModel, Params, TorqueRamp, Torques, N_STATES};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use double_helical_gear::solver::exponential::Exponential;
use double_helical_gear::solver::Settings;
use std::f64::consts::PI;
use std::time::Instant;

fn main() {
    if std::env::var("STEP_ONLY").is_ok() {
        step_only();
        return;
    }
    if std::env::var("SETS").is_ok() {
        time_sets();
        return;
    }
    if std::env::var("INPUTS").is_ok() {
        time_inputs();
        return;
    }
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let speed_rpm = args.first().copied().unwrap_or(5000.0);
    let periods = args.get(1).copied().unwrap_or(400.0) as usize;
    let params = Params {
        speed: speed_rpm * PI / 30.0,
        mesh_phase: if std::env::var("TIME_PHASE").is_ok() {
            double_helical_gear::model::MeshPhase::Time
        } else {
            double_helical_gear::model::MeshPhase::Angle
        },
        ..Params::default()
    };
    let torques = Torques::default();
    let model = GearModel::loaded(params.clone(), Some(torques.motor)).expect("model");
    let period = 2.0 * PI / model.geometry().w_h;
    let f_st = model.static_force(torques);
    let options = |rtol| SolverOptions {
        rtol,
        ..SolverOptions::default()
    };
    let start = Simulation::new(params.clone(), options(1e-12), torques, 0.0).expect("builds");
    let y0 = start.state();
    let forces = |t: f64, y: [f64; N_STATES]| {
        let sim = Simulation::from_state(params.clone(), SolverOptions::default(), torques, t, y)
            .expect("state builds");
        sim.outputs().mesh.map(|m| m.force)
    };
    // The best of three runs, as for the exponential method below.
    let run_dopri = |rtol: f64| {
        let mut best = f64::INFINITY;
        let mut result = None;
        for _ in 0..3 {
            let mut sim =
                Simulation::from_state(params.clone(), options(rtol), torques, 0.0, y0).unwrap();
            let clock = Instant::now();
            let mut states = Vec::with_capacity(periods);
            for k in 1..=periods {
                sim.advance_to(k as f64 * period).unwrap();
                states.push(sim.state());
            }
            best = best.min(clock.elapsed().as_secs_f64());
            result = Some((states, sim.stats().steps));
        }
        let (states, steps) = result.unwrap();
        (states, steps, best)
    };
    let (reference, ..) = run_dopri(1e-12);
    let reference: Vec<[f64; 2]> = reference
        .iter()
        .enumerate()
        .map(|(k, y)| forces((k + 1) as f64 * period, *y))
        .collect();
    let error = |states: &[[f64; N_STATES]]| {
        states
            .iter()
            .enumerate()
            .zip(&reference)
            .flat_map(|((k, y), b)| {
                let a = forces((k + 1) as f64 * period, *y);
                [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()]
            })
            .fold(0.0, f64::max)
            / f_st
    };
    let simulated = periods as f64 * period;
    for rtol in [1e-4, 1e-6, 1e-8] {
        let (states, steps, cpu) = run_dopri(rtol);
        println!(
            "{{\"method\":\"dopri5\",\"rtol\":{rtol:e},\"error_fst\":{:.3e},\"steps_per_period\":{:.1},\"cpu_s_per_s\":{:.4}}}",
            error(&states),
            steps as f64 / periods as f64,
            cpu / simulated
        );
    }
    if std::env::var("LOCAL").is_ok() {
        // The estimate against the true local error: one step of T/m from 8 states of a
        // period on the reference, the true end by dopri5 at rtol 1e-12 from the same
        // state, both in the scaled RMS norm of rtol 1e-6.
        let scale = model.error_scales(torques);
        let mut sim =
            Simulation::from_state(params.clone(), options(1e-12), torques, 0.0, y0).unwrap();
        for j in 0..8 {
            let t0 = 50.0 * period + j as f64 * period / 8.0;
            sim.advance_to(t0).unwrap();
            let y = sim.state();
            let mut line = format!("phase {j}/8:");
            for m in [8.0, 12.0, 16.0, 24.0, 32.0] {
                let h = period / m;
                let (split, mut sys) =
                    model.semilinear(model.modes_of(t0, &y), TorqueRamp::constant(torques));
                let settings = Settings {
                    rtol: 1e-6,
                    scale,
                    h_max: 0.0,
                    h_min: 0.0,
                    max_steps_per_call: 0,
                };
                let mut exp = Exponential::new(&split, settings, t0, &y).unwrap();
                let (est, y1, [mid, end]) = exp.trial(&mut sys, h);
                let mut truth =
                    Simulation::from_state(params.clone(), options(1e-12), torques, t0, y).unwrap();
                truth.advance_to(t0 + h).unwrap();
                let yt = truth.state();
                let err = ((0..N_STATES)
                    .map(|i| ((y1[i] - yt[i]) / (1e-6 * scale[i])).powi(2))
                    .sum::<f64>()
                    / N_STATES as f64)
                    .sqrt();
                line +=
                    &format!(" T/{m}: est {est:.1e} mid {mid:.1e} end {end:.1e} true {err:.1e} |");
            }
            println!("{line}");
        }
        return;
    }
    let h_max = std::env::var("STEPS")
        .map(|m| period / m.parse::<f64>().unwrap())
        .unwrap_or(0.0);
    for rtol in [1e-4, 1e-6, 1e-7, 5e-8, 1e-8] {
        let rtol = if h_max > 0.0 && std::env::var("KEEP").is_err() {
            0.1
        } else {
            rtol
        };
        let mut best = f64::INFINITY;
        let mut result = None;
        for _ in 0..3 {
            let (mut exp, mut sys) = exponential_on(&model, torques, &y0, rtol, h_max);
            let clock = Instant::now();
            let mut states = Vec::with_capacity(periods);
            for k in 1..=periods {
                exp.advance_to(&mut sys, k as f64 * period).unwrap();
                states.push(exp.state());
            }
            best = best.min(clock.elapsed().as_secs_f64());
            result = Some((states, exp.stats()));
        }
        let (states, stats) = result.unwrap();
        if std::env::var("PER_PERIOD").is_ok() {
            for (k, y) in states.iter().enumerate().step_by(periods / 20) {
                let a = forces((k + 1) as f64 * period, *y);
                let b = reference[k];
                println!(
                    "  period {k}: {:.2e}",
                    (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) / f_st
                );
            }
        }
        println!(
            "{{\"method\":\"exponential\",\"rtol\":{rtol:e},\"error_fst\":{:.3e},\"steps_per_period\":{:.1},\"rejected\":{},\"coefficient_sets\":{},\"events\":{},\"cut\":{},\"aimed\":{},\"rhs_evals\":{},\"cpu_s_per_s\":{:.4}}}",
            error(&states),
            stats.steps as f64 / periods as f64,
            stats.rejected,
            stats.coefficient_sets,
            stats.events,
            stats.cut,
            stats.aimed,
            stats.rhs_evals,
            best / simulated
        );
    }
}

/// The paper's case at its start (`Simulation::new`): the model, the torques, the state.
fn paper_case() -> (GearModel, Torques, [f64; N_STATES]) {
    let params = Params::default();
    let torques = Torques::default();
    let model = GearModel::loaded(params.clone(), Some(torques.motor)).expect("model");
    let sim = Simulation::new(params, SolverOptions::default(), torques, 0.0).unwrap();
    (model, torques, sim.state())
}

/// The exponential method on the paper's case at rtol `rtol`, steps at most `h_max`.
fn exponential_on<'a>(
    model: &'a GearModel,
    torques: Torques,
    y0: &[f64; N_STATES],
    rtol: f64,
    h_max: f64,
) -> (Exponential<N_STATES, 8, 5>, MeshInputs<'a>) {
    let (split, sys) = model.semilinear(model.modes_of(0.0, y0), TorqueRamp::constant(torques));
    let settings = Settings {
        rtol,
        scale: model.error_scales(torques),
        h_max,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    (Exponential::new(&split, settings, 0.0, y0).unwrap(), sys)
}

/// Nanoseconds per evaluation of the inputs (printed with `INPUTS=1`).
fn time_inputs() {
    use double_helical_gear::solver::exponential::Semilinear;
    let (model, torques, y0) = paper_case();
    let (exp, sys) = exponential_on(&model, torques, &y0, 1e-6, 0.0);
    let mut r = exp.readings();
    let mut n = [0.0; 5];
    let count = 2_000_000;
    let clock = Instant::now();
    let mut acc = 0.0;
    for k in 0..count {
        sys.inputs(k as f64 * 1e-7, &r, &mut n);
        acc += n[0];
        r[4] += 1e-9;
    }
    println!(
        "{{\"inputs_ns\":{:.1},\"check\":{acc:e}}}",
        clock.elapsed().as_secs_f64() / count as f64 * 1e9
    );
}

/// Nanoseconds per step at 24 steps per mesh period over 0.2 s in one call
/// (`STEP_ONLY=1`).
fn step_only() {
    let (model, torques, y0) = paper_case();
    let period = 2.0 * PI / model.geometry().w_h;
    let (mut exp, mut sys) = exponential_on(&model, torques, &y0, 0.1, period / 24.0);
    let clock = Instant::now();
    let span = std::env::var("SPAN")
        .map(|w| w.parse().unwrap())
        .unwrap_or(0.2);
    exp.advance_to(&mut sys, span).unwrap();
    let s = exp.stats();
    println!(
        "{{\"ns_per_step\":{:.1},\"steps\":{},\"sets\":{},\"y0\":{:e}}}",
        clock.elapsed().as_secs_f64() / s.steps as f64 * 1e9,
        s.steps,
        s.coefficient_sets,
        exp.state()[0]
    );
}

/// Microseconds per coefficient set (`SETS=1`).
fn time_sets() {
    let (model, torques, y0) = paper_case();
    let (exp, _) = exponential_on(&model, torques, &y0, 1e-6, 0.0);
    let count = 2000;
    let clock = Instant::now();
    let mut acc = 0.0;
    for k in 0..count {
        let c = exp.coefficients_at(1e-5 * (1.0 + k as f64 * 1e-4));
        acc += c.gram[0][0];
    }
    println!(
        "{{\"set_us\":{:.2},\"check\":{acc:e}}}",
        clock.elapsed().as_secs_f64() / count as f64 * 1e6
    );
}
