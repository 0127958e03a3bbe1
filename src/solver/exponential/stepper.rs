//! The stepping loop of the exponential method: its steps (`attempt.rs`) under PI
//! control on a ladder of step sizes whose coefficients are kept (`ladder.rs`), the
//! steps to a contact switch or a call's end by the search (`search.rs`).

use super::attempt::attempt;
use super::coefficients::{dot, Coefficients};
use super::ladder::{rough_exp2, rough_log2, rung_below};
use super::modal::ModalForm;
use super::{Semilinear, Splitting};
use crate::solver::integrator::sign_bits;
use crate::solver::{check_call, Settings, SolverError, MAX_EVENTS};

/// Coefficient sets kept: the ladder's last used rungs and the last exact final steps.
const KEPT: usize = 24;
/// The substeps of the classical Runge-Kutta method (`search_event`) span at most
/// SUBSTEP / |lambda|max: within its stability on the imaginary axis (2.8), and accurate
/// enough for at most one natural step per call or event.
pub(super) const SUBSTEP: f64 = 1.0;
/// PI control of an error estimate of order 4 (docs/decisions.md): the exponent of the
/// current error 1/4 - 0.75 beta, of the previous one beta.
const BETA: f64 = 0.08;
const ALPHA: f64 = 0.25 - 0.75 * BETA;
const SAFETY: f64 = 0.8;
/// The next step is the smallest of the controller's proposals after the last WINDOW
/// accepted steps, so that it does not grow again right after a phase of the mesh
/// period that asked for short steps: at the same steps a period this gives the forces
/// of uniform steps, a third of the error of the proposal alone (docs/decisions.md, "A
/// stiff-aware integrator, 3").
const WINDOW: usize = 3;

/// What the integrator has done.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExponentialStats {
    pub steps: u64,
    pub rejected: u64,
    /// Evaluations of the inputs n(t, r).
    pub input_evals: u64,
    /// Coefficient sets computed (`Coefficients::new`).
    pub coefficient_sets: u64,
    /// Located events (steps ended at them).
    pub events: u64,
    /// Steps not taken because an event function changed sign within them.
    pub cut: u64,
    /// Steps ended at a located crossing.
    pub aimed: u64,
    /// Evaluations of the whole right-hand side (steps to an event).
    pub rhs_evals: u64,
}

#[derive(Clone, Debug)]
pub struct Exponential<const N: usize, const K: usize, const M: usize> {
    pub(super) settings: Settings<N>,
    pub(super) form: ModalForm<N>,
    /// R~ = R V and the columns of D~ = V^-1 D.
    pub(super) reading: [[f64; N]; K],
    pub(super) direction: [[f64; N]; M],
    pub(super) inv_tol: [f64; N],
    pub(super) t: f64,
    /// The modal state, its readings and the inputs there (first stage of the next step).
    pub(super) q: [f64; N],
    pub(super) r: [f64; K],
    pub(super) n: [f64; M],
    pub(super) n_valid: bool,
    pub(super) h: f64,
    /// log2 of the previous accepted step's error (floored at 1e-4; `rough_log2`).
    pub(super) log_err_prev: f64,
    pub(super) kept: Vec<Coefficients<N, K, M>>,
    pub(super) stats: ExponentialStats,
    /// The event functions at the current time and their sign bits (None: not read).
    pub(super) g: [f64; MAX_EVENTS],
    pub(super) signs: Option<u32>,
    /// A located event's time, where the next step ends.
    pub(super) aim: Option<f64>,
    /// |lambda|max of L (1/s): the substeps to an event are within its stability.
    pub(super) fastest: f64,
    /// R, the readings of the physical states.
    pub(super) physical: [[f64; N]; K],
    /// The last accepted times and inputs there, oldest first, up to the current one
    /// (`history_len` valid): the inputs' fourth derivative along time, for the estimate
    /// of the quadrature's error (`quadrature_error`). Cleared at a switch.
    pub(super) history: [(f64, [f64; M]); 4],
    pub(super) history_len: usize,
    /// The controller's proposals after the last WINDOW accepted steps (`proposal_count`
    /// made): the next step is their smallest.
    pub(super) proposals: [f64; WINDOW],
    pub(super) proposal_count: u64,
    /// A call ends at the first switch of the system (`Semilinear::switch` changed it).
    pub(super) stop_at_switch: bool,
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
        let form: ModalForm<N> = ModalForm::new(&split.linear, &settings.scale).map_err(|e| {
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
        let fastest = form
            .blocks
            .iter()
            .map(|b| {
                let m = b.matrix();
                (m[0] * m[0] + m[1] * m[1]).sqrt().max(m[3].abs())
            })
            .fold(0.0, f64::max);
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
            kept: Vec::with_capacity(KEPT),
            stats: ExponentialStats::default(),
            g: [0.0; MAX_EVENTS],
            signs: None,
            aim: None,
            fastest,
            physical: split.readings,
            history: [(0.0, [0.0; M]); 4],
            history_len: 0,
            proposals: [0.0; WINDOW],
            proposal_count: 0,
            stop_at_switch: false,
        })
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn stats(&self) -> ExponentialStats {
        self.stats
    }

    /// A fresh set of coefficients for a step of `h` (what a step size the ladder does not
    /// keep costs; the benchmark times it).
    pub fn coefficients_at(&self, h: f64) -> Coefficients<N, K, M> {
        Coefficients::new(&self.form, &self.reading, &self.direction, &self.inv_tol, h)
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
        sys: &mut S,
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
        sys: &mut S,
        t_end: f64,
    ) -> Result<(), SolverError> {
        self.advance_body(sys, t_end)
    }

