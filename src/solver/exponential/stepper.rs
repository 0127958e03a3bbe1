//! The stepping loop of the exponential method: Krogstad's steps (`coefficients.rs`)
//! under PI control, on a ladder of step sizes whose coefficients are kept, ended
//! exactly at the requested times.

use super::coefficients::{combine, dot, Coefficients};
use super::modal::ModalForm;
use super::{Semilinear, Splitting};
use crate::solver::{Settings, SolverError};

/// Step sizes are 2^(k / 8) s: the controller's choice is rounded down onto this ladder
/// (`rung_below`), so that a run at a steady step reuses a few coefficient sets.
const RUNGS: [f64; 8] = [
    1.0,
    1.0905077326652577,
    1.189207115002721,
    1.2968395546510096,
    1.4142135623730951,
    1.5422108254079407,
    1.6817928305074290,
    1.8340080864093424,
];

/// log2(x) for x > 0 normal, to about 1e-4: the controller's factor needs no more, and
/// this costs a few operations instead of libm's log and exp per step (docs/decisions.md).
fn rough_log2(x: f64) -> f64 {
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as f64 - 1023.0;
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    // log2(m) on [1, 2) through t = (m - 1)/(m + 1): 2/ln2 (t + t^3/3 + t^5/5 + t^7/7).
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    exponent + 2.0 / std::f64::consts::LN_2 * t * (1.0 + t2 * (1.0 / 3.0 + t2 * (0.2 + t2 / 7.0)))
}

/// 2^x for |x| < 1000, to about 1e-7 (`rough_log2`).
fn rough_exp2(x: f64) -> f64 {
    let k = x.floor();
    let f = (x - k) * std::f64::consts::LN_2;
    // e^f on [0, ln 2) by its Taylor series to f^7.
    let mut term = 1.0;
    let mut sum = 1.0;
    for j in 1..8 {
        term *= f / j as f64;
        sum += term;
    }
    sum * f64::from_bits(((k as i64 + 1023) as u64) << 52)
}

/// The largest 2^(k/8) <= h (h > 0, normal): from h's exponent and mantissa.
fn rung_below(h: f64) -> f64 {
    let bits = h.to_bits();
    let exponent = bits & (0x7ff << 52);
    let power = f64::from_bits(exponent);
    let mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    let j = RUNGS.iter().rposition(|&r| r <= mantissa).unwrap_or(0);
    power * RUNGS[j]
}
/// Coefficient sets kept: the ladder's last used rungs and the last exact final steps.
const KEPT: usize = 6;
/// The end of a call is approached in equal steps from this many natural steps away.
const APPROACH: f64 = 64.0;
/// PI control of an error estimate of order 4 (docs/decisions.md): the exponent of the
/// current error 1/4 - 0.75 beta, of the previous one beta.
const BETA: f64 = 0.08;
const ALPHA: f64 = 0.25 - 0.75 * BETA;
const SAFETY: f64 = 0.9;

/// What the integrator has done.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExponentialStats {
    pub steps: u64,
    pub rejected: u64,
    /// Evaluations of the inputs n(t, r).
    pub input_evals: u64,
    /// Coefficient sets computed (`Coefficients::new`).
    pub coefficient_sets: u64,
}

#[derive(Clone, Debug)]
pub struct Exponential<const N: usize, const K: usize, const M: usize> {
    settings: Settings<N>,
    form: ModalForm<N>,
    /// R~ = R V and the columns of D~ = V^-1 D.
    reading: [[f64; N]; K],
    direction: [[f64; N]; M],
    inv_tol: [f64; N],
    t: f64,
    /// The modal state, its readings and the inputs there (first stage of the next step).
    q: [f64; N],
    r: [f64; K],
    n: [f64; M],
    n_valid: bool,
    h: f64,
    /// log2 of the previous accepted step's error (floored at 1e-4; `rough_log2`).
    log_err_prev: f64,
    /// The equal steps the rest of the call is split into: (size, steps left).
    approach: Option<(f64, u32)>,
    kept: Vec<Coefficients<N, K, M>>,
    stats: ExponentialStats,
}

