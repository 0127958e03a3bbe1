//! The exponential method's error estimate beyond its embedded solution, and trial steps
//! for measuring the estimate (docs/decisions.md, "A stiff-aware integrator, 2").

use super::attempt::attempt;
use super::coefficients::{combine, dot, gram_norm, Coefficients, Probe};
use super::stepper::Exponential;
use super::Semilinear;
use crate::solver::MAX_EVENTS;

impl<const N: usize, const K: usize, const M: usize> Exponential<N, K, M> {
    /// One step of `h` from the current state, not taken: its scaled error estimate and
    /// the state it would reach (for measuring the estimate against the true error).
    pub fn trial<S: Semilinear<N, K, M>>(
        &mut self,
        sys: &mut S,
        h: f64,
    ) -> (f64, [f64; N], [f64; 2]) {
        if !self.n_valid {
            sys.inputs(self.t, &self.r, &mut self.n);
            self.n_valid = true;
        }
        let index = self.coefficients_for(h);
        let c = &self.kept[index];
        let mut g = [0.0; MAX_EVENTS];
        let (err, [n4, n5], _, n_end) =
            attempt(c, sys, self.t, &self.q, &self.n, &mut g[..S::N_EVENTS]);
        let q = self.updated(c, &n4, &n5, sys.varying_inputs());
        // Candidates: n(dense output at h/2) - n5, weighted by b5; n_end - n4 by b4.
        let p = Probe::new(&self.form, &self.reading, &self.direction, &self.inv_tol, h);
        let free_half = combine(&c.read_half, &self.q);
        let (a, b, d) = (
            combine(&p.mid1, &self.n),
            combine(&p.mid4, &n4),
            combine(&p.mid5, &n5),
        );
        let r6: [f64; K] = std::array::from_fn(|k| free_half[k] + a[k] + b[k] + d[k]);
        let mut n6 = [0.0; M];
        sys.inputs(self.t + 0.5 * h, &r6, &mut n6);
        let mid = gram_norm(&p.gram_b5, &std::array::from_fn(|j| n6[j] - n5[j]));
        let end = gram_norm(&p.gram_b4, &std::array::from_fn(|j| n_end[j] - n4[j]));
        (
            err,
            std::array::from_fn(|i| dot(&self.form.basis[i], &q)),
            [mid, end],
        )
    }

    /// The scaled error of the quadrature of the inputs' time variation over a step to
    /// `t_new` (inputs `n_new` there): h^5 E(Z) D n'''' (`QUADRATURE` in
    /// `coefficients.rs`), n'''' from the fourth divided difference over the last four
    /// accepted times and the step's end. None until four are remembered.
    #[inline(always)]
    pub(super) fn quadrature_error(
        &self,
        c: &Coefficients<N, K, M>,
        t_new: f64,
        n_new: &[f64; M],
        varying: usize,
    ) -> Option<f64> {
        if self.history_len < 4 {
            return None;
        }
        // The fourth divided difference in Lagrange's form, sum_i n_i / prod_(j != i)
        // (t_i - t_j): one division, and only the inputs that vary (a constant input's
        // difference is zero).
        let x = [
            self.history[0].0,
            self.history[1].0,
            self.history[2].0,
            self.history[3].0,
            t_new,
        ];
        let mut denominators = [1.0; 5];
        for i in 0..5 {
            for j in 0..5 {
                if j != i {
                    denominators[i] *= x[i] - x[j];
                }
            }
        }
        let h = t_new - x[3];
        let all: f64 = denominators.iter().product();
        if !(all.is_finite() && all != 0.0 && h > 0.0) {
            return None;
        }
        let inverse_all = 1.0 / all;
        let h4 = 24.0 * h * h * h * h;
        // 1 / d_i = (prod_(k != i) d_k) / prod d.
        let weights: [f64; 5] = std::array::from_fn(|i| {
            let others: f64 = (0..5)
                .filter(|&k| k != i)
                .map(|k| denominators[k])
                .product();
            h4 * others * inverse_all
        });
        let mut d = [0.0; M];
        for (j, dj) in d.iter_mut().enumerate().take(varying) {
            *dj = (0..4)
                .map(|i| weights[i] * self.history[i].1[j])
                .sum::<f64>()
                + weights[4] * n_new[j];
        }
        Some(gram_norm(&c.gram_quadrature, &d))
    }

    /// Adds the end of a search (a call's end, a crossing) to the history. An end closer
    /// to the last remembered time than half a natural step takes that entry's place:
    /// nearly equal times would make the fourth divided difference all round-off.
    pub(super) fn remember_search_end(&mut self) {
        if self.history_len > 0 {
            let last = self.history[self.history_len - 1].0;
            if self.t - last < 0.5 * self.h {
                self.history_len -= 1;
            }
        }
        self.remember();
    }

    /// Adds the current time and inputs to the history.
    #[inline(always)]
    pub(super) fn remember(&mut self) {
        if self.history_len == 4 {
            self.history.rotate_left(1);
            self.history_len = 3;
        }
        self.history[self.history_len] = (self.t, self.n);
        self.history_len += 1;
    }
}

#[cfg(test)]
mod tests {
    use crate::model::{GearModel, Params, TorqueRamp, Torques};
    use crate::solver::exponential::Exponential;
    use crate::solver::Settings;

    /// For inputs that are a polynomial of degree 4 in time, the divided difference over
    /// unequal times gives their fourth derivative exactly: the quadrature's error equals
    /// the Gram norm of 24 h^4 a, a the leading coefficients.
    #[test]
    fn the_quadrature_error_reads_the_fourth_derivative_over_unequal_times() {
        let model = GearModel::new(Params::default()).unwrap();
        let torques = Torques::default();
        let y0 = model.initial_state(torques).unwrap();
        let (split, _) = model.semilinear(model.modes_of(0.0, &y0), TorqueRamp::constant(torques));
        let settings = Settings {
            rtol: 1e-6,
            scale: model.error_scales(torques),
            h_max: 0.0,
            h_min: 0.0,
            max_steps_per_call: 0,
        };
        let mut exp = Exponential::new(&split, settings, 0.0, &y0).unwrap();
        let lead = [3.0e19, -1.1e19, 0.0, 0.0, 0.0];
        let n = |t: f64| -> [f64; 5] {
            std::array::from_fn(|j| lead[j] * t.powi(4) + 7.0e3 * t * t - 2.0 * t + 5.0)
        };
        let times = [0.0, 1.1e-5, 2.9e-5, 4.0e-5];
        for &t in &times {
            exp.t = t;
            exp.n = n(t);
            exp.remember();
        }
        let h = 1.6e-5;
        let index = exp.coefficients_for(h);
        let c = exp.kept[index].clone();
        let got = exp
            .quadrature_error(&c, times[3] + h, &n(times[3] + h), 5)
            .unwrap();
        let d: [f64; 5] = std::array::from_fn(|j| 24.0 * h.powi(4) * lead[j]);
        let expected = (0..5)
            .map(|a| d[a] * (0..5).map(|b| c.gram_quadrature[a][b] * d[b]).sum::<f64>())
            .sum::<f64>()
            .sqrt();
        assert!(expected > 1e-3, "a test that can fail: {expected:e}");
        assert!(
            (got / expected - 1.0).abs() < 1e-6,
            "quadrature error {got:e} against {expected:e}"
        );
        // Fewer than four remembered times: no estimate.
        exp.history_len = 3;
        assert!(exp
            .quadrature_error(&c, times[3] + h, &n(times[3] + h), 5)
            .is_none());
    }
}
