//! The sweep itself: a grid of values of one parameter, cut into segments that run in
//! parallel (rayon). Within a segment each point continues from the previous point's
//! final state (`Simulation::continue_at`), so jumps and hysteresis show; the first point
//! of a segment starts from the equilibrium of docs/model.md section 5. Independent points
//! are segments of one point.
//!
//! Time windows are whole mesh periods, 2 pi / (z_p Omega), at the point's nominal
//! speed; samples fall at exact fractions of a period, the Poincare points at exact
//! period ends. `sweep_dask.py` reproduces this call sequence through the FMU.

use crate::parameters::{self, Case};
use crate::statistics::{Accumulator, HelixStatistics, PoincarePoint};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use rayon::prelude::*;

/// Window lengths (in mesh periods) and sampling of every point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// Before the recording window of a point that continues from the previous one.
    pub settle_periods: usize,
    /// Before the recording window of a point that starts from the equilibrium (the
    /// first of a segment, every independent point): the slow axial modes need longer.
    pub first_settle_periods: usize,
    pub record_periods: usize,
    pub samples_per_period: usize,
    pub options: SolverOptions,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    Up,
    Down,
    Independent,
}

impl Direction {
    pub fn label(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
            Direction::Independent => "independent",
        }
    }
}

/// A contiguous run of grid points, simulated in order by one thread.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub direction: Direction,
    pub number: usize,
    /// Indices into the grid, in the order they are run.
    pub points: Vec<usize>,
}

/// One simulated point.
#[derive(Clone, Debug)]
pub struct Point {
    pub direction: Direction,
    pub segment: usize,
    /// Index into the grid.
    pub index: usize,
    /// The swept parameter's value (speed in rpm).
    pub value: f64,
    pub speed_rpm: f64,
    pub poincare: Vec<PoincarePoint>,
    /// [left, right].
    pub statistics: [HelixStatistics; 2],
    /// Simulated time of this point, settling included (s).
    pub simulated_seconds: f64,
    /// Accepted integrator steps of this point.
    pub steps: u64,
}

/// `points` values from `from` to `to`, evenly spaced, both ends included.
pub fn grid(from: f64, to: f64, points: usize) -> Vec<f64> {
    match points {
        0 => Vec::new(),
        1 => vec![from],
        n => (0..n)
            .map(|k| from + (to - from) * k as f64 / (n - 1) as f64)
            .collect(),
    }
}

/// The segments of a sweep over `n` grid points: `directions` each cut into `segments`
/// contiguous pieces of nearly equal length.
pub fn segments(n: usize, directions: &[Direction], segments: usize) -> Vec<Segment> {
    let mut out = Vec::new();
    for &direction in directions {
        if direction == Direction::Independent {
            out.extend((0..n).map(|k| Segment {
                direction,
                number: k,
                points: vec![k],
            }));
            continue;
        }
        let order: Vec<usize> = match direction {
            Direction::Down => (0..n).rev().collect(),
            _ => (0..n).collect(),
        };
        let pieces = segments.clamp(1, n.max(1));
        for number in 0..pieces {
            let (a, b) = (number * n / pieces, (number + 1) * n / pieces);
            out.push(Segment {
                direction,
                number,
                points: order[a..b].to_vec(),
            });
        }
    }
    out
}

/// Mesh period 2 pi / (z_p Omega) at the nominal speed of `case` (s).
pub fn mesh_period(case: &Case) -> Result<f64, String> {
    let speed = case.params.speed;
    if speed.is_nan() || speed <= 0.0 {
        return Err(format!(
            "the nominal speed must be > 0 to define mesh-period windows, got {speed} rad/s"
        ));
    }
    Ok(2.0 * std::f64::consts::PI / (case.params.z_p as f64 * speed))
}

/// Settles for `settle_periods`, then records `plan.record_periods`.
fn run_window(
    sim: &mut Simulation,
    case: &Case,
    plan: &Plan,
    settle_periods: usize,
) -> Result<(Vec<PoincarePoint>, [HelixStatistics; 2]), String> {
    let period = mesh_period(case)?;
    let start = sim.time();
    if settle_periods > 0 {
        sim.advance_to(start + settle_periods as f64 * period)
            .map_err(|e| e.to_string())?;
    }
    let record_start = sim.time();
    let samples = plan.samples_per_period.max(1);
    let dt = period / samples as f64;
    let mut accumulator = Accumulator::default();
    let mut poincare = Vec::with_capacity(plan.record_periods);
    for n in 1..=plan.record_periods * samples {
        sim.advance_to(record_start + n as f64 * dt)
            .map_err(|e| e.to_string())?;
        let out = sim.outputs();
        accumulator.add(&out);
        if n % samples == 0 {
            poincare.push(PoincarePoint::from_outputs(n / samples, &out));
        }
    }
    let statistics = accumulator
        .finish()
        .ok_or("the recording window is empty (record periods = 0)")?;
    Ok((poincare, statistics))
}

/// Runs one segment; `on_point` is called after each point (for a progress bar).
pub fn run_segment(
    base: &Case,
    parameter: &str,
    values: &[f64],
    segment: &Segment,
    plan: &Plan,
    on_point: &(dyn Fn() + Sync),
) -> Result<Vec<Point>, String> {
    let mut sim: Option<Simulation> = None;
    let mut out = Vec::with_capacity(segment.points.len());
    for &index in &segment.points {
        let value = values[index];
        let case = parameters::set_number(base, parameter, value)?;
        let context = |e: String| format!("{parameter} = {value}: {e}");
        let (mut current, settle) = match sim.take() {
            None => (
                Simulation::new(case.params.clone(), plan.options, case.torques, 0.0)
                    .map_err(|e| context(e.to_string()))?,
                plan.first_settle_periods,
            ),
            Some(previous) => {
                let mut next = previous
                    .continue_at(case.params.clone())
                    .map_err(|e| context(e.to_string()))?;
                if next.torques() != case.torques {
                    next.set_torques(case.torques)
                        .map_err(|e| context(e.to_string()))?;
                }
                (next, plan.settle_periods)
            }
        };
        let (t0, steps0) = (current.time(), current.stats().steps);
        let (poincare, statistics) =
            run_window(&mut current, &case, plan, settle).map_err(context)?;
        out.push(Point {
            direction: segment.direction,
            segment: segment.number,
            index,
            value,
            speed_rpm: case.speed_rpm(),
            poincare,
            statistics,
            simulated_seconds: current.time() - t0,
            steps: current.stats().steps - steps0,
        });
        sim = Some(current);
        on_point();
    }
    Ok(out)
}

/// Every segment, in parallel on rayon's pool; points in the order of `segments`.
pub fn run(
    base: &Case,
    parameter: &str,
    values: &[f64],
    segments: &[Segment],
    plan: &Plan,
    on_point: &(dyn Fn() + Sync),
) -> Result<Vec<Point>, String> {
    let runs: Result<Vec<Vec<Point>>, String> = segments
        .par_iter()
        .map(|segment| run_segment(base, parameter, values, segment, plan, on_point))
        .collect();
    Ok(runs?.into_iter().flatten().collect())
}
