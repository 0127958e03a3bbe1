//! How many steps an exponential integrator would need, and what its products cost
//! (docs/decisions.md, "A stiff-aware integrator"): y' = A y + N(t, y), A the supports'
//! constant linear part (`GearModel::support_jacobian`), or that and the mean mesh in
//! contact, N the rest of the right-hand side. Two fourth-order exponential Runge-Kutta
//! methods (Cox-Matthews and Krogstad) at a fixed step of T_mesh / m, their phi
//! functions from one matrix exponential of an augmented matrix, against `dopri5` at
//! rtol 1e-4, 1e-6 and 1e-8 from the same state, all measured against `dopri5` at rtol
//! 1e-12: the largest error of either helix's mesh force at the mesh periods' ends, in
//! F_st. The last line times Krogstad's step with dense products against `dopri5`. A
//! probe, not an integrator: no error control, no events (cases in permanent contact).
//!
//!     cargo run --release --example exponential_probe -- [speed_rpm] [periods]

use double_helical_gear::model::{GearModel, Params, Torques, N_STATES};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use std::f64::consts::PI;
use std::time::Instant;

type State = [f64; N_STATES];

/// e^Z, phi_1(Z), phi_2(Z), phi_3(Z) from the exponential of [[Z, I, 0, 0], [0, 0, I, 0],
/// [0, 0, 0, I], [0, 0, 0, 0]] (its first block row).
fn phis(z: &DMatrix<f64>) -> [DMatrix<f64>; 4] {
    let n = z.nrows();
    let mut big = DMatrix::<f64>::zeros(4 * n, 4 * n);
    big.view_mut((0, 0), (n, n)).copy_from(z);
    for k in 0..3 {
        for i in 0..n {
            big[(k * n + i, (k + 1) * n + i)] = 1.0;
        }
    }
    let e = big.exp();
    [0, 1, 2, 3].map(|k| e.view((0, k * n), (n, n)).into_owned())
}

struct Probe<'a> {
    model: &'a GearModel,
    torques: Torques,
    a: DMatrix<f64>,
}

impl Probe<'_> {
    /// N(t, y) = f(t, y) - A y.
    fn nonlinear(&self, t: f64, y: &DVector<f64>) -> DVector<f64> {
        let s: State = std::array::from_fn(|k| y[k]);
        let mut f = [0.0; N_STATES];
        self.model.rhs(t, &s, self.torques, &mut f);
        DVector::from_column_slice(&f) - &self.a * y
    }
}

#[derive(Clone, Copy)]
enum Method {
    CoxMatthews,
    Krogstad,
}

/// e^(hA/2) and its phi functions, those of hA, and the final stage weights (`weights`).
struct Matrices {
    half: [DMatrix<f64>; 4],
    full: [DMatrix<f64>; 4],
    weights: [DMatrix<f64>; 3],
}

/// One fixed step of a fourth-order exponential Runge-Kutta method.
fn step(p: &Probe, method: Method, m: &Matrices, h: f64, t: f64, u: &DVector<f64>) -> DVector<f64> {
    let (half, full) = (&m.half, &m.full);
    let n1 = p.nonlinear(t, u);
    let e_half_u = &half[0] * u;
    let a = &e_half_u + (h / 2.0) * (&half[1] * &n1);
    let n2 = p.nonlinear(t + h / 2.0, &a);
    let (n3, c) = match method {
        Method::CoxMatthews => {
            let b = &e_half_u + (h / 2.0) * (&half[1] * &n2);
            let n3 = p.nonlinear(t + h / 2.0, &b);
            let c = &half[0] * &a + (h / 2.0) * (&half[1] * (2.0 * &n3 - &n1));
            (n3, c)
        }
        Method::Krogstad => {
            let b = &a + h * (&half[2] * (&n2 - &n1));
            let n3 = p.nonlinear(t + h / 2.0, &b);
            let c = &full[0] * u + h * (&full[1] * &n1) + 2.0 * h * (&full[2] * (&n3 - &n1));
            (n3, c)
        }
    };
    let n4 = p.nonlinear(t + h, &c);
    let [b1, b23, b4] = &m.weights;
    &full[0] * u + h * (b1 * n1 + b23 * (n2 + n3) + b4 * n4)
}

/// The weights phi_1 - 3 phi_2 + 4 phi_3, 2 phi_2 - 4 phi_3 (the two middle stages) and
/// -phi_2 + 4 phi_3 of both methods, from the phi functions of h A.
fn weights(full: &[DMatrix<f64>; 4]) -> [DMatrix<f64>; 3] {
    [
        &full[1] - 3.0 * &full[2] + 4.0 * &full[3],
        2.0 * &full[2] - 4.0 * &full[3],
        -&full[2] + 4.0 * &full[3],
    ]
}

