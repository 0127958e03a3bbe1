//! One Dormand-Prince step and the choice of the first step size.

use super::integrator::Integrator;
use super::tableau::*;
use super::OdeSystem;

/// The rhs into a stage vector, which the sums after it then read from memory: the
/// optimiser, left to forward the stores, rebuilt the sums' four-wide vectors from the
/// rhs's two-lane registers with shuffles and spills. `black_box` is that barrier, at
/// the cost of one store of the pointer (docs/decisions.md, "Performance").
#[inline(always)]
fn stage<S: OdeSystem<N>, const N: usize>(sys: &S, t: f64, y: &[f64; N], k: &mut [f64; N]) {
    sys.rhs(t, y, k);
    std::hint::black_box(k);
}

impl<const N: usize> Integrator<N> {
    /// One Dormand-Prince step of size h from (t, y) to t1 (= t + h up to round-off):
    /// stages into `k`, the result into `y_new`, `f_new`. Returns the scaled RMS error.
    /// Inlined, with the system's rhs, into each instruction-set variant of `advance_to`.
    #[inline(always)]
    pub(super) fn try_step<S: OdeSystem<N>>(&mut self, sys: &S, h: f64, t1: f64) -> f64 {
        if S::STAGES_IN_A_LOOP {
            self.stages_in_a_loop(sys, h, t1);
        } else {
            let (t, y, k1) = (self.t, &self.y, &self.f);
            let mut tmp = [0.0; N];
            let [k2, k3, k4, k5, k6] = &mut self.k;
            for i in 0..N {
                tmp[i] = y[i] + h * A21 * k1[i];
            }
            stage(sys, t + C2 * h, &tmp, k2);
            for i in 0..N {
                tmp[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
            }
            stage(sys, t + C3 * h, &tmp, k3);
            for i in 0..N {
                tmp[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
            }
            stage(sys, t + C4 * h, &tmp, k4);
            for i in 0..N {
                tmp[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
            }
            stage(sys, t + C5 * h, &tmp, k5);
            for i in 0..N {
                tmp[i] = y[i]
                    + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
            }
            stage(sys, t1, &tmp, k6);
            for i in 0..N {
                self.y_new[i] = y[i]
                    + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
            }
            stage(sys, t1, &self.y_new, &mut self.f_new);
        }
        self.stats.rhs_evals += 6;
        let (k1, [_, k3, k4, k5, k6]) = (&self.f, &self.k);
        // The scaled errors first, in a loop of its own that the compiler vectorises;
        // then four partial sums of their squares: a single running sum is a chain of
        // dependent additions that the compiler may not reorder. Written as one loop with
        // the sums, it stayed scalar and was a third of the integrator's own instructions.
        let f_new = &self.f_new;
        let mut scaled = [0.0; N];
        for i in 0..N {
            scaled[i] = h
                * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * f_new[i])
                * self.inv_tol[i];
        }
        let mut partial = [0.0; 4];
        let quads = scaled.chunks_exact(4);
        let rest = quads.remainder();
        for quad in quads {
            for (p, e) in partial.iter_mut().zip(quad) {
                *p += e * e;
            }
        }
        for e in rest {
            partial[0] += e * e;
        }
        ((partial[0] + partial[1] + (partial[2] + partial[3])) / N as f64).sqrt()
    }

    /// The same stages from one site in a loop, so that a large rhs is inlined once
    /// (`OdeSystem::STAGES_IN_A_LOOP`): each stage's sum is `stages_unrolled`'s, the
    /// same bits.
    #[inline(always)]
    fn stages_in_a_loop<S: OdeSystem<N>>(&mut self, sys: &S, h: f64, t1: f64) {
        let t = self.t;
        let mut tmp = [0.0; N];
        for s in 0..6 {
            let (y, k1) = (&self.y, &self.f);
            let [k2, k3, k4, k5, k6] = &self.k;
            let node = match s {
                0 => {
                    for i in 0..N {
                        tmp[i] = y[i] + h * A21 * k1[i];
                    }
                    t + C2 * h
                }
                1 => {
                    for i in 0..N {
                        tmp[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
                    }
                    t + C3 * h
                }
                2 => {
                    for i in 0..N {
                        tmp[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
                    }
                    t + C4 * h
                }
                3 => {
                    for i in 0..N {
                        tmp[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
                    }
                    t + C5 * h
                }
                4 => {
                    for i in 0..N {
                        tmp[i] = y[i]
                            + h * (A61 * k1[i]
                                + A62 * k2[i]
                                + A63 * k3[i]
                                + A64 * k4[i]
                                + A65 * k5[i]);
                    }
                    t1
                }
                _ => {
                    for i in 0..N {
                        tmp[i] = y[i]
                            + h * (A71 * k1[i]
                                + A73 * k3[i]
                                + A74 * k4[i]
                                + A75 * k5[i]
                                + A76 * k6[i]);
                    }
                    self.y_new = tmp;
                    t1
                }
            };
            let out = if s < 5 {
                &mut self.k[s]
            } else {
                &mut self.f_new
            };
            stage(sys, node, &tmp, out);
        }
    }

    /// Hairer & Wanner's starting step: an explicit Euler guess refined by the second
    /// derivative, in the scaled norm (one extra rhs evaluation).
    pub(super) fn initial_step<S: OdeSystem<N>>(&mut self, sys: &S, t_end: f64) -> f64 {
        let norm = |v: &[f64; N]| {
            let s: f64 = v
                .iter()
                .zip(self.inv_tol.iter())
                .map(|(x, w)| (x * w) * (x * w))
                .sum();
            (s / N as f64).sqrt()
        };
        let span = t_end - self.t;
        let d0 = norm(&self.y);
        let d1 = norm(&self.f);
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6 * span
        } else {
            0.01 * d0 / d1
        };
        if self.settings.h_max > 0.0 {
            h0 = h0.min(self.settings.h_max);
        }
        let y1: [f64; N] = std::array::from_fn(|i| self.y[i] + h0 * self.f[i]);
        let mut f1 = [0.0; N];
        sys.rhs_apart(self.t + h0, &y1, &mut f1);
        self.stats.rhs_evals += 1;
        let mut diff = [0.0; N];
        for i in 0..N {
            diff[i] = f1[i] - self.f[i];
        }
        let d2 = norm(&diff) / h0;
        let curvature = d1.max(d2);
        let h1 = if curvature.is_finite() && curvature > 1e-15 {
            crate::math::powf(0.01 / curvature, 0.2)
        } else {
            (h0 * 1e-3).max(1e-6 * span)
        };
        let mut h = (100.0 * h0).min(h1);
        if self.settings.h_max > 0.0 {
            h = h.min(self.settings.h_max);
        }
        h.max(self.settings.h_min)
    }
}
