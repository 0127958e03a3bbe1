//! The cost of the periodic orbits against the brute-force sweep (docs/orbits.md
//! section 8, docs/decisions.md "Orbits"): one JSON line.
//!
//! `cargo run --release --example orbits_bench [-- --no-sweep]`: the example's default
//! diagram (the paper's case, `paper` law, time phase, 3000 to 9000 rpm, every branch up
//! to period 4 with the stability of every point), then a brute-force sweep of the same
//! case through `Simulation`, 200 points up and 200 down (30.2 rpm apart; 1000 mesh
//! periods settled before the first point, 300 before each next, 150 recorded with 32
//! samples each, rtol 1e-6, as `examples/sweep` runs by default, docs/sweeps.md), each
//! point from the previous one's state (`Simulation::continue_at`, the time phase carried
//! on; `examples/orbits/sweep.rs`). CPU seconds of the process, one thread.

#[allow(dead_code)] // the example's sweeps; their parallel pair is the example's
#[path = "orbits/sweep.rs"]
mod sweep;

use double_helical_gear::model::{ContactLaw, MeshPhase, Params, Torques};
use double_helical_gear::orbits::{Continuation, ContinuationSettings};

const RPM: f64 = std::f64::consts::PI / 30.0;

fn cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec into the valid, exclusive `ts`.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn paper(rpm: f64) -> Params {
    Params {
        speed: rpm * RPM,
        mesh_phase: MeshPhase::Time,
        contact_law: ContactLaw::Paper,
        ..Params::default()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let with_sweep = !std::env::args().any(|a| a == "--no-sweep");
    let settings = ContinuationSettings {
        from: 3000.0 * RPM,
        to: 9000.0 * RPM,
        max_points: 400,
        ..ContinuationSettings::default()
    };
    let start = cpu_seconds();
    let continuation = Continuation::new(paper(3000.0), Torques::default(), settings)?;
    let branches = continuation.diagram(4, &mut |_| {})?;
    let diagram_cpu = cpu_seconds() - start;
    let points: Vec<_> = branches.iter().flat_map(|b| &b.points).collect();
    let unstable = points.iter().filter(|p| p.orbit.mu_max() >= 1.0).count();
    let bifurcations: usize = branches.iter().map(|b| b.bifurcations.len()).sum();
    let mut line = serde_json::json!({
        "case": "paper_time_3000_9000rpm",
        "diagram_cpu_seconds": diagram_cpu,
        "branches": branches.len(),
        "points": points.len(),
        "unstable": unstable,
        "bifurcations": bifurcations,
    });
    if with_sweep {
        let up: Vec<f64> = (0..200)
            .map(|k| 3000.0 + 6000.0 * k as f64 / 199.0)
            .collect();
        let down: Vec<f64> = up.iter().rev().copied().collect();
        let start = cpu_seconds();
        // One thread: the two directions one after the other, as the CPU is the figure.
        let simulated_up =
            sweep::sweep(&paper(3000.0), Torques::default(), &up, 150)?.simulated_seconds;
        let simulated_down =
            sweep::sweep(&paper(3000.0), Torques::default(), &down, 150)?.simulated_seconds;
        let sweep_cpu = cpu_seconds() - start;
        line["sweep_points"] = 400.into();
        line["sweep_cpu_seconds"] = sweep_cpu.into();
        line["sweep_simulated_seconds"] = (simulated_up + simulated_down).into();
        line["sweep_over_diagram"] = (sweep_cpu / diagram_cpu).into();
    }
    println!("{line}");
    Ok(())
}
