//! The exponential method's search for contact switches, and its steps that end at one
//! or at a call's end (docs/model.md section 9, "The exponential method"): classical
//! Runge-Kutta substeps on the whole right-hand side, within their stability on L's
//! fastest mode, so that no coefficient set is computed for one odd step size.

use super::coefficients::dot;
use super::stepper::{Exponential, SUBSTEP};
use super::Semilinear;
use crate::solver::events::locate;
use crate::solver::integrator::sign_bits;
use crate::solver::{Event, MAX_EVENTS};

impl<const N: usize, const K: usize, const M: usize> Exponential<N, K, M> {
    /// From the current time towards `t_hi` (at most one natural step on) by classical
    /// Runge-Kutta substeps of at most 2 / |lambda|max, L's fastest mode (|h lambda| <= 2
    /// lies within its stability on the imaginary axis, 2.8), up to the first substep
    /// whose end shows an event function's new sign; there the crossing is located on
    /// the substep's cubic Hermite interpolant of the readings and the substep taken
    /// again to it. Updates the modal state, the readings and the inputs, and returns the
    /// crossed functions and their values at the end.
    pub(super) fn search_event<S: Semilinear<N, K, M>>(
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
        self.remember_search_end();
        self.stats.input_evals += 1;
        out
    }

    /// The readings R y of a physical state (or R y' of its rate).
    fn physical_readings(&self, y: &[f64; N]) -> [f64; K] {
        std::array::from_fn(|k| dot(&self.physical[k], y))
    }

    /// The events `crossed` at the current time (g_new their functions): the system may
    /// switch, and the functions are read anew (the crossed ones keep their new signs,
    /// which a fresh reading at round-off from zero could not tell). Returns whether the
    /// system switched.
    pub(super) fn fire<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &mut S,
        crossed: u32,
        g_new: &[f64; MAX_EVENTS],
    ) -> bool {
        let e = S::N_EVENTS;
        let new_signs = sign_bits(&g_new[..e]);
        self.g[..e].copy_from_slice(&g_new[..e]);
        self.signs = Some(new_signs);
        if crossed == 0 {
            return false;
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
            // The inputs jump at a switch: their history starts again.
            self.history_len = 0;
            self.remember();
            let mut fresh = [0.0; MAX_EVENTS];
            sys.events(self.t, &self.r, &mut fresh[..e]);
            let mut signs = new_signs;
            for i in (0..e).filter(|i| redefined & (1 << i) != 0) {
                self.g[i] = fresh[i];
                signs = signs & !(1 << i) | (sign_bits(&fresh[i..i + 1]) << i);
            }
            self.signs = Some(signs);
            return true;
        }
        false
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
