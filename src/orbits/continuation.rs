//! Pseudo-arclength continuation of period-k orbits in the pinion speed or in the
//! torque level (docs/orbits.md, "Continuation"): the unknowns u = (r, s), the
//! vibration coordinates and the parameter (the speed in units of 1000 rpm, or the
//! level, the factor on both torques); the equations P(r, s) - r = 0 and
//! t . (u - u_pred) = 0, with t the branch's unit tangent. The derivative of P in r is
//! the monodromy of the variational equations; in s, a central difference of the map
//! (the speed changes the mesh period, the forcing and the rigid rolling at once).

use super::shooting::{Orbit, Shooting};
use super::vibration::VibrationCoordinates;
use super::OrbitError;
use crate::model::{GearModel, Params, Torques, N_STATES};
use nalgebra::{DMatrix, DVector};

/// The unit of the continuation's speed coordinate s: 1000 rpm, in rad/s.
pub const SPEED_UNIT: f64 = 1000.0 * std::f64::consts::PI / 30.0;
/// Half-width of the central difference in s (0.1 rpm, or 1e-4 of the torques).
const PARAMETER_STEP: f64 = 1e-4;

/// Chord iterations at most (the matrix of a neighbouring point held, with Broyden's
/// updates) before Newton's corrector with the monodromy takes over.
const CHORD_ITERATIONS: usize = 10;

/// The parameter a branch is continued in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    /// The pinion speed (the nominal speed, which sets the mesh frequency), rad/s.
    Speed,
    /// The factor on both torques (balanced torques stay balanced), at a fixed speed.
    TorqueLevel,
}

impl Parameter {
    /// The parameter's value per unit of the continuation coordinate s.
    pub fn unit(self) -> f64 {
        match self {
            Parameter::Speed => SPEED_UNIT,
            Parameter::TorqueLevel => 1.0,
        }
    }
}

/// How far and how finely a branch is followed.
#[derive(Clone, Copy, Debug)]
pub struct ContinuationSettings {
    /// The parameter's range (rad/s for the speed, the factor for the torque level): a
    /// branch stops when it leaves it.
    pub from: f64,
    pub to: f64,
    /// Arclength steps in (r, s) (r in the state scales, s in 1000 rpm or the torque
    /// level): first, least, largest.
    pub ds: f64,
    pub ds_min: f64,
    pub ds_max: f64,
    pub max_points: usize,
    /// The flow's relative tolerance and Newton's on |P(r) - r| (state scales).
    pub rtol: f64,
    /// The relative tolerance of the variational equations, for the monodromy alone
    /// (P itself from a flow at `rtol`).
    pub monodromy_rtol: f64,
    pub tolerance: f64,
    /// Most Newton iterations of one corrector.
    pub max_iterations: usize,
}

impl Default for ContinuationSettings {
    fn default() -> Self {
        ContinuationSettings {
            from: 3000.0 * std::f64::consts::PI / 30.0,
            to: 9000.0 * std::f64::consts::PI / 30.0,
            ds: 0.02,
            ds_min: 1e-5,
            ds_max: 0.05,
            max_points: 2000,
            rtol: 1e-10,
            monodromy_rtol: 1e-6,
            tolerance: 1e-9,
            max_iterations: 8,
        }
    }
}

/// One point of a branch: its orbit, its speed (rad/s), its torque level, the
/// continuation coordinate s and the unit tangent (r, s).
#[derive(Clone, Debug)]
pub struct Point {
    pub speed: f64,
    pub level: f64,
    pub coordinate: f64,
    pub orbit: Orbit,
    pub tangent: DVector<f64>,
    /// [M - I | P_s] at the point: the corrector's and the tangent's matrix.
    pub jacobian: DMatrix<f64>,
}

impl Point {
    /// u = (r, s).
    pub fn unknowns(&self) -> DVector<f64> {
        let n = self.orbit.coordinates.len();
        let mut u = DVector::zeros(n + 1);
        u.rows_mut(0, n).copy_from(&self.orbit.coordinates);
        u[n] = self.coordinate;
        u
    }
}

/// Period-k orbits of one parameter set under constant torques, as functions of the
/// speed or of the torque level.
#[derive(Clone, Debug)]
pub struct Continuation {
    /// The parameters (their speed is the fixed one of a torque-level continuation).
    pub base: Params,
    /// The torques at level 1.
    pub torques: Torques,
    pub parameter: Parameter,
    pub coordinates: VibrationCoordinates,
    pub settings: ContinuationSettings,
}

impl Continuation {
    pub fn new(
        base: Params,
        torques: Torques,
        settings: ContinuationSettings,
    ) -> Result<Self, OrbitError> {
        let model = GearModel::loaded(base.clone(), Some(torques.motor))
            .map_err(|e| OrbitError::Unsupported(e.to_string()))?;
        Ok(Continuation {
            coordinates: VibrationCoordinates::new(&model)?,
            base,
            torques,
            parameter: Parameter::Speed,
            settings,
        })
    }

