//! `solver.method` through both packaged FMUs (docs/fmi.md, docs/model.md section 9):
//! FMI 2.0 and FMI 3.0 Co-Simulation under the exponential method step exactly as the
//! simulation layer does, and a bad choice is refused with its reason.

use crate::fmu3_support::*;
use crate::fmu_support::*;
use crate::refused;
use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverMethod, SolverOptions};
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiInstance;

const H: f64 = 1e-4;
const STEPS: usize = 50;

/// The left mesh force after every step of H, by `Simulation` under `method`, to the
/// ends t + H an importer asks for.
fn simulated(method: SolverMethod) -> Vec<u64> {
    let options = SolverOptions {
        method,
        ..SolverOptions::default()
    };
    let mut sim = Simulation::new(Params::default(), options, Torques::default(), 0.0).unwrap();
    (0..STEPS)
        .map(|k| {
            sim.advance_to(k as f64 * H + H).unwrap();
            sim.outputs().mesh[0].force.to_bits()
        })
        .collect()
}

#[test]
fn fmi2_co_simulation_runs_the_exponential_method() {
    let import = import();
    let mut instance = import.instantiate_cs("exponential", false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).unwrap();
    instance
        .set_integer(&[vr(&import, "solver.method")], &[2])
        .unwrap();
    FmiInstance::exit_initialization_mode(&mut instance).unwrap();
    let force = vr(&import, "mesh.left.F");
    let got: Vec<u64> = (0..STEPS)
        .map(|k| {
            instance.do_step(k as f64 * H, H, true).unwrap();
            let mut f = [0.0f64];
            instance.get_real(&[force], &mut f).unwrap();
            f[0].to_bits()
        })
        .collect();
    assert_eq!(got, simulated(SolverMethod::Exponential));
    // The method is the one asked for: dopri5's forces differ in their last bits.
    assert_ne!(got, simulated(SolverMethod::Dopri5));
    let mut method = [0];
    instance
        .get_integer(&[vr(&import, "solver.method")], &mut method)
        .unwrap();
    assert_eq!(method, [2]);
}

#[test]
fn fmi3_co_simulation_runs_the_exponential_method() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    let method: i64 = 2;
    raw.enter_initialization(c);
    unsafe {
        assert_eq!(
            b.fmi3SetInt64(c, &raw.vr("solver.method"), 1, &method, 1),
            OK
        );
    }
    raw.initialize_from_initialization_mode(c, &[]);
    let got: Vec<u64> = (0..STEPS)
        .map(|k| {
            assert_eq!(raw.step(c, k as f64 * H, H), OK);
            raw.get_f64(c, "mesh.left.F").to_bits()
        })
        .collect();
    assert_eq!(got, simulated(SolverMethod::Exponential));
    raw.free(c);
}

#[test]
fn a_method_that_is_not_an_item_is_refused() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    raw.enter_initialization(c);
    raw.take_log();
    let vr = raw.vr("solver.method");
    let m = "fmi3SetInt64: solver.method = 3: not one of 1 (dopri5), 2 (exponential)";
    refused!(raw, c, b.fmi3SetInt64(c, &vr, 1, &3, 1), m);
    raw.free(c);
}

#[test]
fn the_exponential_method_with_friction_is_refused_at_initialization() {
    let raw = Raw3::new();
    let b = &raw.binding;
    let c = raw.instantiate_cs(Cs::default());
    let (method, friction): (i64, i64) = (2, 2);
    raw.enter_initialization(c);
    let status = unsafe {
        assert_eq!(
            b.fmi3SetInt64(c, &raw.vr("solver.method"), 1, &method, 1),
            OK
        );
        assert_eq!(
            b.fmi3SetInt64(c, &raw.vr("frictionLaw"), 1, &friction, 1),
            OK
        );
        b.fmi3ExitInitializationMode(c)
    };
    assert_eq!(status, ERROR);
    assert_eq!(
        raw.one_error(),
        "fmi3ExitInitializationMode: solver option method: exponential does not take the \
         sliding friction (frictionLaw is not none): its linear part and inputs have no \
         friction forces; use dopri5"
    );
    raw.free(c);
}
