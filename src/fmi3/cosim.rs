//! fmi3DoStep with early return and the intermediate update at contact changes, the
//! output derivatives, and the discrete-state update of both interfaces (docs/fmi.md,
//! "FMI 3.0").

use super::guard::{with_instance, Instance3};
use crate::fmi::{self, refuse, Status, StepOptions, Stretch};
use crate::fmi::{EVENT, OUTPUT_DERIVATIVES, STEPPING};
use fmi_sys::fmi3::*;

/// Into or out of intermediateUpdateMode, around the callback.
#[derive(Clone, Copy)]
enum IntermediateUpdateMode {
    Enter,
    Leave,
}

/// How a step ended, for its out-arguments.
struct StepEnd {
    terminate: bool,
    early_return: bool,
    last_successful_time: f64,
}

/// A communication step from `t` to `t + h`. The integrator ends a stretch of it at each
/// contact change when the master may hear of it (early return allowed, or an
/// intermediate-update callback given; the trajectory is the same, its step ends at the
/// switch anyway). At a change:
/// - the callback, when given, is called (outputs readable, no inputs requested); if it
///   asks for an early return (and early return is allowed), the step returns at the
///   change, or goes on to the later `earlyReturnTime` it named;
/// - without a callback, with early return allowed, the step returns at the change.
///
/// `eventHandlingNeeded`: a contact changed in the step and event mode is used.
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    let (t, h) = (current_communication_point, communication_step_size);
    let mut options = StepOptions::default();
    let checked = unsafe {
        with_instance(c, F, STEPPING, |instance| {
            let outs = [
                event_handling_needed.is_null(),
                terminate_simulation.is_null(),
                early_return.is_null(),
                last_successful_time.is_null(),
            ];
            if outs.contains(&true) {
                let message = "eventHandlingNeeded, terminateSimulation, earlyReturn or \
                               lastSuccessfulTime is NULL";
                return refuse(instance, F, message);
            }
            options = instance.host.step_options;
            match instance.check_step(F, t, h) {
                Ok(()) => Status::Ok,
                Err(status) => status,
            }
        })
    };
    if checked != fmi3Status_fmi3OK {
        return checked;
    }
    // Read by value (the master may call the instance back from inside the callback).
    let (callback, environment) = unsafe {
        let i = &*(c as *const Instance3);
        (i.intermediate_update, i.environment)
    };
    let stop_at_change = options.early_return_allowed || callback.is_some();
    let mut end = t + h;
    let mut changed = false;
    // solver.maxSteps holds for the whole step, over all its stretches.
    let mut first_attempt = None;
    let (answer, step_end) = loop {
        let mut stretch = Stretch {
            status: Status::Error,
            changed: false,
        };
        let mut step_end = None;
        let answer = unsafe {
            with_instance(c, F, STEPPING, |instance| {
                let (attempts, budget) = instance.step_attempts();
                let first = *first_attempt.get_or_insert(attempts);
                if budget > 0 && attempts.saturating_sub(first) >= budget {
                    stretch.status = instance.discard_over_budget(F, t, t + h);
                } else {
                    stretch = instance.advance(F, end, stop_at_change);
                }
                let run = &instance.run;
                step_end = Some(StepEnd {
                    terminate: run.terminated(),
                    early_return: false,
                    last_successful_time: run.last_successful_time(),
                });
                stretch.status
            })
        };
        let Some(mut step_end) = step_end else {
            return answer;
        };
        changed |= stretch.changed;
        let reached = step_end.last_successful_time;
        if answer != fmi3Status_fmi3OK || !stretch.changed || reached >= end {
            break (answer, step_end);
        }
        // Stopped at a contact change at `reached`, before `end`.
        let mut return_early = options.early_return_allowed;
        if let Some(callback) = callback {
            let mut requested = false;
            let mut requested_time = reached;
            let mode = IntermediateUpdateMode::Enter;
            unsafe { intermediate_update_mode(c, mode) };
            unsafe {
                callback(
                    environment,
                    reached,
                    false,
                    true,
                    true,
                    options.early_return_allowed,
                    &mut requested,
                    &mut requested_time,
                )
            };
            unsafe { intermediate_update_mode(c, IntermediateUpdateMode::Leave) };
            return_early = options.early_return_allowed && requested;
            if return_early && requested_time > reached && requested_time < end {
                // The master asked to be back at a later time within the step.
                end = requested_time;
                continue;
            }
        }
        if return_early {
            step_end.early_return = true;
            break (answer, step_end);
        }
    };
    unsafe {
        *event_handling_needed = options.event_mode_used && changed;
        *terminate_simulation = step_end.terminate;
        // Also a step that went on to a later earlyReturnTime the callback named.
        let ended_early = answer == fmi3Status_fmi3OK && step_end.last_successful_time < t + h;
        *early_return = step_end.early_return || ended_early;
        *last_successful_time = step_end.last_successful_time;
    }
    answer
}

/// Moves the instance into or out of intermediateUpdateMode (nothing if it is gone
/// fatal meanwhile).
///
/// # Safety
/// `c` is a live instance.
unsafe fn intermediate_update_mode(c: fmi3Instance, mode: IntermediateUpdateMode) {
    let allowed = match mode {
        IntermediateUpdateMode::Enter => STEPPING,
        IntermediateUpdateMode::Leave => fmi::Allowed::of(&[fmi::ModelState::IntermediateUpdate]),
    };
    let _ = unsafe {
        fmi::with_instance(c, "fmi3DoStep", allowed, |instance| {
            match mode {
                IntermediateUpdateMode::Enter => instance.run.enter_intermediate_update(),
                IntermediateUpdateMode::Leave => instance.run.leave_intermediate_update(),
            }
            Status::Ok
        })
    };
}

/// First derivatives of the Float64 outputs at the state reached (docs/model.md
/// section 7, "Output derivatives").
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetOutputDerivatives";
    unsafe {
        with_instance(c, F, OUTPUT_DERIVATIVES, |instance| {
            if n_values != nvr {
                let message = format!("nValues = {n_values} for {nvr} value references");
                return refuse(instance, F, &message);
            }
            let (Some(vrs), Some(orders), Some(out)) = (
                fmi::slice(vr, nvr),
                fmi::slice(orders, nvr),
                fmi::slice_mut(values, nvr),
            ) else {
                return refuse(instance, F, "NULL value reference, order or value array");
            };
            let result = instance.run.output_derivatives(vrs, orders, out, "Float64");
            fmi::answer(instance, F, result)
        })
    }
}

/// Model Exchange: the event iteration (the contact modes switch). Co-Simulation in event
/// mode: the integrator switched them at the located instant already. No time events; the
/// states and their nominals never change at an event.
#[cfg_attr(feature = "gear-fmu", no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    c: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_of_continuous_states_changed: *mut fmi3Boolean,
    values_of_continuous_states_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    unsafe {
        with_instance(c, F, EVENT, |instance| {
            let flags = [
                discrete_states_need_update,
                terminate_simulation,
                nominals_of_continuous_states_changed,
                values_of_continuous_states_changed,
                next_event_time_defined,
            ];
            if flags.iter().any(|f| f.is_null()) || next_event_time.is_null() {
                return refuse(instance, F, "an output argument is NULL");
            }
            let (answer, update) = instance.update_discrete_states(F);
            if answer == Status::Ok {
                *discrete_states_need_update = update.needed;
                *terminate_simulation = false;
                *nominals_of_continuous_states_changed = false;
                *values_of_continuous_states_changed = false;
                *next_event_time_defined = false;
                *next_event_time = 0.0;
            }
            answer
        })
    }
}
