//! The numbers of the paper case: amplitudes, mesh forces, dynamic factors, contact
//! fractions, the periodicity of the three figures' coordinates and the paper's two claims.

use crate::analysis::{self, Motion};
use crate::importer::{Case, ImportError, Recording};

/// The coordinates of docs/model.md section 1 in the paper's order, by FMI name.
pub const COORDINATES: [&str; 12] = [
    "pinion.left.y",
    "pinion.left.z",
    "pinion.left.th",
    "pinion.right.y",
    "pinion.right.z",
    "pinion.right.th",
    "gear.left.y",
    "gear.left.z",
    "gear.left.th",
    "gear.right.y",
    "gear.right.z",
    "gear.right.th",
];

/// Dimensionless value of a coordinate: p = x / b_n, or r_b th / b_n for a rotation.
pub fn dimensionless_scale(case: &Case, coordinate: &str) -> f64 {
    if coordinate.ends_with(".th") {
        let radius = if coordinate.starts_with("pinion") {
            case.r_b
        } else {
            case.big_r_b
        };
        radius / case.b_n
    } else {
        1.0 / case.b_n
    }
}

/// A coordinate's vibration over the window: a rotation about the rigid rolling of the pair.
pub fn vibration(rec: &Recording, coordinate: &str) -> Result<Vec<f64>, ImportError> {
    let column = rec.column(coordinate)?;
    Ok(if coordinate.ends_with(".th") {
        analysis::remove_rolling(&rec.time, column, rec.plan.samples_per_period)
    } else {
        column.to_vec()
    })
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct CoordinateStats {
    pub name: String,
    /// Index k of p_k in the paper.
    pub paper_index: usize,
    /// SI unit of the peak-to-peak value.
    pub unit: &'static str,
    /// Rotations: about the rigid rolling (linear trend removed).
    pub peak_to_peak: f64,
    /// Peak-to-peak of p_k (dimensionless).
    pub peak_to_peak_p: f64,
    /// Mean over the window (rotations: 0 by construction).
    pub mean: f64,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct HelixStats {
    pub helix: &'static str,
    /// RMS of the normal mesh force F_i (N).
    pub force_rms: f64,
    pub force_max: f64,
    pub force_min: f64,
    /// F_st,i as the FMU reports it (N).
    pub static_force: f64,
    /// (T_p / 2) / (r_b cos beta) from the FMU's torque and geometry, beside its F_st.
    pub static_force_from_torque: f64,
    /// Largest K_v,i reported by the FMU.
    pub dynamic_factor_max: f64,
    /// force_max / static_force, to set beside the FMU's K_v.
    pub force_max_over_static: f64,
    pub fraction_drive_side: f64,
    /// Teeth separated (|delta| <= b_n): contact loss.
    pub fraction_contact_loss: f64,
    pub fraction_back_side: f64,
    /// Changes of contact state between consecutive samples.
    pub contact_changes: usize,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct FigureStats {
    pub figure: usize,
    pub coordinate: &'static str,
    pub paper_index: usize,
    pub motion: String,
    /// Amplitudes of mesh harmonics 1.. of p_k.
    pub harmonic_amplitudes_p: Vec<f64>,
    /// Share of the variance of p_k at the mesh harmonics.
    pub harmonic_power_fraction: f64,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Claim {
    pub statement: &'static str,
    pub holds: bool,
    pub evidence: String,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Summary {
    pub case: Case,
    pub mesh_frequency_hz: f64,
    pub mesh_period_s: f64,
    pub settle_periods: usize,
    pub window_periods: usize,
    pub samples_per_period: usize,
    pub window_start_s: f64,
    pub window_end_s: f64,
    /// Times of the Poincare samples (s), once per mesh period.
    pub poincare_times_s: Vec<f64>,
    pub coordinates: Vec<CoordinateStats>,
    pub helices: Vec<HelixStats>,
    /// Total tangential mesh force F_yl + F_yr (N).
    pub total_tangential_force_rms: f64,
    pub total_tangential_force_max: f64,
    pub figures: Vec<FigureStats>,
    pub claims: Vec<Claim>,
}

/// The three coordinates of the paper's Figures 3, 4 and 5.
pub const FIGURES: [(usize, &str); 3] =
    [(3, "pinion.left.y"), (4, "gear.left.y"), (5, "gear.left.z")];

/// Mesh harmonics reported and marked.
pub const HARMONICS: usize = 8;

/// Poincare points repeating to this fraction of the signal's spread count as the same.
pub const POINCARE_TOLERANCE: f64 = 1e-3;

/// p_k and dp_k/dtau of a coordinate over the window.
pub fn phase_trajectory(
    rec: &Recording,
    coordinate: &str,
) -> Result<(Vec<f64>, Vec<f64>), ImportError> {
    let scale = dimensionless_scale(&rec.case, coordinate);
    let p: Vec<f64> = vibration(rec, coordinate)?
        .iter()
        .map(|v| v * scale)
        .collect();
    let rate = analysis::derivative(&p, rec.step * rec.case.w_n);
    Ok((p, rate))
}

pub fn motion_of(rec: &Recording, coordinate: &str) -> Result<Motion, ImportError> {
    let (p, rate) = phase_trajectory(rec, coordinate)?;
    let points: Vec<(f64, f64)> = analysis::poincare_indices(p.len(), rec.plan.samples_per_period)
        .into_iter()
        .map(|i| (p[i], rate[i]))
        .collect();
    Ok(analysis::classify_motion(
        &points,
        analysis::peak_to_peak(&p),
        analysis::peak_to_peak(&rate),
        POINCARE_TOLERANCE,
    ))
}

fn helix_stats(rec: &Recording, side: &'static str) -> Result<HelixStats, ImportError> {
    let force = rec.column(&format!("mesh.{side}.F"))?;
    let factor = rec.column(&format!("mesh.{side}.Kv"))?;
    let contact = rec.column(&format!("mesh.{side}.contact"))?;
    let (force_min, force_max) = analysis::min_max(force);
    let static_force = rec.case.static_force;
    Ok(HelixStats {
        helix: side,
        force_rms: analysis::rms(force),
        force_max,
        force_min,
        static_force,
        static_force_from_torque: rec.case.static_force_from_torque(),
        dynamic_factor_max: analysis::min_max(factor).1,
        force_max_over_static: force_max / static_force,
        fraction_drive_side: analysis::fraction_in_state(contact, 1),
        fraction_contact_loss: analysis::fraction_in_state(contact, 0),
        fraction_back_side: analysis::fraction_in_state(contact, -1),
        contact_changes: analysis::state_changes(contact),
    })
}

fn ptp_p(coords: &[CoordinateStats], name: &str) -> f64 {
    coords
        .iter()
        .find(|c| c.name == name)
        .map_or(f64::NAN, |c| c.peak_to_peak_p)
}

/// Four significant digits whatever the magnitude (the axial amplitudes are tiny).
fn sig(x: f64) -> String {
    if x != 0.0 && x.abs() < 0.01 {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}

fn claims(coords: &[CoordinateStats]) -> Vec<Claim> {
    // Left and right halves: the larger of the two, so a claim cannot hold by one half.
    let p = |a: &str, b: &str| ptp_p(coords, a).max(ptp_p(coords, b));
    let (py, gy) = (
        p("pinion.left.y", "pinion.right.y"),
        p("gear.left.y", "gear.right.y"),
    );
    let (pz, gz) = (
        p("pinion.left.z", "pinion.right.z"),
        p("gear.left.z", "gear.right.z"),
    );
    let verdict = |smaller: bool| if smaller { "smaller" } else { "not smaller" };
    vec![
        Claim {
            statement:
                "the gear's vibration amplitude is smaller than the pinion's in the same direction (y and z)",
            holds: gy < py && gz < pz,
            evidence: format!(
                "peak-to-peak of p: y gear {} vs pinion {} ({}); z gear {} vs pinion {} ({})",
                sig(gy),
                sig(py),
                verdict(gy < py),
                sig(gz),
                sig(pz),
                verdict(gz < pz)
            ),
        },
        Claim {
            statement: "the gear's amplitude in z is larger than its amplitude in y",
            holds: gz > gy,
            evidence: format!(
                "peak-to-peak of p for the gear: z {} vs y {} (z / y = {})",
                sig(gz),
                sig(gy),
                sig(gz / gy)
            ),
        },
    ]
}

pub fn summarize(rec: &Recording) -> Result<Summary, ImportError> {
    let case = rec.case;
    let mut coordinates = Vec::new();
    for (k, name) in COORDINATES.iter().enumerate() {
        let v = vibration(rec, name)?;
        let ptp = analysis::peak_to_peak(&v);
        coordinates.push(CoordinateStats {
            name: name.to_string(),
            paper_index: k + 1,
            unit: if name.ends_with(".th") { "rad" } else { "m" },
            peak_to_peak: ptp,
            peak_to_peak_p: ptp * dimensionless_scale(&case, name),
            mean: analysis::mean(&v),
        });
    }
    let helices = vec![helix_stats(rec, "left")?, helix_stats(rec, "right")?];
    let total = rec.column("mesh.Fy")?;
    let mut figures = Vec::new();
    for (figure, coordinate) in FIGURES {
        let (p, _) = phase_trajectory(rec, coordinate)?;
        let spectrum = analysis::amplitude_spectrum(&p, rec.step * case.w_n);
        let periods = rec.plan.window_periods;
        figures.push(FigureStats {
            figure,
            coordinate,
            paper_index: COORDINATES
                .iter()
                .position(|c| *c == coordinate)
                .unwrap_or(0)
                + 1,
            motion: motion_of(rec, coordinate)?.describe(),
            harmonic_amplitudes_p: analysis::harmonic_amplitudes(&spectrum, periods, HARMONICS),
            harmonic_power_fraction: analysis::harmonic_power_fraction(&spectrum, periods),
        });
    }
    let poincare_times_s = analysis::poincare_indices(rec.time.len(), rec.plan.samples_per_period)
        .into_iter()
        .map(|i| rec.time[i])
        .collect();
    let claims = claims(&coordinates);
    Ok(Summary {
        case,
        mesh_frequency_hz: case.w_h / (2.0 * std::f64::consts::PI),
        mesh_period_s: case.mesh_period(),
        settle_periods: rec.plan.settle_periods,
        window_periods: rec.plan.window_periods,
        samples_per_period: rec.plan.samples_per_period,
        window_start_s: rec.time.first().copied().unwrap_or(0.0),
        window_end_s: rec.time.last().copied().unwrap_or(0.0),
        poincare_times_s,
        coordinates,
        helices,
        total_tangential_force_rms: analysis::rms(total),
        total_tangential_force_max: analysis::min_max(total).1,
        figures,
        claims,
    })
}

/// The printed table.
pub fn table(s: &Summary) -> String {
    let mut out = String::new();
    let mut line = |l: String| {
        out.push_str(&l);
        out.push('\n');
    };
    line(format!(
        "paper case: {:.0} rpm, mesh {:.1} Hz (period {:.4} ms), w_h/w_n = {:.4}; window {} periods from t = {:.4} s, {} samples/period",
        s.case.speed * 60.0 / (2.0 * std::f64::consts::PI),
        s.mesh_frequency_hz,
        s.mesh_period_s * 1e3,
        s.case.w_h / s.case.w_n,
        s.window_periods,
        s.window_start_s,
        s.samples_per_period
    ));
    line(format!(
        "{:<18} {:>4} {:>14} {:>12}",
        "coordinate", "p_k", "peak-to-peak", "p-p of p_k"
    ));
    for c in &s.coordinates {
        let (value, unit) = if c.unit == "m" {
            (c.peak_to_peak * 1e6, "um")
        } else {
            (c.peak_to_peak * 1e6, "urad")
        };
        line(format!(
            "{:<18} {:>4} {:>9.4} {:<4} {:>12.5}",
            c.name, c.paper_index, value, unit, c.peak_to_peak_p
        ));
    }
    line(format!(
        "{:<6} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8} {:>8}",
        "helix", "F_rms N", "F_max N", "F_min N", "F_st N", "Kv_max", "drive", "loss", "back"
    ));
    for h in &s.helices {
        line(format!(
            "{:<6} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>8.4} {:>8.4} {:>8.4} {:>8.4}",
            h.helix,
            h.force_rms,
            h.force_max,
            h.force_min,
            h.static_force,
            h.dynamic_factor_max,
            h.fraction_drive_side,
            h.fraction_contact_loss,
            h.fraction_back_side
        ));
    }
    line(format!(
        "total tangential force: RMS {:.1} N, max {:.1} N",
        s.total_tangential_force_rms, s.total_tangential_force_max
    ));
    for f in &s.figures {
        line(format!(
            "Figure {} ({}, p{}): {}; {:.4} of the variance at mesh harmonics",
            f.figure, f.coordinate, f.paper_index, f.motion, f.harmonic_power_fraction
        ));
    }
    for (i, c) in s.claims.iter().enumerate() {
        line(format!(
            "claim {}: {} -- {}: {}",
            i + 1,
            c.statement,
            if c.holds { "HOLDS" } else { "DOES NOT HOLD" },
            c.evidence
        ));
    }
    out
}
