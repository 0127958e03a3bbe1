//! The model's derivatives for the orbits (`GearModel::jacobian_in`,
//! `switching_gradient`, docs/orbits.md "Variational equations") against central
//! differences of the right-hand side and of the switching functions, which are exact
//! up to rounding for the affine modes of the time phase.

use crate::support::*;
use double_helical_gear::model::{
    ContactLaw, ContactMode, GearModel, MeshStiffness, Params, Torques, N_STATES,
};

/// Every law and pair of modes, `given` and `iso6336`, with a transmission error and
/// stagger, at a vibrating state: max |J - J_fd| <= 1e-7 in the state scales (rows
/// over w_n), against max |J| of order 1.
#[test]
fn jacobian_against_central_differences() {
    for law in LAWS {
        for stiffness in [MeshStiffness::Given, MeshStiffness::Iso6336] {
            let p = Params {
                mesh_stiffness: stiffness,
                e_a_l: 3e-6,
                e_a_r: 2e-6,
                phi_e_r: 0.7,
                phi_k_r: std::f64::consts::PI,
                ..paper(6700.0, law)
            };
            let torques = Torques::default();
            let (t, y) = settled(&p, torques, 20);
            let model = GearModel::loaded(p, Some(torques.motor)).unwrap();
            let s = model.state_scales();
            let w_n = model.geometry().w_n;
            for a in ContactMode::ALL.into_iter().filter(|m| m.allowed(law)) {
                for b in ContactMode::ALL.into_iter().filter(|m| m.allowed(law)) {
                    let modes = [a, b];
                    let j = model.jacobian_in(modes, t, &y);
                    let mut worst = 0.0f64;
                    for c in 0..N_STATES {
                        let h = 1e-3 * s[c];
                        let (mut up, mut down) = (y, y);
                        up[c] += h;
                        down[c] -= h;
                        let (mut fu, mut fd) = ([0.0; N_STATES], [0.0; N_STATES]);
                        model.rhs_in(modes, t, &up, torques, &mut fu);
                        model.rhs_in(modes, t, &down, torques, &mut fd);
                        for r in 0..N_STATES {
                            let fdiff = (fu[r] - fd[r]) / (2.0 * h);
                            let scaled = |x: f64| x * s[c] / (s[r] * w_n);
                            worst = worst.max(scaled(fdiff - j[r][c]).abs());
                        }
                    }
                    assert!(worst < 1e-7, "{law:?} {stiffness:?} {modes:?}: {worst:e}");
                }
            }
        }
    }
}

/// The switching functions' gradients and time derivatives against central
/// differences of `switching_functions` (the thresholds and `noTension`'s contact force),
/// `given` and `iso6336`, with a transmission error: relative 1e-6.
#[test]
fn switching_gradients_against_central_differences() {
    for stiffness in [MeshStiffness::Given, MeshStiffness::Iso6336] {
        let p = Params {
            mesh_stiffness: stiffness,
            e_a_l: 3e-6,
            phi_e_l: 0.3,
            ..paper(6700.0, ContactLaw::NoTension)
        };
        let torques = Torques::default();
        let (t, y) = settled(&p, torques, 20);
        let model = GearModel::loaded(p, Some(torques.motor)).unwrap();
        let s = model.state_scales();
        let g_at = |t: f64, y: &[f64; N_STATES], modes| {
            let mut g = [0.0; 6];
            model.switching_functions(t, y, modes, &mut g);
            g
        };
        for modes in [
            [ContactMode::Drive; 2],
            [ContactMode::Back, ContactMode::DriveReleased],
        ] {
            for index in 0..6 {
                let (grad, dt) = model.switching_gradient(modes, index, t, &y);
                let mut size = 0.0f64;
                let mut worst = 0.0f64;
                for c in 0..N_STATES {
                    let h = 1e-3 * s[c];
                    let (mut up, mut down) = (y, y);
                    up[c] += h;
                    down[c] -= h;
                    let fd =
                        (g_at(t, &up, modes)[index] - g_at(t, &down, modes)[index]) / (2.0 * h);
                    size = size.max((fd * s[c]).abs());
                    worst = worst.max(((fd - grad[c]) * s[c]).abs());
                }
                let h = 1e-4 / model.geometry().w_h;
                let fd_t =
                    (g_at(t + h, &y, modes)[index] - g_at(t - h, &y, modes)[index]) / (2.0 * h);
                let time_error = (fd_t - dt).abs() / (dt.abs().max(1e-30));
                assert!(
                    worst <= 1e-6 * size.max(1e-300),
                    "{modes:?} {index}: {worst:e} of {size:e}"
                );
                assert!(
                    time_error < 1e-6 || (fd_t - dt).abs() < 1e-9 * size * model.geometry().w_n,
                    "{stiffness:?} {modes:?} {index}: dt {dt:e} against {fd_t:e}"
                );
            }
        }
    }
}
