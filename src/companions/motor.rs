//! DrivetrainMotor.fmu: `MotorUnit` with the pinion speed in, the shaft torque out.

use crate::drivetrain::{MotorParams, MotorSystem, MotorUnit, Shaft};
use crate::fmi::companion::CompanionModel;

/// The generated table of companions/motor/variables.toml.
pub mod table {
    include!(concat!(env!("OUT_DIR"), "/companion_motor.rs"));
}
use table::*;

pub struct MotorFmu {
    unit: MotorUnit,
}

impl CompanionModel for MotorFmu {
    const VARIABLES: &'static [crate::fmi::companion::Variable] = VARIABLES;
    const GUID: &'static str = GUID;
    const MODEL_NAME: &'static str = MODEL_NAME;

    fn start(v: &[f64], t0: f64) -> Result<Self, String> {
        let params = MotorParams {
            inertia: v[J_M],
            stall_torque: v[T_STALL],
            no_load_speed: v[W_NO_LOAD],
            shaft: Shaft {
                stiffness: v[K_M],
                damping: v[C_M],
            },
            initial_speed: v[W_START],
        };
        let rtol = v[SOLVER_RTOL];
        if !(rtol > 0.0 && rtol <= 0.1) {
            return Err(format!(
                "parameter solver.rtol: must be in (0, 0.1], got {rtol}"
            ));
        }
        let mut unit = MotorUnit::new(params, rtol, t0)?;
        // The shaft's far end starts at the rotor speed, whatever the input's start.
        unit.set_pinion_speed(params.initial_speed);
        Ok(MotorFmu { unit })
    }

    fn set_inputs(&mut self, v: &[f64]) {
        self.unit.set_pinion_speed(v[PINION_W]);
    }

    fn advance_to(&mut self, t: f64) -> Result<(), String> {
        self.unit.advance_to(t).map_err(|e| e.to_string())
    }

    fn outputs(&self, v: &mut [f64]) {
        let y = self.unit.state();
        v[TIME] = self.unit.time();
        // The torque at the speed the input holds now, which a master may have set since
        // the step: the shaft's damper feeds it through (docs/fmi.md, "Dependencies").
        v[SHAFT_TAU] = MotorSystem::shaft_torque(&self.unit.system.params, &y, v[PINION_W]);
        v[ROTOR_W] = y[1];
        v[ROTOR_TAU] = self.unit.system.params.characteristic(y[1]);
        v[SHAFT_TWIST] = y[0];
    }
}
