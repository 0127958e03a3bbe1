//! The integrator on the harmonic oscillator, whose exact solution is known: order of the
//! method and of its dense output, tolerance, exact arrival, call splitting.

use double_helical_gear::solver::{Integrator, OdeSystem, Settings};
use std::f64::consts::PI;

/// x'' = -w^2 x with x(0) = 1, x'(0) = 0: x = cos(w t).
struct Oscillator {
    w: f64,
}

impl OdeSystem<2> for Oscillator {
    const N_EVENTS: usize = 0;
    fn rhs(&self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = -self.w * self.w * y[0];
    }
}

const W: f64 = 2.0 * PI * 50.0;

fn exact(t: f64) -> [f64; 2] {
    [(W * t).cos(), -W * (W * t).sin()]
}

/// Error in units of each state's scale (1 for x, w for x').
fn scaled_error(y: &[f64; 2], t: f64) -> f64 {
    let e = exact(t);
    ((y[0] - e[0]).abs()).max((y[1] - e[1]).abs() / W)
}

fn settings(rtol: f64, h_max: f64) -> Settings<2> {
    Settings {
        rtol,
        scale: [1.0, W],
        h_max,
        h_min: 0.0,
        max_steps_per_call: 0,
    }
}

fn integrator(rtol: f64, h_max: f64) -> Integrator<2> {
    Integrator::new(settings(rtol, h_max), 0.0, [1.0, 0.0]).unwrap()
}

/// The exact flow over `dt` from the state `y` (not from the initial condition): the
/// reference for the local error of one step.
fn flow(y: &[f64; 2], dt: f64) -> [f64; 2] {
    let (c, s) = ((W * dt).cos(), (W * dt).sin());
    [y[0] * c + y[1] / W * s, -y[0] * W * s + y[1] * c]
}

fn scaled_diff(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs() / W)
}

/// Largest errors over steps of exactly `h` (a loose tolerance leaves the step at h_max,
/// and one call per step ends each step on the grid): (global error at the step ends,
/// local error of the step ends, local error of the dense output at the quarter points).
fn fixed_step_errors(h: f64, t_end: f64) -> (f64, f64, f64) {
    let mut sys = Oscillator { w: W };
    let mut ode = integrator(0.1, h);
    let n = (t_end / h).round() as usize;
    let (mut global, mut local, mut dense) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=n {
        let (t0, y0) = (ode.time(), *ode.y());
        let t1 = k as f64 * h;
        ode.advance_to(&mut sys, t1, &mut |_, _| {}).unwrap();
        global = global.max(scaled_error(ode.y(), t1));
        local = local.max(scaled_diff(ode.y(), &flow(&y0, t1 - t0)));
        for q in [0.25, 0.5, 0.75] {
            let t = t0 + q * (t1 - t0);
            dense = dense.max(scaled_diff(&ode.dense(t).unwrap(), &flow(&y0, t - t0)));
        }
    }
    assert_eq!(ode.stats().steps, n as u64, "one step per call");
    assert_eq!(ode.stats().rejected, 0);
    (global, local, dense)
}

#[test]
fn fifth_order_at_the_nodes_fourth_order_dense_output() {
    let period = 1.0 / 50.0;
    let coarse = fixed_step_errors(period / 16.0, 0.2);
    let fine = fixed_step_errors(period / 32.0, 0.2);
    let ratio = |a: f64, b: f64| a / b;
    let (global, local, dense) = (
        ratio(coarse.0, fine.0),
        ratio(coarse.1, fine.1),
        ratio(coarse.2, fine.2),
    );
    eprintln!("halving h divides: global {global}, local {local}, dense local {dense}");
    // Order 5: global error O(h^5) (factor 32), local error O(h^6) (factor 64).
    assert!(
        (26.0..40.0).contains(&global),
        "global error ratio {global}"
    );
    assert!((52.0..76.0).contains(&local), "local error ratio {local}");
    // Continuous extension of order 4: local error O(h^5) (factor 32).
    assert!(
        (26.0..40.0).contains(&dense),
        "dense local error ratio {dense}"
    );
}

#[test]
fn global_error_follows_the_tolerance() {
    let mut sys = Oscillator { w: W };
    let t_end = 0.2; // 10 periods
    let mut errors = Vec::new();
    for rtol in [1e-5, 1e-7, 1e-9] {
        let mut ode = integrator(rtol, 0.0);
        ode.advance_to(&mut sys, t_end, &mut |_, _| {}).unwrap();
        let err = scaled_error(ode.y(), t_end);
        // Ten periods of steps whose local error is at most rtol each.
        assert!(err < 20.0 * rtol, "rtol {rtol}: error {err}");
        eprintln!("rtol {rtol}: scaled error {err:e}");
        errors.push(err);
    }
    // Tightening the tolerance 100-fold must gain at least 30-fold.
    assert!(
        errors[0] / errors[1] > 30.0 && errors[1] / errors[2] > 30.0,
        "{errors:?}"
    );
}

