//! The equations of motion (MODEL.md sections 3 and 4) as the right-hand side of the
//! 24-state first-order system, with every coefficient derived once in `GearModel::new`.
//!
//! The right-hand side is the product's hot loop (about 330 evaluations per mesh period):
//! no division, no allocation, no branch that depends on anything but the model's fixed
//! options and the contact state, and at most one `sin` (or one `sin_cos` when the
//! transmission error is active) and one `sqrt` (only when the stiffness varies) per helix.

use super::mesh::{self as trig, contact_state, dead_zone, lanes, HAND};
use super::{
    BearingReactions, Geometry, HelixOutputs, MeshPhase, Outputs, ParamError, Params, Torques,
    N_DOF, N_STATES,
};
use crate::solver::OdeSystem;

/// Index of the first coordinate (y) of each half in the state, MODEL.md section 1 order.
pub const PINION: [usize; 2] = [0, 3];
pub const GEAR: [usize; 2] = [6, 9];

/// A torque input ramp: `at(t) = start + rate (t - t0)` (rates zero when the importer
/// gives no derivative).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TorqueRamp {
    pub t0: f64,
    pub start: Torques,
    pub rate: Torques,
}

impl TorqueRamp {
    /// Constant torques.
    pub fn constant(torques: Torques) -> Self {
        TorqueRamp {
            t0: 0.0,
            start: torques,
            rate: Torques {
                motor: 0.0,
                load: 0.0,
            },
        }
    }

    #[inline(always)]
    pub fn at(&self, t: f64) -> Torques {
        let dt = t - self.t0;
        Torques {
            motor: self.start.motor + self.rate.motor * dt,
            load: self.start.load + self.rate.load * dt,
        }
    }
}

/// Coefficients of one helix's mesh.
#[derive(Clone, Copy, Debug)]
struct HelixCoeffs {
    /// s_i sin(beta): axial part of the normal deflection.
    ssb: f64,
    /// Mean and amplitude of the transmission error.
    e_m: f64,
    e_a: f64,
    /// Stiffness phase phi_k,i, and its sine and cosine.
    phi_k: f64,
    sin_k: f64,
    cos_k: f64,
    /// sin and cos of the transmission-error phase phi_e,i.
    sin_e: f64,
    cos_e: f64,
    /// Axial accelerations per newton of normal mesh force: pinion half -s_i sin(beta) /
    /// m_pi, gear half +s_i sin(beta) / m_gi.
    a_pz: f64,
    a_gz: f64,
}

/// Every coefficient of the right-hand side, per unit mass or inertia.
#[derive(Clone, Copy, Debug)]
struct Coeffs {
    rb: f64,
    rb_g: f64,
    cos_b: f64,
    b_n: f64,
    k_mn: f64,
    k_ma: f64,
    /// 4 zeta_m^2 m_e: c_i = sqrt(cm k_i).
    cm: f64,
    /// 2 zeta_m sqrt(K_mn m_e): c_i when the stiffness is constant.
    c0: f64,
    z_p: f64,
    w_h: f64,
    time_phase: bool,
    /// Some e_a,i != 0: the transmission error needs sin and cos of the phase.
    te: bool,
    /// K_ma != 0: the stiffness (and with it the damping) varies.
    varying_k: bool,
    damping_in_backlash: bool,
    torsional_only: bool,
    helix: [HelixCoeffs; 2],
    /// Accelerations per newton of normal mesh force: pinion y (-cos b / m_pi), pinion
    /// rotation (-cos b r_b / J_pi), gear y (+cos b / m_gi), gear rotation
    /// (+cos b R_b / J_gi).
    a_py: f64,
    a_pth: f64,
    a_gy: f64,
    a_gth: f64,
    /// Supports and couplings over the mass (or inertia) of the half they act on.
    kpy: f64,
    cpy: f64,
    kgy: f64,
    cgy: f64,
    kpz: f64,
    cpz: f64,
    kgz: f64,
    cgz: f64,
    kplr: f64,
    cplr: f64,
    kglr: f64,
    cglr: f64,
    kpt: f64,
    kgt: f64,
    /// 1 / (2 J_pi) and -1 / (2 J_gi): angular accelerations per N m of motor and load.
    tp: f64,
    tg: f64,
    g: f64,
}

