//! The variation of the mesh stiffness over a mesh period from the total length of the
//! contact lines in the plane of action (docs/model.md section 11, "Variation over a mesh
//! period"): its Fourier series in closed form.

use crate::math;
use std::f64::consts::PI;

/// Most harmonics of the series (the parameter `meshHarmonics`, 1..32).
pub const MAX_HARMONICS: usize = 32;
/// Most harmonics summed as two polynomials in cos(phi) (`ContactLines::polynomials`).
pub const POLYNOMIAL_HARMONICS: usize = 8;

/// sinc(u) = sin(pi u) / (pi u), 1 at 0.
pub fn sinc(u: f64) -> f64 {
    if u == 0.0 {
        1.0
    } else {
        math::sin(PI * u) / (PI * u)
    }
}

/// L(phi) / L_mean = 1 + sum_k (a_k cos(k phi) + b_k sin(k phi)), k = 1..n: harmonic k is
/// 2 sinc(k eps_alpha) sinc(k eps_beta) cos(k phi - pi k (eps_alpha + eps_beta)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLines {
    /// (a_k, b_k) of harmonic k + 1; only the first `n` are used.
    pub harmonics: [(f64, f64); MAX_HARMONICS],
    pub n: usize,
}

impl ContactLines {
    pub fn new(eps_alpha: f64, eps_beta: f64, n: usize) -> Self {
        let n = n.min(MAX_HARMONICS);
        let mut harmonics = [(0.0, 0.0); MAX_HARMONICS];
        for (j, h) in harmonics.iter_mut().enumerate().take(n) {
            let k = (j + 1) as f64;
            let amplitude = 2.0 * sinc(k * eps_alpha) * sinc(k * eps_beta);
            let (s, c) = math::sin_cos(PI * k * (eps_alpha + eps_beta));
            *h = (amplitude * c, amplitude * s);
        }
        ContactLines { harmonics, n }
    }

    /// Amplitude of harmonic k (1-based) relative to the mean, 2 |sinc sinc|.
    pub fn amplitude(&self, k: usize) -> f64 {
        let (a, b) = self.harmonics[k - 1];
        math::hypot(a, b)
    }

    /// L(phi) / L_mean, one sin_cos per harmonic (the reference the model's recurrence is
    /// tested against).
    pub fn relative(&self, phi: f64) -> f64 {
        let mut l = 1.0;
        for (j, (a, b)) in self.harmonics.iter().enumerate().take(self.n) {
            let (s, c) = math::sin_cos(((j + 1) as f64) * phi);
            l += a * c + b * s;
        }
        l
    }

    /// The series (n <= `POLYNOMIAL_HARMONICS`) as polynomials in x = cos(phi):
    /// L / L_mean - 1 = P(x) + sin(phi) Q(x), since cos(k phi) = T_k(x) and
    /// sin(k phi) = sin(phi) U_(k-1)(x), the Chebyshev polynomials of the first and second
    /// kind, whose monomial coefficients follow T_(k+1) = 2 x T_k - T_(k-1) (and the same
    /// for U from U_0 = 1, U_1 = 2 x). Returns the coefficients of x^0..x^8 of P and
    /// x^0..x^7 of Q (at most 2^7 times a harmonic: no loss of precision at this degree).
    pub fn polynomials(&self) -> ([f64; 9], [f64; 8]) {
        assert!(self.n <= POLYNOMIAL_HARMONICS, "{} harmonics", self.n);
        let (mut p, mut q) = ([0.0; 9], [0.0; 8]);
        // T_(k-1), T_k and U_(k-2), U_(k-1) as monomial coefficients, from k = 1.
        let (mut t_prev, mut t) = ([0.0; 10], [0.0; 10]);
        let (mut u_prev, mut u) = ([0.0; 10], [0.0; 10]);
        t_prev[0] = 1.0;
        t[1] = 1.0;
        u[0] = 1.0;
        for (a, b) in self.harmonics.iter().take(self.n) {
            for m in 0..9 {
                p[m] += a * t[m];
            }
            for m in 0..8 {
                q[m] += b * u[m];
            }
            let next = |x: &[f64; 10], prev: &[f64; 10]| {
                let mut n = [0.0; 10];
                for m in 0..10 {
                    let shifted = if m > 0 { 2.0 * x[m - 1] } else { 0.0 };
                    n[m] = shifted - prev[m];
                }
                n
            };
            let t_next = next(&t, &t_prev);
            let u_next = next(&u, &u_prev);
            (t_prev, t, u_prev, u) = (t, t_next, u, u_next);
        }
        (p, q)
    }

    /// Sum of the harmonics' amplitudes: L / L_mean stays within 1 -+ this.
    pub fn bound(&self) -> f64 {
        (1..=self.n).map(|k| self.amplitude(k)).sum()
    }

    /// The smallest L / L_mean on a grid of 64 points per harmonic (the stiffness must
    /// stay positive, the truncated series of a spur gear overshoots).
    pub fn minimum(&self) -> f64 {
        let m = 64 * self.n.max(1);
        (0..m)
            .map(|i| self.relative(2.0 * PI * i as f64 / m as f64))
            .fold(f64::INFINITY, f64::min)
    }
}
