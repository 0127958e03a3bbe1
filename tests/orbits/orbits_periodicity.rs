//! Periodicity (docs/orbits.md section 9): every orbit of the example's default diagram
//! returns to its state after its period, simulated afresh with `Simulation`.

use crate::support::*;
use double_helical_gear::model::{GearModel, Params, Torques, N_STATES};
use double_helical_gear::orbits::SPEED_UNIT;
use double_helical_gear::simulation::{Simulation, SolverOptions};

/// Every point of every branch of the paper's case from 3000 to 9000 rpm (the rows of
/// the example's `branches.csv`: its speed, its period and its x0, the vibration state
/// at t = 0, as the CSV's text writes them and read back), started from x0 plus the
/// rigid rolling at its speed and simulated afresh
/// with `Simulation` (rtol 1e-12) over `period` mesh periods: y(kT) minus the rigid
/// rolling at kT equals x0 to 1e-8 in the state scales (b_n for a displacement, b_n w_n
/// for a velocity), stable and unstable orbits alike, with and without contact loss
/// (measured: 225 rows, 64 unstable, 131 with contact loss, largest gap 1.6e-9 at 4709.81 rpm).
#[test]
fn every_row_returns_after_its_period() {
    let (c, branches) = paper_diagram();
    let options = SolverOptions {
        rtol: 1e-12,
        ..SolverOptions::default()
    };
    let (mut rows, mut unstable, mut impacting, mut worst) = (0, 0, 0, (0.0f64, 0.0));
    for branch in branches {
        for p in &branch.points {
            // The row as `branches.csv` writes it: the speed in rpm to 6 decimals, x0 to
            // 13 significant digits (examples/orbits/output.rs), read back.
            let rpm: f64 = format!("{:.6}", p.speed / SPEED_UNIT * 1000.0)
                .parse()
                .unwrap();
            let speed = rpm * RPM;
            let params = Params {
                speed,
                ..c.base.clone()
            };
            let torques = Torques {
                motor: c.torques.motor * p.level,
                load: c.torques.load * p.level,
            };
            let model = GearModel::loaded(params.clone(), Some(torques.motor)).unwrap();
            let scale = model.state_scales();
            let x0 = p
                .orbit
                .vibration
                .map(|x| format!("{x:.12e}").parse::<f64>().unwrap());
            let r0 = c.coordinates.rigid_rolling(speed, 0.0);
            let start: [f64; N_STATES] = std::array::from_fn(|k| x0[k] + r0[k]);
            let mut sim = Simulation::from_state(params, options, torques, 0.0, start).unwrap();
            let t = branch.period as f64 * 2.0 * std::f64::consts::PI / sim.geometry().w_h;
            let events = sim.advance_to(t).unwrap();
            let end = sim.state();
            let r1 = c.coordinates.rigid_rolling(speed, t);
            let gap = (0..N_STATES)
                .map(|k| ((end[k] - r1[k]) - x0[k]).abs() / scale[k])
                .fold(0.0, f64::max);
            assert!(
                gap < 1e-8,
                "{:.3} rpm, period {}: {gap:e}",
                p.speed / RPM,
                branch.period
            );
            rows += 1;
            unstable += usize::from(p.orbit.mu_max() > 1.0);
            impacting += usize::from(!events.is_empty());
            if gap > worst.0 {
                worst = (gap, p.speed / RPM);
            }
        }
    }
    println!(
        "{rows} rows ({unstable} unstable, {impacting} with contact loss): largest gap {:.2e} at {:.2} rpm",
        worst.0, worst.1
    );
    assert!(
        rows > 100 && unstable > 10 && impacting > 10,
        "{rows} {unstable} {impacting}"
    );
}
