//! The values of one state, each in the slot the generated table gives it: computed at
//! the first read after a change (the outputs with one evaluation of the model), then
//! every read of any number of variables copies from here.
//!
//! Three parts, filled and forgotten separately: the parameters (change only when one is
//! set), the inputs (change with a set, a step or derivatives) and what needs the
//! simulation: outputs and calculated parameters (change with every step, and a failing
//! simulation build must not hide the parameters).

use super::table::{Part, N_BOOLEAN, N_INTEGER, N_REAL};
use super::values;
use crate::model::{Geometry, Outputs, Torques, N_STATES};

#[derive(Clone)]
pub struct Cache {
    /// Filled parts, indexed by `Part`.
    filled: [bool; 3],
    pub real: [f64; N_REAL],
    pub integer: [i32; N_INTEGER],
    pub boolean: [bool; N_BOOLEAN],
}

impl Default for Cache {
    /// Nothing computed yet.
    fn default() -> Cache {
        Cache {
            filled: [false; 3],
            real: [0.0; N_REAL],
            integer: [0; N_INTEGER],
            boolean: [false; N_BOOLEAN],
        }
    }
}

impl Cache {
    pub fn has(&self, part: Part) -> bool {
        self.filled[part as usize]
    }

    /// The inputs, outputs and calculated parameters are stale.
    pub fn forget_simulation(&mut self) {
        self.filled[Part::Inputs as usize] = false;
        self.filled[Part::Simulation as usize] = false;
    }

    pub fn fill_parameters(&mut self, setup: &values::Setup) {
        values::fill_parameters(self, setup);
        self.filled[Part::Parameters as usize] = true;
    }

    pub fn fill_inputs(&mut self, torques: &Torques) {
        values::fill_inputs(self, torques);
        self.filled[Part::Inputs as usize] = true;
    }

    /// The outputs, the states `x` and their derivatives `dx` now; `static_force`: F_st at
    /// the motor torque of the initialization.
    pub fn fill_simulation(
        &mut self,
        outputs: &Outputs,
        x: &[f64; N_STATES],
        dx: &[f64; N_STATES],
        geometry: &Geometry,
        static_force: f64,
    ) {
        values::fill_simulation(self, outputs, x, dx, geometry, static_force);
        self.filled[Part::Simulation as usize] = true;
    }
}
