//! The contact-line series of docs/model.md section 11 against a direct computation, not
//! from the closed form: the lines of one helix clipped against the plane of action (a
//! rectangle g_alpha by b), their lengths summed over one base pitch and Fourier-analysed
//! numerically.

use double_helical_gear::model::involute::Involute;
use double_helical_gear::model::{Geometry, MeshStiffness, Params};
use std::f64::consts::PI;

/// Length of the segment from `a` to `b` inside [0, w] x [0, h] (Liang-Barsky clipping).
fn clipped_length(a: (f64, f64), b: (f64, f64), w: f64, h: f64) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0), (dx, w - a.0), (-dy, a.1), (dy, h - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return 0.0;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t1 <= t0 {
        0.0
    } else {
        (t1 - t0) * dx.hypot(dy)
    }
}

/// Total length of the contact lines of one helix when the line whose end is at the
/// entry of the path of contact has moved by `s` along it: the lines lie one base pitch
/// apart, each from (x0, 0) to (x0 - b tan(beta_b), b).
fn total_length(g: &Involute, s: f64) -> f64 {
    let w = g.b * g.beta_b.tan();
    let first = -((g.g_alpha + w) / g.p_bt).ceil() as i64 - 1;
    let last = ((g.g_alpha + w) / g.p_bt).ceil() as i64 + 1;
    (first..=last)
        .map(|n| {
            let x0 = s + n as f64 * g.p_bt;
            clipped_length((x0, 0.0), (x0 - w, g.b), g.g_alpha, g.b)
        })
        .sum()
}

/// Mean and complex Fourier coefficients c_k (k = 1..5) of L over one base pitch, from
/// M midpoint samples (phi = 2 pi s / p_bt): L = mean + sum 2 Re(c_k e^(i k phi)).
fn direct_harmonics(g: &Involute) -> (f64, [(f64, f64); 5]) {
    const M: usize = 1 << 16;
    let mut mean = 0.0;
    let mut c = [(0.0, 0.0); 5];
    for j in 0..M {
        let u = (j as f64 + 0.5) / M as f64;
        let l = total_length(g, u * g.p_bt);
        mean += l;
        for (k, ck) in c.iter_mut().enumerate() {
            let (s, co) = (2.0 * PI * (k + 1) as f64 * u).sin_cos();
            ck.0 += l * co;
            ck.1 -= l * s;
        }
    }
    let n = M as f64;
    (mean / n, c.map(|(re, im)| (re / n, im / n)))
}

fn gear(name: &str) -> Params {
    let p = Params {
        mesh_stiffness: MeshStiffness::Iso6336,
        ..Params::default()
    };
    match name {
        "paper" => p,
        "spur" => Params {
            z_p: 20,
            z_g: 40,
            beta: 0.0,
            face_width: 40e-3,
            ..p
        },
        // eps_beta = 1 exactly: sin(beta) = pi m_n / b.
        "integer overlap" => Params {
            z_p: 25,
            z_g: 75,
            beta: (PI * 3e-3 / 30e-3).asin(),
            ..p
        },
        "eps_alpha above 2" => Params {
            z_p: 60,
            z_g: 120,
            m_n: 2e-3,
            alpha_n: 17.5f64.to_radians(),
            beta: 0.0,
            face_width: 40e-3,
            h_ap: 1.3,
            h_fp: 1.6,
            ..p
        },
        "ISO/TR 6336-30 example 1" => Params {
            z_p: 17,
            z_g: 103,
            m_n: 8e-3,
            x_p: 0.145,
            beta: 15.8f64.to_radians(),
            face_width: 0.2,
            h_fp: 1.4,
            ..p
        },
        "wide helical" => Params {
            z_p: 23,
            z_g: 61,
            m_n: 4e-3,
            beta: 25f64.to_radians(),
            face_width: 0.12,
            x_p: 0.3,
            x_g: -0.1,
            ..p
        },
        _ => unreachable!(),
    }
}

#[test]
fn series_matches_the_clipped_lines() {
    let names = [
        "paper",
        "spur",
        "integer overlap",
        "eps_alpha above 2",
        "ISO/TR 6336-30 example 1",
        "wide helical",
    ];
    for name in names {
        let p = gear(name);
        let g = Involute::new(&p);
        let geo = Geometry::new(&p);
        assert_eq!(geo.eps_alpha, g.eps_alpha);
        match name {
            "spur" => assert_eq!(g.eps_beta, 0.0),
            "integer overlap" => assert!((g.eps_beta - 1.0).abs() < 1e-12),
            "eps_alpha above 2" => assert!(g.eps_alpha > 2.0, "{}", g.eps_alpha),
            _ => {}
        }
        let (mean, c) = direct_harmonics(&g);
        let l_mean = g.eps_alpha * g.b / g.beta_b.cos();
        assert!(
            (mean - l_mean).abs() < 1e-4 * l_mean,
            "{name}: mean {mean} vs {l_mean}"
        );
        let lines = geo.contact_lines(&p);
        for (k, &(re, im)) in c.iter().enumerate() {
            // The series' harmonic k: a_k cos(k phi) + b_k sin(k phi) = 2 Re(c_k e^(ik phi))
            // with c_k = (a_k - i b_k) / 2, times L_mean.
            let (a, b) = lines.harmonics[k];
            let (sre, sim) = (a / 2.0 * l_mean, -b / 2.0 * l_mean);
            let err = (re - sre).hypot(im - sim);
            assert!(
                err < 1e-4 * l_mean,
                "{name}: harmonic {}: direct ({re}, {im}) vs series ({sre}, {sim})",
                k + 1
            );
        }
    }
}
