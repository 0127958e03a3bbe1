//! Speed of the integrator on the gear model: one JSON line per case.
//!
//! `cargo run --release --example bench [-- rtol [sim_seconds [case]]]` (default rtol
//! 1e-6, 1 s simulated, every case; `case` runs only the case of that name).
//! CPU time is the process's, around the integration only (not the model's
//! construction). A short run (e.g. 0.05 s) suits `valgrind --tool=callgrind`,
//! whose instruction counts are repeatable on a shared machine where CPU times are not.
//! `final_deflection_l` (the left mesh's deflection at the end) shows that a faster
//! build still computes the same trajectory.
//! The `_exponential` cases run `solver.method = exponential` (docs/model.md section 9);
//! with their `dopri5` twins in the same run, a line `exponential_vs_dopri5` gives the
//! ratio of the CPU per simulated second of each pair.
//! `paper_5000rpm_iso6336` is the paper's case with `meshStiffness = iso6336` (8
//! harmonics); when both run, a last line `iso6336_vs_given` gives the two CPU times per
//! simulated second of the same run, their ratio and the step counts (docs/decisions.md,
//! "ISO 6336 stiffness").
//!
//! Case `fmi2_get_real`: the cost of reading values through the FMI 2.0 exports (called
//! directly, as the packaged library would be): `fmi2GetReal` of every Real value
//! reference in one call, with the outputs already computed (`all_reals_us`) and as the
//! first read after a step (`all_reals_after_step_us`: a step plus the read, less the
//! step alone), one output per call (`one_output_us`), and one evaluation of the model's
//! outputs (`outputs_eval_us`, `Simulation::outputs`), the unit of the others.

use double_helical_gear::fmi2;
use double_helical_gear::model::{ContactLaw, FrictionLaw, MeshStiffness, Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverMethod, SolverOptions};
use std::f64::consts::PI;

struct Case {
    name: &'static str,
    rpm: f64,
    /// Length of one `advance_to` (s), as an importer's communication step.
    call: f64,
    law: ContactLaw,
    /// Fraction of the paper's torques.
    load: f64,
    stiffness: MeshStiffness,
    friction: FrictionLaw,
    method: SolverMethod,
}

const fn case(name: &'static str, rpm: f64, call: f64, law: ContactLaw, load: f64) -> Case {
    Case {
        name,
        rpm,
        call,
        law,
        load,
        stiffness: MeshStiffness::Given,
        friction: FrictionLaw::None,
        method: SolverMethod::Dopri5,
    }
}

/// A case under `solver.method = exponential` (docs/model.md section 9).
const fn exponential(name: &'static str, rpm: f64, call: f64) -> Case {
    Case {
        method: SolverMethod::Exponential,
        ..case(name, rpm, call, ContactLaw::Paper, 1.0)
    }
}

/// The paper's case with the stiffness from its geometry (8 harmonics, the default).
const ISO6336: Case = Case {
    stiffness: MeshStiffness::Iso6336,
    ..case(
        "paper_5000rpm_iso6336",
        5000.0,
        1e-3,
        ContactLaw::Paper,
        1.0,
    )
};

/// The paper's case with constant friction (mu = 0.05, docs/model.md section 12).
const FRICTION: Case = Case {
    friction: FrictionLaw::Constant,
    ..case(
        "paper_5000rpm_friction",
        5000.0,
        1e-3,
        ContactLaw::Paper,
        1.0,
    )
};

