//! The derived geometry against the figures of docs/model.md section 2.

use double_helical_gear::model::{GearModel, Geometry, Params};

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn papers_geometry_figures() {
    let g = Geometry::new(&Params::default());
    // Figures as printed in docs/model.md section 2 (rounded to the digits shown).
    assert!(close(g.r_pinion * 1e3, 45.694, 1e-5), "r = {}", g.r_pinion);
    assert!(close(g.r_gear * 1e3, 137.083, 1e-5), "R = {}", g.r_gear);
    assert!(
        close(g.rb_pinion * 1e3, 42.861, 1e-5),
        "r_b = {}",
        g.rb_pinion
    );
    assert!(close(g.rb_gear * 1e3, 128.582, 1e-5), "R_b = {}", g.rb_gear);
    assert!(close(g.m_e, 1.2787, 1e-4), "m_e = {}", g.m_e);
    assert!(close(g.w_n, 21662.0, 1e-4), "w_n = {}", g.w_n);
    assert!(close(g.w_n / (2.0 * std::f64::consts::PI), 3448.0, 1e-3));
    assert!(
        close(g.w_h / (2.0 * std::f64::consts::PI), 2500.0, 1e-12),
        "w_h = {}",
        g.w_h
    );
    assert!(
        close(g.w_h / g.w_n, 0.7251, 1e-4),
        "w_h/w_n = {}",
        g.w_h / g.w_n
    );
}

#[test]
fn geometry_formulas() {
    let p = Params::default();
    let g = Geometry::new(&p);
    let cb = p.beta.cos();
    assert!(close(g.alpha_t, (p.alpha_n.tan() / cb).atan(), 1e-15));
    assert!(close(g.r_pinion, p.m_n * 30.0 / (2.0 * cb), 1e-15));
    assert!(close(g.rb_gear / g.rb_pinion, 3.0, 1e-14));
    assert_eq!(g.m_pinion_half, 2.5);
    assert_eq!(g.m_gear_half, 22.5);
    assert!(close(
        g.j_pinion_half,
        2.5 * g.r_pinion.powi(2) / 2.0,
        1e-15
    ));
    assert!(close(g.j_gear_half, 22.5 * g.r_gear.powi(2) / 2.0, 1e-15));
    // m_e = J_p J_g / (J_g r_b^2 + J_p R_b^2) (docs/model.md section 9, corrected form).
    let (jp, jg) = (g.j_pinion_half, g.j_gear_half);
    let me = jp * jg / (jg * g.rb_pinion.powi(2) + jp * g.rb_gear.powi(2));
    assert!(close(g.m_e, me, 1e-14));
    assert!(close(g.w_n, (p.k_mn / g.m_e).sqrt(), 1e-15));
    assert!(close(g.w_h, 30.0 * p.speed, 1e-15));
    assert!(close(g.ratio(), g.rb_pinion / g.rb_gear, 1e-15));
    assert!(close(g.reduced_inertia(), 2.0 * jp + 2.0 * jg / 9.0, 1e-14));
}

#[test]
fn model_scales_and_static_force() {
    let m = GearModel::new(Params::default()).unwrap();
    let g = *m.geometry();
    assert_eq!(m.length_scale(), 1e-4);
    let s = m.state_scales();
    assert_eq!(s[0], 1e-4);
    assert_eq!(s[1], 1e-4);
    assert!(close(s[2], 1e-4 / g.rb_pinion, 1e-15));
    assert!(close(s[8], 1e-4 / g.rb_gear, 1e-15));
    assert!(close(s[12 + 2], 1e-4 / g.rb_pinion * g.w_n, 1e-15));
    let t = double_helical_gear::model::Torques::default();
    let fst = m.static_force(t);
    assert!(close(
        fst,
        150.0 / (g.rb_pinion * 10f64.to_radians().cos()),
        1e-14
    ));
    assert!(close(fst, 3553.6, 1e-4), "F_st = {fst}");
    // Balanced defaults: no rolling acceleration.
    assert!(m.rolling_acceleration(t).abs() < 1e-9);
    // No backlash: the length scale falls back to m_n / 30.
    let m0 = GearModel::new(Params {
        b_n: 0.0,
        ..Params::default()
    })
    .unwrap();
    assert_eq!(m0.length_scale(), 1e-4);
    assert!(m0.state_scales().iter().all(|v| *v > 0.0));
}
