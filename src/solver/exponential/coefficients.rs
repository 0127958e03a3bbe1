//! The exponential method's coefficients for one step size h (docs/model.md section 9,
//! "The exponential method"): Hochbruck and Ostermann's five-stage exponential
//! Runge-Kutta method of stiff order 4, stages at c = 0, 1/2, 1/2, 1, 1/2, contracted
//! onto the few readings the inputs depend on,
//! so that a step needs the readings of the free flow at h/2 and h, a handful of
//! products of size readings x inputs, and the update of the modal state.

use super::modal::ModalForm;
use super::phi::{PhiCombination, PHIS};

/// A combination of phi_0 ... phi_3 at h/2 and h.
const fn phi(half: [f64; 4], full: [f64; 4]) -> PhiCombination {
    PhiCombination {
        half: [half[0], half[1], half[2], half[3], 0.0, 0.0],
        full: [full[0], full[1], full[2], full[3], 0.0, 0.0],
    }
}

const NONE: [f64; 4] = [0.0; 4];
/// e^(hL/2), e^(hL).
const FLOW_HALF: PhiCombination = phi([1.0, 0.0, 0.0, 0.0], NONE);
const FLOW: PhiCombination = phi(NONE, [1.0, 0.0, 0.0, 0.0]);
/// The stages' weights (Hochbruck and Ostermann 2005, the five-stage method of stiff
/// order 4; phi_k,2 = phi_k(Z/2), phi_k = phi_k(Z), Z = hL): a21 = phi_1,2 / 2;
/// a31 = phi_1,2 / 2 - phi_2,2, a32 = phi_2,2; a41 = phi_1 - 2 phi_2, a42 = a43 =
/// phi_2; a52 = a53 = phi_2,2 / 2 - phi_3 + phi_2 / 4 - phi_3,2 / 2, a54 = phi_2,2 / 4
/// - a52, a51 = phi_1,2 / 2 - 2 a52 - a54.
const A21: PhiCombination = phi([0.0, 0.5, 0.0, 0.0], NONE);
const A31: PhiCombination = phi([0.0, 0.5, -1.0, 0.0], NONE);
const A32: PhiCombination = phi([0.0, 0.0, 1.0, 0.0], NONE);
const A41: PhiCombination = phi(NONE, [0.0, 1.0, -2.0, 0.0]);
const A423: PhiCombination = phi(NONE, [0.0, 0.0, 1.0, 0.0]);
const A51: PhiCombination = phi([0.0, 0.5, -0.75, 0.5], [0.0, 0.0, -0.25, 1.0]);
const A523: PhiCombination = phi([0.0, 0.0, 0.5, -0.5], [0.0, 0.0, 0.25, -1.0]);
const A54: PhiCombination = phi([0.0, 0.0, -0.25, 0.5], [0.0, 0.0, -0.25, 1.0]);
/// The solution's: b1 = phi_1 - 3 phi_2 + 4 phi_3, b2 = b3 = 0, b4 = -phi_2 + 4 phi_3,
/// b5 = 4 phi_2 - 8 phi_3.
const B1: PhiCombination = phi(NONE, [0.0, 1.0, -3.0, 4.0]);
const B4: PhiCombination = phi(NONE, [0.0, 0.0, -1.0, 4.0]);
const B5: PhiCombination = phi(NONE, [0.0, 0.0, 4.0, -8.0]);
/// The error estimate against the embedded solution of stiff order 3 with Krogstad's
/// weights on the same stages (b2 = b3 = 2 phi_2 - 4 phi_3, b5 = 0): the difference is
/// h (2 phi_2 - 4 phi_3) (2 n5 - n2 - n3), three inputs at the same mid-step time.
const ERROR: PhiCombination = phi(NONE, [0.0, 0.0, 2.0, -4.0]);
/// The dense output at h/2 (order 3 on n1, n4, n5): b1(1/2) = phi_1,2 / 2 - 3 phi_2,2 / 4
/// + phi_3,2 / 2, b4(1/2) = -phi_2,2 / 4 + phi_3,2 / 2, b5(1/2) = phi_2,2 - phi_3,2.
const MID1: PhiCombination = phi([0.0, 0.5, -0.75, 0.5], NONE);
const MID4: PhiCombination = phi([0.0, 0.0, -0.25, 0.5], NONE);
const MID5: PhiCombination = phi([0.0, 0.0, 1.0, -1.0], NONE);
const PROBE_END: PhiCombination = phi(NONE, [0.0, 0.0, -1.0, 4.0]);
/// The quadrature's error on an input's fourth-degree term n(t + s) = s^4 n''''/24: the
/// exact h^5 phi_5(Z) n'''' against the weights' h^5 (b4 + b5/16)/24 n'''' = h^5
/// (-3/4 phi_2 + 7/2 phi_3)/24 n'''' (Simpson's -1/2880 at Z = 0). Differences of the
/// inputs at one time cannot see it: the inputs' time variation (the stiffness's
/// excitation) shows only across times (docs/decisions.md, "A stiff-aware integrator, 2").
const QUADRATURE: PhiCombination = PhiCombination {
    half: [0.0; PHIS],
    full: [0.0, 0.0, 0.75 / 24.0, -3.5 / 24.0, 0.0, 1.0],
};