fn forces(params: &Params, torques: Torques, t: f64, y: State) -> [f64; 2] {
    let sim = Simulation::from_state(params.clone(), SolverOptions::default(), torques, t, y)
        .expect("state builds");
    sim.outputs().mesh.map(|m| m.force)
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let speed_rpm = args.first().copied().unwrap_or(5000.0);
    let periods = args.get(1).copied().unwrap_or(60.0) as usize;
    let params = Params {
        speed: speed_rpm * PI / 30.0,
        ..Params::default()
    };
    let torques = Torques::default();
    let model = GearModel::loaded(params.clone(), Some(torques.motor)).expect("model");
    let period = 2.0 * PI / model.geometry().w_h;
    let f_st = model.static_force(torques);
    let options = |rtol| SolverOptions {
        rtol,
        ..SolverOptions::default()
    };
    let start = Simulation::new(params.clone(), options(1e-12), torques, 0.0).expect("builds");
    let y0 = start.state();
    // The reference and dopri5's runs, sampled at the mesh periods' ends.
    let run = |rtol: f64| {
        let mut sim =
            Simulation::from_state(params.clone(), options(rtol), torques, 0.0, y0).unwrap();
        let samples: Vec<[f64; 2]> = (1..=periods)
            .map(|k| {
                sim.advance_to(k as f64 * period).unwrap();
                sim.outputs().mesh.map(|m| m.force)
            })
            .collect();
        (samples, sim.stats().steps, sim.stats().rhs_evals)
    };
    let (reference, ..) = run(1e-12);
    let error = |samples: &[[f64; 2]]| {
        samples
            .iter()
            .zip(&reference)
            .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
            .fold(0.0, f64::max)
            / f_st
    };
    for rtol in [1e-4, 1e-6, 1e-8] {
        let (samples, steps, rhs) = run(rtol);
        println!(
            "{{\"method\":\"dopri5\",\"rtol\":{rtol:e},\"error_fst\":{:.3e},\"steps_per_period\":{:.1},\"rhs_per_period\":{:.1}}}",
            error(&samples),
            steps as f64 / periods as f64,
            rhs as f64 / periods as f64
        );
    }
    // Two splittings: A the supports alone (the issue's), or the supports and the mean
    // mesh in contact (K_mn and its damping), N then the stiffness's variation alone.
    let mean = GearModel::loaded(
        Params {
            k_ma: 0.0,
            ..params.clone()
        },
        Some(torques.motor),
    )
    .expect("mean model");
    for (split, linear) in [
        ("supports", model.support_jacobian()),
        (
            "supports_and_mean_mesh",
            mean.jacobian_in(mean.modes_of(0.0, &y0), 0.0, &y0),
        ),
    ] {
        let probe = Probe {
            model: &model,
            torques,
            a: DMatrix::from_fn(N_STATES, N_STATES, |r, c| linear[r][c]),
        };
        run_methods(
            &probe, split, &params, torques, &y0, periods, period, &error,
        );
        if split == "supports_and_mean_mesh" {
            timed(&probe, &params, &y0, period);
        }
    }
}

/// Krogstad's step on stack matrices, with its weights' matrices formed once.
struct Stack {
    e_half: SMatrix<f64, N_STATES, N_STATES>,
    p1_half: SMatrix<f64, N_STATES, N_STATES>,
    p2_half: SMatrix<f64, N_STATES, N_STATES>,
    e: SMatrix<f64, N_STATES, N_STATES>,
    p1: SMatrix<f64, N_STATES, N_STATES>,
    p2: SMatrix<f64, N_STATES, N_STATES>,
    b1: SMatrix<f64, N_STATES, N_STATES>,
    b23: SMatrix<f64, N_STATES, N_STATES>,
    b4: SMatrix<f64, N_STATES, N_STATES>,
    a: SMatrix<f64, N_STATES, N_STATES>,
}

