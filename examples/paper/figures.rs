//! The PNG figures: for each of the paper's Figures 3-5 a time history, a phase portrait,
//! an amplitude spectrum with the mesh harmonics marked and a Poincare section, in the
//! paper's dimensionless units (bottom and left axes) with SI on the top and right axes;
//! the panel helpers are shared with `forces.rs`.

use crate::analysis;
use crate::importer::Recording;
use crate::summary::{self, HARMONICS};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::error::Error;
use std::ops::Range;
use std::path::Path;

pub(crate) type Panel<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
/// How one axis writes its tick labels.
type TickFormat = Box<dyn Fn(&f64) -> String>;
pub(crate) type Outcome = Result<(), Box<dyn Error>>;

pub(crate) const FONT: &str = "sans-serif";
const POINCARE: RGBColor = RGBColor(200, 30, 30);
const HARMONIC_MARK: RGBColor = RGBColor(230, 120, 0);
pub(crate) const LEFT: RGBColor = RGBColor(20, 80, 180);
pub(crate) const RIGHT: RGBColor = RGBColor(240, 140, 0);
pub(crate) const LOSS: RGBColor = RGBColor(255, 215, 215);
pub(crate) const BACK: RGBColor = RGBColor(215, 200, 255);

pub(crate) fn rpm(case: &crate::importer::Case) -> f64 {
    case.speed * 60.0 / (2.0 * std::f64::consts::PI)
}

/// ab_glyph draws with fonts registered here, so no system font library is needed.
pub fn register_fonts() -> Result<(), String> {
    plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
        .and_then(|_| plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold()))
        .map_err(|_| "the embedded DejaVu Sans font was refused".to_string())
}

/// A linear panel: primary (dimensionless) ranges and descriptions, and the factors that
/// turn a primary value into the SI value of the secondary axes.
pub(crate) struct Axes {
    pub(crate) x: Range<f64>,
    pub(crate) y: Range<f64>,
    pub(crate) x_desc: String,
    pub(crate) y_desc: String,
    pub(crate) x_si: (f64, String),
    pub(crate) y_si: (f64, String),
}

pub(crate) fn padded(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return -1.0..1.0;
    }
    let span = (hi - lo).max(1e-9 * hi.abs().max(1.0));
    (lo - 0.06 * span)..(hi + 0.06 * span)
}

/// Tick labels with as many decimals as the axis span needs, and never "-0".
fn tick(value: f64, span: f64) -> String {
    let decimals = (1.0 - span.abs().max(1e-300).log10().floor()).clamp(0.0, 8.0) as usize;
    // A tick meant to be zero arrives as round-off.
    let value = if value.abs() < 1e-9 * span.abs() {
        0.0
    } else {
        value
    };
    if decimals > 4 {
        return if value == 0.0 {
            "0".to_string()
        } else {
            format!("{value:.1e}")
        };
    }
    let text = format!("{value:.decimals$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// Room above the curves for the legend.
pub(crate) fn headroom(range: &Range<f64>) -> Range<f64> {
    range.start..range.end + 0.3 * (range.end - range.start)
}

pub(crate) fn scaled(range: &Range<f64>, factor: f64) -> Range<f64> {
    let (a, b) = (range.start * factor, range.end * factor);
    a.min(b)..a.max(b)
}

pub(crate) fn linear_panel<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    axes: &Axes,
    draw: impl FnOnce(&mut Panel<'a, 'b>) -> Outcome,
) -> Outcome {
    let (sx, sy) = (scaled(&axes.x, axes.x_si.0), scaled(&axes.y, axes.y_si.0));
    let spans = [
        axes.x.end - axes.x.start,
        axes.y.end - axes.y.start,
        sx.end - sx.start,
        sy.end - sy.start,
    ];
    let formats: [TickFormat; 4] = [
        Box::new(move |v| tick(*v, spans[0])),
        Box::new(move |v| tick(*v, spans[1])),
        Box::new(move |v| tick(*v, spans[2])),
        Box::new(move |v| tick(*v, spans[3])),
    ];
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 24).into_font().style(FontStyle::Bold))
        .margin(12)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .top_x_label_area_size(48)
        .right_y_label_area_size(78)
        .build_cartesian_2d(axes.x.clone(), axes.y.clone())?
        .set_secondary_coord(sx, sy);
    chart
        .configure_mesh()
        .x_label_formatter(&formats[0])
        .y_label_formatter(&formats[1])
        .x_desc(axes.x_desc.as_str())
        .y_desc(axes.y_desc.as_str())
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(235, 235, 235))
        .x_labels(8)
        .y_labels(8)
        .draw()?;
    chart
        .configure_secondary_axes()
        .x_label_formatter(&formats[2])
        .y_label_formatter(&formats[3])
        .x_desc(axes.x_si.1.as_str())
        .y_desc(axes.y_si.1.as_str())
        .label_style((FONT, 15).into_font().color(&RGBColor(90, 90, 90)))
        .axis_desc_style((FONT, 17).into_font().color(&RGBColor(90, 90, 90)))
        .x_labels(6)
        .y_labels(8)
        .draw()?;
    draw(&mut chart)?;
    Ok(())
}

