//! docs/model.md section 10, check 8 (in process): the contact modes as a hybrid system.
//! The switching instants do not depend on the communication step, the reduced angular
//! momentum identity holds through every impact under every law, `noTension` never
//! pulls, separated teeth carry exactly no force under `kelvinVoigt` and `noTension`, and
//! a state saved while separated restores bit-exactly with its modes. The convergence
//! matrix through the packaged FMU is `fmu_contact`.

use double_helical_gear::model::{ContactLaw, ContactMode, Params, Torques};
use double_helical_gear::simulation::{ContactEvent, Simulation, SolverOptions};
use std::f64::consts::PI;

const LAWS: [ContactLaw; 3] = [
    ContactLaw::Paper,
    ContactLaw::KelvinVoigt,
    ContactLaw::NoTension,
];

/// Contact loss about a third of the time at the paper's torques.
fn at_6700rpm(law: ContactLaw) -> Params {
    Params {
        speed: 6700.0 * PI / 30.0,
        contact_law: law,
        ..Params::default()
    }
}

/// Light-load rattle: 1/30 of the paper's torques at 700 rad/s.
fn rattle(law: ContactLaw) -> (Params, Torques) {
    let p = Params {
        speed: 700.0,
        contact_law: law,
        ..Params::default()
    };
    (
        p,
        Torques {
            motor: 10.0,
            load: 30.0,
        },
    )
}

/// Every contact change over `t_end` in calls of `h`.
fn switches(p: &Params, torques: Torques, h: f64, t_end: f64) -> Vec<ContactEvent> {
    let mut sim = Simulation::new(p.clone(), SolverOptions::default(), torques, 0.0).unwrap();
    let n = (t_end / h).round() as usize;
    let mut events = Vec::new();
    for k in 1..=n {
        events.extend(sim.advance_to(k as f64 * h).unwrap());
    }
    events
}

#[test]
fn switching_times_do_not_depend_on_the_communication_step() {
    for law in LAWS {
        for (p, torques) in [(at_6700rpm(law), Torques::default()), rattle(law)] {
            let fine = switches(&p, torques, 1e-6, 0.01);
            let coarse = switches(&p, torques, 1e-3, 0.01);
            assert!(fine.len() >= 4, "{law:?}: only {} switches", fine.len());
            assert_eq!(fine.len(), coarse.len(), "{law:?} at {} rad/s", p.speed);
            // Symmetric helices switch within round-off of each other, in either order:
            // compared helix by helix.
            let mut worst: f64 = 0.0;
            for helix in 0..2 {
                let of = |v: &[ContactEvent]| {
                    v.iter()
                        .filter(|e| e.helix == helix)
                        .copied()
                        .collect::<Vec<_>>()
                };
                let (a, b) = (of(&fine), of(&coarse));
                assert_eq!(a.len(), b.len());
                for (a, b) in a.iter().zip(&b) {
                    assert_eq!((a.from, a.to), (b.from, b.to), "{a:?} vs {b:?}");
                    worst = worst.max((a.time - b.time).abs());
                }
            }
            println!(
                "{law:?} at {} rad/s: {} switches, largest time difference {worst:.3e} s",
                p.speed,
                fine.len()
            );
            assert!(
                worst <= 1e-9,
                "{law:?}: switching times differ by {worst} s"
            );
        }
    }
}

#[test]
fn angular_momentum_identity_holds_through_impacts_for_every_law() {
    for law in LAWS {
        // 100 N m of unbalance: the pair speeds up through the contact-loss region.
        let torques = Torques {
            motor: 400.0,
            load: 900.0,
        };
        let p = at_6700rpm(law);
        let mut sim = Simulation::new(p, SolverOptions::default(), torques, 0.0).unwrap();
        let geo = *sim.geometry();
        let ratio = geo.ratio();
        let momentum = |y: &[f64; 24]| {
            geo.j_pinion_half * (y[14] + y[17]) + geo.j_gear_half * ratio * (y[20] + y[23])
        };
        let rate = torques.motor - torques.load * ratio;
        let l0 = momentum(&sim.state());
        let mut impacts = 0;
        for k in 1..=1000 {
            let t = k as f64 * 1e-5;
            impacts += sim
                .advance_to(t)
                .unwrap()
                .iter()
                .filter(|e| e.from.contact() == 0 && e.to.contact() != 0)
                .count();
            let dl = momentum(&sim.state()) - l0;
            assert!(
                (dl - rate * t).abs() <= 1e-9 * rate * t,
                "{law:?}: L - L0 = {dl} vs {} at t = {t}",
                rate * t
            );
        }
        assert!(impacts >= 5, "{law:?}: only {impacts} impacts");
    }
}

