//! FMU-state, input-derivative, status and unsupported calls.

use super::calls::{arrays, state_bytes};
use super::model::*;
use super::ops::{Call, MeOp, Values};
use super::perform::Performed;
use super::sequence::{Expect, Runner, Violation, STEP_BUDGET};
use fmi_sys::fmi2 as h;
use std::ptr::{null, null_mut};

const ANY: &[h::fmi2Status] = &[OK, ERROR];
const ONLY_OK: &[h::fmi2Status] = &[OK];
const ONLY_ERROR: &[h::fmi2Status] = &[ERROR];

fn expect(allowed: &'static [Phase], statuses: &'static [h::fmi2Status]) -> Expect {
    Expect { allowed, statuses }
}

fn only(ok: bool) -> &'static [h::fmi2Status] {
    if ok {
        ONLY_OK
    } else {
        ONLY_ERROR
    }
}

impl Runner<'_> {
    pub fn perform_state_call(
        &mut self,
        call: &Call,
        c: h::fmi2Component,
        target: Option<usize>,
        phase: Option<Phase>,
    ) -> Result<Performed, Violation> {
        let f = self.fmu;
        let time = target
            .and_then(|s| self.instances[s].as_ref())
            .map_or(f64::NAN, |i| i.time);
        Ok(match call {
            Call::GetState { slot, null, .. } => {
                let mut pointer = self.states[*slot]
                    .as_ref()
                    .map_or(null_mut(), |s| s.pointer);
                let at = if *null {
                    null_mut()
                } else {
                    &mut pointer as *mut _
                };
                let status = unsafe { (f.fmi2GetFMUstate.unwrap())(c, at) };
                let e = expect(ALL, only(!*null));
                if self.check(target, "fmi2GetFMUstate", e, status, None)? {
                    let phase = phase.expect("taken on an instance");
                    let trusted = self.instance(target).bounded;
                    let me = self.instance(target).me;
                    self.states[*slot] = Some(Saved {
                        pointer,
                        phase,
                        time,
                        trusted,
                        me,
                    });
                }
                ("fmi2GetFMUstate", status, false)
            }
            Call::SetState { slot, .. } => {
                let saved = self.states[*slot]
                    .as_ref()
                    .map(|s| (s.pointer, s.phase, s.time, s.trusted));
                let saved_me = self.states[*slot].as_ref().is_some_and(|s| s.me);
                let me = target
                    .and_then(|s| self.instances[s].as_ref())
                    .is_some_and(|i| i.me);
                let pointer = saved.map_or(null_mut(), |s| s.0);
                let status = unsafe { (f.fmi2SetFMUstate.unwrap())(c, pointer) };
                let rule = phase
                    .zip(saved)
                    .and_then(|(now, s)| phase_after_restore(now, s.1, saved_me == me));
                let statuses = match saved {
                    None => ONLY_ERROR,
                    Some((_, _, _, true)) => only(rule.is_some()),
                    Some(_) => ANY,
                };
                if self.check(
                    target,
                    "fmi2SetFMUstate",
                    expect(ALL, statuses),
                    status,
                    None,
                )? {
                    let (_, _, saved_time, trusted) = saved.expect("a state was set");
                    self.restored(target, rule, saved_time, trusted)?;
                }
                ("fmi2SetFMUstate", status, false)
            }
            Call::FreeState { slot, null, .. } => {
                let mut pointer = self.states[*slot]
                    .as_ref()
                    .map_or(null_mut(), |s| s.pointer);
                let at = if *null {
                    null_mut()
                } else {
                    &mut pointer as *mut _
                };
                let status = unsafe { (f.fmi2FreeFMUstate.unwrap())(c, at) };
                if self.check(
                    target,
                    "fmi2FreeFMUstate",
                    expect(ALL, only(!*null)),
                    status,
                    None,
                )? {
                    if !pointer.is_null() {
                        return Err("fmi2FreeFMUstate left the pointer set".into());
                    }
                    self.states[*slot] = None;
                }
                ("fmi2FreeFMUstate", status, false)
            }
            Call::SerializedSize { slot, null, .. } => {
                let pointer = self.states[*slot]
                    .as_ref()
                    .map_or(null_mut(), |s| s.pointer);
                let mut size = 0usize;
                let at = if *null {
                    null_mut()
                } else {
                    &mut size as *mut usize
                };
                let status = unsafe { (f.fmi2SerializedFMUstateSize.unwrap())(c, pointer, at) };
                let e = expect(ALL, only(!*null && !pointer.is_null()));
                self.check(target, "fmi2SerializedFMUstateSize", e, status, None)?;
                ("fmi2SerializedFMUstateSize", status, false)
            }
            Call::Serialize {
                slot,
                buffer,
                size_delta,
                ..
            } => {
                let saved = self.states[*slot]
                    .as_ref()
                    .map(|s| (s.pointer, s.phase, s.time, s.trusted));
                let saved_me = self.states[*slot].as_ref().is_some_and(|s| s.me);
                let pointer = saved.map_or(null_mut(), |s| s.0);
                let mut needed = 0usize;
                if !pointer.is_null() {
                    unsafe { (f.fmi2SerializedFMUstateSize.unwrap())(c, pointer, &mut needed) };
                    self.host.take();
                }
                let size = needed.saturating_add_signed(isize::from(*size_delta));
                let mut bytes = vec![0u8; size];
                let status = unsafe {
                    (f.fmi2SerializeFMUstate.unwrap())(c, pointer, bytes.as_mut_ptr().cast(), size)
                };
                let fits = !pointer.is_null() && *size_delta >= 0;
                if self.check(
                    target,
                    "fmi2SerializeFMUstate",
                    expect(ALL, only(fits)),
                    status,
                    None,
                )? {
                    let (_, phase, time, trusted) = saved.expect("a state was serialized");
                    bytes.truncate(needed);
                    self.buffers[*buffer] = trusted.then_some((bytes, phase, time, saved_me));
                }
                ("fmi2SerializeFMUstate", status, false)
            }
            Call::Deserialize { source, slot, .. } => {
                let (bytes, exact, saved_phase, saved_time, saved_me) = state_bytes(self, source);
                let mut pointer = self.states[*slot]
                    .as_ref()
                    .map_or(null_mut(), |s| s.pointer);
                let data = if bytes.is_empty() {
                    null()
                } else {
                    bytes.as_ptr().cast()
                };
                let status = unsafe {
                    (f.fmi2DeSerializeFMUstate.unwrap())(c, data, bytes.len(), &mut pointer)
                };
                let statuses = if exact {
                    ONLY_OK
                } else if bytes.len() < 16 {
                    ONLY_ERROR
                } else {
                    ANY
                };
                if self.check(
                    target,
                    "fmi2DeSerializeFMUstate",
                    expect(ALL, statuses),
                    status,
                    None,
                )? {
                    let phase = if exact { saved_phase } else { Phase::Error };
                    self.states[*slot] = Some(Saved {
                        pointer,
                        phase,
                        time: saved_time,
                        trusted: exact,
                        me: saved_me,
                    });
                }
                ("fmi2DeSerializeFMUstate", status, false)
            }
            Call::InputDerivatives { values, order, .. } => {
                let (vrs, n, given) = arrays(values);
                let none = matches!(values, Values::NullArrays { .. });
                let orders = vec![*order; given.len()];
                let (orders_at, values_at) = if none {
                    (null(), null())
                } else {
                    (orders.as_ptr(), given.as_ptr())
                };
                let status = unsafe {
                    (f.fmi2SetRealInputDerivatives.unwrap())(c, vrs, n, orders_at, values_at)
                };
                let e = expect(SETTABLE, if none { ONLY_ERROR } else { ANY });
                self.check(target, "fmi2SetRealInputDerivatives", e, status, None)?;
                ("fmi2SetRealInputDerivatives", status, false)
            }
            Call::StatusQuery {
                which, kind, null, ..
            } => {
                let (mut real, mut int, mut text) = (f64::NAN, 0i32, std::ptr::null());
                let mut do_step_status: h::fmi2Status = 0;
                let status = unsafe {
                    match which {
                        0 => (f.fmi2GetStatus.unwrap())(
                            c,
                            *kind,
                            if *null {
                                null_mut()
                            } else {
                                &mut do_step_status
                            },
                        ),
                        1 => (f.fmi2GetRealStatus.unwrap())(
                            c,
                            *kind,
                            if *null { null_mut() } else { &mut real },
                        ),
                        2 => (f.fmi2GetIntegerStatus.unwrap())(
                            c,
                            *kind,
                            if *null { null_mut() } else { &mut int },
                        ),
                        3 => (f.fmi2GetBooleanStatus.unwrap())(
                            c,
                            *kind,
                            if *null { null_mut() } else { &mut int },
                        ),
                        _ => (f.fmi2GetStringStatus.unwrap())(
                            c,
                            *kind,
                            if *null { null_mut() } else { &mut text },
                        ),
                    }
                };
                let answered = !*null
                    && ((*which == 1 && *kind == h::fmi2StatusKind_fmi2LastSuccessfulTime)
                        || (*which == 3 && *kind == h::fmi2StatusKind_fmi2Terminated));
                let function = [
                    "fmi2GetStatus",
                    "fmi2GetRealStatus",
                    "fmi2GetIntegerStatus",
                    "fmi2GetBooleanStatus",
                    "fmi2GetStringStatus",
                ][usize::from((*which).min(4))];
                let taken = self.check(
                    target,
                    function,
                    expect(QUERYABLE, only(answered)),
                    status,
                    None,
                )?;
                if taken && *which == 1 && !real.is_finite() {
                    return Err(format!("fmi2LastSuccessfulTime {real}"));
                }
                ("fmi2GetXxxStatus", status, false)
            }
            Call::Unsupported { which, .. }
                if self.me_target(target) && (3..=5).contains(which) =>
            {
                // Supported in Model Exchange: made as the importer makes them.
                let op = [
                    MeOp::EnterEventMode,
                    MeOp::NewDiscreteStates { null: false },
                    MeOp::EnterContinuousTimeMode,
                ][usize::from(*which - 3)];
                return self.perform_me(&op, c, target);
            }
            Call::Unsupported { which, .. } => {
                let status = self.unsupported(c, *which);
                self.check(target, "unsupported", expect(ALL, ONLY_ERROR), status, None)?;
                ("unsupported", status, false)
            }
            other => unreachable!("{other:?} is made elsewhere"),
        })
    }

    /// After a state was set: the phase the documented rule gives, its time, and whether
    /// its steps are still bounded (a state from altered bytes may carry any maxSteps).
    fn restored(
        &mut self,
        target: Option<usize>,
        rule: Option<Phase>,
        time: f64,
        trusted: bool,
    ) -> Result<(), Violation> {
        if trusted {
            let phase = rule.ok_or("fmi2SetFMUstate accepted a state its rule refuses")?;
            let instance = self.instance(target);
            instance.phase = phase;
            instance.time = time;
            if phase.initialized() {
                self.check_outputs(target)?;
            }
            return Ok(());
        }
        let c = self.component(target);
        if !self.instance(target).logger {
            // Without a logger nothing names the state it is in: the host lets it go.
            unsafe { (self.fmu.fmi2FreeInstance.unwrap())(c) };
            self.instances[target.expect("a slot")] = None;
            return Ok(());
        }
        let phase = self.probe_phase(target)?;
        self.instance(target).phase = phase;
        self.instance(target).time = f64::NAN;
        if phase == Phase::Instantiated {
            return self.bound_steps(target);
        }
        let mut max_steps = 0;
        unsafe { (self.fmu.fmi2GetInteger.unwrap())(c, &self.max_steps_vr, 1, &mut max_steps) };
        self.host.take();
        self.instance(target).bounded = (1..=STEP_BUDGET).contains(&max_steps);
        // Altered bytes may hold any finite Model Exchange states; their outputs need not
        // be finite.
        if phase.initialized() && !self.instance(target).me {
            self.check_outputs(target)?;
        }
        Ok(())
    }

    fn unsupported(&self, c: h::fmi2Component, which: u8) -> h::fmi2Status {
        let f = self.fmu;
        let (vr, mut x, mut flag) = (1u32, [0.0f64; 4], 0i32);
        let mut info = h::fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        let order = 1;
        let p = x.as_mut_ptr();
        unsafe {
            match which {
                0 => (f.fmi2GetDirectionalDerivative.unwrap())(c, &vr, 1, &vr, 1, p, p),
                1 => (f.fmi2GetRealOutputDerivatives.unwrap())(c, &vr, 1, &order, p),
                2 => (f.fmi2CancelStep.unwrap())(c),
                3 => (f.fmi2EnterEventMode.unwrap())(c),
                4 => (f.fmi2NewDiscreteStates.unwrap())(c, &mut info),
                5 => (f.fmi2EnterContinuousTimeMode.unwrap())(c),
                6 => (f.fmi2CompletedIntegratorStep.unwrap())(c, 1, &mut flag, null_mut()),
                7 => (f.fmi2SetTime.unwrap())(c, f64::NAN),
                8 => (f.fmi2SetContinuousStates.unwrap())(c, null(), usize::MAX),
                9 => (f.fmi2GetDerivatives.unwrap())(c, p, 4),
                10 => (f.fmi2GetEventIndicators.unwrap())(c, null_mut(), 4),
                11 => (f.fmi2GetContinuousStates.unwrap())(c, p, 4),
                _ => (f.fmi2GetNominalsOfContinuousStates.unwrap())(c, p, 4),
            }
        }
    }
}
