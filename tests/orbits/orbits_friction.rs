//! The friction in the orbits' derivatives (docs/orbits.md section 2): the Jacobian's
//! friction terms under `frictionLaw = constant` against central differences of the
//! right-hand side, and the monodromy of the flow with friction against central
//! differences of fresh simulations.

use crate::support::*;
use double_helical_gear::model::{ContactLaw, ContactMode, FrictionLaw, GearModel, Params};
use double_helical_gear::model::{Torques, N_STATES};
use double_helical_gear::orbits::flow;
use double_helical_gear::simulation::{Simulation, SolverOptions};

fn with_friction(law: ContactLaw) -> Params {
    Params {
        friction_law: FrictionLaw::Constant,
        mu: 0.05,
        ..paper(6700.0, law)
    }
}

/// Every law and pair of modes, `constant` friction (mu = 0.05) on the paper's gear, at
/// a vibrating state with contact loss (20 mesh periods from the equilibrium): max
/// |J - J_fd| <= 1e-7 in the state scales (rows over w_n), as without friction
/// (measured 1.5e-10 to 2.7e-10); the friction's terms themselves (J against the
/// Jacobian of the same model without friction) reach more than 1e-4 in drive-side
/// contact, a thousand times the bound (measured 1.7e-3).
#[test]
fn jacobian_with_friction_against_central_differences() {
    for law in LAWS {
        let p = with_friction(law);
        let torques = Torques::default();
        let (t, y) = settled(&p, torques, 20);
        let model = GearModel::loaded(p.clone(), Some(torques.motor)).unwrap();
        assert!(model.friction_in_jacobian());
        let bare = Params {
            friction_law: FrictionLaw::None,
            ..p
        };
        let bare = GearModel::loaded(bare, Some(torques.motor)).unwrap();
        let s = model.state_scales();
        let w_n = model.geometry().w_n;
        let scaled = |x: f64, r: usize, c: usize| x * s[c] / (s[r] * w_n);
        let (mut worst, mut terms) = (0.0f64, 0.0f64);
        for a in ContactMode::ALL.into_iter().filter(|m| m.allowed(law)) {
            for b in ContactMode::ALL.into_iter().filter(|m| m.allowed(law)) {
                let modes = [a, b];
                let j = model.jacobian_in(modes, t, &y);
                let j0 = bare.jacobian_in(modes, t, &y);
                let mut here = 0.0f64;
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
                        worst = worst.max(scaled(fdiff - j[r][c], r, c).abs());
                        here = here.max(scaled(j[r][c] - j0[r][c], r, c).abs());
                    }
                }
                if modes == [ContactMode::Drive; 2] {
                    terms = here;
                }
            }
        }
        println!(
            "{law:?}: max |J - J_fd| = {worst:.2e}, the friction's terms {terms:.2e} in drive-side contact"
        );
        assert!(worst < 1e-7, "{law:?}: {worst:e}");
        assert!(terms > 1e-4, "{law:?}: {terms:e}");
    }
}

/// The monodromy of one mesh period with `constant` friction (mu = 0.05), every law at
/// 6700 rpm from a state with contact loss (200 mesh periods from the equilibrium; no
/// orbit: the friction decelerates the rolling), against central differences of the
/// map simulated afresh with `Simulation` (rtol 1e-12): in the state scales, max
/// |M - M_fd| <= 1e-5 max |M|, the bound of the test without friction (measured 2.2e-6
/// to 5.2e-6 of max |M| = 6.8 to 7.0: the friction's torques are not affine in the
/// state, so Phi is the derivative of the numerical flow to the tolerance only, against
/// 3e-7 to 9e-7 without friction); with the friction's terms taken out of the Jacobian
/// (tried once by hand) the `paper` law's misses by 7.0e-3, 1e-3 of max |M|.
#[test]
fn monodromy_with_friction_against_finite_differences() {
    for law in LAWS {
        let p = with_friction(law);
        let torques = Torques::default();
        let (t, y) = settled(&p, torques, 200);
        let model = GearModel::loaded(p.clone(), Some(torques.motor)).unwrap();
        let period = 2.0 * std::f64::consts::PI / model.geometry().w_h;
        let f = flow(&model, torques, t, &y, t + period, 1e-12).unwrap();
        assert!(!f.switches.is_empty(), "{law:?}: contact loss expected");
        let scale = model.state_scales();
        let map = |y0: [f64; N_STATES]| {
            let options = SolverOptions {
                rtol: 1e-12,
                ..SolverOptions::default()
            };
            let mut sim = Simulation::from_state(p.clone(), options, torques, t, y0).unwrap();
            sim.advance_to(t + period).unwrap();
            sim.state()
        };
        let h = 1e-5;
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        for c in 0..N_STATES {
            let (mut up, mut down) = (y, y);
            up[c] += h * scale[c];
            down[c] -= h * scale[c];
            let (a, b) = (map(up), map(down));
            for r in 0..N_STATES {
                let fd = (a[r] - b[r]) / (2.0 * h * scale[r]);
                let m = f.monodromy[(r, c)] * scale[c] / scale[r];
                worst = worst.max((fd - m).abs());
                largest = largest.max(m.abs());
            }
        }
        println!(
            "{law:?}: {} switches, max |M - M_fd| = {worst:.2e} of max |M| = {largest:.3}",
            f.switches.len()
        );
        assert!(worst <= 1e-5 * largest, "{law:?}: {worst:e}");
    }
}