/// CPU of the fixed-step method with dense 24 x 24 products against `dopri5` (1 ms
/// calls, rtol 1e-6) over the same simulated time: an upper bound on what the products
/// cost, before any use of N's two mesh directions.
fn timed(p: &Probe, params: &Params, y0: &State, period: f64) {
    let m = 24;
    let h = period / m as f64;
    let stack =
        |d: &DMatrix<f64>| SMatrix::<f64, N_STATES, N_STATES>::from_iterator(d.iter().copied());
    let (half, full) = (phis(&(&p.a * (h / 2.0))), phis(&(&p.a * h)));
    let b = weights(&full);
    let k = Stack {
        e_half: stack(&half[0]),
        p1_half: stack(&half[1]) * (h / 2.0),
        p2_half: stack(&half[2]) * h,
        e: stack(&full[0]),
        p1: stack(&full[1]) * h,
        p2: stack(&full[2]) * (2.0 * h),
        b1: stack(&b[0]) * h,
        b23: stack(&b[1]) * h,
        b4: stack(&b[2]) * h,
        a: stack(&p.a),
    };
    let n = |t: f64, y: &SVector<f64, N_STATES>| {
        let mut f = [0.0; N_STATES];
        p.model.rhs(t, &y.data.0[0], p.torques, &mut f);
        SVector::<f64, N_STATES>::from_column_slice(&f) - k.a * y
    };
    let seconds = 0.2;
    let steps = (seconds / h).round() as usize;
    let mut best = [f64::INFINITY; 2];
    let mut last = [0.0; 2];
    for _ in 0..5 {
        let clock = Instant::now();
        let mut u = SVector::<f64, N_STATES>::from_column_slice(y0);
        for j in 0..steps {
            let t = j as f64 * h;
            let n1 = n(t, &u);
            let (eh, e) = (k.e_half * u, k.e * u);
            let a = eh + k.p1_half * n1;
            let n2 = n(t + h / 2.0, &a);
            let b = a + k.p2_half * (n2 - n1);
            let n3 = n(t + h / 2.0, &b);
            let c = e + k.p1 * n1 + k.p2 * (n3 - n1);
            let n4 = n(t + h, &c);
            u = e + k.b1 * n1 + k.b23 * (n2 + n3) + k.b4 * n4;
        }
        best[0] = best[0].min(clock.elapsed().as_secs_f64());
        last[0] = u[0];
        let clock = Instant::now();
        let options = SolverOptions {
            rtol: 1e-6,
            ..SolverOptions::default()
        };
        let mut sim = Simulation::from_state(params.clone(), options, p.torques, 0.0, *y0).unwrap();
        for call in 1..=(seconds / 1e-3).round() as usize {
            sim.advance_to(call as f64 * 1e-3).unwrap();
        }
        best[1] = best[1].min(clock.elapsed().as_secs_f64());
        last[1] = sim.state()[0];
    }
    println!(
        "{{\"timed\":\"krogstad_dense_24_per_period\",\"simulated_s\":{seconds},\"krogstad_s_per_s\":{:.4},\"dopri5_s_per_s\":{:.4},\"ratio\":{:.2},\"y0_end\":[{:e},{:e}]}}",
        best[0] / seconds,
        best[1] / seconds,
        best[1] / best[0],
        last[0],
        last[1]
    );
}

#[allow(clippy::too_many_arguments)]
fn run_methods(
    probe: &Probe,
    split: &str,
    params: &Params,
    torques: Torques,
    y0: &State,
    periods: usize,
    period: f64,
    error: &dyn Fn(&[[f64; 2]]) -> f64,
) {
    for (method, name) in [
        (Method::CoxMatthews, "cox_matthews"),
        (Method::Krogstad, "krogstad"),
    ] {
        for m in [4usize, 6, 8, 12, 16, 24, 32, 48] {
            let h = period / m as f64;
            let full = phis(&(&probe.a * h));
            let matrices = Matrices {
                half: phis(&(&probe.a * (h / 2.0))),
                weights: weights(&full),
                full,
            };
            let mut u = DVector::from_column_slice(y0);
            let mut samples = Vec::with_capacity(periods);
            for k in 0..periods {
                for j in 0..m {
                    let t = k as f64 * period + j as f64 * h;
                    u = step(probe, method, &matrices, h, t, &u);
                }
                let y: State = std::array::from_fn(|i| u[i]);
                if y.iter().any(|v| !v.is_finite()) {
                    break;
                }
                samples.push(forces(params, torques, (k + 1) as f64 * period, y));
            }
            let err = if samples.len() == periods {
                format!("{:.3e}", error(&samples))
            } else {
                "null".to_string()
            };
            println!(
                "{{\"method\":\"{name}\",\"split\":\"{split}\",\"steps_per_period\":{m},\"rhs_per_period\":{},\"error_fst\":{err}}}",
                4 * m
            );
        }
    }
}
