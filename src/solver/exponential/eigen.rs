//! The linear algebra of the modal form (`modal.rs`): the rigid motions' null space, the
//! eigenspaces by inverse iteration, with square roots as the only irrational
//! operation, so that the form has the same bits on every platform (docs/decisions.md,
//! "A stiff-aware integrator, 3").

use super::modal::ModalError;
use nalgebra::{Complex, DMatrix};

/// The null space of the rows `rows` of L (those of the accelerations, restricted to
/// the positions' columns, or to both halves), x = scale_x xi, each row normalised so
/// that stiffness and damping rows weigh alike.
pub(super) fn null_space<const N: usize>(
    l: &[[f64; N]; N],
    scale: &[f64; N],
    with_damping: bool,
) -> Vec<nalgebra::DVector<f64>> {
    let n = N / 2;
    let blocks = if with_damping { 2 } else { 1 };
    let mut stacked = DMatrix::from_fn(blocks * n, n, |r, c| {
        l[n + r % n][c + (r / n) * n] * scale[c]
    });
    for mut row in stacked.row_iter_mut() {
        let norm = row.norm();
        if norm > 0.0 {
            row /= norm;
        }
    }
    // The orthogonal complement of the rows' span: the columns of Q past the rank of
    // rows^T P = Q R (column pivots, |R_kk| falling). Householder reflections on real
    // numbers take square roots alone, which are exact on every platform; an SVD's 2 x 2
    // steps would call the platform's hypot (docs/platforms.md, "The same bits").
    let qr = stacked.transpose().col_piv_qr();
    let (q, r) = (qr.q(), qr.r());
    let largest = r[(0, 0)].abs();
    let rank = (0..n.min(r.ncols()))
        .take_while(|&k| r[(k, k)].abs() > 1e-9 * largest)
        .count();
    (rank..n).map(|k| q.column(k).into_owned()).collect()
}

/// |z| by a square root alone (exact everywhere, where `Complex::norm` calls the
/// platform's hypot).
pub(super) fn modulus(z: Complex<f64>) -> f64 {
    (z.re * z.re + z.im * z.im).sqrt()
}

/// The columns `x` made orthonormal by modified Gram-Schmidt, twice (a complex QR's
/// Householder steps would call the platform's hypot).
fn orthonormalized(x: &mut [Vec<Complex<f64>>]) {
    for _ in 0..2 {
        for c in 0..x.len() {
            let (done, rest) = x.split_at_mut(c);
            let column = &mut rest[0];
            for p in done.iter() {
                let dot: Complex<f64> =
                    p.iter().zip(column.iter()).map(|(a, b)| a.conj() * b).sum();
                for (v, q) in column.iter_mut().zip(p) {
                    *v -= q * dot;
                }
            }
            let norm = column
                .iter()
                .map(|v| v.re * v.re + v.im * v.im)
                .sum::<f64>()
                .sqrt();
            for v in column.iter_mut() {
                *v /= norm;
            }
        }
    }
}

/// The rigid motions x (no spring and no damper: a defective double zero each) and the
/// springless ones (a damper but no spring: a simple zero with eigenvector (x; 0)), which
/// must account for the `zeros` eigenvalues.
#[allow(clippy::type_complexity)]
pub(super) fn rigid_motions<const N: usize>(
    l: &[[f64; N]; N],
    scale: &[f64; N],
    zeros: usize,
) -> Result<(Vec<Vec<f64>>, Vec<Vec<f64>>), ModalError> {
    if zeros == 0 {
        return Ok((Vec::new(), Vec::new()));
    }
    let rigid = null_space(l, scale, true);
    let mut springless = Vec::new();
    // The springless directions: K's null space orthogonal to the rigid motions'.
    let mut basis = rigid.clone();
    for x in null_space(l, scale, false) {
        let mut x = x;
        for b in &basis {
            x -= b * b.dot(&x);
        }
        if x.norm() > 1e-6 {
            x /= x.norm();
            basis.push(x.clone());
            springless.push(x);
        }
    }
    if 2 * rigid.len() + springless.len() != zeros {
        return Err(ModalError(format!(
            "{zeros} zero eigenvalues but {} rigid and {} springless motions",
            rigid.len(),
            springless.len()
        )));
    }
    let unscaled = |x: &nalgebra::DVector<f64>| -> Vec<f64> {
        x.iter().zip(scale).map(|(x, s)| x * s).collect()
    };
    Ok((
        rigid.iter().map(unscaled).collect(),
        springless.iter().map(unscaled).collect(),
    ))
}

/// An orthonormal basis of the eigenspace of `a` at `mu` of dimension `s`, by inverse
/// iteration on a block of `s` vectors; each column an eigenvector. The complex shifted
/// system (A - sigma I) x = b is solved in its real form [[A - Re sigma, Im sigma],
/// [-Im sigma, A - Re sigma]] [Re x; Im x] = [Re b; Im b], through the real LU
/// decomposition the equilibrium also uses.
pub(super) fn eigenspace(
    a: &DMatrix<f64>,
    mu: Complex<f64>,
    s: usize,
    largest: f64,
) -> Result<Vec<Vec<Complex<f64>>>, ModalError> {
    let n = a.nrows();
    let shift = mu + Complex::new(1e-10, 1e-10) * largest;
    let real = DMatrix::from_fn(2 * n, 2 * n, |r, c| {
        let (i, j) = (r % n, c % n);
        let diagonal = if i == j { 1.0 } else { 0.0 };
        match (r < n, c < n) {
            (true, true) | (false, false) => a[(i, j)] - shift.re * diagonal,
            (true, false) => shift.im * diagonal,
            (false, true) => -shift.im * diagonal,
        }
    });
    let lu = real.lu();
    // Start vectors spread over every coordinate, different per column.
    let mut x: Vec<Vec<Complex<f64>>> = (0..s)
        .map(|c| {
            (0..n)
                .map(|r| {
                    Complex::new(
                        1.0 + ((r * 7 + c * 13) % 11) as f64 / 11.0,
                        (r + c) as f64 / n as f64,
                    )
                })
                .collect()
        })
        .collect();
    for _ in 0..3 {
        for column in x.iter_mut() {
            let b = nalgebra::DVector::from_fn(2 * n, |r, _| {
                if r < n {
                    column[r].re
                } else {
                    column[r - n].im
                }
            });
            let solved = lu
                .solve(&b)
                .ok_or_else(|| ModalError(format!("singular shift at {mu}")))?;
            for (r, v) in column.iter_mut().enumerate() {
                *v = Complex::new(solved[r], solved[r + n]);
            }
        }
        orthonormalized(&mut x);
    }
    // X^H A X - mu I by plain sums.
    let mut off_squared = 0.0;
    for i in 0..s {
        for j in 0..s {
            let mut entry = Complex::new(0.0, 0.0);
            for r in 0..n {
                let ax: Complex<f64> = (0..n).map(|k| x[j][k] * a[(r, k)]).sum();
                entry += x[i][r].conj() * ax;
            }
            if i == j {
                entry -= mu;
            }
            off_squared += entry.re * entry.re + entry.im * entry.im;
        }
    }
    let off = off_squared.sqrt();
    if off.is_nan() || off > 1e-7 * largest {
        return Err(ModalError(format!(
            "eigenvalue {mu} of multiplicity {s} is not semisimple (|S - mu I| = {off:.1e})"
        )));
    }
    Ok(x)
}
