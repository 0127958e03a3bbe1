//! Speed of the integrator on the gear model: one JSON line per case.
//!
//! `cargo run --release --example bench [-- rtol [sim_seconds [case]]]` (default rtol
//! 1e-6, 1 s simulated, every case; `case` runs only the case of that name).
//! CPU time is the process's, around the integration only (not the model's
//! construction). A short run (e.g. 0.05 s) suits `valgrind --tool=callgrind`,
//! whose instruction counts are repeatable on a shared machine where CPU times are not.
//! `final_deflection_l` (the left mesh's deflection at the end) shows that a faster
//! build still computes the same trajectory.

use double_helical_gear::model::{ContactLaw, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use std::f64::consts::PI;

struct Case {
    name: &'static str,
    rpm: f64,
    /// Length of one `advance_to` (s), as an importer's communication step.
    call: f64,
    law: ContactLaw,
    /// Fraction of the paper's torques.
    load: f64,
}

const fn case(name: &'static str, rpm: f64, call: f64, law: ContactLaw, load: f64) -> Case {
    Case {
        name,
        rpm,
        call,
        law,
        load,
    }
}

const CASES: [Case; 7] = [
    case("paper_5000rpm", 5000.0, 1e-3, ContactLaw::Paper, 1.0),
    case("contact_loss_6700rpm", 6700.0, 1e-3, ContactLaw::Paper, 1.0),
    case("contact_loss_6700rpm_kelvinVoigt", 6700.0, 1e-3, ContactLaw::KelvinVoigt, 1.0),
    case("contact_loss_6700rpm_noTension", 6700.0, 1e-3, ContactLaw::NoTension, 1.0),
    // Light-load rattle: 1/30 of the paper's torques at 700 rad/s.
    case("rattle_6685rpm", 700.0 * 30.0 / PI, 1e-3, ContactLaw::KelvinVoigt, 1.0 / 30.0),
    case("paper_5000rpm_fmu_steps_1e-5", 5000.0, 1e-5, ContactLaw::Paper, 1.0),
    // Shorter than the solver's natural step (about 9 us here): served from the
    // continuous extension of one step taken ahead.
    case("paper_5000rpm_fmu_steps_1e-6", 5000.0, 1e-6, ContactLaw::Paper, 1.0),
];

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
    let sim_seconds: f64 = match std::env::args().nth(2) {
        Some(a) => a
            .parse()
            .ok()
            .filter(|s: &f64| *s > 0.0)
            .unwrap_or_else(|| panic!("sim_seconds must be a number > 0, got {a}")),
        None => 1.0,
    };
    let only = std::env::args().nth(3).unwrap_or_default();
    for case in CASES.iter().filter(|c| only.is_empty() || c.name == only) {
        let params = Params {
            speed: case.rpm * PI / 30.0,
            contact_law: case.law,
            ..Params::default()
        };
        let torques = Torques {
            motor: 300.0 * case.load,
            load: 900.0 * case.load,
        };
        let teeth = params.z_p as f64;
        let options = SolverOptions {
            rtol,
            ..SolverOptions::default()
        };
        let mut sim = Simulation::new(params, options, torques, 0.0)
            .unwrap_or_else(|e| panic!("{}: {e}", case.name));
        let calls = (sim_seconds / case.call).round() as u64;
        let start = cpu_seconds();
        for k in 1..=calls {
            sim.advance_to(k as f64 * case.call)
                .unwrap_or_else(|e| panic!("{}: {e}", case.name));
        }
        let cpu = cpu_seconds() - start;
        let s = sim.stats();
        let mesh_period = 2.0 * PI / (teeth * case.rpm * PI / 30.0);
        let periods = sim_seconds / mesh_period;
        println!(
            "{{\"case\":\"{}\",\"rpm\":{},\"sim_seconds\":{},\"calls\":{},\"cpu_seconds\":{:.4},\
             \"cpu_per_sim_second\":{:.4},\"steps\":{},\"rejected\":{},\"events\":{},\
             \"rhs_evals\":{},\"rhs_per_mesh_period\":{:.1},\"rtol\":{:e},\
             \"final_deflection_l\":{:e}}}",
            case.name,
            case.rpm,
            sim_seconds,
            calls,
            cpu,
            cpu / sim_seconds,
            s.steps,
            s.rejected,
            s.events,
            s.rhs_evals,
            s.rhs_evals as f64 / periods,
            rtol,
            sim.outputs().mesh[0].deflection
        );
    }
}
