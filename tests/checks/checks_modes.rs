//! docs/model.md section 10, check 2: linear modes.
//!
//! With K_ma = 0 and the teeth in contact the model is linear. The eigenvalues of its
//! 24-state system (the Jacobian of `GearModel::rhs` at the equilibrium, by central
//! differences, exact for an affine right-hand side) must match an independent
//! eigen-analysis of mass and stiffness matrices assembled here by hand from the
//! potential energy, to 1e-6 relative. Zero-stiffness modes (rigid rolling, axial float of
//! the pinion) are counted and removed from the comparison.

use double_helical_gear::model::{GearModel, Params, Torques};
use nalgebra::{Complex, DMatrix};

/// Mass, stiffness and damping matrices of the 12 coordinates, from the energy.
fn hand_matrices(p: &Params) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let cb = p.beta.cos();
    let sb = p.beta.sin();
    let r = p.m_n * p.z_p as f64 / (2.0 * cb);
    let rr = p.m_n * p.z_g as f64 / (2.0 * cb);
    let at = (p.alpha_n.tan() / cb).atan();
    let (rb, rbg) = (r * at.cos(), rr * at.cos());
    let (mp, mg) = (p.m_p / 2.0, p.m_g / 2.0);
    let (jp, jg) = (mp * r * r / 2.0, mg * rr * rr / 2.0);
    let me = jp * jg / (jg * rb * rb + jp * rbg * rbg);
    let wn = (p.k_mn / me).sqrt();
    let cmesh = 2.0 * p.zeta_m * (p.k_mn * me).sqrt();
    let n = 12;
    let mut m = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(n, n);
    // Coordinates by name.
    let idx = |wheel: char, half: usize, dof: char| -> usize {
        let w = if wheel == 'p' { 0 } else { 6 };
        let d = match dof {
            'y' => 0,
            'z' => 1,
            _ => 2,
        };
        w + 3 * half + d
    };
    // A spring (or damper) of rate s between a linear combination of coordinates and zero.
    let add = |mat: &mut DMatrix<f64>, s: f64, terms: &[(usize, f64)]| {
        for &(a, wa) in terms {
            for &(b, wb) in terms {
                mat[(a, b)] += s * wa * wb;
            }
        }
    };
    for half in 0..2 {
        let s = if half == 0 { 1.0 } else { -1.0 };
        let (py, pz, pt) = (
            idx('p', half, 'y'),
            idx('p', half, 'z'),
            idx('p', half, 't'),
        );
        let (gy, gz, gt) = (
            idx('g', half, 'y'),
            idx('g', half, 'z'),
            idx('g', half, 't'),
        );
        for (i, mass) in [(py, mp), (pz, mp), (pt, jp), (gy, mg), (gz, mg), (gt, jg)] {
            m[(i, i)] = mass;
        }
        let mesh = [
            (py, cb),
            (pt, cb * rb),
            (gy, -cb),
            (gt, -cb * rbg),
            (pz, s * sb),
            (gz, -s * sb),
        ];
        add(&mut k, p.k_mn, &mesh);
        add(&mut c, cmesh, &mesh);
        add(&mut k, p.k_py, &[(py, 1.0)]);
        add(&mut c, 2.0 * p.xi_py * mp * wn, &[(py, 1.0)]);
        add(&mut k, p.k_gy, &[(gy, 1.0)]);
        add(&mut c, 2.0 * p.xi_gy * mg * wn, &[(gy, 1.0)]);
        add(&mut k, p.k_gz, &[(gz, 1.0)]);
        add(&mut c, 2.0 * p.xi_gz * mg * wn, &[(gz, 1.0)]);
        add(&mut k, p.k_pz, &[(pz, 1.0)]);
        add(&mut c, 2.0 * p.xi_pz * mp * wn, &[(pz, 1.0)]);
    }
    let pair = |wheel, dof| [(idx(wheel, 0, dof), 1.0), (idx(wheel, 1, dof), -1.0)];
    add(&mut k, p.k_plr, &pair('p', 'z'));
    add(&mut k, p.k_glr, &pair('g', 'z'));
    add(&mut k, p.k_pt, &pair('p', 't'));
    add(&mut k, p.k_gt, &pair('g', 't'));
    // Coupling dampers: c = 2 xi m w_n with m the half they act on (docs/model.md section 4).
    add(&mut c, 2.0 * p.xi_plr * mp * wn, &pair('p', 'z'));
    add(&mut c, 2.0 * p.xi_glr * mg * wn, &pair('g', 'z'));
    (m, k, c)
}

