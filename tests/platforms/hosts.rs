//! The paper's case (default parameters and inputs) for 20 ms in 1e-4 s steps through
//! fmi2DoStep, run by the C host `tests/platforms/host.c` built for Linux (`cc`) against
//! the linux64 binary and built for Windows (mingw-w64) under Wine against the win64
//! binary. Each prints the largest `mesh.left.F`; the Linux run must equal the in-process
//! model and the Wine run the Linux run, both to 1e-9 relative.

use crate::{needs_cross, Archive};
use double_helical_gear::model::{Params, Torques};
use double_helical_gear::simulation::{Simulation, SolverOptions};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

const HERE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/platforms");
const STOP: f64 = 0.02;
const STEP: f64 = 1e-4;
/// `mesh.left.F` in modelDescription/variables.toml.
const MESH_LEFT_F: u32 = 100;
const RELATIVE_TOLERANCE: f64 = 1e-9;
/// Wine gets this long to start (a new prefix takes about a minute) and run the case.
const WINE_TIMEOUT: &str = "600";

/// What the host prints: steps, end time and the largest mesh.left.F.
#[derive(Debug, PartialEq)]
struct Run {
    steps: u64,
    end: f64,
    max_force: f64,
    log: String,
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
    let field = |name: &str| -> &str {
        stdout
            .split_whitespace()
            .find_map(|w| w.strip_prefix(name).and_then(|r| r.strip_prefix('=')))
            .unwrap_or_else(|| panic!("no {name}= in the host's output {stdout:?}"))
    };
    Run {
        steps: field("steps").parse().expect("steps"),
        end: field("end").parse().expect("end"),
        max_force: field("max").parse().expect("max"),
        log: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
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

fn host_args(archive: &Archive, library: &Path, resource_uri: &str) -> Vec<String> {
    vec![
        library.display().to_string(),
        archive.guid(),
        resource_uri.to_owned(),
        STOP.to_string(),
        STEP.to_string(),
        MESH_LEFT_F.to_string(),
    ]
}

/// The Linux host on the linux64 binary of the archive (run once, shared by the tests).
fn linux_run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let archive = Archive::get();
        let platform = archive
            .platform("linux64")
            .expect("the archive has no linux64 binary");
        let dir = archive.work.join("host-linux");
        std::fs::create_dir_all(&dir).unwrap();
        let host = dir.join("host");
        command_output(
            Command::new("cc")
                .args(["-O2", "-Wall", "-o"])
                .arg(&host)
                .arg(Path::new(HERE).join("host.c"))
                .arg("-ldl"),
            "cc (the Linux host)",
            "apt-get install gcc",
        );
        let resources = archive.unpacked.join("resources");
        let uri = format!("file://{}", resources.display());
        let output = command_output(
            Command::new(&host).args(host_args(archive, &archive.binary(platform), &uri)),
            "the Linux host",
            "see above",
        );
        let run = parse(&output);
        let expected = format!("resources in {}", resources.display());
        assert!(
            run.log.contains(&expected),
            "no {expected:?} in the log:\n{}",
            run.log
        );
        run
    })
}

#[test]
fn linux_host_matches_the_in_process_model() {
    let run = linux_run();
    let reference = in_process();
    println!("linux64 host: {} steps to {} s, max mesh.left.F = {:.17e} N; in-process {reference:.17e} N", run.steps, run.end, run.max_force);
    assert_eq!((run.steps, run.end), (200, STOP));
    assert!(
        relative(run.max_force, reference) <= RELATIVE_TOLERANCE,
        "linux64 {} vs in-process {reference}",
        run.max_force
    );
    if !Archive::get().cross {
        needs_cross("the glibc 2.17 build in this run (the native .so ran)");
    }
}

/// Builds `host.exe` and the test-only `bcryptprimitives.dll` beside it.
fn windows_host(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let install = "apt-get install gcc-mingw-w64-x86-64 (or scripts/platform-tools.sh)";
    let exe = dir.join("host.exe");
    command_output(
        Command::new("x86_64-w64-mingw32-gcc")
            .args(["-O2", "-Wall", "-o"])
            .arg(&exe)
            .arg(Path::new(HERE).join("host.c")),
        "x86_64-w64-mingw32-gcc (the Windows host)",
        install,
    );
    command_output(
        Command::new("x86_64-w64-mingw32-gcc")
            .args(["-O2", "-Wall", "-shared", "-o"])
            .arg(dir.join("bcryptprimitives.dll"))
            .arg(Path::new(HERE).join("bcryptprimitives.c"))
            .arg(Path::new(HERE).join("bcryptprimitives.def"))
            .arg("-ladvapi32"),
        "x86_64-w64-mingw32-gcc (the bcryptprimitives stand-in)",
        install,
    );
    exe
}

fn wine(prefix: &Path) -> Command {
    let mut command = Command::new("timeout");
    command
        .args([WINE_TIMEOUT, "wine"])
        .env("WINEPREFIX", prefix)
        .env("WINEDEBUG", "-all")
        // No Mono or Gecko installer dialogs: the host needs neither.
        .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
        .env_remove("DISPLAY");
    command
}

/// `/a/b` as Wine's `Z:` drive sees it.
fn wine_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

#[test]
fn wine_host_matches_the_linux_host() {
    let archive = Archive::get();
    let Some(platform) = archive.platform("win64") else {
        return needs_cross("the Wine run (no win64 binary)");
    };
    if archive.platform("linux64").is_none() {
        return needs_cross("the Wine run's Linux reference (no linux64 binary)");
    }
    let exe = windows_host(&archive.work.join("host-win64"));
    let prefix = archive.work.join("wine-prefix");
    if !prefix.join("system.reg").is_file() {
        let mut boot = wine(&prefix);
        boot.arg("wineboot").arg("-i");
        command_output(
            &mut boot,
            "wineboot -i",
            "apt-get install wine wine64 (or scripts/platform-tools.sh)",
        );
    }
    let resources = archive.unpacked.join("resources");
    let uri = format!("file:///{}", wine_path(&resources).replace('\\', "/"));
    let mut run = wine(&prefix);
    run.arg(&exe).args(host_args(
        archive,
        Path::new(&wine_path(&archive.binary(platform))),
        &uri,
    ));
    let output = command_output(
        &mut run,
        "the Windows host under Wine",
        "apt-get install wine wine64 (or scripts/platform-tools.sh)",
    );
    let windows = parse(&output);
    let expected = format!("resources in {}", wine_path(&resources));
    assert!(
        windows.log.contains(&expected),
        "no {expected:?} in the Wine log:\n{}",
        windows.log
    );
    let linux = linux_run();
    println!(
        "win64 under Wine: max mesh.left.F = {:.17e} N; linux64: {:.17e} N; relative difference {:.1e}",
        windows.max_force,
        linux.max_force,
        relative(windows.max_force, linux.max_force)
    );
    assert_eq!((windows.steps, windows.end), (linux.steps, linux.end));
    assert!(
        relative(windows.max_force, linux.max_force) <= RELATIVE_TOLERANCE,
        "win64 {} vs linux64 {}",
        windows.max_force,
        linux.max_force
    );
}
