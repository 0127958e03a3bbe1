//! The model's parameters (MODEL.md section 8), their defaults and their validation.
//! Angles are in rad, the speed in rad/s; every name maps to the FMI parameter of the
//! same name in FMI.md (`K_mn` is `k_mn`, `B` is `face_width`, `phi_k,l` is `phi_k_l`).

use serde::{Deserialize, Serialize};

/// Source of the mesh phase phi_i (MODEL.md section 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshPhase {
    /// phi_i = z_p th_pi: the excitation follows the actual pinion rotation (default).
    Angle,
    /// phi_i = w_h t: fixed excitation frequency at the nominal speed (the paper's form).
    Time,
}

/// Initial state (MODEL.md section 5).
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
    pub damping_in_backlash: bool,
    pub torsional_only: bool,
    pub initial_state: InitialState,
}

/// A parameter that breaks a rule: names the parameter (as in FMI.md) and the rule.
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

impl Default for Params {
    fn default() -> Self {
        todo!("MODEL.md section 8 defaults")
    }
}

impl Params {
    /// Rejects values that make no physical sense (FMI.md "Behaviour an importer relies
    /// on"), naming the first offending parameter and its rule.
    pub fn validate(&self) -> Result<(), ParamError> {
        todo!()
    }
}
