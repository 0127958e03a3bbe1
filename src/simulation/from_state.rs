//! A simulation that starts from a given state instead of the model's initial state
//! (docs/model.md section 5): for the periodic orbits (docs/orbits.md), whose initial
//! states come from a shooting method and are checked by simulating them afresh.

use super::{fingerprint, SimError, Simulation, Stepper, H_MIN_PER_NATURAL_TIME};
use crate::model::{GearModel, Params, TorqueRamp, Torques, N_STATES};
use crate::solver::Settings;

impl Simulation {
    /// As `new`, but from the state `y0` at `t_start`, in the contact modes it lies in.
    pub fn from_state(
        params: Params,
        options: super::SolverOptions,
        torques: Torques,
        t_start: f64,
        y0: [f64; N_STATES],
    ) -> Result<Self, SimError> {
        options.validate()?;
        super::check_torques(torques, super::TORQUE_NAMES)?;
        let params_hash = fingerprint(&params);
        let model = GearModel::loaded(params, Some(torques.motor)).map_err(SimError::Param)?;
        let settings = Settings {
            rtol: options.rtol,
            scale: model.error_scales(torques),
            h_max: options.h_max,
            h_min: H_MIN_PER_NATURAL_TIME / model.geometry().w_n,
            max_steps_per_call: options.max_steps_per_call,
        };
        let modes = model.modes_of(t_start, &y0);
        let spur = model.spur_lines_of(t_start, &y0);
        let inputs = TorqueRamp {
            t0: t_start,
            ..TorqueRamp::constant(torques)
        };
        let integrator =
            Stepper::new(options.method, &model, settings, t_start, y0, modes, inputs)?;
        Ok(Simulation {
            model,
            integrator,
            inputs,
            modes,
            spur,
            last_work: None,
            params_hash,
        })
    }
}
