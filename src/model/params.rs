//! The model's parameters (docs/model.md section 8), their defaults and their validation.
//! Angles are in rad, the speed in rad/s; every name maps to the FMI parameter of the
//! same name in docs/fmi.md (`K_mn` is `k_mn`, `B` is `face_width`, `phi_k,l` is `phi_k_l`).

use serde::{Deserialize, Serialize};

pub use super::friction::FrictionLaw;

/// Source of the mesh phase phi_i (docs/model.md section 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshPhase {
    /// phi_i = z_p th_pi: the excitation follows the actual pinion rotation (default).
    Angle,
    /// phi_i = w_h t: fixed excitation frequency at the nominal speed (the paper's form).
    Time,
}

/// Source of the mesh stiffness k_i (docs/model.md sections 3 and 11).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshStiffness {
    /// K_mn + K_ma sin(phi_i + phi_k,i), the paper's (default).
    Given,
    /// From the gear's geometry: ISO 6336-1 method B for the mean, the contact lines for
    /// the variation.
    Iso6336,
}

/// The normal mesh force law by contact mode (docs/model.md section 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum ContactLaw {
    /// The paper's equation: the mesh damping acts always, so separated teeth still carry
    /// c delta_dot (default).
    Paper,
    /// Spring and damper only in contact: the force jumps by c delta_dot at impact and at
    /// separation.
    KelvinVoigt,
    /// A tooth pushes and never pulls: contact ends where the Kelvin-Voigt force reaches
    /// zero.
    NoTension,
}

/// Initial state (docs/model.md section 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InitialState {
    Equilibrium,
    Rest,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    pub z_p: u32,
    pub z_g: u32,
    pub m_n: f64,
    pub alpha_n: f64,
    pub beta: f64,
    pub face_width: f64,
    pub b_n: f64,
    pub g: f64,
    pub speed: f64,
    pub m_p: f64,
    pub m_g: f64,
    pub k_mn: f64,
    pub k_ma: f64,
    pub zeta_m: f64,
    pub k_py: f64,
    pub xi_py: f64,
    pub k_gy: f64,
    pub xi_gy: f64,
    pub k_gz: f64,
    pub xi_gz: f64,
    pub k_pz: f64,
    pub xi_pz: f64,
    pub k_plr: f64,
    pub xi_plr: f64,
    pub k_glr: f64,
    pub xi_glr: f64,
    pub k_pt: f64,
    pub k_gt: f64,
    pub phi_k_l: f64,
    pub phi_k_r: f64,
    pub e_m_l: f64,
    pub e_m_r: f64,
    pub e_a_l: f64,
    pub e_a_r: f64,
    pub phi_e_l: f64,
    pub phi_e_r: f64,
    pub mesh_phase: MeshPhase,
    pub mesh_stiffness: MeshStiffness,
    /// Profile shift coefficients x_p, x_g (docs/model.md section 11).
    pub x_p: f64,
    pub x_g: f64,
    /// Basic rack addendum and dedendum coefficients h_aP, h_fP.
    pub h_ap: f64,
    pub h_fp: f64,
    /// Young's moduli E_p, E_g (Pa).
    pub e_p: f64,
    pub e_g: f64,
    /// Web width b_s and rim thickness s_R of the blank (m; 0: a solid blank).
    pub b_s: f64,
    pub s_r: f64,
    /// Polar inertias of the whole wheels J_p, J_g (kg m^2; 0: the solid disc).
    pub j_p: f64,
    pub j_g: f64,
    /// Harmonics of the contact-line series (1..32).
    pub mesh_harmonics: u32,
    pub contact_law: ContactLaw,
    /// Sliding friction at the teeth (docs/model.md section 12).
    pub friction_law: FrictionLaw,
    pub mu: f64,
    /// Dynamic oil viscosity (Pa s), mean roughness Ra (m) and lubricant factor X_L of
    /// `iso14179`.
    pub oil_viscosity: f64,
    pub roughness: f64,
    pub lubricant_factor: f64,
    pub torsional_only: bool,
    pub initial_state: InitialState,
}

/// A parameter that breaks a rule: names the parameter (as in docs/fmi.md) and the rule.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub parameter: &'static str,
    pub message: String,
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "parameter {}: {}", self.parameter, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Largest helix angle accepted, 45 deg, with room for a degree value converted to rad.
const BETA_MAX: f64 = std::f64::consts::FRAC_PI_4 * (1.0 + 1e-12);
/// Largest normal pressure angle accepted, 45 deg (with the same room).
const ALPHA_N_MAX: f64 = std::f64::consts::FRAC_PI_4 * (1.0 + 1e-12);
/// Smallest tooth number accepted.
pub const MIN_TEETH: u32 = 6;

