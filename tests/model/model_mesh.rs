//! The mesh of each helix (docs/model.md section 3) and the outputs (section 7) against the
//! formulas written out by hand, at arbitrary states; the torsional lock; the torque ramp.

use double_helical_gear::model::{
    mesh, ContactLaw, GearModel, GearSystem, MeshPhase, MeshStiffness, Params, TorqueRamp, Torques,
    GEAR, PINION,
};
use double_helical_gear::solver::OdeSystem;

fn arbitrary_state(seed: u64) -> [f64; 24] {
    let mut s = seed;
    let mut y = [0.0; 24];
    for (k, v) in y.iter_mut().enumerate() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        let u = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        *v = match (k < 12, k % 3) {
            (true, 2) => 10.0 * u,          // angles (rad)
            (true, _) => 2e-4 * u,          // displacements (m)
            (false, 2) => 500.0 + 20.0 * u, // speeds (rad/s)
            (false, _) => 0.5 * u,          // velocities (m/s)
        };
    }
    y
}

fn hand_mesh(p: &Params, i: usize, t: f64, y: &[f64; 24]) -> (f64, f64, f64, f64, f64) {
    let cb = p.beta.cos();
    let sb = p.beta.sin();
    let at = (p.alpha_n.tan() / cb).atan();
    let rb = p.m_n * p.z_p as f64 / (2.0 * cb) * at.cos();
    let rbg = p.m_n * p.z_g as f64 / (2.0 * cb) * at.cos();
    let s = if i == 0 { 1.0 } else { -1.0 };
    let (pi, gi) = (PINION[i], GEAR[i]);
    let g = double_helical_gear::model::Geometry::new(p);
    let (phi, dphi) = match p.mesh_phase {
        MeshPhase::Angle => (p.z_p as f64 * y[pi + 2], p.z_p as f64 * y[12 + pi + 2]),
        MeshPhase::Time => (g.w_h * t, g.w_h),
    };
    let (phi_k, e_m, e_a, phi_e) = if i == 0 {
        (p.phi_k_l, p.e_m_l, p.e_a_l, p.phi_e_l)
    } else {
        (p.phi_k_r, p.e_m_r, p.e_a_r, p.phi_e_r)
    };
    let k = p.k_mn + p.k_ma * (phi + phi_k).sin();
    let e = e_m + e_a * (phi + phi_e).sin();
    let de = e_a * (phi + phi_e).cos() * dphi;
    let u = y[pi] + rb * y[pi + 2] - y[gi] - rbg * y[gi + 2];
    let du = y[12 + pi] + rb * y[12 + pi + 2] - y[12 + gi] - rbg * y[12 + gi + 2];
    let delta = u * cb + s * (y[pi + 1] - y[gi + 1]) * sb - e;
    let rate = du * cb + s * (y[12 + pi + 1] - y[12 + gi + 1]) * sb - de;
    let f = mesh::dead_zone(delta, p.b_n);
    let c = 2.0 * p.zeta_m * (k * g.m_e).sqrt();
    let kelvin_voigt = k * f + c * rate;
    let force = match p.contact_law {
        ContactLaw::Paper => kelvin_voigt,
        _ if delta.abs() <= p.b_n => 0.0,
        ContactLaw::KelvinVoigt => kelvin_voigt,
        ContactLaw::NoTension if delta > p.b_n => kelvin_voigt.max(0.0),
        ContactLaw::NoTension => kelvin_voigt.min(0.0),
    };
    (k, delta, rate, u, force)
}

fn close(a: f64, b: f64, scale: f64, what: &str) {
    assert!((a - b).abs() <= 1e-9 * scale, "{what}: {a} vs {b}");
}

