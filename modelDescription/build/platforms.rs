//! The platforms an archive can carry, which ones `DHG_PLATFORMS` asks for, and the
//! cross builds of the cdylib for them (docs/platforms.md).
//!
//! One row per platform: the FMI 2.0 and FMI 3.0 folder names, the Rust target, the file
//! the build produces and the extension of the packaged library. An archive lists its
//! binaries as (folder, library) pairs built from this table, so another archive (the
//! FMI 3.0 one) is another folder column, not another build.

use std::path::{Path, PathBuf};
use std::process::Command;

/// How a platform's binary is built.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Toolchain {
    /// `cargo zigbuild --target <triple>.2.17`: glibc 2.17 symbol versions.
    ZigGlibc217,
    /// `cargo build --target x86_64-pc-windows-gnu` with mingw-w64, static C runtime.
    Mingw,
}

#[derive(Debug)]
pub struct Platform {
    /// The name in `DHG_PLATFORMS`, the FMI 2.0 folder but for aarch64 (FMI 2.0 has none).
    pub name: &'static str,
    pub fmi2_folder: &'static str,
    /// The FMI 3.0 folder name, for the FMI 3.0 archive (docs/platforms.md).
    pub fmi3_folder: &'static str,
    pub triple: &'static str,
    /// The file cargo writes into `<target>/<triple>/<profile>/`.
    pub built_file: &'static str,
    /// The packaged library is `<modelIdentifier>.<extension>`.
    pub extension: &'static str,
    pub toolchain: Toolchain,
    /// `strip` for this platform's object format.
    pub strip: &'static str,
    /// `objdump` for it (tests/platforms reads exports, sections and symbol versions with
    /// it; the build does not).
    #[allow(dead_code)]
    pub objdump: &'static str,
}

pub const PLATFORMS: [Platform; 3] = [
    Platform {
        name: "linux64",
        fmi2_folder: "linux64",
        fmi3_folder: "x86_64-linux",
        triple: "x86_64-unknown-linux-gnu",
        built_file: "libdouble_helical_gear.so",
        extension: "so",
        toolchain: Toolchain::ZigGlibc217,
        strip: "strip",
        objdump: "objdump",
    },
    Platform {
        name: "win64",
        fmi2_folder: "win64",
        fmi3_folder: "x86_64-windows",
        triple: "x86_64-pc-windows-gnu",
        built_file: "double_helical_gear.dll",
        extension: "dll",
        toolchain: Toolchain::Mingw,
        strip: "x86_64-w64-mingw32-strip",
        objdump: "x86_64-w64-mingw32-objdump",
    },
    // FMI 2.0 names no ARM folder: `aarch64-linux`, as the Reference-FMUs and fmpy
    // (docs/platforms.md). The name in DHG_PLATFORMS is `linux-aarch64`.
    Platform {
        name: "linux-aarch64",
        fmi2_folder: "aarch64-linux",
        fmi3_folder: "aarch64-linux",
        triple: "aarch64-unknown-linux-gnu",
        built_file: "libdouble_helical_gear.so",
        extension: "so",
        toolchain: Toolchain::ZigGlibc217,
        strip: "aarch64-linux-gnu-strip",
        objdump: "aarch64-linux-gnu-objdump",
    },
];

/// The glibc baseline of the Linux binary (docs/platforms.md).
pub const GLIBC_BASELINE: &str = "2.17";

/// The pinned toolchain versions that `scripts/platform-tools.sh` installs.
pub const CARGO_ZIGBUILD_VERSION: &str = "0.25.0";
const INSTALL_HINT: &str = "run `scripts/platform-tools.sh` (installs every cross tool)";

/// The (path in the archive, file) of each built platform's library,
/// `binaries/<folder>/<modelIdentifier>.<extension>`, with the folder that `folder`
/// picks from the table: `|p| p.fmi2_folder` or `|p| p.fmi3_folder`.
pub fn archive_entries(
    built: &[(&Platform, PathBuf)],
    model_identifier: &str,
    folder: fn(&Platform) -> &'static str,
) -> Vec<(String, PathBuf)> {
    built
        .iter()
        .map(|(platform, file)| {
            let name = format!(
                "binaries/{}/{model_identifier}.{}",
                folder(platform),
                platform.extension
            );
            (name, file.clone())
        })
        .collect()
}

/// The platform of the Rust target `triple`, if an archive can carry it.
pub fn by_triple(triple: &str) -> Option<&'static Platform> {
    PLATFORMS.iter().find(|p| p.triple == triple)
}

