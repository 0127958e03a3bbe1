//! Periodic orbits of the gear pair in speed, with their stability (docs/orbits.md).
//!
//!     cargo run --release --example orbits -- [--from 3000 --to 9000 --torque 1
//!         --law paper --max-period 4 --out results/orbits --sweep-step 15 | --no-sweep]
//!     cargo run --release --example orbits -- --param torque --speed 6700
//!         [--from 0.05 --to 1]
//!
//! Under `meshPhase = time`, the period-1 branch from `--from` (started on the orbit a
//! simulation settles on), continued by pseudo-arclength in speed (or in the torque
//! level at `--speed`), and the branches of period 2, 4, ... born at its period
//! doublings. Writes to `--out`: `branches.csv` (one row per point),
//! `bifurcations.json`, `frequency_response.png` (with a brute-force up and down sweep
//! through `Simulation` drawn over the branches, `--sweep-step` rpm apart).

mod figure;
mod output;
mod sweep;

use clap::{Parser, ValueEnum};
use double_helical_gear::model::{ContactLaw, MeshPhase, Params, Torques};
use double_helical_gear::orbits::{Continuation, ContinuationSettings};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Law {
    Paper,
    KelvinVoigt,
    NoTension,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Param {
    Speed,
    Torque,
}

#[derive(Parser, Debug)]
#[command(about = "Periodic orbits in speed, their Floquet multipliers and bifurcations")]
struct Args {
    /// The continuation parameter: the speed, or the torque level at `--speed`.
    #[arg(long, value_enum, default_value_t = Param::Speed)]
    param: Param,
    /// Lower end of the range (rpm, default 3000; torque level, default 0.05): the
    /// period-1 branch starts here.
    #[arg(long)]
    from: Option<f64>,
    /// Upper end of the range (rpm, default 9000; torque level, default 1).
    #[arg(long)]
    to: Option<f64>,
    /// Torque level: both torques times this factor of the paper's (300 N m, 900 N m);
    /// under `--param torque` the level 1 of the continuation.
    #[arg(long, default_value_t = 1.0)]
    torque: f64,
    /// The speed (rpm) of a continuation in the torque level.
    #[arg(long, default_value_t = 5000.0)]
    speed: f64,
    #[arg(long, value_enum, default_value_t = Law::Paper)]
    law: Law,
    /// Largest period (in mesh periods) of the branches followed.
    #[arg(long, default_value_t = 4)]
    max_period: usize,
    /// Most points per branch.
    #[arg(long, default_value_t = 400)]
    max_points: usize,
    #[arg(long, default_value = "results/orbits")]
    out: PathBuf,
    /// The speed step (rpm) of the brute-force up and down sweeps drawn over the branches
    /// (`--param speed` only).
    #[arg(long, default_value_t = 15.0)]
    sweep_step: f64,
    /// No brute-force sweeps.
    #[arg(long)]
    no_sweep: bool,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let rpm = std::f64::consts::PI / 30.0;
    let law = match args.law {
        Law::Paper => ContactLaw::Paper,
        Law::KelvinVoigt => ContactLaw::KelvinVoigt,
        Law::NoTension => ContactLaw::NoTension,
    };
    let (from, to) = match args.param {
        Param::Speed => (args.from.unwrap_or(3000.0), args.to.unwrap_or(9000.0)),
        Param::Torque => (args.from.unwrap_or(0.05), args.to.unwrap_or(1.0)),
    };
    let unit = match args.param {
        Param::Speed => rpm,
        Param::Torque => 1.0,
    };
    let base = Params {
        speed: match args.param {
            Param::Speed => from * rpm,
            Param::Torque => args.speed * rpm,
        },
        mesh_phase: MeshPhase::Time,
        contact_law: law,
        ..Params::default()
    };
    let paper = Torques::default();
    let torques = Torques {
        motor: paper.motor * args.torque,
        load: paper.load * args.torque,
    };
    let settings = ContinuationSettings {
        from: from * unit,
        to: to * unit,
        max_points: args.max_points,
        ..ContinuationSettings::default()
    };
    let started = Instant::now();
    let mut continuation = Continuation::new(base.clone(), torques, settings)?;
    if args.param == Param::Torque {
        continuation = continuation.in_torque_level();
    }
    let c = &continuation;
    let branches = continuation.diagram(args.max_period, &mut |b| {
        let values = b.points.iter().map(|p| c.value(p));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), s| {
            (a.min(s), c.max(s))
        });
        eprintln!(
            "period {}: {} points, {} to {}, {} bifurcations; {} ({:.1} s)",
            b.period,
            b.points.len(),
            c.describe(lo),
            c.describe(hi),
            b.bifurcations.len(),
            b.end,
            started.elapsed().as_secs_f64()
        );
    })?;
    std::fs::create_dir_all(&args.out)?;
    let rows = output::rows(&base, torques, &branches)?;
    output::write_csv(&args.out.join("branches.csv"), &rows)?;
    output::write_json(&args.out.join("bifurcations.json"), &branches, &args)?;
    let sweeps = if args.no_sweep || args.param != Param::Speed {
        Vec::new()
    } else {
        if args.sweep_step.is_nan() || args.sweep_step <= 0.0 {
            return Err(format!("--sweep-step must be > 0, got {}", args.sweep_step).into());
        }
        let speeds = sweep::speeds(from, to, args.sweep_step);
        let swept = sweep::up_and_down(&base, torques, &speeds, 50)?;
        eprintln!(
            "sweeps up and down: {} points each ({:.1} s)",
            speeds.len(),
            started.elapsed().as_secs_f64()
        );
        swept.map(|s| s.points).to_vec()
    };
    figure::register_fonts()?;
    figure::frequency_response(
        &args.out.join("frequency_response.png"),
        &rows,
        &branches,
        &sweeps,
        args.param,
    )?;
    println!(
        "{}",
        serde_json::json!({
            "branches": branches.len(),
            "points": rows.len(),
            "bifurcations": branches.iter().map(|b| b.bifurcations.len()).sum::<usize>(),
            "seconds": started.elapsed().as_secs_f64(),
        })
    );
    Ok(())
}
