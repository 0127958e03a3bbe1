//! The variation of the mesh stiffness over a mesh period from the total length of the
//! contact lines in the plane of action (docs/model.md section 11, "Variation over a mesh
//! period"): its Fourier series in closed form.

use std::f64::consts::PI;

/// Most harmonics of the series (the parameter `meshHarmonics`, 1..32).
pub const MAX_HARMONICS: usize = 32;

/// sinc(u) = sin(pi u) / (pi u), 1 at 0.
pub fn sinc(u: f64) -> f64 {
    if u == 0.0 {
        1.0
    } else {
        (PI * u).sin() / (PI * u)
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
            let (s, c) = (PI * k * (eps_alpha + eps_beta)).sin_cos();
            *h = (amplitude * c, amplitude * s);
        }
        ContactLines { harmonics, n }
    }

    /// Amplitude of harmonic k (1-based) relative to the mean, 2 |sinc sinc|.
    pub fn amplitude(&self, k: usize) -> f64 {
        let (a, b) = self.harmonics[k - 1];
        a.hypot(b)
    }

    /// L(phi) / L_mean, one sin_cos per harmonic (the reference the model's recurrence is
    /// tested against).
    pub fn relative(&self, phi: f64) -> f64 {
        let mut l = 1.0;
        for (j, (a, b)) in self.harmonics.iter().enumerate().take(self.n) {
            let (s, c) = (((j + 1) as f64) * phi).sin_cos();
            l += a * c + b * s;
        }
        l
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
