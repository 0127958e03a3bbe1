//! The values of one state, each in the slot the generated table gives it: computed at
//! the first read after a change (the outputs with one evaluation of the model), then
//! every read of any number of variables copies from here.
//!
//! Four parts, filled and forgotten separately: the parameters (change only when one is
//! set), the inputs (change with a set, a step or derivatives), what needs the
//! simulation: outputs, calculated parameters and the time (change with every step, and a
//! failing simulation build must not hide the parameters), and the Model Exchange states,
//! their derivatives and the event indicators (a right-hand side and a switching-function
//! evaluation no output read should pay for).

use super::model_exchange::N_INDICATORS;
use super::table::{part_bit, Part, N_BOOLEAN, N_INTEGER, N_REAL};
use super::values;
use crate::model::{Geometry, Outputs, Torques, N_STATES};

// The Reals in a power of two of slots, so that a slot read masks instead of checking
// bounds: the getters' loop reads every output at every step.
const REAL_CAPACITY: usize = N_REAL.next_power_of_two();

#[derive(Clone)]
pub struct Cache {
    /// The filled parts, as `table::part_bit`s.
    filled: u32,
    pub real: [f64; REAL_CAPACITY],
    pub integer: [i32; N_INTEGER],
    pub boolean: [bool; N_BOOLEAN],
}

impl Default for Cache {
    /// Nothing computed yet.
    fn default() -> Cache {
        Cache {
            filled: 0,
            real: [0.0; REAL_CAPACITY],
            integer: [0; N_INTEGER],
            boolean: [false; N_BOOLEAN],
        }
    }
}

impl Cache {
    #[inline(always)]
    pub fn real_at(&self, slot: usize) -> f64 {
        self.real[slot % REAL_CAPACITY]
    }

    #[inline(always)]
    pub fn integer_at(&self, slot: usize) -> i32 {
        self.integer[slot]
    }

    #[inline(always)]
    pub fn boolean_at(&self, slot: usize) -> bool {
        self.boolean[slot]
    }

    pub fn has(&self, part: Part) -> bool {
        self.filled & part_bit(part) != 0
    }

    /// Whether every part of `parts` (part bits) is filled.
    #[inline(always)]
    pub fn has_all(&self, parts: u32) -> bool {
        parts & !self.filled == 0
    }

    /// The inputs, outputs and calculated parameters are stale.
    pub fn forget_simulation(&mut self) {
        self.filled &= part_bit(Part::Parameters);
    }

    pub fn fill_parameters(&mut self, setup: &values::Setup) {
        values::fill_parameters(self, setup);
        self.filled |= part_bit(Part::Parameters);
    }

    pub fn fill_inputs(&mut self, torques: &Torques) {
        values::fill_inputs(self, torques);
        self.filled |= part_bit(Part::Inputs);
    }

    /// The outputs now; `static_force`: F_st at the motor torque of the initialization.
    pub fn fill_simulation(&mut self, outputs: &Outputs, geometry: &Geometry, static_force: f64) {
        values::fill_simulation(self, outputs, geometry, static_force);
        self.filled |= part_bit(Part::Simulation);
    }

    /// The states `x`, their derivatives `dx` and the event indicators `g` now.
    pub fn fill_locals(
        &mut self,
        x: &[f64; N_STATES],
        dx: &[f64; N_STATES],
        g: &[f64; N_INDICATORS],
    ) {
        values::fill_locals(self, x, dx, g);
        self.filled |= part_bit(Part::Locals);
    }
}
