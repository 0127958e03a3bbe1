//! Shooting for a period-k orbit (docs/orbits.md, "Shooting"): Newton's method on
//! r -> P(r) - r, P the flow over k mesh periods from t = 0 in the vibration
//! coordinates, with the reduced monodromy as the derivative of P; and the orbit's
//! Floquet multipliers, the eigenvalues of that monodromy.

use super::flow::{flow, Flow};
use super::vibration::VibrationCoordinates;
use super::OrbitError;
use crate::model::{GearModel, Torques, N_STATES};
use nalgebra::{Complex, DMatrix, DVector};

/// A periodic orbit and its stability.
#[derive(Clone, Debug)]
pub struct Orbit {
    /// Mesh periods of the orbit (k).
    pub period: usize,
    /// The vibration coordinates at t = 0 (`VibrationCoordinates::reduce`).
    pub coordinates: DVector<f64>,
    /// The state at t = 0 without its trivial part (SI): `x0` of the reports.
    pub vibration: [f64; N_STATES],
    /// The state at t = 0 with the rigid rolling at the nominal speed: where a
    /// `Simulation` starts to follow the orbit.
    pub start: [f64; N_STATES],
    /// The flow over the k periods from `start`, with its segments and switches.
    pub flow: Flow,
    /// The derivative of P in the vibration coordinates.
    pub monodromy: DMatrix<f64>,
    /// Eigenvalues of `monodromy`, by decreasing modulus.
    pub multipliers: Vec<Complex<f64>>,
    /// The trivial multipliers (of the rigid rolling and the float), apart.
    pub trivial: Vec<Complex<f64>>,
    /// max |P(r) - r| at the solution, in the state scales.
    pub residual: f64,
    pub iterations: usize,
}

impl Orbit {
    /// The largest modulus of a multiplier: the orbit is stable below 1.
    pub fn mu_max(&self) -> f64 {
        self.multipliers.first().map_or(0.0, |m| m.norm())
    }
}

/// The shooting problem of one model under constant torques.
#[derive(Clone, Debug)]
pub struct Shooting<'a> {
    pub model: &'a GearModel,
    pub torques: Torques,
    pub coordinates: VibrationCoordinates,
    /// The integrator's relative tolerance for the flow.
    pub rtol: f64,
    /// Newton stops when max |P(r) - r| is below this, in the state scales.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl<'a> Shooting<'a> {
    pub fn new(model: &'a GearModel, torques: Torques) -> Result<Self, OrbitError> {
        Ok(Shooting {
            model,
            torques,
            coordinates: VibrationCoordinates::new(model)?,
            rtol: 1e-11,
            tolerance: 1e-10,
            max_iterations: 20,
        })
    }

    /// The mesh period T = 2 pi / w_h.
    pub fn mesh_period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.model.geometry().w_h
    }

    /// P over `period` mesh periods from vibration coordinates `r`: the orbit's pieces.
    pub fn map(&self, r: &DVector<f64>, period: usize) -> Result<Orbit, OrbitError> {
        let c = &self.coordinates;
        let vibration = c.vibration_state(r);
        let rigid = c.rigid_rolling(self.model.params().speed, 0.0);
        let start: [f64; N_STATES] = std::array::from_fn(|k| vibration[k] + rigid[k]);
        let t1 = period as f64 * self.mesh_period();
        let flow = flow(self.model, self.torques, 0.0, &start, t1, self.rtol)?;
        let monodromy = c.reduce_matrix(&flow.monodromy);
        let residual = (c.reduce(&flow.end) - r).amax();
        let multipliers = by_modulus(monodromy.complex_eigenvalues().iter().copied());
        let trivial = by_modulus(
            c.trivial_matrix(&flow.monodromy)
                .complex_eigenvalues()
                .iter()
                .copied(),
        );
        Ok(Orbit {
            period,
            coordinates: r.clone(),
            vibration,
            start,
            flow,
            monodromy,
            multipliers,
            trivial,
            residual,
            iterations: 0,
        })
    }

    /// Newton's iteration from the state `guess` (any state: its trivial part is
    /// dropped) for an orbit of `period` mesh periods.
    pub fn solve(&self, guess: &[f64; N_STATES], period: usize) -> Result<Orbit, OrbitError> {
        self.solve_from(self.coordinates.reduce(guess), period)
    }

    /// Newton's iteration from vibration coordinates `r`.
    pub fn solve_from(&self, mut r: DVector<f64>, period: usize) -> Result<Orbit, OrbitError> {
        let c = &self.coordinates;
        for iteration in 0..=self.max_iterations {
            let mut orbit = self.map(&r, period)?;
            orbit.iterations = iteration;
            if orbit.residual <= self.tolerance {
                return Ok(orbit);
            }
            let step = newton_step(&orbit.monodromy, &(c.reduce(&orbit.flow.end) - &r))?;
            r += step;
        }
        Err(OrbitError::NoConvergence(format!(
            "{} Newton iterations for a period-{period} orbit",
            self.max_iterations
        )))
    }
}

/// The Newton step dr with (M - I) dr = -(P(r) - r).
fn newton_step(m: &DMatrix<f64>, residual: &DVector<f64>) -> Result<DVector<f64>, OrbitError> {
    let n = m.nrows();
    (m - DMatrix::identity(n, n))
        .lu()
        .solve(&(-residual))
        .ok_or_else(|| OrbitError::NoConvergence("M - I is singular (a multiplier 1)".into()))
}

fn by_modulus(values: impl Iterator<Item = Complex<f64>>) -> Vec<Complex<f64>> {
    let mut v: Vec<_> = values.collect();
    v.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    v
}
