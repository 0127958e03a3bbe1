//! The brute-force sweeps of the orbits' example and benchmark (docs/orbits.md section
//! 8): an up and a down sweep through `Simulation`, each point continued from the
//! previous one's final state by `Simulation::continue_at` (docs/sweeps.md), which under
//! the time phase keeps the excitation's phase w_h t across the speed step.

use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};

/// Mesh periods settled before the first point (from the equilibrium) and before every
/// continued point; samples per recorded period.
const FIRST_SETTLE: usize = 1000;
const SETTLE: usize = 300;
const SAMPLES: usize = 32;

/// A sweep: each point's speed (rpm) and the largest dynamic factor of either helix over
/// its recorded periods, and the simulated seconds of the whole sweep.
pub struct Sweep {
    pub points: Vec<(f64, f64)>,
    pub simulated_seconds: f64,
}

/// The speeds from `from` to `to` (rpm) `step` apart, both ends included.
pub fn speeds(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step + 1e-9).floor().max(0.0) as usize;
    (0..=n).map(|k| from + step * k as f64).collect()
}

/// The sweep through `speeds` in their order, under `base` with its speed replaced,
/// `record` mesh periods recorded per point, at rtol 1e-6.
pub fn sweep(
    base: &Params,
    torques: Torques,
    speeds: &[f64],
    record: usize,
) -> Result<Sweep, String> {
    let rpm = std::f64::consts::PI / 30.0;
    let options = SolverOptions {
        rtol: 1e-6,
        ..SolverOptions::default()
    };
    let text = |e: double_helical_gear::simulation::SimError| e.to_string();
    let mut sim: Option<Simulation> = None;
    let mut out = Sweep {
        points: Vec::with_capacity(speeds.len()),
        simulated_seconds: 0.0,
    };
    for &speed in speeds {
        let params = Params {
            speed: speed * rpm,
            ..base.clone()
        };
        let (mut current, settle) = match sim.take() {
            None => (
                Simulation::new(params, options, torques, 0.0).map_err(text)?,
                FIRST_SETTLE,
            ),
            Some(previous) => (previous.continue_at(params).map_err(text)?, SETTLE),
        };
        let (t0, period) = (
            current.time(),
            2.0 * std::f64::consts::PI / current.geometry().w_h,
        );
        current
            .advance_to(t0 + settle as f64 * period)
            .map_err(text)?;
        let mut largest = 0.0f64;
        for n in 1..=record * SAMPLES {
            let t = t0 + (settle as f64 + n as f64 / SAMPLES as f64) * period;
            current.advance_to(t).map_err(text)?;
            for h in current.outputs().mesh {
                largest = largest.max(h.dynamic_factor);
            }
        }
        out.points.push((speed, largest));
        out.simulated_seconds += current.time() - t0;
        sim = Some(current);
    }
    Ok(out)
}

/// The up and the down sweep over `speeds` (ascending), run in parallel.
pub fn up_and_down(
    base: &Params,
    torques: Torques,
    speeds: &[f64],
    record: usize,
) -> Result<[Sweep; 2], String> {
    let down: Vec<f64> = speeds.iter().rev().copied().collect();
    std::thread::scope(|scope| {
        let up = scope.spawn(|| sweep(base, torques, speeds, record));
        let down = scope.spawn(|| sweep(base, torques, &down, record));
        let join = |h: std::thread::ScopedJoinHandle<'_, Result<Sweep, String>>| {
            h.join().map_err(|_| "a sweep panicked".to_string())?
        };
        Ok([join(up)?, join(down)?])
    })
}