#[test]
fn arrives_exactly_and_keeps_its_natural_step() {
    let mut sys = Oscillator { w: W };
    let mut ode = integrator(1e-6, 0.0);
    let t1 = 0.1 + 0.2; // not representable: 0.30000000000000004
    ode.advance_to(&mut sys, t1, &mut |_, _| {}).unwrap();
    assert_eq!(ode.time().to_bits(), t1.to_bits());
    let natural = ode.step_size();
    // A sliver of a step: 1/1000 of the natural step.
    let t2 = t1 + natural * 1e-3;
    ode.advance_to(&mut sys, t2, &mut |_, _| {}).unwrap();
    assert_eq!(ode.time().to_bits(), t2.to_bits());
    assert_eq!(
        ode.step_size(),
        natural,
        "the sliver must not change the natural step"
    );
    assert!(
        scaled_error(ode.y(), t2) < 50.0 * 1e-6,
        "{}",
        scaled_error(ode.y(), t2)
    );
    // Asking for the present time is a no-op; asking for the past is refused.
    let before = ode.state();
    ode.advance_to(&mut sys, t2, &mut |_, _| {}).unwrap();
    assert_eq!(ode.state(), before);
    assert!(ode.advance_to(&mut sys, t2 - 1e-3, &mut |_, _| {}).is_err());
    assert!(ode.advance_to(&mut sys, f64::NAN, &mut |_, _| {}).is_err());
    assert_eq!(ode.state(), before);
}

#[test]
fn many_small_calls_cost_and_match_one_long_call() {
    let mut sys = Oscillator { w: W };
    let rtol = 1e-6;
    let t_end = 0.5;
    let mut long = integrator(rtol, 0.0);
    long.advance_to(&mut sys, t_end, &mut |_, _| {}).unwrap();
    let calls = 1000;
    let mut short = integrator(rtol, 0.0);
    for k in 1..=calls {
        short
            .advance_to(&mut sys, t_end * k as f64 / calls as f64, &mut |_, _| {})
            .unwrap();
    }
    assert_eq!(short.time(), t_end);
    let (e_long, e_short) = (
        scaled_error(long.y(), t_end),
        scaled_error(short.y(), t_end),
    );
    assert!(
        e_long < 50.0 * rtol && e_short < 50.0 * rtol,
        "{e_long} {e_short}"
    );
    // A call boundary adds at most one (shortened) step: the natural step survives it.
    let (s_long, s_short) = (long.stats().steps, short.stats().steps);
    assert!(
        s_short <= s_long + calls,
        "{s_short} steps in {calls} calls vs {s_long} in one"
    );
    assert!(short.stats().rejected <= long.stats().rejected + 2);
}

#[test]
fn refuses_bad_settings_and_states() {
    let bad = |s: Settings<2>| {
        Integrator::new(s, 0.0, [1.0, 0.0])
            .err()
            .map(|e| e.to_string())
    };
    let msg = bad(Settings {
        rtol: 0.0,
        ..settings(1e-6, 0.0)
    })
    .unwrap();
    assert!(msg.contains("rtol"), "{msg}");
    assert!(bad(Settings {
        rtol: 0.2,
        ..settings(1e-6, 0.0)
    })
    .unwrap()
    .contains("rtol"));
    assert!(bad(Settings {
        scale: [1.0, 0.0],
        ..settings(1e-6, 0.0)
    })
    .unwrap()
    .contains("scale[1]"));
    assert!(bad(Settings {
        h_max: -1.0,
        ..settings(1e-6, 0.0)
    })
    .unwrap()
    .contains("h_max"));
    assert!(bad(Settings {
        h_min: 1.0,
        h_max: 0.5,
        ..settings(1e-6, 0.0)
    })
    .unwrap()
    .contains("h_min"));
    assert!(Integrator::new(settings(1e-6, 0.0), 0.0, [f64::NAN, 0.0]).is_err());
}

#[test]
fn stops_at_the_last_accepted_step_when_it_cannot_proceed() {
    let mut sys = Oscillator { w: W };
    // Too many steps: 5 attempts cannot cover 10 periods.
    let mut ode = Integrator::new(
        Settings {
            max_steps_per_call: 5,
            ..settings(1e-6, 0.0)
        },
        0.0,
        [1.0, 0.0],
    )
    .unwrap();
    let err = ode.advance_to(&mut sys, 0.2, &mut |_, _| {}).unwrap_err();
    assert!(err.to_string().contains("5 step attempts"), "{err}");
    let t_stop = ode.time();
    assert!(t_stop > 0.0 && t_stop < 0.2);
    assert!(
        scaled_error(ode.y(), t_stop) < 1e-5,
        "the state is the accepted one at t_stop"
    );

    // A minimum step far above what the tolerance needs.
    let mut ode = Integrator::new(
        Settings {
            h_min: 1e-3,
            ..settings(1e-9, 0.0)
        },
        0.0,
        [1.0, 0.0],
    )
    .unwrap();
    let err = ode.advance_to(&mut sys, 0.2, &mut |_, _| {}).unwrap_err();
    assert!(err.to_string().contains("below the minimum"), "{err}");
    assert_eq!(ode.time(), 0.0);
    assert_eq!(ode.y(), &[1.0, 0.0]);
}

/// Blows up in finite time: y' = y^2, y(0) = 1 has the pole at t = 1.
struct Blowup;

impl OdeSystem<1> for Blowup {
    const N_EVENTS: usize = 0;
    fn rhs(&self, _t: f64, y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = y[0] * y[0];
    }
}

#[test]
fn a_diverging_solution_is_an_error_not_a_hang() {
    let s = Settings {
        rtol: 1e-6,
        scale: [1.0],
        h_max: 0.0,
        h_min: 1e-12,
        max_steps_per_call: 0,
    };
    let mut ode = Integrator::new(s, 0.0, [1.0]).unwrap();
    let err = ode
        .advance_to(&mut Blowup, 2.0, &mut |_, _| {})
        .unwrap_err();
    let t = ode.time();
    // The numerical pole lags the exact one slightly; the solver stops near it with
    // the last accepted, finite, huge state.
    assert!((t - 1.0).abs() < 1e-3, "stopped at {t}: {err}");
    assert!(ode.y()[0].is_finite() && ode.y()[0] > 1e4, "{}", ode.y()[0]);
}
