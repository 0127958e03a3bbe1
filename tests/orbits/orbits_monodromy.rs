//! The monodromy of `orbits::flow` (docs/orbits.md, "Monodromy"): Liouville's formula
//! with the saltations' determinants, and central finite differences of the flow map
//! simulated afresh with `Simulation`.

use crate::support::*;
use double_helical_gear::model::{ContactLaw, GearModel, MeshStiffness, Params, Torques, N_STATES};
use double_helical_gear::orbits::{flow, Flow, Matrix, Shooting};
use double_helical_gear::simulation::{Simulation, SolverOptions};

/// The flow over one mesh period along the period-1 orbit at `rpm` under `law` (shot
/// from a settled state), with the model it was computed for and the orbit's start.
fn one_period(rpm: f64, law: ContactLaw, rtol: f64) -> (GearModel, f64, [f64; N_STATES], Flow) {
    orbit_period(paper(rpm, law), rtol)
}

/// `one_period` for any parameters.
fn orbit_period(p: Params, rtol: f64) -> (GearModel, f64, [f64; N_STATES], Flow) {
    let torques = Torques::default();
    let (_, guess) = settled(&p, torques, 200);
    let model = GearModel::loaded(p, Some(torques.motor)).unwrap();
    let orbit = Shooting::new(&model, torques)
        .unwrap()
        .solve(&guess, 1)
        .unwrap();
    let period = 2.0 * std::f64::consts::PI / model.geometry().w_h;
    let f = flow(&model, torques, 0.0, &orbit.start, period, rtol).unwrap();
    (model, 0.0, orbit.start, f)
}

/// det(monodromy) = exp(int tr J dt) prod det S_k over one mesh period of a period-1
/// orbit with contact loss, for every contact law, at rtol 1e-12 (measured about 8e-11;
/// the residual falls with rtol: 8e-9 at 1e-10); every det S = 1 (docs/orbits.md
/// section 4), and S != I at the force's jumps.
#[test]
fn liouville_with_saltations() {
    for rpm in [4750.0, 6700.0, 7500.0] {
        for law in LAWS {
            let (_, _, _, f) = one_period(rpm, law, 1e-12);
            assert!(
                f.switches.len() >= 4,
                "{rpm} {law:?}: contact loss expected"
            );
            let det = f.monodromy.determinant();
            let jumps: f64 = f.switches.iter().map(|s| s.determinant()).product();
            let liouville = f.trace_integral().exp() * jumps;
            let residual = (det / liouville - 1.0).abs();
            println!(
                "{rpm} rpm {law:?}: {} switches, prod det S = {jumps:.6}, residual {residual:.2e}",
                f.switches.len()
            );
            assert!(residual < 1e-8, "{rpm} {law:?}: {residual:e}");
            // The force is continuous across the dead zone's thresholds under `paper`
            // and across a release under `noTension`; where it jumps (an impact under
            // `kelvinVoigt` and `noTension`) it jumps in the accelerations only, which
            // the thresholds' gradients do not see: det S = 1 at every switch, S != I
            // at the jumps.
            assert!((jumps - 1.0).abs() < 1e-9, "{law:?}: prod det S = {jumps}");
            let jumping = f
                .switches
                .iter()
                .filter(|s| (s.saltation - Matrix::identity()).abs().max() > 1e-3)
                .count();
            if law == ContactLaw::Paper {
                assert_eq!(jumping, 0, "paper: the force is continuous");
            } else {
                assert!(jumping >= 2, "{law:?}: impacts expected");
            }
            // Each segment's transfer matrix alone obeys Liouville's formula.
            for s in &f.segments {
                let r = s.transfer.determinant() / s.trace_integral.exp() - 1.0;
                assert!(r.abs() < 1e-8, "segment {:?}: {r:e}", s.modes);
            }
        }
    }
}

/// The monodromy against central differences of the map y(t) -> y(t + T), each
/// perturbed start simulated afresh with `Simulation` at rtol 1e-12, on five period-1
/// orbits with contact loss: one per law with symmetric helices (their switches in
/// simultaneous pairs), and `noTension` with half-pitch stagger and a transmission error
/// (one helix switching alone), under `given` and `iso6336`. In the state scales
/// (D^-1 M D), max |M - M_fd| <= 1e-5 max |M| (measured 3e-7 to 9e-7 of max |M| = 6 to
/// 9; without the saltations the product of the transfer matrices misses by 0.17 to 0.6
/// under `kelvinVoigt` and `noTension`).
#[test]
fn monodromy_against_finite_differences() {
    // Half-pitch stagger with a transmission error: the helices switch at different
    // instants; under `iso6336` the contact force's time derivative is the series'.
    let staggered = |law, stiffness| Params {
        phi_k_r: std::f64::consts::PI,
        e_a_l: 2e-6,
        mesh_stiffness: stiffness,
        ..paper(6700.0, law)
    };
    for (name, p) in [
        ("6700 rpm", paper(6700.0, ContactLaw::Paper)),
        ("4750 rpm", paper(4750.0, ContactLaw::KelvinVoigt)),
        ("7500 rpm", paper(7500.0, ContactLaw::NoTension)),
        (
            "staggered",
            staggered(ContactLaw::NoTension, MeshStiffness::Given),
        ),
        (
            "staggered iso6336",
            staggered(ContactLaw::NoTension, MeshStiffness::Iso6336),
        ),
    ] {
        let law = p.contact_law;
        let rpm = name;
        let (model, t, y, f) = orbit_period(p, 1e-12);
        assert!(!f.switches.is_empty(), "{name}: contact loss expected");
        let torques = Torques::default();
        let period = 2.0 * std::f64::consts::PI / model.geometry().w_h;
        let scale = model.state_scales();
        let map = |y0: [f64; N_STATES]| {
            let options = SolverOptions {
                rtol: 1e-12,
                ..SolverOptions::default()
            };
            let mut sim =
                Simulation::from_state(model.params().clone(), options, torques, t, y0).unwrap();
            sim.advance_to(t + period).unwrap();
            sim.state()
        };
        let h = 1e-5;
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        // The product of the transfer matrices alone, to show what the saltations add.
        let smooth = f
            .segments
            .iter()
            .fold(Matrix::identity(), |m, s| s.transfer * m);
        let mut without = 0.0f64;
        for c in 0..N_STATES {
            let (mut up, mut down) = (y, y);
            up[c] += h * scale[c];
            down[c] -= h * scale[c];
            let (a, b) = (map(up), map(down));
            for r in 0..N_STATES {
                let fd = (a[r] - b[r]) / (2.0 * h * scale[r]);
                let m = f.monodromy[(r, c)] * scale[c] / scale[r];
                worst = worst.max((fd - m).abs());
                without = without.max((fd - smooth[(r, c)] * scale[c] / scale[r]).abs());
                largest = largest.max(m.abs());
            }
        }
        println!(
            "{rpm} {law:?}: {} switches, max |M - M_fd| = {worst:.2e} of max |M| = {largest:.3} \
             (without the saltations {without:.2e})",
            f.switches.len()
        );
        assert!(worst <= 1e-5 * largest, "{rpm} {law:?}: {worst:e}");
    }
}
