//! What fmpy (the pinned version of `tests/requirements.txt`) sees in the archive:
//! `fmpy info` and `fmpy.supported_platforms` list exactly the packaged platforms that
//! fmpy knows. fmpy 0.3.32 knows no ARM Linux folder (its `supported_platforms` looks for
//! `linux32`/`linux64`/`i686-linux`/`x86_64-linux` only), so the `aarch64-linux` binary
//! is packaged but not listed (docs/platforms.md, "fmpy and aarch64").
//!
//! The Python is the fmpy suite's `<target dir>/pyenv` when it has fmpy (tests/fmu/fmpy_suite.rs
//! makes it), else a small venv `<target dir>/pyenv-platforms` with fmpy alone, pinned to
//! the same version, so this test binary also runs on its own.

use crate::Archive;
use std::path::{Path, PathBuf};
use std::process::Command;

const REPO_DIR: &str = env!("CARGO_MANIFEST_DIR");

fn has_fmpy(python: &Path) -> bool {
    python.is_file()
        && Command::new(python)
            .args(["-c", "import fmpy"])
            .output()
            .is_ok_and(|o| o.status.success())
}

/// The fmpy pin of tests/requirements.txt (`fmpy==X`).
fn fmpy_requirement() -> String {
    let path = Path::new(REPO_DIR).join("tests/requirements.txt");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .map(str::trim)
        .find(|line| line.starts_with("fmpy=="))
        .unwrap_or_else(|| panic!("no fmpy== pin in {}", path.display()))
        .to_owned()
}

fn python(target: &Path) -> PathBuf {
    let suite = target.join("pyenv/bin/python");
    if has_fmpy(&suite) {
        return suite;
    }
    let env = target.join("pyenv-platforms");
    let python = env.join("bin/python");
    let requirement = fmpy_requirement();
    let stamp = env.join("requirements.stamp");
    if has_fmpy(&python) && std::fs::read_to_string(&stamp).is_ok_and(|s| s == requirement) {
        return python;
    }
    let venv = Command::new("python3")
        .args(["-m", "venv", "--clear"])
        .arg(&env)
        .output();
    let venv = venv.unwrap_or_else(|e| panic!("python3 is needed for the fmpy check ({e})"));
    assert!(
        venv.status.success(),
        "python3 -m venv {} failed (apt-get install python3-venv): {}",
        env.display(),
        String::from_utf8_lossy(&venv.stderr)
    );
    let pip = Command::new(&python)
        .args([
            "-m",
            "pip",
            "install",
            "--disable-pip-version-check",
            "--quiet",
        ])
        .arg(&requirement)
        .output()
        .expect("run pip");
    assert!(
        pip.status.success(),
        "pip install {requirement} failed (is PyPI reachable?): {}",
        String::from_utf8_lossy(&pip.stderr)
    );
    std::fs::write(&stamp, &requirement).expect("write the stamp");
    python
}

#[test]
fn fmpy_lists_the_packaged_platforms() {
    let archive = Archive::get();
    let target = archive.work.parent().expect("<target dir>");
    let python = python(target);
    // The platforms fmpy 0.3.32's `supported_platforms` can name.
    const FMPY_KNOWS: [&str; 5] = ["darwin64", "linux32", "linux64", "win32", "win64"];
    let mut expected: Vec<&str> = (archive.platforms.iter().map(|p| p.fmi2_folder))
        .filter(|folder| FMPY_KNOWS.contains(folder))
        .collect();
    expected.sort_unstable();
    let unknown: Vec<&str> = (archive.platforms.iter().map(|p| p.fmi2_folder))
        .filter(|folder| !FMPY_KNOWS.contains(folder))
        .collect();

    let script = "import sys, fmpy\n\
                  md = fmpy.read_model_description(sys.argv[1])\n\
                  print(md.guid)\n\
                  print(','.join(sorted(fmpy.supported_platforms(sys.argv[1]))))\n";
    let api = Command::new(&python)
        .args(["-c", script])
        .arg(&archive.fmu)
        .output()
        .expect("run python");
    let stdout = String::from_utf8_lossy(&api.stdout);
    assert!(
        api.status.success(),
        "fmpy failed: {}",
        String::from_utf8_lossy(&api.stderr)
    );
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines.first().copied(),
        Some(archive.guid().as_str()),
        "fmpy's GUID"
    );
    assert_eq!(
        lines.get(1).copied(),
        Some(expected.join(",").as_str()),
        "fmpy.supported_platforms"
    );

    let info = Command::new(&python)
        .args(["-m", "fmpy", "info"])
        .arg(&archive.fmu)
        .output()
        .expect("run fmpy info");
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(
        info.status.success(),
        "fmpy info failed: {}",
        String::from_utf8_lossy(&info.stderr)
    );
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("Platforms"))
        .unwrap_or_else(|| panic!("no Platforms line in fmpy info:\n{text}"));
    let mut listed: Vec<&str> = line
        .trim_start()
        .trim_start_matches("Platforms")
        .split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .collect();
    listed.sort_unstable();
    assert_eq!(listed, expected, "fmpy info: {line}");
    println!(
        "fmpy info: {}; packaged but unknown to fmpy 0.3.32: {unknown:?}",
        line.trim()
    );
    if !archive.cross {
        crate::needs_cross("fmpy listing win64");
    }
}
