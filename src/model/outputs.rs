//! What the model reports (docs/model.md section 7), computed from a state at any time.

use super::friction::SpurLines;
use super::mesh::{ContactModes, HAND};
use super::{GearModel, Torques, GEAR, N_DOF, N_STATES, PINION, TRANSLATION_Y, TRANSLATION_Z};
use crate::math;

/// One helix mesh (index 0 = left, 1 = right).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HelixOutputs {
    /// Normal mesh force F_i (N).
    pub force: f64,
    /// Tangential component F_yi = F_i cos(beta) (N).
    pub force_y: f64,
    /// Axial component F_zi = s_i F_i sin(beta) (N).
    pub force_z: f64,
    /// Static reference force F_st,i = (T_p / 2) / (r_b cos(beta)) (N).
    pub static_force: f64,
    /// Dynamic factor K_v,i = F_i / F_st,i.
    pub dynamic_factor: f64,
    /// Normal mesh deflection delta_i (m), before backlash.
    pub deflection: f64,
    /// Its time derivative (m/s).
    pub deflection_rate: f64,
    /// Dynamic transmission error u_i along the line of action (m).
    pub dte: f64,
    /// Mesh stiffness k_i (N/m).
    pub stiffness: f64,
    /// 1 drive side, 0 separated, -1 back side.
    pub contact: i32,
    /// Friction force F_f,i, torques on the pinion and gear halves T_f,pi, T_f,gi and
    /// loss P_f,i (N, N m, N m, W; docs/model.md section 12).
    pub friction_force: f64,
    pub friction_pinion_torque: f64,
    pub friction_gear_torque: f64,
    pub loss_power: f64,
}

/// Reactions of the supports, k y + c y' (radial) and k z + c z' (axial), per half.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BearingReactions {
    /// [left, right] radial reactions of the pinion halves (N).
    pub pinion_fy: [f64; 2],
    /// [left, right] axial reactions of the pinion halves (N).
    pub pinion_fz: [f64; 2],
    pub gear_fy: [f64; 2],
    pub gear_fz: [f64; 2],
    /// [left, right] reactions of the halves' bearings to the friction force, normal to
    /// the plane of action (N): -F_f,i on the pinion, +F_f,i on the gear. Reported, not
    /// applied: the model has no freedom in that direction (docs/model.md section 12).
    pub pinion_fx: [f64; 2],
    pub gear_fx: [f64; 2],
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    pub time: f64,
    /// [left, right].
    pub mesh: [HelixOutputs; 2],
    /// F_yl + F_yr (N).
    pub force_y_total: f64,
    /// F_zl + F_zr, net axial force on the pinion (N).
    pub force_z_net: f64,
    /// Mean speed of the two halves (rad/s).
    pub pinion_speed: f64,
    pub pinion_angle: f64,
    pub gear_speed: f64,
    pub gear_angle: f64,
    /// The 12 coordinates in docs/model.md section 1 order (m, rad).
    pub coordinates: [f64; 12],
    /// Their velocities (m/s, rad/s).
    pub velocities: [f64; 12],
    /// Dimensionless p_1..p_12 (docs/model.md section 6).
    pub p: [f64; 12],
    pub bearings: BearingReactions,
    /// P_f,l + P_f,r (W), and the mesh efficiency 1 - P_f / (T_p w_p): at this instant
    /// here, over the last communication step in Co-Simulation (docs/model.md section 12).
    pub loss_power: f64,
    pub efficiency: f64,
}

impl Outputs {
    /// The first output that is not a finite number, by its FMI name: finite parameters
    /// and states can still overflow a product (a damping force at an absurd speed), and
    /// an importer must never read an infinity from a step that answered OK.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        const HELIX: [[&str; 13]; 2] = [
            [
                "mesh.left.F",
                "mesh.left.Fy",
                "mesh.left.Fz",
                "F_st",
                "mesh.left.Kv",
                "mesh.left.delta",
                "mesh.left.deltaDot",
                "mesh.left.dte",
                "mesh.left.k",
                "mesh.left.Ff",
                "mesh.left.Tfp",
                "mesh.left.Tfg",
                "mesh.left.lossPower",
            ],
            [
                "mesh.right.F",
                "mesh.right.Fy",
                "mesh.right.Fz",
                "F_st",
                "mesh.right.Kv",
                "mesh.right.delta",
                "mesh.right.deltaDot",
                "mesh.right.dte",
                "mesh.right.k",
                "mesh.right.Ff",
                "mesh.right.Tfp",
                "mesh.right.Tfg",
                "mesh.right.lossPower",
            ],
        ];
        for (names, m) in HELIX.iter().zip(&self.mesh) {
            let values = [
                m.force,
                m.force_y,
                m.force_z,
                m.static_force,
                m.dynamic_factor,
                m.deflection,
                m.deflection_rate,
                m.dte,
                m.stiffness,
                m.friction_force,
                m.friction_pinion_torque,
                m.friction_gear_torque,
                m.loss_power,
            ];
            if let Some((name, v)) = names.iter().zip(values).find(|(_, v)| !v.is_finite()) {
                return Some((name, v));
            }
        }
        let b = &self.bearings;
        let scalars = [
            ("mesh.Fy", self.force_y_total),
            ("mesh.Fz", self.force_z_net),
            ("pinion.w", self.pinion_speed),
            ("pinion.phi", self.pinion_angle),
            ("gear.w", self.gear_speed),
            ("gear.phi", self.gear_angle),
            ("mesh.lossPower", self.loss_power),
            ("mesh.efficiency", self.efficiency),
        ];
        let arrays: [(&'static str, &[f64]); 9] = [
            ("a coordinate", &self.coordinates),
            ("a velocity", &self.velocities),
            ("p[k]", &self.p),
            ("a pinion radial bearing reaction", &b.pinion_fy),
            ("a pinion axial support reaction", &b.pinion_fz),
            ("a gear radial bearing reaction", &b.gear_fy),
            ("a gear axial support reaction", &b.gear_fz),
            ("a pinion bearing reaction to friction", &b.pinion_fx),
            ("a gear bearing reaction to friction", &b.gear_fx),
        ];
        scalars
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .or_else(|| {
                arrays.into_iter().find_map(|(name, values)| {
                    values.iter().find(|v| !v.is_finite()).map(|&v| (name, v))
                })
            })
    }
}

