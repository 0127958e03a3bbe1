//! Event location on a dead-zone oscillator (the gear mesh's backlash in one degree of
//! freedom), whose crossing times are known in closed form.

use double_helical_gear::solver::{Event, Integrator, OdeSystem, Settings};
use std::f64::consts::PI;

/// x'' = -w^2 f(x) with the dead zone f of half-gap b; x(0) = 0, x'(0) = v: free flight
/// at speed v between the walls at +-b, half a sine period of contact at each wall.
#[derive(Clone, Copy)]
struct DeadZone {
    w: f64,
    b: f64,
    /// Whether the walls are reported as events (false: the integrator steps blindly).
    with_events: bool,
}

fn dead_zone(x: f64, b: f64) -> f64 {
    if x > b {
        x - b
    } else if x < -b {
        x + b
    } else {
        0.0
    }
}

impl OdeSystem<2> for DeadZone {
    const N_EVENTS: usize = 2;
    fn rhs(&self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = -self.w * self.w * dead_zone(y[0], self.b);
    }
    fn events(&self, _t: f64, y: &[f64; 2], g: &mut [f64]) {
        if self.with_events {
            g[0] = y[0] - self.b;
            g[1] = y[0] + self.b;
        } else {
            g[0] = 1.0;
            g[1] = 1.0;
        }
    }
}

const SYS: DeadZone = DeadZone {
    w: 1.0,
    b: 1.0,
    with_events: true,
};
const V: f64 = 1.0;

/// The exact events (time, index, rising) up to `t_end`.
fn exact_events(t_end: f64) -> Vec<(f64, usize, bool)> {
    let (contact, flight) = (PI / SYS.w, 2.0 * SYS.b / V);
    let pattern = [
        (contact, 0, false),
        (flight, 1, false),
        (contact, 1, true),
        (flight, 0, true),
    ];
    let mut out = vec![(SYS.b / V, 0, true)];
    let mut k = 0;
    loop {
        let (dt, index, rising) = pattern[k % 4];
        let t = out.last().unwrap().0 + dt;
        if t > t_end {
            return out;
        }
        out.push((t, index, rising));
        k += 1;
    }
}

