//! The packaged archives and their platforms (docs/platforms.md): what the archive carries,
//! what fmpy sees in it, the symbols, sizes, ELF machine and glibc baseline of each
//! binary, and a small C host run against each: natively on linux64, under Wine on win64,
//! under qemu-aarch64 on linux-aarch64 (`hosts`), with the same bits on all three
//! (`bits`); the FMI 3.0 archive's entries (`fmi3`).
//!
//! build.rs tells what it packaged (`DHG_PACKAGED_PLATFORMS`, `DHG_PACKAGED_BY`). With
//! `DHG_PLATFORMS=linux64,win64,linux-aarch64` every check applies; without it the
//! archive holds the native build alone, and the checks that need the cross-built
//! binaries (glibc 2.17 baseline, win64, aarch64, Wine, qemu) print that they need
//! `DHG_PLATFORMS` and check nothing.

mod binaries;
mod bits;
// The FMI 3.0 functions by name (the call-sequence harness's table).
#[allow(dead_code)]
#[path = "../support/reliability/exports3.rs"]
mod exports3;
mod fmi3;
mod fmpy;
mod hosts;

#[path = "../../modelDescription/build/platforms.rs"]
#[allow(dead_code)]
mod platforms;

use platforms::Platform;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

const FMU_PATH: Option<&str> = option_env!("DHG_FMU_PATH");
const PACKAGED_PLATFORMS: Option<&str> = option_env!("DHG_PACKAGED_PLATFORMS");
const PACKAGED_BY: Option<&str> = option_env!("DHG_PACKAGED_BY");
const MODEL_IDENTIFIER: &str = "DoubleHelicalGear";

/// The archive, unpacked once per test process.
pub struct Archive {
    pub fmu: PathBuf,
    /// `<target dir>/platforms-test`: everything these tests write.
    pub work: PathBuf,
    pub unpacked: PathBuf,
    /// Every entry name, as stored.
    pub entries: Vec<String>,
    /// The platforms build.rs says it packaged, in table order.
    pub platforms: Vec<&'static Platform>,
    /// Whether they are the cross builds of `DHG_PLATFORMS` (else: the native build).
    pub cross: bool,
}

impl Archive {
    pub fn get() -> &'static Archive {
        static ARCHIVE: OnceLock<Archive> = OnceLock::new();
        ARCHIVE.get_or_init(unpack)
    }

    /// The packaged library of `platform` inside the unpacked archive.
    pub fn binary(&self, platform: &Platform) -> PathBuf {
        self.unpacked.join(archive_name(platform))
    }

    pub fn platform(&self, name: &str) -> Option<&'static Platform> {
        self.platforms.iter().copied().find(|p| p.name == name)
    }

    /// The GUID of the unpacked modelDescription.xml.
    pub fn guid(&self) -> String {
        let xml = std::fs::read_to_string(self.unpacked.join("modelDescription.xml"))
            .expect("read modelDescription.xml");
        let start = xml.find("guid=\"").expect("a guid attribute") + 6;
        let end = start + xml[start..].find('"').expect("a closed guid attribute");
        xml[start..end].to_owned()
    }
}

/// `binaries/<FMI 2.0 folder>/DoubleHelicalGear.<so|dll>`.
pub fn archive_name(platform: &Platform) -> String {
    format!(
        "binaries/{}/{MODEL_IDENTIFIER}.{}",
        platform.fmi2_folder, platform.extension
    )
}

/// Prints why a check that needs the cross-built archive does nothing.
pub fn needs_cross(what: &str) {
    println!(
        "SKIPPED {what}: the archive holds the native build only; \
         DHG_PLATFORMS=linux64,win64,linux-aarch64 cargo test --release --test platforms checks it (docs/platforms.md)"
    );
}

