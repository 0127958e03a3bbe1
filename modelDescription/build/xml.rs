//! modelDescription.xml, written through `fmi_schema::fmi2` and completed where those
//! types cannot express FMI 2.0 (see `complete`).

use crate::model_exchange;
use crate::spec::{self, Causality, Initial, Spec, Start, Type, Variability};
use fmi_schema::fmi2 as schema;
use hard_xml::xmlparser::{ElementEnd, Token, Tokenizer};
use sha2::{Digest, Sha256};

/// Capabilities of src/fmi2 (FMI.md "Capabilities"); each is implemented for real there.
fn co_simulation(model_identifier: &str) -> schema::CoSimulation {
    schema::CoSimulation {
        model_identifier: model_identifier.to_owned(),
        needs_execution_tool: Some(false),
        can_handle_variable_communication_step_size: Some(true),
        can_interpolate_inputs: Some(true),
        max_output_derivative_order: Some(0),
        can_run_asynchronuously: Some(false),
        can_be_instantiated_only_once_per_process: Some(false),
        can_not_use_memory_management_functions: Some(true),
        can_get_and_set_fmu_state: Some(true),
        can_serialize_fmu_state: Some(true),
        provides_directional_derivative: Some(false),
        source_files: None,
    }
}

const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// The XML text and its GUID (SHA-256 of the text written with a placeholder GUID, so an
/// unchanged description keeps its GUID).
pub fn model_description(spec: &Spec) -> Result<(String, String), String> {
    let description = describe(spec, GUID_PLACEHOLDER);
    let xml = fmi_schema::serialize(&description, false).map_err(|e| e.to_string())?;
    let xml = reorder(&complete(&xml, spec)?)?;
    let digest = Sha256::digest(xml.as_bytes());
    let hex: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    let guid = format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    );
    let xml = xml.replacen(GUID_PLACEHOLDER, &guid, 1);
    check_round_trip(&xml, spec)?;
    Ok((xml, guid))
}

fn describe(spec: &Spec, guid: &str) -> schema::Fmi2ModelDescription {
    let m = &spec.model;
    let variables: Vec<schema::ScalarVariable> = spec
        .variable
        .iter()
        .map(|v| scalar_variable(v, model_exchange::derivative_attribute(spec, v)))
        .collect();
    schema::Fmi2ModelDescription {
        fmi_version: "2.0".to_owned(),
        model_name: m.name.clone(),
        guid: guid.to_owned(),
        description: Some(m.description.clone()),
        version: Some(m.version.clone()),
        license: Some(m.license.clone()),
        generation_tool: Some(format!("double_helical_gear build.rs (fmi-schema)")),
        variable_naming_convention: Some("structured".to_owned()),
        number_of_event_indicators: Some(model_exchange::NUMBER_OF_EVENT_INDICATORS),
        model_exchange: Some(model_exchange::model_exchange(&m.name)),
        co_simulation: Some(co_simulation(&m.name)),
        log_categories: Some(schema::LogCategories {
            categories: spec
                .log_category
                .iter()
                .map(|c| schema::Category {
                    name: c.name.clone(),
                    description: Some(c.description.clone()),
                })
                .collect(),
        }),
        default_experiment: Some(schema::DefaultExperiment {
            start_time: Some(spec.default_experiment.start),
            stop_time: Some(spec.default_experiment.stop),
            tolerance: Some(spec.default_experiment.tolerance),
            step_size: Some(spec.default_experiment.step),
        }),
        unit_definitions: Some(schema::UnitDefinitions {
            units: spec.unit.iter().map(unit).collect(),
        }),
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
        ..Default::default()
    }
}

fn unit(u: &spec::Unit) -> schema::Fmi2Unit {
    let e = |k: &str| u.base.get(k).copied();
    schema::Fmi2Unit {
        name: u.name.clone(),
        base_unit: Some(schema::BaseUnit {
            kg: e("kg"),
            m: e("m"),
            s: e("s"),
            a: e("A"),
            k: e("K"),
            mol: e("mol"),
            cd: e("cd"),
            rad: e("rad"),
            factor: None,
            offset: None,
        }),
        display_unit: u
            .display
            .iter()
            .map(|d| schema::DisplayUnit {
                name: d.name.clone(),
                factor: Some(d.factor),
                offset: None,
                inverse: None,
            })
            .collect(),
    }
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
    schema::ScalarVariable {
        name: v.name.clone(),
        value_reference: v.vr,
        description: Some(v.description.clone()),
        causality: match v.causality {
            Causality::Input => schema::Causality::Input,
            Causality::Output => schema::Causality::Output,
            Causality::Parameter => schema::Causality::Parameter,
            Causality::CalculatedParameter => schema::Causality::CalculatedParameter,
            Causality::Local => schema::Causality::Local,
        },
        variability: Some(match v.variability {
            Variability::Continuous => schema::Variability::Continuous,
            Variability::Discrete => schema::Variability::Discrete,
            Variability::Fixed => schema::Variability::Fixed,
        }),
        initial: v.initial.map(|i| match i {
            Initial::Exact => schema::Initial::Exact,
            Initial::Calculated => schema::Initial::Calculated,
        }),
        elem,
    }
}

