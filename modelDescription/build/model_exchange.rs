//! The Model Exchange part of the FMI 2.0 description (docs/fmi.md, "Model Exchange"):
//! the `<ModelExchange>` element, `numberOfEventIndicators`, and the state derivatives of
//! `<ModelStructure>` with their dependencies. Kept apart from the writer of the rest so
//! that it is one call in whichever writer serializes the description.

use crate::spec::{Causality, Spec};
use fmi_schema::fmi2 as schema;

/// The switching functions of docs/model.md section 3: per helix delta - b_n,
/// delta + b_n and the Kelvin-Voigt force (noTension; 1 for the other laws).
pub const NUMBER_OF_EVENT_INDICATORS: u32 = 6;

/// Capabilities of src/fmi2's Model Exchange functions, each implemented for real there.
pub fn model_exchange(model_identifier: &str) -> schema::ModelExchange {
    schema::ModelExchange {
        model_identifier: model_identifier.to_owned(),
        needs_execution_tool: Some(false),
        completed_integrator_step_not_needed: Some(false),
        can_be_instantiated_only_once_per_process: Some(false),
        can_not_use_memory_management_functions: Some(true),
        can_get_and_set_fmu_state: Some(true),
        can_serialize_fmu_state: Some(true),
        provides_directional_derivative: Some(false),
        source_files: None,
    }
}

/// 1-based index in ModelVariables of the variable `name`.
fn index_of(spec: &Spec, name: &str) -> u32 {
    spec.variable
        .iter()
        .position(|v| v.name == name)
        .map(|i| i as u32 + 1)
        .expect("checked by Spec::read")
}

/// The state derivatives in state order (docs/model.md section 1: 12 coordinates, then
/// their 12 rates) with the index of each and of its state.
fn derivatives_in_order(spec: &Spec) -> Vec<(u32, u32)> {
    spec.variable
        .iter()
        .enumerate()
        .filter_map(|(i, v)| {
            let state = v.derivative.as_ref()?;
            Some((i as u32 + 1, index_of(spec, state)))
        })
        .collect()
}

/// The states (by their position in the state vector) and inputs that the derivative of
/// state `k` depends on, from the structure of docs/model.md sections 3 and 4: a
/// coordinate's derivative is its rate; a rate's derivative (an equation of motion) takes
/// the mesh force of its helix (the coordinates and rates of that helix's pinion and gear
/// halves), its own spring and damper, the coupling to the other half of its body (axial
/// and torsional), and for a rotation the body's torque.
pub fn dependencies(k: usize) -> (Vec<usize>, Option<&'static str>) {
    const N_DOF: usize = 12;
    if k < N_DOF {
        return (vec![N_DOF + k], None);
    }
    let j = k - N_DOF;
    let (half, coordinate) = (j / 3, j % 3);
    let helix = half % 2;
    let partner = half - helix + (1 - helix);
    let mut states: Vec<usize> = Vec::new();
    for body in [helix, 2 + helix] {
        for c in 0..3 {
            states.push(3 * body + c);
            states.push(N_DOF + 3 * body + c);
        }
    }
    let input = match coordinate {
        1 => {
            states.push(3 * partner + 1);
            states.push(N_DOF + 3 * partner + 1);
            None
        }
        2 => {
            states.push(3 * partner + 2);
            Some(if half < 2 {
                "motorTorque"
            } else {
                "loadTorque"
            })
        }
        _ => None,
    };
    states.sort_unstable();
    states.dedup();
    (states, input)
}

/// `<Derivatives>`: each state derivative on the states and inputs of `dependencies`.
pub fn derivatives(spec: &Spec) -> schema::Derivatives {
    let order = derivatives_in_order(spec);
    let unknowns = order
        .iter()
        .enumerate()
        .map(|(k, &(index, _))| {
            let (states, input) = dependencies(k);
            let mut deps: Vec<u32> = states.iter().map(|&s| order[s].1).collect();
            deps.extend(input.map(|name| index_of(spec, name)));
            deps.sort_unstable();
            schema::Fmi2VariableDependency {
                index,
                dependencies: deps,
                dependencies_kind: Vec::new(),
            }
        })
        .collect();
    schema::Derivatives { unknowns }
}

/// The InitialUnknowns of Model Exchange: every state and state derivative (all
/// calculated at initialization: the initial state of docs/model.md section 5), on the
/// inputs and model parameters `knowns`.
pub fn initial_unknowns(spec: &Spec, knowns: &[u32]) -> Vec<schema::Fmi2VariableDependency> {
    spec.variable
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Local)
        .map(|(i, _)| schema::Fmi2VariableDependency {
            index: i as u32 + 1,
            dependencies: knowns.to_vec(),
            dependencies_kind: Vec::new(),
        })
        .collect()
}

/// The `derivative` attribute of a state derivative: the index of its state.
pub fn derivative_attribute(spec: &Spec, v: &crate::spec::Variable) -> Option<u32> {
    v.derivative.as_ref().map(|state| index_of(spec, state))
}
