//! Speed and parameter sweeps of the gear pair, in-process on all cores.
//!
//!     cargo run --release --example sweep -- [--param speed --from 3000 --to 9000
//!         --points 200 --mode continuation --directions up,down --set NAME=VALUE ...]
//!
//! `continuation` (default) runs each direction point after point from the previous
//! point's final state (jumps and hysteresis show); `independent` starts every point
//! from its own equilibrium (points in parallel). Writes to `--out`: `statistics.csv`,
//! `poincare.csv`, `bifurcation.png`, `dynamic_factor.png`; prints one JSON benchmark
//! line. See docs/sweeps.md.

mod cli;
mod engine;
mod figures;
mod output;
mod parameters;
mod statistics;

use clap::{Parser, ValueEnum};
use engine::Direction;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Mode {
    /// Each point starts from the previous point's final state.
    Continuation,
    /// Each point starts from its own equilibrium.
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Sweep {
    Up,
    Down,
}

#[derive(Parser, Debug)]
#[command(about = "Speed and parameter sweeps (bifurcation diagrams) of the gear pair")]
struct Args {
    /// Swept parameter, by its FMI name (speed in rpm, T_p in N m, others SI).
    #[arg(long, default_value = "speed")]
    param: String,
    #[arg(long, default_value_t = 3000.0, allow_negative_numbers = true)]
    from: f64,
    #[arg(long, default_value_t = 9000.0, allow_negative_numbers = true)]
    to: f64,
    /// Grid points, both ends included.
    #[arg(long, default_value_t = 200)]
    points: usize,
    #[arg(long, value_enum, default_value_t = Mode::Continuation)]
    mode: Mode,
    /// Directions of a continuation sweep (run in parallel).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "up,down")]
    directions: Vec<Sweep>,
    /// Contiguous pieces each direction is cut into, run in parallel, each starting from
    /// its own equilibrium (more parallelism, at the cost of a fresh start per piece).
    #[arg(long, default_value_t = 1)]
    segments: usize,
    /// Mesh periods settled before recording a point that continues from the previous.
    #[arg(long, default_value_t = 300)]
    settle_periods: usize,
    #[command(flatten)]
    recording: cli::Recording,
    #[arg(long, default_value = "results/sweep")]
    out: PathBuf,
    /// Skip the PNG figures.
    #[arg(long)]
    no_figures: bool,
}

fn x_label(param: &str) -> String {
    match param {
        "speed" => "pinion speed (rpm)".to_string(),
        "T_p" | "motorTorque" => "motor torque T_p (N m)".to_string(),
        other => format!("{other} (SI)"),
    }
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let mut base = parameters::Case::default();
    for (name, value) in &args.recording.fixed {
        base = parameters::set(&base, name, value)?;
    }
    // Checks the name before any work, and that the swept parameter is numeric.
    parameters::get_number(&base, &args.param)?;
    let values = engine::grid(args.from, args.to, args.points);
    let directions: Vec<Direction> = match args.mode {
        Mode::Independent => vec![Direction::Independent],
        Mode::Continuation => args
            .directions
            .iter()
            .map(|d| match d {
                Sweep::Up => Direction::Up,
                Sweep::Down => Direction::Down,
            })
            .collect(),
    };
    let segments = engine::segments(values.len(), &directions, args.segments);
    let plan = args.recording.plan(args.settle_periods);
    args.recording.set_threads()?;
    std::fs::create_dir_all(&args.out)?;

    let total: usize = segments.iter().map(|s| s.points.len()).sum();
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} points, {elapsed} (eta {eta})",
        )?
        .progress_chars("=> "),
    );
    bar.set_message(format!(
        "{} sweep of {} on {} threads",
        match args.mode {
            Mode::Continuation => "continuation",
            Mode::Independent => "independent",
        },
        args.param,
        rayon::current_num_threads()
    ));
    let started = Instant::now();
    let points = engine::run(&base, &args.param, &values, &segments, &plan, &|| {
        bar.inc(1)
    })?;
    let wall = started.elapsed().as_secs_f64();
    bar.finish();

    let column = parameters::column_name(&args.param);
    output::write_statistics(&points, &column, &args.out.join("statistics.csv"))?;
    output::write_poincare(&points, &column, &args.out.join("poincare.csv"))?;
    if !args.no_figures {
        figures::register_fonts()?;
        let label = x_label(&args.param);
        figures::bifurcation(
            &points,
            &label,
            base.params.b_n,
            &args.out.join("bifurcation.png"),
        )?;
        figures::dynamic_factor(&points, &label, &args.out.join("dynamic_factor.png"))?;
    }

    let simulated: f64 = points.iter().map(|p| p.simulated_seconds).sum();
    let steps: u64 = points.iter().map(|p| p.steps).sum();
    let benchmark = serde_json::json!({
        "benchmark": "sweep",
        "mode": format!("{:?}", args.mode).to_lowercase(),
        "param": args.param,
        "from": args.from,
        "to": args.to,
        "points": total,
        "segments": segments.len(),
        "threads": rayon::current_num_threads(),
        "settle_periods": plan.settle_periods,
        "first_settle_periods": plan.first_settle_periods,
        "record_periods": plan.record_periods,
        "samples_per_period": plan.samples_per_period,
        "rtol": plan.options.rtol,
        "method": format!("{:?}", plan.options.method).to_lowercase(),
        "simulated_seconds": simulated,
        "wall_seconds": wall,
        "sim_seconds_per_wall_second": simulated / wall,
        "steps": steps,
    });
    println!("{benchmark}");
    eprintln!(
        "wrote statistics.csv, poincare.csv{} to {}",
        if args.no_figures {
            ""
        } else {
            ", bifurcation.png, dynamic_factor.png"
        },
        args.out.display()
    );
    Ok(())
}

fn main() {
    if let Err(e) = run(Args::parse()) {
        eprintln!("sweep: {e}");
        std::process::exit(1);
    }
}
