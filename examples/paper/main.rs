//! The paper's case (docs/model.md section 8, all defaults) run through the packaged FMU as an
//! importing tool runs it, with the figures and numbers of the paper's section 3.
//!
//!     cargo run --release --example paper [-- --help]
//!
//! Writes to `results/paper/`: `paper_outputs.csv` (every output over the steady window),
//! `figure3_pinion_y.png`, `figure4_gear_y.png`, `figure5_gear_z.png`,
//! `mesh_forces.png`, `summary.json`; prints the summary table. The case runs a second
//! time with `meshStiffness = iso6336` (the stiffness from the paper's geometry,
//! docs/model.md section 11): both side by side in the printout and under
//! `stiffness_comparison` in summary.json. See docs/paper.md.

mod analysis;
mod comparison;
mod figures;
mod forces;
mod importer;
mod summary;

use clap::Parser;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

#[derive(Parser, Debug)]
#[command(about = "The paper's double-helical gear case, run through the packaged FMU")]
struct Args {
    /// The FMU to import.
    #[arg(long, default_value = env!("DHG_FMU_PATH"))]
    fmu: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "results/paper")]
    out: PathBuf,
    /// Mesh periods simulated before the window, for the transient to die out.
    #[arg(long, default_value_t = 250)]
    settle_periods: usize,
    /// Mesh periods in the steady window (at least 100 for the paper's figures).
    #[arg(long, default_value_t = 200)]
    periods: usize,
    /// Samples per mesh period in the window.
    #[arg(long, default_value_t = 64)]
    samples_per_period: usize,
}

fn write_csv(rec: &importer::Recording, path: &Path) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    write!(out, "time,tau")?;
    for name in &rec.names {
        write!(out, ",{name}")?;
    }
    writeln!(out)?;
    for (i, t) in rec.time.iter().enumerate() {
        write!(out, "{t:.9e},{:.9e}", t * rec.case.w_n)?;
        for column in &rec.columns {
            write!(out, ",{:.9e}", column[i])?;
        }
        writeln!(out)?;
    }
    out.flush()
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let started = std::time::Instant::now();
    let plan = importer::RunPlan {
        settle_periods: args.settle_periods,
        window_periods: args.periods,
        samples_per_period: args.samples_per_period,
    };
    std::fs::create_dir_all(&args.out)?;
    println!("importing {}", args.fmu.display());
    let bar = indicatif::ProgressBar::new((plan.settle_periods + plan.window_periods) as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg:>14} [{bar:40}] {pos}/{len} mesh periods, {elapsed} (eta {eta})",
        )?
        .progress_chars("=> "),
    );
    bar.set_message("settling");
    // indicatif draws nothing when stderr is not a terminal (a CI log): then print a
    // line every tenth of the run instead.
    let lines = !std::io::stderr().is_terminal();
    let progress = |run: &str, done: usize, total: usize| {
        let phase = if done <= plan.settle_periods {
            "settling"
        } else {
            "recording"
        };
        if lines {
            if done.is_multiple_of((total / 10).max(1)) || done == total {
                eprintln!("{run}: {phase}: {done}/{total} mesh periods");
            }
        } else {
            bar.set_message(phase);
            bar.set_position(done as u64);
        }
    };
    let rec = importer::run_paper_case(&args.fmu, plan, &mut |done, total| {
        progress("given", done, total)
    })?;
    let iso6336 = [("meshStiffness", 2)];
    let rec_iso = importer::run_paper_case_with(&args.fmu, plan, &iso6336, &mut |done, total| {
        progress("iso6336", done, total)
    })?;
    bar.finish_with_message("simulated");
    let simulated = started.elapsed();

    let csv = args.out.join("paper_outputs.csv");
    write_csv(&rec, &csv)?;
    let summary = summary::summarize(&rec)?;
    let comparison = comparison::Comparison {
        given: comparison::run_of("given", comparison::stiffness_of(&args.fmu, &[])?, &summary),
        iso6336: comparison::run_of(
            "iso6336",
            comparison::stiffness_of(&args.fmu, &iso6336)?,
            &summary::summarize(&rec_iso)?,
        ),
    };
    // The summary's keys in their order, then the comparison.
    #[derive(serde::Serialize)]
    struct WithComparison<'a> {
        #[serde(flatten)]
        summary: &'a summary::Summary,
        stiffness_comparison: &'a comparison::Comparison,
    }
    let json = WithComparison {
        summary: &summary,
        stiffness_comparison: &comparison,
    };
    std::fs::write(
        args.out.join("summary.json"),
        serde_json::to_string_pretty(&json)? + "\n",
    )?;

    figures::register_fonts()?;
    let titles = [
        "pinion, y direction",
        "gear, y direction",
        "gear, z direction",
    ];
    let files = [
        "figure3_pinion_y.png",
        "figure4_gear_y.png",
        "figure5_gear_z.png",
    ];
    for (((figure, coordinate), title), file) in summary::FIGURES.iter().zip(titles).zip(files) {
        figures::coordinate_figure(&rec, *figure, coordinate, title, &args.out.join(file))?;
    }
    forces::force_figure(&rec, 4, &args.out.join("mesh_forces.png"))?;

    print!("{}", summary::table(&summary));
    print!("{}", comparison::table(&comparison));
    println!(
        "wrote {} ({} samples x {} outputs), 4 figures and summary.json to {}; simulation {:.1} s, total {:.1} s",
        csv.display(),
        rec.time.len(),
        rec.names.len(),
        args.out.display(),
        simulated.as_secs_f64(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn main() {
    if let Err(e) = run(Args::parse()) {
        eprintln!("paper: {e}");
        std::process::exit(1);
    }
}
