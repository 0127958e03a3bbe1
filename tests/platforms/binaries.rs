//! Each packaged binary as an object file: its exports, size, debug information, ELF
//! machine and glibc symbol versions (ELF, `objdump -T`) and imported DLLs (PE, mingw
//! `objdump -p`), each read with the platform's own objdump (the table's `objdump`).

use crate::platforms::{Platform, Toolchain, GLIBC_BASELINE};
use crate::{needs_cross, Archive};
use std::path::Path;
use std::process::Command;

/// Every function of the FMI 2.0 standard: common, Model Exchange, Co-Simulation.
const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    // Model Exchange
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    // Co-Simulation
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The limit of this project for one binary (the FMI cross-check rules allow 10 MB for
/// the archive and 1 MB for any other file).
const MAX_BINARY_BYTES: u64 = 1_500_000;
const MAX_ARCHIVE_BYTES: u64 = 10_000_000;
const MAX_OTHER_FILE_BYTES: u64 = 1_000_000;

/// DLLs every Windows 10+ has; a mingw runtime DLL (libgcc_s_seh-1, libwinpthread-1,
/// libstdc++-6) would mean the C runtime is not linked statically. `bcryptprimitives` is
/// Windows' own (Wine 8 lacks it: the tests bring a stand-in, docs/platforms.md).
const WINDOWS_SYSTEM_DLLS: [&str; 7] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "bcryptprimitives.dll",
    "userenv.dll",
    "ws2_32.dll",
    "advapi32.dll",
];

fn objdump(platform: &Platform) -> &'static str {
    platform.objdump
}