impl<const N: usize, const K: usize, const M: usize> Exponential<N, K, M> {
    pub fn new(
        split: &Splitting<N, K, M>,
        settings: Settings<N>,
        t0: f64,
        y0: &[f64; N],
    ) -> Result<Self, SolverError> {
        settings.validate()?;
        if !(t0.is_finite() && y0.iter().all(|v| v.is_finite())) {
            return Err(SolverError::BadState(
                "non-finite initial time or state".into(),
            ));
        }
        let form = ModalForm::new(&split.linear, &settings.scale).map_err(|e| {
            SolverError::BadState(format!("no modal form of the linear part: {}", e.0))
        })?;
        let reading = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                (0..N)
                    .map(|i| split.readings[r][i] * form.basis[i][c])
                    .sum()
            })
        });
        let direction = std::array::from_fn(|j| {
            std::array::from_fn(|r| {
                (0..N)
                    .map(|i| form.inverse[r][i] * split.directions[j][i])
                    .sum()
            })
        });
        let inv_tol = std::array::from_fn(|i| 1.0 / (settings.rtol * settings.scale[i]));
        let q = std::array::from_fn(|r| dot(&form.inverse[r], y0));
        let r = std::array::from_fn(|k| dot(&reading[k], &q));
        Ok(Exponential {
            settings,
            form,
            reading,
            direction,
            inv_tol,
            t: t0,
            q,
            r,
            n: [0.0; M],
            n_valid: false,
            h: 0.0,
            log_err_prev: rough_log2(1e-4),
            approach: None,
            kept: Vec::with_capacity(KEPT),
            stats: ExponentialStats::default(),
        })
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn stats(&self) -> ExponentialStats {
        self.stats
    }

    /// The modal form of the linear part.
    pub fn form(&self) -> &ModalForm<N> {
        &self.form
    }

    /// The physical state y = V q.
    pub fn state(&self) -> [f64; N] {
        std::array::from_fn(|i| dot(&self.form.basis[i], &self.q))
    }

    /// The readings R y at the current time.
    pub fn readings(&self) -> [f64; K] {
        self.r
    }

    /// Integrates to exactly `t_end`, keeping the step size for the next call. The
    /// stepping loop runs in an AVX copy where the CPU has AVX (the same bits: no fused
    /// operations, the same order of every sum).
    pub fn advance_to<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &S,
        t_end: f64,
    ) -> Result<(), SolverError> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX, checked just above.
            return unsafe { self.advance_avx(sys, t_end) };
        }
        self.advance_body(sys, t_end)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn advance_avx<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &S,
        t_end: f64,
    ) -> Result<(), SolverError> {
        self.advance_body(sys, t_end)
    }

    #[inline(always)]
    fn advance_body<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &S,
        t_end: f64,
    ) -> Result<(), SolverError> {
        if !(t_end.is_finite() && t_end >= self.t) {
            return Err(SolverError::BadTime { t: self.t, t_end });
        }
        if !self.n_valid {
            sys.inputs(self.t, &self.r, &mut self.n);
            self.stats.input_evals += 1;
            self.n_valid = true;
        }
        if self.h == 0.0 {
            // A first step of a thousandth of the span, at most 1 us: the controller
            // grows it within a few steps.
            self.h = ((t_end - self.t) * 1e-3).clamp(1e-12, 1e-6);
        }
        let mut attempts = 0u64;
        while self.t < t_end {
            attempts += 1;
            let limit = self.settings.max_steps_per_call;
            if limit > 0 && attempts > limit {
                return Err(SolverError::TooManySteps {
                    t: self.t,
                    steps: limit,
                });
            }
            if self.settings.h_max > 0.0 {
                self.h = self.h.min(self.settings.h_max);
            }
            let remaining = t_end - self.t;
            // Within APPROACH natural steps of the end, the rest of the call is split
            // into equal steps, kept until the end: calls of one length then reuse one
            // coefficient set instead of a fresh last step each.
            let (h, last) = match self.approach {
                Some((h, left)) if left > 0 => (h, left == 1),
                _ if remaining <= APPROACH * self.h => {
                    let steps = (remaining / self.h).ceil().max(1.0);
                    let h = remaining / steps;
                    self.approach = Some((h, steps as u32));
                    (h, steps == 1.0)
                }
                _ => (rung_below(self.h), false),
            };
            let index = self.coefficients_for(h);
            let c = &self.kept[index];
            let (err, stages, r_end, n_end) = attempt(c, sys, self.t, &self.q, &self.n);
            self.stats.input_evals += 5;
            self.stats.steps += 1;
            if !(err.is_finite()) {
                self.stats.rejected += 1;
                self.approach = None;
                self.h = h * 0.2;
                continue;
            }
            if err > 1.0 {
                self.stats.rejected += 1;
                self.approach = None;
                let factor = (SAFETY * rough_exp2(-0.25 * rough_log2(err))).max(0.2);
                self.h = h * factor;
                if self.h < self.settings.h_min {
                    return Err(SolverError::StepTooSmall {
                        t: self.t,
                        h: self.h,
                        h_min: self.settings.h_min,
                    });
                }
                continue;
            }
            let [n4, n5] = stages;
            let mut q = [0.0; N];
            for i in 0..N {
                q[i] = c.flow_diag[i] * self.q[i] + c.flow_off[i] * self.q[i ^ 1];
            }
            let varying = sys.varying_inputs();
            for j in 0..M {
                if j < varying {
                    let (a, b, d) = (self.n[j], n4[j], n5[j]);
                    for i in 0..N {
                        q[i] += c.w1[j][i] * a + c.w4[j][i] * b + c.w5[j][i] * d;
                    }
                } else {
                    let a = self.n[j];
                    for i in 0..N {
                        q[i] += c.w_sum[j][i] * a;
                    }
                }
            }
            if !q.iter().all(|v| v.is_finite()) {
                return Err(SolverError::NonFinite { t: self.t });
            }
            self.q = q;
            self.r = r_end;
            self.n = n_end;
            self.t = if last { t_end } else { self.t + h };
            if let Some((_, left)) = self.approach.as_mut() {
                *left -= 1;
                if *left == 0 {
                    self.approach = None;
                }
            }
            let log_err = rough_log2(err.max(1e-4));
            let factor = SAFETY * rough_exp2(BETA * self.log_err_prev - ALPHA * log_err);
            self.log_err_prev = log_err;
            self.h = h * factor.clamp(0.2, 5.0);
        }
        Ok(())
    }

    /// The index in `kept` of the coefficients of step `h`, computed if not kept.
    fn coefficients_for(&mut self, h: f64) -> usize {
        if let Some(i) = self.kept.iter().position(|c| c.h == h) {
            return i;
        }
        if self.kept.len() == KEPT {
            self.kept.remove(0);
        }
        self.kept.push(Coefficients::new(
            &self.form,
            &self.reading,
            &self.direction,
            &self.inv_tol,
            h,
        ));
        self.stats.coefficient_sets += 1;
        self.kept.len() - 1
    }
}

