//! Sliding friction at the teeth (docs/model.md section 12): the friction torques of both
//! wheels and the loss power over three mesh periods of the paper's case, and the mesh
//! efficiency against speed (a sweep) for two friction coefficients and the ISO law.
//!
//!     cargo run --release --example friction [-- --out docs/figures]
//!
//! Writes `friction_torques.png`, `friction_efficiency.png` and `efficiency.csv` to
//! `results/friction/` (the default) or to the directory given with `--out`. Each speed
//! point runs 20 ms from the equilibrium and reports the efficiency over its last 10 ms;
//! its load torque is the motor's less the loss (the efficiency of a first run), so that
//! the pair holds its speed as a driven machine would.

use clap::Parser;
use double_helical_gear::model::{FrictionLaw, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(about = "friction torques over three mesh periods and the efficiency against speed")]
struct Args {
    /// Output directory of the figures and the table.
    #[arg(long, default_value = "results/friction")]
    out: PathBuf,
    /// Speed points of the sweep, 1000 to 9000 rpm.
    #[arg(long, default_value_t = 81)]
    points: usize,
}

const FONT: &str = "sans-serif";

/// The paper's case with friction at `rpm`, the load torque lowered by `efficiency`.
fn simulation(law: FrictionLaw, mu: f64, rpm: f64, efficiency: f64) -> Result<Simulation, String> {
    let params = Params {
        speed: rpm * PI / 30.0,
        friction_law: law,
        mu,
        ..Params::default()
    };
    let torques = Torques {
        motor: 300.0,
        load: 900.0 * efficiency,
    };
    Simulation::new(params, SolverOptions::default(), torques, 0.0).map_err(|e| e.to_string())
}

/// The efficiency over 10 to 20 ms (1 ms communication steps).
fn efficiency_of(sim: &mut Simulation) -> Result<f64, String> {
    let (mut loss, mut input) = (0.0, 0.0);
    for k in 1..=20 {
        sim.advance_to(k as f64 * 1e-3).map_err(|e| e.to_string())?;
        if k > 10 {
            let w = sim.last_work().ok_or("the friction is on")?;
            loss += w.loss;
            input += w.input;
        }
    }
    Ok(1.0 - loss / input)
}

/// The efficiency at `rpm`, from a run whose load takes a first run's efficiency.
fn efficiency(law: FrictionLaw, mu: f64, rpm: f64) -> Result<f64, String> {
    let first = efficiency_of(&mut simulation(law, mu, rpm, 1.0)?)?;
    efficiency_of(&mut simulation(law, mu, rpm, first)?)
}

/// (time / mesh period, T_fp, T_fg, P_f) of the left helix over three mesh periods after
/// 20 ms, 200 samples per period.
fn three_periods() -> Result<Vec<[f64; 4]>, String> {
    let law = FrictionLaw::Constant;
    let eta = efficiency(law, 0.05, 5000.0)?;
    let mut sim = simulation(law, 0.05, 5000.0, eta)?;
    sim.advance_to(0.02).map_err(|e| e.to_string())?;
    let period = 2.0 * PI / sim.geometry().w_h;
    let mut out = Vec::new();
    for i in 0..=600 {
        let t = 0.02 + period * i as f64 / 200.0;
        sim.advance_to(t).map_err(|e| e.to_string())?;
        let o = sim.outputs();
        let m = o.mesh[0];
        out.push([
            i as f64 / 200.0,
            m.friction_pinion_torque,
            m.friction_gear_torque,
            m.loss_power,
        ]);
    }
    Ok(out)
}