/// Outputs (their dependencies left out: FMI 2.0 then assumes every known, the safe
/// over-statement, and fmi-schema cannot write an empty list); InitialUnknowns: outputs
/// on every input and model parameter, calculated parameters on what they are made of.
fn model_structure(spec: &Spec) -> schema::ModelStructure {
    let index_of = |name: &str| {
        spec.variable
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32 + 1)
            .unwrap()
    };
    let model_knowns: Vec<u32> = spec
        .variable
        .iter()
        .enumerate()
        .filter(|(_, v)| match v.causality {
            Causality::Input => true,
            Causality::Parameter => !v.name.starts_with("solver."),
            _ => false,
        })
        .map(|(i, _)| i as u32 + 1)
        .collect();
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (i, v) in spec.variable.iter().enumerate() {
        let index = i as u32 + 1;
        match v.causality {
            Causality::Output => {
                outputs.push(schema::Fmi2VariableDependency {
                    index,
                    ..Default::default()
                });
                initial_unknowns.push(schema::Fmi2VariableDependency {
                    index,
                    dependencies: model_knowns.clone(),
                    dependencies_kind: Vec::new(),
                });
            }
            Causality::CalculatedParameter => {
                let mut deps: Vec<u32> =
                    v.depends_on.iter().flatten().map(|d| index_of(d)).collect();
                deps.sort_unstable();
                initial_unknowns.push(schema::Fmi2VariableDependency {
                    index,
                    dependencies: deps,
                    dependencies_kind: Vec::new(),
                });
            }
            _ => {}
        }
    }
    initial_unknowns.extend(model_exchange::initial_unknowns(spec, &model_knowns));
    initial_unknowns.sort_by_key(|u| u.index);
    schema::ModelStructure {
        outputs: schema::Outputs { unknowns: outputs },
        derivatives: model_exchange::derivatives(spec),
        initial_unknowns: schema::InitialUnknowns {
            unknowns: initial_unknowns,
        },
    }
}

/// fmi-schema 0.8 has no fields for a variable's unit, displayUnit, min and max, for the
/// declaredType and start of an Enumeration variable, nor for the Items of an
/// Enumeration type. They are added here to the serialized document, at the positions
/// its tokenizer reports (the end of each type element's start tag), never by matching
/// text.
fn complete(xml: &str, spec: &Spec) -> Result<String, String> {
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    let mut variable: Option<&spec::Variable> = None;
    let mut simple_type: Option<&spec::Enumeration> = None;
    let mut variables = spec.variable.iter();
    let mut enumerations = spec.enumeration.iter();
    let mut pending: Option<&str> = None;
    for token in Tokenizer::from(xml) {
        match token.map_err(|e| format!("serialized modelDescription: {e}"))? {
            Token::ElementStart { local, .. } => match local.as_str() {
                "ScalarVariable" => variable = variables.next(),
                "SimpleType" => simple_type = enumerations.next(),
                "Real" | "Integer" | "Boolean" | "Enumeration" | "String" => {
                    if variable.is_some() || simple_type.is_some() {
                        pending = Some(if variable.is_some() {
                            "variable"
                        } else {
                            "type"
                        });
                    }
                }
                _ => {}
            },
            Token::ElementEnd { end, span } => {
                if let Some(owner) = pending.take() {
                    let at = span.start();
                    if owner == "variable" {
                        let v = variable.expect("pending variable");
                        edits.push((at, 0, extra_attributes(v)));
                    } else {
                        let e = simple_type.expect("pending type");
                        if !matches!(end, ElementEnd::Empty) {
                            return Err(format!("SimpleType {}: unexpected content", e.name));
                        }
                        edits.push((at, span.len(), items(e)));
                    }
                } else if let ElementEnd::Close(_, local) = end {
                    match local.as_str() {
                        "ScalarVariable" => variable = None,
                        "SimpleType" => simple_type = None,
                        _ => {}
                    }
                }
            }
            _ => {}
        }
    }
    if variables.next().is_some() || enumerations.next().is_some() {
        return Err("serialized modelDescription lacks variables or types".to_owned());
    }
    let mut out = xml.to_owned();
    for (at, len, text) in edits.into_iter().rev() {
        out.replace_range(at..at + len, &text);
    }
    Ok(out)
}

