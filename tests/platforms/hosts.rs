//! The C host `tests/platforms/host.c` on each packaged platform: built with `cc` for
//! linux64, with mingw-w64 for win64 (run under Wine) and with aarch64-linux-gnu-gcc for
//! linux-aarch64 (run under qemu-aarch64 with the cross glibc). Each run loads the
//! platform's binary from the unpacked archive. Here: the runs themselves, and the Linux
//! run of the paper's case against the in-process model; `bits` compares the platforms.

use crate::{Archive, MODEL_IDENTIFIER};
use double_helical_gear::fmi2::table::INSTANTIATION_TOKEN;
use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

const HERE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/platforms");
pub const STOP: f64 = 0.02;
pub const STEP: f64 = 1e-4;
/// `mesh.left.F` in modelDescription/variables.toml.
pub const MESH_LEFT_F: u32 = 100;
const RELATIVE_TOLERANCE: f64 = 1e-9;
/// Wine gets this long to start (a new prefix takes about a minute) and run the case;
/// qemu as long.
const TIMEOUT: &str = "600";
const WINE_INSTALL: &str = "apt-get install wine wine64 (or scripts/platform-tools.sh)";
const QEMU_INSTALL: &str =
    "apt-get install qemu-user gcc-aarch64-linux-gnu libc6-arm64-cross (or scripts/platform-tools.sh)";
/// The cross glibc that qemu-aarch64 gives the aarch64 host (`-L`).
const AARCH64_SYSROOT: &str = "/usr/aarch64-linux-gnu";

/// One run of the host: the FMI version, the parameter `speed` and a state to save or
/// load (FMI 2.0), to `stop` in steps of STEP, reading `mesh.left.F`.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub fmi: u8,
    pub speed: Option<f64>,
    /// `frictionLaw` (FMI 2.0), and the output observed (value reference).
    pub friction: Option<i32>,
    pub output: u32,
    pub stop: f64,
    /// `save=<file>@<n>` or `load=<file>@<n>`.
    pub state: Option<(&'static str, PathBuf, u32)>,
}

impl Job {
    pub fn fmi2(speed: Option<f64>) -> Job {
        Job {
            fmi: 2,
            speed,
            friction: None,
            output: MESH_LEFT_F,
            stop: STOP,
            state: None,
        }
    }
}

/// What the host prints: steps, end time, the largest mesh.left.F with its bits, and the
/// hashes of the bits at every communication point (`hash`) and after the saved or loaded
/// step (`tail`).
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub steps: u64,
    pub end: f64,
    pub max_force: f64,
    pub bits: String,
    pub hash: String,
    pub tail: String,
    pub log: String,
}

fn command_output(command: &mut Command, what: &str, install: &str) -> std::process::Output {
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run {what} ({e}): {install}"));
    assert!(
        output.status.success(),
        "{what} failed ({}):\n{}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn parse(output: &std::process::Output) -> Run {
    let stdout = String::from_utf8_lossy(&output.stdout);
    let field = |name: &str| -> String {
        stdout
            .split_whitespace()
            .find_map(|w| w.strip_prefix(name).and_then(|r| r.strip_prefix('=')))
            .unwrap_or_else(|| panic!("no {name}= in the host's output {stdout:?}"))
            .to_owned()
    };
    let run = Run {
        steps: field("steps").parse().expect("steps"),
        end: field("end").parse().expect("end"),
        max_force: field("max").parse().expect("max"),
        bits: field("bits"),
        hash: field("hash"),
        tail: field("tail"),
        log: String::from_utf8_lossy(&output.stderr).into_owned(),
    };
    let bits = u64::from_str_radix(&run.bits, 16).expect("bits in hex");
    assert_eq!(
        f64::from_bits(bits),
        run.max_force,
        "max= and bits= disagree"
    );
    run
}

/// The compiler of the host for `platform`, the file it writes, the extra arguments.
fn compiler(
    platform: &str,
) -> (
    &'static str,
    &'static str,
    &'static [&'static str],
    &'static str,
) {
    let mingw = "apt-get install gcc-mingw-w64-x86-64 (or scripts/platform-tools.sh)";
    match platform {
        "linux64" => ("cc", "host", &["-ldl"], "apt-get install gcc"),
        "win64" => ("x86_64-w64-mingw32-gcc", "host.exe", &[], mingw),
        "linux-aarch64" => ("aarch64-linux-gnu-gcc", "host", &["-ldl"], QEMU_INSTALL),
        other => panic!("no host for {other}"),
    }
}

/// The host for `platform`, built once (win64: with the test-only `bcryptprimitives.dll`
/// beside it, docs/platforms.md).
fn host(platform: &str) -> PathBuf {
    static BUILT: Mutex<Vec<(String, PathBuf)>> = Mutex::new(Vec::new());
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, path)) = built.iter().find(|(p, _)| p == platform) {
        return path.clone();
    }
    let dir = Archive::get().work.join(format!("host-{platform}"));
    std::fs::create_dir_all(&dir).unwrap();
    let (cc, file, libs, install) = compiler(platform);
    let exe = dir.join(file);
    let mut command = Command::new(cc);
    command.args(["-O2", "-Wall", "-o"]).arg(&exe);
    command.arg(Path::new(HERE).join("host.c")).args(libs);
    command_output(
        &mut command,
        &format!("{cc} (the {platform} host)"),
        install,
    );
    if platform == "win64" {
        command_output(
            Command::new(cc)
                .args(["-O2", "-Wall", "-shared", "-o"])
                .arg(dir.join("bcryptprimitives.dll"))
                .arg(Path::new(HERE).join("bcryptprimitives.c"))
                .arg(Path::new(HERE).join("bcryptprimitives.def"))
                .arg("-ladvapi32"),
            "x86_64-w64-mingw32-gcc (the bcryptprimitives stand-in)",
            install,
        );
    }
    built.push((platform.to_owned(), exe.clone()));
    exe
}

