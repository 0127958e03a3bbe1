//! docs/fmi.md, "Model Exchange", through the packaged FMU and the `fmi` crate: the
//! description's ME part, the derivatives' dependencies against the model's right-hand
//! side, and an importer of its own (explicit Euler at 1e-8 s with event location by
//! bisection on the indicators) against the Co-Simulation interface at a tight tolerance.

use crate::fmu_support::*;
use double_helical_gear::model::{
    ContactMode, GearModel, MeshStiffness, Params, Torques, N_STATES,
};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceME, ModelExchange};
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::{FmiImport, FmiInstance};
use fmi::EventFlags;
use std::f64::consts::PI;

pub(crate) const NX: usize = 24;
const NI: usize = 12;

/// One derivative's dependencies: state positions and input names.
pub(crate) type Dependencies = (Vec<usize>, Vec<String>);

/// The 24 states in state order (ModelStructure/Derivatives), each derivative's dependencies.
pub(crate) fn structure(import: &Fmi2Import) -> (Vec<String>, Vec<Dependencies>) {
    let md = import.model_description();
    let vars = &md.model_variables.variables;
    let state_of = |index: u32| match &vars[index as usize - 1].elem {
        ScalarVariableElement::Real(r) => r.derivative.expect("a derivative names its state"),
        _ => panic!("a derivative is Real"),
    };
    let derivatives = &md.model_structure.derivatives.unknowns;
    let states: Vec<u32> = derivatives.iter().map(|d| state_of(d.index)).collect();
    let names = states
        .iter()
        .map(|&s| vars[s as usize - 1].name.clone())
        .collect();
    let deps = derivatives
        .iter()
        .map(|d| {
            let on_states = d
                .dependencies
                .iter()
                .filter_map(|i| states.iter().position(|s| s == i))
                .collect();
            let on_inputs = d
                .dependencies
                .iter()
                .filter(|i| !states.contains(i))
                .map(|&i| vars[i as usize - 1].name.clone())
                .collect();
            (on_states, on_inputs)
        })
        .collect();
    (names, deps)
}

#[test]
fn description_declares_model_exchange_with_24_states_and_6_indicators() {
    let import = import();
    let md = import.model_description();
    let me = md.model_exchange.as_ref().expect("a ModelExchange element");
    assert_eq!(me.model_identifier, "DoubleHelicalGear");
    assert_eq!(me.provides_directional_derivative, Some(false));
    assert_eq!(md.number_of_event_indicators, Some(NI as u32));
    let (states, _) = structure(&import);
    let mut expected = Vec::new();
    for rate in ["", "Dot"] {
        for body in ["pinion", "gear"] {
            for side in ["left", "right"] {
                for c in ["y", "z", "th"] {
                    expected.push(format!("state.{body}.{side}.{c}{rate}"));
                }
            }
        }
    }
    assert_eq!(states, expected, "docs/model.md section 1 order");
}

