//! The frequency response: the largest dynamic factor of each orbit against the speed,
//! one colour per branch, stable orbits as solid lines and unstable ones dashed, the
//! brute-force up and down sweeps as points over them, the bifurcations marked by kind.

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

const SWEEP_UP: RGBColor = RGBColor(255, 140, 0);
const SWEEP_DOWN: RGBColor = RGBColor(0, 170, 200);
/// The bifurcations' markers and legend entries.
const KINDS: [(BifurcationKind, &str, RGBColor); 5] = [
    (BifurcationKind::Fold, "F fold", BLACK),
    (
        BifurcationKind::PeriodDoubling,
        "PD period doubling",
        RGBColor(200, 0, 120),
    ),
    (
        BifurcationKind::NeimarkSacker,
        "NS Neimark-Sacker",
        RGBColor(120, 80, 0),
    ),
    (BifurcationKind::Grazing, "G grazing", RGBColor(90, 90, 90)),
    (
        BifurcationKind::BranchPoint,
        "BP branch point",
        RGBColor(0, 120, 120),
    ),
];

/// A bifurcation's marker: a disc (F), triangle (PD), ring (NS), cross (G) or hollow
/// triangle (BP), in the chart's coordinates or the legend's (a macro, as the element's
/// type follows the backend and the coordinates).
macro_rules! mark {
    ($kind:expr, $at:expr, $size:expr, $colour:expr) => {{
        let (at, size, colour): (_, i32, RGBColor) = ($at, $size, $colour);
        match $kind {
            BifurcationKind::Fold => Circle::new(at, size + 1, colour.filled()).into_dyn(),
            BifurcationKind::PeriodDoubling => {
                TriangleMarker::new(at, size + 1, colour.filled()).into_dyn()
            }
            BifurcationKind::NeimarkSacker => {
                Circle::new(at, size, colour.stroke_width(2)).into_dyn()
            }
            BifurcationKind::Grazing => Cross::new(at, size, colour.stroke_width(2)).into_dyn(),
            BifurcationKind::BranchPoint => {
                TriangleMarker::new(at, size + 1, colour.stroke_width(2)).into_dyn()
            }
        }
    }};
}

/// ab_glyph draws with fonts registered here, so no system font library is needed.
pub fn register_fonts() -> Result<(), String> {
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font was refused".to_string())
}

pub fn frequency_response(
    path: &Path,
    rows: &[Row],
    branches: &[Branch],
    sweeps: &[Vec<(f64, f64)>],
    param: Param,
) -> Result<(), Box<dyn Error>> {
    let mut marks: Vec<(BifurcationKind, f64, f64)> = Vec::new();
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
            (a.min(x_of(r)), b.max(x_of(r)))
        });
    let y1 = rows
        .iter()
        .map(|r| r.kv_max)
        .chain(sweeps.iter().flatten().map(|p| p.1))
        .fold(1.0, f64::max)
        * 1.05;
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
        .x_label_formatter(&|x| match param {
            Param::Speed => format!("{x:.0}"),
            Param::Torque => format!("{x:.2}"),
        })
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    for (b, branch) in branches.iter().enumerate() {
        let colour = COLOURS[b % COLOURS.len()];
        let points: Vec<_> = rows.iter().filter(|r| r.branch == b).collect();
        // Runs of equal stability, each sharing its first point with the run before so
        // that the curve is unbroken: stable solid, unstable dashed.
        let mut start = 0;
        let mut labelled = false;
        while start + 1 < points.len() {
            let stable = points[start + 1].stable;
            let mut end = start + 1;
            while end + 1 < points.len() && points[end + 1].stable == stable {
                end += 1;
            }
            let run = points[start..=end].iter().map(|r| (x_of(r), r.kv_max));
            if stable {
                let series = chart.draw_series(LineSeries::new(run, colour.stroke_width(2)))?;
                if !labelled {
                    labelled = true;
                    series
                        .label(format!(
                            "period {} (stable solid, unstable dashed)",
                            branch.period
                        ))
                        .legend(move |(x, y)| {
                            PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
                        });
                }
            } else {
                chart.draw_series(DashedLineSeries::new(run, 6, 4, colour.stroke_width(2)))?;
            }
            start = end;
        }
        for f in &branch.bifurcations {
            // The dynamic factor interpolated in the abscissa between the points around it.
            let x = match param {
                Param::Speed => f.speed / SPEED_UNIT * 1000.0,
                Param::Torque => f.value,
            };
            let last = points.len().saturating_sub(1);
            let (a, c) = (
                points.get(f.after.saturating_sub(1).min(last)),
                points.get(f.after.min(last)),
            );
            let kv = match (a, c) {
                (Some(a), Some(c)) if x_of(a) != x_of(c) => {
                    let w = ((x - x_of(a)) / (x_of(c) - x_of(a))).clamp(0.0, 1.0);
                    a.kv_max + w * (c.kv_max - a.kv_max)
                }
                (_, Some(c)) => c.kv_max,
                _ => continue,
            };
            marks.push((f.kind, x, kv));
        }
    }
    for (s, (points, name, colour)) in sweeps
        .iter()
        .zip([("up-sweep", SWEEP_UP), ("down-sweep", SWEEP_DOWN)])
        .map(|(p, (n, c))| (p, n, c))
        .enumerate()
    {
        let series = chart.draw_series(points.iter().map(|&(x, kv)| {
            if s == 0 {
                TriangleMarker::new((x, kv), 4, colour.filled()).into_dyn()
            } else {
                Cross::new((x, kv), 3, colour.stroke_width(1)).into_dyn()
            }
        }))?;
        series.label(name).legend(move |(x, y)| {
            if s == 0 {
                TriangleMarker::new((x + 9, y), 4, colour.filled()).into_dyn()
            } else {
                Cross::new((x + 9, y), 3, colour.stroke_width(1)).into_dyn()
            }
        });
    }
    for (kind, name, colour) in KINDS {
        let at: Vec<_> = marks.iter().filter(|m| m.0 == kind).collect();
        if at.is_empty() {
            continue;
        }
        chart
            .draw_series(
                at.iter()
                    .map(|&&(_, x, kv)| mark!(kind, (x, kv), 6, colour)),
            )?
            .label(name)
            .legend(move |(x, y)| mark!(kind, (x + 9, y), 6, colour));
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
