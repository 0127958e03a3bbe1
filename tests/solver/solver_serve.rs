//! `Integrator::serve_to`: calls much shorter than the natural step served from one step
//! taken ahead, on a hybrid system whose discrete state (which wall it touches) changes
//! only in `switch`: events are reported, and the discrete state changed, only once the
//! served time reaches them; the answers agree with exact stepping; a step ahead saves,
//! restores and settles.

use double_helical_gear::codec::{Reader, Writer};
use double_helical_gear::solver::{Event, Integrator, OdeSystem, Settings, SolverState, StepAhead};

/// A mass between two walls at +-1 (stiffness 4), driven harmonically; `wall` is the wall
/// it touches (-1, 0, +1), held over a step (the analytic continuation of its force).
#[derive(Clone, Debug, PartialEq)]
struct Walls {
    wall: i8,
    switches: u32,
}

impl OdeSystem<2> for Walls {
    const N_EVENTS: usize = 2;
    fn rhs(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        let spring = match self.wall {
            1 => y[0] - 1.0,
            -1 => y[0] + 1.0,
            _ => 0.0,
        };
        dydt[0] = y[1];
        dydt[1] = -4.0 * spring - 0.05 * y[1] + 0.5 * (1.3 * t).cos();
    }
    fn events(&self, _t: f64, y: &[f64; 2], g: &mut [f64]) {
        g[0] = y[0] - 1.0;
        g[1] = y[0] + 1.0;
    }
    fn switch(&mut self, _t: f64, _y: &[f64; 2], events: &[Event]) -> Option<u32> {
        for e in events {
            self.wall = match (e.index, e.rising) {
                (0, true) => 1,
                (1, false) => -1,
                _ => 0,
            };
        }
        self.switches += 1;
        Some(0)
    }
}

fn integrator() -> Integrator<2> {
    let s = Settings {
        rtol: 1e-7,
        scale: [1.0, 2.0],
        h_max: 0.0,
        h_min: 0.0,
        max_steps_per_call: 0,
    };
    Integrator::new(s, 0.0, [0.0, 1.5]).unwrap()
}

fn start() -> Walls {
    Walls {
        wall: 0,
        switches: 0,
    }
}

/// Serves calls of `dt` up to `to`; checks at each call that the events reported lie in
/// it and that the discrete state is the one they lead to. Returns the events.
fn serve(ode: &mut Integrator<2>, sys: &mut Walls, to: f64, dt: f64) -> Vec<Event> {
    let mut all = Vec::new();
    let mut t = ode.time();
    while t < to {
        let t_end = (t + dt).min(to);
        let mut events = Vec::new();
        ode.serve_to(sys, t_end, &mut |e: &Event, _: &[f64; 2]| events.push(*e))
            .unwrap();
        assert_eq!(ode.time(), t_end);
        for e in &events {
            assert!(
                e.time > t && e.time <= t_end,
                "{e:?} reported in ({t}, {t_end}]"
            );
        }
        let x = ode.state_at_time()[0];
        match sys.wall {
            1 => assert!(x > 1.0 - 1e-6, "touching +1 at x = {x}"),
            -1 => assert!(x < -1.0 + 1e-6, "touching -1 at x = {x}"),
            _ => assert!(x.abs() < 1.0 + 1e-6, "free at x = {x}"),
        }
        all.extend(events);
        t = t_end;
    }
    all
}

#[test]
fn short_calls_report_events_when_reached_and_agree_with_exact_steps() {
    let mut exact = integrator();
    let mut exact_sys = start();
    let mut exact_events = Vec::new();
    for k in 1..=200 {
        let on = &mut |e: &Event, _: &[f64; 2]| exact_events.push(*e);
        exact
            .advance_to(&mut exact_sys, k as f64 * 0.1, on)
            .unwrap();
    }
    let mut ode = integrator();
    let mut sys = start();
    let events = serve(&mut ode, &mut sys, 20.0, 1e-3);
    assert!(events.len() > 4, "{} events", events.len());
    assert_eq!(events.len(), exact_events.len());
    for (a, b) in events.iter().zip(&exact_events) {
        assert_eq!((a.index, a.rising), (b.index, b.rising));
        assert!((a.time - b.time).abs() < 1e-5, "{a:?} vs {b:?}");
    }
    assert_eq!(sys.wall, exact_sys.wall);
    let (x, y) = (ode.state_at_time(), *exact.y());
    assert!(
        (x[0] - y[0]).abs() < 1e-4 && (x[1] - y[1]).abs() < 1e-4,
        "{x:?} vs {y:?}"
    );
    // 20000 calls, a few hundred steps.
    assert!(ode.stats().steps < 2000, "{} steps", ode.stats().steps);
}

#[test]
fn a_step_ahead_saves_restores_and_settles() {
    let mut ode = integrator();
    let mut sys = start();
    serve(&mut ode, &mut sys, 3.0, 1e-3);
    let mut t = 3.0;
    while ode.step_ahead_state().is_none() {
        t += 1e-3;
        ode.serve_to(&mut sys, t, &mut |_, _| {}).unwrap();
    }
    let ahead = *ode.step_ahead_state().unwrap();
    assert!(ahead.time < ode.state().t, "the integrator is ahead");

    // Saved (state and step ahead, through the codec) and restored: bit-exact.
    let mut w = Writer::default();
    w.block(&ode.state().to_bytes());
    ahead.write(&mut w);
    let mut r = Reader::new(&w.bytes);
    let state = SolverState::<2>::from_bytes(r.block("state").unwrap()).unwrap();
    let read = StepAhead::<2>::read(&mut r, state.t).unwrap();
    r.finish("saved").unwrap();
    assert_eq!(read, ahead);
    let mut copy = integrator();
    copy.set_state(&state).unwrap();
    copy.set_step_ahead(Some(read)).unwrap();
    let mut copy_sys = sys.clone();
    assert_eq!(copy.time(), ode.time());
    let first = serve(&mut ode, &mut sys, 8.0, 1e-3);
    let second = serve(&mut copy, &mut copy_sys, 8.0, 1e-3);
    assert!(!first.is_empty());
    assert_eq!(first, second);
    assert_eq!(ode.state(), copy.state());
    assert_eq!(sys, copy_sys);
    assert_eq!(
        ode.state_at_time().map(f64::to_bits),
        copy.state_at_time().map(f64::to_bits)
    );

    // A served time outside its step is refused.
    let mut bad = ahead;
    bad.time = ahead.step.span().0 - 1.0;
    assert!(copy.set_step_ahead(Some(bad)).is_err());

    // Settled: back at the served time, at the state answered there.
    let mut t = 8.0;
    while ode.step_ahead_state().is_none() {
        t += 1e-3;
        ode.serve_to(&mut sys, t, &mut |_, _| {}).unwrap();
    }
    let (time, y) = (ode.time(), ode.state_at_time());
    ode.settle();
    assert!(ode.step_ahead_state().is_none());
    assert_eq!(ode.state().t, time);
    assert_eq!(ode.y().map(f64::to_bits), y.map(f64::to_bits));
    serve(&mut ode, &mut sys, 9.0, 1e-3);
}
