//! Continuation of a running simulation under new parameters: the step from one point of
//! a parameter sweep to the next, so that the next point starts on the attractor the
//! previous one reached (which is what makes jumps and hysteresis visible).

use super::{fingerprint, SimError, Simulation, Stepper, H_MIN_PER_NATURAL_TIME};
use crate::model::{GearModel, MeshPhase, TorqueRamp, GEAR, N_DOF, N_STATES, PINION, ROTATION};
use crate::solver::{Integrator, Settings, SolverState};

impl Simulation {
    /// A simulation that continues this one at the same time, with the same torques and
    /// solver options, under `params` (validated; on error nothing is built). Under
    /// `meshPhase = time` with a new mesh frequency the time is instead t w_h,old /
    /// w_h,new, where the excitation has the phase it had (docs/sweeps.md).
    ///
    /// Every displacement and every vibratory velocity is kept; only the rigid rolling
    /// changes: the pinion halves' angular velocities shift by the change of nominal speed
    /// dOmega, the gear halves' by the change of the gear's rolling speed Omega r_b / R_b
    /// (dOmega r_b / R_b when the geometry is unchanged). The integrator keeps its natural
    /// step size, controller memory and counters, so a sweep's statistics add up.
    pub fn continue_at(&self, params: crate::model::Params) -> Result<Simulation, SimError> {
        let params_hash = fingerprint(&params);
        let model =
            GearModel::loaded(params, Some(self.torques().motor)).map_err(SimError::Param)?;
        let old_geometry = self.model.geometry();
        let old_speed = self.model.params().speed;
        let new_speed = model.params().speed;
        let pinion_shift = new_speed - old_speed;
        let gear_shift = new_speed * model.geometry().ratio() - old_speed * old_geometry.ratio();

        // The state at the simulation's time, also when the integrator stepped ahead.
        let mut y: [f64; N_STATES] = self.state();
        for half in 0..2 {
            y[N_DOF + PINION[half] + ROTATION] += pinion_shift;
            y[N_DOF + GEAR[half] + ROTATION] += gear_shift;
        }

        let old = self.integrator.settings();
        let settings = Settings {
            rtol: old.rtol,
            scale: model.error_scales(self.torques()),
            h_max: old.h_max,
            h_min: H_MIN_PER_NATURAL_TIME / model.geometry().w_n,
            max_steps_per_call: old.max_steps_per_call,
        };
        // Under the time phase the excitation's phase w_h t carries on across the speed
        // step (a rig's speed changes, its mesh phase does not jump): the clock moves to
        // t w_h,old / w_h,new, and a torque ramp restarts there from its present value.
        let (t, inputs) = if self.model.params().mesh_phase == MeshPhase::Time
            && model.params().mesh_phase == MeshPhase::Time
            && model.geometry().w_h != old_geometry.w_h
        {
            let t = self.time() * old_geometry.w_h / model.geometry().w_h;
            let inputs = TorqueRamp {
                t0: t,
                start: self.inputs.at(self.time()),
                rate: self.inputs.rate,
            };
            (t, inputs)
        } else {
            (self.time(), self.inputs)
        };
        let integrator = match &self.integrator {
            Stepper::Dopri5(previous) => {
                let mut integrator = Integrator::new(settings, t, y)
                    .map_err(|e| SimError::Initial(e.to_string()))?;
                let previous = previous.state();
                integrator
                    .set_state(&SolverState {
                        t,
                        y,
                        // The right-hand side changed with the parameters and the velocities.
                        dydt: None,
                        h: previous.h,
                        err_prev: previous.err_prev,
                        // The contact thresholds may have moved (b_n): evaluated afresh.
                        event_signs: None,
                        events_here: 0,
                        stats: previous.stats,
                    })
                    .map_err(|e| SimError::Initial(e.to_string()))?;
                Stepper::Dopri5(integrator)
            }
            Stepper::Exponential(previous) => {
                // A new linear part and modal form; the controller and counters carry on.
                let modes = model.modes_of(t, &y);
                let mut next = Stepper::new(
                    self.integrator.method(),
                    &model,
                    settings,
                    t,
                    y,
                    modes,
                    inputs,
                )?;
                if let Stepper::Exponential(method) = &mut next {
                    method.carry_controller(previous);
                }
                next
            }
        };
        // The thresholds and the rates moved: the modes of the state under the new model.
        let modes = model.modes_of(t, &y);
        let spur = model.spur_lines_of(t, &y);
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