impl Default for Params {
    /// docs/model.md section 8 (the paper's section 3): angles in rad, the speed in rad/s.
    fn default() -> Self {
        Params {
            z_p: 30,
            z_g: 90,
            m_n: 3e-3,
            alpha_n: 20f64.to_radians(),
            beta: 10f64.to_radians(),
            face_width: 60e-3,
            b_n: 0.1e-3,
            g: 9.8,
            speed: 5000.0 * std::f64::consts::PI / 30.0,
            m_p: 5.0,
            m_g: 45.0,
            k_mn: 6e8,
            k_ma: 2e8,
            zeta_m: 0.07,
            k_py: 6.15e9,
            xi_py: 0.008,
            k_gy: 6.15e9,
            xi_gy: 0.008,
            k_gz: 3.03e6,
            xi_gz: 0.008,
            k_pz: 0.0,
            xi_pz: 0.0,
            k_plr: 6.02e10,
            xi_plr: 0.1,
            k_glr: 6.02e10,
            xi_glr: 0.1,
            k_pt: 0.0,
            k_gt: 0.0,
            phi_k_l: 0.0,
            phi_k_r: 0.0,
            e_m_l: 0.0,
            e_m_r: 0.0,
            e_a_l: 0.0,
            e_a_r: 0.0,
            phi_e_l: 0.0,
            phi_e_r: 0.0,
            mesh_phase: MeshPhase::Angle,
            mesh_stiffness: MeshStiffness::Given,
            x_p: 0.0,
            x_g: 0.0,
            h_ap: 1.0,
            h_fp: 1.25,
            e_p: 206e9,
            e_g: 206e9,
            b_s: 0.0,
            s_r: 0.0,
            j_p: 0.0,
            j_g: 0.0,
            mesh_harmonics: 8,
            contact_law: ContactLaw::Paper,
            friction_law: FrictionLaw::None,
            mu: 0.05,
            oil_viscosity: 0.03,
            roughness: 0.5e-6,
            lubricant_factor: 1.0,
            torsional_only: false,
            initial_state: InitialState::Equilibrium,
        }
    }
}

fn err(parameter: &'static str, message: impl Into<String>) -> ParamError {
    ParamError {
        parameter,
        message: message.into(),
    }
}

