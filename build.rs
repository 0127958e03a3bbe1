//! Generates, from `modelDescription/variables.toml`, the model description, the Rust
//! value-reference table and the parameters' field glue, then builds the cdylib (a nested
//! `cargo build --lib`) and packs `<target>/fmu/DoubleHelicalGear.fmu`.
//!
//! - `DHG_NESTED_BUILD=1` (set for the nested build): only the generated sources.
//! - `DHG_SKIP_FMU=1`: the table and the XML, but no nested build and no zip.
//!
//! The helpers live in `modelDescription/build/`, beside the data they read.

#[path = "modelDescription/build/glue.rs"]
mod glue;
#[path = "modelDescription/build/markdown.rs"]
mod markdown;
#[path = "modelDescription/build/model_exchange.rs"]
mod model_exchange;
#[path = "modelDescription/build/package.rs"]
mod package;
#[path = "modelDescription/build/spec.rs"]
mod spec;
#[path = "modelDescription/build/table.rs"]
mod table;
#[path = "modelDescription/build/xml.rs"]
mod xml;

use std::path::PathBuf;

fn main() {
    if let Err(message) = run() {
        // A build-script error is shown by cargo with this text; no panic backtrace.
        eprintln!("error: {message}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    for path in [
        "build.rs",
        "Cargo.toml",
        "Cargo.lock",
        "src",
        "modelDescription",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
    for var in ["DHG_NESTED_BUILD", "DHG_SKIP_FMU", "CARGO_TARGET_DIR"] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    let manifest_dir = PathBuf::from(env("CARGO_MANIFEST_DIR")?);
    let out_dir = PathBuf::from(env("OUT_DIR")?);
    let spec = spec::Spec::read(&manifest_dir.join("modelDescription/variables.toml"))?;
    let (model_description, guid) = xml::model_description(&spec)?;
    let table = table::rust_table(&spec, &guid)?;
    write(&out_dir.join("variables.rs"), &table)?;
    write(&out_dir.join("glue.rs"), &glue::glue(&spec)?)?;
    write(&out_dir.join("modelDescription.xml"), &model_description)?;
    write(
        &out_dir.join("variables.md"),
        &markdown::variables_table(&spec),
    )?;

    let target = package::target_dir(&manifest_dir);
    let fmu_path = target.join("fmu").join(format!("{}.fmu", spec.model.name));
    println!("cargo:rustc-env=DHG_FMU_PATH={}", fmu_path.display());
    if std::env::var_os("DHG_NESTED_BUILD").is_some_and(|v| v == "1")
        || std::env::var_os("DHG_SKIP_FMU").is_some_and(|v| v == "1")
    {
        return Ok(());
    }
    let library = package::build_cdylib(&manifest_dir, &target)?;
    package::zip_fmu(
        &fmu_path,
        &spec.model.name,
        &model_description,
        &library,
        &manifest_dir.join("modelDescription/documentation/index.html"),
    )
}

fn env(name: &str) -> Result<String, String> {
    std::env::var(name).map_err(|_| format!("{name} is not set"))
}

fn write(path: &std::path::Path, text: &str) -> Result<(), String> {
    // Unchanged content is not rewritten, so dependants are not rebuilt for nothing.
    if std::fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}
