//! docs/model.md section 10, check 3: symmetry.
//!
//! With symmetric halves and aligned phases the left and right mesh forces agree to
//! round-off and the gear halves move axially in opposition (z_gl = -z_gr), so the net
//! axial force on the pinion vanishes: in the paper's case (varying stiffness) and in a
//! run from rest (impacts, contact loss). Round-off is measured against the natural
//! scales (F_st for forces, b_n for displacements, as the solver measures its errors).
//! The pinion's z_pl + z_pr is not asserted: it is the free axial float (no stiffness, no
//! damping), in which round-off drifts; docs/model.md explains it.

use double_helical_gear::model::{InitialState, MeshPhase, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};

fn check(p: Params, t_end: f64, what: &str) {
    let torques = Torques::default();
    let mut sim = Simulation::new(p.clone(), SolverOptions::default(), torques, 0.0).unwrap();
    let f_st = sim.model().static_force(torques);
    let n = (t_end * 2500.0 * 16.0) as usize;
    let (mut worst_f, mut worst_z, mut worst_fz, mut z_max, mut changes) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0);
    for k in 1..=n {
        let ev = sim.advance_to(t_end * k as f64 / n as f64).unwrap();
        // Contact changes come in left/right pairs at the same instant.
        assert_eq!(ev.len() % 2, 0, "{what}: unpaired contact events {ev:?}");
        for pair in ev.chunks(2) {
            assert_eq!(pair[0].time, pair[1].time, "{what}: {pair:?}");
            assert_eq!((pair[0].from, pair[0].to), (pair[1].from, pair[1].to));
        }
        changes += ev.len();
        let o = sim.outputs();
        worst_f = worst_f.max((o.mesh[0].force - o.mesh[1].force).abs());
        worst_z = worst_z.max((o.coordinates[7] + o.coordinates[10]).abs());
        worst_fz = worst_fz.max(o.force_z_net.abs());
        z_max = z_max.max(o.coordinates[7].abs());
        assert_eq!(o.mesh[0].contact, o.mesh[1].contact);
        // Round-off measured against the natural length b_n (the solver's scale).
        assert!(
            (o.coordinates[0] - o.coordinates[3]).abs() <= 1e-10 * p.b_n,
            "{what}: y_pl = y_pr"
        );
        assert!(
            (o.coordinates[6] - o.coordinates[9]).abs() <= 1e-10 * p.b_n,
            "{what}: y_gl = y_gr"
        );
    }
    assert!(
        worst_f <= 1e-9 * f_st,
        "{what}: |F_l - F_r| = {worst_f:e} N (F_st {f_st})"
    );
    assert!(
        worst_z <= 1e-10 * p.b_n,
        "{what}: |z_gl + z_gr| = {worst_z:e} m (|z_gl| {z_max:e})"
    );
    assert!(
        z_max > 1e-4 * worst_z.max(1e-20) && z_max > 1e-12,
        "{what}: the gear halves move"
    );
    assert!(
        worst_fz <= 1e-9 * f_st,
        "{what}: net axial force {worst_fz:e} N"
    );
    if p.initial_state == InitialState::Rest {
        assert!(changes > 0, "{what}: the run from rest should lose contact");
    }
}

#[test]
fn papers_case_is_symmetric() {
    check(Params::default(), 0.04, "paper");
}

#[test]
fn time_phase_is_symmetric() {
    check(
        Params {
            mesh_phase: MeshPhase::Time,
            ..Params::default()
        },
        0.02,
        "time phase",
    );
}

#[test]
fn impacts_are_symmetric() {
    check(
        Params {
            initial_state: InitialState::Rest,
            ..Params::default()
        },
        0.02,
        "rest",
    );
}

#[test]
fn stagger_breaks_the_symmetry() {
    // Half-pitch stagger (phi_k,r = pi) is not symmetric: the forces differ.
    let p = Params {
        phi_k_r: std::f64::consts::PI,
        ..Params::default()
    };
    let mut sim = Simulation::new(p, SolverOptions::default(), Torques::default(), 0.0).unwrap();
    sim.advance_to(0.0041).unwrap(); // not at a whole number of half mesh periods
    let o = sim.outputs();
    assert!((o.mesh[0].force - o.mesh[1].force).abs() > 1.0);
    assert!((o.mesh[0].stiffness - o.mesh[1].stiffness).abs() > 1e6);
}

#[test]
fn iso6336_is_symmetric() {
    check(crate::iso6336(Params::default()), 0.04, "iso6336");
    check(
        crate::iso6336(Params {
            mesh_phase: MeshPhase::Time,
            initial_state: InitialState::Rest,
            ..Params::default()
        }),
        0.02,
        "iso6336 from rest, time phase",
    );
}
