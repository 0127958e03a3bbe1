//! What the FMI 2.0 and FMI 3.0 descriptions write alike, from the same `Spec`: the order
//! of the elements (`document`), the root's attributes, the unit definitions, the enumeration items, the log categories, the default experiment, the
//! attribute names of causality, variability and initial, a variable's value attributes,
//! and the model structure (by position in variables.toml; each writer turns a position
//! into its own reference: FMI 2.0 the 1-based index, FMI 3.0 the value reference).

use crate::model_exchange::{self, Unknown};
use crate::spec::{self, Causality, Initial, Spec, Start, Type, Variability};
use crate::xml::{attr, optional, Attribute, Writer};

/// The schemas' order of the BaseUnit exponents (the same in FMI 2.0 and 3.0).
const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// What differs between the versions' descriptions, written into the order both schemas
/// share by `document`.
pub struct Version {
    /// `<ModelExchange>` and `<CoSimulation>`.
    pub interfaces: fn(&mut Writer, &Spec),
    /// One `[[enumeration]]` in `<TypeDefinitions>`.
    pub enumeration_type: fn(&mut Writer, &spec::Enumeration),
    /// One variable in `<ModelVariables>`.
    pub variable: fn(&mut Writer, &Spec, &spec::Variable),
    pub model_structure: fn(&mut Writer, &Spec),
}

/// A description in the order of both schemas: the interfaces, UnitDefinitions,
/// TypeDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure.
pub fn document(spec: &Spec, root: &[Attribute], version: Version) -> String {
    let mut w = Writer::new();
    w.open("fmiModelDescription", root);
    (version.interfaces)(&mut w, spec);
    unit_definitions(&mut w, spec);
    // The schemas want at least one type in TypeDefinitions (a companion FMU has none).
    if !spec.enumeration.is_empty() {
        w.open("TypeDefinitions", &[]);
        for e in &spec.enumeration {
            (version.enumeration_type)(&mut w, e);
        }
        w.close();
    }
    log_categories_and_default_experiment(&mut w, spec);
    w.open("ModelVariables", &[]);
    for v in &spec.variable {
        (version.variable)(&mut w, spec, v);
    }
    w.close();
    (version.model_structure)(&mut w, spec);
    w.close();
    w.finish()
}

/// The attributes of `<fmiModelDescription>` both versions have: `fmiVersion`, the model's
/// name, `token` (`guid` or `instantiationToken`: name and value), description, version,
/// license, generation tool and naming convention.
pub fn root_attributes<'a>(
    spec: &'a Spec,
    version: &'a str,
    token: (&'a str, &'a str),
) -> Vec<Attribute<'a>> {
    let m = &spec.model;
    vec![
        attr("fmiVersion", version),
        attr("modelName", &m.name),
        attr(token.0, token.1),
        attr("description", &m.description),
        attr("version", &m.version),
        attr("license", &m.license),
        attr("generationTool", "double_helical_gear build.rs"),
        attr("variableNamingConvention", "structured"),
    ]
}

/// `<UnitDefinitions>`: `<Unit name><BaseUnit .../><DisplayUnit name factor/></Unit>`.
fn unit_definitions(w: &mut Writer, spec: &Spec) {
    w.open("UnitDefinitions", &[]);
    for u in &spec.unit {
        w.open("Unit", &[attr("name", &u.name)]);
        let mut exponents: Vec<Attribute> = BASE_UNITS
            .iter()
            .map(|&base| optional(base, u.base.get(base)))
            .collect();
        exponents.push(optional("factor", u.factor));
        w.empty("BaseUnit", &exponents);
        for d in &u.display {
            w.empty(
                "DisplayUnit",
                &[attr("name", &d.name), attr("factor", d.factor)],
            );
        }
        w.close();
    }
    w.close();
}

/// The `<Item>`s of an enumeration type.
pub fn items(w: &mut Writer, e: &spec::Enumeration) {
    for item in &e.items {
        w.empty(
            "Item",
            &[
                attr("name", &item.name),
                attr("value", item.value),
                attr("description", &item.description),
            ],
        );
    }
}

/// `<LogCategories>` and `<DefaultExperiment>`, which follow each other in both schemas.
fn log_categories_and_default_experiment(w: &mut Writer, spec: &Spec) {
    w.open("LogCategories", &[]);
    for c in &spec.log_category {
        let attributes = [attr("name", &c.name), attr("description", &c.description)];
        w.empty("Category", &attributes);
    }
    w.close();
    let e = &spec.default_experiment;
    w.empty(
        "DefaultExperiment",
        &[
            attr("startTime", e.start),
            attr("stopTime", e.stop),
            attr("tolerance", e.tolerance),
            attr("stepSize", e.step),
        ],
    );
}

