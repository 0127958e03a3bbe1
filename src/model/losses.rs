//! The mesh's power loss (docs/model.md section 12, "Power"): the friction and input
//! powers at an instant, and their work over the accepted steps of a call, from which
//! Co-Simulation reports the efficiency over its last communication step.

use super::friction::{Frictions, SpurLines};
use super::mesh::wheel_speeds;
use super::modes::Branches;
use super::{ContactModes, GearModel, Torques, N_STATES};
use crate::pair::Pair;

/// The friction of both helices at an instant and the powers it makes.
#[derive(Clone, Copy, Debug)]
pub struct MeshPowers {
    pub friction: Frictions,
    /// P_f,i of each helix (W).
    pub losses: [f64; 2],
    /// The motor's power T_p (w_pl + w_pr) / 2 (W).
    pub input: f64,
}

impl MeshPowers {
    /// 1 - P_f / P_in at this instant (1 when no power goes in).
    pub fn efficiency(&self) -> f64 {
        efficiency(self.losses[0] + self.losses[1], self.input)
    }
}

fn efficiency(loss: f64, input: f64) -> f64 {
    if input == 0.0 {
        1.0
    } else {
        1.0 - loss / input
    }
}

/// The friction loss and the input work over an interval (J).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshWork {
    pub loss: f64,
    pub input: f64,
}

impl MeshWork {
    /// 1 - loss / input over the interval (1 when no work went in).
    pub fn efficiency(&self) -> f64 {
        efficiency(self.loss, self.input)
    }
}

impl GearModel {
    /// The friction and the powers in `modes` with the spur lines `spur` held (out of
    /// line: the outputs, their rates and the power balance call it, not the stages).
    #[inline(never)]
    pub fn mesh_powers(
        &self,
        modes: ContactModes,
        spur: [SpurLines; 2],
        t: f64,
        y: &[f64; N_STATES],
        torques: Torques,
    ) -> MeshPowers {
        let b = Branches {
            spur,
            ..self.branches(modes)
        };
        self.powers_in(&b, t, y, torques.motor)
    }

    #[inline(never)]
    pub(super) fn powers_in(
        &self,
        b: &Branches,
        t: f64,
        y: &[f64; N_STATES],
        motor: f64,
    ) -> MeshPowers {
        let w_p = wheel_speeds(y).0;
        let friction = if self.coeffs.friction {
            let force = Pair::from_array(self.meshes_in(t, y, b).force);
            self.frictions_in(t, y, force, b)
        } else {
            Frictions::zero()
        };
        let w = w_p.to_array();
        MeshPowers {
            friction,
            losses: friction.loss.to_array(),
            input: 0.5 * motor * (w[0] + w[1]),
        }
    }

    /// The motor's power T_p (w_pl + w_pr) / 2 (W).
    pub(super) fn input_power(&self, y: &[f64; N_STATES], motor: f64) -> f64 {
        let w = wheel_speeds(y).0.to_array();
        0.5 * motor * (w[0] + w[1])
    }

    /// The friction loss and the motor's power at `t` on the solution `y_at`, in the held
    /// branches `b`: (P_f, P_in).
    pub(super) fn power_pair(
        &self,
        b: &Branches,
        t: f64,
        y: &[f64; N_STATES],
        motor: f64,
    ) -> (f64, f64) {
        let p = self.powers_in(b, t, y, motor);
        (p.losses[0] + p.losses[1], p.input)
    }
}

/// The work over [a, b] of the powers `start` at a and `end` at b (the trapezoidal rule on
/// each accepted step: its error, about h^2 / 12 of the powers' curvature, is below 1e-4 of
/// the loss at the default tolerance's steps; docs/decisions.md, "Friction").
pub(super) fn trapezoid(a: f64, b: f64, start: (f64, f64), end: (f64, f64)) -> MeshWork {
    let half = 0.5 * (b - a);
    MeshWork {
        loss: half * (start.0 + end.0),
        input: half * (start.1 + end.1),
    }
}
