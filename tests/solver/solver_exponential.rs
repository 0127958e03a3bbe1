//! The exponential method (`solver::exponential`, docs/model.md section 9, "The
//! exponential method"): the gear's semilinear split reproduces its right-hand side, the
//! modal form reproduces the linear flow, the method has order 4 at fixed steps, and its
//! step count follows the tolerance.

use double_helical_gear::model::{ContactMode, GearModel, Params, TorqueRamp, Torques, N_STATES};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use double_helical_gear::solver::exponential::{Block, Exponential, ModalForm, Semilinear};
use double_helical_gear::solver::Settings;
use nalgebra::DMatrix;
use std::f64::consts::PI;

fn paper() -> (GearModel, Torques, [f64; N_STATES], f64) {
    let torques = Torques::default();
    let params = Params::default();
    let model = GearModel::loaded(params.clone(), Some(torques.motor)).unwrap();
    let sim = Simulation::new(params, SolverOptions::default(), torques, 0.0).unwrap();
    let period = 2.0 * PI / model.geometry().w_h;
    (model, torques, sim.state(), period)
}

/// L y + D n(t, R y) is the model's right-hand side, in every mode pair of the default
/// law, at states off the equilibrium (deflections both in and out of contact).
#[test]
fn the_split_reproduces_the_right_hand_side_in_every_mode() {
    let (model, torques, y0, _) = paper();
    let ramp = TorqueRamp {
        t0: 0.0,
        start: torques,
        rate: Torques {
            motor: 300.0,
            load: -900.0,
        },
    };
    let mut worst: f64 = 0.0;
    for modes in [
        [ContactMode::Drive; 2],
        [ContactMode::Drive, ContactMode::Separated],
        [ContactMode::Separated, ContactMode::Back],
        [ContactMode::Separated; 2],
    ] {
        let (split, sys) = model.semilinear(modes, ramp);
        for (k, t) in [0.0, 1.3e-4, 2.71e-3].into_iter().enumerate() {
            let y: [f64; N_STATES] =
                std::array::from_fn(|i| y0[i] * (1.0 + 0.1 * ((i * 7 + k) % 5) as f64 - 0.2));
            let mut expected = [0.0; N_STATES];
            model.rhs_in(modes, t, &y, ramp.at(t), &mut expected);
            let r: [f64; 8] =
                std::array::from_fn(|j| split.readings[j].iter().zip(&y).map(|(a, b)| a * b).sum());
            let mut n = [0.0; 5];
            sys.inputs(t, &r, &mut n);
            for i in 0..N_STATES {
                let linear: f64 = split.linear[i].iter().zip(&y).map(|(a, b)| a * b).sum();
                let got = linear + (0..5).map(|j| split.directions[j][i] * n[j]).sum::<f64>();
                let scale = expected.iter().map(|v| v.abs()).fold(0.0, f64::max);
                worst = worst.max((got - expected[i]).abs() / scale);
            }
        }
    }
    println!("split against rhs: {worst:.2e} of the largest derivative");
    assert!(worst < 1e-12, "split against rhs: {worst:e}");
}

/// V blockdiag(e^(hB)) V^-1 = e^(hL), against nalgebra's matrix exponential of hL in the
/// state scales. Three rigid motions in contact (the trivial directions of
/// docs/orbits.md: n0 = 3); separated under the `paper` law the mesh keeps its damper,
/// so the wheels' relative rolling is springless (a simple zero) rather than rigid, and
/// there are three again.
#[test]
fn the_modal_form_reproduces_the_linear_flow() {
    let (model, torques, ..) = paper();
    for (modes, rigid) in [
        ([ContactMode::Drive; 2], 3),
        ([ContactMode::Separated; 2], 3),
    ] {
        let (split, _) = model.semilinear(modes, TorqueRamp::constant(torques));
        let scale = model.state_scales();
        let form =
            ModalForm::<N_STATES>::new(&split.linear, &model.state_scales()).expect("modal form");
        let found = form.blocks.iter().filter(|b| **b == Block::Rigid).count();
        assert_eq!(found, rigid, "{modes:?}: rigid motions");
        let h = 2e-6;
        // In the state scales, where hL's entries are of the size of its eigenvalues.
        let l = DMatrix::from_fn(N_STATES, N_STATES, |r, c| {
            split.linear[r][c] * h * scale[c] / scale[r]
        });
        let exact = l.exp();
        let flow = double_helical_gear::solver::exponential::PhiCombination {
            half: [0.0; 6],
            full: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        };
        let mut e = DMatrix::<f64>::zeros(N_STATES, N_STATES);
        for (k, b) in form.blocks.iter().enumerate() {
            let m = b.apply(&flow, h);
            e[(2 * k, 2 * k)] = m[0];
            e[(2 * k, 2 * k + 1)] = m[1];
            e[(2 * k + 1, 2 * k)] = m[2];
            e[(2 * k + 1, 2 * k + 1)] = m[3];
        }
        let v = DMatrix::from_fn(N_STATES, N_STATES, |r, c| form.basis[r][c]);
        let v_inv = DMatrix::from_fn(N_STATES, N_STATES, |r, c| form.inverse[r][c]);
        let modal = &v * e * v_inv;
        let mut worst: f64 = 0.0;
        for r in 0..N_STATES {
            for c in 0..N_STATES {
                let d = modal[(r, c)] * scale[c] / scale[r] - exact[(r, c)];
                worst = worst.max(d.abs());
            }
        }
        println!("{modes:?}: modal flow against e^(hL): {worst:.2e}");
        assert!(worst < 1e-9, "{modes:?}: {worst:e}");
    }
}

