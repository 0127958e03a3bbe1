//! The nested `cargo build --lib` of the cdylib and the zip of DoubleHelicalGear.fmu.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The outer build's target directory: CARGO_TARGET_DIR (relative to the package, as the
/// build script runs there) or `<package>/target`.
pub fn target_dir(manifest_dir: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => manifest_dir.join(dir),
        None => manifest_dir.join("target"),
    }
}

/// Builds the cdylib with the outer build's profile into `<target>/fmu-build`; returns
/// the path of the shared library.
pub fn build_cdylib(manifest_dir: &Path, target: &Path) -> Result<PathBuf, String> {
    let profile = std::env::var("PROFILE").map_err(|_| "PROFILE not set".to_owned())?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let build_dir = target.join("fmu-build");
    let mut command = Command::new(cargo);
    command
        .arg("build")
        .arg("--lib")
        .arg("--manifest-path")
        .arg(manifest_dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&build_dir)
        .env("DHG_NESTED_BUILD", "1")
        .env_remove("CARGO_TARGET_DIR");
    // PROFILE is "release" for every optimised profile and "debug" otherwise.
    if profile == "release" {
        command.arg("--release");
    }
    let output = command
        .output()
        .map_err(|e| format!("cannot run nested cargo: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "nested `cargo build --lib` failed:\n{}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let library = build_dir.join(&profile).join("libdouble_helical_gear.so");
    if !library.is_file() {
        return Err(format!("nested build produced no {}", library.display()));
    }
    Ok(library)
}

/// Writes the .fmu (deflate, forward slashes) and returns its absolute path.
pub fn zip_fmu(
    fmu_path: &Path,
    model_identifier: &str,
    model_description: &str,
    library: &Path,
    documentation: &Path,
) -> Result<(), String> {
    let fail =
        |what: &str, e: &dyn std::fmt::Display| format!("{}: {what}: {e}", fmu_path.display());
    let binary = std::fs::read(library).map_err(|e| fail("reading the library", &e))?;
    let doc = std::fs::read(documentation).map_err(|e| fail("reading the documentation", &e))?;
    std::fs::create_dir_all(fmu_path.parent().unwrap()).map_err(|e| fail("creating dir", &e))?;
    // Written beside and renamed, so a reader never sees a half-written archive.
    let partial = fmu_path.with_extension("fmu.partial");
    let file = std::fs::File::create(&partial).map_err(|e| fail("creating", &e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let entries: [(String, &[u8]); 3] = [
        (
            "modelDescription.xml".to_owned(),
            model_description.as_bytes(),
        ),
        (format!("binaries/linux64/{model_identifier}.so"), &binary),
        ("documentation/index.html".to_owned(), &doc),
    ];
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| fail(&name, &e))?;
        zip.write_all(bytes).map_err(|e| fail(&name, &e))?;
    }
    zip.finish().map_err(|e| fail("finishing", &e))?;
    std::fs::rename(&partial, fmu_path).map_err(|e| fail("renaming", &e))?;
    Ok(())
}
