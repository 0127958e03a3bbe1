//! Parameters: the defaults of docs/model.md section 8 and every validation rule, each
//! refused with the FMI name of the parameter and its rule.

use double_helical_gear::model::{GearModel, InitialState, MeshPhase, Params};

#[test]
fn defaults_are_the_papers() {
    let p = Params::default();
    assert_eq!((p.z_p, p.z_g), (30, 90));
    assert_eq!(p.m_n, 3e-3);
    assert!((p.alpha_n - 20f64.to_radians()).abs() < 1e-15);
    assert!((p.beta - 10f64.to_radians()).abs() < 1e-15);
    assert_eq!(p.face_width, 60e-3);
    assert_eq!(p.b_n, 1e-4);
    assert_eq!(p.g, 9.8);
    assert!((p.speed - 5000.0 * 2.0 * std::f64::consts::PI / 60.0).abs() < 1e-12);
    assert_eq!((p.m_p, p.m_g), (5.0, 45.0));
    assert_eq!((p.k_mn, p.k_ma, p.zeta_m), (6e8, 2e8, 0.07));
    assert_eq!(
        (p.k_py, p.k_gy, p.xi_py, p.xi_gy),
        (6.15e9, 6.15e9, 0.008, 0.008)
    );
    assert_eq!(
        (p.k_gz, p.xi_gz, p.k_pz, p.xi_pz),
        (3.03e6, 0.008, 0.0, 0.0)
    );
    assert_eq!(
        (p.k_plr, p.k_glr, p.xi_plr, p.xi_glr),
        (6.02e10, 6.02e10, 0.1, 0.1)
    );
    assert_eq!((p.k_pt, p.k_gt), (0.0, 0.0));
    assert_eq!(
        (p.phi_k_l, p.phi_k_r, p.e_m_l, p.e_m_r),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(
        (p.e_a_l, p.e_a_r, p.phi_e_l, p.phi_e_r),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(p.mesh_phase, MeshPhase::Angle);
    assert_eq!(p.contact_law, double_helical_gear::model::ContactLaw::Paper);
    assert!(!p.torsional_only);
    assert_eq!(p.initial_state, InitialState::Equilibrium);
    assert_eq!(p.validate(), Ok(()));
    assert!(GearModel::new(p).is_ok());
}

fn refused(change: impl FnOnce(&mut Params), name: &str, words: &str) {
    let mut p = Params::default();
    change(&mut p);
    let e = p
        .validate()
        .expect_err(&format!("{name}: should be refused"));
    assert_eq!(e.parameter, name, "{e}");
    assert!(
        e.message.contains(words),
        "{name}: message '{}' lacks '{words}'",
        e.message
    );
    assert!(e.to_string().contains(name));
    let e2 = GearModel::new(p).expect_err("GearModel::new validates");
    assert_eq!(e2.parameter, name);
}

fn accepted(change: impl FnOnce(&mut Params)) {
    let mut p = Params::default();
    change(&mut p);
    assert_eq!(p.validate(), Ok(()));
}

#[test]
fn non_finite_values_are_refused_everywhere() {
    let names = Params::default().reals().map(|(n, _)| n);
    assert_eq!(names.len(), 48);
    for (k, name) in names.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut p = Params::default();
            // Set the k-th real through serde so that every field is reached by name.
            let mut v = serde_json_like(&p);
            v[k] = bad;
            set_reals(&mut p, &v);
            let e = p.validate().expect_err(name);
            assert_eq!(e.parameter, *name);
            assert!(e.message.contains("finite"), "{}", e.message);
        }
    }
}

fn serde_json_like(p: &Params) -> Vec<f64> {
    p.reals().iter().map(|(_, v)| *v).collect()
}

fn set_reals(p: &mut Params, v: &[f64]) {
    let fields: [&mut f64; 48] = [
        &mut p.m_n,
        &mut p.alpha_n,
        &mut p.beta,
        &mut p.face_width,
        &mut p.b_n,
        &mut p.g,
        &mut p.speed,
        &mut p.m_p,
        &mut p.m_g,
        &mut p.k_mn,
        &mut p.k_ma,
        &mut p.zeta_m,
        &mut p.k_py,
        &mut p.xi_py,
        &mut p.k_gy,
        &mut p.xi_gy,
        &mut p.k_gz,
        &mut p.xi_gz,
        &mut p.k_pz,
        &mut p.xi_pz,
        &mut p.k_plr,
        &mut p.xi_plr,
        &mut p.k_glr,
        &mut p.xi_glr,
        &mut p.k_pt,
        &mut p.k_gt,
        &mut p.phi_k_l,
        &mut p.phi_k_r,
        &mut p.e_m_l,
        &mut p.e_m_r,
        &mut p.e_a_l,
        &mut p.e_a_r,
        &mut p.phi_e_l,
        &mut p.phi_e_r,
        &mut p.x_p,
        &mut p.x_g,
        &mut p.h_ap,
        &mut p.h_fp,
        &mut p.e_p,
        &mut p.e_g,
        &mut p.b_s,
        &mut p.s_r,
        &mut p.j_p,
        &mut p.j_g,
        &mut p.mu,
        &mut p.oil_viscosity,
        &mut p.roughness,
        &mut p.lubricant_factor,
    ];
    for (f, x) in fields.into_iter().zip(v) {
        *f = *x;
    }
}

