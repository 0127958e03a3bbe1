//! `Simulation` under `solver.method = exponential` (docs/model.md section 9): its
//! forces against the tight reference next to `dopri5`'s at the default tolerance, its
//! steps, contact loss, saved states, early stops at a switch, torque changes, and the
//! refused combinations.

use double_helical_gear::model::{ContactMode, FrictionLaw, Params, Torques};
use double_helical_gear::simulation::{SimError, Simulation, SolverMethod, SolverOptions};
use std::f64::consts::PI;

fn options(method: SolverMethod, rtol: f64) -> SolverOptions {
    SolverOptions {
        method,
        rtol,
        ..SolverOptions::default()
    }
}

fn at_speed(rpm: f64, method: SolverMethod, rtol: f64) -> Simulation {
    let params = Params {
        speed: rpm * PI / 30.0,
        ..Params::default()
    };
    Simulation::new(params, options(method, rtol), Torques::default(), 0.0).unwrap()
}

fn bits(y: &[f64; 24]) -> [u64; 24] {
    y.map(f64::to_bits)
}

/// The mesh forces at the ends of `periods` mesh periods (calls one period long), and
/// the steps taken.
fn forces(sim: &mut Simulation, periods: usize) -> (Vec<[f64; 2]>, u64) {
    let period = 2.0 * PI / sim.geometry().w_h;
    let f = (1..=periods)
        .map(|k| {
            sim.advance_to(k as f64 * period).unwrap();
            sim.outputs().mesh.map(|m| m.force)
        })
        .collect();
    (f, sim.stats().steps)
}

/// The largest error of either helix's force against `reference`, in F_st.
fn error(f: &[[f64; 2]], reference: &[[f64; 2]], f_st: f64) -> f64 {
    f.iter()
        .zip(reference)
        .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
        .fold(0.0, f64::max)
        / f_st
}

/// Both methods at the default tolerance against `dopri5` at rtol 1e-12: (error of
/// dopri5, error of the exponential method, steps of each).
fn compare(rpm: f64, periods: usize) -> (f64, f64, u64, u64) {
    let mut reference = at_speed(rpm, SolverMethod::Dopri5, 1e-12);
    let f_st = reference.model().static_force(Torques::default());
    let (exact, _) = forces(&mut reference, periods);
    let (d, d_steps) = forces(&mut at_speed(rpm, SolverMethod::Dopri5, 1e-6), periods);
    let (e, e_steps) = forces(&mut at_speed(rpm, SolverMethod::Exponential, 1e-6), periods);
    (
        error(&d, &exact, f_st),
        error(&e, &exact, f_st),
        d_steps,
        e_steps,
    )
}

#[test]
fn the_paper_case_is_within_dopri5s_error_in_less_than_half_its_steps() {
    let (dopri5, exponential, d_steps, e_steps) = compare(5000.0, 100);
    eprintln!("5000 rpm: dopri5 {dopri5:.3e} ({d_steps} steps), exponential {exponential:.3e} ({e_steps} steps)");
    assert!(dopri5 > 1e-6 && dopri5 < 1e-4, "dopri5's error {dopri5:e}");
    assert!(
        exponential <= dopri5,
        "{exponential:e} against dopri5's {dopri5:e}"
    );
    assert!(
        2 * e_steps < d_steps,
        "{e_steps} steps against dopri5's {d_steps}"
    );
}

#[test]
fn contact_loss_at_6700_rpm_is_within_dopri5s_error() {
    let (dopri5, exponential, d_steps, e_steps) = compare(6700.0, 100);
    eprintln!("6700 rpm: dopri5 {dopri5:.3e} ({d_steps} steps), exponential {exponential:.3e} ({e_steps} steps)");
    assert!(dopri5 > 1e-6 && dopri5 < 1e-4, "dopri5's error {dopri5:e}");
    assert!(
        exponential <= dopri5,
        "{exponential:e} against dopri5's {dopri5:e}"
    );
}

#[test]
fn a_saved_state_continues_to_the_bit_through_contact_loss() {
    let mut sim = at_speed(6700.0, SolverMethod::Exponential, 1e-6);
    let dt = 2.3e-5;
    let run = |sim: &mut Simulation, t_end: f64| {
        while sim.time() < t_end {
            sim.advance_to((sim.time() + dt).min(t_end)).unwrap();
        }
    };
    run(&mut sim, 0.004);
    let saved = sim.save();
    run(&mut sim, 0.008);
    let (first, stats, modes) = (sim.state(), sim.stats(), sim.modes());
    assert!(stats.events > 10, "contact loss: {} events", stats.events);
    let mut other = at_speed(6700.0, SolverMethod::Exponential, 1e-6);
    other.restore(&saved).unwrap();
    assert_eq!(other.time(), 0.004);
    run(&mut other, 0.008);
    assert_eq!(bits(&other.state()), bits(&first));
    assert_eq!(other.stats(), stats);
    assert_eq!(other.modes(), modes);
    // Not into a simulation of the other method; nothing changes there.
    let mut dopri5 = at_speed(6700.0, SolverMethod::Dopri5, 1e-6);
    let before = dopri5.state();
    match dopri5.restore(&saved) {
        Err(SimError::State(m)) => assert!(m.contains("exponential"), "{m}"),
        other => panic!("expected a State error, got {other:?}"),
    }
    assert_eq!(bits(&dopri5.state()), bits(&before));
    // A truncated buffer is refused.
    match other.restore(&saved[..saved.len() - 3]) {
        Err(SimError::State(m)) => assert!(m.contains("truncated"), "{m}"),
        other => panic!("expected a State error, got {other:?}"),
    }
}

