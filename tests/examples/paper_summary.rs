//! The paper example's core, shared with it through `#[path]` modules (declared in
//! `main.rs`): its analysis on synthetic signals whose answers are known in closed form,
//! its figures, and its summary of a short run of the packaged FMU.

use crate::analysis::{self, Motion};
use crate::importer::{self, Case, Recording, RunPlan};
use crate::{figures, forces, summary};
use std::f64::consts::PI;

/// The paper's case constants (docs/model.md section 2), for synthetic recordings.
fn paper_case() -> Case {
    let speed = 5000.0 * 2.0 * PI / 60.0;
    let r_b = 42.861e-3;
    let helix_angle = 10f64.to_radians();
    Case {
        speed,
        pinion_teeth: 30.0,
        w_n: 21662.0,
        w_h: 30.0 * speed,
        b_n: 0.1e-3,
        r_b,
        big_r_b: 128.582e-3,
        helix_angle,
        motor_torque: 300.0,
        load_torque: 900.0,
        static_force: 150.0 / (r_b * helix_angle.cos()),
    }
}

/// Samples t_k = k T_m / spp of sum_h a_h sin(h w_h t + phase_h).
fn harmonics(case: &Case, samples: usize, spp: usize, terms: &[(f64, f64, f64)]) -> Vec<f64> {
    let step = case.mesh_period() / spp as f64;
    (0..samples)
        .map(|k| {
            let t = k as f64 * step;
            terms
                .iter()
                .map(|&(order, a, phase)| a * (order * case.w_h * t + phase).sin())
                .sum()
        })
        .collect()
}

/// A recording with every column the summary reads: translations as sums of mesh
/// harmonics (in metres), rotations as rigid rolling plus a harmonic, forces as the static
/// force times (1 + 1.2 sin), so the teeth separate while 1 + 1.2 sin < 0.
fn synthetic_recording(periods: usize, spp: usize) -> Recording {
    let case = paper_case();
    let samples = periods * spp;
    let step = case.mesh_period() / spp as f64;
    let time: Vec<f64> = (0..samples).map(|k| k as f64 * step).collect();
    let b = case.b_n;
    let mut names = Vec::new();
    let mut columns = Vec::new();
    let mut add = |name: &str, column: Vec<f64>| {
        names.push(name.to_string());
        columns.push(column);
    };
    // Half peak-to-peak in p: pinion y 0.4, gear y 0.2, gear z 0.3, pinion z 0.5.
    let amplitude = |name: &str| match name {
        n if n.starts_with("pinion") && n.ends_with(".y") => 0.4,
        n if n.starts_with("pinion") && n.ends_with(".z") => 0.5,
        n if n.ends_with(".y") => 0.2,
        _ => 0.3,
    };
    for name in summary::COORDINATES {
        let column = if name.ends_with(".th") {
            let rolling = if name.starts_with("pinion") {
                case.speed
            } else {
                case.speed * case.r_b / case.big_r_b
            };
            let vib = harmonics(&case, samples, spp, &[(1.0, 1e-5, 0.0)]);
            time.iter().zip(vib).map(|(t, v)| rolling * t + v).collect()
        } else {
            harmonics(&case, samples, spp, &[(1.0, amplitude(name) * b, 0.0)])
                .iter()
                .map(|v| v + 0.7 * b)
                .collect()
        };
        add(name, column);
    }
    let wave = harmonics(&case, samples, spp, &[(1.0, 1.2, 0.0)]);
    let force: Vec<f64> = wave
        .iter()
        .map(|w| case.static_force * (1.0 + w).max(0.0))
        .collect();
    for side in ["left", "right"] {
        add(
            &format!("mesh.{side}.Kv"),
            force.iter().map(|f| f / case.static_force).collect(),
        );
        add(
            &format!("mesh.{side}.contact"),
            wave.iter()
                .map(|w| if 1.0 + w > 0.0 { 1.0 } else { 0.0 })
                .collect(),
        );
        add(&format!("mesh.{side}.F"), force.clone());
    }
    add(
        "mesh.Fy",
        force
            .iter()
            .map(|f| 2.0 * f * case.helix_angle.cos())
            .collect(),
    );
    Recording {
        case,
        plan: RunPlan {
            settle_periods: 0,
            window_periods: periods,
            samples_per_period: spp,
        },
        step,
        names,
        time,
        columns,
    }
}

#[test]
fn spectrum_recovers_mesh_harmonic_amplitudes_without_leakage() {
    let case = paper_case();
    let (periods, spp) = (40, 64);
    let signal = harmonics(
        &case,
        periods * spp,
        spp,
        &[(1.0, 0.3, 0.2), (2.0, 0.05, 1.0), (3.0, 0.01, -0.4)],
    );
    let spectrum = analysis::amplitude_spectrum(&signal, case.mesh_period() / spp as f64);
    let found = analysis::harmonic_amplitudes(&spectrum, periods, 4);
    for (got, want) in found.iter().zip([0.3, 0.05, 0.01, 0.0]) {
        assert!(
            (got - want).abs() < 1e-12,
            "harmonic amplitude {got} instead of {want}"
        );
    }
    let mesh_hz = case.w_h / (2.0 * PI);
    assert!((spectrum.frequency[periods] - mesh_hz).abs() < 1e-9 * mesh_hz);
    assert!((analysis::harmonic_power_fraction(&spectrum, periods) - 1.0).abs() < 1e-12);
}