const CASES: [Case; 13] = [
    case("paper_5000rpm", 5000.0, 1e-3, ContactLaw::Paper, 1.0),
    ISO6336,
    FRICTION,
    case("contact_loss_6700rpm", 6700.0, 1e-3, ContactLaw::Paper, 1.0),
    case(
        "contact_loss_6700rpm_kelvinVoigt",
        6700.0,
        1e-3,
        ContactLaw::KelvinVoigt,
        1.0,
    ),
    case(
        "contact_loss_6700rpm_noTension",
        6700.0,
        1e-3,
        ContactLaw::NoTension,
        1.0,
    ),
    // Light-load rattle: 1/30 of the paper's torques at 700 rad/s.
    case(
        "rattle_6685rpm",
        700.0 * 30.0 / PI,
        1e-3,
        ContactLaw::KelvinVoigt,
        1.0 / 30.0,
    ),
    case(
        "paper_5000rpm_fmu_steps_1e-5",
        5000.0,
        1e-5,
        ContactLaw::Paper,
        1.0,
    ),
    // Shorter than the solver's natural step (about 9 us here): served from the
    // continuous extension of one step taken ahead.
    case(
        "paper_5000rpm_fmu_steps_1e-6",
        5000.0,
        1e-6,
        ContactLaw::Paper,
        1.0,
    ),
    exponential("paper_5000rpm_exponential", 5000.0, 1e-3),
    exponential("contact_loss_6700rpm_exponential", 6700.0, 1e-3),
    exponential("paper_5000rpm_fmu_steps_1e-5_exponential", 5000.0, 1e-5),
    exponential("paper_5000rpm_fmu_steps_1e-6_exponential", 5000.0, 1e-6),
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
    if only.is_empty() || only == "fmi2_get_real" {
        get_real_bench();
    }
    // CPU per simulated second of the paper's case under `given` and `iso6336`.
    let mut paper = [None; 3];
    // CPU per simulated second of each case, for the exponential method's ratios.
    let mut cpu_of: Vec<(&str, f64)> = Vec::new();
    for case in CASES.iter().filter(|c| only.is_empty() || c.name == only) {
        let params = Params {
            speed: case.rpm * PI / 30.0,
            contact_law: case.law,
            mesh_stiffness: case.stiffness,
            friction_law: case.friction,
            ..Params::default()
        };
        let mut torques = Torques {
            motor: 300.0 * case.load,
            load: 900.0 * case.load,
        };
        if case.friction != FrictionLaw::None {
            // The load a driven machine would take: the input less the mesh's loss, so that
            // the speed holds as without friction (docs/decisions.md, "Friction").
            torques.load *= efficiency(&params, torques, case.call);
        }
        let teeth = params.z_p as f64;
        let options = SolverOptions {
            rtol,
            method: case.method,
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
        cpu_of.push((case.name, cpu / sim_seconds));
        match case.name {
            "paper_5000rpm" => paper[0] = Some((cpu / sim_seconds, s.steps)),
            "paper_5000rpm_iso6336" => paper[1] = Some((cpu / sim_seconds, s.steps)),
            "paper_5000rpm_friction" => paper[2] = Some((cpu / sim_seconds, s.steps)),
            _ => {}
        }
    }
    if let [Some((none, none_steps)), _, Some((friction, friction_steps))] = paper {
        println!(
            "{{\"case\":\"friction_vs_none\",\"cpu_per_sim_second_none\":{none:.4},\
             \"cpu_per_sim_second_constant\":{friction:.4},\"cpu_ratio\":{:.4},\
             \"steps_none\":{none_steps},\"steps_constant\":{friction_steps}}}",
            friction / none
        );
    }
    // The exponential method against dopri5 in the same run: CPU ratios of each pair.
    for (dopri5, exp) in [
        ("paper_5000rpm", "paper_5000rpm_exponential"),
        ("contact_loss_6700rpm", "contact_loss_6700rpm_exponential"),
        (
            "paper_5000rpm_fmu_steps_1e-5",
            "paper_5000rpm_fmu_steps_1e-5_exponential",
        ),
        (
            "paper_5000rpm_fmu_steps_1e-6",
            "paper_5000rpm_fmu_steps_1e-6_exponential",
        ),
    ] {
        let of = |name: &str| cpu_of.iter().find(|(n, _)| *n == name).map(|(_, c)| *c);
        if let (Some(d), Some(e)) = (of(dopri5), of(exp)) {
            println!(
                "{{\"case\":\"exponential_vs_dopri5\",\"dopri5\":\"{dopri5}\",\
                 \"cpu_per_sim_second_dopri5\":{d:.4},\"cpu_per_sim_second_exponential\":{e:.4},\
                 \"dopri5_over_exponential\":{:.3}}}",
                d / e
            );
        }
    }
    if let [Some((given, given_steps)), Some((iso, iso_steps)), _] = paper {
        println!(
            "{{\"case\":\"iso6336_vs_given\",\"cpu_per_sim_second_given\":{given:.4},\
             \"cpu_per_sim_second_iso6336\":{iso:.4},\"cpu_ratio\":{:.4},\
             \"steps_given\":{given_steps},\"steps_iso6336\":{iso_steps}}}",
            iso / given
        );
    }
}

/// The mesh efficiency over the first 20 ms of `params` under `torques` (the second 10 ms).
fn efficiency(params: &Params, torques: Torques, call: f64) -> f64 {
    let mut sim = Simulation::new(params.clone(), SolverOptions::default(), torques, 0.0)
        .expect("the friction case builds");
    let (mut loss, mut input) = (0.0, 0.0);
    let calls = (0.02 / call).round() as u64;
    for k in 1..=calls {
        sim.advance_to(k as f64 * call)
            .expect("the friction case runs");
        if 2 * k > calls {
            let w = sim.last_work().expect("friction is on");
            loss += w.loss;
            input += w.input;
        }
    }
    1.0 - loss / input
}

/// CPU microseconds per call of `f`, over `n` calls.
fn per_call_us(n: u32, mut f: impl FnMut()) -> f64 {
    let start = cpu_seconds();
    for _ in 0..n {
        f();
    }
    (cpu_seconds() - start) / f64::from(n) * 1e6
}

fn get_real_bench() {
    use double_helical_gear::fmi2::table::{self, Kind};
    use fmi_sys::fmi2::*;
    let functions = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(table::GUID).expect("no NUL");
    let ok = |status: fmi2Status, what: &str| assert_eq!(status, fmi2Status_fmi2OK, "{what}");
    // SAFETY: the FMI 2.0 calling sequence, with valid strings, callbacks and arrays.
    unsafe {
        let c = fmi2::fmi2Instantiate(
            c"bench".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &functions,
            0,
            0,
        );
        assert!(!c.is_null(), "fmi2Instantiate");
        ok(fmi2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "setup");
        ok(fmi2::fmi2EnterInitializationMode(c), "enter");
        ok(fmi2::fmi2ExitInitializationMode(c), "exit");
        let h = 1e-4;
        let mut t = 0.0;
        ok(fmi2::fmi2DoStep(c, t, h, 1), "first step");
        t += h;
        let reals: Vec<u32> = table::VARIABLES
            .iter()
            .filter(|v| table::type_name(v.kind) == "Real")
            .map(|v| v.vr)
            .collect();
        let output = table::VARIABLES
            .iter()
            .find(|v| matches!(v.kind, Kind::RealOutput(_)))
            .expect("a Real output")
            .vr;
        let mut values = vec![0.0; reals.len()];
        let mut read_all = || {
            let status = fmi2::fmi2GetReal(c, reals.as_ptr(), reals.len(), values.as_mut_ptr());
            ok(status, "fmi2GetReal");
        };
        let n = 20_000;
        let all = per_call_us(n, &mut read_all);
        let mut one = 0.0;
        let one_output = per_call_us(n, || {
            ok(
                fmi2::fmi2GetReal(c, &output, 1, &mut one),
                "fmi2GetReal one",
            );
        });
        // Short steps (served from the step taken ahead), alternately with and without a
        // read after each, so that both see the same load.
        let dt = 1e-7;
        let (mut with_read, mut without) = (0.0, 0.0);
        for _ in 0..10 {
            with_read += per_call_us(n / 10, || {
                ok(fmi2::fmi2DoStep(c, t, dt, 1), "step");
                t += dt;
                read_all();
            });
            without += per_call_us(n / 10, || {
                ok(fmi2::fmi2DoStep(c, t, dt, 1), "step");
                t += dt;
            });
        }
        fmi2::fmi2FreeInstance(c);
        let sim = Simulation::new(
            Params::default(),
            SolverOptions::default(),
            Torques::default(),
            0.0,
        )
        .expect("default simulation");
        let mut sink = 0.0;
        let eval = per_call_us(n, || sink += sim.outputs().mesh[0].force);
        assert!(sink.is_finite());
        let after_step = (with_read - without) / 10.0;
        println!(
            "{{\"case\":\"fmi2_get_real\",\"reals\":{},\"all_reals_us\":{all:.3},\
             \"all_reals_after_step_us\":{after_step:.3},\"one_output_us\":{one_output:.3},\
             \"outputs_eval_us\":{eval:.3},\"all_reals_in_output_evals\":{:.2},\
             \"after_step_in_output_evals\":{:.2}}}",
            reals.len(),
            all / eval,
            after_step / eval
        );
    }
}