#[test]
fn mesh_formulas_at_arbitrary_states() {
    let d = Params::default();
    let cases = [
        d.clone(),
        Params {
            mesh_phase: MeshPhase::Time,
            phi_k_r: 1.0,
            ..d.clone()
        },
        Params {
            e_m_l: 3e-6,
            e_m_r: -2e-6,
            e_a_l: 4e-6,
            e_a_r: 1e-6,
            phi_e_l: 0.3,
            phi_e_r: 2.0,
            ..d.clone()
        },
        Params {
            e_a_l: 4e-6,
            e_a_r: 1e-6,
            phi_e_r: 2.0,
            phi_k_l: 0.5,
            mesh_phase: MeshPhase::Time,
            ..d.clone()
        },
        Params {
            contact_law: ContactLaw::KelvinVoigt,
            ..d.clone()
        },
        Params {
            contact_law: ContactLaw::NoTension,
            ..d.clone()
        },
        Params {
            k_ma: 0.0,
            b_n: 0.0,
            ..d.clone()
        },
        Params {
            beta: 0.0,
            ..d.clone()
        },
    ];
    for (n, p) in cases.iter().enumerate() {
        let m = GearModel::new(p.clone()).unwrap();
        for seed in 1..50u64 {
            let y = arbitrary_state(seed * 7919 + n as u64);
            let t = seed as f64 * 1.37e-3;
            let tq = Torques {
                motor: 250.0,
                load: 800.0,
            };
            let o = m.outputs(t, &y, tq);
            for i in 0..2 {
                let (k, delta, rate, u, force) = hand_mesh(p, i, t, &y);
                let ms = m.mesh(i, t, &y);
                let h = o.mesh[i];
                let fs = p.k_mn * 1e-4;
                close(ms.k, k, p.k_mn, "k");
                close(h.stiffness, k, p.k_mn, "k out");
                close(h.deflection, delta, 1e-4, "delta");
                close(h.deflection_rate, rate, 1.0, "rate");
                close(h.dte, u, 1e-4, "u");
                close(h.force, force, fs, "F");
                let sb = p.beta.sin();
                let s = if i == 0 { 1.0 } else { -1.0 };
                close(h.force_y, force * p.beta.cos(), fs, "F_y");
                close(h.force_z, s * force * sb, fs, "F_z");
                assert_eq!(h.contact, mesh::contact_state(delta, p.b_n));
                let f_st = 125.0 / (m.geometry().rb_pinion * p.beta.cos());
                close(h.static_force, f_st, f_st, "F_st");
                close(h.dynamic_factor, force / f_st, 1.0, "K_v");
            }
            assert_eq!(o.force_y_total, o.mesh[0].force_y + o.mesh[1].force_y);
            assert_eq!(o.force_z_net, o.mesh[0].force_z + o.mesh[1].force_z);
            assert_eq!(
                m.contact_states(t, &y),
                [o.mesh[0].contact, o.mesh[1].contact]
            );
            // Events are the deflections against the backlash.
            let sys = GearSystem::new(&m, TorqueRamp::constant(tq), t, &y);
            let mut g = [0.0; 6];
            sys.events(t, &y, &mut g);
            assert_eq!(g[0], o.mesh[0].deflection - p.b_n);
            assert_eq!(g[1], o.mesh[0].deflection + p.b_n);
            assert_eq!(g[3], o.mesh[1].deflection - p.b_n);
            assert_eq!(g[4], o.mesh[1].deflection + p.b_n);
            // The third function of a helix is its contact force under noTension.
            for i in 0..2 {
                let delta = o.mesh[i].deflection;
                if p.contact_law == ContactLaw::NoTension && delta.abs() > p.b_n {
                    // Pushing: the force itself; released: a pull, never applied.
                    if o.mesh[i].force != 0.0 {
                        assert_eq!(g[3 * i + 2], o.mesh[i].force);
                    } else {
                        assert!(g[3 * i + 2] * delta.signum() <= 0.0, "{}", g[3 * i + 2]);
                    }
                } else {
                    assert_eq!(g[3 * i + 2], 1.0);
                }
            }
            // Means, coordinates, dimensionless form, bearing reactions.
            assert_eq!(o.pinion_speed, 0.5 * (y[14] + y[17]));
            assert_eq!(o.gear_angle, 0.5 * (y[8] + y[11]));
            assert_eq!(o.coordinates[..], y[..12]);
            assert_eq!(o.velocities[..], y[12..]);
            let geo = m.geometry();
            let l = m.length_scale();
            close(o.p[0], y[0] / l, 1.0, "p_1");
            close(o.p[2], geo.rb_pinion * y[2] / l, 1.0, "p_3");
            close(o.p[10], y[10] / l, 1.0, "p_11");
            close(o.p[11], geo.rb_gear * y[11] / l, 1.0, "p_12");
            let wn = geo.w_n;
            let c_py = 2.0 * p.xi_py * geo.m_pinion_half * wn;
            close(
                o.bearings.pinion_fy[1],
                p.k_py * y[3] + c_py * y[15],
                1e4,
                "pinion Fy",
            );
            let c_gz = 2.0 * p.xi_gz * geo.m_gear_half * wn;
            close(
                o.bearings.gear_fz[0],
                p.k_gz * y[7] + c_gz * y[19],
                1e4,
                "gear Fz",
            );
            assert_eq!(o.time, t);
        }
    }
}

#[test]
fn contact_laws_in_backlash() {
    // Teeth separated (|delta| < b_n) but closing: the paper's form keeps the damper.
    let d = Params::default();
    let mut y = [0.0; 24];
    y[12] = 0.3; // pinion half l moving towards the gear
    let on = GearModel::new(d.clone()).unwrap();
    let off = GearModel::new(Params {
        contact_law: ContactLaw::KelvinVoigt,
        ..d.clone()
    })
    .unwrap();
    let (a, b) = (on.mesh(0, 0.0, &y), off.mesh(0, 0.0, &y));
    assert_eq!(mesh::contact_state(a.delta, d.b_n), 0);
    assert!(a.force > 0.0 && (a.force - a.c * a.rate).abs() < 1e-9);
    assert_eq!(b.force, 0.0);
    // In contact both forms agree.
    y[0] = 2e-4;
    let (a, b) = (on.mesh(0, 0.0, &y), off.mesh(0, 0.0, &y));
    assert_eq!(a.force, b.force);
    // Back side: both carry the force.
    y[0] = -2e-4;
    let (a, b) = (on.mesh(0, 0.0, &y), off.mesh(0, 0.0, &y));
    assert!(a.force < 0.0 && a.force == b.force);
}