/// Every state or input whose change changes a derivative (bit for bit) is among that
/// derivative's declared dependencies, in each law and mode, with stiffness variation
/// and transmission error on.
#[test]
fn derivative_dependencies_cover_the_right_hand_side() {
    let import = import();
    let (_, deps) = structure(&import);
    let params = Params {
        e_a_l: 5e-6,
        e_a_r: 5e-6,
        ..Params::default()
    };
    let model = GearModel::new(params).unwrap();
    let torques = Torques::default();
    let mut x = model.initial_state(torques).unwrap();
    let scales = model.state_scales();
    for (k, v) in x.iter_mut().enumerate() {
        *v += 0.1 * scales[k] * ((k as f64) * 0.7).sin();
    }
    let mut found = Vec::new();
    for modes in [
        [ContactMode::Drive; 2],
        [ContactMode::Separated, ContactMode::Back],
    ] {
        found.push(0);
        let rhs = |x: &[f64; N_STATES], torques: Torques| {
            let mut dx = [0.0; N_STATES];
            model.rhs_in(modes, 1e-4, x, torques, &mut dx);
            dx
        };
        let base = rhs(&x, torques);
        for j in 0..NX {
            let mut moved = x;
            moved[j] += 1e-3 * scales[j];
            let dx = rhs(&moved, torques);
            for k in (0..NX).filter(|&k| dx[k].to_bits() != base[k].to_bits()) {
                *found.last_mut().unwrap() += 1;
                assert!(
                    deps[k].0.contains(&j),
                    "der of state {k} depends on state {j}"
                );
            }
        }
        for (name, t) in [
            (
                "motorTorque",
                Torques {
                    motor: 310.0,
                    ..torques
                },
            ),
            (
                "loadTorque",
                Torques {
                    load: 910.0,
                    ..torques
                },
            ),
        ] {
            let dx = rhs(&x, t);
            for k in (0..NX).filter(|&k| dx[k].to_bits() != base[k].to_bits()) {
                assert!(deps[k].1.iter().any(|n| n == name), "der {k} on {name}");
            }
        }
    }
    // In contact: 12 rates, and per acceleration its helix's 12 mesh states at least.
    assert!(found[0] >= 12 + 12 * 12, "only {found:?} dependencies seen");
}

const H: f64 = 1e-8;
const SYMPLECTIC: bool = true;
const SAMPLE: f64 = 1e-5;

