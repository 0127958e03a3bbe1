//! Two f64 lanes as one SSE2 register, for the model's two-lane statements (lane j is
//! helix j): written with it they stay packed, where the compiler's own packing of the
//! same statements on arrays left some of them scalar with shuffles around them
//! (docs/decisions.md, "Performance"). Each operation rounds lane by lane as the scalar
//! one does (no FMA), so a statement gives the bits of the same statement written per
//! helix. Its intrinsics are the `unsafe` kept out of the model.

use std::ops::{Add, Div, Mul, Sub};

#[cfg(target_arch = "x86_64")]
mod imp {
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_and_pd, _mm_castsi128_pd, _mm_cmplt_pd, _mm_cvtsd_f64, _mm_div_pd,
        _mm_max_pd, _mm_min_pd, _mm_movemask_pd, _mm_mul_pd, _mm_set1_epi64x, _mm_set1_pd,
        _mm_set_pd, _mm_shuffle_pd, _mm_sqrt_pd, _mm_sub_pd, _mm_unpackhi_pd, _mm_unpacklo_pd,
    };

    // SAFETY (every `unsafe` here): SSE2 is part of x86-64, so these intrinsics need no
    // run-time check; none of them touches memory.
    #[derive(Clone, Copy, Debug)]
    pub struct Pair(__m128d);

    impl Pair {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Pair {
            Pair(unsafe { _mm_set_pd(b, a) })
        }

        #[inline(always)]
        pub fn splat(x: f64) -> Pair {
            Pair(unsafe { _mm_set1_pd(x) })
        }

        #[inline(always)]
        pub fn to_array(self) -> [f64; 2] {
            unsafe {
                [
                    _mm_cvtsd_f64(self.0),
                    _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0)),
                ]
            }
        }

        /// The lanes exchanged (each helix's partner half).
        #[inline(always)]
        pub fn swap(self) -> Pair {
            Pair(unsafe { _mm_shuffle_pd::<1>(self.0, self.0) })
        }

        /// Lane 0 in both lanes.
        #[inline(always)]
        pub fn splat_low(self) -> Pair {
            Pair(unsafe { _mm_unpacklo_pd(self.0, self.0) })
        }

        /// Lane 1 in both lanes.
        #[inline(always)]
        pub fn splat_high(self) -> Pair {
            Pair(unsafe { _mm_unpackhi_pd(self.0, self.0) })
        }

        #[inline(always)]
        pub fn sqrt(self) -> Pair {
            Pair(unsafe { _mm_sqrt_pd(self.0) })
        }

        /// |lane| < `limit` in both lanes (false for NaN): one packed comparison.
        #[inline(always)]
        pub fn abs_below(self, limit: f64) -> bool {
            unsafe {
                let abs = _mm_and_pd(self.0, _mm_castsi128_pd(_mm_set1_epi64x(i64::MAX)));
                _mm_movemask_pd(_mm_cmplt_pd(abs, _mm_set1_pd(limit))) == 3
            }
        }

        /// |lane| (the sign bit cleared).
        #[inline(always)]
        pub fn abs(self) -> Pair {
            Pair(unsafe { _mm_and_pd(self.0, _mm_castsi128_pd(_mm_set1_epi64x(i64::MAX))) })
        }

        /// The smaller of each lane (`o`'s lane where either is NaN).
        #[inline(always)]
        pub fn min(self, o: Pair) -> Pair {
            Pair(unsafe { _mm_min_pd(self.0, o.0) })
        }

        /// The larger of each lane (`o`'s lane where either is NaN).
        #[inline(always)]
        pub fn max(self, o: Pair) -> Pair {
            Pair(unsafe { _mm_max_pd(self.0, o.0) })
        }

        #[inline(always)]
        pub(super) fn over(self, o: Pair) -> Pair {
            Pair(unsafe { _mm_div_pd(self.0, o.0) })
        }

        #[inline(always)]
        pub(super) fn plus(self, o: Pair) -> Pair {
            Pair(unsafe { _mm_add_pd(self.0, o.0) })
        }

        #[inline(always)]
        pub(super) fn minus(self, o: Pair) -> Pair {
            Pair(unsafe { _mm_sub_pd(self.0, o.0) })
        }

        #[inline(always)]
        pub(super) fn times(self, o: Pair) -> Pair {
            Pair(unsafe { _mm_mul_pd(self.0, o.0) })
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    /// Elsewhere the lanes as an array, left to the compiler.
    #[derive(Clone, Copy, Debug)]
    pub struct Pair([f64; 2]);

    impl Pair {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Pair {
            Pair([a, b])
        }

        #[inline(always)]
        pub fn splat(x: f64) -> Pair {
            Pair([x, x])
        }

        #[inline(always)]
        pub fn to_array(self) -> [f64; 2] {
            self.0
        }

        #[inline(always)]
        pub fn swap(self) -> Pair {
            Pair([self.0[1], self.0[0]])
        }

        #[inline(always)]
        pub fn splat_low(self) -> Pair {
            Pair([self.0[0]; 2])
        }

        #[inline(always)]
        pub fn splat_high(self) -> Pair {
            Pair([self.0[1]; 2])
        }

        #[inline(always)]
        pub fn sqrt(self) -> Pair {
            Pair([self.0[0].sqrt(), self.0[1].sqrt()])
        }

        /// |lane| < `limit` in both lanes (false for NaN).
        #[inline(always)]
        pub fn abs_below(self, limit: f64) -> bool {
            self.0[0].abs() < limit && self.0[1].abs() < limit
        }

        #[inline(always)]
        pub(super) fn plus(self, o: Pair) -> Pair {
            Pair([self.0[0] + o.0[0], self.0[1] + o.0[1]])
        }

        #[inline(always)]
        pub(super) fn minus(self, o: Pair) -> Pair {
            Pair([self.0[0] - o.0[0], self.0[1] - o.0[1]])
        }

        #[inline(always)]
        pub(super) fn times(self, o: Pair) -> Pair {
            Pair([self.0[0] * o.0[0], self.0[1] * o.0[1]])
        }

        #[inline(always)]
        pub(super) fn over(self, o: Pair) -> Pair {
            Pair([self.0[0] / o.0[0], self.0[1] / o.0[1]])
        }

        #[inline(always)]
        pub fn abs(self) -> Pair {
            Pair([self.0[0].abs(), self.0[1].abs()])
        }

        /// As SSE2's minpd: `o`'s lane where either is NaN.
        #[inline(always)]
        pub fn min(self, o: Pair) -> Pair {
            let m = |a: f64, b: f64| if a < b { a } else { b };
            Pair([m(self.0[0], o.0[0]), m(self.0[1], o.0[1])])
        }

        /// As SSE2's maxpd: `o`'s lane where either is NaN.
        #[inline(always)]
        pub fn max(self, o: Pair) -> Pair {
            let m = |a: f64, b: f64| if a > b { a } else { b };
            Pair([m(self.0[0], o.0[0]), m(self.0[1], o.0[1])])
        }
    }
}