    /// The same in the torque level at the speed of `base`.
    pub fn in_torque_level(mut self) -> Self {
        self.parameter = Parameter::TorqueLevel;
        self
    }

    /// The parameters and the torques at coordinate `s`.
    pub fn at(&self, s: f64) -> (Params, Torques) {
        match self.parameter {
            Parameter::Speed => (
                Params {
                    speed: s * SPEED_UNIT,
                    ..self.base.clone()
                },
                self.torques,
            ),
            Parameter::TorqueLevel => (
                self.base.clone(),
                Torques {
                    motor: self.torques.motor * s,
                    load: self.torques.load * s,
                },
            ),
        }
    }

    /// The model at coordinate `s`.
    pub fn model(&self, s: f64) -> Result<GearModel, OrbitError> {
        let (params, torques) = self.at(s);
        GearModel::loaded(params, Some(torques.motor))
            .map_err(|e| OrbitError::Unsupported(e.to_string()))
    }

    /// The parameter's value at a point (rad/s or the level).
    pub fn value(&self, p: &Point) -> f64 {
        p.coordinate * self.parameter.unit()
    }

    /// A parameter value (rad/s or the level) as text.
    pub fn describe(&self, value: f64) -> String {
        match self.parameter {
            Parameter::Speed => format!("{:.3} rpm", value / SPEED_UNIT * 1000.0),
            Parameter::TorqueLevel => format!("torque level {value:.5}"),
        }
    }

    /// The point at coordinate `s` with its orbit, tangent and matrix.
    fn point(&self, s: f64, orbit: Orbit, tangent: DVector<f64>, jacobian: DMatrix<f64>) -> Point {
        let (params, _) = self.at(s);
        Point {
            speed: params.speed,
            level: match self.parameter {
                Parameter::Speed => 1.0,
                Parameter::TorqueLevel => s,
            },
            coordinate: s,
            orbit,
            tangent,
            jacobian,
        }
    }