#[test]
fn a_half_mesh_frequency_subharmonic_is_period_two_and_off_the_harmonics() {
    let case = paper_case();
    let (periods, spp) = (40, 64);
    let signal = harmonics(
        &case,
        periods * spp,
        spp,
        &[(1.0, 0.3, 0.0), (0.5, 0.1, 0.3)],
    );
    let spectrum = analysis::amplitude_spectrum(&signal, case.mesh_period() / spp as f64);
    // Variance share of the mesh harmonic: 0.3^2 / (0.3^2 + 0.1^2) = 0.9.
    assert!((analysis::harmonic_power_fraction(&spectrum, periods) - 0.9).abs() < 1e-12);
    let step = case.mesh_period() / spp as f64;
    let rate = analysis::derivative(&signal, step);
    let points: Vec<(f64, f64)> = analysis::poincare_indices(signal.len(), spp)
        .into_iter()
        .map(|i| (signal[i], rate[i]))
        .collect();
    let (ps, vs) = (
        analysis::peak_to_peak(&signal),
        analysis::peak_to_peak(&rate),
    );
    assert_eq!(
        analysis::classify_motion(&points, ps, vs, 1e-6),
        Motion::Periodic(2)
    );
}

#[test]
fn poincare_section_tells_period_one_from_not_periodic() {
    let case = paper_case();
    let (periods, spp) = (60, 64);
    let step = case.mesh_period() / spp as f64;
    let classify = |signal: &[f64]| {
        let rate = analysis::derivative(signal, step);
        let points: Vec<(f64, f64)> = analysis::poincare_indices(signal.len(), spp)
            .into_iter()
            .map(|i| (signal[i], rate[i]))
            .collect();
        assert_eq!(points.len(), periods - 1);
        analysis::classify_motion(
            &points,
            analysis::peak_to_peak(signal),
            analysis::peak_to_peak(&rate),
            1e-3,
        )
    };
    let locked = harmonics(
        &case,
        periods * spp,
        spp,
        &[(1.0, 0.3, 0.0), (3.0, 0.1, 0.5)],
    );
    assert_eq!(classify(&locked), Motion::Periodic(1));
    let incommensurate = harmonics(
        &case,
        periods * spp,
        spp,
        &[(1.0, 0.3, 0.0), (2f64.sqrt(), 0.1, 0.0)],
    );
    assert_eq!(classify(&incommensurate), Motion::NotPeriodic);
}

#[test]
fn derivative_of_the_fifth_mesh_harmonic_is_within_a_quarter_percent() {
    let case = paper_case();
    let spp = 64;
    let step = case.mesh_period() / spp as f64;
    let signal = harmonics(&case, 4 * spp, spp, &[(5.0, 1.0, 0.0)]);
    let rate = analysis::derivative(&signal, step);
    let peak = 5.0 * case.w_h;
    for (k, r) in rate.iter().enumerate() {
        let exact = peak * (5.0 * case.w_h * k as f64 * step).cos();
        // One-sided second-order differences at the window's ends are looser.
        let allowed = if k < 2 || k + 2 >= rate.len() {
            0.1
        } else {
            2.5e-3
        };
        assert!(
            (r - exact).abs() <= allowed * peak,
            "sample {k}: {r} vs {exact}"
        );
    }
}

#[test]
fn rotation_vibration_is_left_after_removing_the_rigid_rolling() {
    let rec = synthetic_recording(20, 64);
    let vibration = summary::vibration(&rec, "pinion.left.th").unwrap();
    // 1e-5 rad amplitude: peak-to-peak 2e-5 rad, the rolling (523.6 rad/s) gone.
    let ptp = analysis::peak_to_peak(&vibration);
    assert!((ptp - 2e-5).abs() < 1e-12, "peak-to-peak {ptp}");
}

