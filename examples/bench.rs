//! Speed of the integrator on the gear model: one JSON line per case.
//!
//! `cargo run --release --example bench [-- rtol]` (default rtol 1e-6). CPU time is the
//! process's, around the integration only (not the model's construction).

use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use std::f64::consts::PI;

struct Case {
    name: &'static str,
    rpm: f64,
    /// Length of one `advance_to` (s), as an importer's communication step.
    call: f64,
}

const CASES: [Case; 3] = [
    Case {
        name: "paper_5000rpm",
        rpm: 5000.0,
        call: 1e-3,
    },
    Case {
        name: "contact_loss_6700rpm",
        rpm: 6700.0,
        call: 1e-3,
    },
    Case {
        name: "paper_5000rpm_fmu_steps_1e-5",
        rpm: 5000.0,
        call: 1e-5,
    },
];

const SIM_SECONDS: f64 = 1.0;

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

fn main() {
    let rtol: f64 = match std::env::args().nth(1) {
        Some(a) => a
            .parse()
            .unwrap_or_else(|_| panic!("rtol must be a number, got {a}")),
        None => 1e-6,
    };
    for case in &CASES {
        let params = Params {
            speed: case.rpm * PI / 30.0,
            ..Params::default()
        };
        let teeth = params.z_p as f64;
        let options = SolverOptions {
            rtol,
            ..SolverOptions::default()
        };
        let mut sim = Simulation::new(params, options, Torques::default(), 0.0)
            .unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let calls = (SIM_SECONDS / case.call).round() as u64;
        let start = cpu_seconds();
        for k in 1..=calls {
            sim.advance_to(k as f64 * case.call)
                .unwrap_or_else(|e| panic!("{}: {e}", case.name));
        }
        let cpu = cpu_seconds() - start;
        let s = sim.stats();
        let mesh_period = 2.0 * PI / (teeth * case.rpm * PI / 30.0);
        let periods = SIM_SECONDS / mesh_period;
        println!(
            "{{\"case\":\"{}\",\"rpm\":{},\"sim_seconds\":{},\"calls\":{},\"cpu_seconds\":{:.4},\
             \"cpu_per_sim_second\":{:.4},\"steps\":{},\"rejected\":{},\"events\":{},\
             \"rhs_evals\":{},\"rhs_per_mesh_period\":{:.1},\"rtol\":{:e}}}",
            case.name,
            case.rpm,
            SIM_SECONDS,
            calls,
            cpu,
            cpu / SIM_SECONDS,
            s.steps,
            s.rejected,
            s.events,
            s.rhs_evals,
            s.rhs_evals as f64 / periods,
            rtol
        );
    }
}
