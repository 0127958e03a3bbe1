//! The operating map of `examples/operating_map` against single runs of its points,
//! written here independently of it: each point's case built from its speed and torque
//! level (the load balancing the motor), the same windows, both helices' statistics
//! computed afresh (docs/sweeps.md, "The operating map").

use crate::engine::Plan;
use crate::map;
use crate::parameters::Case;
use double_helical_gear::model::{ContactLaw, Geometry, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverMethod, SolverOptions};
use std::f64::consts::PI;

const PLAN: Plan = Plan {
    settle_periods: 0,
    first_settle_periods: 300,
    record_periods: 30,
    samples_per_period: 16,
    options: SolverOptions {
        method: SolverMethod::Dopri5,
        rtol: 1e-7,
        h_max: 0.0,
        max_steps_per_call: 0,
    },
};

/// The documented map's case: `noTension`, a 2 um transmission error on both helices.
fn params(speed_rpm: f64) -> Params {
    Params {
        speed: speed_rpm * PI / 30.0,
        contact_law: ContactLaw::NoTension,
        e_a_l: 2e-6,
        e_a_r: 2e-6,
        ..Params::default()
    }
}

/// [K_v, fraction separated], each the larger helix's, of a run from the equilibrium.
fn single_run(speed_rpm: f64, torque_fraction: f64) -> [f64; 2] {
    let params = params(speed_rpm);
    let geometry = Geometry::new(&params);
    let motor = torque_fraction * 300.0;
    let torques = Torques {
        motor,
        // T_g = T_p R_b / r_b, the balance the sweep's `T_p` sets.
        load: motor / (geometry.rb_pinion / geometry.rb_gear),
    };
    let period = 2.0 * PI / (30.0 * params.speed);
    let mut sim = Simulation::new(params, PLAN.options, torques, 0.0).expect("point builds");
    sim.advance_to(PLAN.first_settle_periods as f64 * period)
        .expect("settles");
    let t0 = sim.time();
    let samples = PLAN.record_periods * PLAN.samples_per_period;
    let (mut max, mut separated) = ([f64::MIN; 2], [0usize; 2]);
    for n in 1..=samples {
        sim.advance_to(t0 + n as f64 * period / PLAN.samples_per_period as f64)
            .expect("records");
        for (i, mesh) in sim.outputs().mesh.iter().enumerate() {
            max[i] = max[i].max(mesh.force);
            separated[i] += usize::from(mesh.contact == 0);
        }
    }
    let out = sim.outputs();
    let kv = [0, 1].map(|i| max[i] / out.mesh[i].static_force);
    [
        kv[0].max(kv[1]),
        separated[0].max(separated[1]) as f64 / samples as f64,
    ]
}

#[test]
fn map_points_equal_single_runs_at_their_speed_and_torque() {
    let base = Case {
        params: params(3000.0),
        torques: Torques::default(),
    };
    let speeds = [5000.0, 7000.0];
    let fractions = [0.4, 1.2];
    let points = map::run(&base, 300.0, &speeds, &fractions, &PLAN, &|| {}).expect("map runs");
    assert_eq!(points.len(), 4);
    // Torque level by torque level, the speeds ascending within each.
    let cells: Vec<(usize, usize)> = points
        .iter()
        .map(|m| (m.torque_level, m.speed_point))
        .collect();
    assert_eq!(cells, [(0, 0), (0, 1), (1, 0), (1, 1)]);
    for m in &points {
        let (speed, fraction) = (speeds[m.speed_point], fractions[m.torque_level]);
        assert_eq!(m.point.value, speed);
        assert_eq!(
            (m.torque_fraction, m.motor_torque),
            (fraction, fraction * 300.0)
        );
        let [kv, separated] = single_run(speed, fraction);
        assert!(
            (m.kv_max() - kv).abs() <= 1e-12 * kv,
            "{speed} rpm, {fraction}: map K_v {}, single run {kv}",
            m.kv_max()
        );
        assert_eq!(m.separated_fraction(), separated, "{speed} rpm, {fraction}");
    }
    // What the map shows: at 0.4 of the paper's torque the 2 um error separates the teeth
    // near the primary resonance (7000 rpm), at 1.2 nowhere; K_v is higher at the light
    // load at both speeds. Measured: separated 0.375 at 0.4 and 7000 rpm (0.25 at
    // 5000 rpm); K_v 2.12 and 2.27 at 0.4, 1.20 and 1.45 at 1.2.
    let at = |level: usize, point: usize| &points[level * 2 + point];
    assert!(at(0, 1).separated_fraction() > 0.1, "{:?}", at(0, 1));
    assert_eq!(at(1, 0).separated_fraction(), 0.0);
    assert_eq!(at(1, 1).separated_fraction(), 0.0);
    for point in 0..2 {
        assert!(at(0, point).kv_max() > at(1, point).kv_max() + 0.3);
    }
}
