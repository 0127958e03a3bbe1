//! Property test of the C interface: random call sequences of every exported function
//! with wrong arguments (NULL pointers, huge counts, unknown value references, NaN and
//! infinite values, bad step sizes and communication points, altered serialized states,
//! calls after another instance was freed; Model Exchange instances and an importer's
//! Euler steps through the ME functions), through the packaged library. After every
//! call: no fmi2Fatal, a status the standard allows in that state, nothing changed by a
//! refused call, every error logged with its category and the instance's name, finite
//! outputs from an instance that answered OK (tests/support/reliability/).

use crate::fmu_support;
use crate::reliability_support::exports::Exports;
use crate::reliability_support::ops;
use crate::reliability_support::sequence::{Runner, Tally};
use proptest::prelude::*;
use std::ffi::CString;
use std::sync::Mutex;

/// Sequences per run: enough to reach every function in every state many times (about
/// 110,000 calls), few enough for the suite (2-3 s in release mode).
const CASES: u32 = 1000;

struct Library {
    _import: fmi::fmi2::import::Fmi2Import,
    binding: fmi_sys::fmi2::Fmi2Binding,
    guid: CString,
    known_vrs: Vec<u32>,
    real_outputs: Vec<u32>,
    max_steps_vr: u32,
}

fn library() -> Library {
    use fmi::traits::FmiImport;
    let import = fmu_support::import();
    let binding = import.binding("DoubleHelicalGear").expect("binding");
    let md = import.model_description();
    let known_vrs = md
        .model_variables
        .variables
        .iter()
        .map(|v| v.value_reference)
        .collect();
    let real_outputs = fmu_support::output_names(&import)
        .iter()
        .map(|n| fmu_support::vr(&import, n))
        .collect();
    Library {
        guid: CString::new(md.guid.clone()).unwrap(),
        known_vrs,
        real_outputs,
        max_steps_vr: fmu_support::vr(&import, "solver.maxSteps"),
        binding,
        _import: import,
    }
}

static TOTAL: Mutex<Tally> = Mutex::new(Tally {
    calls: 0,
    ok: 0,
    error: 0,
    discard: 0,
    steps_ok: 0,
    instances: 0,
    log_lines: 0,
    me_steps: 0,
    me_events: 0,
});

fn add(total: &mut Tally, t: &Tally) {
    total.calls += t.calls;
    total.ok += t.ok;
    total.error += t.error;
    total.discard += t.discard;
    total.steps_ok += t.steps_ok;
    total.instances += t.instances;
    total.log_lines += t.log_lines;
    total.me_steps += t.me_steps;
    total.me_events += t.me_events;
}

/// A sequence takes milliseconds; one still running after this has hung (the case then
/// fails with the call it hung in, instead of blocking the suite).
const HANG: std::time::Duration = std::time::Duration::from_secs(10);

/// Runs one sequence in its own thread; Err names the broken property or the hung call.
fn run_sequence(lib: &'static Library, bytes: Vec<u8>) -> Result<Tally, String> {
    let (sender, receiver) = std::sync::mpsc::channel();
    let calls = ops::decode(&bytes, &lib.known_vrs);
    let listing = format!("{calls:?}");
    std::thread::spawn(move || {
        let exports = Exports::of_library(&lib.binding);
        let mut runner = Runner::new(
            &exports,
            lib.guid.clone(),
            lib.known_vrs.clone(),
            lib.real_outputs.clone(),
            lib.max_steps_vr,
        );
        let result = runner.run(&calls);
        let _ = sender.send(result.map(|()| runner.tally));
    });
    match receiver.recv_timeout(HANG) {
        Ok(result) => result,
        Err(_) => Err(format!("no answer within {HANG:?} (a hang) in {listing}")),
    }
}

#[test]
fn random_call_sequences_keep_every_property() {
    let lib: &'static Library = Box::leak(Box::new(library()));
    let exports = Exports::of_library(&lib.binding);
    assert_eq!(
        exports.missing(),
        Vec::<&str>::new(),
        "every function exported"
    );
    let config = ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        // A hung case costs HANG per shrinking step.
        max_shrink_iters: 32,
        ..ProptestConfig::default()
    };
    let started = std::time::Instant::now();
    proptest!(config, |(bytes in prop::collection::vec(any::<u8>(), 0..1200))| {
        let result = run_sequence(lib, bytes);
        if let Ok(tally) = &result {
            add(&mut TOTAL.lock().unwrap(), tally);
        }
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    });
    let total = *TOTAL.lock().unwrap();
    println!(
        "{{\"sequences\": {CASES}, \"seconds\": {:.2}, \"tally\": \"{total:?}\"}}",
        started.elapsed().as_secs_f64()
    );
    // The harness reached the interesting states: instances were made and stepped (a
    // completed Co-Simulation step in at least every fourth sequence: with the Model
    // Exchange calls in the mix four runs of 1000 random sequences measured 0.33 to 0.39
    // per sequence, so a bar at 1/3 failed one of them; Model Exchange
    // integrator steps in every twentieth, measured 0.12 to 0.14 per sequence, some of
    // them asking for an event), and steps were discarded.
    assert!(total.instances >= u64::from(CASES), "{total:?}");
    assert!(4 * total.steps_ok >= u64::from(CASES), "{total:?}");
    assert!(20 * total.me_steps >= u64::from(CASES), "{total:?}");
    assert!(total.me_events > 0, "{total:?}");
    assert!(total.discard > 0, "{total:?}");
}
