//! The saltation matrix of a contact switch (docs/orbits.md, "Saltation"): how a
//! perturbation of the state before a switch maps to one after it, when the switching
//! time moves with the perturbation and the vector field jumps there,
//!
//! ```text
//! S = I + (f+ - f-) grad(g)^T / (grad(g) . f- + dg/dt)
//! ```

use super::variational::Crossing;
use crate::model::mesh::SWITCHES_PER_HELIX;
use crate::model::{ContactMode, ContactModes, GearModel, Torques, N_STATES};
use nalgebra::{SMatrix, SVector};

pub type Matrix = SMatrix<f64, N_STATES, N_STATES>;
pub type Vector = SVector<f64, N_STATES>;

/// One helix's change of contact mode at a located switch, with its saltation matrix.
#[derive(Clone, Debug)]
pub struct Switch {
    pub time: f64,
    /// 0 left, 1 right.
    pub helix: usize,
    /// The switching function that crossed (`model::SWITCH_*` of the helix, and its
    /// index among the model's six).
    pub function: usize,
    pub from: ContactMode,
    pub to: ContactMode,
    /// dg/dt along the flow before and after the switch (the old and the new vector
    /// field): the denominator of S is the first, and det S = after / before.
    pub rate_before: f64,
    pub rate_after: f64,
    pub saltation: Matrix,
}

impl Switch {
    /// det S by the matrix determinant lemma: 1 + grad(g) . (f+ - f-) / g'-, which is
    /// g'+ / g'- (`rate_after / rate_before`).
    pub fn determinant(&self) -> f64 {
        self.rate_after / self.rate_before
    }
}

/// The switches of one located crossing, helix after helix in the modes the previous
/// ones left (two helices switching at one instant: the left first; for the thresholds
/// the order does not matter, their saltations commute).
pub fn switches(model: &GearModel, torques: Torques, crossing: &Crossing) -> Vec<Switch> {
    let (t, y) = (crossing.time, &crossing.state);
    let mut modes: ContactModes = crossing.before;
    let mut out = Vec::new();
    for i in 0..2 {
        if crossing.after[i] == modes[i] {
            continue;
        }
        let Some(event) = crossing
            .events
            .iter()
            .find(|e| e.index / SWITCHES_PER_HELIX == i)
        else {
            continue;
        };
        let mut next = modes;
        next[i] = crossing.after[i];
        let field = |m: ContactModes| {
            let mut f = [0.0; N_STATES];
            model.rhs_in(m, t, y, torques, &mut f);
            Vector::from_column_slice(&f)
        };
        let (before, after) = (field(modes), field(next));
        let (grad, dt) = model.switching_gradient(modes, event.index, t, y);
        let grad = Vector::from_column_slice(&grad);
        let rate_before = grad.dot(&before) + dt;
        let rate_after = grad.dot(&after) + dt;
        let saltation = Matrix::identity() + (after - before) * grad.transpose() / rate_before;
        out.push(Switch {
            time: t,
            helix: i,
            function: event.index,
            from: modes[i],
            to: next[i],
            rate_before,
            rate_after,
            saltation,
        });
        modes = next;
    }
    out
}
