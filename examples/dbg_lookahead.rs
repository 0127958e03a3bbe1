use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
fn main() {
    let mut s = Simulation::new(
        Params::default(),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .unwrap();
    for k in 1..=30 {
        let t = k as f64 * 1e-6;
        s.advance_to(t).unwrap();
        if k % 3 == 0 {
            println!(
                "{k} time {} steps {} h {:e}",
                s.time(),
                s.stats().steps,
                s.step_size()
            );
        }
    }
}
