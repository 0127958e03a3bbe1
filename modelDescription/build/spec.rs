//! The contents of `modelDescription/variables.toml`, read and checked once.

use serde::Deserialize;
use std::collections::{BTreeMap, HashSet};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub model: Model,
    pub default_experiment: DefaultExperiment,
    pub log_category: Vec<LogCategory>,
    pub unit: Vec<Unit>,
    pub enumeration: Vec<Enumeration>,
    pub variable: Vec<Variable>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    pub name: String,
    pub description: String,
    pub version: String,
    pub license: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefaultExperiment {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub tolerance: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogCategory {
    pub name: String,
    pub description: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unit {
    pub name: String,
    /// Exponents of the SI base units (kg, m, s, A, K, mol, cd, rad).
    pub base: BTreeMap<String, i32>,
    /// The BaseUnit's factor: a value in this unit times it is in the SI base units
    /// (N/(mm.um) is 1e9 N/m^2); none for 1.
    pub factor: Option<f64>,
    #[serde(default)]
    pub display: Vec<DisplayUnit>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Enumeration {
    pub name: String,
    pub description: String,
    /// The Rust enum its parameters' fields have (default `crate::model::<name>`).
    pub rust: Option<String>,
    pub items: Vec<EnumerationItem>,
}

impl Enumeration {
    pub fn rust_type(&self) -> String {
        self.rust
            .clone()
            .unwrap_or_else(|| format!("crate::model::{}", self.name))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnumerationItem {
    pub name: String,
    pub value: i32,
    pub description: String,
    /// The Rust variant (default: the name in UpperCamelCase).
    pub rust: Option<String>,
}

impl EnumerationItem {
    pub fn rust_name(&self) -> String {
        self.rust
            .clone()
            .unwrap_or_else(|| upper_camel_case(&self.name))
    }
}

/// "mesh.left.F" is `MeshLeftF`, "p[3]" is `P3`, "kelvinVoigt" is `KelvinVoigt`.
fn upper_camel_case(name: &str) -> String {
    name.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            let first = chars.next().map(|c| c.to_ascii_uppercase());
            first.into_iter().chain(chars).collect::<String>()
        })
        .collect()
}

/// "K_mn" is `k_mn`, "dampingInBacklash" is `damping_in_backlash`.
pub fn snake_case(name: &str) -> String {
    let mut out = String::new();
    let mut previous_lower = false;
    for c in name.chars() {
        if c.is_ascii_uppercase() && previous_lower {
            out.push('_');
        }
        previous_lower = c.is_ascii_lowercase() || c.is_ascii_digit();
        out.push(c.to_ascii_lowercase());
    }
    out
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    Enumeration,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
    /// A Model Exchange state, state derivative or event indicator (docs/fmi.md,
    /// "Model Exchange").
    Local,
    /// The time (docs/fmi.md, "Variables"): FMI 3.0 needs exactly one.
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Variability {
    Continuous,
    Discrete,
    Fixed,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Initial {
    Exact,
    Calculated,
}

#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Start {
    Boolean(bool),
    Integer(i64),
    Real(f64),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    #[serde(rename = "type")]
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub declared_type: Option<String>,
    pub start: Option<Start>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub rust: Option<String>,
    /// A parameter's path in `Setup` (default `params.<name in snake_case>`).
    pub field: Option<String>,
    pub depends_on: Option<Vec<String>>,
    /// A state derivative: the name of its state (a continuous Real local).
    pub derivative: Option<String>,
    /// An event indicator (a continuous Real local, in the order of the switching
    /// functions): FMI 3.0 lists it under `<EventIndicator>`.
    #[serde(default)]
    pub event_indicator: bool,
    pub description: String,
}

impl Variable {
    /// The Rust enum variant: given, or the name in UpperCamelCase.
    pub fn rust_name(&self) -> String {
        self.rust
            .clone()
            .unwrap_or_else(|| upper_camel_case(&self.name))
    }

    /// The parameter's field in `Setup`: given, or `params.<name in snake_case>`.
    pub fn field(&self) -> String {
        self.field
            .clone()
            .unwrap_or_else(|| format!("params.{}", snake_case(&self.name)))
    }

    /// A continuous state: a local that is neither a derivative nor an event indicator.
    pub fn is_state(&self) -> bool {
        self.causality == Causality::Local && self.derivative.is_none() && !self.event_indicator
    }

    pub fn start_as_real(&self) -> Option<f64> {
        match self.start? {
            Start::Real(v) => Some(v),
            Start::Integer(v) => Some(v as f64),
            Start::Boolean(_) => None,
        }
    }
}

/// The family a type is read and written in: 0 Real, 1 Integer (with Enumeration), 2
/// Boolean.
pub fn family(ty: Type) -> usize {
    match ty {
        Type::Real => 0,
        Type::Integer | Type::Enumeration => 1,
        Type::Boolean => 2,
    }
}

impl Spec {
    /// A variable's index among those of its family in value-reference order: the slot
    /// of its value in the instance's cache.
    pub fn slot(&self, v: &Variable) -> u16 {
        let same = |o: &&Variable| family(o.ty) == family(v.ty) && o.vr < v.vr;
        self.variable.iter().filter(same).count() as u16
    }

    pub fn read(path: &std::path::Path) -> Result<Spec, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let spec: Spec = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        spec.check()?;
        Ok(spec)
    }

    /// The event indicators, in the order of the switching functions.
    pub fn event_indicators(&self) -> impl Iterator<Item = &Variable> {
        self.variable.iter().filter(|v| v.event_indicator)
    }

    pub fn enumeration(&self, name: &str) -> Option<&Enumeration> {
        self.enumeration.iter().find(|e| e.name == name)
    }

    /// Rules the XML schema and the generated Rust rely on; each error names the variable.
    fn check(&self) -> Result<(), String> {
        let mut names = HashSet::new();
        let mut vrs = HashSet::new();
        let mut rust_names = HashSet::new();
        let units: HashSet<&str> = self.unit.iter().map(|u| u.name.as_str()).collect();
        for v in &self.variable {
            let bad = |rule: &str| Err(format!("variables.toml: variable {}: {rule}", v.name));
            if !names.insert(v.name.as_str()) {
                return bad("name defined twice");
            }
            if !vrs.insert(v.vr) {
                return bad("value reference used twice");
            }
            if !rust_names.insert((v.ty == Type::Boolean, v.rust_name())) {
                return bad("its Rust name clashes with another variable's; give `rust`");
            }
            if v.causality == Causality::Independent
                && (v.ty != Type::Real
                    || v.variability != Variability::Continuous
                    || v.initial.is_some())
            {
                return bad("the independent variable is a continuous Real without `initial`");
            }
            let settable = matches!(v.causality, Causality::Input | Causality::Parameter);
            if settable != v.start.is_some() {
                return bad("inputs and parameters need a start value, others must not have one");
            }
            let start_fits = matches!(
                (v.ty, v.start),
                (_, None)
                    | (Type::Real, Some(Start::Real(_)))
                    | (Type::Integer | Type::Enumeration, Some(Start::Integer(_)))
                    | (Type::Boolean, Some(Start::Boolean(_)))
            );
            if !start_fits {
                return bad("start value of the wrong type");
            }
            if v.ty == Type::Enumeration {
                match v.declared_type.as_deref().and_then(|t| self.enumeration(t)) {
                    Some(e) => {
                        if let Some(Start::Integer(s)) = v.start {
                            if !e.items.iter().any(|i| i64::from(i.value) == s) {
                                return bad("start is not an item of its enumeration");
                            }
                        }
                    }
                    None => {
                        return bad("an Enumeration needs a declared_type from [[enumeration]]")
                    }
                }
            }
            for unit in [&v.unit, &v.display_unit].into_iter().flatten() {
                let known = units.contains(unit.as_str())
                    || self
                        .unit
                        .iter()
                        .any(|u| u.display.iter().any(|d| &d.name == unit));
                if !known {
                    return bad("unit or display unit not in [[unit]]");
                }
            }
            if let (Some(lo), Some(hi)) = (v.min, v.max) {
                if lo > hi {
                    return bad("min above max");
                }
            }
            if let Some(s) = v.start_as_real() {
                if v.min.is_some_and(|lo| s < lo) || v.max.is_some_and(|hi| s > hi) {
                    return bad("start outside min..max");
                }
            }
            if v.causality == Causality::Input && v.initial.is_some() {
                return bad("an input must not have `initial`");
            }
            if v.field.is_some() && v.causality != Causality::Parameter {
                return bad("only a parameter has a `field`");
            }
            let declares = matches!(
                v.causality,
                Causality::CalculatedParameter | Causality::Output
            );
            if v.depends_on.is_some() != declares {
                return bad("depends_on is given exactly for outputs and calculated parameters");
            }
            let continuous_local = v.causality == Causality::Local
                && v.ty == Type::Real
                && v.variability == Variability::Continuous;
            if v.causality == Causality::Local && !continuous_local {
                return bad(
                    "a local is a continuous Real (a state, derivative or event indicator)",
                );
            }
            if v.event_indicator && (!continuous_local || v.derivative.is_some()) {
                return bad("an event indicator is a continuous Real local and no derivative");
            }
            if let Some(state) = &v.derivative {
                let is_state = |k: &&Variable| &k.name == state && k.is_state();
                if !continuous_local || !self.variable.iter().any(|k| is_state(&k)) {
                    return bad("derivative names no state (a local that is no derivative)");
                }
            }
        }
        let independent = self
            .variable
            .iter()
            .filter(|v| v.causality == Causality::Independent);
        if independent.count() != 1 {
            return Err("variables.toml: FMI 3.0 needs exactly one independent variable".into());
        }
        for v in &self.variable {
            // An output names the inputs (and the time) it takes directly at a given state,
            // a calculated parameter the inputs and parameters it is made of.
            let (allowed, what): (&[Causality], &str) = if v.causality == Causality::Output {
                (
                    &[Causality::Input, Causality::Independent],
                    "input or the time",
                )
            } else {
                (
                    &[Causality::Input, Causality::Parameter],
                    "input or parameter",
                )
            };
            for d in v.depends_on.iter().flatten() {
                let known = self
                    .variable
                    .iter()
                    .any(|k| &k.name == d && allowed.contains(&k.causality));
                if !known {
                    return Err(format!(
                        "variables.toml: variable {}: depends on {d}, which is no {what}",
                        v.name
                    ));
                }
            }
        }
        Ok(())
    }
}