/// One of the paper's Figures 3-5 for one coordinate.
pub fn coordinate_figure(
    rec: &Recording,
    figure: usize,
    coordinate: &str,
    title: &str,
    path: &Path,
) -> Outcome {
    let case = rec.case;
    let (p, rate) = summary::phase_trajectory(rec, coordinate)?;
    let step_tau = rec.step * case.w_n;
    let spp = rec.plan.samples_per_period;
    let length_si = case.b_n * 1e6; // um per unit p
    let velocity_si = case.b_n * case.w_n; // m/s per unit dp/dtau
    let sections = analysis::poincare_indices(p.len(), spp);
    let paper_index = summary::COORDINATES
        .iter()
        .position(|c| *c == coordinate)
        .unwrap_or(0)
        + 1;

    let root = BitMapBackend::new(path, (1800, 1360)).into_drawing_area();
    root.fill(&WHITE)?;
    let (header, body) = root.split_vertically(64);
    header.draw(&Text::new(
        format!(
            "Figure {figure}: {title} (p{paper_index} = {coordinate} / b_n), paper case, {:.0} rpm",
            rpm(&case)
        ),
        (24, 16),
        (FONT, 30).into_font().style(FontStyle::Bold),
    ))?;
    let panels = body.split_evenly((2, 2));

    // (a) the last few mesh periods, with the Poincare samples on the trace.
    let shown = (10 * spp).min(p.len());
    let first = p.len() - shown;
    let tau0 = rec.time[0] * case.w_n;
    let tau: Vec<f64> = (0..p.len()).map(|i| tau0 + i as f64 * step_tau).collect();
    let time_axes = Axes {
        x: tau[first]..tau[p.len() - 1],
        y: padded(p[first..].iter().copied()),
        x_desc: "dimensionless time tau = w_n t".into(),
        y_desc: format!("p{paper_index}"),
        x_si: (1e3 / case.w_n, "time t (ms)".into()),
        y_si: (length_si, "displacement (um)".into()),
    };
    let caption = "(a) time history, last 10 mesh periods (dots: once per period)";
    linear_panel(&panels[0], caption, &time_axes, |c| {
        c.draw_series(LineSeries::new(
            (first..p.len()).map(|i| (tau[i], p[i])),
            LEFT.stroke_width(2),
        ))?;
        c.draw_series(
            sections
                .iter()
                .filter(|&&i| i >= first)
                .map(|&i| Circle::new((tau[i], p[i]), 5, POINCARE.filled())),
        )?;
        Ok(())
    })?;

    // (b) phase portrait of the whole window; (d) uses the same ranges, so a single
    // repeating point (period 1) shows where it sits on the orbit.
    let phase_axes = Axes {
        x: padded(p.iter().copied()),
        y: padded(rate.iter().copied()),
        x_desc: format!("p{paper_index}"),
        y_desc: format!("dp{paper_index}/dtau"),
        x_si: (length_si, "displacement (um)".into()),
        y_si: (velocity_si, "velocity (m/s)".into()),
    };
    linear_panel(&panels[1], "(b) phase portrait", &phase_axes, |c| {
        c.draw_series(LineSeries::new(
            p.iter().copied().zip(rate.iter().copied()),
            LEFT.mix(0.8),
        ))?;
        Ok(())
    })?;

    spectrum_panel(&panels[2], rec, &p)?;

    let motion = summary::motion_of(rec, coordinate)?.describe();
    let caption = format!("(d) Poincare section: {motion}, {} points", sections.len());
    linear_panel(&panels[3], &caption, &phase_axes, |c| {
        c.draw_series(LineSeries::new(
            p.iter().copied().zip(rate.iter().copied()),
            RGBColor(215, 215, 215),
        ))?;
        c.draw_series(
            sections
                .iter()
                .map(|&i| Circle::new((p[i], rate[i]), 4, POINCARE.filled())),
        )?;
        Ok(())
    })?;
    root.present()?;
    Ok(())
}

