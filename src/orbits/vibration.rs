//! The vibration coordinates (docs/orbits.md, "Vibration coordinates"): the state
//! without the motions along which no spring, damper or mesh acts, namely the rigid
//! rolling of each torsional chain and the pinion's free axial float
//! (docs/model.md section 5). Under `meshPhase = time` the forces do not change along
//! them, so the flow commutes with a shift of them; their momenta are first integrals.
//! A periodic orbit is a fixed point of the flow in the rest of the state space; the
//! trivial directions give Floquet multipliers 1, reported apart.

use super::saltation::Matrix;
use super::OrbitError;
use crate::model::{ContactMode, GearModel, GEAR, N_DOF, N_STATES, PINION, ROTATION};
use nalgebra::{DMatrix, DVector, SMatrix};

type Square = SMatrix<f64, N_DOF, N_DOF>;

/// Relative size below which a singular value of the scaled stiffness and damping
/// marks a direction without either.
const NULL_TOLERANCE: f64 = 1e-9;

/// The split of the state into the trivial directions and their complement, in the
/// state scales (`GearModel::state_scales`): with xi = y / scale, the complement's
/// coordinates are r = B^T G xi (positions and velocities alike), G the projector that
/// removes the trivial directions orthogonally in the kinetic energy's metric.
#[derive(Clone, Debug)]
pub struct VibrationCoordinates {
    scale: [f64; N_STATES],
    /// The trivial directions, orthonormal in the metric W (N^T W N = I), 12 x n0.
    null: DMatrix<f64>,
    /// W = diag(m_k scale_k^2), the kinetic energy's metric in the scaled coordinates.
    metric: DVector<f64>,
    projector: Square,
    /// Orthonormal basis of the complement, 12 x (12 - n0).
    basis: DMatrix<f64>,
    /// r_b / R_b: the gear's rolling speed per pinion speed.
    ratio: f64,
}

impl VibrationCoordinates {
    pub fn new(model: &GearModel) -> Result<Self, OrbitError> {
        if model.params().torsional_only {
            return Err(OrbitError::Unsupported(
                "torsionalOnly (its locked coordinates are not vibration coordinates)".into(),
            ));
        }
        super::refuse_friction(model)?;
        let scale = model.state_scales();
        let w_n = model.geometry().w_n;
        // Stiffness and damping in contact (every support and the mesh), scaled.
        let j = model.jacobian_in([ContactMode::Drive; 2], 0.0, &[0.0; N_STATES]);
        let stacked = DMatrix::from_fn(2 * N_DOF, N_DOF, |r, c| {
            let (row, col) = (N_DOF + r % N_DOF, c + (r / N_DOF) * N_DOF);
            let per = if r < N_DOF { w_n * w_n } else { w_n };
            j[row][col] * scale[c] / (scale[r % N_DOF] * per)
        });
        let svd = stacked.svd(false, true);
        let v_t = svd.v_t.expect("V requested");
        let largest = svd.singular_values.max();
        let geo = model.geometry();
        let mass = |k: usize| {
            let pinion = PINION.iter().any(|&b| (b..b + 3).contains(&k));
            match (pinion, k % 3 == ROTATION) {
                (true, false) => geo.m_pinion_half,
                (true, true) => geo.j_pinion_half,
                (false, false) => geo.m_gear_half,
                (false, true) => geo.j_gear_half,
            }
        };
        let metric = DVector::from_fn(N_DOF, |k, _| mass(k) * scale[k] * scale[k]);
        let mut null: Vec<DVector<f64>> = Vec::new();
        for (i, s) in svd.singular_values.iter().enumerate() {
            if *s <= NULL_TOLERANCE * largest {
                // Gram-Schmidt in the metric W.
                let mut n = v_t.row(i).transpose();
                for m in &null {
                    let dot = m.component_mul(&metric).dot(&n);
                    n -= m * dot;
                }
                let norm = n.component_mul(&metric).dot(&n).sqrt();
                null.push(n / norm);
            }
        }
        let null = DMatrix::from_columns(&null);
        let w = DMatrix::from_diagonal(&metric);
        let g = DMatrix::identity(N_DOF, N_DOF) - &null * null.transpose() * &w;
        let projector = Square::from_fn(|r, c| g[(r, c)]);
        // The range of G is the Euclidean complement of W N: its basis from the left
        // singular vectors of [W N | 0] with singular value 0, orthogonal to W N to
        // rounding (a basis from G itself, an oblique projector, loses digits).
        let mut padded = DMatrix::zeros(N_DOF, N_DOF);
        padded.columns_mut(0, null.ncols()).copy_from(&(&w * &null));
        let psvd = padded.svd(true, false);
        let u = psvd.u.expect("U requested");
        let top = psvd.singular_values.max();
        let columns: Vec<_> = (0..N_DOF)
            .filter(|&i| psvd.singular_values[i] <= 1e-12 * top)
            .map(|i| u.column(i).into_owned())
            .collect();
        if columns.len() + null.ncols() != N_DOF {
            return Err(OrbitError::Unsupported(
                "the trivial directions could not be separated".into(),
            ));
        }
        Ok(VibrationCoordinates {
            scale,
            null,
            metric,
            projector,
            basis: DMatrix::from_columns(&columns),
            ratio: geo.ratio(),
        })
    }

