//! One step of the exponential method (docs/model.md section 9, "The exponential
//! method"): the five stages on the readings, the embedded error, the end's readings and
//! inputs.

use super::coefficients::{combine, gram_norm, Coefficients};
use super::Semilinear;

/// One step from (t, q) with readings r and inputs n there: the scaled error, the
/// inputs of stages 4 and 5, and the readings and inputs at the step's end (its event
/// functions in `g_end`).
#[inline(always)]
#[allow(clippy::type_complexity)]
pub(super) fn attempt<S: Semilinear<N, K, M>, const N: usize, const K: usize, const M: usize>(
    c: &Coefficients<N, K, M>,
    sys: &S,
    t: f64,
    q: &[f64; N],
    n1: &[f64; M],
    g_end: &mut [f64],
) -> (f64, [[f64; M]; 2], [f64; K], [f64; M]) {
    let h = c.h;
    let add = |a: [f64; K], b: [f64; K]| -> [f64; K] { std::array::from_fn(|k| a[k] + b[k]) };
    let free_half = combine(&c.read_half, q);
    let free_full = combine(&c.read_full, q);
    let mut n2 = [0.0; M];
    let r2 = add(free_half, combine(&c.q21, n1));
    inputs_of(sys, t + 0.5 * h, &r2, &mut n2);
    let mut n3 = [0.0; M];
    let r3 = add(add(free_half, combine(&c.q31, n1)), combine(&c.q32, &n2));
    inputs_of(sys, t + 0.5 * h, &r3, &mut n3);
    let n23: [f64; M] = std::array::from_fn(|j| n2[j] + n3[j]);
    let mut n4 = [0.0; M];
    let r4 = add(add(free_full, combine(&c.q41, n1)), combine(&c.q4_23, &n23));
    inputs_of(sys, t + h, &r4, &mut n4);
    let mut n5 = [0.0; M];
    let r5 = add(
        add(free_half, combine(&c.q51, n1)),
        add(combine(&c.q5_23, &n23), combine(&c.q54, &n4)),
    );
    inputs_of(sys, t + 0.5 * h, &r5, &mut n5);
    let r_end = add(
        add(free_full, combine(&c.end1, n1)),
        add(combine(&c.end4, &n4), combine(&c.end5, &n5)),
    );
    let mut n_end = [0.0; M];
    sys.inputs_and_events(t + h, &r_end, &mut n_end, g_end);
    let d: [f64; M] = std::array::from_fn(|j| 2.0 * n5[j] - n23[j]);
    (gram_norm(&c.gram, &d), [n4, n5], r_end, n_end)
}

/// The inputs, one copy out of line for the four stages: each copy of the stepping loop
/// (`Exponential::advance_to`) stays some 40 KB smaller, at no measurable cost
/// (docs/decisions.md, "A stiff-aware integrator, 3", "Binary size").
#[inline(never)]
fn inputs_of<S: Semilinear<N, K, M>, const N: usize, const K: usize, const M: usize>(
    sys: &S,
    t: f64,
    r: &[f64; K],
    n: &mut [f64; M],
) {
    sys.inputs(t, r, n)
}
