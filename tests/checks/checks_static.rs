//! docs/model.md section 10, check 1: static.
//!
//! Constant stiffness (K_ma = 0), no excitation: the simulated mean delta_i equals
//! b_n + F_st,i / K_mn to 1e-6 relative, and every bearing deflection equals its force
//! over its stiffness (pinion: m_pi g - F_yi, gear: m_gi g + F_yi, gear axial: F_zi plus
//! the coupling), whether the run starts at the equilibrium or at rest (impacts, then the
//! decay of the transient).

use double_helical_gear::model::{InitialState, MeshStiffness, Params, Torques, GEAR, PINION};
use double_helical_gear::simulation::{Simulation, SolverOptions};

fn mean_state(p: Params, t_settle: f64, what: &str) {
    let torques = Torques::default();
    let mut sim = Simulation::new(p.clone(), SolverOptions::default(), torques, 0.0).unwrap();
    let geo = *sim.geometry();
    if p.mesh_stiffness == MeshStiffness::Iso6336 {
        // The stiffness is constant (an integer overlap ratio).
        let k = [0.0, 1e-4, 3e-4].map(|t| sim.model().mesh(0, t, &sim.state()).k);
        assert!(
            k.iter()
                .all(|k| (k - geo.k_mean).abs() < 1e-12 * geo.k_mean),
            "{k:?}"
        );
    }
    sim.advance_to(t_settle).unwrap();
    // Mean over 10 mesh periods, sampled 20 times per period.
    let n = 200;
    let mut delta = [0.0; 2];
    let mut coords = [0.0; 12];
    let mut force = [0.0; 2];
    let mut reaction = [[0.0; 2]; 3];
    for k in 1..=n {
        sim.advance_to(t_settle + 10.0 / 2500.0 * k as f64 / n as f64)
            .unwrap();
        let o = sim.outputs();
        for i in 0..2 {
            delta[i] += o.mesh[i].deflection / n as f64;
            force[i] += o.mesh[i].force / n as f64;
        }
        for (c, x) in coords.iter_mut().zip(&o.coordinates) {
            *c += x / n as f64;
        }
        let b = &o.bearings;
        for (sum, of) in reaction.iter_mut().zip([b.pinion_fy, b.gear_fy, b.gear_fz]) {
            for (s, x) in sum.iter_mut().zip(of) {
                *s += x / n as f64;
            }
        }
    }
    let o = sim.outputs();
    let (sb, cb) = p.beta.sin_cos();
    for i in 0..2 {
        let f_st = o.mesh[i].static_force;
        // K_mn under `given`, the ISO mean under `iso6336`.
        let expect = p.b_n + f_st / geo.k_mean;
        let rel = (delta[i] - expect).abs() / expect;
        assert!(
            rel < 1e-6,
            "{what}: mean delta_{i} {} vs {expect} (rel {rel:e})",
            delta[i]
        );
        assert!(
            (force[i] - f_st).abs() < 1e-6 * f_st,
            "{what}: F {} vs {f_st}",
            force[i]
        );
        assert_eq!(o.mesh[i].contact, 1);
        // Radial bearings: deflection = force / stiffness.
        let fy = force[i] * cb;
        let y_p = (geo.m_pinion_half * p.g - fy) / p.k_py;
        let y_g = (geo.m_gear_half * p.g + fy) / p.k_gy;
        let (pi, gi) = (PINION[i], GEAR[i]);
        assert!(
            (coords[pi] - y_p).abs() < 1e-6 * y_p.abs(),
            "{what}: y_p {} vs {y_p}",
            coords[pi]
        );
        assert!(
            (coords[gi] - y_g).abs() < 1e-6 * y_g.abs(),
            "{what}: y_g {} vs {y_g}",
            coords[gi]
        );
        assert!(
            (reaction[0][i] - (geo.m_pinion_half * p.g - fy)).abs() < 1e-6 * fy,
            "{what}: pinion reaction {} vs {}",
            reaction[0][i],
            geo.m_pinion_half * p.g - fy
        );
        assert!(
            (reaction[1][i] - (geo.m_gear_half * p.g + fy)).abs() < 1e-6 * fy,
            "{what}: gear reaction"
        );
        // Axial: the gear half carries F_zi through its support and the coupling.
        let s = if i == 0 { 1.0 } else { -1.0 };
        let z_g = s * force[i] * sb / (p.k_gz + 2.0 * p.k_glr);
        assert!(
            (coords[gi + 1] - z_g).abs() < 1e-5 * z_g.abs(),
            "{what}: z_g {} vs {z_g}",
            coords[gi + 1]
        );
        assert!(
            (reaction[2][i] - p.k_gz * z_g).abs() < 1e-5 * (p.k_gz * z_g).abs(),
            "{what}: axial reaction"
        );
    }
    // No net axial load on the pinion.
    assert!(
        o.force_z_net.abs() < 1e-9 * o.mesh[0].force,
        "{what}: net axial {}",
        o.force_z_net
    );
}

#[test]
fn static_from_equilibrium() {
    mean_state(
        Params {
            k_ma: 0.0,
            ..Params::default()
        },
        0.004,
        "equilibrium",
    );
}

#[test]
fn static_after_the_transient_from_rest() {
    // From rest the teeth close the backlash, impact and ring down; the slowest decay
    // (radial bearing modes, damping ratio about 0.004) needs some 0.1 s to reach 1e-6.
    mean_state(
        Params {
            k_ma: 0.0,
            initial_state: InitialState::Rest,
            ..Params::default()
        },
        0.15,
        "rest",
    );
}

#[test]
fn static_with_supports_and_couplings() {
    mean_state(
        Params {
            k_ma: 0.0,
            k_pz: 1e7,
            xi_pz: 0.05,
            k_pt: 1e5,
            k_gt: 1e6,
            ..Params::default()
        },
        0.004,
        "couplings",
    );
}

#[test]
fn static_in_iso6336() {
    mean_state(crate::iso6336_constant(Params::default()), 0.004, "iso6336");
}