fn integrator(rtol: f64) -> Integrator<2> {
    let settings = Settings {
        rtol,
        scale: [SYS.b, SYS.b * SYS.w],
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    Integrator::new(settings, 0.0, [0.0, V]).unwrap()
}

/// Runs to each of `stops` in turn, recording the events with the state the callback saw.
fn run(sys: &mut DeadZone, rtol: f64, stops: &[f64]) -> (Integrator<2>, Vec<(Event, [f64; 2])>) {
    let mut ode = integrator(rtol);
    let mut seen = Vec::new();
    for &t in stops {
        ode.advance_to(sys, t, &mut |e: &Event, y: &[f64; 2]| seen.push((*e, *y)))
            .unwrap();
    }
    (ode, seen)
}

#[test]
fn locates_every_wall_contact_once_at_its_exact_time() {
    let t_end = 5.0 * (2.0 * PI + 4.0);
    let rtol = 1e-8;
    let (ode, seen) = run(&mut SYS.clone(), rtol, &[t_end]);
    let exact = exact_events(t_end);
    assert_eq!(seen.len(), exact.len(), "{seen:?}");
    assert_eq!(ode.stats().events, exact.len() as u64);
    let mut worst = 0.0f64;
    let mut worst_interval = 0.0f64;
    for (k, ((event, y), (t, index, rising))) in seen.iter().zip(&exact).enumerate() {
        if k > 0 {
            let interval = event.time - seen[k - 1].0.time;
            worst_interval = worst_interval.max((interval - (t - exact[k - 1].0)).abs());
        }
        assert_eq!((event.index, event.rising), (*index, *rising), "at t = {t}");
        worst = worst.max((event.time - t).abs());
        // The step ended at the event: the state is on the wall.
        let wall = if *index == 0 { SYS.b } else { -SYS.b };
        assert!(
            (y[0] - wall).abs() < 1e-9,
            "x = {} at the event at {t}",
            y[0]
        );
    }
    eprintln!(
        "{} events, worst time error {worst:e} s, worst interval error {worst_interval:e} s, {:?}",
        seen.len(),
        ode.stats()
    );
    // A contact arc takes about 30 steps of local error up to rtol each.
    assert!(
        worst_interval < 30.0 * rtol,
        "worst interval error {worst_interval:e}"
    );
    // 20 contacts over 51 s: the timing drifts with the phase error of the contact arcs,
    // a few tolerances per contact.
    assert!(worst < 1e-6, "worst event time error {worst:e}");
    // The first wall is reached in free flight, which the method integrates exactly:
    // located to the bracket width.
    assert!((seen[0].0.time - 1.0).abs() < 1e-12, "{}", seen[0].0.time);
}

#[test]
fn ending_steps_at_the_kinks_is_cheaper_than_stepping_across_at_the_same_accuracy() {
    let t_end = 5.0 * (2.0 * PI + 4.0);
    let blind_sys = DeadZone {
        with_events: false,
        ..SYS
    };
    // After whole periods the oscillator is back at its start, x = 0, x' = v: the error
    // after 10 contacts is |x|. (error, rhs evaluations, rejections) per tolerance.
    let measure = |sys: &DeadZone, rtol: f64| {
        let (ode, seen) = run(&mut sys.clone(), rtol, &[t_end]);
        assert_eq!(seen.is_empty(), !sys.with_events);
        eprintln!(
            "rtol {rtol:e}: {:?} error {:e}",
            ode.stats(),
            ode.y()[0].abs()
        );
        (
            ode.y()[0].abs(),
            ode.stats().rhs_evals,
            ode.stats().rejected,
        )
    };
    let tolerances = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
    let with: Vec<_> = tolerances[..3].iter().map(|&r| measure(&SYS, r)).collect();
    let blind: Vec<_> = tolerances.iter().map(|&r| measure(&blind_sys, r)).collect();
    // At rtol 1e-8: stepping across a kink fails the error test again and again; ending
    // the steps at the kinks saves most of those attempts.
    assert!(
        2 * with[2].2 < blind[2].2,
        "rejections {:?} vs {:?}",
        with[2],
        blind[2]
    );
    for (k, w) in with.iter().enumerate() {
        // At the same tolerance the blind run is less accurate.
        assert!(w.0 < blind[k].0, "error {w:?} vs {:?}", blind[k]);
        // At the same accuracy: the cheapest blind run as accurate costs more.
        let cheapest = blind.iter().filter(|b| b.0 <= w.0).map(|b| b.1).min();
        let cheapest = cheapest.unwrap_or_else(|| panic!("no blind run as accurate as {w:?}"));
        assert!(
            (w.1 as f64) < 0.8 * cheapest as f64,
            "rhs evaluations {} with events, {cheapest} blind at the same accuracy",
            w.1
        );
    }
}

#[test]
fn call_boundaries_neither_lose_nor_repeat_events() {
    let t_end = 2.0 * (2.0 * PI + 4.0);
    let (_, one_call) = run(&mut SYS.clone(), 1e-8, &[t_end]);
    // Stops exactly on the first event (x = v t reaches b at t = 1 exactly), right
    // after it, and on a grid of 1000 calls.
    let mut stops = vec![1.0, 1.0 + 1e-15, 1.0 + 1e-9];
    stops.extend(
        (1..=1000)
            .map(|k| t_end * k as f64 / 1000.0)
            .filter(|t| *t > 1.1),
    );
    let (ode, many_calls) = run(&mut SYS.clone(), 1e-8, &stops);
    assert_eq!(ode.time(), t_end);
    assert_eq!(many_calls.len(), one_call.len());
    for ((a, _), (b, _)) in many_calls.iter().zip(&one_call) {
        assert_eq!((a.index, a.rising), (b.index, b.rising));
        assert!((a.time - b.time).abs() < 1e-7, "{} vs {}", a.time, b.time);
    }
    assert!(
        (many_calls[0].0.time - 1.0).abs() < 1e-12,
        "{}",
        many_calls[0].0.time
    );
}

/// Two identical copies of the oscillator: their events coincide exactly.
struct Twins(DeadZone);

impl OdeSystem<4> for Twins {
    const N_EVENTS: usize = 4;
    fn rhs(&self, t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        self.0.rhs(t, &[y[0], y[1]], &mut a);
        self.0.rhs(t, &[y[2], y[3]], &mut b);
        *dydt = [a[0], a[1], b[0], b[1]];
    }
    fn events(&self, t: f64, y: &[f64; 4], g: &mut [f64]) {
        self.0.events(t, &[y[0], y[1]], &mut g[0..2]);
        self.0.events(t, &[y[2], y[3]], &mut g[2..4]);
    }
}

#[test]
fn simultaneous_events_end_one_step_and_are_reported_once_each() {
    let t_end = 2.0 * (2.0 * PI + 4.0);
    let (single, single_events) = run(&mut SYS.clone(), 1e-8, &[t_end]);
    let settings = Settings {
        rtol: 1e-8,
        scale: [1.0; 4],
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    let mut ode = Integrator::new(settings, 0.0, [0.0, V, 0.0, V]).unwrap();
    let mut seen = Vec::new();
    ode.advance_to(&mut Twins(SYS), t_end, &mut |e: &Event, _: &[f64; 4]| {
        seen.push(*e)
    })
    .unwrap();
    assert_eq!(seen.len(), 2 * single_events.len());
    for (pair, (one, _)) in seen.chunks(2).zip(&single_events) {
        assert_eq!(pair[0].time, pair[1].time);
        assert_eq!((pair[0].index, pair[1].index), (one.index, one.index + 2));
        // The RMS error norm of two copies rounds differently from that of one.
        assert!(
            (pair[0].time - one.time).abs() < 1e-9,
            "{} vs {}",
            pair[0].time,
            one.time
        );
    }
    // The same steps as one copy alone: no extra sliver step for the twin's event.
    let (steps, single_steps) = (ode.stats().steps, single.stats().steps);
    assert!(
        steps <= single_steps + 2,
        "{steps} steps for twins, {single_steps} for one"
    );
}
