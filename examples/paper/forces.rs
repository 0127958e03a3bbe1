//! The figure of both mesh forces and both dynamic factors over a few mesh periods.

use crate::figures::{
    headroom, linear_panel, padded, rpm, scaled, Axes, Outcome, Panel, BACK, FONT, LEFT, LOSS,
    RIGHT,
};
use crate::importer::Recording;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// Both mesh forces and both dynamic factors over the first few periods of the window,
/// with the spans of contact loss or back-side contact shaded.
pub fn force_figure(rec: &Recording, periods: usize, path: &Path) -> Outcome {
    let case = rec.case;
    let spp = rec.plan.samples_per_period;
    let n = (periods * spp + 1).min(rec.time.len());
    let period = case.mesh_period();
    let cycles: Vec<f64> = rec.time[..n]
        .iter()
        .map(|t| (t - rec.time[0]) / period)
        .collect();
    let force = [rec.column("mesh.left.F")?, rec.column("mesh.right.F")?];
    let factor = [rec.column("mesh.left.Kv")?, rec.column("mesh.right.Kv")?];
    let contact = [
        rec.column("mesh.left.contact")?,
        rec.column("mesh.right.contact")?,
    ];
    let static_force = case.static_force;

    let root = BitMapBackend::new(path, (1800, 1200)).into_drawing_area();
    root.fill(&WHITE)?;
    let (header, body) = root.split_vertically(64);
    header.draw(&Text::new(
        format!(
            "Mesh forces and dynamic factor over {periods} mesh periods, paper case, {:.0} rpm",
            rpm(&case)
        ),
        (24, 16),
        (FONT, 30).into_font().style(FontStyle::Bold),
    ))?;
    let (upper, lower) = body.split_vertically(body.dim_in_pixel().1 / 2);
    let x = 0.0..cycles[n - 1];
    let x_si = (period * 1e3, "time since the window start (ms)".to_string());
    let f_range = padded(
        force
            .iter()
            .flat_map(|f| f[..n].iter().copied())
            .chain([0.0, static_force]),
    );
    let f_range = headroom(&f_range);
    let k_range = padded(
        factor
            .iter()
            .flat_map(|f| f[..n].iter().copied())
            .chain([0.0, 1.0]),
    );
    let k_range = headroom(&k_range);

    // The worse of the two helices' states over each sample interval: back side, then
    // separated; drive-side contact is left white.
    let worst = |i: usize| {
        contact
            .iter()
            .map(|c| c[i].round() as i32)
            .min()
            .unwrap_or(1)
    };
    let shade = |c: &mut Panel, y: &Range<f64>| -> Outcome {
        for (state, color, label) in [
            (0, LOSS, "teeth separated"),
            (-1, BACK, "back-side contact"),
        ] {
            let spans: Vec<usize> = (0..n.saturating_sub(1))
                .filter(|&i| worst(i) == state)
                .collect();
            if spans.is_empty() {
                continue;
            }
            c.draw_series(spans.iter().map(|&i| {
                Rectangle::new(
                    [(cycles[i], y.start), (cycles[i + 1], y.end)],
                    color.filled(),
                )
            }))?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 24, y + 6)], color.filled()));
        }
        Ok(())
    };
    // Symmetric halves give identical curves: the right helix is dashed on top of the left.
    let curves = |c: &mut Panel, data: &[&[f64]; 2], what: &str| -> Outcome {
        c.draw_series(LineSeries::new(
            (0..n).map(|i| (cycles[i], data[0][i])),
            LEFT.stroke_width(4),
        ))?
        .label(format!("{what}, left helix"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], LEFT.stroke_width(4)));
        c.draw_series(DashedLineSeries::new(
            (0..n).map(|i| (cycles[i], data[1][i])),
            10,
            7,
            RIGHT.stroke_width(2),
        ))?
        .label(format!("{what}, right helix"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], RIGHT.stroke_width(2)));
        Ok(())
    };
    let axes = Axes {
        x: x.clone(),
        y: scaled(&f_range, 1e-3),
        x_desc: "mesh periods t / T_m".into(),
        y_desc: "normal mesh force F (kN)".into(),
        x_si: x_si.clone(),
        y_si: (1.0 / (static_force * 1e-3), "F / F_st".into()),
    };
    let all_drive = (0..n).all(|i| worst(i) == 1);
    let caption = if all_drive {
        "(a) normal mesh forces F_l, F_r: drive-side contact throughout"
    } else {
        "(a) normal mesh forces F_l, F_r (shaded: contact lost or on the back side)"
    };
    linear_panel(&upper, caption, &axes, |c| {
        shade(c, &axes.y)?;
        c.draw_series(DashedLineSeries::new(
            vec![(x.start, static_force * 1e-3), (x.end, static_force * 1e-3)],
            10,
            6,
            BLACK.stroke_width(2),
        ))?
        .label(format!("static force F_st = {:.0} N", static_force))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], BLACK.stroke_width(2)));
        let kilo: [Vec<f64>; 2] = [
            force[0].iter().map(|v| v * 1e-3).collect(),
            force[1].iter().map(|v| v * 1e-3).collect(),
        ];
        curves(c, &[&kilo[0], &kilo[1]], "F")?;
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, 17))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })?;
    let axes = Axes {
        x,
        y: k_range,
        x_desc: "mesh periods t / T_m".into(),
        y_desc: "dynamic factor K_v = F / F_st".into(),
        x_si,
        y_si: (static_force * 1e-3, "F (kN)".into()),
    };
    linear_panel(&lower, "(b) dynamic factors K_v,l, K_v,r", &axes, |c| {
        shade(c, &axes.y)?;
        curves(c, &[factor[0], factor[1]], "K_v")?;
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, 17))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })?;
    root.present()?;
    Ok(())
}