#[test]
fn summary_of_a_synthetic_recording_has_the_constructed_values() {
    let rec = synthetic_recording(50, 64);
    let s = summary::summarize(&rec).unwrap();
    let coordinate = |n: &str| s.coordinates.iter().find(|c| c.name == n).unwrap();
    assert!((coordinate("pinion.left.y").peak_to_peak_p - 0.8).abs() < 1e-9);
    assert!((coordinate("gear.left.z").peak_to_peak - 0.6 * 1e-4).abs() < 1e-13);
    assert!((coordinate("gear.left.th").peak_to_peak_p - 2e-5 * 128.582e-3 / 1e-4).abs() < 1e-9);

    // F = F_st max(0, 1 + 1.2 sin): separated while sin < -1/1.2.
    let loss = 1.0 - (PI + 2.0 * (1.0f64 / 1.2).asin()) / (2.0 * PI);
    for h in &s.helices {
        assert!(
            (h.fraction_contact_loss - loss).abs() < 2.0 / 64.0,
            "{} vs {loss}",
            h.fraction_contact_loss
        );
        assert_eq!(h.fraction_back_side, 0.0);
        assert!((h.force_max - 2.2 * h.static_force).abs() < 1e-9 * h.static_force);
        assert!((h.dynamic_factor_max - 2.2).abs() < 1e-12);
        assert_eq!(h.contact_changes, 2 * 50);
    }
    assert_eq!(s.poincare_times_s.len(), 49);
    assert!(s.figures.iter().all(|f| f.motion.starts_with("period-1")));
    // Gear y 0.2 < pinion y 0.4, gear z 0.3 < pinion z 0.5; gear z 0.3 > gear y 0.2.
    assert!(s.claims[0].holds && s.claims[1].holds, "{:?}", s.claims);
    let table = summary::table(&s);
    assert_eq!(table.matches("-- HOLDS:").count(), 2, "{table}");
}

#[test]
fn figures_render_from_a_recording_with_contact_loss() {
    figures::register_fonts().unwrap();
    let rec = synthetic_recording(30, 64);
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("paper_figures");
    std::fs::create_dir_all(&dir).unwrap();
    let figure3 = dir.join("figure3.png");
    let forces = dir.join("forces.png");
    figures::coordinate_figure(&rec, 3, "pinion.left.y", "pinion, y direction", &figure3).unwrap();
    forces::force_figure(&rec, 4, &forces).unwrap();
    for path in [figure3, forces] {
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            &bytes[..8],
            b"\x89PNG\r\n\x1a\n",
            "{} is not a PNG",
            path.display()
        );
    }
}

#[test]
fn paper_case_through_the_fmu_gives_a_consistent_summary() {
    let plan = RunPlan {
        settle_periods: 25,
        window_periods: 16,
        samples_per_period: 64,
    };
    let rec = importer::run_paper_case(
        std::path::Path::new(env!("DHG_FMU_PATH")),
        plan,
        &mut |_, _| {},
    )
    .unwrap();
    let s = summary::summarize(&rec).unwrap();
    let period = s.mesh_period_s;
    // 30 teeth at 5000 rpm: 2500 Hz.
    assert!(
        (s.mesh_frequency_hz - 2500.0).abs() < 1e-9,
        "mesh frequency {}",
        s.mesh_frequency_hz
    );
    assert_eq!(rec.time.len(), 16 * 64);
    assert_eq!(s.poincare_times_s.len(), 15);
    for pair in s.poincare_times_s.windows(2) {
        assert!(
            (pair[1] - pair[0] - period).abs() <= 1e-12 * period * 1e3,
            "Poincare spacing {}",
            pair[1] - pair[0]
        );
    }
    for c in &s.coordinates {
        assert!(
            c.peak_to_peak.is_finite() && c.peak_to_peak >= 0.0,
            "{}: {}",
            c.name,
            c.peak_to_peak
        );
        assert!(c.peak_to_peak_p.is_finite() && c.peak_to_peak_p >= 0.0);
        assert!(c.mean.is_finite());
    }
    for h in &s.helices {
        let what = h.helix;
        assert!(h.force_rms.is_finite() && h.force_max.is_finite() && h.force_min.is_finite());
        assert!(
            h.force_rms <= h.force_max.max(-h.force_min),
            "{what}: RMS {} > max",
            h.force_rms
        );
        assert!(h.force_min <= h.force_max);
        let fractions = [
            h.fraction_drive_side,
            h.fraction_contact_loss,
            h.fraction_back_side,
        ];
        assert!(
            fractions.iter().all(|f| (0.0..=1.0).contains(f)),
            "{what}: {fractions:?}"
        );
        assert!(h.fraction_contact_loss + h.fraction_back_side <= 1.0);
        assert!(
            (fractions.iter().sum::<f64>() - 1.0).abs() < 1e-12,
            "{what}: contact states other than -1, 0, 1"
        );
        assert!(
            (h.static_force - h.static_force_from_torque).abs() <= 1e-9 * h.static_force,
            "{what}: F_st"
        );
        assert!(
            (h.dynamic_factor_max - h.force_max_over_static).abs()
                <= 1e-9 * h.force_max_over_static.abs(),
            "{what}: K_v max {} vs F_max / F_st {}",
            h.dynamic_factor_max,
            h.force_max_over_static
        );
    }
    assert!(s.total_tangential_force_rms <= s.total_tangential_force_max);
    for f in &s.figures {
        assert!(f
            .harmonic_amplitudes_p
            .iter()
            .all(|a| a.is_finite() && *a >= 0.0));
        assert!((0.0..=1.0 + 1e-12).contains(&f.harmonic_power_fraction));
    }
    assert_eq!(s.claims.len(), 2);
}