/// One step from (t, q) with readings r and inputs n there: the scaled error, the
/// inputs of stages 2 to 4, and the readings and inputs at the step's end.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn attempt<S: Semilinear<N, K, M>, const N: usize, const K: usize, const M: usize>(
    c: &Coefficients<N, K, M>,
    sys: &S,
    t: f64,
    q: &[f64; N],
    n1: &[f64; M],
) -> (f64, [[f64; M]; 2], [f64; K], [f64; M]) {
    let h = c.h;
    let add = |a: [f64; K], b: [f64; K]| -> [f64; K] { std::array::from_fn(|k| a[k] + b[k]) };
    let free_half = combine(&c.read_half, q);
    let free_full = combine(&c.read_full, q);
    let mut n2 = [0.0; M];
    let r2 = add(free_half, combine(&c.q21, n1));
    sys.inputs(t + 0.5 * h, &r2, &mut n2);
    let mut n3 = [0.0; M];
    let r3 = add(add(free_half, combine(&c.q31, n1)), combine(&c.q32, &n2));
    sys.inputs(t + 0.5 * h, &r3, &mut n3);
    let n23: [f64; M] = std::array::from_fn(|j| n2[j] + n3[j]);
    let mut n4 = [0.0; M];
    let r4 = add(add(free_full, combine(&c.q41, n1)), combine(&c.q4_23, &n23));
    sys.inputs(t + h, &r4, &mut n4);
    let mut n5 = [0.0; M];
    let r5 = add(
        add(free_half, combine(&c.q51, n1)),
        add(combine(&c.q5_23, &n23), combine(&c.q54, &n4)),
    );
    sys.inputs(t + 0.5 * h, &r5, &mut n5);
    let r_end = add(
        add(free_full, combine(&c.end1, n1)),
        add(combine(&c.end4, &n4), combine(&c.end5, &n5)),
    );
    let mut n_end = [0.0; M];
    sys.inputs(t + h, &r_end, &mut n_end);
    let d: [f64; M] = std::array::from_fn(|j| 2.0 * n5[j] - n23[j]);
    let err2: f64 = (0..M).map(|a| d[a] * dot(&c.gram[a], &d)).sum();
    (err2.max(0.0).sqrt(), [n4, n5], r_end, n_end)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The controller's logarithm and power against libm's, and the ladder's rungs.
    #[test]
    fn rough_log2_and_exp2_are_close_enough_for_the_controller() {
        for x in [1e-4, 3.7e-3, 0.5, 0.99, 1.0, 1.7, 12.0, 3e5] {
            let e = (rough_log2(x) - x.log2()).abs();
            assert!(e < 1e-4, "log2({x}): {e:e}");
        }
        for x in [-13.2, -1.0, -0.3, 0.0, 0.7, 2.5] {
            let e = (rough_exp2(x) / x.exp2() - 1.0).abs();
            assert!(e < 1e-6, "exp2({x}): {e:e}");
        }
        for h in [1e-6, 1.6e-5, 3.14159e-5] {
            let r = rung_below(h);
            assert!(r <= h && r > h / 1.0906, "rung below {h}: {r}");
            let k = (8.0 * r.log2()).round();
            assert!(
                (r / (k / 8.0).exp2() - 1.0).abs() < 1e-15,
                "{r} is not 2^(k/8)"
            );
        }
    }
}
