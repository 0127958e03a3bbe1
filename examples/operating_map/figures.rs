//! `operating_map.png`: two heat maps over pinion speed x motor torque, the dynamic factor
//! K_v (upper) and the fraction of time separated (lower), each cell one map point, each
//! with its colour bar.

use crate::map::MapPoint;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::error::Error;
use std::path::Path;

type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
type Outcome = Result<(), Box<dyn Error>>;

const FONT: &str = "sans-serif";

/// Stops of the viridis colour map, low to high.
const VIRIDIS: [(u8, u8, u8); 6] = [
    (68, 1, 84),
    (65, 68, 135),
    (42, 120, 142),
    (34, 168, 132),
    (122, 209, 81),
    (253, 231, 37),
];

/// ab_glyph draws with fonts registered here, so no system font library is needed.
pub fn register_fonts() -> Result<(), String> {
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font was refused".to_string())
}

/// The colour of `value` on [lo, hi], linear between the stops.
fn colour(value: f64, lo: f64, hi: f64) -> RGBColor {
    let t = if hi > lo {
        ((value - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The cell edges around ascending grid values: midpoints, the ends half a gap out.
fn edges(values: &[f64]) -> Vec<f64> {
    match values {
        [] => Vec::new(),
        [v] => vec![v - 0.5 * v.abs().max(1e-9), v + 0.5 * v.abs().max(1e-9)],
        _ => {
            let n = values.len();
            let mut out = vec![values[0] - 0.5 * (values[1] - values[0])];
            out.extend(values.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            out.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
            out
        }
    }
}

fn grid_values(points: &[MapPoint], key: fn(&MapPoint) -> (usize, f64)) -> Vec<f64> {
    let mut values: Vec<(usize, f64)> = points.iter().map(key).collect();
    values.sort_by_key(|v| v.0);
    values.dedup_by_key(|v| v.0);
    values.into_iter().map(|v| v.1).collect()
}

/// One heat map of `value` and its colour bar on [lo, hi].
fn panel(
    area: &Area,
    points: &[MapPoint],
    title: &str,
    torque_label: &str,
    value: fn(&MapPoint) -> f64,
    (lo, hi): (f64, f64),
) -> Outcome {
    let speeds = edges(&grid_values(points, |m| (m.speed_point, m.point.speed_rpm)));
    let torques = edges(&grid_values(points, |m| {
        (m.torque_level, m.torque_fraction)
    }));
    let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 - 150);
    let mut chart = ChartBuilder::on(&map_area)
        .caption(title, (FONT, 22).into_font())
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(
            speeds[0]..speeds[speeds.len() - 1],
            torques[0]..torques[torques.len() - 1],
        )?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_label_formatter(&|v| format!("{v:.0}"))
        .x_desc("pinion speed (rpm)")
        .y_desc(torque_label)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    chart.draw_series(points.iter().map(|m| {
        let (i, j) = (m.speed_point, m.torque_level);
        Rectangle::new(
            [(speeds[i], torques[j]), (speeds[i + 1], torques[j + 1])],
            colour(value(m), lo, hi).filled(),
        )
    }))?;

    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut bar = ChartBuilder::on(&bar_area)
        .margin_top(46)
        .margin_bottom(54)
        .margin_right(12)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, lo..lo + span)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FONT, 15))
        .draw()?;
    let steps = 100;
    bar.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        Rectangle::new(
            [(0.0, lo + a * span), (1.0, lo + b * span)],
            colour(lo + (a + b) / 2.0 * span, lo, hi).filled(),
        )
    }))?;
    Ok(())
}

/// `paper_torque` (N m) labels the torque axis, in fractions of it.
pub fn operating_map(points: &[MapPoint], paper_torque: f64, path: &Path) -> Outcome {
    let torque_label = format!("motor torque T_p / {paper_torque} N m");
    let root = BitMapBackend::new(path, (1400, 1200)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 1));
    let kv_max = points.iter().map(MapPoint::kv_max).fold(1.0, f64::max);
    let separated = points
        .iter()
        .map(MapPoint::separated_fraction)
        .fold(1e-3, f64::max);
    panel(
        &panels[0],
        points,
        "largest dynamic factor K_v = max F_i / F_st,i",
        &torque_label,
        MapPoint::kv_max,
        (1.0, kv_max),
    )?;
    panel(
        &panels[1],
        points,
        "fraction of time separated (contact loss)",
        &torque_label,
        MapPoint::separated_fraction,
        (0.0, separated),
    )?;
    root.present()?;
    Ok(())
}
