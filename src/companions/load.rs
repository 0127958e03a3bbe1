//! DrivetrainLoad.fmu: `LoadUnit` with the gear speed in, the shaft torque out.

use crate::drivetrain::{LoadParams, LoadSystem, LoadUnit, Shaft};
use crate::fmi::companion::CompanionModel;

/// The generated table of companions/load/variables.toml.
pub mod table {
    include!(concat!(env!("OUT_DIR"), "/companion_load.rs"));
}
use table::*;

pub struct LoadFmu {
    unit: LoadUnit,
}

impl CompanionModel for LoadFmu {
    const VARIABLES: &'static [crate::fmi::companion::Variable] = VARIABLES;
    const GUID: &'static str = GUID;
    const MODEL_NAME: &'static str = MODEL_NAME;

    fn start(v: &[f64], t0: f64) -> Result<Self, String> {
        let params = LoadParams {
            shaft: Shaft {
                stiffness: v[K_L],
                damping: v[C_L],
            },
            inertia: v[J_L],
            drag_torque: v[T_DRAG],
            drag_quadratic: v[C_DRAG],
            step_time: v[LOAD_STEP_TIME],
            step_torque: v[LOAD_STEP_TAU],
            initial_speed: v[W_START],
        };
        let rtol = v[SOLVER_RTOL];
        if !(rtol > 0.0 && rtol <= 0.1) {
            return Err(format!(
                "parameter solver.rtol: must be in (0, 0.1], got {rtol}"
            ));
        }
        let mut unit = LoadUnit::new(params, rtol, t0)?;
        unit.set_gear_speed(params.initial_speed);
        Ok(LoadFmu { unit })
    }

    fn set_inputs(&mut self, v: &[f64]) {
        self.unit.set_gear_speed(v[GEAR_W]);
    }

    fn advance_to(&mut self, t: f64) -> Result<(), String> {
        self.unit.advance_to(t).map_err(|e| e.to_string())
    }

    fn outputs(&self, v: &mut [f64]) {
        let y = self.unit.state();
        let s = &self.unit.system;
        v[TIME] = self.unit.time();
        // The torque at the speed the input holds now (the damper feeds it through).
        v[SHAFT_TAU] = LoadSystem::shaft_torque(&s.params, &y, v[GEAR_W]);
        v[LOAD_W] = y[1];
        v[DRAG_TAU] = LoadSystem::drag(&s.params, y[1], s.stepped);
        v[SHAFT_TWIST] = y[0];
    }
}
