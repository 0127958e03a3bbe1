//! The example's files: one CSV row per orbit (with its extremes, from a fresh
//! simulation of the orbit) and the bifurcations as JSON.

use double_helical_gear::model::{Params, Torques, N_STATES};
use double_helical_gear::orbits::{BifurcationKind, Branch, SPEED_UNIT};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use std::io::Write;
use std::path::Path;

/// Samples per mesh period of the orbit's extremes.
const SAMPLES: usize = 128;

/// One orbit of a branch, as `branches.csv` writes it.
pub struct Row {
    pub branch: usize,
    pub period: usize,
    pub speed_rpm: f64,
    /// The factor on the level-1 torques.
    pub torque_level: f64,
    pub stable: bool,
    pub mu_max: f64,
    /// Largest dynamic factor of either helix over the orbit, and the extremes of the
    /// deflections (m).
    pub kv_max: f64,
    pub delta_min: f64,
    pub delta_max: f64,
    pub x0: [f64; N_STATES],
}

pub fn rows(
    base: &Params,
    torques: Torques,
    branches: &[Branch],
) -> Result<Vec<Row>, Box<dyn std::error::Error>> {
    let mut rows = Vec::new();
    for (b, branch) in branches.iter().enumerate() {
        for p in &branch.points {
            let params = Params {
                speed: p.speed,
                ..base.clone()
            };
            let options = SolverOptions {
                rtol: 1e-9,
                ..SolverOptions::default()
            };
            let at = Torques {
                motor: torques.motor * p.level,
                load: torques.load * p.level,
            };
            let mut sim = Simulation::from_state(params, options, at, 0.0, p.orbit.start)?;
            let period = 2.0 * std::f64::consts::PI / sim.geometry().w_h;
            let (mut kv, mut lo, mut hi) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
            let n = SAMPLES * branch.period;
            for k in 1..=n {
                sim.advance_to(period * branch.period as f64 * k as f64 / n as f64)?;
                for h in sim.outputs().mesh {
                    kv = kv.max(h.dynamic_factor);
                    lo = lo.min(h.deflection);
                    hi = hi.max(h.deflection);
                }
            }
            rows.push(Row {
                branch: b,
                period: branch.period,
                speed_rpm: p.speed / SPEED_UNIT * 1000.0,
                torque_level: p.level,
                stable: p.orbit.mu_max() < 1.0,
                mu_max: p.orbit.mu_max(),
                kv_max: kv,
                delta_min: lo,
                delta_max: hi,
                x0: p.orbit.vibration,
            });
        }
    }
    Ok(rows)
}

pub fn write_csv(path: &Path, rows: &[Row]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    write!(
        f,
        "branch,period,speed_rpm,stable,mu_max,kv_max,delta_min,delta_max"
    )?;
    for k in 1..=N_STATES {
        write!(f, ",x0_{k}")?;
    }
    writeln!(f, ",torque_level")?;
    for r in rows {
        write!(
            f,
            "{},{},{:.6},{},{:.9},{:.6},{:.9e},{:.9e}",
            r.branch,
            r.period,
            r.speed_rpm,
            u8::from(r.stable),
            r.mu_max,
            r.kv_max,
            r.delta_min,
            r.delta_max
        )?;
        for x in r.x0 {
            write!(f, ",{x:.12e}")?;
        }
        writeln!(f, ",{:.9}", r.torque_level)?;
    }
    Ok(())
}

pub fn write_json(
    path: &Path,
    branches: &[Branch],
    args: &impl std::fmt::Debug,
) -> std::io::Result<()> {
    // The branches a bifurcation joins: its own, and at a period doubling the branch of
    // twice the period born there, or coming back there (the doubling nearest to its
    // return, as `Continuation::diagram` marks it).
    let doubling_nearest = |b: usize, value: f64| {
        let parent = &branches[b];
        (0..parent.bifurcations.len())
            .filter(|&k| parent.bifurcations[k].kind == BifurcationKind::PeriodDoubling)
            .min_by(|&i, &j| {
                let d = |k: usize| (parent.bifurcations[k].value - value).abs();
                d(i).total_cmp(&d(j))
            })
    };
    let joins = |b: usize, k: usize| -> Vec<usize> {
        let children = branches.iter().enumerate().filter(|(_, c)| {
            c.born_at == Some((b, k))
                || (c.born_at.is_some_and(|(parent, _)| parent == b)
                    && c.returned
                        .is_some_and(|r| doubling_nearest(b, r) == Some(k)))
        });
        std::iter::once(b).chain(children.map(|(c, _)| c)).collect()
    };
    let bifurcations: Vec<_> = branches
        .iter()
        .enumerate()
        .flat_map(|(b, branch)| {
            branch.bifurcations.iter().enumerate().map(move |(k, f)| {
                serde_json::json!({
                    "branch": b,
                    "joins": joins(b, k),
                    "period": branch.period,
                    "kind": f.kind,
                    "speed_rpm": f.speed / SPEED_UNIT * 1000.0,
                    "torque_level": f.point.as_ref().map_or(f64::NAN, |p| p.level),
                    "value": f.value,
                    "located": f.point.is_some(),
                    "multiplier": [f.multiplier.re, f.multiplier.im],
                    "after_point": f.after,
                })
            })
        })
        .collect();
    let ends: Vec<_> = branches
        .iter()
        .enumerate()
        .map(|(b, branch)| {
            serde_json::json!({
                "branch": b,
                "period": branch.period,
                "points": branch.points.len(),
                "end": branch.end,
                "born_at": branch.born_at.map(|(parent, k)| serde_json::json!({
                    "branch": parent,
                    "bifurcation": k,
                })),
            })
        })
        .collect();
    let doc = serde_json::json!({
        "arguments": format!("{args:?}"),
        "branches": ends,
        "bifurcations": bifurcations,
    });
    std::fs::write(path, serde_json::to_string_pretty(&doc)? + "\n")
}