/// Undamped natural frequencies (rad/s), ascending, from the hand matrices.
fn hand_frequencies(p: &Params) -> Vec<f64> {
    let (m, k, _) = hand_matrices(p);
    let n = m.nrows();
    let mut kt = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            kt[(i, j)] = k[(i, j)] / (m[(i, i)] * m[(j, j)]).sqrt();
        }
    }
    let ev = kt.symmetric_eigen().eigenvalues;
    let mut w: Vec<f64> = ev.iter().map(|l| l.max(0.0).sqrt()).collect();
    w.sort_by(|a, b| a.partial_cmp(b).unwrap());
    w
}

/// The model's Jacobian at its equilibrium, in the scaled states and tau = w_n t.
fn model_jacobian(p: &Params) -> (DMatrix<f64>, f64) {
    let model = GearModel::new(p.clone()).unwrap();
    let t = Torques::default();
    let y0 = model.initial_state(t).unwrap();
    assert_eq!(model.contact_states(0.0, &y0), [1, 1]);
    let s = model.state_scales();
    let wn = model.geometry().w_n;
    let h = 1e-3;
    let mut a = DMatrix::zeros(24, 24);
    for j in 0..24 {
        let (mut yp, mut ym) = (y0, y0);
        yp[j] += h * s[j];
        ym[j] -= h * s[j];
        let (mut fp, mut fm) = ([0.0; 24], [0.0; 24]);
        model.rhs(0.0, &yp, t, &mut fp);
        model.rhs(0.0, &ym, t, &mut fm);
        assert_eq!(model.contact_states(0.0, &yp), [1, 1]);
        assert_eq!(model.contact_states(0.0, &ym), [1, 1]);
        for i in 0..24 {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h * s[i]) / wn;
        }
    }
    (a, wn)
}

fn upper_half(ev: &[Complex<f64>], zero: f64) -> (Vec<Complex<f64>>, usize) {
    let mut nonzero: Vec<Complex<f64>> = ev
        .iter()
        .filter(|l| l.norm() > zero && l.im >= 0.0)
        .cloned()
        .collect();
    let zeros = ev.iter().filter(|l| l.norm() <= zero).count();
    nonzero.sort_by(|a, b| {
        a.im.partial_cmp(&b.im)
            .unwrap()
            .then(a.re.partial_cmp(&b.re).unwrap())
    });
    (nonzero, zeros)
}

fn undamped(p: Params) -> Params {
    Params {
        k_ma: 0.0,
        zeta_m: 0.0,
        xi_py: 0.0,
        xi_gy: 0.0,
        xi_gz: 0.0,
        xi_pz: 0.0,
        xi_plr: 0.0,
        xi_glr: 0.0,
        ..p
    }
}

/// Compares undamped frequencies; returns the number of zero-stiffness modes.
fn compare_undamped(p: Params, what: &str) -> usize {
    let p = undamped(p);
    let (a, wn) = model_jacobian(&p);
    let ev: Vec<Complex<f64>> = a.complex_eigenvalues().iter().cloned().collect();
    let (model, zeros) = upper_half(&ev, 1e-5);
    let hand = hand_frequencies(&p);
    let hand_zero = hand.iter().filter(|w| **w / wn <= 1e-5).count();
    let hand: Vec<f64> = hand.into_iter().filter(|w| *w / wn > 1e-5).collect();
    assert_eq!(
        zeros,
        2 * hand_zero,
        "{what}: zero eigenvalues of the 24-state system"
    );
    assert_eq!(model.len(), hand.len(), "{what}: number of modes");
    for (l, w) in model.iter().zip(&hand) {
        let wm = l.im * wn;
        assert!(
            l.re.abs() < 1e-9,
            "{what}: undamped eigenvalue {l} has a real part"
        );
        assert!((wm - w).abs() <= 1e-6 * w, "{what}: {wm} vs {w} rad/s");
    }
    hand_zero
}

