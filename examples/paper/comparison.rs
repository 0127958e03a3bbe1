//! The paper's case twice, side by side: with the paper's stiffness (`meshStiffness =
//! given`, K_mn + K_ma sin) and with the stiffness from its geometry (`iso6336`, docs/model.md
//! section 11): the stiffness each uses, peak-to-peak vibrations, K_v and contact loss.

use crate::importer::{Fmu, ImportError};
use crate::summary::{Summary, FIGURES};
use std::path::Path;

/// The stiffness an FMU instance uses, read from its calculated parameters.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Stiffness {
    pub k_mean: f64,
    pub c_gamma_alpha: f64,
    pub c_prime: f64,
    pub eps_alpha: f64,
    pub eps_beta: f64,
    pub n_e1_rpm: f64,
    pub w_n: f64,
}

/// One run's figures.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Run {
    pub mesh_stiffness: &'static str,
    pub stiffness: Stiffness,
    /// Peak-to-peak of the figures' coordinates (m), in the order of `FIGURES`.
    pub figure_coordinates: Vec<&'static str>,
    pub peak_to_peak: Vec<f64>,
    /// Per helix (left, right): largest K_v, RMS force (N), fraction of contact loss.
    pub dynamic_factor_max: Vec<f64>,
    pub force_rms: Vec<f64>,
    pub fraction_contact_loss: Vec<f64>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Comparison {
    pub given: Run,
    pub iso6336: Run,
}

/// The calculated parameters of an instance initialized with `integers`.
pub fn stiffness_of(path: &Path, integers: &[(&str, i32)]) -> Result<Stiffness, ImportError> {
    let mut fmu = Fmu::open(path)?;
    fmu.initialize_with(0.0, integers)?;
    let s = Stiffness {
        k_mean: fmu.real("K_mean")?,
        c_gamma_alpha: fmu.real("c_gamma_alpha")?,
        c_prime: fmu.real("c_prime")?,
        eps_alpha: fmu.real("eps_alpha")?,
        eps_beta: fmu.real("eps_beta")?,
        n_e1_rpm: fmu.real("n_E1")?,
        w_n: fmu.real("w_n")?,
    };
    fmu.terminate()?;
    Ok(s)
}

pub fn run_of(mesh_stiffness: &'static str, stiffness: Stiffness, s: &Summary) -> Run {
    let ptp = |name: &str| {
        (s.coordinates.iter())
            .find(|c| c.name == name)
            .map_or(f64::NAN, |c| c.peak_to_peak)
    };
    Run {
        mesh_stiffness,
        stiffness,
        figure_coordinates: FIGURES.iter().map(|f| f.1).collect(),
        peak_to_peak: FIGURES.iter().map(|f| ptp(f.1)).collect(),
        dynamic_factor_max: s.helices.iter().map(|h| h.dynamic_factor_max).collect(),
        force_rms: s.helices.iter().map(|h| h.force_rms).collect(),
        fraction_contact_loss: s.helices.iter().map(|h| h.fraction_contact_loss).collect(),
    }
}

/// The printed side-by-side table.
pub fn table(c: &Comparison) -> String {
    let (g, i) = (&c.given, &c.iso6336);
    let mut out = String::from(
        "the paper's case with the paper's stiffness (given) and with the stiffness from its geometry (iso6336):\n",
    );
    let mut row = |what: String, a: String, b: String| {
        out += &format!("{what:<28} {a:>14} {b:>14}\n");
    };
    row("".into(), "given".into(), "iso6336".into());
    row(
        "K_mean per helix (N/m)".into(),
        format!("{:.4e}", g.stiffness.k_mean),
        format!("{:.4e}", i.stiffness.k_mean),
    );
    row(
        "w_n (rad/s)".into(),
        format!("{:.0}", g.stiffness.w_n),
        format!("{:.0}", i.stiffness.w_n),
    );
    for (k, name) in g.figure_coordinates.iter().enumerate() {
        row(
            format!("peak-to-peak {name} (um)"),
            format!("{:.4}", g.peak_to_peak[k] * 1e6),
            format!("{:.4}", i.peak_to_peak[k] * 1e6),
        );
    }
    for (k, side) in ["left", "right"].iter().enumerate() {
        row(
            format!("K_v max, {side}"),
            format!("{:.4}", g.dynamic_factor_max[k]),
            format!("{:.4}", i.dynamic_factor_max[k]),
        );
        row(
            format!("F rms, {side} (N)"),
            format!("{:.1}", g.force_rms[k]),
            format!("{:.1}", i.force_rms[k]),
        );
        row(
            format!("contact loss, {side}"),
            format!("{:.4}", g.fraction_contact_loss[k]),
            format!("{:.4}", i.fraction_contact_loss[k]),
        );
    }
    out
}
