//! The three contact laws over one contact-loss cycle at 6700 rpm (docs/model.md
//! section 3): the left helix's normal force against time, one curve per law, with the
//! separated intervals shaded. Writes `docs/figures/contact_laws.png` (or the path given
//! as the first argument) and prints one JSON line per law.
//!
//! `cargo run --release --example contact_laws`

use double_helical_gear::model::{ContactLaw, ContactMode, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use plotters::prelude::*;
use std::f64::consts::PI;

const FONT: &str = "sans-serif";
const RPM: f64 = 6700.0;
/// Settling before the window, and the window: four mesh periods around a separation.
const SETTLE: f64 = 0.02;
const SAMPLE: f64 = 2e-7;

struct Curve {
    law: ContactLaw,
    color: RGBColor,
    /// (time from the window's start in ms, F in N, separated).
    points: Vec<(f64, f64, bool)>,
}

fn run(law: ContactLaw, window: (f64, f64)) -> Vec<(f64, f64, bool)> {
    let params = Params {
        speed: RPM * PI / 30.0,
        contact_law: law,
        ..Params::default()
    };
    let mut sim = Simulation::new(params, SolverOptions::default(), Torques::default(), 0.0)
        .expect("the paper's parameters at 6700 rpm are valid");
    sim.advance_to(window.0).expect("settling run");
    let n = ((window.1 - window.0) / SAMPLE).round() as usize;
    (0..=n)
        .map(|k| {
            let t = window.0 + k as f64 * SAMPLE;
            sim.advance_to(t).expect("window run");
            let o = sim.outputs();
            let separated = sim.modes()[0] == ContactMode::Separated;
            ((t - window.0) * 1e3, o.mesh[0].force, separated)
        })
        .collect()
}

/// The start of the first separation of the left helix after `SETTLE` under the paper's
/// law, one mesh period before it, and four mesh periods long.
fn window() -> (f64, f64) {
    let params = Params {
        speed: RPM * PI / 30.0,
        ..Params::default()
    };
    let period = 2.0 * PI / (params.z_p as f64 * params.speed);
    let mut sim = Simulation::new(params, SolverOptions::default(), Torques::default(), 0.0)
        .expect("valid parameters");
    sim.advance_to(SETTLE).expect("settling run");
    let mut t = SETTLE;
    loop {
        t += period / 100.0;
        let events = sim.advance_to(t).expect("search run");
        if let Some(e) = events
            .iter()
            .find(|e| e.helix == 0 && e.to == ContactMode::Separated)
        {
            let start = e.time - period;
            return (start, start + 4.0 * period);
        }
        assert!(t < SETTLE + 0.05, "no contact loss at {RPM} rpm");
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "docs/figures/contact_laws.png".into());
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font was refused")?;
    let window = window();
    let curves: Vec<Curve> = [
        (ContactLaw::Paper, RGBColor(20, 80, 180)),
        (ContactLaw::KelvinVoigt, RGBColor(240, 140, 0)),
        (ContactLaw::NoTension, RGBColor(30, 150, 60)),
    ]
    .into_iter()
    .map(|(law, color)| Curve {
        law,
        color,
        points: run(law, window),
    })
    .collect();
    for c in &curves {
        let min = c.points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let max = c
            .points
            .iter()
            .map(|p| p.1)
            .fold(f64::NEG_INFINITY, f64::max);
        let separated = c.points.iter().filter(|p| p.2).count() as f64 / c.points.len() as f64;
        println!(
            "{{\"law\":\"{:?}\",\"window_start_s\":{:.6},\"min_force_N\":{min:.1},\"max_force_N\":{max:.1},\"separated_fraction\":{separated:.3}}}",
            c.law, window.0
        );
    }
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
            (a.min(f), b.max(f))
        });
    let span = hi - lo;
    let x_end = (window.1 - window.0) * 1e3;
    let root = BitMapBackend::new(&path, (1200, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Normal force of the left helix at {RPM} rpm: the three contact laws"),
            (FONT, 22),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_end, (lo - 0.05 * span)..(hi + 0.05 * span))?;
    chart
        .configure_mesh()
        .x_desc("time in the window (ms)")
        .y_desc("F_l (N)")
        .label_style((FONT, 15))
        .draw()?;
    // Separated intervals of the paper's law, shaded.
    let paper = &curves[0].points;
    for w in paper.windows(2).filter(|w| w[0].2) {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(w[0].0, lo - 0.05 * span), (w[1].0, hi + 0.05 * span)],
            RGBColor(255, 225, 225).filled(),
        )))?;
    }
    for c in &curves {
        chart
            .draw_series(LineSeries::new(
                c.points.iter().map(|p| (p.0, p.1)),
                c.color.stroke_width(2),
            ))?
            .label(format!("{:?}", c.law))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.color.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    println!("wrote {path}");
    Ok(())
}
