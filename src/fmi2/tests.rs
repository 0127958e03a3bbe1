//! Unit tests of the FMI-2-specific translation (the exports are tested through the
//! packaged FMU in tests/fmu_*.rs).

use super::lifecycle::parse_file_uri;
use std::path::PathBuf;

#[test]
fn resource_locations_are_file_uris() {
    assert_eq!(
        parse_file_uri("file:///tmp/a%20b/res"),
        Ok(PathBuf::from("/tmp/a b/res"))
    );
    assert_eq!(parse_file_uri("file:/tmp/x"), Ok(PathBuf::from("/tmp/x")));
    assert_eq!(
        parse_file_uri("file://localhost/tmp/x"),
        Ok(PathBuf::from("/tmp/x"))
    );
    assert!(parse_file_uri("http://example.com/x")
        .unwrap_err()
        .contains("not a file: URI"));
    assert!(parse_file_uri("file://server/x")
        .unwrap_err()
        .contains("remote host"));
    assert!(parse_file_uri("file:///a%zz")
        .unwrap_err()
        .contains("%-escape"));
}
