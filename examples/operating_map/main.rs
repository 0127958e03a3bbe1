//! The operating map of the gear pair: the largest dynamic factor K_v and the fraction of
//! time separated over pinion speed x motor torque, in-process on all cores.
//!
//!     cargo run --release --example operating_map -- [--from 3000 --to 9000 --points 61
//!         --torques 0.2,0.3,...,1.6 --set NAME=VALUE ...]
//!
//! The torque levels are fractions of the paper's motor torque, each with the load torque
//! that balances it. Every point starts from its own equilibrium, as `examples/sweep
//! --mode independent` and `examples/sweep_dask.py --map` do: the Dask path gives the
//! same numbers. Writes `operating_map.csv` and `operating_map.png` to `--out`; prints one
//! JSON benchmark line. See docs/sweeps.md, "The operating map".

#[path = "../sweep/cli.rs"]
mod cli;
#[allow(dead_code)] // the sweep's engine, parts of it used by the sweep example only
#[path = "../sweep/engine.rs"]
mod engine;
mod figures;
mod map;
#[allow(dead_code)]
#[path = "../sweep/parameters.rs"]
mod parameters;
#[allow(dead_code)]
#[path = "../sweep/statistics.rs"]
mod statistics;

use clap::Parser;
use std::path::PathBuf;
use std::time::Instant;

/// The default torque levels: 0.2 to 1.6 of the paper's torque, 15 levels.
const TORQUES: &str = "0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1,1.1,1.2,1.3,1.4,1.5,1.6";

#[derive(Parser, Debug)]
#[command(about = "Operating map of the gear pair: K_v and contact loss over speed x torque")]
struct Args {
    /// Lowest pinion speed (rpm).
    #[arg(long, default_value_t = 3000.0)]
    from: f64,
    /// Highest pinion speed (rpm).
    #[arg(long, default_value_t = 9000.0)]
    to: f64,
    /// Speeds, both ends included.
    #[arg(long, default_value_t = 61)]
    points: usize,
    /// Motor torque levels, as fractions of the paper's motor torque (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = TORQUES)]
    torques: Vec<f64>,
    /// Settling, recording, fixed parameters (not the torque or the speed), tolerance.
    #[command(flatten)]
    recording: cli::Recording,
    #[arg(long, default_value = "results/operating_map")]
    out: PathBuf,
    /// Skip the PNG figure.
    #[arg(long)]
    no_figures: bool,
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let mut base = parameters::Case::default();
    for (name, value) in &args.recording.fixed {
        if ["T_p", "motorTorque", "speed"].contains(&name.as_str()) {
            return Err(format!("{name} is an axis of the map, not a fixed parameter").into());
        }
        base = parameters::set(&base, name, value)?;
    }
    if args.torques.is_empty() || args.torques.iter().any(|f| f.is_nan() || *f <= 0.0) {
        return Err("--torques needs fractions > 0 of the paper's torque".into());
    }
    let paper_torque = base.torques.motor;
    let speeds = engine::grid(args.from, args.to, args.points);
    // Every point starts from its own equilibrium: nothing continues.
    let plan = args.recording.plan(0);
    args.recording.set_threads()?;
    std::fs::create_dir_all(&args.out)?;

    let total = speeds.len() * args.torques.len();
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} points, {elapsed} (eta {eta})",
        )?
        .progress_chars("=> "),
    );
    bar.set_message(format!(
        "operating map on {} threads",
        rayon::current_num_threads()
    ));
    let started = Instant::now();
    let points = map::run(&base, paper_torque, &speeds, &args.torques, &plan, &|| {
        bar.inc(1)
    })?;
    let wall = started.elapsed().as_secs_f64();
    bar.finish();

    map::write_csv(&points, &args.out.join("operating_map.csv"))?;
    if !args.no_figures {
        figures::register_fonts()?;
        figures::operating_map(&points, paper_torque, &args.out.join("operating_map.png"))?;
    }
    let simulated: f64 = points.iter().map(|m| m.point.simulated_seconds).sum();
    let steps: u64 = points.iter().map(|m| m.point.steps).sum();
    let benchmark = serde_json::json!({
        "benchmark": "operating_map",
        "from": args.from,
        "to": args.to,
        "speeds": speeds.len(),
        "torque_levels": args.torques.len(),
        "points": total,
        "threads": rayon::current_num_threads(),
        "first_settle_periods": plan.first_settle_periods,
        "record_periods": plan.record_periods,
        "samples_per_period": plan.samples_per_period,
        "rtol": plan.options.rtol,
        "kv_max": points.iter().map(map::MapPoint::kv_max).fold(f64::NEG_INFINITY, f64::max),
        "separated_points": points.iter().filter(|m| m.separated_fraction() > 0.0).count(),
        "simulated_seconds": simulated,
        "wall_seconds": wall,
        "sim_seconds_per_wall_second": simulated / wall,
        "steps": steps,
    });
    println!("{benchmark}");
    eprintln!(
        "wrote operating_map.csv{} to {}",
        if args.no_figures {
            ""
        } else {
            ", operating_map.png"
        },
        args.out.display()
    );
    Ok(())
}

fn main() {
    if let Err(e) = run(Args::parse()) {
        eprintln!("operating_map: {e}");
        std::process::exit(1);
    }
}
