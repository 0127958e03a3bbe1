//! The mesh stiffness from the gear geometry (docs/model.md section 11): ISO/TR 6336-30's
//! example 1, the paper's gear, the model's recurrence against the series, the refused
//! geometries.

use double_helical_gear::model::contact_lines::ContactLines;
use double_helical_gear::model::{
    GearModel, GearSystem, Geometry, MeshPhase, MeshStiffness, Params, TorqueRamp, Torques,
    N_STATES,
};

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

fn iso(p: Params) -> Params {
    Params {
        mesh_stiffness: MeshStiffness::Iso6336,
        ..p
    }
}

/// ISO/TR 6336-30:2017 example 1 (one helix of face width 100 mm: B = 200 mm).
fn iso_tr_example_1() -> Params {
    iso(Params {
        z_p: 17,
        z_g: 103,
        m_n: 8e-3,
        x_p: 0.145,
        x_g: 0.0,
        beta: 15.8f64.to_radians(),
        face_width: 0.2,
        alpha_n: 20f64.to_radians(),
        h_fp: 1.4,
        ..Params::default()
    })
}

#[test]
fn iso_tr_6336_30_example_1() {
    let g = Geometry::new(&iso_tr_example_1());
    // c'_th and c' to 5 significant digits, c_gamma_alpha within 0.1%.
    assert!(close(g.c_th, 17.85584, 3e-5), "c'_th = {}", g.c_th);
    assert!(close(g.c_prime, 12.37047, 3e-5), "c' = {}", g.c_prime);
    assert!(
        close(g.c_gamma_alpha, 17.46485, 1e-3),
        "c_gamma_alpha = {}",
        g.c_gamma_alpha
    );
}

#[test]
fn papers_gear_from_its_geometry() {
    let p = iso(Params::default());
    let g = Geometry::new(&p);
    assert!(
        close(g.eps_alpha, 1.7082, 1e-4),
        "eps_alpha {}",
        g.eps_alpha
    );
    assert!(close(g.eps_beta, 0.5527, 1e-4), "eps_beta {}", g.eps_beta);
    assert!(close(g.c_th, 18.200, 1e-4), "c'_th {}", g.c_th);
    assert!(close(g.c_prime, 13.980, 1e-4), "c' {}", g.c_prime);
    assert!(
        close(g.c_gamma_alpha, 21.406, 1e-4),
        "c_ga {}",
        g.c_gamma_alpha
    );
    assert!(close(g.k_mean, 6.60e8, 1e-3), "K_mean {}", g.k_mean);
    assert!(close(g.k_mean / p.k_mn, 1.10, 1e-2), "10% above K_mn");
    // No profile shift: the working centre distance is the reference one.
    assert!(close(g.a_w, g.r_pinion + g.r_gear, 1e-12), "a_w {}", g.a_w);
    // n_E1 from the wheels' inertias reduced to the line of action, per mm of face width.
    let (jp, jg) = (2.0 * g.j_pinion_half, 2.0 * g.j_gear_half);
    let m_red = jp * jg / (jp * g.rb_gear.powi(2) + jg * g.rb_pinion.powi(2)) / 60.0;
    let n_e1 = 30000.0 / (std::f64::consts::PI * 30.0) * (g.c_gamma_alpha / m_red).sqrt();
    assert!(close(g.n_e1, n_e1, 1e-12), "n_E1 {} vs {n_e1}", g.n_e1);
    // The harmonics of docs/model.md section 11: 0.168, 0.017, 0.008, 0.004, 0.006.
    let lines = g.contact_lines(&p);
    for (k, expected) in [(1, 0.168), (2, 0.017), (3, 0.008), (4, 0.004), (5, 0.006)] {
        let a = lines.amplitude(k);
        assert!((a - expected).abs() < 6e-4, "harmonic {k}: {a}");
    }
    // Under `given` K_mean is K_mn, the rest the same.
    let given = Geometry::new(&Params::default());
    assert_eq!(given.k_mean, Params::default().k_mn);
    assert_eq!(given.c_gamma_alpha, g.c_gamma_alpha);
}

#[test]
fn light_load_lowers_the_stiffness() {
    let p = iso(Params::default());
    let full = Geometry::loaded(&p, None);
    // The paper's 300 N m: F_t / B = 6566 N / 60 mm = 109 N/mm, no reduction.
    assert_eq!(Geometry::loaded(&p, Some(300.0)).k_mean, full.k_mean);
    // A tenth of it: (10.9 / 100)^0.25 of the full-load stiffness.
    let light = Geometry::loaded(&p, Some(30.0));
    let w = 30.0 / full.r_pinion / 60.0;
    assert!(close(
        light.k_mean / full.k_mean,
        (w / 100.0).powf(0.25),
        1e-12
    ));
}

#[test]
fn the_wheels_inertias_as_data() {
    let solid = Geometry::new(&Params::default());
    let same = Geometry::new(&Params {
        j_p: 2.0 * solid.j_pinion_half,
        j_g: 2.0 * solid.j_gear_half,
        ..Params::default()
    });
    assert_eq!(same.m_e, solid.m_e);
    let web = Geometry::new(&Params {
        j_g: solid.j_gear_half,
        ..Params::default()
    });
    assert_eq!(web.j_gear_half, solid.j_gear_half / 2.0);
    assert!(web.m_e < solid.m_e && web.w_n > solid.w_n);
}

