//! The declared dependencies of the Model Exchange derivatives on the time (docs/fmi.md,
//! "Dependencies"), against the model's right-hand side.

use crate::fmu_model_exchange::{structure, NX};
use crate::fmu_support::*;
use double_helical_gear::model::{ContactMode, GearModel, MeshPhase, Params, Torques, N_STATES};

/// The time enters the rates' derivatives (the mesh phase of `meshPhase = time`, the
/// transmission error): every derivative that changes with the time alone declares it,
/// and the 12 that change are exactly the rates.
#[test]
fn derivatives_that_take_the_time_declare_it() {
    let import = import();
    let (_, deps) = structure(&import);
    let params = Params {
        e_a_l: 5e-6,
        e_a_r: 4e-6,
        mesh_phase: MeshPhase::Time,
        ..Params::default()
    };
    let model = GearModel::new(params).unwrap();
    let torques = Torques::default();
    let x = model.initial_state(torques).unwrap();
    let rhs = |t: f64| {
        let mut dx = [0.0; N_STATES];
        model.rhs_in([ContactMode::Drive; 2], t, &x, torques, &mut dx);
        dx
    };
    let (before, after) = (rhs(1e-4), rhs(1.37e-4));
    let changed: Vec<usize> = (0..NX)
        .filter(|&k| before[k].to_bits() != after[k].to_bits())
        .collect();
    let declared: Vec<usize> = (0..NX)
        .filter(|&k| deps[k].1.iter().any(|n| n == "time"))
        .collect();
    assert_eq!(declared, (12..NX).collect::<Vec<_>>());
    for k in &changed {
        assert!(declared.contains(k), "der {k} changes with the time");
    }
    assert!(changed.len() >= 8, "only {changed:?} change with the time");
}
