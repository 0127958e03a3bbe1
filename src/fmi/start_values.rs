//! Start values that an archive carries in its resources (docs/drivetrain.md, "One SSP
//! for every master"): `resources/start_values.txt`, one `name = value` a line (`#`
//! begins a comment), read at instantiation and again at reset. The drivetrain's SSP
//! puts its system's values there (and the same values as the `start` attributes of its
//! copy of each description), so every master runs the same system, whether it applies
//! the SSP's parameter sets or not. Without the file, the built-in start values.

use std::path::Path;

/// The file's name in the resource folder.
pub const FILE: &str = "start_values.txt";

/// The (name, value) lines of `text`, in order; a line that is not `name = number`
/// (finite) is refused with its number.
pub fn parse(text: &str) -> Result<Vec<(String, f64)>, String> {
    let mut values = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let bad = || format!("{FILE} line {}: {line:?} is not `name = number`", n + 1);
        let (name, value) = line.split_once('=').ok_or_else(bad)?;
        let value: f64 = value.trim().parse().map_err(|_| bad())?;
        let name = name.trim();
        if name.is_empty() || !value.is_finite() {
            return Err(bad());
        }
        values.push((name.to_owned(), value));
    }
    Ok(values)
}

/// The start values of the archive whose resources are in `dir`: none without a folder
/// or a file.
pub fn read(dir: Option<&Path>) -> Result<Vec<(String, f64)>, String> {
    let Some(path) = dir.map(|d| d.join(FILE)).filter(|p| p.is_file()) else {
        return Ok(Vec::new());
    };
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    parse(&text).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_names_and_numbers() {
        let text = "# the drivetrain\nspeed = 104.71975511965977\n\n solver.rtol=1e-8 # tight\n";
        assert_eq!(
            parse(text),
            Ok(vec![
                ("speed".to_owned(), 104.71975511965977),
                ("solver.rtol".to_owned(), 1e-8)
            ])
        );
        assert!(parse("speed 3").unwrap_err().contains("line 1"));
        assert!(parse("a = 1\nspeed = fast").unwrap_err().contains("line 2"));
        assert!(parse("= 3").is_err() && parse("x = inf").is_err());
        assert_eq!(read(None), Ok(Vec::new()));
        assert_eq!(read(Some(Path::new("/nonexistent"))), Ok(Vec::new()));
    }
}