impl GearModel {
    /// Everything docs/model.md section 7 reports, from a state at time `t` under
    /// `torques`, in the contact modes the state lies in (`modes_of`).
    pub fn outputs(&self, t: f64, y: &[f64; N_STATES], torques: Torques) -> Outputs {
        self.outputs_in(self.modes_of(t, y), t, y, torques)
    }

    /// Everything docs/model.md section 7 reports, in the contact `modes`: the forces are
    /// those of the right-hand side, from the same `meshes`.
    pub fn outputs_in(
        &self,
        modes: ContactModes,
        t: f64,
        y: &[f64; N_STATES],
        torques: Torques,
    ) -> Outputs {
        self.outputs_held(modes, self.spur_lines_of(t, y), t, y, torques)
    }

    /// `outputs_in` with the friction's spur lines `spur` held (docs/model.md section 12).
    pub fn outputs_held(
        &self,
        modes: ContactModes,
        spur: [SpurLines; 2],
        t: f64,
        y: &[f64; N_STATES],
        torques: Torques,
    ) -> Outputs {
        let c = &self.coeffs;
        let p = &self.params;
        let geo = &self.geometry;
        let sb = math::sin(p.beta);
        let f_st = self.static_force(torques);
        let mut mesh = [HelixOutputs::default(); 2];
        let meshes = self.meshes(t, y, modes);
        let powers = self.mesh_powers(modes, spur, t, y, torques);
        let (ff, tfp, tfg, loss) = (
            powers.friction.force.to_array(),
            powers.friction.pinion_torque.to_array(),
            powers.friction.gear_torque.to_array(),
            powers.losses,
        );
        for (i, out) in mesh.iter_mut().enumerate() {
            let m = meshes.helix(i);
            *out = HelixOutputs {
                force: m.force,
                force_y: m.force * c.cos_b,
                force_z: HAND[i] * m.force * sb,
                static_force: f_st,
                dynamic_factor: if f_st != 0.0 { m.force / f_st } else { 0.0 },
                deflection: m.delta,
                deflection_rate: m.rate,
                dte: m.u,
                stiffness: m.k,
                contact: modes[i].contact(),
                friction_force: ff[i],
                friction_pinion_torque: tfp[i],
                friction_gear_torque: tfg[i],
                loss_power: loss[i],
            };
        }
        let mut coordinates = [0.0; N_DOF];
        let mut velocities = [0.0; N_DOF];
        coordinates.copy_from_slice(&y[..N_DOF]);
        velocities.copy_from_slice(&y[N_DOF..]);
        let mut dimless = [0.0; N_DOF];
        for i in 0..2 {
            for (base, radius) in [(PINION[i], geo.rb_pinion), (GEAR[i], geo.rb_gear)] {
                dimless[base] = y[base] / self.length;
                dimless[base + 1] = y[base + 1] / self.length;
                dimless[base + 2] = radius * y[base + 2] / self.length;
            }
        }
        let (mp, mg) = (geo.m_pinion_half, geo.m_gear_half);
        let v = N_DOF;
        let mut bearings = BearingReactions::default();
        for i in 0..2 {
            let (pi, gi) = (PINION[i], GEAR[i]);
            // The rhs's coefficients, per unit mass, times the mass of the half.
            let (py, pz) = (pi + TRANSLATION_Y, pi + TRANSLATION_Z);
            let (gy, gz) = (gi + TRANSLATION_Y, gi + TRANSLATION_Z);
            bearings.pinion_fy[i] = mp * (c.kpy * y[py] + c.cpy * y[v + py]);
            bearings.pinion_fz[i] = mp * (c.kpz * y[pz] + c.cpz * y[v + pz]);
            bearings.gear_fy[i] = mg * (c.kgy * y[gy] + c.cgy * y[v + gy]);
            bearings.gear_fz[i] = mg * (c.kgz * y[gz] + c.cgz * y[v + gz]);
            bearings.pinion_fx[i] = -ff[i];
            bearings.gear_fx[i] = ff[i];
        }
        Outputs {
            time: t,
            force_y_total: mesh[0].force_y + mesh[1].force_y,
            force_z_net: mesh[0].force_z + mesh[1].force_z,
            mesh,
            pinion_speed: 0.5 * (y[v + 2] + y[v + 5]),
            pinion_angle: 0.5 * (y[2] + y[5]),
            gear_speed: 0.5 * (y[v + 8] + y[v + 11]),
            gear_angle: 0.5 * (y[8] + y[11]),
            coordinates,
            velocities,
            p: dimless,
            bearings,
            loss_power: loss[0] + loss[1],
            efficiency: powers.efficiency(),
        }
    }
}