fn torque_figure(
    path: &std::path::Path,
    data: &[[f64; 4]],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::new(path, (1000, 720)).into_drawing_area();
    root.fill(&WHITE)?;
    let (upper, lower) = root.split_vertically(380);
    let blue = RGBColor(20, 80, 180);
    let orange = RGBColor(230, 120, 0);
    let range = |k: usize| {
        let (lo, hi) = data
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[k]), b.max(p[k])));
        let pad = 0.1 * (hi - lo).max(1e-9);
        (lo - pad)..(hi + pad)
    };
    let (a, b) = (range(1), range(2));
    let torques = a.start.min(b.start)..a.end.max(b.end);
    let mut chart = ChartBuilder::on(&upper)
        .caption(
            "friction at the teeth, left helix, paper's case, 5000 rpm, mu = 0.05",
            (FONT, 22),
        )
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..3.0, torques)?;
    chart
        .configure_mesh()
        .x_desc("time / mesh period")
        .y_desc("friction torque (N m)")
        .label_style((FONT, 15))
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            data.iter().map(|p| (p[0], p[1])),
            blue.stroke_width(2),
        ))?
        .label("T_fp on the pinion half")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], blue.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(
            data.iter().map(|p| (p[0], p[2])),
            orange.stroke_width(2),
        ))?
        .label("T_fg on the gear half")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], orange.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .position(SeriesLabelPosition::LowerRight)
        .draw()?;
    let mut loss = ChartBuilder::on(&lower)
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..3.0, range(3))?;
    loss.configure_mesh()
        .x_desc("time / mesh period")
        .y_desc("loss power P_f (W)")
        .label_style((FONT, 15))
        .draw()?;
    loss.draw_series(LineSeries::new(
        data.iter().map(|p| (p[0], p[3])),
        BLACK.stroke_width(2),
    ))?;
    root.present()?;
    Ok(())
}

type Curve = (String, RGBColor, Vec<(f64, f64)>);

fn efficiency_figure(
    path: &std::path::Path,
    curves: &[Curve],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::new(path, (1000, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.2.iter())
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let pad = 0.1 * (hi - lo);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "mesh efficiency of the paper's gear against speed",
            (FONT, 22),
        )
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(80)
        .build_cartesian_2d(1000.0..9000.0, (lo - pad) * 100.0..(hi + pad) * 100.0)?;
    chart
        .configure_mesh()
        .x_desc("pinion speed (rpm)")
        .y_desc("efficiency (%)")
        .label_style((FONT, 15))
        .draw()?;
    for (label, color, points) in curves {
        let color = *color;
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|p| (p.0, p.1 * 100.0)),
                color.stroke_width(2),
            ))?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .position(SeriesLabelPosition::LowerLeft)
        .draw()?;
    root.present()?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font was refused")?;
    std::fs::create_dir_all(&args.out)?;
    let data = three_periods()?;
    torque_figure(&args.out.join("friction_torques.png"), &data)?;
    let laws = [
        (
            "constant, mu = 0.03",
            FrictionLaw::Constant,
            0.03,
            RGBColor(20, 80, 180),
        ),
        (
            "constant, mu = 0.06",
            FrictionLaw::Constant,
            0.06,
            RGBColor(230, 120, 0),
        ),
        (
            "iso14179 (30 mPa s, Ra 0.5 um)",
            FrictionLaw::Iso14179,
            0.0,
            RGBColor(40, 150, 60),
        ),
    ];
    let speeds: Vec<f64> = (0..args.points)
        .map(|i| 1000.0 + 8000.0 * i as f64 / (args.points - 1).max(1) as f64)
        .collect();
    let mut csv = String::from("speed_rpm,constant_mu_0.03,constant_mu_0.06,iso14179\n");
    let mut curves: Vec<Curve> = laws
        .iter()
        .map(|(label, _, _, color)| (label.to_string(), *color, Vec::new()))
        .collect();
    for &rpm in &speeds {
        csv += &format!("{rpm}");
        for (k, (_, law, mu, _)) in laws.iter().enumerate() {
            let eta = efficiency(*law, *mu, rpm)?;
            curves[k].2.push((rpm, eta));
            csv += &format!(",{eta:.8}");
        }
        csv.push('\n');
    }
    std::fs::write(args.out.join("efficiency.csv"), &csv)?;
    efficiency_figure(&args.out.join("friction_efficiency.png"), &curves)?;
    let at = |k: usize, rpm: f64| {
        curves[k]
            .2
            .iter()
            .min_by(|a, b| (a.0 - rpm).abs().total_cmp(&(b.0 - rpm).abs()))
            .map_or(f64::NAN, |p| p.1)
    };
    println!(
        "efficiency at 5000 rpm: mu 0.03 {:.5}, mu 0.06 {:.5}, iso14179 {:.5}; at 6700 rpm: {:.5}, {:.5}, {:.5}",
        at(0, 5000.0),
        at(1, 5000.0),
        at(2, 5000.0),
        at(0, 6700.0),
        at(1, 6700.0),
        at(2, 6700.0)
    );
    println!("wrote {}", args.out.display());
    Ok(())
}