/// Everything a step of size `h` needs, in modal coordinates q (`ModalForm`), readings
/// r = R~ q and inputs n (`Semilinear`).
#[derive(Clone, Debug)]
pub struct Coefficients<const N: usize, const K: usize, const M: usize> {
    pub h: f64,
    /// The flow over h: q_i <- diag_i q_i + off_i q_(i^1) (2 x 2 blocks).
    pub flow_diag: [f64; N],
    pub flow_off: [f64; N],
    /// The readings of the free flow at h/2 and h, R~ e^(cZ), transposed (a row per
    /// modal coordinate): the products are sums of rows, whose lanes are independent.
    pub read_half: [[f64; K]; N],
    pub read_full: [[f64; K]; N],
    /// The stages' readings from the inputs, R~ h a_ij(Z) D~, transposed (a row per
    /// input); `_23` applies to n2 + n3.
    pub q21: [[f64; K]; M],
    pub q31: [[f64; K]; M],
    pub q32: [[f64; K]; M],
    pub q41: [[f64; K]; M],
    pub q4_23: [[f64; K]; M],
    pub q51: [[f64; K]; M],
    pub q5_23: [[f64; K]; M],
    pub q54: [[f64; K]; M],
    /// The readings at the step's end, R~ h b_j(Z) D~, transposed.
    pub end1: [[f64; K]; M],
    pub end4: [[f64; K]; M],
    pub end5: [[f64; K]; M],
    /// The update of the state, column per input: h b_j(Z) D~.
    pub w1: [[f64; N]; M],
    pub w4: [[f64; N]; M],
    pub w5: [[f64; N]; M],
    /// w1 + w4 + w5: the update by an input constant over the step.
    pub w_sum: [[f64; N]; M],
    /// The squared error norm of d = 2 n5 - n2 - n3: d^T G d, G the Gram matrix of the
    /// scaled error columns S^-1 V h (2 phi_2 - 4 phi_3)(Z) D~ / sqrt(N).
    pub gram: [[f64; M]; M],
    /// The same for the quadrature's error, applied to h^4 n'''' (`QUADRATURE`).
    pub gram_quadrature: [[f64; M]; M],
}

/// What every coefficient of a step size `h` is made from: phi_0..phi_5 of each block at
/// h/2 and h, computed once, and the products of their combinations with the readings,
/// the directions and the error scales.
struct Builder<'a, const N: usize, const K: usize, const M: usize> {
    form: &'a ModalForm<N>,
    reading: &'a [[f64; N]; K],
    direction: &'a [[f64; N]; M],
    inv_tol: &'a [f64; N],
    h: f64,
    half: Vec<[[f64; 4]; PHIS]>,
    full: Vec<[[f64; 4]; PHIS]>,
}

impl<'a, const N: usize, const K: usize, const M: usize> Builder<'a, N, K, M> {
    fn new(
        form: &'a ModalForm<N>,
        reading: &'a [[f64; N]; K],
        direction: &'a [[f64; N]; M],
        inv_tol: &'a [f64; N],
        h: f64,
    ) -> Self {
        Builder {
            form,
            reading,
            direction,
            inv_tol,
            h,
            half: form.blocks.iter().map(|b| b.phis(0.5, h)).collect(),
            full: form.blocks.iter().map(|b| b.phis(1.0, h)).collect(),
        }
    }

    /// f(hB) of each block.
    fn blocks(&self, f: &PhiCombination) -> Vec<[f64; 4]> {
        self.half
            .iter()
            .zip(&self.full)
            .map(|(ph, pf)| {
                std::array::from_fn(|e| {
                    (0..PHIS)
                        .map(|k| f.half[k] * ph[k][e] + f.full[k] * pf[k][e])
                        .sum()
                })
            })
            .collect()
    }

    /// f(hB) times each direction, times h.
    fn weighted(&self, f: &PhiCombination) -> [[f64; N]; M] {
        let (m, h) = (self.blocks(f), self.h);
        std::array::from_fn(|j| {
            let d = &self.direction[j];
            let mut out = [0.0; N];
            for (k, b) in m.iter().enumerate() {
                let (x0, x1) = (d[2 * k], d[2 * k + 1]);
                out[2 * k] = h * (b[0] * x0 + b[1] * x1);
                out[2 * k + 1] = h * (b[2] * x0 + b[3] * x1);
            }
            out
        })
    }

    /// The readings of each column of `w`, transposed.
    fn read(&self, w: &[[f64; N]; M]) -> [[f64; K]; M] {
        std::array::from_fn(|j| std::array::from_fn(|r| dot(&self.reading[r], &w[j])))
    }

