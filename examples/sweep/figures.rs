//! The PNG figures of a sweep: the bifurcation diagram (Poincare mesh deflection of each
//! helix against the swept parameter, up and down sweeps in two colours, the backlash
//! limit b_n dashed, and -b_n when the points reach it) and the dynamic factor with the contact-loss and back-side
//! fractions against the swept parameter.

use crate::engine::{Direction, Point};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::error::Error;
use std::ops::Range;
use std::path::Path;

type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
type Outcome = Result<(), Box<dyn Error>>;

const FONT: &str = "sans-serif";
const COLOURS: [(Direction, RGBColor); 3] = [
    (Direction::Up, RGBColor(20, 80, 200)),
    (Direction::Down, RGBColor(220, 40, 30)),
    (Direction::Independent, RGBColor(20, 140, 60)),
];

/// ab_glyph draws with fonts registered here, so no system font library is needed.
pub fn register_fonts() -> Result<(), String> {
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "the embedded DejaVu Sans font was refused".to_string())
}

fn padded(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return -1.0..1.0;
    }
    let span = (hi - lo).max(1e-9 * hi.abs().max(1.0));
    (lo - 0.04 * span)..(hi + 0.04 * span)
}

fn directions(points: &[Point]) -> Vec<(Direction, RGBColor)> {
    COLOURS
        .into_iter()
        .filter(|(d, _)| points.iter().any(|p| p.direction == *d))
        .collect()
}

/// One helix's Poincare deflections (um) against the swept parameter.
fn bifurcation_panel(
    area: &Area,
    points: &[Point],
    helix: usize,
    x_label: &str,
    half_backlash: f64,
) -> Outcome {
    let um = 1e6;
    let x = padded(points.iter().map(|p| p.value));
    let y = padded(
        points
            .iter()
            .flat_map(|p| p.poincare.iter().map(move |q| q.deflection[helix] * um))
            .chain([half_backlash * um]),
    );
    let name = ["left", "right"][helix];
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("Poincare section, {name} helix"),
            (FONT, 22).into_font(),
        )
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let y_range = y;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(format!("mesh deflection delta_{} (um)", &name[..1]))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    // The drive-side limit always shows; the back-side one only when points reach it.
    for level in [-half_backlash * um, half_backlash * um] {
        if !y_range.contains(&level) {
            continue;
        }
        chart.draw_series(DashedLineSeries::new(
            [(x.start, level), (x.end, level)],
            6,
            4,
            BLACK.stroke_width(1),
        ))?;
    }
    for (direction, colour) in directions(points) {
        let style = colour.mix(0.55).filled();
        chart
            .draw_series(
                points
                    .iter()
                    .filter(|p| p.direction == direction)
                    .flat_map(|p| {
                        p.poincare.iter().map(move |q| {
                            Circle::new((p.value, q.deflection[helix] * um), 1, style)
                        })
                    }),
            )?
            .label(format!("{} sweep", direction.label()))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

pub fn bifurcation(points: &[Point], x_label: &str, half_backlash: f64, path: &Path) -> Outcome {
    let root = BitMapBackend::new(path, (1400, 1100)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 1));
    for (helix, area) in panels.iter().enumerate() {
        bifurcation_panel(area, points, helix, x_label, half_backlash)?;
    }
    root.present()?;
    Ok(())
}

fn max_dynamic_factor(p: &Point) -> f64 {
    p.statistics[0]
        .dynamic_factor
        .max(p.statistics[1].dynamic_factor)
}

/// The dynamic factor (upper panel) and the fractions of time out of drive-side contact
/// (lower panel, largest of the two helices), each direction as a line in its colour.
pub fn dynamic_factor(points: &[Point], x_label: &str, path: &Path) -> Outcome {
    let root = BitMapBackend::new(path, (1400, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let (upper, lower) = root.split_vertically(600);
    let x = padded(points.iter().map(|p| p.value));
    let y = padded(points.iter().map(max_dynamic_factor).chain([1.0]));
    let mut chart = ChartBuilder::on(&upper)
        .caption(
            "dynamic factor K_v = max F_i / F_st,i",
            (FONT, 22).into_font(),
        )
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x.clone(), y)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("dynamic factor")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    let ordered = |direction: Direction| {
        let mut line: Vec<&Point> = points.iter().filter(|p| p.direction == direction).collect();
        line.sort_by(|a, b| a.value.total_cmp(&b.value));
        line
    };
    for (direction, colour) in directions(points) {
        let line = ordered(direction);
        chart
            .draw_series(LineSeries::new(
                line.iter().map(|p| (p.value, max_dynamic_factor(p))),
                colour.stroke_width(2),
            ))?
            .label(format!("{} sweep", direction.label()))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;

    let mut chart = ChartBuilder::on(&lower)
        .caption(
            "fraction of time separated (solid) and in back-side contact (dashed)",
            (FONT, 20).into_font(),
        )
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x, -0.02..1.02)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc("fraction")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()?;
    for (direction, colour) in directions(points) {
        let line = ordered(direction);
        let fraction = |p: &Point, f: fn(&crate::statistics::HelixStatistics) -> f64| {
            f(&p.statistics[0]).max(f(&p.statistics[1]))
        };
        chart.draw_series(LineSeries::new(
            line.iter()
                .map(|p| (p.value, fraction(p, |s| s.contact_loss_fraction))),
            colour.stroke_width(2),
        ))?;
        chart.draw_series(DashedLineSeries::new(
            line.iter()
                .map(|p| (p.value, fraction(p, |s| s.back_side_fraction))),
            5,
            4,
            colour.mix(0.8).stroke_width(2),
        ))?;
    }
    root.present()?;
    Ok(())
}