pub fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

pub fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
        Variability::Fixed => "fixed",
    }
}

pub fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Calculated => "calculated",
    }
}

/// A variable's name, value reference, description, causality, variability and initial.
pub fn variable_attributes(v: &spec::Variable) -> Vec<Attribute<'_>> {
    vec![
        attr("name", &v.name),
        attr("valueReference", v.vr),
        attr("description", &v.description),
        attr("causality", causality(v.causality)),
        attr("variability", variability(v.variability)),
        optional("initial", v.initial.map(initial)),
    ]
}

/// A variable's declaredType, unit, displayUnit, min, max and start, in the schemas'
/// order (FMI 2.0: on the type element; FMI 3.0: on the variable).
pub fn value_attributes<'a>(spec: &Spec, v: &'a spec::Variable) -> Vec<Attribute<'a>> {
    let number = |x: Option<f64>| match v.ty {
        Type::Real => x.map(|x| x.to_string()),
        _ => x.map(|x| (x as i64).to_string()),
    };
    let start = v.start.map(|s| match s {
        Start::Real(x) => x.to_string(),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => b.to_string(),
    });
    let declared_type = v
        .declared_type
        .as_ref()
        .filter(|t| spec.enumeration(t).is_some());
    vec![
        optional("declaredType", declared_type),
        optional("unit", v.unit.as_ref()),
        optional("displayUnit", v.display_unit.as_ref()),
        ("min", number(v.min)),
        ("max", number(v.max)),
        ("start", start),
    ]
}

/// The model structure, each variable by its position in variables.toml.
pub struct Structure {
    pub outputs: Vec<Unknown>,
    /// In state order.
    pub derivatives: Vec<Unknown>,
    /// In variables.toml order.
    pub initial_unknowns: Vec<Unknown>,
    /// In the order of the switching functions, with what they depend on.
    pub event_indicators: Vec<Unknown>,
}

/// Every dependency is declared (docs/fmi.md, "Dependencies"), each of kind `dependent`:
/// - an output on what it names in `depends_on` (the inputs that feed through, and the
///   time where it enters at a given state), and with Model Exchange on every continuous
///   state (a safe over-statement: the mesh quantities of a helix take only its halves);
/// - an event indicator on every state and the time;
/// - a state derivative on the states and inputs of `model_exchange`, and the time;
/// - at initialization an output (and a Model Exchange state or derivative) on every
///   input and model parameter (the solver options change no output's definition), a
///   calculated parameter on what it is made of.
pub fn structure(spec: &Spec) -> Structure {
    let knowns: Vec<usize> = spec
        .variable
        .iter()
        .enumerate()
        .filter(|(_, v)| match v.causality {
            Causality::Input => true,
            Causality::Parameter => !v.name.starts_with("solver."),
            _ => false,
        })
        .map(|(i, _)| i)
        .collect();
    let states = model_exchange::states(spec);
    let time = model_exchange::time(spec);
    let named = |v: &crate::spec::Variable| -> Vec<usize> {
        v.depends_on
            .iter()
            .flatten()
            .map(|d| model_exchange::position(spec, d))
            .collect()
    };
    let sorted = |mut deps: Vec<usize>| {
        deps.sort_unstable();
        deps.dedup();
        deps
    };
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (i, v) in spec.variable.iter().enumerate() {
        match v.causality {
            Causality::Output => {
                outputs.push((i, sorted([states.clone(), named(v)].concat())));
                initial_unknowns.push((i, knowns.clone()));
            }
            Causality::CalculatedParameter => initial_unknowns.push((i, sorted(named(v)))),
            _ => {}
        }
    }
    initial_unknowns.extend(model_exchange::initial_unknowns(spec, &knowns));
    initial_unknowns.sort_by_key(|u| u.0);
    let event_indicators = spec
        .variable
        .iter()
        .enumerate()
        .filter(|(_, v)| v.event_indicator)
        .map(|(i, _)| (i, sorted([states.clone(), vec![time]].concat())))
        .collect();
    Structure {
        outputs,
        derivatives: model_exchange::derivatives(spec),
        initial_unknowns,
        event_indicators,
    }
}
