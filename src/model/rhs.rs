//! The equations of motion (docs/model.md section 4) as the right-hand side of the
//! 24-state first-order system, in held contact modes (the system the integrator sees is
//! `system.rs`).
//!
//! The right-hand side is the product's hot loop (about 270 evaluations per mesh period):
//! no division, no allocation, no branch that depends on anything but the model's fixed
//! options, and at most one `sin` (or one `sin_cos` with a transmission error) and one
//! `sqrt` (only when the stiffness varies) per helix.

use super::friction::SpurLines;
use super::lanes::BodyLanes;
use super::mesh::ContactModes;
use super::modes::Branches;
use super::{GearModel, Torques, GEAR, N_DOF, N_STATES, PINION};
use crate::pair::Pair;

impl GearModel {
    /// The right-hand side of the 24-state system at time `t` under `torques`, in the
    /// contact modes the state lies in (`modes_of`).
    pub fn rhs(&self, t: f64, y: &[f64; N_STATES], torques: Torques, dy: &mut [f64; N_STATES]) {
        self.rhs_in(self.modes_of(t, y), t, y, torques, dy)
    }

    /// The right-hand side of the 24-state system at time `t` under `torques` with the
    /// contact `modes` held (docs/model.md sections 3 and 4).
    #[inline(always)]
    pub fn rhs_in(
        &self,
        modes: ContactModes,
        t: f64,
        y: &[f64; N_STATES],
        torques: Torques,
        dy: &mut [f64; N_STATES],
    ) {
        self.rhs_held(modes, self.spur_lines_of(t, y), t, y, torques, dy)
    }

    /// `rhs_in` with the spur lines `spur` held (docs/model.md section 12).
    #[inline(always)]
    pub fn rhs_held(
        &self,
        modes: ContactModes,
        spur: [SpurLines; 2],
        t: f64,
        y: &[f64; N_STATES],
        torques: Torques,
        dy: &mut [f64; N_STATES],
    ) {
        let torques = Pair::new(torques.motor, torques.load);
        let b = Branches {
            spur,
            ..self.branches(modes)
        };
        if self.coeffs.friction {
            self.friction_rhs(&b, t, y, torques, dy);
        } else {
            self.rhs_with::<false>(&b, t, y, torques, dy);
        }
    }

    /// `rhs_in` with the modes' branches `b` (`branches`) and the torques as a pair
    /// (motor, load); `FRICTION`: the model has a friction law (then `coeffs.friction`).
    #[inline(always)]
    pub(in crate::model) fn rhs_with<const FRICTION: bool>(
        &self,
        b: &Branches,
        t: f64,
        y: &[f64; N_STATES],
        torques: Pair,
        dy: &mut [f64; N_STATES],
    ) -> f64 {
        let c = &self.coeffs;
        let f = Pair::from_array(self.meshes_in(t, y, b).force);
        let v = N_DOF;
        dy[..N_DOF].copy_from_slice(&y[N_DOF..]);
        let l = &self.lanes;
        let per_torque = l.torque * torques;
        let (mut tp, mut tg) = (per_torque.splat_low(), per_torque.splat_high());
        let mut loss = 0.0;
        if FRICTION {
            let fr = self.frictions_in(t, y, f, b);
            tp = tp + fr.pinion_torque * Pair::splat(c.inv_jp);
            tg = tg + fr.gear_torque * Pair::splat(c.inv_jg);
            let [l0, l1] = fr.loss.to_array();
            loss = l0 + l1;
        }
        body(y, dy, PINION, &l.pinion, f, l.g, tp);
        body(y, dy, GEAR, &l.gear, f, l.g, tg);
        if c.torsional_only {
            for b in [PINION[0], PINION[1], GEAR[0], GEAR[1]] {
                dy[b] = 0.0;
                dy[b + 1] = 0.0;
                dy[v + b] = 0.0;
                dy[v + b + 1] = 0.0;
            }
        }
        loss
    }
}

/// The accelerations of one body's halves (docs/model.md section 4; `base`: the first
/// coordinates of its two halves, `c` its coefficients) under the mesh forces `f`,
/// gravity `g` and the angular acceleration of its torque. Lane j is helix j, its
/// partner half 1 - j (`swap`): each lane the same operations as one helix written alone.
#[inline(always)]
fn body(
    y: &[f64; N_STATES],
    dy: &mut [f64; N_STATES],
    base: [usize; 2],
    c: &BodyLanes,
    f: Pair,
    g: Pair,
    torque: Pair,
) {
    let v = N_DOF;
    let at = |offset: usize| [base[0] + offset, base[1] + offset];
    let pos = |offset| Pair::gather(y, at(offset));
    let vel = |offset| Pair::gather(y, at(v + offset));
    let mut store = |offset, a: Pair| {
        let [a0, a1] = a.to_array();
        let [i0, i1] = at(v + offset);
        dy[i0] = a0;
        dy[i1] = a1;
    };
    store(0, c.a_y * f + g - (c.ky * pos(0) + c.cy * vel(0)));
    let (z, dz) = (pos(1), vel(1));
    store(
        1,
        c.a_z * f - (c.klr * (z - z.swap()) + c.clr * (dz - dz.swap()) + c.kz * z + c.cz * dz),
    );
    let th = pos(2);
    store(2, c.a_th * f + torque - c.kt * (th - th.swap()));
}
