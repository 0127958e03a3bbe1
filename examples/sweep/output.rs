//! The CSV files of a sweep (`parameter` names the swept parameter's column: `speed_rpm`,
//! `T_p` or the FMI name). `sweep_dask.py` writes the same columns, so the two kinds of
//! run can be compared and plotted alike. Numbers are written in shortest round-trip form.

use crate::engine::Point;
use std::io::Write;
use std::path::Path;

const HELIX: [&str; 2] = ["l", "r"];

/// Per-point statistics, one row per point.
pub fn write_statistics(points: &[Point], column: &str, path: &Path) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    write!(out, "sweep,segment,point,parameter,value,speed_rpm")?;
    for h in HELIX {
        write!(
            out,
            ",rms_force_{h},max_force_{h},dynamic_factor_{h},contact_loss_fraction_{h},\
             back_side_fraction_{h}"
        )?;
    }
    writeln!(out, ",dynamic_factor,simulated_seconds")?;
    for p in points {
        write!(
            out,
            "{},{},{},{column},{:e},{:e}",
            p.direction.label(),
            p.segment,
            p.index,
            p.value,
            p.speed_rpm
        )?;
        for s in &p.statistics {
            write!(
                out,
                ",{:e},{:e},{:e},{:e},{:e}",
                s.rms_force,
                s.max_force,
                s.dynamic_factor,
                s.contact_loss_fraction,
                s.back_side_fraction
            )?;
        }
        let dynamic_factor = p.statistics[0]
            .dynamic_factor
            .max(p.statistics[1].dynamic_factor);
        writeln!(out, ",{dynamic_factor:e},{:e}", p.simulated_seconds)?;
    }
    out.flush()
}

/// The Poincare points: mesh deflection and its rate of both helices once per period.
pub fn write_poincare(points: &[Point], column: &str, path: &Path) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        out,
        "sweep,segment,point,parameter,value,speed_rpm,period,time,delta_l,delta_dot_l,\
         delta_r,delta_dot_r"
    )?;
    for p in points {
        for q in &p.poincare {
            writeln!(
                out,
                "{},{},{},{column},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e}",
                p.direction.label(),
                p.segment,
                p.index,
                p.value,
                p.speed_rpm,
                q.period,
                q.time,
                q.deflection[0],
                q.deflection_rate[0],
                q.deflection[1],
                q.deflection_rate[1]
            )?;
        }
    }
    out.flush()
}
