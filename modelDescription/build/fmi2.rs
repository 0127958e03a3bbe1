//! modelDescription.xml for FMI 2.0, written directly in the order of the FMI 2.0 schema
//! (fmi2ModelDescription.xsd): ModelExchange, CoSimulation, UnitDefinitions,
//! TypeDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure
//! (Outputs, Derivatives, InitialUnknowns). What FMI 3.0 writes alike is in
//! `description`.

use crate::description::{self, Structure};
use crate::model_exchange;
use crate::spec::{self, Spec, Type};
use crate::xml::{attr, optional, Writer};

pub fn write(spec: &Spec, guid: &str) -> String {
    let mut root = description::root_attributes(spec, "2.0", ("guid", guid));
    root.push(attr(
        "numberOfEventIndicators",
        model_exchange::number_of_event_indicators(spec),
    ));
    let version = description::Version {
        interfaces,
        enumeration_type: simple_type,
        variable: scalar_variable,
        model_structure,
    };
    description::document(spec, &root, version)
}

/// `<SimpleType><Enumeration><Item/>...</Enumeration></SimpleType>`.
pub fn simple_type(w: &mut Writer, e: &spec::Enumeration) {
    w.open(
        "SimpleType",
        &[attr("name", &e.name), attr("description", &e.description)],
    );
    w.open("Enumeration", &[]);
    description::items(w, e);
    w.close();
    w.close();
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
            attr("maxOutputDerivativeOrder", 1),
            attr("canRunAsynchronuously", false),
            attr("canBeInstantiatedOnlyOncePerProcess", false),
            attr("canNotUseMemoryManagementFunctions", true),
            attr("canGetAndSetFMUstate", true),
            attr("canSerializeFMUstate", true),
            attr("providesDirectionalDerivative", false),
        ],
    );
}

pub fn scalar_variable(w: &mut Writer, spec: &Spec, v: &spec::Variable) {
    w.open("ScalarVariable", &description::variable_attributes(v));
    let element = match v.ty {
        Type::Real => "Real",
        Type::Integer => "Integer",
        Type::Boolean => "Boolean",
        Type::Enumeration => "Enumeration",
    };
    // The schema's order: declaredType, unit, displayUnit, min, max, start, derivative.
    let mut attributes = description::value_attributes(spec, v);
    attributes.push(optional("derivative", derivative_attribute(spec, v)));
    w.empty(element, &attributes);
    w.close();
}

/// The `derivative` attribute of a state derivative: the 1-based index of its state.
pub fn derivative_attribute(spec: &Spec, v: &spec::Variable) -> Option<u32> {
    model_exchange::state_of(spec, v).map(index)
}

/// The 1-based index in ModelVariables of the variable at `position`.
fn index(position: usize) -> u32 {
    position as u32 + 1
}

/// A list of ModelStructure: 1-based indices in ModelVariables with their dependencies.
pub type Unknowns = Vec<(u32, Vec<u32>)>;

/// The outputs, the state derivatives and the InitialUnknowns (`description::structure`)
/// as 1-based indices, each with its dependencies.
pub fn structure(spec: &Spec) -> (Unknowns, Unknowns, Unknowns) {
    let Structure {
        outputs,
        derivatives,
        initial_unknowns,
        event_indicators: _,
    } = description::structure(spec);
    let indices = |list: Vec<(usize, Vec<usize>)>| -> Unknowns {
        list.into_iter()
            .map(|(i, deps)| (index(i), deps.into_iter().map(index).collect()))
            .collect()
    };
    (
        indices(outputs),
        indices(derivatives),
        indices(initial_unknowns),
    )
}

pub fn model_structure(w: &mut Writer, spec: &Spec) {
    let (outputs, derivatives, initial_unknowns) = structure(spec);
    w.open("ModelStructure", &[]);
    for (list, unknowns) in [
        ("Outputs", outputs),
        ("Derivatives", derivatives),
        ("InitialUnknowns", initial_unknowns),
    ] {
        // The schema wants at least one Unknown in a list it is given (a companion FMU
        // has no states).
        if unknowns.is_empty() {
            continue;
        }
        w.open(list, &[]);
        for (index, deps) in unknowns {
            let kinds = vec![DEPENDENT; deps.len()].join(" ");
            let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
            w.empty(
                "Unknown",
                &[
                    attr("index", index),
                    attr("dependencies", deps.join(" ")),
                    attr("dependenciesKind", kinds),
                ],
            );
        }
        w.close();
    }
    w.close();
}

/// The kind of every declared dependency: no particular structure (docs/fmi.md,
/// "Dependencies").
pub const DEPENDENT: &str = "dependent";