/// `DHG_PLATFORMS` (comma-separated names) as platforms; `None` when unset or blank,
/// which means: package the native build only.
pub fn requested(value: Option<&str>) -> Result<Option<Vec<&'static Platform>>, String> {
    let Some(value) = value.filter(|v| !v.trim().is_empty()) else {
        return Ok(None);
    };
    let known: Vec<&str> = PLATFORMS.iter().map(|p| p.name).collect();
    let mut chosen: Vec<&'static Platform> = Vec::new();
    for name in value.split(',').map(str::trim) {
        let platform = PLATFORMS.iter().find(|p| p.name == name).ok_or_else(|| {
            format!("DHG_PLATFORMS={value:?}: unknown platform {name:?} (known: {known:?}; macOS needs Apple's SDK and is not built, see README)")
        })?;
        if chosen.iter().any(|p| p.name == name) {
            return Err(format!("DHG_PLATFORMS={value:?} names {name} twice"));
        }
        chosen.push(platform);
    }
    Ok(Some(chosen))
}

/// Fails, naming the tool and how to install it, unless every tool of `platform` is
/// there. Checked for all platforms before the first build, so a missing tool is
/// reported at once and not after minutes of compiling.
pub fn check_tools(platform: &Platform, target: &Path) -> Result<(), String> {
    let missing = |tool: &str, install: &str| {
        format!(
            "DHG_PLATFORMS asks for {}, but {tool} is missing: {install}, or {INSTALL_HINT}",
            platform.name
        )
    };
    if !rust_target_installed(platform.triple) {
        return Err(missing(
            &format!("the Rust target {}", platform.triple),
            &format!("`rustup target add {}`", platform.triple),
        ));
    }
    if !runs(Command::new(platform.strip).arg("--version")) {
        return Err(missing(
            platform.strip,
            match platform.strip {
                "x86_64-w64-mingw32-strip" => "`apt-get install binutils-mingw-w64-x86-64`",
                "aarch64-linux-gnu-strip" => "`apt-get install binutils-aarch64-linux-gnu`",
                _ => "`apt-get install binutils`",
            },
        ));
    }
    match platform.toolchain {
        Toolchain::ZigGlibc217 => {
            if !runs(Command::new("cargo-zigbuild").arg("--version")) {
                return Err(missing(
                    "cargo-zigbuild",
                    &format!("`cargo install cargo-zigbuild --locked --version {CARGO_ZIGBUILD_VERSION}`"),
                ));
            }
            let python = zig_python(target);
            if !runs(Command::new(&python).args(["-m", "ziglang", "version"])) {
                return Err(missing(
                    &format!("zig ({} -m ziglang)", python.display()),
                    &format!(
                        "`python3 -m venv {env} && {env}/bin/pip install -r scripts/requirements-zig.txt`",
                        env = python.parent().and_then(Path::parent).unwrap_or(target).display()
                    ),
                ));
            }
        }
        Toolchain::Mingw => {
            if !runs(Command::new("x86_64-w64-mingw32-gcc").arg("--version")) {
                return Err(missing(
                    "x86_64-w64-mingw32-gcc",
                    "`apt-get install gcc-mingw-w64-x86-64`",
                ));
            }
        }
    }
    Ok(())
}

/// The python of the venv that holds the pinned `ziglang` package.
fn zig_python(target: &Path) -> PathBuf {
    target.join("pyenv-zig").join("bin").join("python")
}

fn runs(command: &mut Command) -> bool {
    command.output().is_ok_and(|o| o.status.success())
}

fn rust_target_installed(triple: &str) -> bool {
    let sysroot = Command::new(std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into()))
        .args(["--print", "sysroot"])
        .output();
    sysroot.is_ok_and(|o| {
        let root = String::from_utf8_lossy(&o.stdout).trim().to_owned();
        Path::new(&root)
            .join("lib/rustlib")
            .join(triple)
            .join("lib")
            .is_dir()
    })
}

/// The nested build's target directory: `<target>/fmu-build` for the native build,
/// `<target>/fmu-build-cross/<platform>` for a cross build. Each cross build has its own,
/// as its host units are built with other tools (cargo-zigbuild links build scripts with
/// zig too) and would otherwise be rebuilt at every switch.
pub fn build_dir(target: &Path, platform: &Platform, cross: bool) -> PathBuf {
    if cross {
        target.join("fmu-build-cross").join(platform.name)
    } else {
        target.join("fmu-build")
    }
}

/// The library in the build tree (with its symbols) for `profile` ("release"/"debug").
pub fn built_library(target: &Path, platform: &Platform, cross: bool, profile: &str) -> PathBuf {
    let dir = build_dir(target, platform, cross);
    let dir = if cross {
        dir.join(platform.triple)
    } else {
        dir
    };
    dir.join(profile).join(platform.built_file)
}

