//! Unit tests of the core's pure parts (the exports are tested through the packaged FMU
//! in tests/fmu_*.rs).

use super::table::{self, Kind};
use super::{start_setup, with_instance, Host, Instance, ModelState, Status, ANY_BUT_FATAL};
use crate::model::{Params, Torques};
use crate::simulation::SolverOptions;

/// The start values of the model description are the model's own defaults: the XML
/// never promises a default the model does not use.
#[test]
fn start_values_are_the_model_defaults() {
    let setup = start_setup();
    assert_eq!(setup.params, Params::default());
    assert_eq!(setup.options, SolverOptions::default());
    assert_eq!(setup.torques, Torques::default());
}

#[test]
fn table_is_sorted_and_complete() {
    assert!(table::VARIABLES.windows(2).all(|w| w[0].vr < w[1].vr));
    assert!(table::VARIABLES
        .iter()
        .all(|v| table::lookup(v.vr).is_some_and(|found| found.vr == v.vr)));
    assert!(table::lookup(3).is_none() && table::lookup(u32::MAX).is_none());
    // The time is value reference 0, the event indicators 500-511 (docs/fmi.md, "FMI 3.0").
    assert!(matches!(
        table::lookup(0).map(|v| v.kind),
        Some(Kind::RealIndependent(_))
    ));
    let indicators: Vec<u32> = table::VARIABLES
        .iter()
        .filter(|v| v.name.starts_with("event."))
        .map(|v| v.vr)
        .collect();
    assert_eq!(indicators, (500..512).collect::<Vec<u32>>());
    let count = |f: fn(Kind) -> bool| table::VARIABLES.iter().filter(|v| f(v.kind)).count();
    // docs/model.md section 7: 2 x 9 per helix (with the deflection rate), 2 totals, 4
    // speeds/angles, 12 coordinates, 12 p, 8 reactions; section 8: 36 parameters and 4
    // options; section 11: 11 parameters (the gear data, meshHarmonics) and 1 option
    // (meshStiffness); 4 solver options (solver.method, section 9); section 12: 2 x 4 per helix, the loss and the
    // efficiency, 4 reactions, 4 parameters and 1 option (frictionLaw).
    assert_eq!(
        count(|k| matches!(k, Kind::RealOutput(_) | Kind::IntegerOutput(_))),
        56 + 14
    );
    let parameters = count(|k| {
        matches!(
            k,
            Kind::RealParameter(_)
                | Kind::IntegerParameter(_)
                | Kind::EnumerationParameter(_)
                | Kind::BooleanParameter(_)
        )
    });
    assert_eq!(parameters, 36 + 4 + 11 + 1 + 4 + 4 + 1);
    assert_eq!(count(|k| matches!(k, Kind::RealInput(_))), 2);
    // Section 2's 7 and F_st; section 11's 8.
    assert_eq!(count(|k| matches!(k, Kind::RealCalculated(_))), 8 + 8);
}

struct Silent;

impl super::Logger for Silent {
    fn log(&self, _: &std::ffi::CStr, _: Status, _: &str, _: &str) {}
}

/// A panic inside an export is caught: the call answers Fatal, the instance is fatal and
/// refuses further calls.
#[test]
fn panic_becomes_fatal() {
    let host = Host::new(c"unit".to_owned(), None, Box::new(Silent), false);
    let c = Box::into_raw(Box::new(Instance::new(host))) as *mut std::ffi::c_void;
    let status = unsafe { with_instance(c, "fmi2Test", ANY_BUT_FATAL, |_| panic!("boom")) };
    assert_eq!(status, Status::Fatal);
    let instance = unsafe { Box::from_raw(c as *mut Instance) };
    assert_eq!(instance.run.state(), ModelState::Fatal);
    let c = Box::into_raw(instance) as *mut std::ffi::c_void;
    let status = unsafe { with_instance(c, "fmi2Test", ANY_BUT_FATAL, |_| Status::Ok) };
    assert_eq!(status, Status::Error);
    drop(unsafe { Box::from_raw(c as *mut Instance) });
}

#[test]
fn caught_panic_keeps_its_message() {
    let result: Result<(), String> = super::catch(|| panic!("mesh went {}", "wrong"));
    assert!(result.unwrap_err().contains("mesh went wrong"));
}

/// A saved state is the run: serialized and read back, it serializes to the same bytes.
#[test]
fn serialized_run_reads_back() {
    let run = super::Run::default();
    let bytes = super::serialize(&run);
    let back = super::deserialize(&bytes).expect("reads back");
    assert_eq!(super::serialize(&back), bytes);
    let refusal = |bytes: &[u8]| super::deserialize(bytes).err().unwrap_or_default();
    assert!(refusal(&bytes[..bytes.len() - 1]).contains("truncated in the body"));
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(refusal(&longer).contains("trailing bytes"));
    let mut foreign = bytes.clone();
    foreign[0] ^= 1;
    assert!(refusal(&foreign).contains("bad magic"));
}

