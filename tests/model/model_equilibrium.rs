//! The initial state (docs/model.md section 5) against a hand calculation, and the residual of
//! the equations of motion there in every gauge case.

use double_helical_gear::model::{GearModel, InitialState, Params, Torques, GEAR, PINION};

fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-300),
        "{what}: {a} vs {b} (rel {rel})"
    );
}

/// Paper case, balanced torques: every coordinate in closed form.
#[test]
fn papers_equilibrium_by_hand() {
    let p = Params::default();
    let m = GearModel::new(p.clone()).unwrap();
    let g = *m.geometry();
    let t = Torques::default();
    let y = m.initial_state(t).unwrap();
    let (sb, cb) = p.beta.sin_cos();
    let f = 150.0 / (g.rb_pinion * cb); // F_st: balanced torques
    let delta = p.b_n + f / p.k_mn;
    let y_p = (g.m_pinion_half * p.g - f * cb) / p.k_py;
    let y_g = (g.m_gear_half * p.g + f * cb) / p.k_gy;
    let z_g = f * sb / (p.k_gz + 2.0 * p.k_glr);
    let z_p = -f * sb / (2.0 * p.k_plr);
    for i in 0..2 {
        let s = if i == 0 { 1.0 } else { -1.0 };
        let (pi, gi) = (PINION[i], GEAR[i]);
        close(y[pi], y_p, 1e-9, "y_p");
        close(y[gi], y_g, 1e-9, "y_g");
        close(y[pi + 1], s * z_p, 1e-9, "z_p");
        close(y[gi + 1], s * z_g, 1e-9, "z_g");
        assert_eq!(y[pi + 2], 0.0, "th_p gauge");
        let th_g = (y_p - y_g + (s * sb * (s * z_p - s * z_g) - delta) / cb) / g.rb_gear;
        close(y[gi + 2], th_g, 1e-9, "th_g");
        // Velocities: rigid rolling at the nominal speed.
        assert_eq!(y[12 + pi + 2], p.speed);
        close(
            y[12 + gi + 2],
            p.speed * g.rb_pinion / g.rb_gear,
            1e-15,
            "gear speed",
        );
        for k in [pi, pi + 1, gi, gi + 1] {
            assert_eq!(y[12 + k], 0.0);
        }
    }
    // The gauge of the free axial mode of the pinion.
    assert!((y[1] + y[4]).abs() < 1e-20);
    // The model's own view: deflection, force and the static force.
    let o = m.outputs(0.0, &y, t);
    for h in o.mesh {
        close(h.deflection, delta, 1e-9, "delta");
        close(h.static_force, f, 1e-14, "F_st");
        assert_eq!(h.contact, 1);
        assert_eq!(h.stiffness, p.k_mn + p.k_ma * 0.0);
    }
    // The check-1 figure: delta = b_n + F_st / K_mn.
    close(
        o.mesh[0].deflection,
        p.b_n + o.mesh[0].static_force / p.k_mn,
        1e-9,
        "check 1 figure",
    );
    close(
        o.bearings.pinion_fy[0],
        p.k_py * y_p,
        1e-12,
        "bearing reaction",
    );
}

/// The residual: translations at rest, rotations at the rolling acceleration.
fn assert_quasi_static(p: Params, t: Torques, what: &str) -> [f64; 24] {
    let p = Params { k_ma: 0.0, ..p };
    let m = GearModel::new(p.clone()).unwrap();
    let y = m.initial_state(t).unwrap_or_else(|e| panic!("{what}: {e}"));
    let mut dy = [0.0; 24];
    m.rhs(0.0, &y, t, &mut dy);
    let alpha = m.rolling_acceleration(t);
    let n = m.geometry().ratio();
    let sc = m.state_scales();
    // Accelerations measured against the natural acceleration scales (scale w_n^2).
    let wn = m.geometry().w_n;
    for i in 0..2 {
        for k in [PINION[i], PINION[i] + 1, GEAR[i], GEAR[i] + 1] {
            let a = dy[12 + k];
            assert!(
                a.abs() <= 1e-9 * sc[k] * wn * wn,
                "{what}: acceleration of {k} = {a}"
            );
        }
        let (pt, gt) = (PINION[i] + 2, GEAR[i] + 2);
        let tol = 1e-9 * sc[pt] * wn * wn + 1e-12 * alpha.abs();
        assert!(
            (dy[12 + pt] - alpha).abs() <= tol,
            "{what}: {} vs {alpha}",
            dy[12 + pt]
        );
        assert!(
            (dy[12 + gt] - alpha * n).abs() <= tol,
            "{what}: {} vs {}",
            dy[12 + gt],
            alpha * n
        );
    }
    y
}