    pub(super) fn shooting<'m>(&self, model: &'m GearModel, s: f64) -> Shooting<'m> {
        let (_, torques) = self.at(s);
        let mut s = Shooting::with_coordinates(model, torques, self.coordinates.clone());
        s.rtol = self.settings.rtol;
        s.tolerance = self.settings.tolerance;
        s
    }

    /// The orbit's pieces at u = (r, s) and [M - I | P_s].
    pub fn evaluate(
        &self,
        u: &DVector<f64>,
        period: usize,
    ) -> Result<(Orbit, DMatrix<f64>), OrbitError> {
        let n = u.len() - 1;
        let (r, s) = (u.rows(0, n).into_owned(), u[n]);
        let model = self.model(s)?;
        let shooting = self.shooting(&model, s);
        let variational = Shooting {
            rtol: self.settings.monodromy_rtol,
            ..shooting.clone()
        };
        let mut orbit = variational.map(&r, period)?;
        orbit.image = shooting.image(&r, period)?;
        orbit.residual = (&orbit.image - &r).amax();
        let image = |s: f64| -> Result<DVector<f64>, OrbitError> {
            let m = self.model(s)?;
            self.shooting(&m, s).image(&r, period)
        };
        let p_s =
            (image(s + PARAMETER_STEP)? - image(s - PARAMETER_STEP)?) / (2.0 * PARAMETER_STEP);
        let mut jacobian = DMatrix::zeros(n, n + 1);
        jacobian
            .view_mut((0, 0), (n, n))
            .copy_from(&(&orbit.monodromy - DMatrix::identity(n, n)));
        jacobian.column_mut(n).copy_from(&p_s);
        Ok((orbit, jacobian))
    }

    /// The orbit at the parameter's `value` (rad/s or the level) from the state
    /// `guess`, as the first point of a branch heading towards increasing values when
    /// `up`.
    pub fn first_point(
        &self,
        guess: &[f64; N_STATES],
        value: f64,
        period: usize,
        up: bool,
    ) -> Result<Point, OrbitError> {
        let s = value / self.parameter.unit();
        let model = self.model(s)?;
        let orbit = self.shooting(&model, s).solve(guess, period)?;
        let n = orbit.coordinates.len();
        let mut u = DVector::zeros(n + 1);
        u.rows_mut(0, n).copy_from(&orbit.coordinates);
        u[n] = s;
        let (orbit, jacobian) = self.evaluate(&u, period)?;
        let mut heading = DVector::zeros(n + 1);
        heading[n] = if up { 1.0 } else { -1.0 };
        let tangent = tangent(&jacobian, &heading)?;
        Ok(self.point(s, orbit, tangent, jacobian))
    }

    /// The corrector of `correct` with chord iterations first: the matrix
    /// `chord` = [M - I | P_s] of a neighbouring point held, with Broyden's updates, and
    /// P alone (no variational equations) at each iterate, while max |P(r) - r| falls at
    /// least by half, to a tenth of the tolerance; then `correct` from the best iterate,
    /// whose first evaluation, at a converged iterate, gives the monodromy, P_s and the
    /// tangent (docs/orbits.md section 7).
    pub fn correct_from(
        &self,
        predicted: &DVector<f64>,
        normal: &DVector<f64>,
        period: usize,
        chord: &DMatrix<f64>,
    ) -> Result<Point, OrbitError> {
        let n = predicted.len() - 1;
        let mut system = DMatrix::zeros(n + 1, n + 1);
        system.view_mut((0, 0), (n, n + 1)).copy_from(chord);
        system.row_mut(n).copy_from(&normal.transpose());
        let mut u = predicted.clone();
        let (mut best, mut last) = (u.clone(), f64::INFINITY);
        let mut previous: Option<(DVector<f64>, DVector<f64>)> = None;
        for _ in 0..CHORD_ITERATIONS {
            let (r, s) = (u.rows(0, n).into_owned(), u[n]);
            let model = self.model(s)?;
            let Ok(image) = self.shooting(&model, s).image(&r, period) else {
                break;
            };
            let mut residual = DVector::zeros(n + 1);
            residual.rows_mut(0, n).copy_from(&(image - &r));
            residual[n] = normal.dot(&(&u - predicted));
            let size = residual.rows(0, n).amax();
            if size > 0.5 * last {
                break;
            }
            (best, last) = (u.clone(), size);
            if size <= 0.1 * self.settings.tolerance {
                break;
            }
            // Broyden's update of the held matrix by the last step and its change of
            // the residual (the hyperplane's row, exact, stays).
            if let Some((step, before)) = &previous {
                let change = &residual - before - &system * step;
                system += change * step.transpose() / step.norm_squared();
            }
            let Some(step) = system.clone().lu().solve(&(-&residual)) else {
                break;
            };
            u += &step;
            previous = Some((step, residual));
        }
        self.correct_on(&best, predicted, normal, period)
    }

    /// Newton's corrector on the hyperplane through `predicted` normal to `normal`,
    /// then the tangent there (oriented along `normal`).
    pub fn correct(
        &self,
        predicted: &DVector<f64>,
        normal: &DVector<f64>,
        period: usize,
    ) -> Result<Point, OrbitError> {
        self.correct_on(predicted, predicted, normal, period)
    }

    /// Newton's corrector from `start` on the hyperplane through `predicted`.
    fn correct_on(
        &self,
        start: &DVector<f64>,
        predicted: &DVector<f64>,
        normal: &DVector<f64>,
        period: usize,
    ) -> Result<Point, OrbitError> {
        let n = predicted.len() - 1;
        let mut u = start.clone();
        for _ in 0..self.settings.max_iterations {
            let (orbit, jacobian) = self.evaluate(&u, period)?;
            let residual = &orbit.image - &orbit.coordinates;
            let along = normal.dot(&(&u - predicted));
            if orbit.residual <= self.settings.tolerance && along.abs() <= 1e-12 {
                let tangent = tangent(&jacobian, normal)?;
                return Ok(self.point(u[n], orbit, tangent, jacobian));
            }
            let mut system = DMatrix::zeros(n + 1, n + 1);
            system.view_mut((0, 0), (n, n + 1)).copy_from(&jacobian);
            system.row_mut(n).copy_from(&normal.transpose());
            let mut rhs = DVector::zeros(n + 1);
            rhs.rows_mut(0, n).copy_from(&(-residual));
            rhs[n] = -along;
            let step = system.lu().solve(&rhs).ok_or_else(|| {
                OrbitError::NoConvergence("singular corrector (a branch point)".into())
            })?;
            u += step;
        }
        Err(OrbitError::NoConvergence(format!(
            "{} corrector iterations",
            self.settings.max_iterations
        )))
    }
}

/// The unit tangent of the branch: the null vector of [M - I | P_s], oriented along
/// `heading`.
pub fn tangent(
    jacobian: &DMatrix<f64>,
    heading: &DVector<f64>,
) -> Result<DVector<f64>, OrbitError> {
    let n = jacobian.nrows();
    let mut system = DMatrix::zeros(n + 1, n + 1);
    system.view_mut((0, 0), (n, n + 1)).copy_from(jacobian);
    system.row_mut(n).copy_from(&heading.transpose());
    let mut rhs = DVector::zeros(n + 1);
    rhs[n] = 1.0;
    let t = system
        .lu()
        .solve(&rhs)
        .ok_or_else(|| OrbitError::NoConvergence("no tangent (a branch point)".into()))?;
    Ok(&t / t.norm())
}