/// The FMI 2.0 schema orders the children of fmiModelDescription as CoSimulation,
/// UnitDefinitions, TypeDefinitions, LogCategories, DefaultExperiment, ModelVariables;
/// fmi-schema 0.8 writes LogCategories and DefaultExperiment first. They are moved,
/// whole elements at the tokenizer's positions, before ModelVariables. It also writes an
/// empty `<Derivatives/>`, which the schema forbids (a Co-Simulation FMU has no
/// derivatives to list); that element is dropped.
fn reorder(xml: &str) -> Result<String, String> {
    let mut moved: Vec<(usize, usize)> = Vec::new();
    let mut dropped: Option<(usize, usize)> = None;
    let mut derivatives_start = None;
    let mut open: Option<(&str, usize)> = None;
    let mut model_variables = None;
    for token in Tokenizer::from(xml) {
        match token.map_err(|e| format!("serialized modelDescription: {e}"))? {
            Token::ElementStart { local, span, .. } => {
                let name = local.as_str();
                if open.is_none() && matches!(name, "LogCategories" | "DefaultExperiment") {
                    open = Some((name, span.start()));
                }
                if name == "Derivatives" {
                    derivatives_start = Some(span.start());
                }
                if name == "ModelVariables" && model_variables.is_none() {
                    model_variables = Some(span.start());
                }
            }
            Token::ElementEnd { end, span } => {
                if let (Some(start), ElementEnd::Empty) = (derivatives_start.take(), &end) {
                    dropped = Some((start, span.end()));
                }
                if let Some((name, start)) = open {
                    let closes = match end {
                        ElementEnd::Close(_, local) => local.as_str() == name,
                        ElementEnd::Empty => name == "DefaultExperiment",
                        ElementEnd::Open => false,
                    };
                    if closes {
                        moved.push((start, span.end()));
                        open = None;
                    }
                }
            }
            _ => {}
        }
    }
    let insert_at = model_variables.ok_or("serialized modelDescription has no ModelVariables")?;
    if moved.iter().any(|&(_, end)| end > insert_at) {
        return Err("LogCategories or DefaultExperiment after ModelVariables".to_owned());
    }
    let mut out = String::with_capacity(xml.len());
    let mut position = 0;
    for &(start, end) in &moved {
        out.push_str(&xml[position..start]);
        position = end;
    }
    out.push_str(&xml[position..insert_at]);
    for &(start, end) in &moved {
        out.push_str(&xml[start..end]);
    }
    match dropped {
        Some((start, end)) if start > insert_at => {
            out.push_str(&xml[insert_at..start]);
            out.push_str(&xml[end..]);
        }
        _ => out.push_str(&xml[insert_at..]),
    }
    Ok(out)
}

fn extra_attributes(v: &spec::Variable) -> String {
    let mut s = String::new();
    let mut attr = |k: &str, val: String| s.push_str(&format!(" {k}=\"{}\"", escape(&val)));
    if v.ty == Type::Enumeration {
        attr("declaredType", v.declared_type.clone().unwrap_or_default());
    }
    if let Some(u) = &v.unit {
        attr("unit", u.clone());
    }
    if let Some(u) = &v.display_unit {
        attr("displayUnit", u.clone());
    }
    if let Some(lo) = v.min {
        attr("min", number(lo, v.ty));
    }
    if let Some(hi) = v.max {
        attr("max", number(hi, v.ty));
    }
    if let (Type::Enumeration, Some(Start::Integer(st))) = (v.ty, v.start) {
        attr("start", st.to_string());
    }
    s
}

fn number(x: f64, ty: Type) -> String {
    match ty {
        Type::Real => format!("{x:?}"),
        _ => format!("{}", x as i64),
    }
}

fn items(e: &spec::Enumeration) -> String {
    let mut s = String::from(">");
    for item in &e.items {
        s.push_str(&format!(
            "<Item name=\"{}\" value=\"{}\" description=\"{}\"/>",
            escape(&item.name),
            item.value,
            escape(&item.description)
        ));
    }
    s.push_str("</Enumeration>");
    s
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The `fmi` crate reads the packaged description with fmi-schema: make sure it can.
fn check_round_trip(xml: &str, spec: &Spec) -> Result<(), String> {
    let parsed: schema::Fmi2ModelDescription =
        fmi_schema::deserialize(xml).map_err(|e| format!("modelDescription.xml: {e}"))?;
    let names: Vec<&str> = parsed
        .model_variables
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    let expected: Vec<&str> = spec.variable.iter().map(|v| v.name.as_str()).collect();
    if names != expected {
        return Err("modelDescription.xml does not read back to variables.toml".to_owned());
    }
    Ok(())
}
