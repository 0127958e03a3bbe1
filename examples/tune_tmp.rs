use double_helical_gear::model::{GearModel, GearSystem, Params, TorqueRamp, Torques};
use double_helical_gear::solver::{Controller, Integrator, Settings};
fn run(c: Controller, rtol: f64, t_end: f64) -> ([f64; 24], u64, u64, u64, f64) {
    let model = GearModel::new(Params::default()).unwrap();
    let sys = GearSystem {
        model: &model,
        inputs: TorqueRamp::constant(Torques::default()),
    };
    let y0 = model.initial_state(Torques::default()).unwrap();
    let s = Settings {
        rtol,
        scale: model.state_scales(),
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    let mut ode = Integrator::new(s, 0.0, y0).unwrap().with_controller(c);
    let n = (t_end / 1e-3).round() as usize;
    let mut sumsq = 0.0;
    for k in 1..=n {
        ode.advance_to(&sys, k as f64 * 1e-3, &mut |_, _| {})
            .unwrap();
        let f = model.outputs(ode.time(), ode.y(), Torques::default()).mesh[0].force;
        sumsq += f * f;
    }
    let st = ode.stats();
    (
        *ode.y(),
        st.rhs_evals,
        st.rejected,
        st.steps,
        (sumsq / n as f64).sqrt(),
    )
}
fn main() {
    let t_end = 0.1;
    let model = GearModel::new(Params::default()).unwrap();
    let scale = model.state_scales();
    let (yref, _, _, _, fref) = run(Controller::default(), 1e-11, t_end);
    let periods = t_end * 2500.0;
    for rtol in [1e-6] {
        for safety in [0.8, 0.85, 0.9, 0.95] {
            for beta in [0.06, 0.08, 0.1] {
                for shrink in [0.2] {
                    let c = Controller {
                        safety,
                        beta,
                        shrink_limit: shrink,
                        grow_limit: 10.0,
                    };
                    let (y, rhs, rej, steps, f) = run(c, rtol, t_end);
                    let err = y
                        .iter()
                        .zip(&yref)
                        .zip(&scale)
                        .map(|((a, b), s)| ((a - b) / s).abs())
                        .fold(0.0, f64::max);
                    println!("rtol {rtol:e} safety {safety} beta {beta} shrink {shrink}: rhs/period {:.1} rejected {:.3} err {:.2e} rms force rel err {:.2e}", rhs as f64 / periods, rej as f64 / steps as f64, err, (f - fref).abs() / fref);
                }
            }
        }
    }
}
