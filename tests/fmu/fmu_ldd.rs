//! The packaged shared library needs nothing beyond glibc and the C runtime (docs/fmi.md,
//! "Package").

use crate::fmu_support::*;
use fmi::traits::FmiImport;

const ALLOWED: [&str; 7] = [
    "linux-vdso.so",
    "libc.so",
    "libm.so",
    "libgcc_s.so",
    "ld-linux",
    "libpthread.so",
    "libdl.so",
];

#[test]
fn shared_library_links_only_the_c_runtime() {
    let import = import();
    // The path is relative to the directory the archive was unpacked into.
    let library = import.archive_path().join(
        import
            .shared_lib_path("DoubleHelicalGear")
            .expect("library path"),
    );
    let output = std::process::Command::new("ldd")
        .arg(&library)
        .output()
        .expect("run ldd");
    assert!(
        output.status.success(),
        "ldd failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let listing = String::from_utf8_lossy(&output.stdout);
    let libraries: Vec<&str> = listing
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert!(
        libraries.iter().any(|l| l.starts_with("libc.so")),
        "no libc in:\n{listing}"
    );
    for library in &libraries {
        let name = library.rsplit('/').next().unwrap_or(library);
        assert!(
            ALLOWED.iter().any(|a| name.starts_with(a)),
            "{name} is not the C runtime:\n{listing}"
        );
    }
}