/// A function of one version on an instance of the other (a broken importer) is refused
/// before it reads anything beyond the core's instance, and nothing changes.
#[test]
fn a_function_of_the_other_version_is_refused() {
    let host = Host::new(c"unit".to_owned(), None, Box::new(Silent), false);
    let c = Box::into_raw(Box::new(Instance::new(host))) as *mut std::ffi::c_void;
    let status = unsafe { with_instance(c, "fmi3DoStep", ANY_BUT_FATAL, |_| Status::Ok) };
    assert_eq!(status, Status::Error);
    let status = unsafe { with_instance(c, "fmi2Reset", ANY_BUT_FATAL, |_| Status::Ok) };
    assert_eq!(status, Status::Ok);
    let instance = unsafe { Box::from_raw(c as *mut Instance) };
    assert_eq!(instance.run.state(), ModelState::Instantiated);
    let host = Host::new(c"unit".to_owned(), None, Box::new(Silent), false);
    let c = Box::into_raw(Box::new(Instance::new(host.fmi3(Default::default()))));
    let c = c as *mut std::ffi::c_void;
    let status = unsafe { with_instance(c, "fmi2DoStep", ANY_BUT_FATAL, |_| Status::Ok) };
    assert_eq!(status, Status::Error);
    drop(unsafe { Box::from_raw(c as *mut Instance) });
}

/// The getters keep the last references they checked (more than a few): the same array
/// again is read without checking, but a changed reference or another family is checked
/// again, and a refused read leaves the values as they were.
#[test]
fn references_are_checked_again_when_they_change() {
    use super::{Cache, Family};
    let pick = |cache: &Cache, slot: usize| cache.real_at(slot);
    let mut run = super::Run::default();
    let vr = |name: &str| {
        table::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .expect(name)
            .vr
    };
    let (k_mn, k_ma) = (vr("K_mn"), vr("K_ma"));
    let p = Params::default();
    let mut vrs = [k_mn; 12];
    vrs[11] = k_ma;
    let mut out = [0.0; 12];
    run.get(Family::Real, &vrs, &mut out, pick)
        .expect("twelve Reals");
    assert_eq!((out[0], out[11]), (p.k_mn, p.k_ma));
    // The same length, other references: read anew, not through the kept slots.
    vrs.swap(0, 11);
    run.get(Family::Real, &vrs, &mut out, pick)
        .expect("twelve Reals again");
    assert_eq!((out[0], out[1], out[11]), (p.k_ma, p.k_mn, p.k_mn));
    out = [7.0; 12];
    vrs[5] = 3;
    let refusal = run.get(Family::Real, &vrs, &mut out, pick);
    assert_eq!(refusal, Err("unknown value reference 3".to_owned()));
    assert_eq!(out, [7.0; 12], "all or nothing");
    vrs[5] = k_mn;
    let refusal = run.get(Family::Integer, &vrs, &mut [0; 12], |c, s| c.integer_at(s));
    assert!(refusal.is_err_and(|m| m.ends_with("is a Real, not an Integer")));
    run.get(Family::Real, &vrs, &mut out, pick)
        .expect("the same twelve Reals");
    assert_eq!((out[0], out[5], out[11]), (p.k_ma, p.k_mn, p.k_mn));
}

/// The archive's `resources/start_values.txt` is set over the built-in start values at
/// instantiation and again at reset; an unknown name or a fixed output is refused.
#[test]
fn start_values_of_the_resources_are_the_instances_start() {
    let dir = std::env::temp_dir().join(format!("dhg-start-values-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(super::start_values::FILE);
    let host = |text: &str| {
        std::fs::write(&file, text).unwrap();
        let mut host = Host::new(
            c"unit".to_owned(),
            Some(dir.clone()),
            Box::new(Silent),
            false,
        );
        host.read_start_values().map(|note| (host, note))
    };
    let (h, note) = host("speed = 104.5\nmotorTorque = 250.0 # the shaft's\n").unwrap();
    assert_eq!(note, "; 2 start values from start_values.txt");
    let mut instance = Instance::starting(h, super::Interface::CoSimulation).unwrap();
    assert_eq!(instance.run.setup.params.speed, 104.5);
    assert_eq!(instance.run.setup.torques.motor, 250.0);
    instance.run.setup.params.speed = 1.0;
    instance.reset();
    assert_eq!(instance.run.setup.params.speed, 104.5);
    let (h, _) = host("nonsense = 1").unwrap();
    let e = Instance::starting(h, super::Interface::CoSimulation)
        .err()
        .unwrap();
    assert_eq!(e, "start_values.txt: nonsense is no variable of this FMU");
    let (h, _) = host("mesh.left.F = 1").unwrap();
    let e = Instance::starting(h, super::Interface::CoSimulation)
        .err()
        .unwrap();
    assert!(e.contains("is an output: it cannot be set"), "{e}");
    assert!(host("speed: 3").err().unwrap().contains("line 1"));
    std::fs::remove_dir_all(&dir).unwrap();
}