/// The state of one helix's mesh at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshState {
    /// Mesh stiffness k_i (N/m) and damping c_i (N s/m).
    pub k: f64,
    pub c: f64,
    /// Transmission error e_i (m).
    pub e: f64,
    /// Transverse relative displacement u_i (the dynamic transmission error, m).
    pub u: f64,
    /// Normal deflection delta_i (m) and its rate (m/s).
    pub delta: f64,
    pub rate: f64,
    /// Dead-zone deflection f(delta_i) (m).
    pub f: f64,
    /// Normal mesh force F_i (N).
    pub force: f64,
}

/// The model: parameters, geometry and every coefficient, derived once.
#[derive(Clone, Debug)]
pub struct GearModel {
    params: Params,
    geometry: Geometry,
    coeffs: Coeffs,
    /// Length scale of the dimensionless form and of the state scales: b_n, or m_n / 30
    /// when b_n = 0 (the paper's b_n for its module).
    length: f64,
}

impl GearModel {
    /// Validates `params`, derives the geometry (MODEL.md section 2) and every coefficient.
    pub fn new(params: Params) -> Result<GearModel, ParamError> {
        params.validate()?;
        let geo = Geometry::new(&params);
        let p = &params;
        let (sb, cb) = p.beta.sin_cos();
        let mp = geo.m_pinion_half;
        let mg = geo.m_gear_half;
        let jp = geo.j_pinion_half;
        let jg = geo.j_gear_half;
        let wn = geo.w_n;
        let helix = |i: usize, phi_k: f64, e_m: f64, e_a: f64, phi_e: f64| {
            let ssb = HAND[i] * sb;
            let (sin_k, cos_k) = phi_k.sin_cos();
            let (sin_e, cos_e) = phi_e.sin_cos();
            HelixCoeffs {
                ssb,
                e_m,
                e_a,
                phi_k,
                sin_k,
                cos_k,
                sin_e,
                cos_e,
                a_pz: -ssb / mp,
                a_gz: ssb / mg,
            }
        };
        let coeffs = Coeffs {
            rb: geo.rb_pinion,
            rb_g: geo.rb_gear,
            cos_b: cb,
            b_n: p.b_n,
            k_mn: p.k_mn,
            k_ma: p.k_ma,
            cm: 4.0 * p.zeta_m * p.zeta_m * geo.m_e,
            c0: 2.0 * p.zeta_m * (p.k_mn * geo.m_e).sqrt(),
            z_p: p.z_p as f64,
            w_h: geo.w_h,
            time_phase: p.mesh_phase == MeshPhase::Time,
            te: p.e_a_l != 0.0 || p.e_a_r != 0.0,
            varying_k: p.k_ma != 0.0,
            damping_in_backlash: p.damping_in_backlash,
            torsional_only: p.torsional_only,
            helix: [
                helix(0, p.phi_k_l, p.e_m_l, p.e_a_l, p.phi_e_l),
                helix(1, p.phi_k_r, p.e_m_r, p.e_a_r, p.phi_e_r),
            ],
            a_py: -cb / mp,
            a_pth: -cb * geo.rb_pinion / jp,
            a_gy: cb / mg,
            a_gth: cb * geo.rb_gear / jg,
            kpy: p.k_py / mp,
            cpy: 2.0 * p.xi_py * wn,
            kgy: p.k_gy / mg,
            cgy: 2.0 * p.xi_gy * wn,
            kpz: p.k_pz / mp,
            cpz: 2.0 * p.xi_pz * wn,
            kgz: p.k_gz / mg,
            cgz: 2.0 * p.xi_gz * wn,
            kplr: p.k_plr / mp,
            cplr: 2.0 * p.xi_plr * wn,
            kglr: p.k_glr / mg,
            cglr: 2.0 * p.xi_glr * wn,
            kpt: p.k_pt / jp,
            kgt: p.k_gt / jg,
            tp: 0.5 / jp,
            tg: -0.5 / jg,
            g: p.g,
        };
        let length = if p.b_n > 0.0 { p.b_n } else { p.m_n / 30.0 };
        Ok(GearModel {
            params,
            geometry: geo,
            coeffs,
            length,
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// Length scale of the dimensionless form (MODEL.md section 6) and of the state
    /// scales: b_n, or m_n / 30 when there is no backlash.
    pub fn length_scale(&self) -> f64 {
        self.length
    }

    /// Static reference force of one helix, F_st,i = (T_p / 2) / (r_b cos(beta)) (N).
    pub fn static_force(&self, torques: Torques) -> f64 {
        0.5 * torques.motor / (self.geometry.rb_pinion * self.coeffs.cos_b)
    }

    /// Angular acceleration of the rigid pair, reduced to the pinion:
    /// (T_p - T_g r_b / R_b) / (J_p + J_g (r_b / R_b)^2) (rad/s^2).
    pub fn rolling_acceleration(&self, torques: Torques) -> f64 {
        let n = self.geometry.ratio();
        (torques.motor - torques.load * n) / self.geometry.reduced_inertia()
    }

    /// Natural scale of each state: the length scale for translations, it over r_b or
    /// R_b for rotations, and w_n times these for the velocities.
    pub fn state_scales(&self) -> [f64; N_STATES] {
        let l = self.length;
        let mut s = [0.0; N_STATES];
        for i in 0..2 {
            for (base, radius) in [
                (PINION[i], self.geometry.rb_pinion),
                (GEAR[i], self.geometry.rb_gear),
            ] {
                s[base] = l;
                s[base + 1] = l;
                s[base + 2] = l / radius;
            }
        }
        for k in 0..N_DOF {
            s[N_DOF + k] = s[k] * self.geometry.w_n;
        }
        s
    }

    /// Mesh phase phi_i and its rate (MODEL.md section 3).
    #[inline(always)]
    fn phase(&self, i: usize, t: f64, y: &[f64; N_STATES]) -> (f64, f64) {
        let c = &self.coeffs;
        if c.time_phase {
            (c.w_h * t, c.w_h)
        } else {
            let th = PINION[i] + 2;
            (c.z_p * y[th], c.z_p * y[N_DOF + th])
        }
    }

    /// Stiffness k_i, transmission error e_i and its rate, from the phase.
    #[inline(always)]
    fn excitation(&self, i: usize, phi: f64, dphi: f64) -> (f64, f64, f64) {
        let c = &self.coeffs;
        let h = &c.helix[i];
        if c.te {
            self.excitation_sc(i, trig::sin_cos(phi), dphi)
        } else if c.varying_k {
            (c.k_mn + c.k_ma * trig::sin(phi + h.phi_k), h.e_m, 0.0)
        } else {
            (c.k_mn, h.e_m, 0.0)
        }
    }

    /// As `excitation`, from sin and cos of the phase (shared by both helices in the time
    /// phase): sin(phi + phi_k) and sin, cos(phi + phi_e) by the addition theorems.
    #[inline(always)]
    fn excitation_sc(&self, i: usize, (s, co): (f64, f64), dphi: f64) -> (f64, f64, f64) {
        let c = &self.coeffs;
        let h = &c.helix[i];
        let sk = s * h.cos_k + co * h.sin_k;
        if c.te {
            let se = s * h.cos_e + co * h.sin_e;
            let ce = co * h.cos_e - s * h.sin_e;
            (c.k_mn + c.k_ma * sk, h.e_m + h.e_a * se, h.e_a * ce * dphi)
        } else {
            (c.k_mn + c.k_ma * sk, h.e_m, 0.0)
        }
    }

    /// The mesh of helix `i` (0 left, 1 right) at time `t` in state `y`.
    #[inline(always)]
    pub fn mesh(&self, i: usize, t: f64, y: &[f64; N_STATES]) -> MeshState {
        let (phi, dphi) = self.phase(i, t, y);
        let (k, e, de) = self.excitation(i, phi, dphi);
        self.mesh_with(i, y, k, e, de)
    }

    /// The mesh of helix `i` given its stiffness and transmission error.
    #[inline(always)]
    fn mesh_with(&self, i: usize, y: &[f64; N_STATES], k: f64, e: f64, de: f64) -> MeshState {
        let c = &self.coeffs;
        let h = &c.helix[i];
        let p = PINION[i];
        let g = GEAR[i];
        let v = N_DOF;
        let damping = if c.varying_k { (c.cm * k).sqrt() } else { c.c0 };
        let u = y[p] + c.rb * y[p + 2] - y[g] - c.rb_g * y[g + 2];
        let du = y[v + p] + c.rb * y[v + p + 2] - y[v + g] - c.rb_g * y[v + g + 2];
        let delta = c.cos_b * u + h.ssb * (y[p + 1] - y[g + 1]) - e;
        let rate = c.cos_b * du + h.ssb * (y[v + p + 1] - y[v + g + 1]) - de;
        let f = dead_zone(delta, c.b_n);
        let force = if c.damping_in_backlash || f != 0.0 {
            k * f + damping * rate
        } else {
            0.0
        };
        MeshState {
            k,
            c: damping,
            e,
            u,
            delta,
            rate,
            f,
            force,
        }
    }

    /// Normal mesh forces of both helices.
    #[inline(always)]
    fn forces(&self, t: f64, y: &[f64; N_STATES]) -> [f64; 2] {
        let c = &self.coeffs;
        if c.time_phase && (c.te || c.varying_k) {
            // One sin_cos for both helices.
            let sc = trig::sin_cos(c.w_h * t);
            let (k0, e0, de0) = self.excitation_sc(0, sc, c.w_h);
            let (k1, e1, de1) = self.excitation_sc(1, sc, c.w_h);
            return self.forces_with(y, [k0, k1], [e0, e1], [de0, de1]);
        }
        // The helices side by side, as `excitation` computes each.
        let (phi0, dphi0) = self.phase(0, t, y);
        let (phi1, dphi1) = self.phase(1, t, y);
        let (phi, dphi) = ([phi0, phi1], [dphi0, dphi1]);
        let h = &c.helix;
        if c.te {
            let (s, co) = trig::sin_cos2(phi);
            let (k0, e0, de0) = self.excitation_sc(0, (s[0], co[0]), dphi[0]);
            let (k1, e1, de1) = self.excitation_sc(1, (s[1], co[1]), dphi[1]);
            self.forces_with(y, [k0, k1], [e0, e1], [de0, de1])
        } else if c.varying_k {
            let s = trig::sin_cos2(lanes(|j| phi[j] + h[j].phi_k)).0;
            let k = lanes(|j| c.k_mn + c.k_ma * s[j]);
            self.forces_with(y, k, [h[0].e_m, h[1].e_m], [0.0; 2])
        } else {
            self.forces_with(y, [c.k_mn; 2], [h[0].e_m, h[1].e_m], [0.0; 2])
        }
    }

    /// The normal forces of both helices given their stiffness and transmission error:
    /// `mesh_with(..).force` lane by lane (bit-identical), written as two-lane
    /// statements that the compiler packs into SSE2 pairs.
    #[inline(always)]
    fn forces_with(&self, y: &[f64; N_STATES], k: [f64; 2], e: [f64; 2], de: [f64; 2]) -> [f64; 2] {
        let c = &self.coeffs;
        let h = &c.helix;
        let v = N_DOF;
        let damping = if c.varying_k {
            lanes(|j| (c.cm * k[j]).sqrt())
        } else {
            [c.c0; 2]
        };
        let (p, g) = (PINION, GEAR);
        let u = lanes(|j| y[p[j]] + c.rb * y[p[j] + 2] - y[g[j]] - c.rb_g * y[g[j] + 2]);
        let du = lanes(|j| {
            y[v + p[j]] + c.rb * y[v + p[j] + 2] - y[v + g[j]] - c.rb_g * y[v + g[j] + 2]
        });
        let delta = lanes(|j| c.cos_b * u[j] + h[j].ssb * (y[p[j] + 1] - y[g[j] + 1]) - e[j]);
        let rate =
            lanes(|j| c.cos_b * du[j] + h[j].ssb * (y[v + p[j] + 1] - y[v + g[j] + 1]) - de[j]);
        let f = lanes(|j| dead_zone(delta[j], c.b_n));
        lanes(|j| {
            if c.damping_in_backlash || f[j] != 0.0 {
                k[j] * f[j] + damping[j] * rate[j]
            } else {
                0.0
            }
        })
    }

    /// The right-hand side of the 24-state system at time `t` under `torques`.
    #[inline(always)]
    pub fn rhs(&self, t: f64, y: &[f64; N_STATES], torques: Torques, dy: &mut [f64; N_STATES]) {
        let c = &self.coeffs;
        let f = self.forces(t, y);
        let v = N_DOF;
        dy[..N_DOF].copy_from_slice(&y[N_DOF..]);
        let tp = c.tp * torques.motor;
        let tg = c.tg * torques.load;
        let h = &c.helix;
        let (p, g) = (PINION, GEAR);
        // Lane j is helix j, its partner half 1 - j; two-lane statements the compiler packs
        // into SSE2 pairs (each lane the same operations as one helix written alone).
        let mut store = |base: [usize; 2], offset: usize, a: [f64; 2]| {
            dy[v + base[0] + offset] = a[0];
            dy[v + base[1] + offset] = a[1];
        };
        store(
            p,
            0,
            lanes(|j| c.a_py * f[j] + c.g - (c.kpy * y[p[j]] + c.cpy * y[v + p[j]])),
        );
        store(
            p,
            1,
            lanes(|j| {
                let (z, zj) = (p[j] + 1, p[1 - j] + 1);
                h[j].a_pz * f[j]
                    - (c.kplr * (y[z] - y[zj])
                        + c.cplr * (y[v + z] - y[v + zj])
                        + c.kpz * y[z]
                        + c.cpz * y[v + z])
            }),
        );
        store(
            p,
            2,
            lanes(|j| c.a_pth * f[j] + tp - c.kpt * (y[p[j] + 2] - y[p[1 - j] + 2])),
        );
        store(
            g,
            0,
            lanes(|j| c.a_gy * f[j] + c.g - (c.kgy * y[g[j]] + c.cgy * y[v + g[j]])),
        );
        store(
            g,
            1,
            lanes(|j| {
                let (z, zj) = (g[j] + 1, g[1 - j] + 1);
                h[j].a_gz * f[j]
                    - (c.kglr * (y[z] - y[zj])
                        + c.cglr * (y[v + z] - y[v + zj])
                        + c.kgz * y[z]
                        + c.cgz * y[v + z])
            }),
        );
        store(
            g,
            2,
            lanes(|j| c.a_gth * f[j] + tg - c.kgt * (y[g[j] + 2] - y[g[1 - j] + 2])),
        );
        if c.torsional_only {
            for b in [PINION[0], PINION[1], GEAR[0], GEAR[1]] {
                dy[b] = 0.0;
                dy[b + 1] = 0.0;
                dy[v + b] = 0.0;
                dy[v + b + 1] = 0.0;
            }
        }
    }

    /// The four event functions of `GearSystem`: delta_l - b_n, delta_l + b_n,
    /// delta_r - b_n, delta_r + b_n.
    #[inline]
    pub fn events(&self, t: f64, y: &[f64; N_STATES], g: &mut [f64]) {
        let b = self.coeffs.b_n;
        for i in 0..2 {
            let d = self.mesh(i, t, y).delta;
            g[2 * i] = d - b;
            g[2 * i + 1] = d + b;
        }
    }

    /// Contact state of each helix: 1 drive side, 0 separated, -1 back side.
    pub fn contact_states(&self, t: f64, y: &[f64; N_STATES]) -> [i32; 2] {
        let b = self.coeffs.b_n;
        [
            contact_state(self.mesh(0, t, y).delta, b),
            contact_state(self.mesh(1, t, y).delta, b),
        ]
    }

    /// Everything MODEL.md section 7 reports, from a state at time `t` under `torques`.
    pub fn outputs(&self, t: f64, y: &[f64; N_STATES], torques: Torques) -> Outputs {
        let c = &self.coeffs;
        let p = &self.params;
        let geo = &self.geometry;
        let sb = p.beta.sin();
        let f_st = self.static_force(torques);
        let mut mesh = [HelixOutputs::default(); 2];
        for (i, out) in mesh.iter_mut().enumerate() {
            let m = self.mesh(i, t, y);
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
                contact: contact_state(m.delta, c.b_n),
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
        let wn = geo.w_n;
        let (mp, mg) = (geo.m_pinion_half, geo.m_gear_half);
        let v = N_DOF;
        let mut bearings = BearingReactions::default();
        for i in 0..2 {
            let (pi, gi) = (PINION[i], GEAR[i]);
            bearings.pinion_fy[i] = p.k_py * y[pi] + 2.0 * p.xi_py * mp * wn * y[v + pi];
            bearings.pinion_fz[i] = p.k_pz * y[pi + 1] + 2.0 * p.xi_pz * mp * wn * y[v + pi + 1];
            bearings.gear_fy[i] = p.k_gy * y[gi] + 2.0 * p.xi_gy * mg * wn * y[v + gi];
            bearings.gear_fz[i] = p.k_gz * y[gi + 1] + 2.0 * p.xi_gz * mg * wn * y[v + gi + 1];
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
        }
    }
}

/// The model under a torque ramp, as the integrator sees it.
#[derive(Clone, Copy, Debug)]
pub struct GearSystem<'a> {
    pub model: &'a GearModel,
    pub inputs: TorqueRamp,
}

impl OdeSystem<N_STATES> for GearSystem<'_> {
    const N_EVENTS: usize = 4;
    /// The deflections depend on the coordinates only.
    const EVENT_STATES: usize = N_DOF;

    /// Inlined into the integrator's stages, so that its AVX variant covers it too.
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; N_STATES], dydt: &mut [f64; N_STATES]) {
        self.model.rhs(t, y, self.inputs.at(t), dydt)
    }

    #[inline]
    fn events(&self, t: f64, y: &[f64; N_STATES], g: &mut [f64]) {
        self.model.events(t, y, g)
    }
}
