//! The frequency response: the largest dynamic factor of each orbit against the speed,
//! one colour per branch, stable orbits as solid dots and unstable ones as rings, the
//! bifurcations marked.

use crate::output::Row;
use crate::Param;
use double_helical_gear::orbits::{BifurcationKind, Branch, SPEED_UNIT};
use plotters::prelude::*;
use std::error::Error;
use std::path::Path;

const FONT: &str = "sans-serif";
const COLOURS: [RGBColor; 4] = [
    RGBColor(20, 80, 200),
    RGBColor(220, 40, 30),
    RGBColor(20, 140, 60),
    RGBColor(150, 60, 170),
];

/// ab_glyph draws with fonts registered here, so no system font library is needed.
pub fn register_fonts() -> Result<(), String> {
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font was refused".to_string())
}

pub fn frequency_response(
    path: &Path,
    rows: &[Row],
    branches: &[Branch],
    param: Param,
) -> Result<(), Box<dyn Error>> {
    // The abscissa: the speed (rpm) or the torque level.
    let x_of = |r: &Row| match param {
        Param::Speed => r.speed_rpm,
        Param::Torque => r.torque_level,
    };
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let (x0, x1) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.speed_rpm), b.max(r.speed_rpm))
        });
    let y1 = rows.iter().map(|r| r.kv_max).fold(1.0, f64::max) * 1.05;
    let (x0, x1) = if x0 < x1 { (x0, x1) } else { (0.0, 1.0) };
    let mut chart = ChartBuilder::on(&root)
        .caption(
            match param {
                Param::Speed => "Periodic orbits: largest dynamic factor against speed",
                Param::Torque => "Periodic orbits: largest dynamic factor against torque level",
            },
            (FONT, 24).into_font(),
        )
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, 0.0..y1)?;
    chart
        .configure_mesh()
        .x_desc(match param {
            Param::Speed => "pinion speed (rpm)",
            Param::Torque => "torque level (factor on both torques)",
        })
        .y_desc("max K_v over the orbit")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    for (b, branch) in branches.iter().enumerate() {
        let colour = COLOURS[b % COLOURS.len()];
        let points: Vec<_> = rows.iter().filter(|r| r.branch == b).collect();
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|r| (x_of(r), r.kv_max)),
                colour.stroke_width(1),
            ))?
            .label(format!("branch {b}, period {}", branch.period))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
        chart.draw_series(points.iter().map(|r| {
            let style = if r.stable {
                colour.filled()
            } else {
                colour.stroke_width(1)
            };
            Circle::new((x_of(r), r.kv_max), 3, style)
        }))?;
        for f in &branch.bifurcations {
            let kv = points
                .get(f.after.min(points.len().saturating_sub(1)))
                .map_or(0.0, |r| r.kv_max);
            let x = match param {
                Param::Speed => f.speed / SPEED_UNIT * 1000.0,
                Param::Torque => f.value,
            };
            let mark = match f.kind {
                BifurcationKind::Fold => "F",
                BifurcationKind::PeriodDoubling => "PD",
                BifurcationKind::NeimarkSacker => "NS",
                BifurcationKind::Grazing => "G",
                BifurcationKind::BranchPoint => "BP",
            };
            chart.draw_series([Text::new(
                mark.to_string(),
                (x, kv),
                (FONT, 15).into_font().color(&BLACK),
            )])?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .draw()?;
    root.present()?;
    Ok(())
}
