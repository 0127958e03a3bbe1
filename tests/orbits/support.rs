//! Cases shared by the orbit tests: the paper's gear under `meshPhase = time`.

use double_helical_gear::model::{
    ContactLaw, ContactMode, GearModel, MeshPhase, Params, Torques, N_STATES,
};
use double_helical_gear::orbits::{
    Branch, Continuation, ContinuationSettings, Point, VibrationCoordinates,
};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use nalgebra::{Complex, DMatrix, DVector};
use std::sync::OnceLock;

pub const RPM: f64 = std::f64::consts::PI / 30.0;

/// The paper's parameters in the time phase at `rpm`, under `law`.
pub fn paper(rpm: f64, law: ContactLaw) -> Params {
    Params {
        speed: rpm * RPM,
        mesh_phase: MeshPhase::Time,
        contact_law: law,
        ..Params::default()
    }
}

pub const LAWS: [ContactLaw; 3] = [
    ContactLaw::Paper,
    ContactLaw::KelvinVoigt,
    ContactLaw::NoTension,
];

/// The state after `periods` mesh periods from the equilibrium (a point near the
/// attractor), at t = periods T.
pub fn settled(params: &Params, torques: Torques, periods: usize) -> (f64, [f64; N_STATES]) {
    let mut sim = Simulation::new(
        params.clone(),
        SolverOptions {
            rtol: 1e-9,
            ..SolverOptions::default()
        },
        torques,
        0.0,
    )
    .unwrap();
    let t = periods as f64 * mesh_period(&sim);
    sim.advance_to(t).unwrap();
    (t, sim.state())
}

pub fn mesh_period(sim: &Simulation) -> f64 {
    2.0 * std::f64::consts::PI / sim.geometry().w_h
}

/// The harmonic solution at t = 0 of the linear case (K_ma = 0, permanent drive-side
/// contact), in the vibration coordinates: x' = A x + b0 + b1 cos(w_h t) + b2 sin(w_h t)
/// has the periodic solution x(0) = -A^-1 b0 + Re((i w_h - A)^-1 (b1 - i b2)). The
/// forcing is read from the right-hand side at y = 0 (it is affine); returns A too.
pub fn harmonic(
    model: &GearModel,
    c: &VibrationCoordinates,
    torques: Torques,
) -> (DVector<f64>, DMatrix<f64>) {
    let (steady, z, a) = harmonic_parts(model, c, torques);
    (steady + z.map(|x| x.re), a)
}

/// The parts of `harmonic`: the steady part -A^-1 b0, the complex amplitude
/// z = (i w_h - A)^-1 (b1 - i b2) (x(t) = steady + Re(z e^(i w_h t))) and A.
pub fn harmonic_parts(
    model: &GearModel,
    c: &VibrationCoordinates,
    torques: Torques,
) -> (DVector<f64>, DVector<Complex<f64>>, DMatrix<f64>) {
    let drive = [ContactMode::Drive; 2];
    let zero = [0.0; N_STATES];
    let a = model.jacobian_in(drive, 0.0, &zero);
    let a = c.reduce_matrix(&nalgebra::SMatrix::from_fn(|r, k| a[r][k]));
    let w = model.geometry().w_h;
    let period = 2.0 * std::f64::consts::PI / w;
    let forcing = |t: f64| {
        let mut f = [0.0; N_STATES];
        model.rhs_in(drive, t, &zero, torques, &mut f);
        c.reduce(&f)
    };
    let (at0, at90, at180) = (forcing(0.0), forcing(0.25 * period), forcing(0.5 * period));
    let b0 = (&at0 + &at180) / 2.0;
    let b1 = (&at0 - &at180) / 2.0;
    let b2 = &at90 - &b0;
    let n = c.dimension();
    let steady = -a.clone().lu().solve(&b0).unwrap();
    let complex = |m: &DMatrix<f64>| m.map(|x| Complex::new(x, 0.0));
    let shifted = DMatrix::<Complex<f64>>::identity(n, n) * Complex::new(0.0, w) - complex(&a);
    let rhs = DVector::from_fn(n, |k, _| Complex::new(b1[k], -b2[k]));
    let z = shifted.lu().solve(&rhs).unwrap();
    (steady, z, a)
}

