//! The 4th-order continuous extension of one Dormand-Prince step.

use super::tableau::{D1, D3, D4, D5, D6, D7};
use crate::codec::{Reader, Writer};

/// The data of one step that the continuous extension needs: its start and end, the
/// derivatives at both ends and the stages 3 to 6.
pub struct StepData<'a, const N: usize> {
    pub t0: f64,
    pub h: f64,
    pub y0: &'a [f64; N],
    pub y1: &'a [f64; N],
    pub f0: &'a [f64; N],
    pub f1: &'a [f64; N],
    pub stages: [&'a [f64; N]; 4],
}

impl<const N: usize> StepData<'_, N> {
    /// Coefficients of component i: y(theta) = y0 + theta (c0 + (1 - theta) (c1 +
    /// theta (c2 + (1 - theta) c3))).
    #[inline(always)]
    fn coeffs(&self, i: usize) -> [f64; 4] {
        let h = self.h;
        let [k3, k4, k5, k6] = self.stages;
        let dy = self.y1[i] - self.y0[i];
        let slope_start = h * self.f0[i] - dy;
        let slope_end = dy - h * self.f1[i] - slope_start;
        let quartic = h
            * (D1 * self.f0[i]
                + D3 * k3[i]
                + D4 * k4[i]
                + D5 * k5[i]
                + D6 * k6[i]
                + D7 * self.f1[i]);
        [dy, slope_start, slope_end, quartic]
    }

    /// The state at `t` (meant for t within the step; the polynomial extrapolates
    /// otherwise). At theta = 0 and 1 it returns y0 and y1 up to round-off.
    pub fn eval(&self, t: f64) -> [f64; N] {
        let theta = (t - self.t0) / self.h;
        let mut y = [0.0; N];
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = combine(self.y0[i], theta, &self.coeffs(i));
        }
        y
    }

    /// The extension of the first `n` components with its coefficients computed once:
    /// for the many evaluations of locating an event, each then costs 8 flops per
    /// component instead of 25 (bit-identical to `eval`).
    pub fn polynomial(&self, n: usize) -> DensePolynomial<N> {
        let mut p = DensePolynomial {
            t0: self.t0,
            h: self.h,
            y0: [0.0; N],
            coeffs: [[0.0; 4]; N],
        };
        for i in 0..n.min(N) {
            p.y0[i] = self.y0[i];
            p.coeffs[i] = self.coeffs(i);
        }
        p
    }
}

/// The continuous extension of one step, with the coefficients of its first components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensePolynomial<const N: usize> {
    t0: f64,
    h: f64,
    y0: [f64; N],
    coeffs: [[f64; 4]; N],
}

impl<const N: usize> DensePolynomial<N> {
    /// Number of f64 words of `write`.
    pub const WORDS: usize = 2 + 5 * N;

    /// The step it covers: (start, length).
    pub fn span(&self) -> (f64, f64) {
        (self.t0, self.h)
    }

    /// Its exact f64 contents (start, length, y0, coefficients; `WORDS` words), for
    /// saved states.
    pub fn write(&self, w: &mut Writer) {
        w.f64(self.t0).f64(self.h).f64s(&self.y0);
        for c in &self.coeffs {
            w.f64s(c);
        }
    }

    /// The inverse of `write`; refuses non-finite words or a length that is not > 0,
    /// naming `what`.
    pub fn read(r: &mut Reader, what: &str) -> Result<Self, String> {
        let t0 = r.f64(what)?;
        let h = r.f64(what)?;
        if h <= 0.0 {
            return Err(format!("saved {what} is malformed (length {h})"));
        }
        let mut p = DensePolynomial {
            t0,
            h,
            y0: r.f64s::<N>(what)?,
            coeffs: [[0.0; 4]; N],
        };
        for c in p.coeffs.iter_mut() {
            *c = r.f64s::<4>(what)?;
        }
        Ok(p)
    }

    /// The first `n` components at `t` (n at most the `n` it was built with), as
    /// `StepData::eval`; the others are zero. Inlined so that `n`, a constant of the
    /// system, fixes the loop at compile time.
    #[inline(always)]
    pub fn eval(&self, t: f64, n: usize) -> [f64; N] {
        let theta = (t - self.t0) / self.h;
        let mut y = [0.0; N];
        let parts = y.iter_mut().zip(&self.y0).zip(&self.coeffs);
        for ((yi, y0), coeffs) in parts.take(n) {
            *yi = combine(*y0, theta, coeffs);
        }
        y
    }
}

#[inline(always)]
fn combine(y0: f64, theta: f64, [dy, slope_start, slope_end, quartic]: &[f64; 4]) -> f64 {
    let theta1 = 1.0 - theta;
    y0 + theta * (dy + theta1 * (slope_start + theta * (slope_end + theta1 * quartic)))
}
