//! One set of bits on every platform (docs/platforms.md, "The same bits"): the C host's
//! runs on linux64 (native), win64 (Wine) and linux-aarch64 (qemu) give the same
//! `mesh.left.F` to the last bit at every communication point, through FMI 2.0 (the
//! paper's case, the 6700 rpm contact-loss case) and FMI 3.0 Co-Simulation; a serialized
//! FMU state written on one platform goes on, on another, with the same bits.

use crate::hosts::{self, host_path, wine_path, Job, Run};
use crate::{needs_cross, Archive};
use std::path::PathBuf;

/// The platforms whose binaries the archive carries, in table order.
fn packaged() -> Vec<&'static str> {
    Archive::get().platforms.iter().map(|p| p.name).collect()
}

/// `job` on every packaged platform; each run equal to the first to the bit (steps,
/// end, the largest force's bits and the hashes of every point's bits).
fn same_bits(case: &str, job: &Job) -> Vec<(&'static str, Run)> {
    let runs: Vec<(&str, Run)> = packaged()
        .into_iter()
        .map(|p| (p, hosts::run(p, job)))
        .collect();
    for (platform, run) in &runs {
        println!(
            "{case}: {platform}: {} steps to {} s, max mesh.left.F = {:.17e} N (bits {}), hash {}",
            run.steps, run.end, run.max_force, run.bits, run.hash
        );
    }
    let (first, reference) = &runs[0];
    for (platform, run) in &runs[1..] {
        let key = |r: &Run| (r.steps, r.end.to_bits(), r.bits.clone(), r.hash.clone());
        assert_eq!(
            key(run),
            key(reference),
            "{case}: {platform} differs from {first}"
        );
    }
    if !Archive::get().cross || runs.len() < 3 {
        needs_cross(&format!(
            "{case} on all three platforms (here: {:?})",
            packaged()
        ));
    }
    runs
}

#[test]
fn paper_case_has_the_same_bits_on_every_platform() {
    let runs = same_bits("paper case, FMI 2.0", &Job::fmi2(None));
    assert_eq!((runs[0].1.steps, runs[0].1.end), (200, hosts::STOP));
    if let Some((_, windows)) = runs.iter().find(|(p, _)| *p == "win64") {
        // The Windows URI conversion inside a Windows binary.
        let resources = wine_path(&Archive::get().unpacked.join("resources"));
        let expected = format!("resources in {resources}");
        assert!(
            windows.log.contains(&expected),
            "no {expected:?} in:\n{}",
            windows.log
        );
    }
}

#[test]
fn contact_loss_case_has_the_same_bits_on_every_platform() {
    // 6700 rpm: the mesh loses contact (docs/paper.md).
    let speed = 6700.0 * std::f64::consts::PI / 30.0;
    let runs = same_bits("6700 rpm contact loss, FMI 2.0", &Job::fmi2(Some(speed)));
    let paper = hosts::run(runs[0].0, &Job::fmi2(None));
    assert_ne!(runs[0].1.hash, paper.hash, "speed= did not change the run");
}

#[test]
fn friction_case_has_the_same_bits_on_every_platform() {
    // Constant friction at 6700 rpm (docs/model.md section 12), the pinion's friction
    // torque `mesh.left.Tfp` (value reference 201) observed: the lines' integrals and
    // the contact loss through them.
    let speed = 6700.0 * std::f64::consts::PI / 30.0;
    let job = Job {
        friction: Some(2),
        output: 201,
        ..Job::fmi2(Some(speed))
    };
    let runs = same_bits("6700 rpm with friction, FMI 2.0", &job);
    assert!(runs[0].1.max_force != 0.0, "frictionLaw did not take");
}

#[test]
fn fmi3_co_simulation_has_the_same_bits_on_every_platform() {
    let job = Job {
        fmi: 3,
        ..Job::fmi2(None)
    };
    let runs = same_bits("paper case, FMI 3.0 Co-Simulation", &job);
    assert_eq!((runs[0].1.steps, runs[0].1.end), (200, hosts::STOP));
}

/// Saved after step SAVED_AT of 150; the next 50 steps compared.
const SAVED_AT: u32 = 100;
const STATE_STOP: f64 = 0.015;

#[test]
fn serialized_states_move_between_platforms() {
    let dir = Archive::get().work.join("states");
    std::fs::create_dir_all(&dir).unwrap();
    let platforms = packaged();
    let file = |p: &str| -> PathBuf { dir.join(format!("{p}.state")) };
    let job = |verb: &'static str, p: &str| Job {
        stop: STATE_STOP,
        state: Some((verb, file(p), SAVED_AT)),
        ..Job::fmi2(None)
    };
    let saved: Vec<Run> = platforms
        .iter()
        .map(|p| hosts::run(p, &job("save", p)))
        .collect();
    let bytes: Vec<Vec<u8>> = platforms
        .iter()
        .map(|p| std::fs::read(file(p)).expect("the saved state"))
        .collect();
    for (i, p) in platforms.iter().enumerate() {
        println!(
            "{p}: state after step {SAVED_AT}: {} bytes; the next 50 steps hash {}",
            bytes[i].len(),
            saved[i].tail
        );
        assert_eq!(
            bytes[i], bytes[0],
            "{p}'s serialized state differs from {}'s",
            platforms[0]
        );
        assert_eq!(saved[i].tail, saved[0].tail, "{p}'s last 50 steps differ");
    }
    // Each platform goes on from the state the next one in the table wrote.
    for (i, p) in platforms.iter().enumerate() {
        let from = platforms[(i + 1) % platforms.len()];
        let loaded = hosts::run(p, &job("load", from));
        println!(
            "{p} from {from}'s state ({}): 50 steps to {} s, hash {}",
            host_path(p, &file(from)),
            loaded.end,
            loaded.tail
        );
        assert_eq!(loaded.end, STATE_STOP);
        assert_eq!(loaded.tail, saved[0].tail, "{p} on {from}'s state");
    }
    if !Archive::get().cross || platforms.len() < 3 {
        needs_cross("states moved between all three platforms");
    }
}