impl Params {
    /// Every real parameter with its FMI name, in docs/fmi.md order.
    pub fn reals(&self) -> [(&'static str, f64); 48] {
        [
            ("m_n", self.m_n),
            ("alpha_n", self.alpha_n),
            ("beta", self.beta),
            ("B", self.face_width),
            ("b_n", self.b_n),
            ("g", self.g),
            ("speed", self.speed),
            ("m_p", self.m_p),
            ("m_g", self.m_g),
            ("K_mn", self.k_mn),
            ("K_ma", self.k_ma),
            ("zeta_m", self.zeta_m),
            ("k_py", self.k_py),
            ("xi_py", self.xi_py),
            ("k_gy", self.k_gy),
            ("xi_gy", self.xi_gy),
            ("k_gz", self.k_gz),
            ("xi_gz", self.xi_gz),
            ("k_pz", self.k_pz),
            ("xi_pz", self.xi_pz),
            ("k_plr", self.k_plr),
            ("xi_plr", self.xi_plr),
            ("k_glr", self.k_glr),
            ("xi_glr", self.xi_glr),
            ("k_pt", self.k_pt),
            ("k_gt", self.k_gt),
            ("phi_k_l", self.phi_k_l),
            ("phi_k_r", self.phi_k_r),
            ("e_m_l", self.e_m_l),
            ("e_m_r", self.e_m_r),
            ("e_a_l", self.e_a_l),
            ("e_a_r", self.e_a_r),
            ("phi_e_l", self.phi_e_l),
            ("phi_e_r", self.phi_e_r),
            ("x_p", self.x_p),
            ("x_g", self.x_g),
            ("h_aP", self.h_ap),
            ("h_fP", self.h_fp),
            ("E_p", self.e_p),
            ("E_g", self.e_g),
            ("b_s", self.b_s),
            ("s_R", self.s_r),
            ("J_p", self.j_p),
            ("J_g", self.j_g),
            ("mu", self.mu),
            ("oilViscosity", self.oil_viscosity),
            ("roughness", self.roughness),
            ("lubricantFactor", self.lubricant_factor),
        ]
    }

    /// Rejects values that make no physical sense (docs/fmi.md "Behaviour an importer relies
    /// on"), naming the first offending parameter and its rule.
    ///
    /// Rules (docs/model.md, "Parameter rules"): every real finite; z_p, z_g >= 6;
    /// m_n, B, m_p, m_g, K_mn > 0; 0 < alpha_n <= 45 deg; 0 <= beta <= 45 deg (0 is a
    /// spur pair); 0 <= K_ma < K_mn; b_n >= 0 (0: no backlash); speed >= 0; every support
    /// and coupling stiffness, damping ratio, zeta_m and e_a_i >= 0.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value) in self.reals() {
            if !value.is_finite() {
                return Err(err(name, format!("must be a finite number (got {value})")));
            }
        }
        for (name, z) in [("z_p", self.z_p), ("z_g", self.z_g)] {
            if z < MIN_TEETH {
                return Err(err(
                    name,
                    format!("tooth number must be at least {MIN_TEETH} (got {z})"),
                ));
            }
        }
        for (name, value, what) in [
            ("m_n", self.m_n, "normal module"),
            ("B", self.face_width, "face width"),
            ("m_p", self.m_p, "pinion mass"),
            ("m_g", self.m_g, "gear mass"),
            ("K_mn", self.k_mn, "mean mesh stiffness"),
        ] {
            if value <= 0.0 {
                return Err(err(name, format!("{what} must be > 0 (got {value})")));
            }
        }
        if !(self.alpha_n > 0.0 && self.alpha_n <= ALPHA_N_MAX) {
            return Err(err(
                "alpha_n",
                format!(
                    "normal pressure angle must be in (0, 45] deg (got {} deg)",
                    self.alpha_n.to_degrees()
                ),
            ));
        }
        if !(self.beta >= 0.0 && self.beta <= BETA_MAX) {
            return Err(err(
                "beta",
                format!(
                    "helix angle must be in [0, 45] deg (got {} deg)",
                    self.beta.to_degrees()
                ),
            ));
        }
        if self.k_ma < 0.0 {
            return Err(err(
                "K_ma",
                format!("stiffness amplitude must be >= 0 (got {})", self.k_ma),
            ));
        }
        if self.k_ma >= self.k_mn {
            return Err(err(
                "K_ma",
                format!(
                    "stiffness amplitude must be < K_mn = {} so that the mesh stiffness stays \
                     positive (got {})",
                    self.k_mn, self.k_ma
                ),
            ));
        }
        if self.b_n < 0.0 {
            return Err(err(
                "b_n",
                format!("half backlash must be >= 0 (got {})", self.b_n),
            ));
        }
        if self.speed < 0.0 {
            return Err(err(
                "speed",
                format!("nominal speed must be >= 0 (got {})", self.speed),
            ));
        }
        for (name, value) in [
            ("zeta_m", self.zeta_m),
            ("xi_py", self.xi_py),
            ("xi_gy", self.xi_gy),
            ("xi_gz", self.xi_gz),
            ("xi_pz", self.xi_pz),
            ("xi_plr", self.xi_plr),
            ("xi_glr", self.xi_glr),
        ] {
            if value < 0.0 {
                return Err(err(
                    name,
                    format!("damping ratio must be >= 0 (got {value})"),
                ));
            }
        }
        for (name, value) in [
            ("k_py", self.k_py),
            ("k_gy", self.k_gy),
            ("k_gz", self.k_gz),
            ("k_pz", self.k_pz),
            ("k_plr", self.k_plr),
            ("k_glr", self.k_glr),
            ("k_pt", self.k_pt),
            ("k_gt", self.k_gt),
        ] {
            if value < 0.0 {
                return Err(err(name, format!("stiffness must be >= 0 (got {value})")));
            }
        }
        for (name, value) in [("e_a_l", self.e_a_l), ("e_a_r", self.e_a_r)] {
            if value < 0.0 {
                return Err(err(
                    name,
                    format!("transmission error amplitude must be >= 0 (got {value})"),
                ));
            }
        }
        self.validate_gear_data()?;
        super::friction::Friction::validate(self)?;
        self.validate_derived()
    }
}
