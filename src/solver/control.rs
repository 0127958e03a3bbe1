//! PI step-size control (Gustafsson; in the form of Hairer & Wanner's DOPRI5).

use crate::math;

/// Gains and limits of the controller. The defaults are tuned on the gear model
/// (see docs/decisions.md, "ODE integrator").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller {
    /// Fraction of the optimal step actually proposed.
    pub safety: f64,
    /// Weight of the previous step's error (the "I" part); 0 gives the classical
    /// controller.
    pub beta: f64,
    /// Largest decrease and increase of the step in one go.
    pub shrink_limit: f64,
    pub grow_limit: f64,
}

impl Default for Controller {
    /// Tuned on the paper's case at rtol 1e-6 (docs/decisions.md, "ODE integrator"): a
    /// stronger I part than DOPRI5's 0.04 smooths the step sequence: about 1% of the
    /// steps are rejected instead of 6%. beta must stay well below 0.11, where the exponent of the
    /// current error (0.2 - 0.75 beta) falls to beta and a run of small errors shrinks
    /// the step without bound.
    fn default() -> Self {
        Controller {
            safety: 0.9,
            beta: 0.08,
            shrink_limit: 0.2,
            grow_limit: 10.0,
        }
    }
}

/// The smallest error the controller remembers: keeps the I part bounded after a step
/// that was far more accurate than needed.
const ERR_FLOOR: f64 = 1e-4;

impl Controller {
    fn alpha(&self) -> f64 {
        // Exponent of the current error: 1/(order + 1) minus the share given to beta.
        0.2 - 0.75 * self.beta
    }

    /// Next step after an accepted step of size `h` with scaled error `err` (<= 1);
    /// `err_prev` is the error of the previous accepted step, updated here.
    /// After a rejection the step may not grow.
    ///
    /// One `exp` of the logarithms, err^-alpha err_prev^beta = exp(beta ln err_prev -
    /// alpha ln err), rather than two `powf`: with the one math library of every platform
    /// (`crate::math`, libm) two `pow` cost 10% more instructions on the paper's case
    /// than glibc's, `exp` and two `ln` less than that (docs/decisions.md, "One math
    /// library on every platform").
    ///
    /// `ln_memo` holds the bits of the last error whose logarithm was taken, and that
    /// logarithm: the previous accepted step's error is this step's `err_prev`, so its
    /// logarithm is taken once, not twice (the same bits: the cache is keyed by the value).
    #[inline(always)]
    pub fn accepted(
        &self,
        h: f64,
        err: f64,
        err_prev: &mut f64,
        ln_memo: &mut (u64, f64),
        after_reject: bool,
    ) -> f64 {
        let err = err.max(ERR_FLOOR);
        let ln_prev = if ln_memo.0 == err_prev.to_bits() {
            ln_memo.1
        } else {
            math::ln(*err_prev)
        };
        let ln_err = math::ln(err);
        *ln_memo = (err.to_bits(), ln_err);
        let exponent = self.beta * ln_prev - self.alpha() * ln_err;
        let gain = self.safety * math::exp(exponent);
        let gain = gain.clamp(self.shrink_limit, self.grow_limit);
        *err_prev = err;
        if after_reject {
            h * gain.min(1.0)
        } else {
            h * gain
        }
    }

    /// Next attempt after a rejected step of size `h` with scaled error `err` (> 1).
    pub fn rejected(&self, h: f64, err: f64) -> f64 {
        let gain = self.safety * math::powf(err, -self.alpha());
        h * gain.max(self.shrink_limit)
    }
}