    /// Number of trivial directions of the coordinates (each gives two multipliers 1:
    /// a shift and a drift).
    pub fn trivial_directions(&self) -> usize {
        self.null.ncols()
    }

    /// Dimension of the vibration coordinates: 24 minus twice the trivial directions.
    pub fn dimension(&self) -> usize {
        2 * self.basis.ncols()
    }

    /// The vibration coordinates r of a full state.
    pub fn reduce(&self, y: &[f64; N_STATES]) -> DVector<f64> {
        let n = self.basis.ncols();
        let mut r = DVector::zeros(2 * n);
        for half in 0..2 {
            let mut xi = nalgebra::SVector::<f64, N_DOF>::zeros();
            for k in 0..N_DOF {
                xi[k] = y[half * N_DOF + k] / self.scale[half * N_DOF + k];
            }
            let p = self.projector * xi;
            let p = DVector::from_column_slice(p.as_slice());
            r.rows_mut(half * n, n)
                .copy_from(&(self.basis.transpose() * p));
        }
        r
    }

    /// The full state with vibration coordinates `r` and no trivial part (SI).
    pub fn vibration_state(&self, r: &DVector<f64>) -> [f64; N_STATES] {
        let n = self.basis.ncols();
        let mut y = [0.0; N_STATES];
        for half in 0..2 {
            let xi = &self.basis * r.rows(half * n, n);
            for k in 0..N_DOF {
                y[half * N_DOF + k] = xi[k] * self.scale[half * N_DOF + k];
            }
        }
        y
    }

    /// The rigid rolling of the pair at the pinion speed `speed` (rad/s) at time `t`,
    /// from zero angles at t = 0: the part of the state the vibration coordinates leave
    /// out, as the examples and `Simulation` see it.
    pub fn rigid_rolling(&self, speed: f64, t: f64) -> [f64; N_STATES] {
        let mut y = [0.0; N_STATES];
        for i in 0..2 {
            for (base, rate) in [(PINION[i], speed), (GEAR[i], speed * self.ratio)] {
                y[base + ROTATION] = rate * t;
                y[N_DOF + base + ROTATION] = rate;
            }
        }
        y
    }

    /// The derivative of the vibration coordinates after a flow with respect to those
    /// before it: R M E, with E the embedding of `vibration_state` and R that of `reduce`.
    pub fn reduce_matrix(&self, m: &Matrix) -> DMatrix<f64> {
        let d = self.dimension();
        let columns: Vec<DVector<f64>> = (0..d)
            .map(|c| {
                let mut e = DVector::zeros(d);
                e[c] = 1.0;
                let y = self.vibration_state(&e);
                let my = m * super::saltation::Vector::from_column_slice(&y);
                let my: [f64; N_STATES] = my.as_slice().try_into().expect("24");
                self.reduce(&my)
            })
            .collect();
        DMatrix::from_columns(&columns)
    }

    /// The block of a flow's derivative on the trivial directions (positions, then
    /// velocities, in the metric's coordinates): its eigenvalues are the trivial
    /// multipliers, 1 (a shift stays, a drift adds a shift).
    pub fn trivial_matrix(&self, m: &Matrix) -> DMatrix<f64> {
        let n0 = self.null.ncols();
        let embed = |c: usize| {
            let mut y = [0.0; N_STATES];
            let (half, j) = (c / n0, c % n0);
            for k in 0..N_DOF {
                y[half * N_DOF + k] = self.null[(k, j)] * self.scale[half * N_DOF + k];
            }
            y
        };
        DMatrix::from_fn(2 * n0, 2 * n0, |r, c| {
            let my = m * super::saltation::Vector::from_column_slice(&embed(c));
            let (half, j) = (r / n0, r % n0);
            (0..N_DOF)
                .map(|k| {
                    let xi = my[half * N_DOF + k] / self.scale[half * N_DOF + k];
                    self.null[(k, j)] * self.metric[k] * xi
                })
                .sum()
        })
    }
}