#[test]
fn no_tension_never_pulls_and_separated_teeth_carry_no_force() {
    for law in [ContactLaw::KelvinVoigt, ContactLaw::NoTension] {
        let (p, torques) = rattle(law);
        let mut sim = Simulation::new(p, SolverOptions::default(), torques, 0.0).unwrap();
        let (mut separated, mut pulls) = (0, 0);
        for k in 1..=20_000 {
            sim.advance_to(k as f64 * 1e-6).unwrap();
            let o = sim.outputs();
            for (h, modes) in o.mesh.iter().zip(sim.modes()) {
                if modes == ContactMode::Separated {
                    separated += 1;
                    assert_eq!(h.force, 0.0, "{law:?}: force while separated");
                    assert!(h.deflection.abs() <= sim.params().b_n * (1.0 + 1e-9));
                }
                if h.deflection > 0.0 && h.force < 0.0 {
                    pulls += 1;
                    assert_ne!(law, ContactLaw::NoTension, "noTension pulls: {}", h.force);
                }
                if law == ContactLaw::NoTension {
                    assert!(h.force * h.deflection >= 0.0, "pull {} N", h.force);
                }
            }
        }
        println!("{law:?}: {separated} separated samples, {pulls} pulling samples");
        assert!(separated > 1000, "{law:?}: the rattle run never separated");
    }
}

#[test]
fn a_state_saved_while_separated_restores_bit_exactly() {
    for law in LAWS {
        let mut sim = Simulation::new(
            at_6700rpm(law),
            SolverOptions::default(),
            Torques::default(),
            0.0,
        )
        .unwrap();
        let mut t = 0.0;
        while sim.modes()[0] != ContactMode::Separated {
            t += 1e-6;
            sim.advance_to(t).unwrap();
            assert!(t < 0.01, "{law:?}: no separation within 10 ms");
        }
        let saved = sim.save();
        let run = |sim: &mut Simulation| {
            let mut trace = Vec::new();
            for k in 1..=500 {
                let events = sim.advance_to(t + k as f64 * 2e-6).unwrap();
                trace.push((sim.state().map(f64::to_bits), sim.modes(), events));
            }
            trace
        };
        let first = run(&mut sim);
        sim.restore(&saved).unwrap();
        assert_eq!(sim.modes()[0], ContactMode::Separated);
        assert_eq!(run(&mut sim), first, "{law:?}");
        assert!(
            first.iter().any(|(_, _, e)| !e.is_empty()),
            "{law:?}: no switch"
        );
    }
}

#[test]
fn no_tension_modes_agree_with_the_sign_of_the_contact_force() {
    // Every noTension release and re-contact in 0.1 s at 6100, 7000 and 7600 rpm: a helix is
    // released only while its contact force would pull, and in contact only while it
    // pushes (a release that missed its end would let the teeth interpenetrate freely).
    let mut releases = 0;
    for rpm in [6100.0, 7000.0, 7600.0] {
        let p = Params {
            speed: rpm * PI / 30.0,
            contact_law: ContactLaw::NoTension,
            ..Params::default()
        };
        let mut sim =
            Simulation::new(p, SolverOptions::default(), Torques::default(), 0.0).unwrap();
        let f_st = sim.model().static_force(Torques::default());
        for k in 1..=10_000 {
            let t = k as f64 * 1e-5;
            releases += sim
                .advance_to(t)
                .unwrap()
                .iter()
                .filter(|e| e.to == ContactMode::DriveReleased)
                .count();
            let modes = sim.modes();
            let m = sim.model().meshes(t, &sim.state(), modes);
            for (&kv, mode) in m.kelvin_voigt.iter().zip(modes) {
                let tol = 1e-9 * f_st;
                match mode {
                    ContactMode::Drive => assert!(kv >= -tol, "{rpm} rpm, t = {t}: {kv} N"),
                    ContactMode::DriveReleased => {
                        assert!(kv <= tol, "{rpm} rpm, t = {t}: released at {kv} N")
                    }
                    ContactMode::Back => assert!(kv <= tol, "{rpm} rpm, t = {t}: {kv} N"),
                    ContactMode::BackReleased => assert!(kv >= -tol, "{rpm} rpm, t = {t}"),
                    ContactMode::Separated => {}
                }
            }
        }
    }
    assert!(releases > 100, "only {releases} releases");
}

