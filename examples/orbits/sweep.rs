//! The brute-force sweeps drawn over the branches (docs/orbits.md section 8): an up and a
//! down sweep through `Simulation` under the time phase, each point continued from the
//! previous one's final state (`Simulation::continue_at`, docs/sweeps.md) with the clock
//! restarted at 0 at a mesh period's end, so that the excitation's phase w_h t carries on.

use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use std::error::Error;

/// Mesh periods settled before the first point (from the equilibrium) and before every
/// continued point, and recorded; samples per recorded period.
pub const FIRST_SETTLE: usize = 1000;
pub const SETTLE: usize = 300;
pub const RECORD: usize = 50;
const SAMPLES: usize = 32;

/// One sweep point: the speed (rpm) and the largest dynamic factor of either helix over
/// the recording window.
pub type SweepPoint = (f64, f64);

/// The speeds from `from` to `to` (rpm) `step` apart, both ends included.
pub fn speeds(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step + 1e-9).floor().max(0.0) as usize;
    (0..=n).map(|k| from + step * k as f64).collect()
}

/// The sweep through `speeds` in their order, under `base` with its speed replaced.
pub fn sweep(base: &Params, torques: Torques, speeds: &[f64]) -> Result<Vec<SweepPoint>, String> {
    let rpm = std::f64::consts::PI / 30.0;
    let options = SolverOptions {
        rtol: 1e-6,
        ..SolverOptions::default()
    };
    let text = |e: &dyn Error| e.to_string();
    let mut sim: Option<Simulation> = None;
    let mut points = Vec::with_capacity(speeds.len());
    for &speed in speeds {
        let params = Params {
            speed: speed * rpm,
            ..base.clone()
        };
        let (mut current, settle) = match sim.take() {
            None => (
                Simulation::new(params, options, torques, 0.0).map_err(|e| text(&e))?,
                FIRST_SETTLE,
            ),
            Some(previous) => {
                let state = previous
                    .continue_at(params.clone())
                    .map_err(|e| text(&e))?
                    .state();
                let next = Simulation::from_state(params, options, torques, 0.0, state);
                (next.map_err(|e| text(&e))?, SETTLE)
            }
        };
        let period = 2.0 * std::f64::consts::PI / current.geometry().w_h;
        current
            .advance_to(settle as f64 * period)
            .map_err(|e| text(&e))?;
        let mut largest = 0.0f64;
        for n in 1..=RECORD * SAMPLES {
            let t = (settle as f64 + n as f64 / SAMPLES as f64) * period;
            current.advance_to(t).map_err(|e| text(&e))?;
            for h in current.outputs().mesh {
                largest = largest.max(h.dynamic_factor);
            }
        }
        points.push((speed, largest));
        sim = Some(current);
    }
    Ok(points)
}

/// The up and the down sweep over `from..=to` (rpm), run in parallel.
pub fn up_and_down(
    base: &Params,
    torques: Torques,
    from: f64,
    to: f64,
    step: f64,
) -> Result<[Vec<SweepPoint>; 2], String> {
    let up = speeds(from, to, step);
    let down: Vec<f64> = up.iter().rev().copied().collect();
    std::thread::scope(|scope| {
        let up = scope.spawn(|| sweep(base, torques, &up));
        let down = scope.spawn(|| sweep(base, torques, &down));
        let join = |h: std::thread::ScopedJoinHandle<'_, Result<Vec<SweepPoint>, String>>| {
            h.join().map_err(|_| "a sweep panicked".to_string())?
        };
        Ok([join(up)?, join(down)?])
    })
}