/// The largest error of either mesh force at the mesh periods' ends over 20 periods of
/// the paper's case, in F_st, against dopri5 at rtol 1e-12; and the steps per period.
fn run(rtol: f64, steps_per_period: Option<f64>) -> (f64, f64) {
    let (model, torques, y0, period) = paper();
    let params = Params::default();
    let f_st = model.static_force(torques);
    let periods = 20;
    let forces = |t: f64, y: [f64; N_STATES]| {
        let sim = Simulation::from_state(params.clone(), SolverOptions::default(), torques, t, y)
            .unwrap();
        sim.outputs().mesh.map(|m| m.force)
    };
    let options = SolverOptions {
        rtol: 1e-12,
        ..SolverOptions::default()
    };
    let mut reference = Simulation::from_state(params.clone(), options, torques, 0.0, y0).unwrap();
    let (split, mut sys) =
        model.semilinear(model.modes_of(0.0, &y0), TorqueRamp::constant(torques));
    let settings = Settings {
        rtol,
        scale: model.error_scales(torques),
        h_max: steps_per_period.map_or(0.0, |m| period / m),
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    let mut exp = Exponential::new(&split, settings, 0.0, &y0).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=periods {
        let t = k as f64 * period;
        reference.advance_to(t).unwrap();
        exp.advance_to(&mut sys, t).unwrap();
        let (a, b) = (
            forces(t, exp.state()),
            reference.outputs().mesh.map(|m| m.force),
        );
        worst = worst.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs());
    }
    (worst / f_st, exp.stats().steps as f64 / periods as f64)
}

/// Halving a fixed step divides the error by about 2^4: stiff order 4 (Krogstad's
/// four-stage method, of stiff order 3, gave 3.37 and 4.14 here, with 1.8 times the
/// error at 24 steps).
#[test]
fn the_method_has_order_four_at_fixed_steps() {
    let errors: Vec<f64> = [12.0, 24.0, 48.0]
        .iter()
        .map(|&m| run(0.1, Some(m)).0)
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("errors at 12, 24, 48 steps per period: {errors:?}, orders {orders:.2?}");
    for p in &orders {
        assert!((3.6..4.8).contains(p), "order {p}");
    }
    assert!(
        errors[1] < 3e-5,
        "24 steps per period: {:e} F_st",
        errors[1]
    );
}

/// The step count rises as the tolerance tightens and the error falls with it: the step
/// follows accuracy, not stability.
#[test]
fn the_steps_follow_the_tolerance() {
    let runs: Vec<(f64, f64)> = [1e-4, 1e-6, 1e-8].iter().map(|&r| run(r, None)).collect();
    println!("(error F_st, steps per period) at rtol 1e-4, 1e-6, 1e-8: {runs:?}");
    for w in runs.windows(2) {
        assert!(w[1].1 > 1.5 * w[0].1, "steps {:?}", runs);
        assert!(w[1].0 < w[0].0 / 5.0, "errors {:?}", runs);
    }
}

/// Through contact loss (6700 rpm): the contact modes at 8 points per mesh period agree
/// with dopri5's at rtol 1e-12 over 25 periods, the steps end at the located switches
/// (two per helix and period), and the forces at the periods' ends stay within 1e-4 F_st
/// at rtol 1e-8.
#[test]
fn contact_loss_switches_where_dopri5_does() {
    let torques = Torques::default();
    let params = Params {
        speed: 6700.0 * PI / 30.0,
        ..Params::default()
    };
    let model = GearModel::loaded(params.clone(), Some(torques.motor)).unwrap();
    let period = 2.0 * PI / model.geometry().w_h;
    let f_st = model.static_force(torques);
    let tight = SolverOptions {
        rtol: 1e-12,
        ..SolverOptions::default()
    };
    let y0 = Simulation::new(params.clone(), tight, torques, 0.0)
        .unwrap()
        .state();
    let mut reference = Simulation::from_state(params.clone(), tight, torques, 0.0, y0).unwrap();
    let (split, mut sys) =
        model.semilinear(model.modes_of(0.0, &y0), TorqueRamp::constant(torques));
    let settings = Settings {
        rtol: 1e-8,
        scale: model.error_scales(torques),
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    let mut exp = Exponential::new(&split, settings, 0.0, &y0).unwrap();
    let (mut worst, mut disagreements): (f64, usize) = (0.0, 0);
    for k in 1..=25 * 8 {
        let t = k as f64 * period / 8.0;
        reference.advance_to(t).unwrap();
        exp.advance_to(&mut sys, t).unwrap();
        if sys.modes() != reference.modes() {
            disagreements += 1;
        }
        if k % 8 == 0 {
            let a = Simulation::from_state(
                params.clone(),
                SolverOptions::default(),
                torques,
                t,
                exp.state(),
            )
            .unwrap()
            .outputs()
            .mesh
            .map(|m| m.force);
            let b = reference.outputs().mesh.map(|m| m.force);
            worst = worst.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs());
        }
    }
    let changes = sys.changes.len();
    println!(
        "6700 rpm, 25 periods: {changes} mode changes, {} located events, {disagreements} disagreements, force error {:.2e} F_st",
        exp.stats().events,
        worst / f_st
    );
    assert_eq!(disagreements, 0);
    assert!((90..=110).contains(&changes), "{changes} mode changes");
    assert!(worst / f_st < 1e-4, "force error {:e} F_st", worst / f_st);
}