/// The example's default diagram (docs/orbits.md section 8): the paper's case (`paper`
/// law, time phase, the paper's torques) from 3000 to 9000 rpm, up to period 4, with
/// the continuation that made it; computed once per test binary.
pub fn paper_diagram() -> &'static (Continuation, Vec<Branch>) {
    static DIAGRAM: OnceLock<(Continuation, Vec<Branch>)> = OnceLock::new();
    DIAGRAM.get_or_init(|| {
        let settings = ContinuationSettings {
            from: 3000.0 * RPM,
            to: 9000.0 * RPM,
            max_points: 400,
            ..ContinuationSettings::default()
        };
        let base = paper(3000.0, ContactLaw::Paper);
        let c = Continuation::new(base, Torques::default(), settings).unwrap();
        let branches = c.diagram(4, &mut |_| {}).unwrap();
        (c, branches)
    })
}

/// The continuation of the paper's case (`paper` law, time phase, the paper's torques)
/// over `from..to` rpm, at most `max_points` points, and its first period-1 point, the
/// orbit the simulation settles on at `start` rpm, the branch to be followed up in
/// speed (`upward`) or down.
pub fn paper_start(
    from: f64,
    to: f64,
    max_points: usize,
    start: f64,
    upward: bool,
) -> (Continuation, Point) {
    let settings = ContinuationSettings {
        from: from * RPM,
        to: to * RPM,
        max_points,
        ..ContinuationSettings::default()
    };
    let continuation = Continuation::new(
        paper(start, ContactLaw::Paper),
        Torques::default(),
        settings,
    )
    .unwrap();
    let guess = continuation.settled(start * RPM).unwrap();
    let first = continuation
        .first_point(&guess, start * RPM, 1, upward)
        .unwrap();
    (continuation, first)
}

/// The paper's case's period-1 branch followed up in speed from `from` to `to` rpm.
pub fn paper_branch(from: f64, to: f64, max_points: usize) -> Branch {
    let (continuation, first) = paper_start(from, to, max_points, from, true);
    continuation.follow(first, 1)
}

/// A point of a brute-force sweep (`sweep`).
pub struct SweepPoint {
    /// The largest dynamic factor of the two helices over the recorded periods (32
    /// samples each).
    pub largest_factor: f64,
    /// The left mesh's deflection at each recorded period's end (m): the Poincare points.
    pub poincare: Vec<f64>,
}

/// A brute-force sweep of the paper's case (`paper` law, time phase, rtol 1e-6) over
/// `speeds` (rpm) in their order: `first_settle` mesh periods settled from the
/// equilibrium, then at each speed `settle` periods from the previous point's state
/// (`Simulation::continue_at`: the rolling speeds shifted, the excitation's phase w_h t
/// carried on), and `record` periods recorded.
pub fn sweep(speeds: &[f64], first_settle: usize, settle: usize, record: usize) -> Vec<SweepPoint> {
    const SAMPLES: usize = 32;
    let options = SolverOptions {
        rtol: 1e-6,
        ..SolverOptions::default()
    };
    let torques = Torques::default();
    let mut sim: Option<Simulation> = None;
    let mut points = Vec::with_capacity(speeds.len());
    for &rpm in speeds {
        let params = paper(rpm, ContactLaw::Paper);
        let (mut current, periods) = match sim.take() {
            None => (
                Simulation::new(params, options, torques, 0.0).unwrap(),
                first_settle,
            ),
            Some(previous) => (previous.continue_at(params).unwrap(), settle),
        };
        let (t0, period) = (current.time(), mesh_period(&current));
        current.advance_to(t0 + periods as f64 * period).unwrap();
        let mut point = SweepPoint {
            largest_factor: 0.0,
            poincare: Vec::with_capacity(record),
        };
        for n in 1..=record * SAMPLES {
            let t = t0 + (periods as f64 + n as f64 / SAMPLES as f64) * period;
            current.advance_to(t).unwrap();
            let mesh = current.outputs().mesh;
            let largest = mesh[0].dynamic_factor.max(mesh[1].dynamic_factor);
            point.largest_factor = point.largest_factor.max(largest);
            if n % SAMPLES == 0 {
                point.poincare.push(mesh[0].deflection);
            }
        }
        points.push(point);
        sim = Some(current);
    }
    points
}