fn run(tool: &str, args: &[&str], file: &Path) -> String {
    let output = Command::new(tool)
        .args(args)
        .arg(file)
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run {tool} ({e}): install binutils (objdump), binutils-mingw-w64-x86-64 (x86_64-w64-mingw32-objdump) or binutils-aarch64-linux-gnu (aarch64-linux-gnu-objdump)")
        });
    assert!(
        output.status.success(),
        "{tool} {args:?} {} failed: {}",
        file.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// The names a binary exports: defined dynamic symbols (ELF) or the export table (PE).
fn exports(platform: &Platform, file: &Path) -> Vec<String> {
    match platform.toolchain {
        Toolchain::ZigGlibc217 => run(objdump(platform), &["-T"], file)
            .lines()
            .filter(|line| line.contains(" DF ") && !line.contains("*UND*"))
            .filter_map(|line| line.split_whitespace().last().map(str::to_owned))
            .collect(),
        Toolchain::Mingw => {
            let listing = run(objdump(platform), &["-p"], file);
            let table = listing
                .split("[Ordinal/Name Pointer] Table")
                .nth(1)
                .unwrap_or_else(|| panic!("no export table in {}", file.display()));
            table
                .lines()
                .skip(1)
                .take_while(|line| !line.trim().is_empty())
                .filter_map(|line| line.rsplit(']').next().map(|n| n.trim().to_owned()))
                .collect()
        }
    }
}

#[test]
fn every_binary_exports_every_fmi2_and_fmi3_function() {
    let archive = Archive::get();
    for platform in &archive.platforms {
        let file = archive.binary(platform);
        let exported = exports(platform, &file);
        for (version, functions) in [
            ("2.0", &FMI2_FUNCTIONS[..]),
            ("3.0", crate::exports3::Exports3::NAMES),
        ] {
            let missing: Vec<&str> = functions
                .iter()
                .copied()
                .filter(|f| !exported.iter().any(|e| e == f))
                .collect();
            assert!(missing.is_empty(), "{} lacks {missing:?}", file.display());
            println!(
                "{}: all {} FMI {version} functions exported",
                platform.name,
                functions.len()
            );
        }
    }
    if !archive.cross {
        needs_cross("the exports of the win64 binary");
    }
}

#[test]
fn binaries_are_small_and_carry_no_debug_information() {
    let archive = Archive::get();
    for platform in &archive.platforms {
        let file = archive.binary(platform);
        let size = std::fs::metadata(&file).expect("binary size").len();
        println!("{}: {size} bytes", crate::archive_name(platform));
        assert!(
            size <= MAX_BINARY_BYTES,
            "{}: {size} bytes > {MAX_BINARY_BYTES}",
            file.display()
        );
        let sections = run(objdump(platform), &["-h"], &file);
        let debug: Vec<&str> = sections
            .lines()
            .filter_map(|line| line.split_whitespace().nth(1))
            .filter(|name| name.starts_with(".debug") || *name == ".symtab")
            .collect();
        assert!(debug.is_empty(), "{} keeps {debug:?}", file.display());
    }
    let fmu_size = std::fs::metadata(&archive.fmu).expect("archive size").len();
    println!("archive: {fmu_size} bytes");
    assert!(
        fmu_size <= MAX_ARCHIVE_BYTES,
        "{fmu_size} bytes > {MAX_ARCHIVE_BYTES}"
    );
    for entry in archive
        .entries
        .iter()
        .filter(|e| !e.starts_with("binaries/"))
    {
        let size = std::fs::metadata(archive.unpacked.join(entry)).map_or(0, |m| m.len());
        assert!(
            size <= MAX_OTHER_FILE_BYTES,
            "{entry}: {size} bytes > {MAX_OTHER_FILE_BYTES}"
        );
    }
}

#[test]
fn build_tree_keeps_the_debug_information() {
    let archive = Archive::get();
    let profile = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    let target = archive.work.parent().expect("<target dir>");
    for platform in &archive.platforms {
        let file = crate::platforms::built_library(target, platform, archive.cross, profile);
        let sections = run(objdump(platform), &["-h"], &file);
        assert!(
            sections.contains(".debug_line"),
            "{} has no .debug_line (release keeps debug = 1)",
            file.display()
        );
        let stripped = std::fs::metadata(archive.binary(platform)).unwrap().len();
        let unstripped = std::fs::metadata(&file).unwrap().len();
        println!(
            "{}: build tree {unstripped} bytes, packaged {stripped} bytes",
            platform.name
        );
    }
}

/// The versions `GLIBC_x.y[.z]` an ELF file's dynamic symbols need.
fn glibc_versions(listing: &str) -> Vec<Vec<u32>> {
    listing
        .split("GLIBC_")
        .skip(1)
        .filter_map(|rest| {
            let version: String = rest
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let parts: Option<Vec<u32>> = version.split('.').map(|p| p.parse().ok()).collect();
            parts.filter(|p| !p.is_empty())
        })
        .collect()
}

/// The highest `GLIBC_x.y` a binary needs, as text, and how many versioned references.
fn highest_glibc(platform: &Platform, file: &Path) -> (Vec<u32>, String, usize) {
    let listing = run(objdump(platform), &["-T"], file);
    let versions = glibc_versions(&listing);
    let highest = versions
        .iter()
        .max()
        .expect("the binary needs versioned glibc symbols")
        .clone();
    let text = highest
        .iter()
        .map(u32::to_string)
        .collect::<Vec<_>>()
        .join(".");
    (highest, text, versions.len())
}

#[test]
fn linux_binaries_need_glibc_2_17_at_most() {
    let archive = Archive::get();
    let linux: Vec<&Platform> = archive
        .platforms
        .iter()
        .copied()
        .filter(|p| p.toolchain == Toolchain::ZigGlibc217)
        .collect();
    if linux.is_empty() {
        return needs_cross("the glibc baseline (no Linux binary)");
    }
    let baseline: Vec<u32> = GLIBC_BASELINE
        .split('.')
        .map(|p| p.parse().unwrap())
        .collect();
    for platform in linux {
        let (highest, text, count) = highest_glibc(platform, &archive.binary(platform));
        println!(
            "{} needs GLIBC_{text} at most ({count} versioned references)",
            platform.name
        );
        if !archive.cross {
            needs_cross(&format!(
                "the glibc {GLIBC_BASELINE} baseline (native build: GLIBC_{text})"
            ));
            continue;
        }
        assert!(
            highest <= baseline,
            "{} needs GLIBC_{text} > {GLIBC_BASELINE}",
            platform.name
        );
    }
}

/// `e_machine` of the ELF header: 62 x86-64, 183 AArch64 (little-endian, offset 18).
fn elf_machine(file: &Path) -> u16 {
    let bytes = std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert_eq!(&bytes[..4], b"\x7fELF", "{} is no ELF file", file.display());
    assert_eq!(bytes[4], 2, "{}: not a 64-bit ELF file", file.display());
    assert_eq!(bytes[5], 1, "{}: not little-endian", file.display());
    u16::from_le_bytes([bytes[18], bytes[19]])
}

#[test]
fn linux_binaries_are_built_for_their_machine() {
    let archive = Archive::get();
    for platform in &archive.platforms {
        let expected = match platform.triple {
            "x86_64-unknown-linux-gnu" => 62,
            "aarch64-unknown-linux-gnu" => 183,
            _ => continue,
        };
        let file = archive.binary(platform);
        let machine = elf_machine(&file);
        let header = run(objdump(platform), &["-f"], &file);
        let architecture = header
            .lines()
            .find_map(|l| l.strip_prefix("architecture: "))
            .unwrap_or("?")
            .split(',')
            .next()
            .unwrap_or("?")
            .to_owned();
        println!(
            "{}: ELF machine {machine}, objdump architecture {architecture}",
            platform.name
        );
        assert_eq!(machine, expected, "{}", file.display());
    }
    if archive.platform("linux-aarch64").is_none() {
        needs_cross("the aarch64 binary's machine");
    }
}

#[test]
fn windows_binary_imports_only_windows_dlls() {
    let archive = Archive::get();
    let Some(platform) = archive.platform("win64") else {
        return needs_cross("the imports of the win64 binary");
    };
    let listing = run(objdump(platform), &["-p"], &archive.binary(platform));
    let dlls: Vec<String> = listing
        .lines()
        .filter_map(|line| line.trim().strip_prefix("DLL Name:"))
        .map(|name| name.trim().to_lowercase())
        .collect();
    println!("win64 imports {dlls:?}");
    assert!(
        dlls.iter().any(|d| d == "kernel32.dll"),
        "no kernel32.dll in {dlls:?}"
    );
    for dll in &dlls {
        assert!(
            WINDOWS_SYSTEM_DLLS.contains(&dll.as_str()) || dll.starts_with("api-ms-win-"),
            "win64 imports {dll}, which is not part of Windows (static C runtime?)"
        );
    }
}

#[test]
fn glibc_versions_are_read_from_objdump_lines() {
    let listing =
        "0000 DF *UND* 0000 (GLIBC_2.2.5) malloc\n0000 DF *UND* 0000 GLIBC_2.17 clock_gettime\n";
    assert_eq!(glibc_versions(listing), vec![vec![2, 2, 5], vec![2, 17]]);
    assert!(vec![2, 2, 5] < vec![2, 17] && vec![2, 17] < vec![2, 34]);
}
