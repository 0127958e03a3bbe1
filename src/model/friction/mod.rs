//! Sliding friction at the teeth and the power it takes (docs/model.md section 12): the
//! laws, the plane of action of one helix as the friction sees it, and the friction of
//! both helices at an instant, for the right-hand side and the outputs alike.

mod arms;
mod gear;
mod lines;
mod spur;

pub use arms::Arms;
pub use spur::{SpurLines, FRICTION_SWITCHES_PER_HELIX, N_FRICTION_SWITCHES};

use super::involute::Involute;
use super::{ParamError, Params};
use crate::math;
use crate::pair::Pair;
use serde::{Deserialize, Serialize};

/// The friction law (docs/model.md section 12).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrictionLaw {
    /// No friction: the model of the paper (default).
    None,
    /// A constant coefficient `mu`.
    Constant,
    /// ISO/TR 14179-2's mean coefficient (Schlenk): load, sum velocity, viscosity and
    /// roughness.
    Iso14179,
}

/// The friction of both helices at an instant, lane j = helix j (docs/model.md
/// section 12).
#[derive(Clone, Copy, Debug)]
pub struct Frictions {
    /// F_f,i: on the gear's teeth, normal to the plane of action, positive where the
    /// pinion's flank slides faster than the gear's (V_s > 0) (N).
    pub force: Pair,
    /// T_f,pi, T_f,gi: on the pinion and gear halves, in the senses of their rotations
    /// (docs/model.md section 1) (N m).
    pub pinion_torque: Pair,
    pub gear_torque: Pair,
    /// P_f,i = -(T_fp w_p + T_fg w_g) = integral of mu q |V_s| dl >= 0 (W).
    pub loss: Pair,
}

impl Frictions {
    pub fn zero() -> Frictions {
        let zero = Pair::splat(0.0);
        Frictions {
            force: zero,
            pinion_torque: zero,
            gear_torque: zero,
            loss: zero,
        }
    }
}

/// Smallest sum velocity at the pitch point taken in ISO/TR 14179-2's coefficient, where
/// its v^-0.2 would grow without bound (m/s; docs/decisions.md, "Friction").
pub const ISO_SLOWEST_SUM_VELOCITY: f64 = 1.0;

/// The friction of one helix's mesh: the law and the plane of action (docs/model.md
/// section 12). Both helices have the same geometry; their phases differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    pub law: FrictionLaw,
    /// `constant`: mu.
    pub mu: f64,
    /// Transverse base pitch p_bt and length of the path of contact g_alpha (m).
    pub p_bt: f64,
    pub path: f64,
    /// Extent of one contact line along the path, b tan(beta_b) (m; 0 for a spur gear).
    pub spread: f64,
    /// From the pinion's tangency point T1 to the start of the path (m), and T1T2.
    pub start: f64,
    pub tangents: f64,
    pub eps_alpha: f64,
    /// The lines are points of the path (a spur gear): the friction jumps, and the
    /// lines in contact and their sides are held between located switches.
    pub spur: bool,
    /// Lines that can lie on the path at once (helical), ceil((g_alpha + spread) / p_bt).
    pub lines: usize,
    /// `iso14179`: mu = iso_factor (|F| / v_sum)^0.2, v_sum = w_p rho_pC + w_g rho_gC.
    pub iso_factor: f64,
    /// The common case, taken without a branch where the wheels roll forward
    /// (`GearModel::rolls_forward`): the `constant` law on a helical gear of at most
    /// three lines.
    pub common: bool,
    pub rho_pc: f64,
    pub rho_gc: f64,
}

impl Friction {
    pub fn new(p: &Params) -> Friction {
        let g = Involute::new(p);
        let spread = g.b * math::tan(g.beta_b);
        let tangents = g.a_w * math::sin(g.alpha_wt);
        // The kinematic pitch point divides T1T2 as the base radii.
        let rho_pc = tangents * g.r_b[0] / (g.r_b[0] + g.r_b[1]);
        let rho_gc = tangents - rho_pc;
        let rho_red = rho_pc * rho_gc / (rho_pc + rho_gc) / math::cos(g.beta_b);
        // ISO/TR 14179-2's units: F_bt / b in N/mm, v in m/s, rho in mm, eta in mPa s,
        // Ra in um; F_bt = |F| cos(beta_b).
        let iso_factor = 0.048
            * p.lubricant_factor
            * math::powf(p.oil_viscosity * 1e3, -0.05)
            * math::powf(p.roughness * 1e6, 0.25)
            * math::powf(math::cos(g.beta_b) / (g.b * 1e3) / (rho_red * 1e3), 0.2);
        let spur = spread <= 1e-9 * g.p_bt;
        let lines = ((g.g_alpha + spread) / g.p_bt).ceil() as usize;
        Friction {
            common: p.friction_law == FrictionLaw::Constant && !spur && lines <= 3,
            law: p.friction_law,
            mu: p.mu,
            p_bt: g.p_bt,
            path: g.g_alpha,
            spread,
            start: g.flank_start[0],
            tangents,
            eps_alpha: g.eps_alpha,
            spur,
            lines,
            iso_factor,
            rho_pc,
            rho_gc,
        }
    }

