//! The Model Exchange part of both descriptions (docs/fmi.md, "Model Exchange"): the FMI
//! 2.0 `<ModelExchange>` element, the number of event indicators, and the state
//! derivatives of `<ModelStructure>` with their dependencies. Variables are named by
//! their position in variables.toml (0-based); each writer turns a position into its own
//! reference (FMI 2.0: the 1-based index, FMI 3.0: the value reference).

use crate::spec::{Spec, Variable};
use fmi_schema::fmi2 as schema;

/// The event indicators: the switching functions of docs/model.md section 3 (per helix
/// delta - b_n, delta + b_n and the Kelvin-Voigt force), the locals marked
/// `event_indicator` in variables.toml.
pub fn number_of_event_indicators(spec: &Spec) -> u32 {
    spec.event_indicators().count() as u32
}

/// FMI 2.0 capabilities of src/fmi2's Model Exchange functions, each implemented for real.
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

/// Position in variables.toml of the variable `name`.
pub fn position(spec: &Spec, name: &str) -> usize {
    spec.variable
        .iter()
        .position(|v| v.name == name)
        .expect("checked by Spec::read")
}

/// The state derivatives in state order (docs/model.md section 1: 12 coordinates, then
/// their 12 rates) with the position of each and of its state.
fn derivatives_in_order(spec: &Spec) -> Vec<(usize, usize)> {
    spec.variable
        .iter()
        .enumerate()
        .filter_map(|(i, v)| Some((i, position(spec, v.derivative.as_ref()?))))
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

/// A variable (by position) with the variables it depends on, in ascending position.
pub type Unknown = (usize, Vec<usize>);

/// The state derivatives in state order, each on the states and inputs of `dependencies`,
/// and a rate's derivative on the time too (the mesh phase in `meshPhase = time`, the
/// transmission error and the torque ramp take it).
pub fn derivatives(spec: &Spec) -> Vec<Unknown> {
    let order = derivatives_in_order(spec);
    let time = time(spec);
    order
        .iter()
        .enumerate()
        .map(|(k, &(derivative, _))| {
            let (states, input) = dependencies(k);
            let mut deps: Vec<usize> = states.iter().map(|&s| order[s].1).collect();
            deps.extend(input.map(|name| position(spec, name)));
            if k >= order.len() / 2 {
                deps.push(time);
            }
            deps.sort_unstable();
            (derivative, deps)
        })
        .collect()
}

/// Position of the independent variable, `time` (exactly one: `Spec::read`).
pub fn time(spec: &Spec) -> usize {
    spec.variable
        .iter()
        .position(|v| v.causality == crate::spec::Causality::Independent)
        .expect("checked by Spec::read")
}

/// The continuous states (positions) in state order; none without Model Exchange.
pub fn states(spec: &Spec) -> Vec<usize> {
    derivatives_in_order(spec)
        .into_iter()
        .map(|(_, s)| s)
        .collect()
}

/// The InitialUnknowns of Model Exchange: every state and state derivative (all
/// calculated at initialization: the initial state of docs/model.md section 5), on the
/// inputs and model parameters `knowns`. The event indicators are no initial unknowns
/// (FMI 2.0 and 3.0 list only outputs, calculated parameters, states and derivatives).
pub fn initial_unknowns(spec: &Spec, knowns: &[usize]) -> Vec<Unknown> {
    spec.variable
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_state() || v.derivative.is_some())
        .map(|(i, _)| (i, knowns.to_vec()))
        .collect()
}

/// The position of the state of a state derivative.
pub fn state_of(spec: &Spec, v: &Variable) -> Option<usize> {
    v.derivative.as_ref().map(|state| position(spec, state))
}
