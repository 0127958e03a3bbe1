//! Unit tests of the FMI layer's pure parts (the exports are tested through the packaged
//! FMU in tests/fmu_*.rs).

use super::instance::start_setup;
use super::lifecycle::parse_file_uri;
use super::table::{self, Kind};
use crate::model::{Params, Torques};
use crate::simulation::SolverOptions;
use std::path::PathBuf;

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
    let count = |f: fn(Kind) -> bool| table::VARIABLES.iter().filter(|v| f(v.kind)).count();
    // MODEL.md section 7: 2 x 9 per helix (with the deflection rate), 2 totals, 4 speeds/angles, 12 coordinates,
    // 12 p, 8 reactions; section 8: 36 parameters and 4 options; 3 solver options.
    assert_eq!(
        count(|k| matches!(k, Kind::RealOutput(_) | Kind::IntegerOutput(_))),
        56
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
    assert_eq!(parameters, 36 + 4 + 3);
    assert_eq!(count(|k| matches!(k, Kind::RealInput(_))), 2);
    assert_eq!(count(|k| matches!(k, Kind::RealCalculated(_))), 8);
}

#[test]
fn resource_locations_are_file_uris() {
    assert_eq!(
        parse_file_uri("file:///tmp/a%20b/res"),
        Ok(PathBuf::from("/tmp/a b/res"))
    );
    assert_eq!(parse_file_uri("file:/tmp/x"), Ok(PathBuf::from("/tmp/x")));
    assert_eq!(
        parse_file_uri("file://localhost/tmp/x"),
        Ok(PathBuf::from("/tmp/x"))
    );
    assert!(parse_file_uri("http://example.com/x")
        .unwrap_err()
        .contains("not a file: URI"));
    assert!(parse_file_uri("file://server/x")
        .unwrap_err()
        .contains("remote host"));
    assert!(parse_file_uri("file:///a%zz")
        .unwrap_err()
        .contains("%-escape"));
}

/// A panic inside an export is caught: the call answers fmi2Fatal, the instance is
/// fatal and refuses further calls.
#[test]
fn panic_becomes_fatal() {
    use super::guard::{with_instance, ANY_BUT_FATAL};
    use super::instance::{Instance, ModelState};
    use fmi_sys::fmi2::*;
    let instance = Instance::new(c"unit".to_owned(), None, None, std::ptr::null_mut(), false);
    let c = Box::into_raw(Box::new(instance)) as fmi2Component;
    let status = unsafe { with_instance(c, "fmi2Test", ANY_BUT_FATAL, |_| panic!("boom")) };
    assert_eq!(status, fmi2Status_fmi2Fatal);
    let instance = unsafe { Box::from_raw(c as *mut Instance) };
    assert_eq!(instance.state, ModelState::Fatal);
    let c = Box::into_raw(instance) as fmi2Component;
    let status = unsafe { with_instance(c, "fmi2Test", ANY_BUT_FATAL, |_| fmi2Status_fmi2OK) };
    assert_eq!(status, fmi2Status_fmi2Error);
    drop(unsafe { Box::from_raw(c as *mut Instance) });
}

#[test]
fn caught_panic_keeps_its_message() {
    let result: Result<(), String> = super::guard::catch(|| panic!("mesh went {}", "wrong"));
    assert!(result.unwrap_err().contains("mesh went wrong"));
}
