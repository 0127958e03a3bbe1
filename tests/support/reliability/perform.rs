//! The calls on an existing instance: made, checked, and followed in the books.

use super::calls::value_type_arrays;
use super::model::*;
use super::ops::{Call, Type, Values};
use super::sequence::{Expect, Runner, Violation, STEP_BUDGET};
use fmi_sys::fmi2 as h;
use std::ffi::CString;
use std::ptr::{null, null_mut};

const ANY: &[h::fmi2Status] = &[OK, ERROR];
const ONLY_OK: &[h::fmi2Status] = &[OK];
const ONLY_ERROR: &[h::fmi2Status] = &[ERROR];

fn expect(allowed: &'static [Phase], statuses: &'static [h::fmi2Status]) -> Expect {
    Expect { allowed, statuses }
}

/// What `perform` reports: the function, its status, and whether an fmi2Error from it
/// may legitimately change the instance (a failed initialization or step goes to error).
pub type Performed = (&'static str, h::fmi2Status, bool);

impl Runner<'_> {
    pub fn perform(&mut self, call: &Call, c: h::fmi2Component) -> Result<Performed, Violation> {
        let f = self.fmu;
        let target = super::calls::target_of(call);
        let phase = target
            .and_then(|s| self.instances[s].as_ref())
            .map(|i| i.phase);
        let categories = target
            .and_then(|s| self.instances[s].as_ref())
            .map(|i| i.categories);
        Ok(match call {
            Call::SetDebugLogging {
                on,
                categories: choice,
                ..
            } => {
                let unknown = CString::new("%s%n logNothing").unwrap();
                let names: Vec<*const i8> = match choice % 5 {
                    0 => Vec::new(),
                    1 | 2 => (0..4)
                        .filter(|k| choice >> (3 + k) & 1 == 1)
                        .map(|k| {
                            [
                                c"logStatusError",
                                c"logStatusWarning",
                                c"logEvents",
                                c"logAll",
                            ][k]
                                .as_ptr()
                        })
                        .collect(),
                    3 => vec![unknown.as_ptr()],
                    _ => vec![c"logAll".as_ptr(), null()],
                };
                // No names: an empty array, NULL with a count of 0, or NULL with a count.
                let none = choice % 5 == 0;
                let pointer = if none && choice & 0xC0 != 0 {
                    null()
                } else {
                    names.as_ptr()
                };
                let n = if none && choice & 0x40 != 0 {
                    3
                } else {
                    names.len()
                };
                let status = unsafe { (f.fmi2SetDebugLogging.unwrap())(c, *on as i32, n, pointer) };
                let mut after = categories.unwrap_or([false; 4]);
                let valid = !(pointer.is_null() && n > 0) && choice % 5 <= 2;
                if n == 0 {
                    after = [*on; 4];
                } else if valid {
                    for k in (0..4).filter(|k| choice >> (3 + k) & 1 == 1) {
                        after[k] = *on;
                    }
                }
                let statuses = if valid { ONLY_OK } else { ONLY_ERROR };
                let taken = self.check(
                    target,
                    "fmi2SetDebugLogging",
                    expect(ALL, statuses),
                    status,
                    Some(after),
                )?;
                if taken {
                    self.instance(target).categories = after;
                }
                ("fmi2SetDebugLogging", status, false)
            }
            Call::SetupExperiment {
                tolerance,
                start,
                stop,
                ..
            } => {
                let status = unsafe {
                    (f.fmi2SetupExperiment.unwrap())(
                        c,
                        tolerance.is_some() as i32,
                        tolerance.unwrap_or(f64::NAN),
                        *start,
                        stop.is_some() as i32,
                        stop.unwrap_or(f64::NAN),
                    )
                };
                if self.check(
                    target,
                    "fmi2SetupExperiment",
                    expect(SETUP, ANY),
                    status,
                    None,
                )? {
                    self.instance(target).time = *start;
                }
                ("fmi2SetupExperiment", status, false)
            }
            Call::EnterInitialization(_) => {
                let status = unsafe { (f.fmi2EnterInitializationMode.unwrap())(c) };
                let e = expect(SETUP, ONLY_OK);
                if self.check(target, "fmi2EnterInitializationMode", e, status, None)? {
                    self.instance(target).phase = Phase::InitializationMode;
                }
                ("fmi2EnterInitializationMode", status, false)
            }
            Call::ExitInitialization(_) => {
                let status = unsafe { (f.fmi2ExitInitializationMode.unwrap())(c) };
                let e = expect(INITIALIZATION, ANY);
                let in_phase = phase == Some(Phase::InitializationMode);
                if self.check(target, "fmi2ExitInitializationMode", e, status, None)? {
                    let me = self.instance(target).me;
                    self.instance(target).phase = match me {
                        true => Phase::EventMode,
                        false => Phase::StepComplete,
                    };
                    self.check_outputs(target)?;
                } else if in_phase && status == ERROR {
                    self.instance(target).phase = Phase::Error;
                }
                ("fmi2ExitInitializationMode", status, in_phase)
            }
            Call::Terminate(_) => {
                let status = unsafe { (f.fmi2Terminate.unwrap())(c) };
                if self.check(
                    target,
                    "fmi2Terminate",
                    expect(TERMINABLE, ONLY_OK),
                    status,
                    None,
                )? {
                    self.instance(target).phase = Phase::Terminated;
                }
                ("fmi2Terminate", status, false)
            }
            Call::Reset(_) => {
                let status = unsafe { (f.fmi2Reset.unwrap())(c) };
                if self.check(target, "fmi2Reset", expect(ALL, ONLY_OK), status, None)? {
                    let instance = self.instance(target);
                    instance.phase = Phase::Instantiated;
                    instance.time = 0.0;
                    self.bound_steps(target)?;
                }
                ("fmi2Reset", status, false)
            }
            Call::Get { of, values, .. } => {
                let (vrs, n, _) = super::calls::arrays(values);
                let given = matches!(values, Values::Given { .. });
                let mut reals = vec![f64::NAN; if given { n } else { 0 }];
                let mut ints = vec![i32::MIN; reals.len()];
                let mut texts: Vec<h::fmi2String> = vec![null(); reals.len()];
                let status = unsafe {
                    match of {
                        Type::Real => (f.fmi2GetReal.unwrap())(
                            c,
                            vrs,
                            n,
                            if given {
                                reals.as_mut_ptr()
                            } else {
                                null_mut()
                            },
                        ),
                        Type::Integer => (f.fmi2GetInteger.unwrap())(
                            c,
                            vrs,
                            n,
                            if given { ints.as_mut_ptr() } else { null_mut() },
                        ),
                        Type::Boolean => (f.fmi2GetBoolean.unwrap())(
                            c,
                            vrs,
                            n,
                            if given { ints.as_mut_ptr() } else { null_mut() },
                        ),
                        Type::String => (f.fmi2GetString.unwrap())(
                            c,
                            vrs,
                            n,
                            if given {
                                texts.as_mut_ptr()
                            } else {
                                null_mut()
                            },
                        ),
                    }
                };
                let statuses = if given { ANY } else { ONLY_ERROR };
                if self.check(target, "fmi2Get", expect(GETTABLE, statuses), status, None)?
                    && *of == Type::Real
                    && reals.iter().any(|v| !v.is_finite())
                {
                    return Err(format!("fmi2GetReal answered OK with {reals:?}"));
                }
                // Reading in initialization mode builds the simulation from the setup (a
                // cache, serialized with the state), even when a later reference is refused.
                ("fmi2Get", status, phase == Some(Phase::InitializationMode))
            }
            Call::Set { of, values, .. } => {
                let (vrs, n, given) = super::calls::arrays(values);
                let (reals, mut ints, texts) = value_type_arrays(*of, &given);
                if let Values::Given { vrs, .. } = values {
                    for (vr, i) in vrs.iter().zip(ints.iter_mut()) {
                        if *vr == self.max_steps_vr
                            && *of == Type::Integer
                            && (*i == 0 || *i > STEP_BUDGET)
                        {
                            *i = STEP_BUDGET;
                        }
                    }
                }
                let pointers: Vec<h::fmi2String> = texts.iter().map(|t| t.as_ptr()).collect();
                let none = matches!(values, Values::NullArrays { .. });
                let status = unsafe {
                    match of {
                        Type::Real => (f.fmi2SetReal.unwrap())(
                            c,
                            vrs,
                            n,
                            if none { null() } else { reals.as_ptr() },
                        ),
                        Type::Integer => (f.fmi2SetInteger.unwrap())(
                            c,
                            vrs,
                            n,
                            if none { null() } else { ints.as_ptr() },
                        ),
                        Type::Boolean => (f.fmi2SetBoolean.unwrap())(
                            c,
                            vrs,
                            n,
                            if none { null() } else { ints.as_ptr() },
                        ),
                        Type::String => (f.fmi2SetString.unwrap())(
                            c,
                            vrs,
                            n,
                            if none { null() } else { pointers.as_ptr() },
                        ),
                    }
                };
                let statuses = if none { ONLY_ERROR } else { ANY };
                self.check(target, "fmi2Set", expect(SETTABLE, statuses), status, None)?;
                ("fmi2Set", status, false)
            }
            Call::DoStep { time_offset, h, .. } => {
                return self.do_step(target, c, *time_offset, *h)
            }
            Call::ModelExchange { op, .. } => return self.perform_me(op, c, target),
            _ => return self.perform_state_call(call, c, target, phase),
        })
    }

    fn do_step(
        &mut self,
        target: Option<usize>,
        c: h::fmi2Component,
        offset: u8,
        h: f64,
    ) -> Result<Performed, Violation> {
        let Some(instance) = target.and_then(|s| self.instances[s].as_ref()) else {
            let status = unsafe { (self.fmu.fmi2DoStep.unwrap())(c, 0.0, h, 1) };
            self.check(
                target,
                "fmi2DoStep",
                expect(STEPPING, ONLY_ERROR),
                status,
                None,
            )?;
            return Ok(("fmi2DoStep", status, false));
        };
        if !instance.bounded {
            return Ok(("fmi2DoStep (skipped: unbounded)", OK, false));
        }
        let now = instance.time;
        let t = match offset {
            0..=200 => now,
            201..=230 => now + 1e-3,
            231..=245 => f64::NAN,
            _ => now - 1e-6,
        };
        // docs/fmi.md: the communication point must match the FMU's time to 1e-9 of the
        // larger of |time| and h; the step then ends at t + h.
        let matches = (t - now).abs() <= 1e-9 * now.abs().max(h);
        let good = h > 0.0 && h.is_finite() && matches && now.is_finite();
        // A step whose end overflows f64 is refused with fmi2Error like every other bad
        // argument, and nothing changes (src/fmi2/cosim.rs; docs/reliability.md, findings).
        let overflows = good && !(t + h).is_finite();
        let status = unsafe { (self.fmu.fmi2DoStep.unwrap())(c, t, h, 1) };
        let statuses: &'static [h::fmi2Status] = match (good, now.is_finite()) {
            _ if overflows => &[ERROR],
            (true, _) => &[OK, DISCARD],
            (false, true) => ONLY_ERROR,
            (false, false) => &[OK, DISCARD, ERROR],
        };
        let in_phase = instance.phase == Phase::StepComplete;
        let taken = self.check(
            target,
            "fmi2DoStep",
            expect(STEPPING, statuses),
            status,
            None,
        )?;
        if taken && status == OK {
            self.tally.steps_ok += 1;
            self.instance(target).time = t + h;
            self.check_outputs(target)?;
        } else if taken && status == DISCARD {
            self.instance(target).phase = Phase::StepFailed;
            // The step ran from the FMU's time, which t matched only to the tolerance.
            self.check_discard(target, t.min(now), t + h - t.min(now))?;
        } else if in_phase && status == ERROR && !now.is_finite() {
            // A state from altered bytes: the harness learns its time from the FMU.
            let mut last = f64::NAN;
            unsafe {
                (self.fmu.fmi2GetRealStatus.unwrap())(
                    c,
                    h::fmi2StatusKind_fmi2LastSuccessfulTime,
                    &mut last,
                )
            };
            self.host.take();
            self.instance(target).time = last;
        }
        Ok(("fmi2DoStep", status, !now.is_finite()))
    }
}
