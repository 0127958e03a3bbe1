//! The round trip of the written modelDescription.xml through `fmi_schema::fmi2`, which
//! the `fmi` crate reads it with: the text, parsed, must equal the description built here
//! from variables.toml in fmi-schema's own types (everything those types hold: the
//! model's attributes, CoSimulation, units, types, log categories, default experiment,
//! every variable with its causality, variability, initial and start, the structure).
//! fmi-schema 0.8 has no fields for a variable's unit, displayUnit, min and max, for an
//! Enumeration variable's declaredType and start, nor for Enumeration Items: those are
//! checked by `fmpy validate` (tests/fmpy/test_validate.py).

// The shared macros fill structs of both versions; some of one version have no fields
// beyond those they set.
#![allow(clippy::needless_update)]

use crate::spec::{self, Spec, Start, Type};
use fmi_schema::fmi2 as schema;

/// Capabilities of src/fmi2 (docs/fmi.md, "Capabilities").
fn co_simulation(model_identifier: &str) -> schema::CoSimulation {
    schema::CoSimulation {
        model_identifier: model_identifier.to_owned(),
        needs_execution_tool: Some(false),
        can_handle_variable_communication_step_size: Some(true),
        can_interpolate_inputs: Some(true),
        max_output_derivative_order: Some(1),
        can_run_asynchronuously: Some(false),
        can_be_instantiated_only_once_per_process: Some(false),
        can_not_use_memory_management_functions: Some(true),
        can_get_and_set_fmu_state: Some(true),
        can_serialize_fmu_state: Some(true),
        provides_directional_derivative: Some(false),
        source_files: None,
    }
}

/// A model description in fmi-schema's types of one version (`$schema`: `fmi_schema::fmi2`
/// or `fmi_schema::fmi3`, whose model attributes, units, log categories and default
/// experiment have the same field names), with the version's own fields given.
macro_rules! description {
    ($schema:ident, $description:ident, $unit:ident, $spec:expr, { $($field:ident: $value:expr),* $(,)? }) => {{
        let spec: &crate::spec::Spec = $spec;
        let m = &spec.model;
        let unit = |u: &crate::spec::Unit| {
            let e = |k: &str| u.base.get(k).copied();
            $schema::$unit {
                name: u.name.clone(),
                base_unit: Some($schema::BaseUnit {
                    kg: e("kg"),
                    m: e("m"),
                    s: e("s"),
                    a: e("A"),
                    k: e("K"),
                    mol: e("mol"),
                    cd: e("cd"),
                    rad: e("rad"),
                    factor: u.factor,
                    ..Default::default()
                }),
                display_unit: u
                    .display
                    .iter()
                    .map(|d| $schema::DisplayUnit {
                        name: d.name.clone(),
                        factor: Some(d.factor),
                        ..Default::default()
                    })
                    .collect(),
                ..Default::default()
            }
        };
        let category = |c: &crate::spec::LogCategory| $schema::Category {
            name: c.name.clone(),
            description: Some(c.description.clone()),
            ..Default::default()
        };
        $schema::$description {
            model_name: m.name.clone(),
            description: Some(m.description.clone()),
            version: Some(m.version.clone()),
            license: Some(m.license.clone()),
            generation_tool: Some("double_helical_gear build.rs".to_owned()),
            variable_naming_convention: Some("structured".to_owned()),
            log_categories: Some($schema::LogCategories {
                categories: spec.log_category.iter().map(category).collect(),
            }),
            default_experiment: Some($schema::DefaultExperiment {
                start_time: Some(spec.default_experiment.start),
                stop_time: Some(spec.default_experiment.stop),
                tolerance: Some(spec.default_experiment.tolerance),
                step_size: Some(spec.default_experiment.step),
                ..Default::default()
            }),
            unit_definitions: Some($schema::UnitDefinitions {
                units: spec.unit.iter().map(unit).collect(),
            }),
            $($field: $value,)*
            ..Default::default()
        }
    }};
}
pub(crate) use description;

/// A variable's causality, variability and initial in fmi-schema's enums of one version
/// (the same variant names in `fmi_schema::fmi2` and `fmi_schema::fmi3`).
macro_rules! kinds {
    ($schema:ident, $v:expr) => {{
        use crate::spec::{Causality, Initial, Variability};
        let v: &crate::spec::Variable = $v;
        let causality = match v.causality {
            Causality::Input => $schema::Causality::Input,
            Causality::Output => $schema::Causality::Output,
            Causality::Parameter => $schema::Causality::Parameter,
            Causality::CalculatedParameter => $schema::Causality::CalculatedParameter,
            Causality::Local => $schema::Causality::Local,
            Causality::Independent => $schema::Causality::Independent,
        };
        let variability = match v.variability {
            Variability::Continuous => $schema::Variability::Continuous,
            Variability::Discrete => $schema::Variability::Discrete,
            Variability::Fixed => $schema::Variability::Fixed,
        };
        let initial = v.initial.map(|i| match i {
            Initial::Exact => $schema::Initial::Exact,
            Initial::Calculated => $schema::Initial::Calculated,
        });
        (causality, variability, initial)
    }};
}
pub(crate) use kinds;

