//! modelDescription.xml for FMI 3.0, written directly in the order of the FMI 3.0 schema
//! (fmi3ModelDescription.xsd): ModelExchange, CoSimulation, UnitDefinitions,
//! TypeDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure
//! (Output, ContinuousStateDerivative, InitialUnknown, EventIndicator). The variables are
//! those of FMI 2.0 with the FMI 3.0 types (Real -> Float64, Integer -> Int32); every
//! reference (`derivative`, the structure's lists and dependencies) is a value reference
//! (docs/fmi.md, "FMI 3.0").

use crate::description::{self, Structure};
use crate::spec::{self, Spec, Type};
use crate::xml::{attr, optional, Attribute, Writer};
use fmi_schema::fmi3 as schema;
use fmi_schema::utils::AttrList;

/// An interface element with the capabilities both interfaces share (docs/fmi.md, "FMI
/// 3.0") and its own `$field`s.
macro_rules! interface {
    ($ty:ident, $model_identifier:expr, { $($field:ident: $value:expr),* $(,)? }) => {
        schema::$ty {
            model_identifier: $model_identifier.to_owned(),
            needs_execution_tool: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivatives: Some(false),
            provides_adjoint_derivatives: Some(false),
            provides_per_element_dependencies: Some(false),
            $($field: $value,)*
            ..Default::default()
        }
    };
}

/// The shared attributes of an interface element `$i`, in the schema's order.
macro_rules! common_attributes {
    ($i:expr) => {
        vec![
            attr("modelIdentifier", &$i.model_identifier),
            optional("needsExecutionTool", $i.needs_execution_tool),
            optional(
                "canBeInstantiatedOnlyOncePerProcess",
                $i.can_be_instantiated_only_once_per_process,
            ),
            optional("canGetAndSetFMUState", $i.can_get_and_set_fmu_state),
            optional("canSerializeFMUState", $i.can_serialize_fmu_state),
            optional(
                "providesDirectionalDerivatives",
                $i.provides_directional_derivatives,
            ),
            optional(
                "providesAdjointDerivatives",
                $i.provides_adjoint_derivatives,
            ),
            optional(
                "providesPerElementDependencies",
                $i.provides_per_element_dependencies,
            ),
        ]
    };
}

/// The Model Exchange capabilities.
pub fn model_exchange(model_identifier: &str) -> schema::Fmi3ModelExchange {
    interface!(Fmi3ModelExchange, model_identifier, {
        needs_completed_integrator_step: Some(true),
        provides_evaluate_discrete_states: Some(false),
    })
}

/// The Co-Simulation capabilities.
pub fn co_simulation(model_identifier: &str) -> schema::Fmi3CoSimulation {
    interface!(Fmi3CoSimulation, model_identifier, {
        can_handle_variable_communication_step_size: Some(true),
        max_output_derivative_order: Some(1),
        provides_intermediate_update: Some(true),
        might_return_early_from_do_step: Some(true),
        can_return_early_after_intermediate_update: Some(true),
        has_event_mode: Some(true),
        provides_evaluate_discrete_states: Some(false),
    })
}

pub fn write(spec: &Spec, token: &str) -> String {
    let root = description::root_attributes(spec, "3.0", ("instantiationToken", token));
    let version = description::Version {
        interfaces,
        enumeration_type,
        variable,
        model_structure,
    };
    description::document(spec, &root, version)
}

/// `<EnumerationType><Item/>...</EnumerationType>`.
fn enumeration_type(w: &mut Writer, e: &spec::Enumeration) {
    w.open(
        "EnumerationType",
        &[attr("name", &e.name), attr("description", &e.description)],
    );
    description::items(w, e);
    w.close();
}

