//! Shooting for a period-k orbit (docs/orbits.md, "Shooting"): Newton's method on
//! r -> P(r) - r, P the flow over k mesh periods from t = 0 in the vibration
//! coordinates, with the reduced monodromy as the derivative of P; and the orbit's
//! Floquet multipliers, the eigenvalues of that monodromy.

use super::flow::{flow, Flow};
use super::vibration::VibrationCoordinates;
use super::OrbitError;
use crate::model::{GearModel, Torques, N_STATES};
use crate::simulation::{SimError, Simulation, SolverOptions};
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
    /// P(r): the vibration coordinates after the k periods.
    pub image: DVector<f64>,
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
        Ok(Self::with_coordinates(
            model,
            torques,
            VibrationCoordinates::new(model)?,
        ))
    }

    /// With vibration coordinates already derived (they depend on the supports and the
    /// geometry, not on the speed or the torques).
    pub fn with_coordinates(
        model: &'a GearModel,
        torques: Torques,
        coordinates: VibrationCoordinates,
    ) -> Self {
        Shooting {
            model,
            torques,
            coordinates,
            rtol: 1e-11,
            tolerance: 1e-10,
            max_iterations: 20,
        }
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
        let image = c.reduce(&flow.end);
        let residual = (&image - r).amax();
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
            image,
            monodromy,
            multipliers,
            trivial,
            residual,
            iterations: 0,
        })
    }

    /// P(r) alone, without the variational equations (a `Simulation` from the orbit's
    /// start at the same tolerance): for the derivative in a parameter.
    pub fn image(&self, r: &DVector<f64>, period: usize) -> Result<DVector<f64>, OrbitError> {
        let c = &self.coordinates;
        let vibration = c.vibration_state(r);
        let rigid = c.rigid_rolling(self.model.params().speed, 0.0);
        let start: [f64; N_STATES] = std::array::from_fn(|k| vibration[k] + rigid[k]);
        let options = SolverOptions {
            rtol: self.rtol,
            ..SolverOptions::default()
        };
        let failed = |e: SimError| OrbitError::Solver(e.to_string());
        let mut sim = Simulation::from_state(
            self.model.params().clone(),
            options,
            self.torques,
            0.0,
            start,
        )
        .map_err(failed)?;
        sim.advance_to(period as f64 * self.mesh_period())
            .map_err(failed)?;
        Ok(c.reduce(&sim.state()))
    }

    /// Newton's iteration from the state `guess` (any state: its trivial part is
    /// dropped) for an orbit of `period` mesh periods.
    pub fn solve(&self, guess: &[f64; N_STATES], period: usize) -> Result<Orbit, OrbitError> {
        self.solve_from(self.coordinates.reduce(guess), period)
    }

    /// Newton's iteration from vibration coordinates `r`.
    pub fn solve_from(&self, mut r: DVector<f64>, period: usize) -> Result<Orbit, OrbitError> {
        for iteration in 0..=self.max_iterations {
            let mut orbit = self.map(&r, period)?;
            orbit.iterations = iteration;
            if orbit.residual <= self.tolerance {
                return Ok(orbit);
            }
            let step = newton_step(&orbit.monodromy, &(&orbit.image - &r))?;
            r += step;
        }
        Err(OrbitError::NoConvergence(format!(
            "{} Newton iterations for a period-{period} orbit",
            self.max_iterations
        )))
    }
}

/// The Newton step dr with (M - I) dr = -(P(r) - r).
pub(super) fn newton_step(
    m: &DMatrix<f64>,
    residual: &DVector<f64>,
) -> Result<DVector<f64>, OrbitError> {
    let n = m.nrows();
    (m - DMatrix::identity(n, n))
        .lu()
        .solve(&(-residual))
        .ok_or_else(|| OrbitError::NoConvergence("M - I is singular (a multiplier 1)".into()))
}

pub(super) fn by_modulus(values: impl Iterator<Item = Complex<f64>>) -> Vec<Complex<f64>> {
    let mut v: Vec<_> = values.collect();
    v.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    v
}