    #[inline(always)]
    fn advance_body<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
    ) -> Result<(), SolverError> {
        check_call(self.t, t_end, S::N_EVENTS)?;
        if self.signs.is_none() {
            sys.events(self.t, &self.r, &mut self.g[..S::N_EVENTS]);
            self.signs = Some(sign_bits(&self.g[..S::N_EVENTS]));
        }
        if !self.n_valid {
            sys.inputs(self.t, &self.r, &mut self.n);
            self.stats.input_evals += 1;
            self.n_valid = true;
            self.remember();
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
            let aimed = self.aim.take().filter(|&te| te > self.t && te <= t_end);
            let rung = rung_below(self.h);
            if aimed.is_none() && remaining > rung {
                self.stats.steps += 1;
            }
            if aimed.is_some() || remaining <= rung {
                // A step saw a crossing (the search integrates its span again), or less
                // than a step is left: the classical Runge-Kutta method on the whole
                // right-hand side, in substeps within its stability on L's fastest
                // modes, up to the first crossing or the end (`search_event`): no
                // coefficient set for one odd step size.
                let t_hi = aimed.unwrap_or(t_end);
                self.stats.aimed += u64::from(aimed.is_some());
                let (crossed, g_new) = self.search_event(sys, t_hi);
                if self.fire(sys, crossed, &g_new) && self.stop_at_switch {
                    return Ok(());
                }
                continue;
            }
            let (h, last) = (rung, false);

            let index = self.coefficients_for(h);
            let c = &self.kept[index];
            let mut g_new = [0.0; MAX_EVENTS];
            let (err, stages, r_end, n_end) =
                attempt(c, sys, self.t, &self.q, &self.n, &mut g_new[..S::N_EVENTS]);
            self.stats.input_evals += 5;
            let err = match self.quadrature_error(c, self.t + h, &n_end, sys.varying_inputs()) {
                Some(q) => (err * err + q * q).sqrt(),
                None => err,
            };
            if !(err.is_finite()) {
                self.stats.rejected += 1;
                self.h = h * 0.2;
                continue;
            }
            if err > 1.0 {
                self.stats.rejected += 1;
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
            let q = self.updated(c, &n4, &n5, sys.varying_inputs());
            if !q.iter().all(|v| v.is_finite()) {
                return Err(SolverError::NonFinite { t: self.t });
            }
            let t_new = if last { t_end } else { self.t + h };
            let mut crossed = 0;
            if S::N_EVENTS > 0 {
                crossed = sign_bits(&g_new[..S::N_EVENTS]) ^ self.signs.unwrap_or(0);
                if crossed != 0 {
                    // The step is not taken: the search for the first crossing integrates
                    // the same span again (`search_event`).
                    self.stats.cut += 1;
                    self.aim = Some(t_new);
                    continue;
                }
            }
            self.q = q;
            self.r = r_end;
            self.n = n_end;
            self.t = t_new;
            self.remember();
            let switched = S::N_EVENTS > 0 && self.fire(sys, crossed, &g_new);
            let log_err = rough_log2(err.max(1e-4));
            let factor = SAFETY * rough_exp2(BETA * self.log_err_prev - ALPHA * log_err);
            self.log_err_prev = log_err;
            self.proposals[(self.proposal_count % WINDOW as u64) as usize] =
                h * factor.clamp(0.2, 5.0);
            self.proposal_count += 1;
            let filled = self.proposal_count.min(WINDOW as u64) as usize;
            self.h = self.proposals[..filled]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
            if switched && self.stop_at_switch {
                return Ok(());
            }
        }
        Ok(())
    }

    /// The modal state after a step with coefficients `c` and the inputs of its first,
    /// fourth and fifth stages (the current ones, `n4`, `n5`); inputs `varying`.. are
    /// constant over the step and take their three weights at once.
    #[inline(always)]
    pub(super) fn updated(
        &self,
        c: &Coefficients<N, K, M>,
        n4: &[f64; M],
        n5: &[f64; M],
        varying: usize,
    ) -> [f64; N] {
        let mut q = [0.0; N];
        for (i, qi) in q.iter_mut().enumerate() {
            *qi = c.flow_diag[i] * self.q[i] + c.flow_off[i] * self.q[i ^ 1];
        }
        for j in 0..M {
            if j < varying {
                let (a, b, d) = (self.n[j], n4[j], n5[j]);
                for (i, qi) in q.iter_mut().enumerate() {
                    *qi += c.w1[j][i] * a + c.w4[j][i] * b + c.w5[j][i] * d;
                }
            } else {
                let a = self.n[j];
                for (qi, w) in q.iter_mut().zip(&c.w_sum[j]) {
                    *qi += w * a;
                }
            }
        }
        q
    }

    /// The index in `kept` of the coefficients of step `h`, computed if not kept.
    #[inline(always)]
    pub(super) fn coefficients_for(&mut self, h: f64) -> usize {
        if let Some(i) = self.kept.iter().position(|c| c.h == h) {
            return i;
        }
        self.compute_coefficients(h)
    }

    /// A new coefficient set, kept in place of the oldest (out of the stepping loop's
    /// code: it runs a few times a run).
    #[cold]
    #[inline(never)]
    fn compute_coefficients(&mut self, h: f64) -> usize {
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
