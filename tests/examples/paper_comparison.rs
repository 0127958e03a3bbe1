//! The paper example's second run, with the stiffness from the paper's geometry
//! (`examples/paper/comparison.rs`): what it reads from the FMU and what it reports.

use crate::comparison;
use crate::importer::{self, RunPlan};
use crate::summary;
use std::path::Path;

const FMU: &str = env!("DHG_FMU_PATH");

#[test]
fn stiffness_of_each_law_through_the_fmu() {
    let given = comparison::stiffness_of(Path::new(FMU), &[]).unwrap();
    let iso = comparison::stiffness_of(Path::new(FMU), &[("meshStiffness", 2)]).unwrap();
    // K_mean is K_mn under `given`, the ISO figure under `iso6336` (docs/model.md section
    // 11: 6.60e8 N/m); the geometry's figures are the same under both.
    assert_eq!(given.k_mean, 6e8);
    assert!((iso.k_mean / 6.597e8 - 1.0).abs() < 1e-3, "{}", iso.k_mean);
    assert_eq!(given.c_gamma_alpha, iso.c_gamma_alpha);
    assert!((iso.eps_alpha - 1.7082).abs() < 1e-4);
    // w_n follows K_mean.
    let ratio = iso.w_n / given.w_n;
    assert!((ratio - (iso.k_mean / given.k_mean).sqrt()).abs() < 1e-12);
}

#[test]
fn both_runs_side_by_side() {
    let plan = RunPlan {
        settle_periods: 25,
        window_periods: 8,
        samples_per_period: 32,
    };
    let path = Path::new(FMU);
    let iso6336 = [("meshStiffness", 2)];
    let runs = [&[][..], &iso6336[..]].map(|integers| {
        let rec = importer::run_paper_case_with(path, plan, integers, &mut |_, _| {}).unwrap();
        summary::summarize(&rec).unwrap()
    });
    let c = comparison::Comparison {
        given: comparison::run_of(
            "given",
            comparison::stiffness_of(path, &[]).unwrap(),
            &runs[0],
        ),
        iso6336: comparison::run_of(
            "iso6336",
            comparison::stiffness_of(path, &iso6336).unwrap(),
            &runs[1],
        ),
    };
    for run in [&c.given, &c.iso6336] {
        assert_eq!(run.peak_to_peak.len(), 3);
        assert!(run.peak_to_peak.iter().all(|p| p.is_finite() && *p > 0.0));
        assert_eq!(run.dynamic_factor_max.len(), 2);
        assert!(run
            .fraction_contact_loss
            .iter()
            .all(|f| (0.0..=1.0).contains(f)));
    }
    // The runs differ: the stiffness differs.
    assert_ne!(c.given.force_rms, c.iso6336.force_rms);
    let table = comparison::table(&c);
    assert!(
        table.contains("6.0000e8") && table.contains("6.5974e8"),
        "{table}"
    );
    let json = serde_json::to_value(&c).unwrap();
    assert_eq!(json["iso6336"]["mesh_stiffness"], "iso6336");
}
