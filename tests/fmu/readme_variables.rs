//! The README's table of variables is the one generated from `modelDescription/`:
//! a variable added, renamed or re-documented there and not in the README fails here.
//! `DHG_BLESS_README=1 cargo test --release --test fmu readme_variables` rewrites it.

use double_helical_gear::fmi2::table::{VARIABLES, VARIABLES_MARKDOWN};

const BEGIN: &str = "<!-- variables:begin (generated from modelDescription/variables.toml) -->\n";
const END: &str = "<!-- variables:end -->";

#[test]
fn readme_table_of_variables_is_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let readme = std::fs::read_to_string(path).expect("README.md is readable");
    let start = readme
        .find(BEGIN)
        .expect("README has the variables:begin marker")
        + BEGIN.len();
    let end = readme[start..]
        .find(END)
        .expect("README has the variables:end marker")
        + start;
    if std::env::var_os("DHG_BLESS_README").is_some() {
        let updated = format!(
            "{}{}{}",
            &readme[..start],
            VARIABLES_MARKDOWN,
            &readme[end..]
        );
        std::fs::write(path, updated).expect("README.md is writable");
        return;
    }
    assert_eq!(
        &readme[start..end],
        VARIABLES_MARKDOWN,
        "README's table of variables is stale: run DHG_BLESS_README=1 cargo test --release --test fmu readme_variables"
    );
    // One row per variable of the value-reference table, none missing.
    let rows = VARIABLES_MARKDOWN
        .lines()
        .filter(|l| l.starts_with("| `"))
        .count();
    assert_eq!(rows, VARIABLES.len());
}