#[test]
fn undamped_modes_match_the_hand_eigen_analysis() {
    let d = Params::default();
    // Paper: rigid rolling of each helix chain and the axial float of the pinion.
    assert_eq!(compare_undamped(d.clone(), "paper"), 3);
    // An axial support removes the float.
    assert_eq!(
        compare_undamped(
            Params {
                k_pz: 1e7,
                ..d.clone()
            },
            "k_pz"
        ),
        2
    );
    // One torsional coupling joins the chains; the float stays, taken up by the other
    // wheel's halves.
    assert_eq!(
        compare_undamped(
            Params {
                k_pt: 1e5,
                ..d.clone()
            },
            "k_pt"
        ),
        2
    );
    assert_eq!(
        compare_undamped(
            Params {
                k_gt: 1e6,
                ..d.clone()
            },
            "k_gt"
        ),
        2
    );
    // Both couplings close the torsional loop: only the rigid rolling is left.
    assert_eq!(
        compare_undamped(
            Params {
                k_pt: 1e5,
                k_gt: 1e6,
                ..d.clone()
            },
            "loop"
        ),
        1
    );
    assert_eq!(
        compare_undamped(
            Params {
                k_pt: 1e5,
                k_gt: 1e6,
                k_pz: 1e7,
                ..d.clone()
            },
            "all"
        ),
        1
    );
    // Other geometries.
    assert_eq!(
        compare_undamped(
            Params {
                beta: 25f64.to_radians(),
                ..d.clone()
            },
            "beta"
        ),
        3
    );
    assert_eq!(
        compare_undamped(
            Params {
                m_p: 10.0,
                m_g: 90.0,
                ..d.clone()
            },
            "heavy"
        ),
        3
    );
}

#[test]
fn damped_eigenvalues_match_the_hand_matrices() {
    for p in [
        Params {
            k_ma: 0.0,
            ..Params::default()
        },
        Params {
            k_ma: 0.0,
            k_pz: 1e7,
            xi_pz: 0.02,
            k_pt: 1e5,
            ..Params::default()
        },
    ] {
        let (a, wn) = model_jacobian(&p);
        let (m, k, c) = hand_matrices(&p);
        // Companion matrix in tau = w_n t and coordinates scaled by their natural size
        // (b_n, b_n / radius): a diagonal similarity that leaves the eigenvalues alone but
        // makes the matrix well scaled.
        let cb = p.beta.cos();
        let at = (p.alpha_n.tan() / cb).atan();
        let rb = p.m_n * p.z_p as f64 / (2.0 * cb) * at.cos();
        let rbg = p.m_n * p.z_g as f64 / (2.0 * cb) * at.cos();
        let sc: Vec<f64> = (0..12)
            .map(|i| match (i % 3, i < 6) {
                (2, true) => p.b_n / rb,
                (2, false) => p.b_n / rbg,
                _ => p.b_n,
            })
            .collect();
        let mut h = DMatrix::zeros(24, 24);
        for i in 0..12 {
            h[(i, 12 + i)] = 1.0;
            for j in 0..12 {
                h[(12 + i, j)] = -k[(i, j)] / m[(i, i)] * sc[j] / sc[i] / (wn * wn);
                h[(12 + i, 12 + j)] = -c[(i, j)] / m[(i, i)] * sc[j] / sc[i] / wn;
            }
        }
        let hev: Vec<Complex<f64>> = h.complex_eigenvalues().iter().cloned().collect();
        let mev: Vec<Complex<f64>> = a.complex_eigenvalues().iter().cloned().collect();
        let (hl, hz) = upper_half(&hev, 1e-5);
        let (ml, mz) = upper_half(&mev, 1e-5);
        assert_eq!(hz, mz);
        assert_eq!(hl.len(), ml.len());
        for (x, y) in hl.iter().zip(&ml) {
            assert!((x - y).norm() <= 1e-6 * x.norm(), "{x} vs {y}");
            assert!(y.re < 0.0, "damped mode {y} must decay");
        }
    }
}

#[test]
fn the_mesh_mode_is_near_w_n() {
    // Torsional-only with symmetric halves: the mesh mode of each helix is exactly
    // w_n cos(beta) (effective mass m_e / cos^2 beta on K_mn).
    let p = undamped(Params {
        torsional_only: true,
        ..Params::default()
    });
    let (a, wn) = model_jacobian(&p);
    let ev: Vec<Complex<f64>> = a.complex_eigenvalues().iter().cloned().collect();
    let (model, zeros) = upper_half(&ev, 1e-5);
    // 8 locked coordinates and 2 rigid chains, each a double zero.
    assert_eq!(zeros, 20);
    assert_eq!(model.len(), 2);
    for l in model {
        let w = l.im;
        let expect = p.beta.cos();
        assert!((w - expect).abs() < 1e-9, "{w} vs {expect}");
    }
    let _ = wn;
}
