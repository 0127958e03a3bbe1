//! The modal form of the linear part L of a first-order mechanical system y = (x, v),
//! x' = v (docs/model.md section 9, "The exponential method"): L V = V B with B block
//! diagonal in 2 x 2 real blocks, one per conjugate pair of eigenvalues, per two real
//! ones, or per rigid motion (a direction that no spring and no damper acts on, whose
//! eigenvalue 0 is double and defective: B = [[0, 1], [0, 0]] on the pair (x; 0),
//! (0; x)). In these coordinates the flow of L, and every phi function of it, is a 2 x 2
//! product per block.

use super::eigen::{eigenspace, modulus, rigid_motions};
use super::phi::{phis, PhiCombination, C64, INV_FACTORIAL, PHIS};
use nalgebra::{Complex, DMatrix};

/// A 2 x 2 block of B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Block {
    /// The pair lambda = re + i im (im > 0) and its conjugate, on the columns (Re v,
    /// Im v) of its eigenvector v: B = [[re, im], [-im, re]].
    Oscillating { re: f64, im: f64 },
    /// Two real eigenvalues, B = diag(a, b).
    Real { a: f64, b: f64 },
    /// A rigid motion, B = [[0, 1], [0, 0]].
    Rigid,
}

impl Block {
    /// B itself, row-major.
    pub fn matrix(&self) -> [f64; 4] {
        match *self {
            Block::Oscillating { re, im } => [re, im, -im, re],
            Block::Real { a, b } => [a, 0.0, 0.0, b],
            Block::Rigid => [0.0, 1.0, 0.0, 0.0],
        }
    }

    /// phi_0(c h B) ... phi_5(c h B), each a 2 x 2 matrix, row-major.
    pub fn phis(&self, c: f64, h: f64) -> [[f64; 4]; PHIS] {
        match *self {
            Block::Oscillating { re, im } => {
                phis(C64::new(c * h * re, c * h * im)).map(|v| [v.re, v.im, -v.im, v.re])
            }
            Block::Real { a, b } => {
                let (pa, pb) = (
                    phis(C64::new(c * h * a, 0.0)),
                    phis(C64::new(c * h * b, 0.0)),
                );
                std::array::from_fn(|k| [pa[k].re, 0.0, 0.0, pb[k].re])
            }
            Block::Rigid => std::array::from_fn(|k| {
                let d = INV_FACTORIAL[k];
                [d, c * h * INV_FACTORIAL[k + 1], 0.0, d]
            }),
        }
    }

    /// f(h B) as a 2 x 2 matrix, row-major, for f a combination of phi functions.
    pub fn apply(&self, f: &PhiCombination, h: f64) -> [f64; 4] {
        match *self {
            Block::Oscillating { re, im } => {
                let v = f.at(C64::new(h * re, h * im));
                [v.re, v.im, -v.im, v.re]
            }
            Block::Real { a, b } => {
                let (fa, fb) = (f.at(C64::new(h * a, 0.0)), f.at(C64::new(h * b, 0.0)));
                [fa.re, 0.0, 0.0, fb.re]
            }
            Block::Rigid => {
                let (d, u) = f.at_rigid(h);
                [d, u, 0.0, d]
            }
        }
    }
}

/// L = V B V^-1.
#[derive(Clone, Debug)]
pub struct ModalForm<const N: usize> {
    pub blocks: Vec<Block>,
    /// V, row-major: y = V q.
    pub basis: [[f64; N]; N],
    /// V^-1: q = V^-1 y.
    pub inverse: [[f64; N]; N],
}

/// Why no modal form was found.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalError(pub String);

/// Eigenvalues closer than this, relative to the largest, are one cluster (the halves
/// of a symmetric gear have equal frequencies).
const CLUSTER: f64 = 1e-9;
/// Eigenvalues below this, relative to the largest, are the rigid motions' zeros.
const ZERO: f64 = 1e-7;

