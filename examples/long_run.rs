//! Long-run benchmark of the packaged FMU at the paper's case: 60 s of simulated time
//! (150,000 mesh periods at 5000 rpm) in communication steps of 50 us, eight samples per
//! mesh period. Prints one JSON object: per 10 s window, the mean mesh deflection of each
//! helix against its equilibrium b_n + F_st / K_mn, the means of the rotation-free states
//! (the eight translations, the twist between the halves of each wheel, all in units of
//! b_n), and the pinion speed; then the drift of those means from the first window to the
//! last. Run: `cargo run --release --example long_run [name=value ...]`, where each
//! argument sets a Real parameter in initialization mode (e.g. `K_ma=0`).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance};
use serde_json::json;
use std::time::Instant;

const SIMULATED: f64 = 60.0;
const WINDOW: f64 = 10.0;
const STEP: f64 = 5e-5;
/// p[1], p[2], p[4], p[5], p[7], p[8], p[10], p[11]: y and z of the four halves over b_n.
const TRANSLATIONS: [&str; 8] = [
    "p[1]", "p[2]", "p[4]", "p[5]", "p[7]", "p[8]", "p[10]", "p[11]",
];
/// Rotations over b_n (base radius times angle): the twist of a wheel is left minus right.
const ROTATIONS: [&str; 4] = ["p[3]", "p[6]", "p[9]", "p[12]"];
const OTHERS: [&str; 3] = ["mesh.left.delta", "mesh.right.delta", "pinion.w"];

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable {name}"))
        .value_reference
}

/// Sums of the sampled quantities over one window.
#[derive(Default)]
struct Window {
    samples: f64,
    delta: [f64; 2],
    translations: [f64; 8],
    twists: [f64; 2],
    pinion_speed: f64,
}

impl Window {
    fn means(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>, f64) {
        let n = self.samples;
        let m = |s: &[f64]| s.iter().map(|x| x / n).collect::<Vec<f64>>();
        (
            m(&self.delta),
            m(&self.translations),
            m(&self.twists),
            self.pinion_speed / n,
        )
    }
}

fn main() {
    let import: Fmi2Import = fmi::import::from_path(env!("DHG_FMU_PATH")).expect("import the FMU");
    let mut fmu = import
        .instantiate_cs("long_run", false, false)
        .expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut fmu, None, 0.0, None).expect("enter");
    let mut overrides = serde_json::Map::new();
    for argument in std::env::args().skip(1) {
        let (name, value) = argument.split_once('=').expect("arguments are name=value");
        let value: f64 = value.parse().expect("a number");
        fmu.set_real(&[vr(&import, name)], &[value])
            .expect("set_real");
        overrides.insert(name.to_owned(), json!(value));
    }
    FmiInstance::exit_initialization_mode(&mut fmu).expect("exit");

    let names: Vec<&str> = TRANSLATIONS
        .iter()
        .chain(&ROTATIONS)
        .chain(&OTHERS)
        .copied()
        .collect();
    let vrs: Vec<u32> = names.iter().map(|n| vr(&import, n)).collect();
    let fixed: Vec<u32> = ["b_n", "K_mn", "F_st", "w_h"]
        .iter()
        .map(|n| vr(&import, n))
        .collect();
    let mut constants = [0.0; 4];
    fmu.get_real(&fixed, &mut constants).expect("parameters");
    let [b_n, k_mn, f_st, w_h] = constants;
    let equilibrium = (b_n + f_st / k_mn) / b_n;

    let mut values = vec![0.0; vrs.len()];
    let steps = (SIMULATED / STEP).round() as usize;
    let per_window = (WINDOW / STEP).round() as usize;
    let mut windows = Vec::new();
    let mut window = Window::default();
    let started = Instant::now();
    for i in 0..steps {
        fmu.do_step(i as f64 * STEP, STEP, true).expect("do_step");
        fmu.get_real(&vrs, &mut values).expect("get_real");
        let (t, r, o) = (&values[..8], &values[8..12], &values[12..]);
        window.samples += 1.0;
        window.delta[0] += o[0] / b_n;
        window.delta[1] += o[1] / b_n;
        for (sum, x) in window.translations.iter_mut().zip(t) {
            *sum += x;
        }
        window.twists[0] += r[0] - r[1];
        window.twists[1] += r[2] - r[3];
        window.pinion_speed += o[2];
        if (i + 1) % per_window == 0 {
            windows.push(std::mem::take(&mut window));
        }
    }
    let cpu = started.elapsed().as_secs_f64();

    let means: Vec<_> = windows.iter().map(Window::means).collect();
    let rows: Vec<_> = means
        .iter()
        .enumerate()
        .map(|(k, (delta, translations, twists, speed))| {
            json!({
                "t_start_s": k as f64 * WINDOW,
                "mean_delta_bn": delta,
                "offset_from_equilibrium_bn": delta.iter().map(|d| d - equilibrium).collect::<Vec<_>>(),
                "mean_translations_bn": translations,
                "mean_twists_bn": twists,
                "mean_pinion_speed_rad_s": speed,
            })
        })
        .collect();
    let (first, last) = (&means[0], &means[means.len() - 1]);
    let drift = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (y - x).abs())
            .fold(0.0, f64::max)
    };
    let worst_offset = means
        .iter()
        .flat_map(|m| m.0.iter().map(|d| (d - equilibrium).abs()))
        .fold(0.0, f64::max);
    let summary = json!({
        "benchmark": "long_run",
        "parameters_set": overrides,
        "simulated_s": SIMULATED,
        "mesh_periods": w_h / std::f64::consts::TAU * SIMULATED,
        "communication_step_s": STEP,
        "fmi2DoStep_calls": steps,
        "cpu_s": cpu,
        "times_real_time": SIMULATED / cpu,
        "equilibrium_delta_bn": equilibrium,
        "windows": rows,
        "largest_offset_of_mean_delta_bn": worst_offset,
        "drift_first_to_last_window_bn": {
            "mean_delta": drift(&first.0, &last.0),
            "translations": drift(&first.1, &last.1),
            "twists": drift(&first.2, &last.2),
        },
        "drift_pinion_speed_rad_s": (last.3 - first.3).abs(),
    });
    println!("{}", serde_json::to_string_pretty(&summary).expect("JSON"));
}