pub use imp::Pair;

impl Pair {
    #[inline(always)]
    pub fn from_array(a: [f64; 2]) -> Pair {
        Pair::new(a[0], a[1])
    }

    /// `y[at[0]]`, `y[at[1]]`.
    #[inline(always)]
    pub fn gather(y: &[f64], at: [usize; 2]) -> Pair {
        Pair::new(y[at[0]], y[at[1]])
    }
}

impl Add for Pair {
    type Output = Pair;
    #[inline(always)]
    fn add(self, o: Pair) -> Pair {
        self.plus(o)
    }
}

impl Sub for Pair {
    type Output = Pair;
    #[inline(always)]
    fn sub(self, o: Pair) -> Pair {
        self.minus(o)
    }
}

impl Mul for Pair {
    type Output = Pair;
    #[inline(always)]
    fn mul(self, o: Pair) -> Pair {
        self.times(o)
    }
}

impl Div for Pair {
    type Output = Pair;
    #[inline(always)]
    fn div(self, o: Pair) -> Pair {
        self.over(o)
    }
}

#[cfg(test)]
mod tests {
    use super::Pair;

    #[test]
    fn pair_rounds_lane_by_lane_as_scalars() {
        let (a, b) = ([0.1, -3.7e-9], [7.3, 1.0 / 3.0]);
        let (pa, pb) = (Pair::from_array(a), Pair::from_array(b));
        let bits = |p: Pair| p.to_array().map(f64::to_bits);
        let each = |f: fn(f64, f64) -> f64| [f(a[0], b[0]), f(a[1], b[1])].map(f64::to_bits);
        assert_eq!(bits(pa + pb), each(|x, y| x + y));
        assert_eq!(bits(pa - pb), each(|x, y| x - y));
        assert_eq!(bits(pa * pb), each(|x, y| x * y));
        assert_eq!(bits(pa / pb), each(|x, y| x / y));
        assert_eq!(bits(pa.min(pb)), each(f64::min));
        assert_eq!(bits(pa.max(pb)), each(f64::max));
        assert_eq!(bits(pa.abs()), a.map(|x| x.abs().to_bits()));
        assert_eq!(
            bits(pb.sqrt()),
            [b[0].sqrt(), b[1].sqrt()].map(f64::to_bits)
        );
        assert_eq!(pa.swap().to_array(), [a[1], a[0]]);
        assert_eq!(pa.splat_low().to_array(), [a[0]; 2]);
        assert_eq!(pa.splat_high().to_array(), [a[1]; 2]);
        assert!(pa.abs_below(0.2) && !pa.abs_below(0.1) && !pb.abs_below(7.0));
        assert!(!Pair::new(0.0, f64::NAN).abs_below(1.0) && Pair::splat(-0.5).abs_below(1.0));
        assert_eq!(Pair::splat(2.5).to_array(), [2.5, 2.5]);
        assert_eq!(
            Pair::gather(&[1.0, 2.0, 3.0, 4.0], [0, 3]).to_array(),
            [1.0, 4.0]
        );
    }
}