fn wine(prefix: &Path) -> Command {
    let mut command = Command::new("timeout");
    command
        .args([TIMEOUT, "wine"])
        .env("WINEPREFIX", prefix)
        .env("WINEDEBUG", "-all")
        // No Mono or Gecko installer dialogs: the host needs neither.
        .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
        .env_remove("DISPLAY");
    command
}

/// `/a/b` as Wine's `Z:` drive sees it.
pub fn wine_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

/// The command that runs `exe` on `platform`: itself, under Wine (a prefix made once) or
/// under qemu-aarch64.
fn launcher(platform: &str, exe: &Path) -> (Command, &'static str) {
    match platform {
        "win64" => {
            let prefix = Archive::get().work.join("wine-prefix");
            // Made once, by the first test that needs it (the tests run in parallel).
            static BOOTED: Mutex<()> = Mutex::new(());
            let _booting = BOOTED.lock().unwrap_or_else(|e| e.into_inner());
            if !prefix.join("system.reg").is_file() {
                let mut boot = wine(&prefix);
                boot.arg("wineboot").arg("-i");
                command_output(&mut boot, "wineboot -i", WINE_INSTALL);
            }
            let mut command = wine(&prefix);
            command.arg(exe);
            (command, WINE_INSTALL)
        }
        "linux-aarch64" => {
            let mut command = Command::new("timeout");
            command
                .args([TIMEOUT, "qemu-aarch64", "-L", AARCH64_SYSROOT])
                .arg(exe);
            (command, QEMU_INSTALL)
        }
        _ => (Command::new(exe), "see above"),
    }
}

/// A path as the host on `platform` names it.
pub fn host_path(platform: &str, path: &Path) -> String {
    if platform == "win64" {
        wine_path(path)
    } else {
        path.display().to_string()
    }
}

/// The resources as FMI 2.0 (a `file:` URI) or FMI 3.0 (a folder) give them.
pub fn resources(platform: &str, fmi: u8) -> String {
    let folder = Archive::get().unpacked.join("resources");
    match (fmi, platform) {
        (2, "win64") => format!("file:///{}", wine_path(&folder).replace('\\', "/")),
        (2, _) => format!("file://{}", folder.display()),
        (_, "win64") => format!("{}\\", wine_path(&folder)),
        _ => format!("{}/", folder.display()),
    }
}

/// `job` on `platform`'s packaged binary (each distinct run once per test process).
pub fn run(platform: &str, job: &Job) -> Run {
    static RUNS: OnceLock<Mutex<HashMap<String, Run>>> = OnceLock::new();
    let key = format!("{platform} {job:?}");
    let runs = RUNS.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(run) = runs.lock().unwrap().get(&key) {
        return run.clone();
    }
    let archive = Archive::get();
    let binary = archive
        .platform(platform)
        .map(|p| archive.binary(p))
        .unwrap_or_else(|| panic!("the archive has no {platform} binary"));
    let token = match job.fmi {
        2 => archive.guid(),
        _ => INSTANTIATION_TOKEN.to_owned(),
    };
    let (mut command, install) = launcher(platform, &host(platform));
    command
        .arg(job.fmi.to_string())
        .arg(host_path(platform, &binary));
    command.arg(token).arg(resources(platform, job.fmi));
    command.args([
        job.stop.to_string(),
        STEP.to_string(),
        job.output.to_string(),
    ]);
    if let Some(speed) = job.speed {
        command.arg(format!("speed={speed:?}"));
    }
    if let Some(law) = job.friction {
        command.arg(format!("friction={law}"));
    }
    if let Some((verb, file, step)) = &job.state {
        command.arg(format!("{verb}={}@{step}", host_path(platform, file)));
    }
    let what = format!("the {platform} host ({MODEL_IDENTIFIER}, FMI {})", job.fmi);
    let run = parse(&command_output(&mut command, &what, install));
    runs.lock().unwrap().insert(key, run.clone());
    run
}

/// The same schedule in-process: communication points n STEP, the last at STOP.
fn in_process() -> f64 {
    let mut sim = Simulation::new(
        Params::default(),
        SolverOptions::default(),
        Torques::default(),
        0.0,
    )
    .expect("the paper's case");
    let steps = (STOP / STEP).round() as u64;
    let mut largest = sim.outputs().mesh[0].force;
    for n in 1..=steps {
        let next = if n == steps { STOP } else { n as f64 * STEP };
        sim.advance_to(next).expect("advance");
        largest = largest.max(sim.outputs().mesh[0].force);
    }
    largest
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

#[test]
fn linux_host_matches_the_in_process_model() {
    let archive = Archive::get();
    let run = run("linux64", &Job::fmi2(None));
    let reference = in_process();
    println!("linux64 host: {} steps to {} s, max mesh.left.F = {:.17e} N; in-process {reference:.17e} N", run.steps, run.end, run.max_force);
    assert_eq!((run.steps, run.end), (200, STOP));
    assert!(
        relative(run.max_force, reference) <= RELATIVE_TOLERANCE,
        "linux64 {} vs in-process {reference}",
        run.max_force
    );
    let expected = format!(
        "resources in {}",
        archive.unpacked.join("resources").display()
    );
    assert!(
        run.log.contains(&expected),
        "no {expected:?} in the log:\n{}",
        run.log
    );
    if !archive.cross {
        crate::needs_cross("the glibc 2.17 build in this run (the native .so ran)");
    }
}