fn interfaces(w: &mut Writer, spec: &Spec) {
    let me = model_exchange(&spec.model.name);
    let mut attributes: Vec<Attribute> = common_attributes!(me);
    attributes.extend([
        optional(
            "needsCompletedIntegratorStep",
            me.needs_completed_integrator_step,
        ),
        optional(
            "providesEvaluateDiscreteStates",
            me.provides_evaluate_discrete_states,
        ),
    ]);
    w.empty("ModelExchange", &attributes);
    let cs = co_simulation(&spec.model.name);
    let mut attributes: Vec<Attribute> = common_attributes!(cs);
    attributes.extend([
        optional(
            "canHandleVariableCommunicationStepSize",
            cs.can_handle_variable_communication_step_size,
        ),
        optional("maxOutputDerivativeOrder", cs.max_output_derivative_order),
        optional(
            "providesIntermediateUpdate",
            cs.provides_intermediate_update,
        ),
        optional(
            "mightReturnEarlyFromDoStep",
            cs.might_return_early_from_do_step,
        ),
        optional(
            "canReturnEarlyAfterIntermediateUpdate",
            cs.can_return_early_after_intermediate_update,
        ),
        optional("hasEventMode", cs.has_event_mode),
        optional(
            "providesEvaluateDiscreteStates",
            cs.provides_evaluate_discrete_states,
        ),
    ]);
    w.empty("CoSimulation", &attributes);
}

/// The FMI 3.0 element of a type.
pub fn element(ty: Type) -> &'static str {
    match ty {
        Type::Real => "Float64",
        Type::Integer => "Int32",
        Type::Boolean => "Boolean",
        Type::Enumeration => "Enumeration",
    }
}

fn variable(w: &mut Writer, spec: &Spec, v: &spec::Variable) {
    let mut attributes = description::variable_attributes(v);
    attributes.extend(description::value_attributes(spec, v));
    attributes.push(optional("derivative", derivative_attribute(spec, v)));
    w.empty(element(v.ty), &attributes);
}

/// The `derivative` attribute of a state derivative: the value reference of its state.
pub fn derivative_attribute(spec: &Spec, v: &spec::Variable) -> Option<u32> {
    crate::model_exchange::state_of(spec, v).map(|s| spec.variable[s].vr)
}

/// `description::structure` in value references and fmi-schema's types, the lists in the
/// schema's order (Output, ContinuousStateDerivative, InitialUnknown, EventIndicator);
/// `dependencies` is `None` for "every known". The writer and the round trip both use it.
pub fn structure(spec: &Spec) -> Vec<schema::VariableDependency> {
    use schema::VariableDependency as List;
    let Structure {
        outputs,
        derivatives,
        initial_unknowns,
        event_indicators,
    } = description::structure(spec);
    let vr = |i: usize| spec.variable[i].vr;
    let unknown = |i: usize, deps: Option<Vec<usize>>| schema::Fmi3Unknown {
        value_reference: vr(i),
        dependencies_kind: deps.as_ref().map(|d| {
            AttrList(
                d.iter()
                    .map(|_| schema::DependenciesKind::Dependent)
                    .collect(),
            )
        }),
        dependencies: deps.map(|d| AttrList(d.into_iter().map(vr).collect())),
        ..Default::default()
    };
    let mut lists = Vec::new();
    lists.extend(
        outputs
            .into_iter()
            .map(|(i, d)| List::Output(unknown(i, Some(d)))),
    );
    lists.extend(
        derivatives
            .into_iter()
            .map(|(i, d)| List::ContinuousStateDerivative(unknown(i, Some(d)))),
    );
    lists.extend(
        initial_unknowns
            .into_iter()
            .map(|(i, d)| List::InitialUnknown(unknown(i, Some(d)))),
    );
    lists.extend(
        event_indicators
            .into_iter()
            .map(|(i, d)| List::EventIndicator(unknown(i, Some(d)))),
    );
    lists
}

fn model_structure(w: &mut Writer, spec: &Spec) {
    use schema::VariableDependency as List;
    w.open("ModelStructure", &[]);
    for list in structure(spec) {
        let (element, u) = match &list {
            List::Output(u) => ("Output", u),
            List::ContinuousStateDerivative(u) => ("ContinuousStateDerivative", u),
            List::ClockedState(u) => ("ClockedState", u),
            List::InitialUnknown(u) => ("InitialUnknown", u),
            List::EventIndicator(u) => ("EventIndicator", u),
        };
        let deps = u.dependencies.as_ref().map(ToString::to_string);
        let kinds = u.dependencies_kind.as_ref().map(ToString::to_string);
        w.empty(
            element,
            &[
                attr("valueReference", u.value_reference),
                optional("dependencies", deps),
                optional("dependenciesKind", kinds),
            ],
        );
    }
    w.close();
}