/// The model's stiffness (one sin_cos, the recurrence) against the series summed with one
/// sin_cos per harmonic, both phase sources, with phases and a transmission error.
#[test]
fn recurrence_matches_the_series() {
    // 1, 3 and 8 harmonics: the polynomials in cos; 12 and 32: Clenshaw's recurrence.
    let cases = [
        (MeshPhase::Time, 0.0, 8),
        (MeshPhase::Angle, 0.0, 8),
        (MeshPhase::Time, 2e-6, 3),
        (MeshPhase::Angle, 2e-6, 1),
        (MeshPhase::Angle, 0.0, 12),
        (MeshPhase::Time, 2e-6, 32),
    ];
    for (phase, e_a, harmonics) in cases {
        let p = iso(Params {
            mesh_phase: phase,
            phi_k_l: 0.3,
            phi_k_r: -1.1,
            e_a_l: e_a,
            mesh_harmonics: harmonics,
            ..Params::default()
        });
        let model = GearModel::new(p.clone()).unwrap();
        let g = model.geometry();
        let lines: ContactLines = g.contact_lines(&p);
        let mut y = [0.0; N_STATES];
        for i in 0..50 {
            let t = i as f64 * 1.37e-5;
            y[2] = 0.8 * i as f64;
            y[5] = 0.8 * i as f64 + 0.01;
            for (helix, phi_k, th) in [(0, p.phi_k_l, y[2]), (1, p.phi_k_r, y[5])] {
                let phi = match phase {
                    MeshPhase::Time => g.w_h * t,
                    MeshPhase::Angle => p.z_p as f64 * th,
                };
                let expected = g.k_mean * lines.relative(phi + phi_k);
                let k = model.mesh(helix, t, &y).k;
                assert!(
                    (k - expected).abs() < 1e-11 * g.k_mean,
                    "{phase:?} e_a {e_a} N {harmonics} helix {helix} t {t}: {k} vs {expected}"
                );
            }
        }
    }
}

/// The output derivative of the stiffness (FMI 3.0's output derivatives, a central
/// difference along the solution) against the series' derivative in `meshPhase = time`.
#[test]
fn stiffness_rate_is_the_series_derivative() {
    let p = iso(Params {
        mesh_phase: MeshPhase::Time,
        phi_k_r: 0.7,
        ..Params::default()
    });
    let model = GearModel::new(p.clone()).unwrap();
    let g = model.geometry();
    let lines = g.contact_lines(&p);
    let y = model.initial_state(Torques::default()).unwrap();
    let system = GearSystem::new(&model, TorqueRamp::constant(Torques::default()), 0.0, &y);
    for i in 0..20 {
        let t = i as f64 * 3.3e-5;
        let rates = system.output_rates(t, &y);
        for (helix, phi_k) in [(0, 0.0), (1, 0.7)] {
            let phi = g.w_h * t + phi_k;
            let expected: f64 = (lines.harmonics.iter().take(lines.n).enumerate())
                .map(|(j, (a, b))| {
                    let k = (j + 1) as f64;
                    let (s, c) = (k * phi).sin_cos();
                    g.k_mean * g.w_h * k * (b * c - a * s)
                })
                .sum();
            let rate = rates.mesh[helix].stiffness;
            assert!(
                (rate - expected).abs() < 1e-6 * g.k_mean * g.w_h,
                "t {t} helix {helix}: {rate} vs {expected}"
            );
        }
    }
}

/// Each refused geometry names its quantity and value; the warnings are warnings.
#[test]
fn bad_geometry_is_refused() {
    let cases: [(Params, &str, &str); 4] = [
        (
            Params {
                h_ap: 0.4,
                ..Params::default()
            },
            "eps_alpha",
            "eps_alpha = 0.7291",
        ),
        (
            Params {
                x_p: 2.0,
                ..Params::default()
            },
            "x_p",
            "pinion's tooth is pointed",
        ),
        (
            Params {
                z_p: 14,
                z_g: 200,
                beta: 0.0,
                ..Params::default()
            },
            "x_p",
            "root interference: the gear's tip reaches 1.2836 mm below the pinion's",
        ),
        (
            Params {
                z_p: 14,
                z_g: 14,
                beta: 0.0,
                ..Params::default()
            },
            "x_p",
            "the pinion is undercut: x_p = 0 is below x_min",
        ),
    ];
    for (p, parameter, text) in cases {
        // Accepted under `given`: its stiffness does not come from the geometry.
        assert!(GearModel::new(p.clone()).is_ok());
        let e = GearModel::new(iso(p)).unwrap_err();
        assert_eq!(e.parameter, parameter, "{e}");
        assert!(e.message.contains(text), "{e}");
    }
    let steep = iso(Params {
        beta: 35f64.to_radians(),
        ..Params::default()
    });
    assert!(GearModel::new(steep.clone()).is_ok());
    assert_eq!(steep.warnings().len(), 1, "{:?}", steep.warnings());
    assert!(steep.warnings()[0].contains("beta = 35.000 deg"));
    let shifted = iso(Params {
        x_p: -0.4,
        x_g: -0.3,
        ..Params::default()
    });
    assert!(GearModel::new(shifted.clone()).is_ok());
    assert!(shifted.warnings()[0].contains("x_p + x_g = -0.7"));
    assert!(iso(Params::default()).warnings().is_empty());
    assert!(Params::default().warnings().is_empty());
}