/// FMI 3.0's early return (docs/fmi.md, "FMI 3.0"): a call that stops at each contact
/// change ends exactly at the switching instants of a call that does not, and takes the
/// same trajectory, so a master that is told of every impact sees the forces it would
/// have seen without.
#[test]
fn stopping_at_each_contact_change_keeps_the_trajectory() {
    // 1e-4 s calls span several solver steps; 1e-6 s calls are served from steps taken
    // ahead (docs/decisions.md, "Short communication steps").
    for (law, (h, n)) in LAWS
        .into_iter()
        .flat_map(|l| [(l, (1e-4, 100)), (l, (1e-6, 10_000))])
    {
        for (p, torques) in [(at_6700rpm(law), Torques::default()), rattle(law)] {
            let new = || Simulation::new(p.clone(), SolverOptions::default(), torques, 0.0);
            let (mut through, mut stopping) = (new().unwrap(), new().unwrap());
            let f_st = through.outputs().mesh[0].static_force;
            let mut instants: Vec<f64> = Vec::new();
            let mut stops: Vec<f64> = Vec::new();
            let mut worst_force: f64 = 0.0;
            for k in 1..=n {
                let end = k as f64 * h;
                // Changes within round-off of each other (the two symmetric helices) are
                // one instant, reported at its last change.
                for e in through.advance_to(end).unwrap() {
                    match instants.last_mut() {
                        Some(last) if e.time - *last <= 1e-12 => *last = e.time,
                        _ => instants.push(e.time),
                    }
                }
                loop {
                    let start = stopping.time();
                    let events = stopping.advance(end, true).unwrap();
                    if stopping.time() >= end {
                        break;
                    }
                    let stop = stopping.time();
                    assert!(events.iter().any(|e| e.time == stop), "no change at {stop}");
                    // A change that follows another at the same instant (a chain of
                    // switches) comes at the start of the next call.
                    let at_stop = |t: f64| (stop - t).abs() <= 1e-12;
                    assert!(events.iter().all(|e| at_stop(e.time) || e.time == start));
                    stops.push(stop);
                }
                assert_eq!(stopping.time(), end);
                let (a, b) = (through.outputs(), stopping.outputs());
                for i in 0..2 {
                    worst_force = worst_force.max((a.mesh[i].force - b.mesh[i].force).abs());
                }
            }
            // A change exactly at a call's end is no early stop.
            let grid = |t: &f64| ((t / h).round() * h - t).abs() < 1e-15;
            let inside: Vec<f64> = instants.iter().copied().filter(|t| !grid(t)).collect();
            println!(
                "{law:?} at {} rad/s, {h} s calls: {} stops, largest force difference {:.3e} F_st",
                p.speed,
                stops.len(),
                worst_force / f_st
            );
            assert!(stops.len() >= 4, "{law:?}: only {} stops", stops.len());
            // Every stop is at an instant, and every instant has a stop (the changes of
            // an instant, within round-off of each other, may come as one stop or two).
            let near = |a: f64, b: f64| (a - b).abs() <= 1e-12;
            for s in &stops {
                assert!(inside.iter().any(|t| near(*s, *t)), "{law:?}: stop at {s}");
            }
            for t in &inside {
                assert!(
                    stops.iter().any(|s| near(*s, *t)),
                    "{law:?}: no stop at {t}"
                );
            }
            assert!(worst_force <= 1e-9 * f_st, "{law:?}: {worst_force} N apart");
        }
    }
}