/// The nested cross build of `platform`: a `cargo` command to which the caller adds the
/// common arguments.
pub fn cross_command(platform: &Platform, target: &Path) -> Result<Command, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    match platform.toolchain {
        Toolchain::ZigGlibc217 => {
            // cargo-zigbuild strips the glibc suffix for cargo's own --target.
            command
                .arg("zigbuild")
                .arg("--target")
                .arg(format!("{}.{GLIBC_BASELINE}", platform.triple))
                .env("CARGO_ZIGBUILD_PYTHON_PATH", zig_python(target))
                .env("CARGO_ZIGBUILD_CACHE_DIR", zig_cache_dir(target)?)
                .env("ZIG_GLOBAL_CACHE_DIR", target.join("zig-cache/global"))
                .env("ZIG_LOCAL_CACHE_DIR", target.join("zig-cache/local"))
                // zig reports its include folders relative to the working directory when
                // they are below it, and bindgen runs elsewhere: work outside the tree.
                .current_dir(zig_cache_dir(target)?);
        }
        Toolchain::Mingw => {
            let triple_var = platform.triple.replace('-', "_");
            let upper = triple_var.to_uppercase();
            // `cargo rustc --crate-type cdylib`: the DLL alone, not with the rlib of
            // Cargo.toml's crate types. Built together with the rlib, every public
            // function of a dependency stayed in the DLL (mingw's ld keeps them): all of
            // libm, 72 kB, which took the DLL past 1.5 MB (docs/decisions.md,
            // "Platforms"). The caller's `--lib` selects the target as for `build`.
            command
                .arg("rustc")
                .args(["--crate-type", "cdylib"])
                .arg("--target")
                .arg(platform.triple)
                .env(
                    format!("CARGO_TARGET_{upper}_LINKER"),
                    "x86_64-w64-mingw32-gcc",
                )
                // Static C runtime: libgcc and winpthread inside the DLL, so it needs only
                // the DLLs of Windows itself (docs/decisions.md, "Platforms"). The outer
                // build's CARGO_ENCODED_RUSTFLAGS (inherited, and ahead of every other
                // rustflags source) gets the flag appended.
                .env(
                    "CARGO_ENCODED_RUSTFLAGS",
                    with_flag("-Ctarget-feature=+crt-static"),
                )
                // One codegen unit and fat LTO, as every platform's library
                // (`package::run_nested`).
                // bindgen (fmi-sys) parses the FMI headers for the target with libclang,
                // which needs mingw-w64's GCC include folder (stddef.h and friends).
                .env(
                    format!("BINDGEN_EXTRA_CLANG_ARGS_{triple_var}"),
                    format!("-I{}", mingw_gcc_include()?.display()),
                );
        }
    }
    Ok(command)
}

fn zig_cache_dir(target: &Path) -> Result<PathBuf, String> {
    let dir = target.join("zig-cache");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    Ok(dir)
}

/// The outer build's encoded rustflags (0x1f-separated) with `flag` appended.
fn with_flag(flag: &str) -> String {
    match std::env::var("CARGO_ENCODED_RUSTFLAGS") {
        Ok(flags) if !flags.is_empty() => format!("{flags}\x1f{flag}"),
        _ => flag.to_owned(),
    }
}

/// `x86_64-w64-mingw32-gcc -print-file-name=include`.
fn mingw_gcc_include() -> Result<PathBuf, String> {
    let output = Command::new("x86_64-w64-mingw32-gcc")
        .arg("-print-file-name=include")
        .output()
        .map_err(|e| format!("cannot run x86_64-w64-mingw32-gcc: {e}"))?;
    let dir = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    if !output.status.success() || !dir.is_dir() {
        return Err(format!(
            "x86_64-w64-mingw32-gcc -print-file-name=include gave no folder ({})",
            dir.display()
        ));
    }
    Ok(dir)
}

/// Copies `library` to `<dir>/<model>.<ext>` and strips the copy (the build tree keeps
/// its symbols); returns the copy.
pub fn stripped_copy(
    platform: &Platform,
    library: &Path,
    dir: &Path,
    model_identifier: &str,
) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let copy = dir.join(format!("{model_identifier}.{}", platform.extension));
    std::fs::copy(library, &copy)
        .map_err(|e| format!("copying {} to {}: {e}", library.display(), copy.display()))?;
    let output = Command::new(platform.strip)
        .arg("--strip-all")
        .arg(&copy)
        .output()
        .map_err(|e| {
            format!(
                "cannot run {} (needed to strip the packaged {}): {e}",
                platform.strip, platform.name
            )
        })?;
    if !output.status.success() {
        return Err(format!(
            "{} --strip-all {} failed: {}",
            platform.strip,
            copy.display(),
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    Ok(copy)
}
