//! modelDescription.xml for FMI 2.0, written directly in the order of the FMI 2.0 schema
//! (fmi2ModelDescription.xsd): CoSimulation, UnitDefinitions, TypeDefinitions,
//! LogCategories, DefaultExperiment, ModelVariables, ModelStructure. A Model Exchange
//! interface is one more element before CoSimulation (`interfaces`) and its state
//! derivatives one more list in ModelStructure.

use crate::model_exchange;
use crate::spec::{self, Causality, Initial, Spec, Start, Type, Variability};
use crate::xml::{attr, optional, Attribute, Writer};

pub fn write(spec: &Spec, guid: &str) -> String {
    let m = &spec.model;
    let mut w = Writer::new();
    w.open(
        "fmiModelDescription",
        &[
            attr("fmiVersion", "2.0"),
            attr("modelName", &m.name),
            attr("guid", guid),
            attr("description", &m.description),
            attr("version", &m.version),
            attr("license", &m.license),
            attr("generationTool", "double_helical_gear build.rs"),
            attr("variableNamingConvention", "structured"),
            attr(
                "numberOfEventIndicators",
                model_exchange::NUMBER_OF_EVENT_INDICATORS,
            ),
        ],
    );
    interfaces(&mut w, spec);
    unit_definitions(&mut w, spec);
    type_definitions(&mut w, spec);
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
    w.open("ModelVariables", &[]);
    for v in &spec.variable {
        scalar_variable(&mut w, spec, v);
    }
    w.close();
    model_structure(&mut w, spec);
    w.close();
    w.finish()
}

/// The interfaces (src/fmi2 implements each capability for real; docs/fmi.md,
/// "Capabilities").
fn interfaces(w: &mut Writer, spec: &Spec) {
    let me = model_exchange::model_exchange(&spec.model.name);
    let flag = |b: Option<bool>| b.unwrap_or(false);
    w.empty(
        "ModelExchange",
        &[
            attr("modelIdentifier", &me.model_identifier),
            attr("needsExecutionTool", flag(me.needs_execution_tool)),
            attr(
                "completedIntegratorStepNotNeeded",
                flag(me.completed_integrator_step_not_needed),
            ),
            attr(
                "canBeInstantiatedOnlyOncePerProcess",
                flag(me.can_be_instantiated_only_once_per_process),
            ),
            attr(
                "canNotUseMemoryManagementFunctions",
                flag(me.can_not_use_memory_management_functions),
            ),
            attr("canGetAndSetFMUstate", flag(me.can_get_and_set_fmu_state)),
            attr("canSerializeFMUstate", flag(me.can_serialize_fmu_state)),
            attr(
                "providesDirectionalDerivative",
                flag(me.provides_directional_derivative),
            ),
        ],
    );
    w.empty(
        "CoSimulation",
        &[
            attr("modelIdentifier", &spec.model.name),
            attr("needsExecutionTool", false),
            attr("canHandleVariableCommunicationStepSize", true),
            attr("canInterpolateInputs", true),
            attr("maxOutputDerivativeOrder", 0),
            attr("canRunAsynchronuously", false),
            attr("canBeInstantiatedOnlyOncePerProcess", false),
            attr("canNotUseMemoryManagementFunctions", true),
            attr("canGetAndSetFMUstate", true),
            attr("canSerializeFMUstate", true),
            attr("providesDirectionalDerivative", false),
        ],
    );
}

/// The schema's order of the BaseUnit exponents.
const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

fn unit_definitions(w: &mut Writer, spec: &Spec) {
    w.open("UnitDefinitions", &[]);
    for u in &spec.unit {
        w.open("Unit", &[attr("name", &u.name)]);
        let exponents: Vec<Attribute> = BASE_UNITS
            .iter()
            .map(|&base| optional(base, u.base.get(base)))
            .collect();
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

fn type_definitions(w: &mut Writer, spec: &Spec) {
    w.open("TypeDefinitions", &[]);
    for e in &spec.enumeration {
        w.open(
            "SimpleType",
            &[attr("name", &e.name), attr("description", &e.description)],
        );
        w.open("Enumeration", &[]);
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
        w.close();
        w.close();
    }
    w.close();
}

fn scalar_variable(w: &mut Writer, spec: &Spec, v: &spec::Variable) {
    w.open(
        "ScalarVariable",
        &[
            attr("name", &v.name),
            attr("valueReference", v.vr),
            attr("description", &v.description),
            attr("causality", causality(v.causality)),
            attr("variability", variability(v.variability)),
            optional("initial", v.initial.map(initial)),
        ],
    );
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
    // Attributes in the schema's order (declaredType, unit, displayUnit, min, max, start,
    // derivative).
    let element = match v.ty {
        Type::Real => "Real",
        Type::Integer => "Integer",
        Type::Boolean => "Boolean",
        Type::Enumeration => "Enumeration",
    };
    w.empty(
        element,
        &[
            optional("declaredType", declared_type),
            optional("unit", v.unit.as_ref()),
            optional("displayUnit", v.display_unit.as_ref()),
            ("min", number(v.min)),
            ("max", number(v.max)),
            ("start", start),
            optional("derivative", model_exchange::derivative_attribute(spec, v)),
        ],
    );
    w.close();
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Local => "local",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
        Variability::Fixed => "fixed",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Calculated => "calculated",
    }
}

/// A list of ModelStructure: 1-based indices in ModelVariables with their dependencies.
pub type Unknowns = Vec<(u32, Vec<u32>)>;

/// The outputs, the state derivatives and the InitialUnknowns with their dependencies:
/// outputs on every input and model parameter (the solver options change no output's
/// definition), calculated parameters on what they are made of, the Model Exchange
/// states and derivatives (`model_exchange`) as they give. Outputs list no
/// dependencies: FMI 2.0 then assumes every known, the safe over-statement.
pub fn structure(spec: &Spec) -> (Vec<u32>, Unknowns, Unknowns) {
    let index_of = |name: &str| {
        spec.variable
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32 + 1)
            .expect("checked by Spec::read")
    };
    let knowns: Vec<u32> = spec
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
                outputs.push(index);
                initial_unknowns.push((index, knowns.clone()));
            }
            Causality::CalculatedParameter => {
                let mut deps: Vec<u32> =
                    v.depends_on.iter().flatten().map(|d| index_of(d)).collect();
                deps.sort_unstable();
                initial_unknowns.push((index, deps));
            }
            _ => {}
        }
    }
    let plain = |u: &fmi_schema::fmi2::Fmi2VariableDependency| (u.index, u.dependencies.clone());
    initial_unknowns.extend(
        model_exchange::initial_unknowns(spec, &knowns)
            .iter()
            .map(plain),
    );
    initial_unknowns.sort_by_key(|u| u.0);
    let derivatives = model_exchange::derivatives(spec)
        .unknowns
        .iter()
        .map(plain)
        .collect();
    (outputs, derivatives, initial_unknowns)
}

fn model_structure(w: &mut Writer, spec: &Spec) {
    let (outputs, derivatives, initial_unknowns) = structure(spec);
    w.open("ModelStructure", &[]);
    w.open("Outputs", &[]);
    for index in outputs {
        w.empty("Unknown", &[attr("index", index)]);
    }
    w.close();
    for (list, unknowns) in [
        ("Derivatives", derivatives),
        ("InitialUnknowns", initial_unknowns),
    ] {
        w.open(list, &[]);
        for (index, deps) in unknowns {
            let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
            w.empty(
                "Unknown",
                &[attr("index", index), attr("dependencies", deps.join(" "))],
            );
        }
        w.close();
    }
    w.close();
}
