//! The sweep engine of `examples/sweep` against single runs of the same points, written
//! here independently of it: same windows, same samples, statistics computed afresh.

use crate::engine::{self, Direction, Plan};
use crate::parameters;
use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverMethod, SolverOptions};
use std::f64::consts::PI;

const PLAN: Plan = Plan {
    settle_periods: 150,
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

/// RMS force, max force, dynamic factor, contact-loss and back-side fractions of the left
/// helix, from a run started at equilibrium and sampled as the plan says.
fn single_run(speed_rpm: f64, settle_periods: usize) -> [f64; 5] {
    let speed = speed_rpm * PI / 30.0;
    let params = Params {
        speed,
        ..Params::default()
    };
    let mut sim =
        Simulation::new(params, PLAN.options, Torques::default(), 0.0).expect("point builds");
    let period = 2.0 * PI / (30.0 * speed);
    sim.advance_to(settle_periods as f64 * period)
        .expect("settles");
    let t0 = sim.time();
    let samples = PLAN.record_periods * PLAN.samples_per_period;
    let (mut squares, mut max, mut separated, mut back) = (0.0, f64::MIN, 0, 0);
    for n in 1..=samples {
        sim.advance_to(t0 + n as f64 * period / PLAN.samples_per_period as f64)
            .expect("records");
        let mesh = sim.outputs().mesh[0];
        squares += mesh.force * mesh.force;
        max = f64::max(max, mesh.force);
        separated += usize::from(mesh.contact == 0);
        back += usize::from(mesh.contact == -1);
    }
    let n = samples as f64;
    let static_force = sim.outputs().mesh[0].static_force;
    [
        (squares / n).sqrt(),
        max,
        max / static_force,
        separated as f64 / n,
        back as f64 / n,
    ]
}

fn left(point: &engine::Point) -> [f64; 5] {
    let s = point.statistics[0];
    [
        s.rms_force,
        s.max_force,
        s.dynamic_factor,
        s.contact_loss_fraction,
        s.back_side_fraction,
    ]
}

fn sweep(speeds: &[f64], direction: Direction) -> Vec<engine::Point> {
    let segments = engine::segments(speeds.len(), &[direction], 1);
    engine::run(
        &parameters::Case::default(),
        "speed",
        speeds,
        &segments,
        &PLAN,
        &|| {},
    )
    .expect("sweep runs")
}

#[test]
fn independent_points_equal_single_runs() {
    let speeds = [4000.0, 5000.0, 6700.0];
    let points = sweep(&speeds, Direction::Independent);
    assert_eq!(points.len(), 3);
    for (point, &speed) in points.iter().zip(&speeds) {
        assert_eq!(point.value, speed);
        assert_eq!(point.poincare.len(), PLAN.record_periods);
        let expected = single_run(speed, PLAN.first_settle_periods);
        // The same calls on the same model: the same numbers to round-off.
        for (k, (got, want)) in left(point).iter().zip(expected).enumerate() {
            assert!(
                (got - want).abs() <= 1e-12 * want.abs(),
                "{speed} rpm, statistic {k}: sweep {got}, single run {want}"
            );
        }
    }
    // The physics the figures show: at 4000 rpm the teeth stay in contact and the mesh
    // force swings about the static force; at 6700 rpm (w_h / w_n = 0.97, the primary
    // resonance) the teeth separate for part of every period.
    let static_force = 300.0 / 2.0 / (42.861e-3 * 10f64.to_radians().cos());
    let low = points[0].statistics[0];
    assert_eq!(low.contact_loss_fraction, 0.0);
    assert!((low.rms_force / static_force - 1.0).abs() < 0.2, "{low:?}");
    let resonant = points[2].statistics[0];
    assert!(resonant.contact_loss_fraction > 0.05, "{resonant:?}");
    assert!(resonant.dynamic_factor > 2.0, "{resonant:?}");
}

#[test]
fn continued_points_reach_the_single_run_attractor() {
    // Below the resonances the response is a unique periodic orbit, so a point reached
    // by continuation must show the statistics of a fresh run at the same speed.
    let speeds = [3600.0, 3800.0, 4000.0];
    let points = sweep(&speeds, Direction::Up);
    let last = points.last().expect("three points");
    assert_eq!(last.value, 4000.0);
    let fresh = single_run(4000.0, PLAN.first_settle_periods);
    for (k, (got, want)) in left(last).iter().zip(fresh).take(3).enumerate() {
        assert!(
            (got - want).abs() <= 1e-4 * want.abs(),
            "statistic {k}: continued {got}, fresh {want}"
        );
    }
    // The down sweep visits the same points in the opposite order.
    let down = sweep(&speeds, Direction::Down);
    let order: Vec<f64> = down.iter().map(|p| p.value).collect();
    assert_eq!(order, [4000.0, 3800.0, 3600.0]);
}

#[test]
fn segments_cover_the_grid_once_per_direction() {
    let grid = engine::grid(3000.0, 9000.0, 7);
    assert_eq!(
        grid,
        [3000.0, 4000.0, 5000.0, 6000.0, 7000.0, 8000.0, 9000.0]
    );
    let segments = engine::segments(7, &[Direction::Up, Direction::Down], 3);
    assert_eq!(segments.len(), 6);
    for direction in [Direction::Up, Direction::Down] {
        let mut seen: Vec<usize> = segments
            .iter()
            .filter(|s| s.direction == direction)
            .flat_map(|s| s.points.clone())
            .collect();
        if direction == Direction::Down {
            assert_eq!(seen[0], 6, "a down sweep starts at the top");
        }
        seen.sort();
        assert_eq!(seen, (0..7).collect::<Vec<_>>());
    }
}

#[test]
fn parameters_by_fmi_name() {
    let case = parameters::Case::default();
    let wider = parameters::set_number(&case, "B", 80e-3).expect("B");
    assert_eq!(wider.params.face_width, 80e-3);
    let stiffer = parameters::set(&case, "K_mn", "7e8").expect("K_mn");
    assert_eq!(stiffer.params.k_mn, 7e8);
    let staggered = parameters::set(&case, "phi_k_r", "3.141592653589793").expect("phi_k_r");
    assert_eq!(staggered.params.phi_k_r, PI);
    let timed = parameters::set(&case, "meshPhase", "time").expect("meshPhase");
    assert_eq!(
        timed.params.mesh_phase,
        double_helical_gear::model::MeshPhase::Time
    );
    let fast = parameters::set_number(&case, "speed", 6000.0).expect("speed");
    assert!((fast.params.speed - 6000.0 * PI / 30.0).abs() < 1e-12);
    let loaded = parameters::set_number(&case, "T_p", 400.0).expect("T_p");
    assert_eq!(loaded.torques.motor, 400.0);
    assert!(
        (loaded.torques.load - 1200.0).abs() < 1e-9,
        "{:?}",
        loaded.torques
    );
    let unknown = parameters::set_number(&case, "K_mx", 1.0).unwrap_err();
    assert!(unknown.contains("unknown parameter K_mx"), "{unknown}");
    assert!(parameters::set_number(&case, "z_p", 30.5).is_err());
}

/// The sweep sets the friction of docs/model.md section 12 by its FMI names: the law by
/// its item's name and the coefficient as a number.
#[test]
fn the_sweep_sets_the_friction_by_its_fmi_names() {
    use double_helical_gear::model::FrictionLaw;
    let case = parameters::set(&parameters::Case::default(), "frictionLaw", "constant").unwrap();
    let case = parameters::set(&case, "mu", "0.03").unwrap();
    let case = parameters::set(&case, "oilViscosity", "0.05").unwrap();
    assert_eq!(case.params.friction_law, FrictionLaw::Constant);
    assert_eq!(case.params.mu, 0.03);
    assert_eq!(case.params.oil_viscosity, 0.05);
    assert!(parameters::set(&case, "frictionLaw", "sticky").is_err());
}