/// A Model Exchange run by explicit Euler at `H`, events located by bisection on the
/// indicators' signs; returns the forces at every `SAMPLE` and the event times.
fn euler(
    import: &Fmi2Import,
    reals: &[(&str, f64)],
    (law, stiffness): (i32, i32),
    t_end: f64,
) -> (Vec<[f64; 2]>, Vec<f64>) {
    let mut me: InstanceME = import.instantiate_me("euler", false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut me, None, 0.0, None).unwrap();
    for (name, value) in reals {
        me.set_real(&[vr(import, name)], &[*value]).unwrap();
    }
    let laws = [vr(import, "contactLaw"), vr(import, "meshStiffness")];
    me.set_integer(&laws, &[law, stiffness]).unwrap();
    FmiInstance::exit_initialization_mode(&mut me).unwrap();
    let mut flags = EventFlags::default();
    event_iteration(&mut me, &mut flags);
    let (mut x, mut dx, mut g0, mut g) = ([0.0; NX], [0.0; NX], [0.0; NI], [0.0; NI]);
    me.get_continuous_states(&mut x).unwrap();
    me.get_event_indicators(&mut g0).unwrap();
    let forces = [vr(import, "mesh.left.F"), vr(import, "mesh.right.F")];
    let stride = (SAMPLE / H).round() as usize;
    let n = (t_end / H).round() as usize;
    let (mut samples, mut events) = (Vec::new(), Vec::new());
    let same =
        |a: &[f64; NI], b: &[f64; NI]| a.iter().zip(b).all(|(p, q)| (*p > 0.0) == (*q > 0.0));
    let mut t = 0.0;
    for k in 1..=n {
        let t1 = k as f64 * H;
        loop {
            me.set_time(t).unwrap();
            me.set_continuous_states(&x).unwrap();
            me.get_derivatives(&mut dx).unwrap();
            let step = t1 - t;
            let at = |theta: f64| -> [f64; NX] {
                let mut y = x;
                for i in 0..NX / 2 {
                    y[NX / 2 + i] = x[NX / 2 + i] + theta * step * dx[NX / 2 + i];
                    y[i] = x[i] + theta * step * if SYMPLECTIC { y[NX / 2 + i] } else { dx[i] };
                }
                y
            };
            let probe = |me: &mut InstanceME, theta: f64, g: &mut [f64; NI]| {
                me.set_time(if theta == 1.0 { t1 } else { t + theta * step })
                    .unwrap();
                me.set_continuous_states(&at(theta)).unwrap();
                me.get_event_indicators(g).unwrap();
            };
            probe(&mut me, 1.0, &mut g);
            let (mut enter, mut terminate) = (false, false);
            if same(&g, &g0) {
                me.completed_integrator_step(true, &mut enter, &mut terminate)
                    .unwrap();
                assert!(!enter && !terminate, "no event the indicators did not show");
                x = at(1.0);
                t = t1;
                break;
            }
            let (mut lo, mut hi) = (0.0, 1.0);
            while (hi - lo) * step > 1e-16 * t1.max(1e-3) && hi - lo > 1e-15 {
                let mid = 0.5 * (lo + hi);
                probe(&mut me, mid, &mut g);
                if same(&g, &g0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            probe(&mut me, hi, &mut g);
            me.completed_integrator_step(true, &mut enter, &mut terminate)
                .unwrap();
            assert!(enter, "the FMU sees the crossing too");
            me.enter_event_mode().unwrap();
            event_iteration(&mut me, &mut flags);
            me.get_event_indicators(&mut g0).unwrap();
            events.push(if hi == 1.0 { t1 } else { t + hi * step });
            x = at(hi);
            if hi == 1.0 {
                t = t1;
                break;
            }
            t += hi * step;
        }
        if k % stride == 0 {
            me.set_time(t).unwrap();
            me.set_continuous_states(&x).unwrap();
            let mut f = [0.0; 2];
            me.get_real(&forces, &mut f).unwrap();
            samples.push(f);
        }
    }
    (samples, events)
}

/// fmi2NewDiscreteStates until no further switch is pending, then continuous time.
fn event_iteration(me: &mut InstanceME, flags: &mut EventFlags) {
    for _ in 0..10 {
        me.new_discrete_states(flags).unwrap();
        assert!(!flags.terminate_simulation && !flags.values_of_continuous_states_changed);
        assert!(flags.next_event_time.is_none());
        if !flags.discrete_states_need_update {
            me.enter_continuous_time_mode().unwrap();
            return;
        }
    }
    panic!("the event iteration does not end");
}

/// Co-Simulation at rtol 1e-9: the forces at every `SAMPLE`, and the contact changes the
/// same simulation reports (their times).
fn co_simulation(
    import: &Fmi2Import,
    reals: &[(&str, f64)],
    (law, stiffness): (i32, i32),
    t_end: f64,
) -> (Vec<[f64; 2]>, Vec<f64>) {
    let all: Vec<(&str, f64)> = reals
        .iter()
        .copied()
        .chain([("solver.rtol", 1e-9)])
        .collect();
    let mut cs = import.instantiate_cs("cs", false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut cs, None, 0.0, None).unwrap();
    for (name, value) in &all {
        cs.set_real(&[vr(import, name)], &[*value]).unwrap();
    }
    let laws = [vr(import, "contactLaw"), vr(import, "meshStiffness")];
    cs.set_integer(&laws, &[law, stiffness]).unwrap();
    FmiInstance::exit_initialization_mode(&mut cs).unwrap();
    let forces = [vr(import, "mesh.left.F"), vr(import, "mesh.right.F")];
    let n = (t_end / SAMPLE).round() as usize;
    let mut samples = Vec::new();
    for k in 0..n {
        cs.do_step(k as f64 * SAMPLE, SAMPLE, true).unwrap();
        let mut f = [0.0; 2];
        cs.get_real(&forces, &mut f).unwrap();
        samples.push(f);
    }
    let speed = reals
        .iter()
        .find(|(n, _)| *n == "speed")
        .map_or(Params::default().speed, |r| r.1);
    let params = Params {
        speed,
        contact_law: match law {
            1 => double_helical_gear::model::ContactLaw::Paper,
            2 => double_helical_gear::model::ContactLaw::KelvinVoigt,
            _ => double_helical_gear::model::ContactLaw::NoTension,
        },
        mesh_stiffness: match stiffness {
            1 => MeshStiffness::Given,
            _ => MeshStiffness::Iso6336,
        },
        ..Params::default()
    };
    let options = SolverOptions {
        rtol: 1e-9,
        ..SolverOptions::default()
    };
    let mut sim = Simulation::new(params, options, Torques::default(), 0.0).unwrap();
    let mut times: Vec<f64> = Vec::new();
    for k in 0..n {
        times.extend(
            sim.advance_to((k + 1) as f64 * SAMPLE)
                .unwrap()
                .iter()
                .map(|e| e.time),
        );
    }
    (samples, instants(&times))
}

/// The distinct instants of switches: the two helices of the symmetric pair switch
/// within round-off of each other (CS reports them together, an ME importer may locate
/// them one after the other, 1e-16 s apart).
fn instants(times: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for &t in times {
        if out.last().is_none_or(|&last| (t - last).abs() > 1e-12) {
            out.push(t);
        }
    }
    out
}

#[test]
fn euler_importer_reproduces_co_simulation_forces_and_switching_times() {
    // kelvinVoigt and noTension with the paper's stiffness at 6700 rpm, kelvinVoigt with
    // the stiffness from the geometry (meshStiffness = iso6336, docs/model.md section 11)
    // at 7000 rpm, where its teeth lose contact.
    let cases = [
        ("kelvinVoigt", (2, 1), 6700.0),
        ("noTension", (3, 1), 6700.0),
        ("kelvinVoigt iso6336", (2, 2), 7000.0),
    ];
    let import = import();
    let f_st = GearModel::new(Params::default())
        .unwrap()
        .static_force(Torques::default());
    let t_end = 1e-2;
    let mut failures = Vec::new();
    for (name, law, rpm) in cases {
        let reals = [("speed", rpm * PI / 30.0)];
        let (me, me_events) = euler(&import, &reals, law, t_end);
        let me_events = instants(&me_events);
        let (cs, cs_events) = co_simulation(&import, &reals, law, t_end);
        // kelvinVoigt's force jumps at impact and separation, and the two runs' switching
        // times agree to H (checked below): a sample within 2 H of a switch may lie on
        // either side of the jump in either run, so it is not compared.
        let near_switch = |k: usize| {
            let t = (k + 1) as f64 * SAMPLE;
            (me_events.iter().chain(&cs_events)).any(|e| (e - t).abs() < 2.0 * H)
        };
        let skipped = (0..me.len()).filter(|&k| near_switch(k)).count();
        let worst = (me.iter().zip(&cs).enumerate())
            .filter(|(k, _)| !near_switch(*k))
            .map(|(_, (a, b))| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) / f_st)
            .fold(0.0, f64::max);
        let shifts: Vec<f64> = me_events
            .iter()
            .zip(&cs_events)
            .map(|(a, b)| (a - b).abs())
            .collect();
        let worst_shift = shifts.iter().copied().fold(0.0, f64::max);
        println!(
            "symplectic Euler h = {H:e} s vs CS rtol 1e-9, {rpm} rpm {name}, {t_end} s: \
             |dF| <= {worst:.2e} F_st ({skipped} samples within 2 h of a switch not \
             compared), {} events (CS {}), |dt| <= {worst_shift:.2e} s",
            me_events.len(),
            cs_events.len()
        );
        assert!(
            cs_events.len() >= 10,
            "{name}: the case has contact changes"
        );
        if me_events.len() != cs_events.len() {
            failures.push(format!("{name}: events {me_events:?} vs {cs_events:?}"));
        }
        if worst_shift.is_nan() || worst_shift > H {
            failures.push(format!("{name}: switching times {shifts:?}"));
        }
        if worst.is_nan() || worst > 1e-3 {
            failures.push(format!("{name}: forces {worst:e} F_st apart"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
