//! The table of variables as Markdown, for the README and the FMU's documentation: written
//! from the same definition as the XML, so the docs cannot drift from the interface.

use crate::spec::{Causality, Spec, Start, Type, Variability};

pub fn variables_table(spec: &Spec) -> String {
    let mut out = String::new();
    out.push_str("| name | causality | type | unit | start | description |\n");
    out.push_str("|---|---|---|---|---|---|\n");
    for v in &spec.variable {
        let causality = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter if v.variability == Variability::Fixed => "parameter",
            Causality::Parameter => "parameter (tunable)",
            Causality::CalculatedParameter => "calculated parameter",
            Causality::Local if v.derivative.is_some() => "local (state derivative)",
            Causality::Local if v.event_indicator => "local (event indicator)",
            Causality::Local => "local (state)",
            Causality::Independent => "independent",
        };
        let ty = match v.ty {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
            Type::Enumeration => "Enumeration",
        };
        let enumeration = spec
            .enumeration
            .iter()
            .find(|e| v.ty == Type::Enumeration && Some(&e.name) == v.declared_type.as_ref());
        let display = display_unit(spec, v);
        let start = match (v.start, v.ty) {
            (None, _) => String::new(),
            // The SI value the FMU takes, and beside it the value in the display unit.
            (Some(Start::Real(x)), _) => match display {
                Some((name, factor)) => format!("{x} ({} {name})", significant(x * factor)),
                None => format!("{x}"),
            },
            (Some(Start::Boolean(b)), _) => format!("{b}"),
            // An importer sets an enumeration by its number (fmpy refuses the name).
            (Some(Start::Integer(i)), Type::Enumeration) => enumeration
                .and_then(|e| e.items.iter().find(|item| i64::from(item.value) == i))
                .map_or_else(|| i.to_string(), |item| format!("{i} (`{}`)", item.name)),
            (Some(Start::Integer(i)), _) => i.to_string(),
        };
        let unit = match (v.unit.as_deref(), display) {
            (Some(unit), Some((name, _))) => format!("{unit} ({name})"),
            (unit, _) => unit.unwrap_or("").to_owned(),
        };
        let mut description = v.description.replace('|', "\\|");
        if let Some(e) = enumeration {
            let items: Vec<String> = e
                .items
                .iter()
                .map(|item| format!("{} = `{}`", item.value, item.name))
                .collect();
            description.push_str(&format!(". Items: {}", items.join(", ")));
        }
        out.push_str(&format!(
            "| `{}` | {causality} | {ty} | {unit} | {start} | {description} |\n",
            v.name
        ));
    }
    out
}

/// The display unit of a Real variable (its own, or its unit's first) and its factor.
fn display_unit<'a>(spec: &'a Spec, v: &crate::spec::Variable) -> Option<(&'a str, f64)> {
    let unit = spec
        .unit
        .iter()
        .find(|u| Some(&u.name) == v.unit.as_ref())?;
    let display = match &v.display_unit {
        Some(name) => unit.display.iter().find(|d| &d.name == name)?,
        None => unit.display.first()?,
    };
    Some((display.name.as_str(), display.factor))
}

/// A display value to six significant digits, without trailing zeros: 5000, 20, 180.
fn significant(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let digits = (5 - x.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{x:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}
