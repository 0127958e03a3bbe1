//! The time derivatives of the outputs along the solution (docs/model.md section 7,
//! "Output derivatives"): what an FMI 3.0 master extrapolates the outputs with between
//! communication points.

use super::mesh::{Meshes, HAND};
use super::outputs::HelixOutputs;
use super::{GearSystem, Outputs, N_STATES};
use crate::math;

/// The half-width of the central difference of the mesh quantities, in units of the
/// shortest time scale of the model (1 / max(w_n, w_h)): their truncation error is about
/// (1e-4)^2 / 6 relative, their rounding error about 1e-16 / 1e-4 relative to the value.
const MESH_DIFFERENCE: f64 = 1e-4;

impl GearSystem<'_> {
    /// d/dt of every output of `GearModel::outputs_in` along this system's solution through
    /// `y` at `t`: in its held contact modes, under the torques of its inputs at `t` held
    /// constant, as an `Outputs` of rates (`time` is 1, the static force and the contact
    /// states 0).
    ///
    /// Every output but the mesh quantities is linear in the state (coordinates,
    /// velocities, p[k], angles, speeds, bearing reactions): its rate is the same linear
    /// map of the state's derivative, exact. The mesh quantities (stiffness, deflection,
    /// force, ...) also depend on time and, with `meshPhase = angle`, nonlinearly on the
    /// angles: their rate is the central difference of the mesh along the tangent of
    /// the solution, (M(t + h, y + h y') - M(t - h, y - h y')) / 2h, smooth within one
    /// mode.
    pub fn output_rates(&self, t: f64, y: &[f64; N_STATES]) -> Outputs {
        let (model, modes, torques) = (self.model, self.modes(), self.inputs.at(t));
        let spur = self.spur();
        let mut dy = [0.0; N_STATES];
        model.rhs_held(modes, spur, t, y, torques, &mut dy);
        // The linear outputs of the derivative are the derivatives of the linear outputs;
        // the mesh fields computed here from `dy` are meaningless and replaced below.
        let mut rates = model.outputs_in(modes, t, &dy, torques);
        let geo = model.geometry();
        let h = MESH_DIFFERENCE / geo.w_n.max(geo.w_h);
        let tangent = |s: f64| {
            let mut z = *y;
            for (z, d) in z.iter_mut().zip(&dy) {
                *z += s * d;
            }
            z
        };
        let along = |s: f64| -> Meshes { model.meshes(t + s, &tangent(s), modes) };
        let (ahead, behind) = (along(h), along(-h));
        // The friction (docs/model.md section 12) moves with the forces and the lines.
        let friction = |s: f64| model.mesh_powers(modes, spur, t + s, &tangent(s), torques);
        let (fa, fb) = (friction(h), friction(-h));
        let pair = |a: crate::pair::Pair, b: crate::pair::Pair, i: usize| {
            (a.to_array()[i] - b.to_array()[i]) / (2.0 * h)
        };
        let rate = |a: [f64; 2], b: [f64; 2], i: usize| (a[i] - b[i]) / (2.0 * h);
        let f_st = model.static_force(torques);
        let (sin_b, cos_b) = math::sin_cos(model.params().beta);
        for (i, out) in rates.mesh.iter_mut().enumerate() {
            let force = rate(ahead.force, behind.force, i);
            *out = HelixOutputs {
                force,
                force_y: force * cos_b,
                force_z: HAND[i] * force * sin_b,
                static_force: 0.0,
                dynamic_factor: if f_st != 0.0 { force / f_st } else { 0.0 },
                deflection: rate(ahead.delta, behind.delta, i),
                deflection_rate: rate(ahead.rate, behind.rate, i),
                dte: rate(ahead.u, behind.u, i),
                stiffness: rate(ahead.k, behind.k, i),
                contact: 0,
                friction_force: pair(fa.friction.force, fb.friction.force, i),
                friction_pinion_torque: pair(
                    fa.friction.pinion_torque,
                    fb.friction.pinion_torque,
                    i,
                ),
                friction_gear_torque: pair(fa.friction.gear_torque, fb.friction.gear_torque, i),
                loss_power: rate(fa.losses, fb.losses, i),
            };
            rates.bearings.pinion_fx[i] = -out.friction_force;
            rates.bearings.gear_fx[i] = out.friction_force;
        }
        rates.loss_power = rates.mesh[0].loss_power + rates.mesh[1].loss_power;
        // Co-Simulation's efficiency is a mean over the last step: constant until the next.
        rates.efficiency = 0.0;
        rates.time = 1.0;
        rates.force_y_total = rates.mesh[0].force_y + rates.mesh[1].force_y;
        rates.force_z_net = rates.mesh[0].force_z + rates.mesh[1].force_z;
        rates
    }
}