    /// The readings of the free flow f(hB), transposed.
    fn read_flow(&self, f: &PhiCombination) -> [[f64; K]; N] {
        let m = self.blocks(f);
        let mut out = [[0.0; K]; N];
        for (r, row) in self.reading.iter().enumerate() {
            for (k, b) in m.iter().enumerate() {
                let (x0, x1) = (row[2 * k], row[2 * k + 1]);
                out[2 * k][r] = x0 * b[0] + x1 * b[2];
                out[2 * k + 1][r] = x0 * b[1] + x1 * b[3];
            }
        }
        out
    }

    /// The Gram matrix of the error columns h f(Z) D~ in the physical states, scaled.
    fn gram_of(&self, f: &PhiCombination) -> [[f64; M]; M] {
        let scaled: Vec<[f64; N]> = self
            .weighted(f)
            .iter()
            .map(|e| {
                std::array::from_fn(|i| {
                    let v = &self.form.basis[i];
                    self.inv_tol[i] * v.iter().zip(e).map(|(v, x)| v * x).sum::<f64>()
                })
            })
            .collect();
        std::array::from_fn(|a| std::array::from_fn(|b| dot(&scaled[a], &scaled[b]) / N as f64))
    }
}

impl<const N: usize, const K: usize, const M: usize> Coefficients<N, K, M> {
    /// `reading`: R~ = R V (K x N); `direction`: the columns of D~ = V^-1 D; `inv_tol`:
    /// 1 / (rtol scale_i) of the physical states.
    pub fn new(
        form: &ModalForm<N>,
        reading: &[[f64; N]; K],
        direction: &[[f64; N]; M],
        inv_tol: &[f64; N],
        h: f64,
    ) -> Self {
        let b = Builder::new(form, reading, direction, inv_tol, h);
        let flow = b.blocks(&FLOW);
        let mut flow_diag = [0.0; N];
        let mut flow_off = [0.0; N];
        for (k, m) in flow.iter().enumerate() {
            flow_diag[2 * k] = m[0];
            flow_off[2 * k] = m[1];
            flow_off[2 * k + 1] = m[2];
            flow_diag[2 * k + 1] = m[3];
        }
        let (w1, w4, w5) = (b.weighted(&B1), b.weighted(&B4), b.weighted(&B5));
        Coefficients {
            h,
            flow_diag,
            flow_off,
            read_half: b.read_flow(&FLOW_HALF),
            read_full: b.read_flow(&FLOW),
            q21: b.read(&b.weighted(&A21)),
            q31: b.read(&b.weighted(&A31)),
            q32: b.read(&b.weighted(&A32)),
            q41: b.read(&b.weighted(&A41)),
            q4_23: b.read(&b.weighted(&A423)),
            q51: b.read(&b.weighted(&A51)),
            q5_23: b.read(&b.weighted(&A523)),
            q54: b.read(&b.weighted(&A54)),
            end1: b.read(&w1),
            end4: b.read(&w4),
            end5: b.read(&w5),
            w_sum: std::array::from_fn(|j| std::array::from_fn(|i| w1[j][i] + w4[j][i] + w5[j][i])),
            w1,
            w4,
            w5,
            gram: b.gram_of(&ERROR),
            gram_quadrature: b.gram_of(&QUADRATURE),
        }
    }
}

/// The candidate estimates that `Exponential::trial` measures (docs/decisions.md, "A
/// stiff-aware integrator, 2"), computed only there: the mid-step dense output's readings
/// from n1, n4, n5, and the Gram matrices of the weights b5 and b4.
pub struct Probe<const K: usize, const M: usize> {
    pub mid1: [[f64; K]; M],
    pub mid4: [[f64; K]; M],
    pub mid5: [[f64; K]; M],
    pub gram_b5: [[f64; M]; M],
    pub gram_b4: [[f64; M]; M],
}

impl<const K: usize, const M: usize> Probe<K, M> {
    pub fn new<const N: usize>(
        form: &ModalForm<N>,
        reading: &[[f64; N]; K],
        direction: &[[f64; N]; M],
        inv_tol: &[f64; N],
        h: f64,
    ) -> Self {
        let b = Builder::new(form, reading, direction, inv_tol, h);
        Probe {
            mid1: b.read(&b.weighted(&MID1)),
            mid4: b.read(&b.weighted(&MID4)),
            mid5: b.read(&b.weighted(&MID5)),
            gram_b5: b.gram_of(&B5),
            gram_b4: b.gram_of(&PROBE_END),
        }
    }
}

/// sqrt(x^T G x), the scaled norm of an error through its Gram matrix.
#[inline(always)]
pub fn gram_norm<const M: usize>(gram: &[[f64; M]; M], x: &[f64; M]) -> f64 {
    let squared: f64 = (0..M).map(|a| x[a] * dot(&gram[a], x)).sum();
    squared.max(0.0).sqrt()
}

#[inline(always)]
pub fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// sum_i x_i rows_i: a product whose lanes (the readings) are independent chains.
#[inline(always)]
pub fn combine<const L: usize, const K: usize>(rows: &[[f64; K]; L], x: &[f64; L]) -> [f64; K] {
    let mut out = [0.0; K];
    for (row, &xi) in rows.iter().zip(x) {
        for (o, r) in out.iter_mut().zip(row) {
            *o += r * xi;
        }
    }
    out
}