impl<const N: usize> ModalForm<N> {
    /// The modal form of `l` (row-major), whose first N/2 rows must be [0 I]; `scale`:
    /// the states' natural sizes, in which the eigenvectors are computed (in SI units a
    /// basis of positions and velocities is ill-conditioned).
    pub fn new(l: &[[f64; N]; N], scale: &[f64; N]) -> Result<Self, ModalError> {
        let n = N / 2;
        for (r, row) in l.iter().take(n).enumerate() {
            for (c, &v) in row.iter().enumerate() {
                if v != if c == n + r { 1.0 } else { 0.0 } {
                    return Err(ModalError(format!("row {r} is not x' = v")));
                }
            }
        }
        let a = DMatrix::from_fn(N, N, |r, c| l[r][c] * scale[c] / scale[r]);
        let eig = a.complex_eigenvalues();
        let largest = eig.iter().map(|z| modulus(*z)).fold(0.0, f64::max);
        if !(largest.is_finite() && largest > 0.0) {
            return Err(ModalError(format!("eigenvalues not finite: {largest}")));
        }
        let zeros = eig
            .iter()
            .filter(|z| modulus(**z) <= ZERO * largest)
            .count();
        let mut columns: Vec<Vec<f64>> = Vec::with_capacity(N);
        let mut blocks = Vec::with_capacity(n);
        let (rigid, springless) = rigid_motions(l, scale, zeros)?;
        for x in rigid {
            let mut pos = vec![0.0; N];
            let mut vel = vec![0.0; N];
            for i in 0..n {
                pos[i] = x[i] / scale[i];
                vel[n + i] = x[i] / scale[n + i];
            }
            columns.push(pos);
            columns.push(vel);
            blocks.push(Block::Rigid);
        }
        let tol = CLUSTER * largest;
        // Upper half plane and the real axis, the rigid zeros left out.
        let mut upper: Vec<Complex<f64>> = eig
            .iter()
            .copied()
            .filter(|z| modulus(*z) > ZERO * largest && z.im >= -tol)
            .filter(|z| z.im > tol || z.im.abs() <= tol)
            .map(|z| {
                if z.im.abs() <= tol {
                    Complex::new(z.re, 0.0)
                } else {
                    z
                }
            })
            .collect();
        upper.sort_by(|p, q| (p.im, p.re).partial_cmp(&(q.im, q.re)).expect("finite"));
        let mut reals: Vec<(f64, Vec<f64>)> = springless
            .iter()
            .map(|x| {
                let mut pos = vec![0.0; N];
                for i in 0..n {
                    pos[i] = x[i] / scale[i];
                }
                (0.0, pos)
            })
            .collect();
        let mut i = 0;
        while i < upper.len() {
            let mut j = i + 1;
            while j < upper.len() && modulus(upper[j] - upper[i]) <= tol {
                j += 1;
            }
            let mu = upper[i..j].iter().sum::<Complex<f64>>() / (j - i) as f64;
            let vectors = eigenspace(&a, mu, j - i, largest)?;
            for v in vectors {
                if mu.im == 0.0 {
                    reals.push((mu.re, v.iter().map(|z| z.re).collect::<Vec<_>>()));
                } else {
                    columns.push(v.iter().map(|z| z.re).collect());
                    columns.push(v.iter().map(|z| z.im).collect());
                    blocks.push(Block::Oscillating {
                        re: mu.re,
                        im: mu.im,
                    });
                }
            }
            i = j;
        }
        if reals.len() % 2 == 1 {
            return Err(ModalError(format!(
                "{} real eigenvalues (odd)",
                reals.len()
            )));
        }
        for pair in reals.chunks(2) {
            columns.push(pair[0].1.clone());
            columns.push(pair[1].1.clone());
            blocks.push(Block::Real {
                a: pair[0].0,
                b: pair[1].0,
            });
        }
        if columns.len() != N {
            return Err(ModalError(format!(
                "{} basis vectors for {N} states (a defective eigenvalue other than a rigid motion's)",
                columns.len()
            )));
        }
        let v = DMatrix::from_fn(N, N, |r, c| columns[c][r]);
        // Through the LU decomposition the equilibrium also uses (`Matrix::try_inverse`
        // would add its small-size special cases to the library).
        let inv = v
            .clone()
            .lu()
            .try_inverse()
            .ok_or_else(|| ModalError("the modal basis is singular".into()))?;
        check(&blocks, &a, &v, largest)?;
        Ok(ModalForm {
            blocks,
            basis: std::array::from_fn(|r| std::array::from_fn(|c| scale[r] * v[(r, c)])),
            inverse: std::array::from_fn(|r| std::array::from_fn(|c| inv[(r, c)] / scale[c])),
        })
    }
}

/// L V = V B (in the scaled states), column by column, to 1e-10 of (|L| + |lambda|max) |v|.
fn check(
    blocks: &[Block],
    a: &DMatrix<f64>,
    v: &DMatrix<f64>,
    largest: f64,
) -> Result<(), ModalError> {
    let n = a.nrows();
    {
        let mut b = DMatrix::<f64>::zeros(n, n);
        for (k, block) in blocks.iter().enumerate() {
            let m = block.matrix();
            b[(2 * k, 2 * k)] = m[0];
            b[(2 * k, 2 * k + 1)] = m[1];
            b[(2 * k + 1, 2 * k)] = m[2];
            b[(2 * k + 1, 2 * k + 1)] = m[3];
        }
        // The products by plain sums: nalgebra's for dynamic f64 matrices go through
        // matrixmultiply, whose kernels use fused operations where the CPU has them.
        let product = |x: &DMatrix<f64>, y: &DMatrix<f64>| {
            DMatrix::from_fn(n, n, |r, c| {
                (0..n).map(|k| x[(r, k)] * y[(k, c)]).sum::<f64>()
            })
        };
        let residual = product(a, v) - product(v, &b);
        for c in 0..n {
            let scale = (a.norm() + largest) * v.column(c).norm();
            let r = residual.column(c).norm();
            if r.is_nan() || r > 1e-10 * scale {
                return Err(ModalError(format!(
                    "residual {:.1e} of basis vector {c}",
                    r / scale
                )));
            }
        }
        Ok(())
    }
}