#[test]
fn residual_in_every_gauge_case() {
    let d = Params::default();
    let t = Torques::default();
    let unbalanced = Torques {
        motor: 400.0,
        load: 900.0,
    };
    assert_quasi_static(d.clone(), t, "paper");
    assert_quasi_static(d.clone(), unbalanced, "paper, unbalanced");
    let y = assert_quasi_static(
        Params {
            k_pt: 1e5,
            ..d.clone()
        },
        unbalanced,
        "k_pt",
    );
    assert!((y[2] + y[5]).abs() < 1e-18, "mean pinion angle zero");
    assert_quasi_static(
        Params {
            k_gt: 1e6,
            ..d.clone()
        },
        unbalanced,
        "k_gt",
    );
    assert_quasi_static(
        Params {
            k_pz: 1e7,
            xi_pz: 0.01,
            ..d.clone()
        },
        unbalanced,
        "k_pz",
    );
    assert_quasi_static(
        Params {
            k_pt: 1e5,
            k_gt: 1e6,
            k_pz: 1e7,
            ..d.clone()
        },
        t,
        "all",
    );
    assert_quasi_static(
        Params {
            beta: 0.0,
            ..d.clone()
        },
        t,
        "spur",
    );
    assert_quasi_static(
        Params {
            b_n: 0.0,
            ..d.clone()
        },
        t,
        "no backlash",
    );
    assert_quasi_static(
        Params {
            g: 0.0,
            ..d.clone()
        },
        Torques {
            motor: 0.0,
            load: 0.0,
        },
        "unloaded",
    );
    let y = assert_quasi_static(
        Params {
            torsional_only: true,
            ..d.clone()
        },
        unbalanced,
        "torsional",
    );
    for i in 0..2 {
        for k in [PINION[i], PINION[i] + 1, GEAR[i], GEAR[i] + 1] {
            assert_eq!(y[k], 0.0);
        }
    }
    // Asymmetric transmission errors with coupled halves: the load is shared unequally.
    let asym = Params {
        e_m_l: 2e-6,
        e_m_r: -1e-6,
        k_pt: 2e5,
        ..d.clone()
    };
    let y = assert_quasi_static(asym.clone(), t, "asymmetric");
    let m = GearModel::new(Params { k_ma: 0.0, ..asym }).unwrap();
    let o = m.outputs(0.0, &y, t);
    assert!(o.mesh[0].force > o.mesh[1].force);
    close(
        o.force_y_total,
        300.0 / m.geometry().rb_pinion,
        1e-6,
        "total load",
    );
}

#[test]
fn braking_loads_the_back_flank() {
    let d = Params {
        k_ma: 0.0,
        ..Params::default()
    };
    let t = Torques {
        motor: -300.0,
        load: -900.0,
    };
    let y = assert_quasi_static(d.clone(), t, "braking");
    let m = GearModel::new(d.clone()).unwrap();
    let o = m.outputs(0.0, &y, t);
    for h in o.mesh {
        assert_eq!(h.contact, -1);
        close(
            h.deflection,
            -d.b_n + h.static_force / d.k_mn,
            1e-9,
            "back flank",
        );
    }
}

#[test]
fn rest_and_singular_cases() {
    let d = Params::default();
    let m = GearModel::new(Params {
        initial_state: InitialState::Rest,
        ..d.clone()
    })
    .unwrap();
    let y = m.initial_state(Torques::default()).unwrap();
    assert!(y[..12].iter().all(|v| *v == 0.0));
    assert_eq!(y[14], d.speed);
    assert_eq!(m.contact_states(0.0, &y), [0, 0]);
    // A gear without axial support is free axially: the equilibrium is refused, naming it.
    let m = GearModel::new(Params {
        k_gz: 0.0,
        ..d.clone()
    })
    .unwrap();
    let e = m.initial_state(Torques::default()).unwrap_err();
    assert!(e.contains("k_gz = 0"), "{e}");
    let m = GearModel::new(Params {
        k_py: 0.0,
        ..d.clone()
    })
    .unwrap();
    let e = m.initial_state(Torques::default()).unwrap_err();
    assert!(e.contains("k_py = 0"), "{e}");
    // ... but torsionalOnly does not need radial or axial supports.
    let m = GearModel::new(Params {
        k_gz: 0.0,
        k_py: 0.0,
        torsional_only: true,
        ..d.clone()
    })
    .unwrap();
    assert!(m.initial_state(Torques::default()).is_ok());
    let m = GearModel::new(d).unwrap();
    assert!(m
        .initial_state(Torques {
            motor: f64::NAN,
            load: 900.0
        })
        .is_err());
}