/// (c) amplitude spectrum on a log scale, mesh harmonics marked and numbered.
fn spectrum_panel(area: &Area, rec: &Recording, p: &[f64]) -> Outcome {
    let case = rec.case;
    let spectrum = analysis::amplitude_spectrum(p, rec.step * case.w_n);
    // Bin frequencies are in cycles per unit tau; 2 pi of them make omega / w_n.
    let omega: Vec<f64> = spectrum
        .frequency
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect();
    let ratio = case.w_h / case.w_n;
    let x_max = (HARMONICS as f64 + 0.5) * ratio;
    let top = spectrum
        .amplitude
        .iter()
        .cloned()
        .fold(0.0, f64::max)
        .max(1e-12);
    let floor = top * 1e-7;
    let y = floor..top * 3.0;
    let hz = case.w_n / (2.0 * std::f64::consts::PI) / 1e3;
    let um = case.b_n * 1e6;
    let mut chart = ChartBuilder::on(area)
        .caption(
            "(c) amplitude spectrum (mesh harmonics h x f_m marked)",
            (FONT, 24).into_font().style(FontStyle::Bold),
        )
        .margin(12)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .top_x_label_area_size(48)
        .right_y_label_area_size(78)
        .build_cartesian_2d(0.0..x_max, y.clone().log_scale())?
        .set_secondary_coord(0.0..x_max * hz, (y.start * um..y.end * um).log_scale());
    chart
        .configure_mesh()
        .x_desc("dimensionless frequency omega / w_n")
        .y_desc("amplitude of p")
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(235, 235, 235))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    chart
        .configure_secondary_axes()
        .x_desc("frequency (kHz)")
        .y_desc("amplitude (um)")
        .label_style((FONT, 15).into_font().color(&RGBColor(90, 90, 90)))
        .axis_desc_style((FONT, 17).into_font().color(&RGBColor(90, 90, 90)))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    for h in 1..=HARMONICS {
        let x = h as f64 * ratio;
        chart.draw_series(DashedLineSeries::new(
            vec![(x, floor), (x, top * 3.0)],
            6,
            4,
            HARMONIC_MARK.stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{h}"),
            (x + 0.03 * ratio, top * 1.6),
            (FONT, 15).into_font().color(&HARMONIC_MARK),
        )))?;
    }
    chart.draw_series(
        omega
            .iter()
            .zip(&spectrum.amplitude)
            .skip(1)
            .filter(|(w, a)| **w <= x_max && **a > floor)
            .map(|(&w, &a)| PathElement::new(vec![(w, floor), (w, a)], LEFT.stroke_width(2))),
    )?;
    Ok(())
}
