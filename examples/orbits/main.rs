//! Periodic orbits of the gear pair in speed, with their stability (docs/orbits.md).
//!
//!     cargo run --release --example orbits -- [--from 3000 --to 9000 --torque 1
//!         --law paper --max-period 4 --out results/orbits]
//!
//! Under `meshPhase = time`, the period-1 branch from `--from` (started on the orbit a
//! simulation settles on), continued by pseudo-arclength in speed, and the branches of
//! period 2, 4, ... born at its period doublings. Writes to `--out`: `branches.csv`
//! (one row per point), `bifurcations.json`, `frequency_response.png`.

mod figure;
mod output;

use clap::{Parser, ValueEnum};
use double_helical_gear::model::{ContactLaw, MeshPhase, Params, Torques};
use double_helical_gear::orbits::{Continuation, ContinuationSettings, SPEED_UNIT};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Law {
    Paper,
    KelvinVoigt,
    NoTension,
}

#[derive(Parser, Debug)]
#[command(about = "Periodic orbits in speed, their Floquet multipliers and bifurcations")]
struct Args {
    /// Lower end of the speed range (rpm): the period-1 branch starts here.
    #[arg(long, default_value_t = 3000.0)]
    from: f64,
    /// Upper end of the speed range (rpm).
    #[arg(long, default_value_t = 9000.0)]
    to: f64,
    /// Torque level: both torques times this factor of the paper's (300 N m, 900 N m).
    #[arg(long, default_value_t = 1.0)]
    torque: f64,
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
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let rpm = std::f64::consts::PI / 30.0;
    let law = match args.law {
        Law::Paper => ContactLaw::Paper,
        Law::KelvinVoigt => ContactLaw::KelvinVoigt,
        Law::NoTension => ContactLaw::NoTension,
    };
    let base = Params {
        speed: args.from * rpm,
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
        from: args.from * rpm,
        to: args.to * rpm,
        max_points: args.max_points,
        ..ContinuationSettings::default()
    };
    let started = Instant::now();
    let continuation = Continuation::new(base.clone(), torques, settings)?;
    let branches = continuation.diagram(args.max_period, &mut |b| {
        let speeds = b.points.iter().map(|p| p.speed / SPEED_UNIT * 1000.0);
        let (lo, hi) = speeds.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), s| {
            (a.min(s), c.max(s))
        });
        eprintln!(
            "period {}: {} points, {lo:.1} to {hi:.1} rpm, {} bifurcations; {} ({:.1} s)",
            b.period,
            b.points.len(),
            b.bifurcations.len(),
            b.end,
            started.elapsed().as_secs_f64()
        );
    })?;
    std::fs::create_dir_all(&args.out)?;
    let rows = output::rows(&base, torques, &branches)?;
    output::write_csv(&args.out.join("branches.csv"), &rows)?;
    output::write_json(&args.out.join("bifurcations.json"), &branches, &args)?;
    figure::register_fonts()?;
    figure::frequency_response(&args.out.join("frequency_response.png"), &rows, &branches)?;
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
