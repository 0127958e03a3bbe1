//! The phi functions of the exponential method (docs/model.md section 9, "The exponential
//! method"): phi_0(z) = e^z, phi_{k+1}(z) = (phi_k(z) - 1/k!) / z, evaluated on the 2 x 2
//! blocks of the linear part's modal form (`modal.rs`).

use crate::math;

/// A complex number as (re, im): the modal blocks are real 2 x 2 matrices, and this is
/// all the complex arithmetic they need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct C64 {
    pub re: f64,
    pub im: f64,
}

impl C64 {
    pub const fn new(re: f64, im: f64) -> Self {
        C64 { re, im }
    }
    fn mul(self, o: C64) -> C64 {
        C64::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: C64) -> C64 {
        let d = o.re * o.re + o.im * o.im;
        C64::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn abs(self) -> f64 {
        (self.re * self.re + self.im * self.im).sqrt()
    }
}

/// Below this |z| the phi functions are summed as their Taylor series (the recursion
/// cancels there); above it the recursion loses at most a few bits per order.
const SERIES_BELOW: f64 = 0.5;

/// The phi functions computed: phi_0 ... phi_5 (phi_4 and phi_5 for the estimate of
/// the quadrature's error, `coefficients.rs`).
pub const PHIS: usize = 6;

/// 1/k! for k = 0..6.
pub const INV_FACTORIAL: [f64; 7] = [
    1.0,
    1.0,
    0.5,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
];

/// phi_0(z) ... phi_5(z).
pub fn phis(z: C64) -> [C64; PHIS] {
    if z.abs() < SERIES_BELOW {
        // phi_k(z) = sum_j z^j / (j + k)!: 20 terms reach round-off at |z| = 0.5.
        let mut out = [C64::new(0.0, 0.0); PHIS];
        for (k, o) in out.iter_mut().enumerate() {
            let mut term = C64::new(INV_FACTORIAL[k], 0.0);
            let mut sum = term;
            for j in 1..20 {
                term = term.mul(z);
                term = C64::new(term.re / (j + k) as f64, term.im / (j + k) as f64);
                sum = C64::new(sum.re + term.re, sum.im + term.im);
            }
            *o = sum;
        }
        return out;
    }
    let (s, c) = math::sin_cos(z.im);
    let e = math::exp(z.re);
    let mut out = [C64::new(e * c, e * s); PHIS];
    for k in 0..PHIS - 1 {
        let shifted = C64::new(out[k].re - INV_FACTORIAL[k], out[k].im);
        out[k + 1] = shifted.div(z);
    }
    out
}

/// A function of the step's linear flow: sum_k half_k phi_k(hL/2) + full_k phi_k(hL),
/// the weights of phi_0 ... phi_3 at half the step and at the whole step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhiCombination {
    pub half: [f64; PHIS],
    pub full: [f64; PHIS],
}

impl PhiCombination {
    /// Its value at a complex eigenvalue's h lambda.
    pub fn at(&self, z: C64) -> C64 {
        let (ph, pf) = (phis(C64::new(0.5 * z.re, 0.5 * z.im)), phis(z));
        let mut sum = C64::new(0.0, 0.0);
        for k in 0..PHIS {
            sum.re += self.half[k] * ph[k].re + self.full[k] * pf[k].re;
            sum.im += self.half[k] * ph[k].im + self.full[k] * pf[k].im;
        }
        sum
    }

    /// Its value on a rigid motion's block h [[0, 1], [0, 0]] (nilpotent: phi_k(cN) =
    /// I/k! + cN/(k+1)!): (diagonal, upper entry).
    pub fn at_rigid(&self, h: f64) -> (f64, f64) {
        let (mut diagonal, mut upper) = (0.0, 0.0);
        for k in 0..PHIS {
            diagonal += (self.half[k] + self.full[k]) * INV_FACTORIAL[k];
            upper += (0.5 * self.half[k] + self.full[k]) * h * INV_FACTORIAL[k + 1];
        }
        (diagonal, upper)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series and the recursion agree where they meet, and both match closed forms.
    #[test]
    fn phis_are_continuous_across_the_series_boundary_and_match_closed_forms() {
        for z in [
            C64::new(0.49999, 0.0),
            C64::new(0.3, 0.39),
            C64::new(-0.2, -0.45),
        ] {
            let a = phis(z);
            let b = {
                let (s, c) = math::sin_cos(z.im);
                let e = math::exp(z.re);
                let mut out = [C64::new(e * c, e * s); PHIS];
                for k in 0..PHIS - 1 {
                    out[k + 1] = C64::new(out[k].re - INV_FACTORIAL[k], out[k].im).div(z);
                }
                out
            };
            for k in 0..PHIS {
                let err = C64::new(a[k].re - b[k].re, a[k].im - b[k].im).abs();
                assert!(err < 1e-13 * (1.0 + a[k].abs()), "phi_{k}({z:?}): {err:e}");
            }
        }
        // phi_1(x) = (e^x - 1)/x, phi_2(x) = (e^x - 1 - x)/x^2 at x = -3.
        let x = -3.0f64;
        let p = phis(C64::new(x, 0.0));
        assert!((p[1].re - (x.exp() - 1.0) / x).abs() < 1e-15);
        assert!((p[2].re - (x.exp() - 1.0 - x) / (x * x)).abs() < 1e-15);
        assert!(p[1].im == 0.0);
    }
}
