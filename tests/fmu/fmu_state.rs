//! FMU state through the `fmi` crate: get/set and serialize/deserialize continue
//! bit-exactly (docs/fmi.md, "Capabilities": canGetAndSetFMUstate,
//! canSerializeFMUstate).

use crate::fmu_support::*;
use fmi::fmi2::instance::CoSimulation;
use fmi::traits::{FmiInstance, FmiStatus};

const H: f64 = 1e-4;

#[test]
fn get_set_state_repeats_the_same_steps() {
    let import = import();
    let names = output_names(&import);
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut instance = initialized(&import, "state", &[]);
    let t = run(&mut instance, 0.0, H, 50);
    let state = instance.get_fmu_state().expect("get_fmu_state");
    let at_save = get(&import, &mut instance, &names);
    let t_end = run(&mut instance, t, H, 30);
    let first = get(&import, &mut instance, &names);
    assert_ne!(first, at_save, "the steps after the save changed nothing");
    instance.set_fmu_state(&state).ok().expect("set_fmu_state");
    assert_eq!(get(&import, &mut instance, &names), at_save);
    let t_again = run(&mut instance, t, H, 30);
    assert_eq!(t_again, t_end);
    let second = get(&import, &mut instance, &names);
    assert_eq!(
        first, second,
        "outputs after set_fmu_state and the same steps"
    );
    assert!(first.iter().all(|x| x.is_finite()));
}

#[test]
fn serialized_state_continues_in_a_fresh_instance() {
    let import = import();
    let names = output_names(&import);
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let custom = [
        ("K_ma", 1.5e8),
        ("motorTorque", 250.0),
        ("loadTorque", 750.0),
    ];
    let mut instance = initialized(&import, "original", &custom);
    let t = run(&mut instance, 0.0, H, 40);
    let state = instance.get_fmu_state().expect("get_fmu_state");
    let bytes = instance.serialize_fmu_state(&state).expect("serialize");
    run(&mut instance, t, H, 40);
    let expected = get(&import, &mut instance, &names);
    drop(instance);

    // A fresh instance with default parameters: the state brings the parameters along.
    let mut fresh = initialized(&import, "fresh", &[]);
    let restored = fresh.deserialize_fmu_state(&bytes).expect("deserialize");
    fresh.set_fmu_state(&restored).ok().expect("set_fmu_state");
    assert_eq!(
        get(&import, &mut fresh, &["K_ma", "motorTorque"]),
        vec![1.5e8, 250.0]
    );
    run(&mut fresh, t, H, 40);
    assert_eq!(get(&import, &mut fresh, &names), expected);
    FmiInstance::terminate(&mut fresh).expect("terminate");
}

#[test]
fn truncated_or_foreign_state_is_refused() {
    let import = import();
    let mut instance = initialized(&import, "state", &[]);
    run(&mut instance, 0.0, H, 5);
    let state = instance.get_fmu_state().expect("get_fmu_state");
    let bytes = instance.serialize_fmu_state(&state).expect("serialize");
    assert!(instance
        .deserialize_fmu_state(&bytes[..bytes.len() - 1])
        .is_err());
    assert!(instance.deserialize_fmu_state(&bytes[..20]).is_err());
    let mut foreign = bytes.clone();
    foreign[0] ^= 0xff;
    assert!(instance.deserialize_fmu_state(&foreign).is_err());
    // Still usable afterwards.
    instance
        .do_step(5.0 * H, H, true)
        .expect("do_step after refusals");
}