fn unpack() -> Archive {
    let fmu = PathBuf::from(FMU_PATH.expect(
        "DHG_FMU_PATH is not set: build.rs did not package the FMU (is DHG_SKIP_FMU set?)",
    ));
    let names = PACKAGED_PLATFORMS.expect("DHG_PACKAGED_PLATFORMS is not set by build.rs");
    let platforms: Vec<&'static Platform> = names
        .split(',')
        .map(|name| {
            platforms::PLATFORMS
                .iter()
                .find(|p| p.name == name)
                .unwrap_or_else(|| panic!("build.rs packaged an unknown platform {name:?}"))
        })
        .collect();
    let cross = match PACKAGED_BY {
        Some("DHG_PLATFORMS") => true,
        Some("native") => false,
        other => panic!("DHG_PACKAGED_BY = {other:?}: not set as build.rs sets it"),
    };
    let target = fmu
        .parent()
        .and_then(Path::parent)
        .expect("the FMU is <target dir>/fmu/*.fmu");
    let work = target.join("platforms-test");
    let unpacked = work.join("archive");
    if unpacked.exists() {
        std::fs::remove_dir_all(&unpacked).expect("remove the previous unpacked archive");
    }
    std::fs::create_dir_all(&unpacked).expect("create the unpack folder");
    let file = std::fs::File::open(&fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    let mut zip = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let entries = zip
        .file_names()
        .map(|name| name.expect("an entry name").into_owned())
        .collect();
    zip.extract(&unpacked).expect("unpack the FMU");
    Archive {
        fmu,
        work,
        unpacked,
        entries,
        platforms,
        cross,
    }
}

#[test]
fn archive_carries_each_packaged_binary_and_nothing_else() {
    let archive = Archive::get();
    let mut binaries: Vec<&str> = archive
        .entries
        .iter()
        .map(String::as_str)
        .filter(|e| e.starts_with("binaries/") && !e.ends_with('/'))
        .collect();
    binaries.sort_unstable();
    let mut expected: Vec<String> = archive.platforms.iter().map(|p| archive_name(p)).collect();
    expected.sort_unstable();
    assert_eq!(binaries, expected, "binaries in {}", archive.fmu.display());
    for entry in &archive.entries {
        assert!(!entry.contains('\\'), "{entry:?} has a backslash");
        assert!(
            !entry.to_lowercase().contains("bcryptprimitives"),
            "the test-only stand-in {entry:?} is in the archive"
        );
    }
    if archive.cross {
        for name in ["linux64", "win64", "linux-aarch64"] {
            if archive.platform(name).is_none() {
                println!("note: DHG_PLATFORMS did not ask for {name}");
            }
        }
    } else {
        needs_cross("the win64 and aarch64 binaries");
    }
    println!("archive {}: {binaries:?}", archive.fmu.display());
}

#[test]
fn dhg_platforms_is_parsed_strictly() {
    let names = |value: &str| {
        platforms::requested(Some(value))
            .map(|list| list.map(|l| l.iter().map(|p| p.name).collect::<Vec<_>>()))
    };
    assert_eq!(names("linux64,win64"), Ok(Some(vec!["linux64", "win64"])));
    assert_eq!(
        names("linux-aarch64,linux64,win64"),
        Ok(Some(vec!["linux-aarch64", "linux64", "win64"]))
    );
    assert!(names("aarch64-linux")
        .unwrap_err()
        .contains("unknown platform \"aarch64-linux\""));
    assert_eq!(
        names(" win64 , linux64 "),
        Ok(Some(vec!["win64", "linux64"]))
    );
    assert_eq!(names("  "), Ok(None));
    assert_eq!(platforms::requested(None).map(|l| l.is_none()), Ok(true));
    let unknown = names("linux64,darwin64").unwrap_err();
    assert!(
        unknown.contains("unknown platform \"darwin64\"") && unknown.contains("Apple's SDK"),
        "{unknown}"
    );
    assert!(names("win64,win64")
        .unwrap_err()
        .contains("names win64 twice"));
    assert!(names("linux64,")
        .unwrap_err()
        .contains("unknown platform \"\""));
    let table: Vec<(&str, &str, &str)> = platforms::PLATFORMS
        .iter()
        .map(|p| (p.fmi2_folder, p.fmi3_folder, p.extension))
        .collect();
    assert_eq!(
        table,
        [
            ("linux64", "x86_64-linux", "so"),
            ("win64", "x86_64-windows", "dll"),
            ("aarch64-linux", "aarch64-linux", "so")
        ]
    );
}

#[test]
fn fmi3_archive_names_come_from_the_same_table() {
    let built: Vec<(&Platform, PathBuf)> = platforms::PLATFORMS
        .iter()
        .map(|p| (p, PathBuf::from(p.built_file)))
        .collect();
    let names = |folder: fn(&Platform) -> &'static str| -> Vec<String> {
        platforms::archive_entries(&built, "M", folder)
            .into_iter()
            .map(|(name, _)| name)
            .collect()
    };
    assert_eq!(
        names(|p| p.fmi2_folder),
        [
            "binaries/linux64/M.so",
            "binaries/win64/M.dll",
            "binaries/aarch64-linux/M.so"
        ]
    );
    assert_eq!(
        names(|p| p.fmi3_folder),
        [
            "binaries/x86_64-linux/M.so",
            "binaries/x86_64-windows/M.dll",
            "binaries/aarch64-linux/M.so"
        ]
    );
}

#[test]
fn install_script_pins_the_cargo_zigbuild_that_the_build_names() {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/platform-tools.sh");
    let text = std::fs::read_to_string(&script).expect("read scripts/platform-tools.sh");
    let pin = format!(
        "CARGO_ZIGBUILD_VERSION={}",
        platforms::CARGO_ZIGBUILD_VERSION
    );
    assert!(text.contains(&pin), "{} lacks {pin}", script.display());
}