#[test]
fn a_call_stops_at_the_first_contact_change_on_the_same_trajectory() {
    let mut whole = at_speed(6700.0, SolverMethod::Exponential, 1e-6);
    let mut stopped = whole.clone();
    let t_end = 0.003;
    whole.advance_to(t_end).unwrap();
    let mut stops = 0;
    while stopped.time() < t_end {
        let changes = stopped.advance(t_end, true).unwrap();
        if stopped.time() < t_end {
            assert!(
                !changes.is_empty(),
                "stopped at {} without a change",
                stopped.time()
            );
            assert_eq!(changes.last().unwrap().time, stopped.time());
            stops += 1;
        }
    }
    assert!(stops > 5, "{stops} stops");
    assert_eq!(bits(&stopped.state()), bits(&whole.state()));
    assert_eq!(stopped.modes(), whole.modes());
}

#[test]
fn torque_steps_and_ramps_follow_dopri5() {
    let mut runs = [
        at_speed(5000.0, SolverMethod::Dopri5, 1e-6),
        at_speed(5000.0, SolverMethod::Exponential, 1e-6),
        at_speed(5000.0, SolverMethod::Dopri5, 1e-11),
    ];
    let base = Torques::default();
    for sim in runs.iter_mut() {
        sim.advance_to(0.002).unwrap();
        sim.set_torques(Torques {
            motor: 1.5 * base.motor,
            load: 1.5 * base.load,
        })
        .unwrap();
        sim.advance_to(0.004).unwrap();
        sim.set_torque_rates(Torques {
            motor: -100.0 * base.motor,
            load: -100.0 * base.load,
        })
        .unwrap();
        sim.advance_to(0.006).unwrap();
    }
    let f_st = runs[2].model().static_force(base);
    let force = |s: &Simulation| s.outputs().mesh.map(|m| m.force);
    let [d, e, exact] = [force(&runs[0]), force(&runs[1]), force(&runs[2])];
    let err = |a: [f64; 2]| (a[0] - exact[0]).abs().max((a[1] - exact[1]).abs()) / f_st;
    eprintln!(
        "after a torque step and a ramp: dopri5 {:.2e}, exponential {:.2e}",
        err(d),
        err(e)
    );
    // The ramp ended at 1.3 times the start torques.
    let t = runs[1].torques();
    assert!((t.motor / base.motor - 1.3).abs() < 1e-12, "{t:?}");
    assert!(
        err(e) <= err(d),
        "exponential {:e}, dopri5 {:e}",
        err(e),
        err(d)
    );
    assert!(
        exact[0] > 1.2 * f_st / 2.0,
        "the forces follow the torque: {exact:?}"
    );
}

#[test]
fn the_friction_is_refused_by_name() {
    let params = Params {
        friction_law: FrictionLaw::Constant,
        ..Params::default()
    };
    let built = Simulation::new(
        params,
        options(SolverMethod::Exponential, 1e-6),
        Torques::default(),
        0.0,
    );
    match built {
        Err(SimError::Option { option, message }) => {
            assert_eq!(option, "method");
            assert!(message.contains("friction"), "{message}");
        }
        other => panic!("expected an Option error, got {other:?}"),
    }
}

#[test]
fn the_contact_modes_agree_with_dopri5_through_contact_loss() {
    let mut d = at_speed(6700.0, SolverMethod::Dopri5, 1e-9);
    let mut e = at_speed(6700.0, SolverMethod::Exponential, 1e-9);
    let (mut separated, mut disagree) = (0, 0);
    for k in 1..=400 {
        let t = k as f64 * 1e-5;
        d.advance_to(t).unwrap();
        e.advance_to(t).unwrap();
        separated += d
            .modes()
            .iter()
            .filter(|m| **m == ContactMode::Separated)
            .count();
        disagree += usize::from(d.modes() != e.modes());
    }
    assert!(
        separated > 50,
        "contact loss: {separated} separated samples"
    );
    assert_eq!(disagree, 0, "modes disagree at {disagree} of 400 samples");
}
