//! The operating map's grid, pinion speed x motor torque, and its points. Every point
//! starts from its own equilibrium (docs/model.md section 5) and runs the sweep's windows
//! (`engine::run_segment` on a one-point segment, as `--mode independent`), so that
//! `sweep_dask.py --map` reproduces it through the FMU to the last digit
//! (docs/sweeps.md, "The operating map"). The motor torque is a fraction of the paper's,
//! with the load torque that balances it (`parameters::set_number` of `T_p`), so each
//! point holds its nominal speed.

use crate::engine::{self, Direction, Plan, Point, Segment};
use crate::parameters::{self, Case};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// One point of the map: its place in the grid, its torque and the sweep point's record.
#[derive(Clone, Debug)]
pub struct MapPoint {
    /// Index into the speed grid.
    pub speed_point: usize,
    /// Index into the torque levels.
    pub torque_level: usize,
    /// The motor torque over the paper's.
    pub torque_fraction: f64,
    /// T_p (N m).
    pub motor_torque: f64,
    pub point: Point,
}

impl MapPoint {
    /// The dynamic factor K_v of the pair: the larger of the two helices'.
    pub fn kv_max(&self) -> f64 {
        let [l, r] = &self.point.statistics;
        l.dynamic_factor.max(r.dynamic_factor)
    }

    /// The fraction of the samples with the teeth separated, the larger helix's.
    pub fn separated_fraction(&self) -> f64 {
        let [l, r] = &self.point.statistics;
        l.contact_loss_fraction.max(r.contact_loss_fraction)
    }

    /// The fraction of the samples in back-side contact, the larger helix's.
    pub fn back_side_fraction(&self) -> f64 {
        let [l, r] = &self.point.statistics;
        l.back_side_fraction.max(r.back_side_fraction)
    }
}

/// Every point of `speeds` (rpm) x `fractions` (of `paper_torque`, N m), in parallel on
/// rayon's pool; in the order torque level by torque level, speeds ascending within each.
pub fn run(
    base: &Case,
    paper_torque: f64,
    speeds: &[f64],
    fractions: &[f64],
    plan: &Plan,
    on_point: &(dyn Fn() + Sync),
) -> Result<Vec<MapPoint>, String> {
    let cells: Vec<(usize, usize)> = (0..fractions.len())
        .flat_map(|level| (0..speeds.len()).map(move |point| (level, point)))
        .collect();
    cells
        .par_iter()
        .map(|&(level, index)| {
            let motor_torque = fractions[level] * paper_torque;
            let loaded = parameters::set_number(base, "T_p", motor_torque)?;
            let segment = Segment {
                direction: Direction::Independent,
                number: index,
                points: vec![index],
            };
            let point = engine::run_segment(&loaded, "speed", speeds, &segment, plan, on_point)
                .map_err(|e| format!("T_p = {motor_torque} N m: {e}"))?
                .pop()
                .ok_or("a one-point segment gave no point")?;
            Ok(MapPoint {
                speed_point: index,
                torque_level: level,
                torque_fraction: fractions[level],
                motor_torque,
                point,
            })
        })
        .collect()
}

/// The columns of `operating_map.csv`, which `sweep_dask.py --map` writes too.
pub const COLUMNS: &str = "speed_point,torque_level,speed_rpm,torque_fraction,motor_torque,\
    kv_max,separated_fraction,back_side_fraction,dynamic_factor_l,dynamic_factor_r,\
    contact_loss_fraction_l,contact_loss_fraction_r,rms_force_l,rms_force_r,max_force_l,\
    max_force_r,simulated_seconds";

/// One row per point, numbers in shortest round-trip form.
pub fn write_csv(points: &[MapPoint], path: &Path) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "{COLUMNS}")?;
    for m in points {
        let [l, r] = &m.point.statistics;
        writeln!(
            out,
            "{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            m.speed_point,
            m.torque_level,
            m.point.speed_rpm,
            m.torque_fraction,
            m.motor_torque,
            m.kv_max(),
            m.separated_fraction(),
            m.back_side_fraction(),
            l.dynamic_factor,
            r.dynamic_factor,
            l.contact_loss_fraction,
            r.contact_loss_fraction,
            l.rms_force,
            r.rms_force,
            l.max_force,
            r.max_force,
            m.point.simulated_seconds
        )?;
    }
    out.flush()
}
