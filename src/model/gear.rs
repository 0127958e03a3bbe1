//! The model's parameters turned into every coefficient of the equations of motion
//! (docs/model.md sections 2 to 4), derived once, and the natural scales of its states.

use super::friction::{Friction, FrictionLaw};
use super::lanes::LaneCoeffs;
use super::mesh::HAND;
use super::{
    ContactLaw, Geometry, MeshPhase, MeshStiffness, ParamError, Params, Torques, GEAR, N_DOF,
    N_STATES, PINION, ROTATION, TRANSLATION_Y, TRANSLATION_Z,
};
use crate::math;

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

/// Declares a struct of coefficients, each field visible to the model's modules. A line
/// gives fields of one type; its doc comment goes to the first of them.
macro_rules! coefficients {
    ($(#[$attr:meta])* $name:ident {
        $($(#[$doc:meta])* $first:ident $(, $rest:ident)*: $ty:ty;)*
    }) => {
        $(#[$attr])*
        #[derive(Clone, Copy, Debug)]
        pub(super) struct $name {
            $($(#[$doc])* pub(super) $first: $ty, $(pub(super) $rest: $ty,)*)*
        }
    };
}

coefficients! {
    /// Coefficients of one helix's mesh.
    HelixCoeffs {
        /// s_i sin(beta): axial part of the normal deflection.
        ssb: f64;
        /// Mean and amplitude of the transmission error.
        e_m, e_a: f64;
        /// Stiffness phase phi_k,i, and its sine and cosine.
        phi_k, sin_k, cos_k: f64;
        /// sin and cos of the transmission-error phase phi_e,i.
        sin_e, cos_e: f64;
        /// Axial accelerations per newton of normal mesh force: pinion half -s_i sin(beta) /
        /// m_pi, gear half +s_i sin(beta) / m_gi.
        a_pz, a_gz: f64;
    }
}

coefficients! {
    /// Every coefficient of the right-hand side, per unit mass or inertia.
    Coeffs {
        /// k_mn is the mean stiffness K_mean (K_mn under `given`); k_ma its amplitude
        /// (under `iso6336` the bound of the contact-line series' variation).
        rb, rb_g, cos_b, b_n, k_mn, k_ma: f64;
        /// 4 zeta_m^2 m_e: c_i = sqrt(cm k_i).
        cm: f64;
        /// 2 zeta_m sqrt(K_mn m_e): c_i when the stiffness is constant.
        c0: f64;
        z_p, w_h: f64;
        time_phase: bool;
        /// Some e_a,i != 0: the transmission error needs sin and cos of the phase.
        te: bool;
        /// K_ma != 0 or `iso6336`: the stiffness (and with it the damping) varies.
        varying_k: bool;
        /// `meshStiffness = iso6336`: k_i from the contact-line series (docs/model.md
        /// section 11).
        iso: bool;
        contact_law: ContactLaw;
        torsional_only: bool;
        helix: [HelixCoeffs; 2];
        /// Accelerations per newton of normal mesh force: pinion y (-cos b / m_pi), pinion
        /// rotation (-cos b r_b / J_pi), gear y (+cos b / m_gi), gear rotation
        /// (+cos b R_b / J_gi).
        a_py, a_pth, a_gy, a_gth: f64;
        /// Supports and couplings over the mass (or inertia) of the half they act on.
        kpy, cpy, kgy, cgy: f64;
        kpz, cpz, kgz, cgz: f64;
        kplr, cplr, kglr, cglr: f64;
        kpt, kgt: f64;
        /// 1 / (2 J_pi) and -1 / (2 J_gi): angular accelerations per N m of motor and load.
        tp, tg: f64;
        g: f64;
        /// Some friction law (docs/model.md section 12), and 1 / J_pi, 1 / J_gi for its
        /// torques.
        friction: bool;
        inv_jp, inv_jg: f64;
    }
}

/// The model: parameters, geometry and every coefficient, derived once.
#[derive(Clone, Debug)]
pub struct GearModel {
    pub(super) params: Params,
    pub(super) geometry: Geometry,
    pub(super) coeffs: Coeffs,
    /// `coeffs` as the right-hand side's pairs.
    pub(super) lanes: LaneCoeffs,
    /// The friction law and the plane of action (docs/model.md section 12).
    pub(super) friction: Friction,
    /// Length scale of the dimensionless form and of the state scales: b_n, or m_n / 30
    /// when b_n = 0 (the paper's b_n for its module).
    pub(super) length: f64,
}

impl GearModel {
    /// Validates `params`, derives the geometry (docs/model.md section 2) and every
    /// coefficient; the ISO stiffness at full load (`loaded` for a motor torque).
    pub fn new(params: Params) -> Result<GearModel, ParamError> {
        GearModel::loaded(params, None)
    }

    /// `new` with the ISO stiffness's light-load factor at the motor torque `motor` (N m)
    /// of the initialization (docs/model.md section 11); `None`: full load. Under `given`
    /// the torque changes nothing.
    pub fn loaded(params: Params, motor: Option<f64>) -> Result<GearModel, ParamError> {
        params.validate()?;
        let geo = Geometry::loaded(&params, motor);
        let iso = params.mesh_stiffness == MeshStiffness::Iso6336;
        let lines = geo.contact_lines(&params);
        let p = &params;
        let (sb, cb) = math::sin_cos(p.beta);
        let mp = geo.m_pinion_half;
        let mg = geo.m_gear_half;
        let jp = geo.j_pinion_half;
        let jg = geo.j_gear_half;
        let wn = geo.w_n;
        let helix = |i: usize, phi_k: f64, e_m: f64, e_a: f64, phi_e: f64| {
            let ssb = HAND[i] * sb;
            let (sin_k, cos_k) = math::sin_cos(phi_k);
            let (sin_e, cos_e) = math::sin_cos(phi_e);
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
        // A support's stiffness and damping over the mass of its half; the damping from
        // its ratio, c = 2 xi m w_n (docs/model.md section 4).
        let support = |k: f64, xi: f64, m: f64| (k / m, 2.0 * xi * wn);
        let (kpy, cpy) = support(p.k_py, p.xi_py, mp);
        let (kgy, cgy) = support(p.k_gy, p.xi_gy, mg);
        let (kpz, cpz) = support(p.k_pz, p.xi_pz, mp);
        let (kgz, cgz) = support(p.k_gz, p.xi_gz, mg);
        let (kplr, cplr) = support(p.k_plr, p.xi_plr, mp);
        let (kglr, cglr) = support(p.k_glr, p.xi_glr, mg);
        let coeffs = Coeffs {
            rb: geo.rb_pinion,
            rb_g: geo.rb_gear,
            cos_b: cb,
            b_n: p.b_n,
            k_mn: geo.k_mean,
            k_ma: if iso {
                geo.k_mean * lines.bound()
            } else {
                p.k_ma
            },
            cm: 4.0 * p.zeta_m * p.zeta_m * geo.m_e,
            c0: 2.0 * p.zeta_m * (geo.k_mean * geo.m_e).sqrt(),
            z_p: p.z_p as f64,
            w_h: geo.w_h,
            time_phase: p.mesh_phase == MeshPhase::Time,
            te: p.e_a_l != 0.0 || p.e_a_r != 0.0,
            varying_k: iso || p.k_ma != 0.0,
            iso,
            contact_law: p.contact_law,
            torsional_only: p.torsional_only,
            helix: [
                helix(0, p.phi_k_l, p.e_m_l, p.e_a_l, p.phi_e_l),
                helix(1, p.phi_k_r, p.e_m_r, p.e_a_r, p.phi_e_r),
            ],
            a_py: -cb / mp,
            a_pth: -cb * geo.rb_pinion / jp,
            a_gy: cb / mg,
            a_gth: cb * geo.rb_gear / jg,
            kpy,
            cpy,
            kgy,
            cgy,
            kpz,
            cpz,
            kgz,
            cgz,
            kplr,
            cplr,
            kglr,
            cglr,
            kpt: p.k_pt / jp,
            kgt: p.k_gt / jg,
            tp: 0.5 / jp,
            tg: -0.5 / jg,
            g: p.g,
            friction: p.friction_law != FrictionLaw::None,
            inv_jp: 1.0 / jp,
            inv_jg: 1.0 / jg,
        };
        let length = if p.b_n > 0.0 { p.b_n } else { p.m_n / 30.0 };
        let friction = Friction::new(&params);
        Ok(GearModel {
            params,
            geometry: geo,
            lanes: LaneCoeffs::new(&coeffs, &lines, geo.k_mean),
            friction,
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

    /// The friction law and the plane of action (docs/model.md section 12).
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// Length scale of the dimensionless form (docs/model.md section 6) and of the state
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
                s[base + TRANSLATION_Y] = l;
                s[base + TRANSLATION_Z] = l;
                s[base + ROTATION] = l / radius;
            }
        }
        for k in 0..N_DOF {
            s[N_DOF + k] = s[k] * self.geometry.w_n;
        }
        s
    }

    /// The scales against which the integrator measures its error: `state_scales` with
    /// the translation length min(length, 20 delta_st), delta_st = F_st / K_mn the static
    /// deflection under `torques` (at least length / 1000). The error of a force is then
    /// at most about 20 rtol F_st at any load: with b_n alone it would grow as
    /// b_n / delta_st, 500 rtol F_st at 1/30 of the paper's torques, while at the paper's
    /// load (delta_st = b_n / 17) the length stays b_n (docs/decisions.md, "Error scales").
    pub fn error_scales(&self, torques: Torques) -> [f64; N_STATES] {
        let geo = &self.geometry;
        let pinion_torque = torques.motor.abs().max(torques.load.abs() * geo.ratio());
        let static_deflection =
            0.5 * pinion_torque / (geo.rb_pinion * self.coeffs.cos_b) / self.coeffs.k_mn;
        let length = self
            .length
            .min(ERROR_LENGTH_PER_STATIC_DEFLECTION * static_deflection)
            .max(self.length / 1000.0);
        let mut s = self.state_scales();
        let shrink = length / self.length;
        if shrink.is_finite() && shrink > 0.0 {
            for v in s.iter_mut() {
                *v *= shrink;
            }
        }
        s
    }
}

/// The error length as a multiple of the static deflection (`error_scales`).
const ERROR_LENGTH_PER_STATIC_DEFLECTION: f64 = 20.0;