    pub fn on(&self) -> bool {
        self.law != FrictionLaw::None
    }

    /// The coefficient of each helix under normal forces `force` and speeds `w_p`, `w_g`.
    #[inline(always)]
    pub fn coefficients(&self, force: Pair, w_p: Pair, w_g: Pair) -> Pair {
        match self.law {
            FrictionLaw::None => Pair::splat(0.0),
            FrictionLaw::Constant => Pair::splat(self.mu),
            FrictionLaw::Iso14179 => self.iso_coefficients(force, w_p, w_g),
        }
    }

    /// ISO/TR 14179-2's coefficient of each helix, out of line: two `powf` of their own.
    #[inline(never)]
    fn iso_coefficients(&self, force: Pair, w_p: Pair, w_g: Pair) -> Pair {
        let v = (w_p * Pair::splat(self.rho_pc) + w_g * Pair::splat(self.rho_gc))
            .max(Pair::splat(ISO_SLOWEST_SUM_VELOCITY));
        let ratio = (force.abs() / v).to_array();
        let k = self.iso_factor;
        Pair::new(k * math::powf(ratio[0], 0.2), k * math::powf(ratio[1], 0.2))
    }

    /// Both helices' friction at line coordinates `sigma` (the phases phi_i + phi_k,i over
    /// 2 pi, docs/model.md section 12), normal forces `force` (of either sign: the
    /// friction takes |F|) and speeds `w_p`, `w_g`;
    /// `held`: the spur lines held since the last switch (used only for a spur gear).
    #[inline(always)]
    pub fn frictions(
        &self,
        sigma: [f64; 2],
        force: Pair,
        w_p: Pair,
        w_g: Pair,
        held: &[SpurLines; 2],
    ) -> Frictions {
        // The friction's magnitude is mu |F|, against the sliding whatever the sign of F:
        // a back-side contact pushes with F < 0, and the paper's law carries a damping
        // force of either sign while the teeth are separated (docs/model.md section 12).
        let mu_f = self.coefficients(force, w_p, w_g) * force.abs();
        if self.spur {
            self.spur_frictions(sigma, mu_f, w_p, w_g, held)
        } else {
            self.helical_frictions(sigma, mu_f, w_p, w_g)
        }
    }

    /// `frictions` on the common path (`common`, the wheels rolling forward).
    #[inline(always)]
    pub fn rolling_frictions(
        &self,
        sigma: [f64; 2],
        force: Pair,
        w_p: Pair,
        w_g: Pair,
    ) -> Frictions {
        let mu_f = Pair::splat(self.mu) * force.abs();
        self.rolling_helical(sigma, mu_f, w_p, w_g)
    }

    /// Refuses a negative or non-finite coefficient, viscosity, roughness or lubricant
    /// factor, naming it (docs/model.md, "Parameter rules").
    pub fn validate(p: &Params) -> Result<(), ParamError> {
        let rules = [
            ("mu", p.mu, "friction coefficient"),
            ("oilViscosity", p.oil_viscosity, "dynamic oil viscosity"),
            ("roughness", p.roughness, "mean roughness Ra"),
            (
                "lubricantFactor",
                p.lubricant_factor,
                "lubricant factor X_L",
            ),
        ];
        for (parameter, value, what) in rules {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError {
                    parameter,
                    message: format!("{what} must be a finite number >= 0 (got {value})"),
                });
            }
        }
        if p.friction_law == FrictionLaw::Iso14179 && p.oil_viscosity == 0.0 {
            return Err(ParamError {
                parameter: "oilViscosity",
                message: "must be > 0 under frictionLaw = iso14179 (its coefficient has \
                          viscosity^-0.05)"
                    .to_owned(),
            });
        }
        Ok(())
    }
}
