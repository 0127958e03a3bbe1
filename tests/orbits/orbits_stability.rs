//! Stability seen in simulation (docs/orbits.md section 9): orbits of the example's
//! default diagram, perturbed along their critical Floquet direction and simulated
//! afresh with `Simulation`; the perturbation decays on a stable orbit and grows on an
//! unstable one, by |mu_max| per mesh period.

use crate::support::*;
use double_helical_gear::model::{Params, Torques, N_STATES};
use double_helical_gear::orbits::{Continuation, Orbit, Point};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use nalgebra::{Complex, DMatrix, DVector};

/// The perturbation's size in the vibration coordinates (the state scales: b_n for a
/// displacement).
const AMPLITUDE: f64 = 1e-6;

/// The real part of the eigenvector of the orbit's reduced monodromy for its multiplier
/// of largest modulus (inverse iteration), scaled to a largest component of 1; and the
/// residual |M v - mu v| / |v| of the complex eigenvector.
fn critical_direction(orbit: &Orbit) -> (DVector<f64>, f64) {
    let m = orbit.monodromy.map(|x| Complex::new(x, 0.0));
    let n = m.nrows();
    let mu = orbit.multipliers[0];
    let shifted = &m - DMatrix::identity(n, n) * (mu * Complex::new(1.0 + 1e-9, 0.0));
    let lu = shifted.lu();
    let mut v = DVector::from_fn(n, |k, _| Complex::new(1.0 + 0.1 * k as f64, 0.0));
    for _ in 0..4 {
        v = lu.solve(&v).expect("M - mu I is solvable off mu");
        v /= Complex::new(v.norm(), 0.0);
    }
    let residual = (&m * &v - &v * mu).norm();
    let k = (0..n)
        .max_by(|&a, &b| v[a].norm().total_cmp(&v[b].norm()))
        .unwrap_or(0);
    let v = &v * (v[k].norm() / v[k]);
    let re = v.map(|z| z.re);
    (&re / re.amax(), residual)
}

/// The states of two simulations from `a` and `b` (SI, t = 0) after each of `periods`
/// mesh periods: the difference of their vibration coordinates, Euclidean norm.
fn separations(
    c: &Continuation,
    p: &Point,
    a: [f64; N_STATES],
    b: [f64; N_STATES],
    periods: usize,
) -> Vec<f64> {
    let params = Params {
        speed: p.speed,
        ..c.base.clone()
    };
    let options = SolverOptions {
        rtol: 1e-12,
        ..SolverOptions::default()
    };
    let torques = Torques::default();
    let start = |y| Simulation::from_state(params.clone(), options, torques, 0.0, y).unwrap();
    let (mut sa, mut sb) = (start(a), start(b));
    let t = 2.0 * std::f64::consts::PI / sa.geometry().w_h;
    let mut d = vec![(c.coordinates.reduce(&a) - c.coordinates.reduce(&b)).norm()];
    for k in 1..=periods {
        sa.advance_to(k as f64 * t).unwrap();
        sb.advance_to(k as f64 * t).unwrap();
        let (ra, rb) = (
            c.coordinates.reduce(&sa.state()),
            c.coordinates.reduce(&sb.state()),
        );
        d.push((ra - rb).norm());
    }
    d
}

/// The least-squares slope of ln d_k against k, as a factor per period.
fn rate(d: &[f64]) -> f64 {
    let n = d.len() as f64;
    let (mut sk, mut sl, mut skk, mut skl) = (0.0, 0.0, 0.0, 0.0);
    for (k, x) in d.iter().enumerate() {
        let (k, l) = (k as f64, x.ln());
        sk += k;
        sl += l;
        skk += k * k;
        skl += k * l;
    }
    ((n * skl - sk * sl) / (n * skk - sk * sk)).exp()
}

/// Ten period-1 orbits of the paper's case from 3000 to 9000 rpm (the example's default
/// diagram), five stable and five unstable, each at least 2% from |mu_max| = 1, spread
/// over the branch; each perturbed by 1e-6 (state scales) along the real part of the
/// critical eigenvector of its monodromy (an eigenvector to 1e-8) and simulated afresh
/// with `Simulation` (rtol 1e-12) beside the unperturbed orbit for n periods
/// (n = ln(1e3) / |ln |mu_max||, 8 to 60). The separation's growth factor per period (the
/// least-squares slope of its logarithm, which averages the rotation of a complex
/// pair) equals |mu_max| within 10%; it is below 1 and the separation after n periods
/// smaller than at the start on a stable orbit, above 1 and larger on an unstable one.
/// Measured: within 0.00% to 0.88% of |mu_max| (0.891 to 0.962 stable, 1.022 to 1.231
/// unstable).
#[test]
fn perturbations_decay_or_grow_by_the_critical_multiplier() {
    let (c, branches) = paper_diagram();
    let points = &branches[0].points;
    let pick = |stable: bool| -> Vec<&Point> {
        let candidates: Vec<&Point> = points
            .iter()
            .filter(|p| {
                let mu = p.orbit.mu_max();
                (mu < 0.98 && stable) || (mu > 1.02 && !stable)
            })
            .collect();
        assert!(
            candidates.len() >= 5,
            "{} candidates (stable {stable})",
            candidates.len()
        );
        (0..5)
            .map(|k| candidates[k * (candidates.len() - 1) / 4])
            .collect()
    };
    let (stable, unstable) = (pick(true), pick(false));
    for (p, is_stable) in stable
        .iter()
        .map(|p| (p, true))
        .chain(unstable.iter().map(|p| (p, false)))
    {
        let orbit = &p.orbit;
        let mu = orbit.mu_max();
        let (v, residual) = critical_direction(orbit);
        assert!(residual < 1e-8, "eigenvector residual {residual:e}");
        let perturbed = c
            .coordinates
            .vibration_state(&(&orbit.coordinates + &v * AMPLITUDE));
        let rigid = c.coordinates.rigid_rolling(p.speed, 0.0);
        let a: [f64; N_STATES] = std::array::from_fn(|k| perturbed[k] + rigid[k]);
        let n = ((1e3f64).ln() / mu.ln().abs()).ceil().clamp(8.0, 60.0) as usize;
        let d = separations(c, p, a, orbit.start, n);
        let factor = rate(&d);
        let error = (factor - mu).abs() / mu;
        println!(
            "{:.2} rpm: mu_max {mu:.5} ({}), {} switches, {n} periods: separation {:.2e} -> {:.2e}, factor per period {factor:.5}, {:.2}% from mu_max",
            p.speed / RPM,
            if orbit.multipliers[0].im.abs() > 1e-12 { "complex" } else { "real" },
            orbit.flow.switches.len(),
            d[0],
            d[n],
            100.0 * error
        );
        assert!(
            error < 0.1,
            "{:.2} rpm: factor {factor} against mu_max {mu}",
            p.speed / RPM
        );
        if is_stable {
            assert!(
                factor < 1.0 && d[n] < d[0],
                "{:.2} rpm: stable orbit, factor {factor}",
                p.speed / RPM
            );
        } else {
            assert!(
                factor > 1.0 && d[n] > d[0],
                "{:.2} rpm: unstable orbit, factor {factor}",
                p.speed / RPM
            );
        }
    }
}
