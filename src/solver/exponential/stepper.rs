//! The stepping loop of the exponential method: Krogstad's steps (`coefficients.rs`)
//! under PI control, on a ladder of step sizes whose coefficients are kept, ended
//! exactly at the requested times.

use super::coefficients::{combine, dot, Coefficients};
use super::modal::ModalForm;
use super::{Semilinear, Splitting};
use crate::solver::events::locate;
use crate::solver::{Event, Settings, SolverError, MAX_EVENTS};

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
const KEPT: usize = 24;
/// The substeps of the classical Runge-Kutta method (`search_event`) span at most
/// SUBSTEP / |lambda|max: within its stability on the imaginary axis (2.8), and accurate
/// enough for at most one natural step per call or event.
const SUBSTEP: f64 = 1.0;
/// PI control of an error estimate of order 4 (docs/decisions.md): the exponent of the
/// current error 1/4 - 0.75 beta, of the previous one beta.
const BETA: f64 = 0.08;
const ALPHA: f64 = 0.25 - 0.75 * BETA;
const SAFETY: f64 = 0.8;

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
    kept: Vec<Coefficients<N, K, M>>,
    stats: ExponentialStats,
    /// The event functions at the current time and their sign bits (None: not read).
    g: [f64; MAX_EVENTS],
    signs: Option<u32>,
    /// A located event's time, where the next step ends.
    aim: Option<f64>,
    /// |lambda|max of L (1/s): the substeps to an event are within its stability.
    fastest: f64,
    /// R, the readings of the physical states.
    physical: [[f64; N]; K],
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
                m[0].hypot(m[1]).max(m[3].abs())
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
        if !(t_end.is_finite() && t_end >= self.t) {
            return Err(SolverError::BadTime { t: self.t, t_end });
        }
        if S::N_EVENTS > MAX_EVENTS {
            return Err(SolverError::Settings {
                field: "N_EVENTS",
                message: format!("{} events, at most {MAX_EVENTS}", S::N_EVENTS),
            });
        }
        if self.signs.is_none() {
            sys.events(self.t, &self.r, &mut self.g[..S::N_EVENTS]);
            self.signs = Some(sign_bits(&self.g[..S::N_EVENTS]));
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
                self.fire(sys, crossed, &g_new);
                continue;
            }
            let (h, last) = (rung, false);

            let index = self.coefficients_for(h);
            let c = &self.kept[index];
            let (err, stages, r_end, n_end) = attempt(c, sys, self.t, &self.q, &self.n);
            self.stats.input_evals += 5;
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
            let t_new = if last { t_end } else { self.t + h };
            let mut g_new = [0.0; MAX_EVENTS];
            let mut crossed = 0;
            if S::N_EVENTS > 0 {
                sys.events(t_new, &r_end, &mut g_new[..S::N_EVENTS]);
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
            if S::N_EVENTS > 0 {
                self.fire(sys, crossed, &g_new);
            }
            let log_err = rough_log2(err.max(1e-4));
            let factor = SAFETY * rough_exp2(BETA * self.log_err_prev - ALPHA * log_err);
            self.log_err_prev = log_err;
            self.h = h * factor.clamp(0.2, 5.0);
        }
        Ok(())
    }

    /// From the current time towards `t_hi` (at most one natural step on) by classical
    /// Runge-Kutta substeps of at most 2 / |lambda|max, L's fastest mode (|h lambda| <= 2
    /// lies within its stability on the imaginary axis, 2.8), up to the first substep
    /// whose end shows an event function's new sign; there the crossing is located on
    /// the substep's cubic Hermite interpolant of the readings and the substep taken
    /// again to it. Updates the modal state, the readings and the inputs, and returns the
    /// crossed functions and their values at the end.
    fn search_event<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &S,
        t_hi: f64,
    ) -> (u32, [f64; MAX_EVENTS]) {
        let e = S::N_EVENTS;
        let old = self.signs.unwrap_or(0);
        let span = t_hi - self.t;
        let substeps = (span * self.fastest / SUBSTEP).ceil().max(1.0);
        let h = span / substeps;
        let mut y = self.state();
        let mut f = [0.0; N];
        sys.rhs(self.t, &y, &mut f);
        let (mut t, mut g) = (self.t, self.g);
        let mut evals = 1;
        let mut out = (0, g);
        let mut target = (t + h).min(t_hi);
        // Each pass integrates to `target` and looks for a crossing there; a located
        // crossing whose substep still shows the old sign (the interpolant's error) is
        // searched again from it, within the same substep. Bounded.
        for _ in 0..(substeps as usize + 32) {
            let y_next = rk4(sys, t, &y, &f, target - t);
            let mut f_next = [0.0; N];
            sys.rhs(target, &y_next, &mut f_next);
            evals += 4;
            let r_next = self.physical_readings(&y_next);
            let mut g_next = [0.0; MAX_EVENTS];
            sys.events(target, &r_next, &mut g_next[..e]);
            let crossed = sign_bits(&g_next[..e]) ^ old;
            if crossed == 0 {
                (t, y, f, g) = (target, y_next, f_next, g_next);
                out = (0, g);
                if t >= t_hi {
                    break;
                }
                target = (t + h).min(t_hi);
                if t_hi - target < 1e-3 * h {
                    target = t_hi;
                }
                continue;
            }
            // The first crossing within [t, target].
            let (r0, r1) = (self.physical_readings(&y), r_next);
            let (d0, d1) = (self.physical_readings(&f), self.physical_readings(&f_next));
            let dt = target - t;
            let t_start = t;
            let at = |time: f64| -> [f64; K] {
                let s = (time - t_start) / dt;
                let (h00, h10) = (
                    (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s),
                    s * (1.0 - s) * (1.0 - s),
                );
                let (h01, h11) = (s * s * (3.0 - 2.0 * s), s * s * (s - 1.0));
                std::array::from_fn(|k| {
                    h00 * r0[k] + dt * h10 * d0[k] + h01 * r1[k] + dt * h11 * d1[k]
                })
            };
            let width = (dt * 1e-12).max(4.0 * f64::EPSILON * target.abs());
            let mut first = target;
            let mut scratch = [0.0; MAX_EVENTS];
            for i in (0..e).filter(|i| crossed & (1 << i) != 0) {
                let bracket = locate(
                    |time| {
                        sys.events(time, &at(time), &mut scratch[..e]);
                        scratch[i]
                    },
                    g_next[i] > 0.0,
                    t,
                    g[i],
                    target,
                    g_next[i],
                    width,
                );
                first = first.min(bracket.hi);
            }
            if first >= target || target - first <= width {
                (t, y) = (target, y_next);
                out = (crossed, g_next);
                break;
            }
            let y_first = rk4(sys, t, &y, &f, first - t);
            evals += 3;
            let r_first = self.physical_readings(&y_first);
            let mut g_first = [0.0; MAX_EVENTS];
            sys.events(first, &r_first, &mut g_first[..e]);
            let at_first = sign_bits(&g_first[..e]) ^ old;
            if at_first != 0 {
                (t, y) = (first, y_first);
                out = (at_first, g_first);
                break;
            }
            // Still before the crossing: go on from there to the same target.
            let mut f_first = [0.0; N];
            sys.rhs(first, &y_first, &mut f_first);
            evals += 1;
            (t, y, f, g) = (first, y_first, f_first, g_first);
            out = (0, g);
        }
        self.stats.rhs_evals += evals;
        self.q = std::array::from_fn(|r| dot(&self.form.inverse[r], &y));
        self.r = std::array::from_fn(|k| dot(&self.reading[k], &self.q));
        self.t = t;
        sys.inputs(t, &self.r, &mut self.n);
        self.stats.input_evals += 1;
        out
    }

    /// The readings R y of a physical state (or R y' of its rate).
    fn physical_readings(&self, y: &[f64; N]) -> [f64; K] {
        std::array::from_fn(|k| dot(&self.physical[k], y))
    }

    /// The events `crossed` at the current time (g_new their functions): the system may
    /// switch, and the functions are read anew (the crossed ones keep their new signs,
    /// which a fresh reading at round-off from zero could not tell).
    fn fire<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &mut S,
        crossed: u32,
        g_new: &[f64; MAX_EVENTS],
    ) {
        let e = S::N_EVENTS;
        let new_signs = sign_bits(&g_new[..e]);
        self.g[..e].copy_from_slice(&g_new[..e]);
        self.signs = Some(new_signs);
        if crossed == 0 {
            return;
        }
        self.stats.events += 1;
        let events: Vec<Event> = (0..e)
            .filter(|i| crossed & (1 << i) != 0)
            .map(|index| Event {
                time: self.t,
                index,
                rising: new_signs & (1 << index) != 0,
            })
            .collect();
        let y = self.state();
        if let Some(redefined) = sys.switch(self.t, &y, &events) {
            sys.inputs(self.t, &self.r, &mut self.n);
            let mut fresh = [0.0; MAX_EVENTS];
            sys.events(self.t, &self.r, &mut fresh[..e]);
            let mut signs = new_signs;
            for i in (0..e).filter(|i| redefined & (1 << i) != 0) {
                self.g[i] = fresh[i];
                signs = signs & !(1 << i) | (sign_bits(&fresh[i..i + 1]) << i);
            }
            self.signs = Some(signs);
        }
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

/// One classical Runge-Kutta step of `h` from (t, y), f = rhs(t, y).
fn rk4<S: Semilinear<N, K, M>, const N: usize, const K: usize, const M: usize>(
    sys: &S,
    t: f64,
    y: &[f64; N],
    f: &[f64; N],
    h: f64,
) -> [f64; N] {
    let (mut k2, mut k3, mut k4) = ([0.0; N], [0.0; N], [0.0; N]);
    let stage = |k: &[f64; N], c: f64| -> [f64; N] { std::array::from_fn(|i| y[i] + c * h * k[i]) };
    sys.rhs(t + 0.5 * h, &stage(f, 0.5), &mut k2);
    sys.rhs(t + 0.5 * h, &stage(&k2, 0.5), &mut k3);
    sys.rhs(t + h, &stage(&k3, 1.0), &mut k4);
    std::array::from_fn(|i| y[i] + h / 6.0 * (f[i] + 2.0 * (k2[i] + k3[i]) + k4[i]))
}

/// Bit i set where g_i > 0.
fn sign_bits(g: &[f64]) -> u32 {
    g.iter().enumerate().fold(
        0,
        |bits, (i, &v)| if v > 0.0 { bits | 1 << i } else { bits },
    )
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