#[test]
fn torsional_only_locks_translations() {
    let p = Params {
        torsional_only: true,
        ..Params::default()
    };
    let m = GearModel::new(p).unwrap();
    let mut y = arbitrary_state(3);
    for b in [0, 3, 6, 9] {
        y[b] = 0.0;
        y[b + 1] = 0.0;
        y[12 + b] = 0.0;
        y[12 + b + 1] = 0.0;
    }
    let mut dy = [1.0; 24];
    m.rhs(0.01, &y, Torques::default(), &mut dy);
    for b in [0, 3, 6, 9] {
        for k in [b, b + 1, 12 + b, 12 + b + 1] {
            assert_eq!(dy[k], 0.0, "state {k}");
        }
        assert!(dy[12 + b + 2] != 0.0);
        assert_eq!(dy[b + 2], y[12 + b + 2]);
    }
}

#[test]
fn torque_ramp() {
    let r = TorqueRamp {
        t0: 1.0,
        start: Torques {
            motor: 300.0,
            load: 900.0,
        },
        rate: Torques {
            motor: 10.0,
            load: -30.0,
        },
    };
    assert_eq!(r.at(1.0), r.start);
    assert_eq!(
        r.at(3.0),
        Torques {
            motor: 320.0,
            load: 840.0
        }
    );
    let c = TorqueRamp::constant(Torques::default());
    assert_eq!(c.at(123.0), Torques::default());
    // The system sees the ramp: a higher motor torque accelerates the pinion more.
    let m = GearModel::new(Params::default()).unwrap();
    let y = m.initial_state(Torques::default()).unwrap();
    let s = GearSystem::new(&m, r, 1.0, &y);
    let (mut d1, mut d2) = ([0.0; 24], [0.0; 24]);
    s.rhs(1.0, &y, &mut d1);
    s.rhs(3.0, &y, &mut d2);
    let jp = m.geometry().j_pinion_half;
    let jg = m.geometry().j_gear_half;
    assert!((d2[14] - d1[14] - 20.0 / (2.0 * jp)).abs() < 1e-6 * (20.0 / jp));
    assert!((d2[20] - d1[20] - 60.0 / (2.0 * jg)).abs() < 1e-6 * (60.0 / jg));
}

#[test]
fn forces_of_the_right_hand_side_are_the_reported_ones_bit_for_bit() {
    // The right-hand side, the outputs and the switching functions share one helix law
    // (docs/model.md section 3, "Implementation"): the accelerations the integrator sees
    // come from exactly the forces the FMU reports, in every mode of every law.
    let d = Params::default();
    let laws = [
        ContactLaw::Paper,
        ContactLaw::KelvinVoigt,
        ContactLaw::NoTension,
    ];
    // Both stiffness laws: `iso6336` goes through the same helix law.
    let stiffnesses = [MeshStiffness::Given, MeshStiffness::Iso6336];
    for (n, (law, stiffness)) in laws
        .into_iter()
        .flat_map(|law| stiffnesses.map(|s| (law, s)))
        .enumerate()
    {
        for phase in [MeshPhase::Angle, MeshPhase::Time] {
            let p = Params {
                contact_law: law,
                mesh_phase: phase,
                mesh_stiffness: stiffness,
                e_a_l: 2e-6,
                phi_e_r: 0.4,
                ..d.clone()
            };
            let m = GearModel::new(p).unwrap();
            let tq = Torques::default();
            for seed in 1..40u64 {
                let y = arbitrary_state(seed * 104729 + n as u64);
                let t = seed as f64 * 7.1e-4;
                for modes in mesh::ContactMode::ALL
                    .into_iter()
                    .filter(|mode| mode.allowed(law))
                    .map(|mode| [mode, mesh::ContactMode::Drive])
                {
                    let forces = m.mesh_forces(modes, t, &y);
                    let o = m.outputs_in(modes, t, &y, tq);
                    for (force, mesh) in forces.iter().zip(&o.mesh) {
                        assert_eq!(force.to_bits(), mesh.force.to_bits());
                    }
                    // The pinion half's rotation: its acceleration is the mesh torque of
                    // that force (plus the motor's), so a different force would show.
                    let mut dy = [0.0; 24];
                    m.rhs_in(modes, t, &y, tq, &mut dy);
                    let g = m.geometry();
                    let expected = (-forces[0] * m.params().beta.cos() * g.rb_pinion
                        + 0.5 * tq.motor)
                        / g.j_pinion_half;
                    assert!((dy[14] - expected).abs() <= 1e-9 * expected.abs().max(1.0));
                }
            }
        }
    }
}
