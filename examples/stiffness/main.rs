//! The mesh stiffness from the gear geometry (docs/model.md section 11): k(t) of the
//! paper's gear over three mesh periods, `meshStiffness = given` against `iso6336`, and
//! the table of five gears of docs/model.md.
//!
//!     cargo run --release --example stiffness [-- --out docs/figures]
//!
//! Writes `stiffness_given_vs_iso6336.png` to `results/stiffness/` (the default) or to the
//! directory given with `--out`, and the table (printed too) to `--table`
//! (`results/stiffness/five_gears.md`).

use clap::Parser;
use double_helical_gear::model::{GearModel, MeshPhase, MeshStiffness, Params, N_STATES};
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(about = "k(t) given vs iso6336 and the table of five gears")]
struct Args {
    /// Output directory of the figure.
    #[arg(long, default_value = "results/stiffness")]
    out: PathBuf,
    /// The table of five gears (Markdown).
    #[arg(long, default_value = "results/stiffness/five_gears.md")]
    table: PathBuf,
}

const FONT: &str = "sans-serif";

/// The five gears of the table (one helix of face width B / 2).
fn gears() -> Vec<(&'static str, Params)> {
    let iso = Params {
        mesh_stiffness: MeshStiffness::Iso6336,
        ..Params::default()
    };
    vec![
        ("the paper's", iso.clone()),
        (
            "spur",
            Params {
                z_p: 20,
                z_g: 40,
                beta: 0.0,
                face_width: 40e-3,
                ..iso.clone()
            },
        ),
        (
            "eps_beta = 1",
            Params {
                z_p: 25,
                z_g: 75,
                beta: (PI * 3e-3 / 30e-3).asin(),
                ..iso.clone()
            },
        ),
        (
            "high contact",
            Params {
                z_p: 60,
                z_g: 120,
                m_n: 2e-3,
                alpha_n: 17.5f64.to_radians(),
                beta: 0.0,
                face_width: 40e-3,
                h_ap: 1.3,
                h_fp: 1.6,
                ..iso.clone()
            },
        ),
        (
            "ISO/TR 6336-30 ex. 1",
            Params {
                z_p: 17,
                z_g: 103,
                m_n: 8e-3,
                x_p: 0.145,
                beta: 15.8f64.to_radians(),
                face_width: 0.2,
                h_fp: 1.4,
                ..iso
            },
        ),
    ]
}

/// The table (full load: no light-load factor).
fn table() -> Result<String, String> {
    let mut out = String::from(
        "| gear | z_p / z_g | m_n (mm) | beta (deg) | b (mm) | eps_alpha | eps_beta | c' | \
         c_gamma_alpha | K_mean (N/m) | k=1 | k=2 | k=3 | n_E1 (rpm) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (name, p) in gears() {
        let model = GearModel::new(p.clone()).map_err(|e| format!("{name}: {e}"))?;
        let g = model.geometry();
        let lines = g.contact_lines(&p);
        out += &format!(
            "| {name} | {} / {} | {} | {:.2} | {} | {:.4} | {:.4} | {:.3} | {:.3} | {:.3e} | \
             {:.4} | {:.4} | {:.4} | {:.0} |\n",
            p.z_p,
            p.z_g,
            p.m_n * 1e3,
            p.beta.to_degrees(),
            p.face_width * 1e3 / 2.0,
            g.eps_alpha,
            g.eps_beta,
            g.c_prime,
            g.c_gamma_alpha,
            g.k_mean,
            lines.amplitude(1),
            lines.amplitude(2),
            lines.amplitude(3),
            g.n_e1
        );
    }
    Ok(out)
}

/// k(t) of the left helix over three mesh periods at the nominal speed (`meshPhase = time`).
fn stiffness(stiffness: MeshStiffness) -> Result<Vec<(f64, f64)>, String> {
    let model = GearModel::new(Params {
        mesh_stiffness: stiffness,
        mesh_phase: MeshPhase::Time,
        ..Params::default()
    })
    .map_err(|e| e.to_string())?;
    let period = 2.0 * PI / model.geometry().w_h;
    let y = [0.0; N_STATES];
    Ok((0..=600)
        .map(|i| {
            let t = 3.0 * period * i as f64 / 600.0;
            (t / period, model.mesh(0, t, &y).k)
        })
        .collect())
}

fn figure(path: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    let given = stiffness(MeshStiffness::Given)?;
    let iso = stiffness(MeshStiffness::Iso6336)?;
    let root = BitMapBackend::new(path, (1000, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = given
        .iter()
        .chain(&iso)
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let span = hi - lo;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "mesh stiffness of one helix of the paper's gear, 5000 rpm",
            (FONT, 22),
        )
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..3.0, (lo - 0.1 * span) / 1e8..(hi + 0.1 * span) / 1e8)?;
    chart
        .configure_mesh()
        .x_desc("time / mesh period")
        .y_desc("k (1e8 N/m)")
        .label_style((FONT, 15))
        .draw()?;
    let blue = RGBColor(20, 80, 180);
    let orange = RGBColor(230, 120, 0);
    chart
        .draw_series(LineSeries::new(
            given.iter().map(|p| (p.0, p.1 / 1e8)),
            blue.stroke_width(2),
        ))?
        .label("given: K_mn + K_ma sin (the paper's)")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], blue.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(
            iso.iter().map(|p| (p.0, p.1 / 1e8)),
            orange.stroke_width(2),
        ))?
        .label("iso6336: ISO 6336-1 mean, contact lines (8 harmonics)")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], orange.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .position(SeriesLabelPosition::LowerRight)
        .draw()?;
    root.present()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font was refused")?;
    std::fs::create_dir_all(&args.out)?;
    let png = args.out.join("stiffness_given_vs_iso6336.png");
    figure(&png)?;
    let table = table()?;
    if let Some(dir) = args.table.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&args.table, &table)?;
    print!("{table}");
    println!("wrote {} and {}", png.display(), args.table.display());
    Ok(())
}