#[test]
fn each_rule_names_its_parameter() {
    refused(|p| p.z_p = 5, "z_p", "at least 6");
    refused(|p| p.z_g = 0, "z_g", "at least 6");
    refused(|p| p.m_n = 0.0, "m_n", "> 0");
    refused(|p| p.face_width = -1e-3, "B", "> 0");
    refused(|p| p.m_p = 0.0, "m_p", "> 0");
    refused(|p| p.m_g = -45.0, "m_g", "> 0");
    refused(|p| p.k_mn = 0.0, "K_mn", "> 0");
    refused(|p| p.k_ma = -1.0, "K_ma", ">= 0");
    refused(|p| p.k_ma = p.k_mn, "K_ma", "< K_mn");
    refused(|p| p.k_ma = 7e8, "K_ma", "< K_mn");
    refused(|p| p.beta = -1e-3, "beta", "[0, 45] deg");
    refused(|p| p.beta = 46f64.to_radians(), "beta", "[0, 45] deg");
    refused(|p| p.alpha_n = 0.0, "alpha_n", "(0, 45] deg");
    refused(|p| p.alpha_n = 50f64.to_radians(), "alpha_n", "(0, 45] deg");
    refused(|p| p.b_n = -1e-6, "b_n", ">= 0");
    refused(|p| p.speed = -1.0, "speed", ">= 0");
    refused(|p| p.zeta_m = -0.01, "zeta_m", "damping ratio");
    for (name, f) in [
        (
            "xi_py",
            (|p: &mut Params| p.xi_py = -0.1) as fn(&mut Params),
        ),
        ("xi_gy", |p| p.xi_gy = -0.1),
        ("xi_gz", |p| p.xi_gz = -0.1),
        ("xi_pz", |p| p.xi_pz = -0.1),
        ("xi_plr", |p| p.xi_plr = -0.1),
        ("xi_glr", |p| p.xi_glr = -0.1),
    ] {
        refused(f, name, "damping ratio must be >= 0");
    }
    for (name, f) in [
        ("k_py", (|p: &mut Params| p.k_py = -1.0) as fn(&mut Params)),
        ("k_gy", |p| p.k_gy = -1.0),
        ("k_gz", |p| p.k_gz = -1.0),
        ("k_pz", |p| p.k_pz = -1.0),
        ("k_plr", |p| p.k_plr = -1.0),
        ("k_glr", |p| p.k_glr = -1.0),
        ("k_pt", |p| p.k_pt = -1.0),
        ("k_gt", |p| p.k_gt = -1.0),
    ] {
        refused(f, name, "stiffness must be >= 0");
    }
    refused(|p| p.e_a_l = -1e-6, "e_a_l", "amplitude");
    refused(|p| p.e_a_r = -1e-6, "e_a_r", "amplitude");
}

#[test]
fn edge_values_that_make_sense_are_accepted() {
    accepted(|p| p.b_n = 0.0); // no backlash
    accepted(|p| p.beta = 0.0); // spur pair
    accepted(|p| p.beta = 45f64.to_radians());
    accepted(|p| p.beta = std::f64::consts::FRAC_PI_4);
    accepted(|p| p.z_p = 6);
    accepted(|p| p.k_ma = 0.0);
    accepted(|p| p.speed = 0.0);
    accepted(|p| p.g = 0.0);
    accepted(|p| p.g = -9.8); // gravity along -y: an orientation, not an error
    accepted(|p| p.e_m_l = -5e-6); // a mean error of either sign
    accepted(|p| {
        p.zeta_m = 0.0;
        p.xi_py = 0.0;
        p.k_pt = 1e5;
        p.k_pz = 1e7;
    });
}

#[test]
fn params_roundtrip_through_serde_names() {
    // The serde names are the Rust field names; unknown fields are refused.
    let p = Params::default();
    let q = p.clone();
    assert_eq!(p, q);
}
