//! The 4th-order continuous extension of one Dormand-Prince step.

use super::tableau::{D1, D3, D4, D5, D6, D7};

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
    /// The state at `t` (meant for t within the step; the polynomial extrapolates
    /// otherwise). At theta = 0 and 1 it returns y0 and y1 up to round-off.
    pub fn eval(&self, t: f64) -> [f64; N] {
        let theta = (t - self.t0) / self.h;
        let theta1 = 1.0 - theta;
        let h = self.h;
        let [k3, k4, k5, k6] = self.stages;
        let mut y = [0.0; N];
        for i in 0..N {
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
            y[i] = self.y0[i]
                + theta * (dy + theta1 * (slope_start + theta * (slope_end + theta1 * quartic)));
        }
        y
    }
}
