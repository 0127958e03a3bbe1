//! The nested `cargo build --lib` of the cdylib (native or cross) and the zip of
//! DoubleHelicalGear.fmu.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platforms::{self, Platform};

/// The outer build's target directory: CARGO_TARGET_DIR (relative to the package, as the
/// build script runs there) or `<package>/target`.
pub fn target_dir(manifest_dir: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => manifest_dir.join(dir),
        None => manifest_dir.join("target"),
    }
}

/// Builds the cdylib of `platform` with the outer build's profile into
/// `<target>/fmu-build`: a plain `cargo build --lib` for the host, or with `cross` the
/// platform's cross build (docs/platforms.md). Returns the path of the library in the
/// build tree, which keeps its symbols.
pub fn build_cdylib(
    manifest_dir: &Path,
    target: &Path,
    platform: &Platform,
    cross: bool,
) -> Result<PathBuf, String> {
    let profile = std::env::var("PROFILE").map_err(|_| "PROFILE not set".to_owned())?;
    let build_dir = platforms::build_dir(target, platform, cross);
    let mut command = if cross {
        platforms::cross_command(platform, target)?
    } else {
        let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
        command.arg("build");
        command
    };
    let what = format!(
        "the {} build of {}",
        if cross { "cross" } else { "native" },
        platform.name
    );
    // The gear's exports without the drivetrain's models (they are not part of this FMU).
    command
        .arg("--lib")
        .args(["--no-default-features", "--features", "gear-fmu"]);
    run_nested(command, manifest_dir, &build_dir, &profile, &what)?;
    let library = platforms::built_library(target, platform, cross, &profile);
    if !library.is_file() {
        return Err(format!("{what} produced no {}", library.display()));
    }
    Ok(library)
}

/// Runs a nested `command` (a `cargo build` or its cross variant, with what it builds)
/// on this package into `build_dir`, with the outer build's `profile`; `what` names it in
/// the errors.
fn run_nested(
    mut command: Command,
    manifest_dir: &Path,
    build_dir: &Path,
    profile: &str,
    what: &str,
) -> Result<(), String> {
    command
        .arg("--manifest-path")
        .arg(manifest_dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(build_dir)
        .env("DHG_NESTED_BUILD", "1")
        .env_remove("CARGO_TARGET_DIR")
        // One codegen unit and fat LTO for every platform's library: with the
        // exponential method the linux64 library took 1,877,912 B, over the 1.5 MB a
        // binary may take (docs/decisions.md, "A stiff-aware integrator, 3"). The
        // arithmetic, and so every result, is the same.
        .env("CARGO_PROFILE_RELEASE_LTO", "fat")
        .env("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "1");
    // PROFILE is "release" for every optimised profile and "debug" otherwise.
    if profile == "release" {
        command.arg("--release");
    }
    let output = command
        .output()
        .map_err(|e| format!("cannot run nested cargo for {what}: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "nested `cargo build` ({what}) failed:\n{}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    Ok(())
}

/// Writes the .fmu (deflate, forward slashes): the description, each (path in the
/// archive, file) binary and the documentation.
pub fn zip_fmu(
    fmu_path: &Path,
    model_description: &str,
    binaries: &[(String, PathBuf)],
    documentation: &Path,
) -> Result<(), String> {
    let fail =
        |what: &str, e: &dyn std::fmt::Display| format!("{}: {what}: {e}", fmu_path.display());
    let mut entries: Vec<(String, Vec<u8>)> = vec![(
        "modelDescription.xml".to_owned(),
        model_description.as_bytes().to_vec(),
    )];
    for (name, file) in binaries {
        let bytes =
            std::fs::read(file).map_err(|e| fail(&format!("reading {}", file.display()), &e))?;
        entries.push((name.clone(), bytes));
    }
    let doc = std::fs::read(documentation).map_err(|e| fail("reading the documentation", &e))?;
    entries.push(("documentation/index.html".to_owned(), doc));
    std::fs::create_dir_all(fmu_path.parent().unwrap()).map_err(|e| fail("creating dir", &e))?;
    // Written beside and renamed, so a reader never sees a half-written archive.
    let partial = fmu_path.with_extension("fmu.partial");
    let file = std::fs::File::create(&partial).map_err(|e| fail("creating", &e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| fail(&name, &e))?;
        zip.write_all(&bytes).map_err(|e| fail(&name, &e))?;
    }
    zip.finish().map_err(|e| fail("finishing", &e))?;
    std::fs::rename(&partial, fmu_path).map_err(|e| fail("renaming", &e))?;
    Ok(())
}

/// The companion FMUs (docs/drivetrain.md, "Companion FMUs"): their crates
/// (companions/<key>, crate `drivetrain_<key>`) built natively in one nested
/// `cargo build`, each library stripped and zipped with its description into
/// `<target>/fmu/<name>.fmu`. `companions`: (key, model name, FMI 2.0 description).
pub fn companion_fmus(
    manifest_dir: &Path,
    target: &Path,
    companions: &[(&str, String, String)],
) -> Result<(), String> {
    let profile = std::env::var("PROFILE").map_err(|_| "PROFILE not set".to_owned())?;
    let triple = std::env::var("TARGET").map_err(|_| "TARGET not set".to_owned())?;
    let platform = platforms::by_triple(&triple)
        .ok_or_else(|| format!("the companion FMUs carry no binary for the target {triple}"))?;
    let build_dir = platforms::build_dir(target, platform, false);
    let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command.arg("build");
    for (key, _, _) in companions {
        command.arg("-p").arg(format!("drivetrain_{key}"));
    }
    run_nested(
        command,
        manifest_dir,
        &build_dir,
        &profile,
        "the build of the companion FMUs",
    )?;
    for (key, name, xml) in companions {
        let file = platform
            .built_file
            .replace("double_helical_gear", &format!("drivetrain_{key}"));
        let library = build_dir.join(&profile).join(file);
        let dir = target.join("fmu-stripped").join(platform.name).join(key);
        let stripped = platforms::stripped_copy(platform, &library, &dir, name)?;
        let entry = format!(
            "binaries/{}/{name}.{}",
            platform.fmi2_folder, platform.extension
        );
        let documentation = manifest_dir
            .join("companions")
            .join(key)
            .join("documentation/index.html");
        let fmu = target.join("fmu").join(format!("{name}.fmu"));
        zip_fmu(&fmu, xml, &[(entry, stripped)], &documentation)?;
    }
    Ok(())
}