fn describe(spec: &Spec, guid: &str) -> schema::Fmi2ModelDescription {
    let m = &spec.model;
    let variables: Vec<schema::ScalarVariable> = spec
        .variable
        .iter()
        .map(|v| scalar_variable(v, crate::fmi2::derivative_attribute(spec, v)))
        .collect();
    description!(schema, Fmi2ModelDescription, Fmi2Unit, spec, {
        fmi_version: "2.0".to_owned(),
        guid: guid.to_owned(),
        number_of_event_indicators: Some(crate::model_exchange::number_of_event_indicators(spec)),
        model_exchange: Some(crate::model_exchange::model_exchange(&m.name)),
        co_simulation: Some(co_simulation(&m.name)),
        type_definitions: Some(schema::TypeDefinitions {
            types: spec
                .enumeration
                .iter()
                .map(|e| schema::SimpleType {
                    name: e.name.clone(),
                    description: Some(e.description.clone()),
                    elem: schema::SimpleTypeElement::Enumeration,
                })
                .collect(),
        }),
        model_variables: schema::ModelVariables { variables },
        model_structure: model_structure(spec),
    })
}

/// `derivative`: the index of the state of a state derivative.
fn scalar_variable(v: &spec::Variable, derivative: Option<u32>) -> schema::ScalarVariable {
    let elem = match (v.ty, v.start) {
        (Type::Real, start) => schema::ScalarVariableElement::Real(schema::Real {
            start: match start {
                Some(Start::Real(s)) => Some(s),
                _ => None,
            },
            derivative,
            ..Default::default()
        }),
        (Type::Integer, start) => schema::ScalarVariableElement::Integer(schema::Integer {
            declared_type: None,
            start: match start {
                Some(Start::Integer(s)) => Some(s as i32),
                _ => None,
            },
        }),
        (Type::Boolean, start) => schema::ScalarVariableElement::Boolean(schema::Boolean {
            declared_type: None,
            start: match start {
                Some(Start::Boolean(s)) => Some(s),
                _ => None,
            },
        }),
        (Type::Enumeration, _) => schema::ScalarVariableElement::Enumeration,
    };
    let (causality, variability, initial) = kinds!(schema, v);
    schema::ScalarVariable {
        name: v.name.clone(),
        value_reference: v.vr,
        description: Some(v.description.clone()),
        causality,
        variability: Some(variability),
        initial,
        elem,
    }
}

fn model_structure(spec: &Spec) -> schema::ModelStructure {
    let (outputs, derivatives, initial_unknowns) = crate::fmi2::structure(spec);
    let unknown = |(index, dependencies): (u32, Vec<u32>)| schema::Fmi2VariableDependency {
        index,
        dependencies_kind: dependencies
            .iter()
            .map(|_| schema::DependenciesKind::Dependent)
            .collect(),
        dependencies,
    };
    schema::ModelStructure {
        outputs: schema::Outputs {
            unknowns: outputs.into_iter().map(unknown).collect(),
        },
        derivatives: schema::Derivatives {
            unknowns: derivatives.into_iter().map(unknown).collect(),
        },
        initial_unknowns: schema::InitialUnknowns {
            unknowns: initial_unknowns.into_iter().map(unknown).collect(),
        },
    }
}

/// The `fmi` crate reads the packaged description with fmi-schema: it must read back to
/// variables.toml.
pub fn check_round_trip(xml: &str, spec: &Spec, guid: &str) -> Result<(), String> {
    let parsed: schema::Fmi2ModelDescription =
        fmi_schema::deserialize(xml).map_err(|e| format!("modelDescription.xml: {e}"))?;
    same(
        "modelDescription.xml",
        &format!("{parsed:#?}"),
        &format!("{:#?}", describe(spec, guid)),
    )
}

/// The parsed description (`parsed`, as fmi-schema's Debug text) equals the expected one;
/// else an error naming the first line that differs.
pub fn same(what: &str, parsed: &str, expected: &str) -> Result<(), String> {
    if parsed != expected {
        let (line, (got, want)) = parsed
            .lines()
            .zip(expected.lines())
            .enumerate()
            .find(|(_, (a, b))| a != b)
            .unwrap_or((0, ("(length)", "(length)")));
        return Err(format!(
            "{what} does not read back to variables.toml (fmi-schema line {}: \
             {got:?}, expected {want:?})",
            line + 1
        ));
    }
    Ok(())
}
