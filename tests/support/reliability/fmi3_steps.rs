//! FMI 3.0 steps: fmi3DoStep with its out-arguments, early return and the
//! intermediate-update callback (`host::update3`), the Model Exchange functions and an
//! importer's explicit Euler step through them with the event iteration.

use super::fmi3_calls::Performed3;
use super::fmi3_modes::{expect, only, ANY, ONLY_ERROR, ONLY_OK};
use super::model::*;
use super::sequence::{Runner, Violation};
use std::ffi::c_void;
use std::ptr::null_mut;

/// The Model Exchange functions of `Op3::Me`, by `which`, with their array sizes.
const ME: [(&str, usize); 9] = [
    ("fmi3SetTime", 0),
    ("fmi3SetContinuousStates", 24),
    ("fmi3GetContinuousStateDerivatives", 24),
    ("fmi3GetEventIndicators", 12),
    ("fmi3GetContinuousStates", 24),
    ("fmi3GetNominalsOfContinuousStates", 24),
    ("fmi3GetNumberOfEventIndicators", 12),
    ("fmi3GetNumberOfContinuousStates", 24),
    ("fmi3CompletedIntegratorStep", 0),
];

impl Runner<'_> {
    pub fn do_step3(
        &mut self,
        target: Option<usize>,
        c: *mut c_void,
        (offset, h): (u8, f64),
        null_out: bool,
    ) -> Result<Performed3, Violation> {
        let f = self.fmu3.fmi3DoStep.unwrap();
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        let outs = (&mut event as *mut bool, &mut terminate as *mut bool);
        let early_p = if null_out {
            null_mut()
        } else {
            &mut early as *mut bool
        };
        let Some(instance) = self.slot(target) else {
            let status = unsafe { f(c, 0.0, h, true, outs.0, outs.1, early_p, &mut last) };
            self.check(
                target,
                "fmi3DoStep",
                expect(STEPPING, ONLY_ERROR),
                status,
                None,
            )?;
            return Ok(("fmi3DoStep", status, false));
        };
        if !instance.bounded {
            return Ok(("fmi3DoStep (skipped: unbounded)", OK, false));
        }
        let (now, phase) = (instance.time, instance.phase);
        let (event_mode_used, early_allowed) =
            (instance.event_mode_used, instance.early_return_allowed);
        let t = match offset {
            0..=200 => now,
            201..=230 => now + 1e-3,
            231..=245 => f64::NAN,
            _ => now - 1e-6,
        };
        let matches = (t - now).abs() <= 1e-9 * now.abs().max(h);
        let good = h > 0.0 && h.is_finite() && matches && now.is_finite();
        let overflows = good && !(t + h).is_finite();
        let status = unsafe { f(c, t, h, true, outs.0, outs.1, early_p, &mut last) };
        let statuses: &'static [u32] = match good {
            _ if null_out || overflows => ONLY_ERROR,
            true => &[OK, DISCARD],
            false => ONLY_ERROR,
        };
        let e = expect(STEPPING, statuses);
        let taken = (self.check(target, "fmi3DoStep", e, status, None))
            .map_err(|e| format!("{e} (t = {t}, now = {now}, h = {h})"))?;
        self.tally.updates += self.take_updates(target)?;
        let from = t.min(now);
        if taken && status == OK {
            let within = last >= from && last < t + h;
            if (event && !event_mode_used) || terminate {
                return Err(format!(
                    "fmi3DoStep: eventHandlingNeeded {event}, terminate {terminate}"
                ));
            }
            if early && !(early_allowed && within) {
                return Err(format!(
                    "fmi3DoStep: early return at {last} in [{t}, {}] (allowed: {early_allowed})",
                    t + h
                ));
            }
            if !early && last != t + h && last != now {
                return Err(format!(
                    "fmi3DoStep: lastSuccessfulTime {last}, not t + h = {}",
                    t + h
                ));
            }
            self.tally.fmi3_steps_ok += 1;
            self.tally.early_returns += u64::from(early);
            self.instance(target).time = last;
            self.check_outputs3(target)?;
            if event {
                self.handle_event3(target, c)?;
            }
        } else if taken && status == DISCARD {
            if !(terminate && last >= from && last <= t + h) {
                return Err(format!(
                    "fmi3DoStep discarded: terminate {terminate}, last {last}"
                ));
            }
            let instance = self.instance(target);
            instance.phase = Phase::StepFailed;
            instance.time = last;
        }
        let _ = phase;
        Ok(("fmi3DoStep", status, false))
    }

    /// A master's answer to eventHandlingNeeded: event mode, the discrete-state update
    /// (nothing left to update in Co-Simulation), back to step mode.
    fn handle_event3(&mut self, target: Option<usize>, c: *mut c_void) -> Result<(), Violation> {
        let f = self.fmu3;
        let status = unsafe { (f.fmi3EnterEventMode.unwrap())(c) };
        let e = expect(EVENT_ENTRY, ONLY_OK);
        self.check(target, "fmi3EnterEventMode", e, status, None)?;
        self.instance(target).phase = Phase::EventMode;
        let (status, needed) = self.update_discrete_states(c, false);
        let e = expect(EVENT, ONLY_OK);
        self.check(target, "fmi3UpdateDiscreteStates", e, status, None)?;
        if needed {
            return Err("Co-Simulation asked for another discrete-state update".into());
        }
        let status = unsafe { (f.fmi3EnterStepMode.unwrap())(c) };
        self.check(
            target,
            "fmi3EnterStepMode",
            expect(EVENT, ONLY_OK),
            status,
            None,
        )?;
        self.instance(target).phase = Phase::StepComplete;
        self.tally.fmi3_events += 1;
        Ok(())
    }

    pub fn perform_me3(
        &mut self,
        target: Option<usize>,
        c: *mut c_void,
        (which, count, value): (u8, u8, f64),
    ) -> Result<Performed3, Violation> {
        let f = self.fmu3;
        let (function, size) = ME[usize::from(which)];
        let n = if count == 6 { size + 1 } else { size };
        let null = count == 7;
        let mut array = vec![0.0; n + 1];
        let p = if null { null_mut() } else { array.as_mut_ptr() };
        let (mut number, mut flags) = (0usize, [false; 2]);
        let exact = !null && n == size;
        let (allowed, statuses): (&'static [Phase], &'static [u32]) = match which {
            0 => (ME_TIME, only(value.is_finite())),
            1 => (ME_CONTINUOUS, if exact { ANY } else { ONLY_ERROR }),
            2 => (ME_DERIVATIVES, if exact { ANY } else { ONLY_ERROR }),
            3 | 4 => (ME_STATES, if exact { ANY } else { ONLY_ERROR }),
            5 => (ME_NOMINALS, if exact { ANY } else { ONLY_ERROR }),
            6 | 7 => (ALL, only(!null)),
            _ => (ME_CONTINUOUS, if null { ONLY_ERROR } else { ANY }),
        };
        let status = unsafe {
            match which {
                0 => (f.fmi3SetTime.unwrap())(c, value),
                1 => {
                    // The states read back, with a non-finite value where `value` is one.
                    (f.fmi3GetContinuousStates.unwrap())(c, array.as_mut_ptr(), 24);
                    self.host.take();
                    if !value.is_finite() {
                        array[3] = value;
                    }
                    (f.fmi3SetContinuousStates.unwrap())(c, p, n)
                }
                2 => (f.fmi3GetContinuousStateDerivatives.unwrap())(c, p, n),
                3 => (f.fmi3GetEventIndicators.unwrap())(c, p, n),
                4 => (f.fmi3GetContinuousStates.unwrap())(c, p, n),
                5 => (f.fmi3GetNominalsOfContinuousStates.unwrap())(c, p, n),
                6 | 7 => {
                    let out = if null {
                        null_mut()
                    } else {
                        &mut number as *mut usize
                    };
                    match which {
                        6 => (f.fmi3GetNumberOfEventIndicators.unwrap())(c, out),
                        _ => (f.fmi3GetNumberOfContinuousStates.unwrap())(c, out),
                    }
                }
                _ => {
                    let out = if null {
                        null_mut()
                    } else {
                        &mut flags[0] as *mut bool
                    };
                    (f.fmi3CompletedIntegratorStep.unwrap())(c, true, out, &mut flags[1])
                }
            }
        };
        // fmi3SetContinuousStates with finite states read back is taken.
        let statuses = match which {
            1 if exact
                && value.is_finite()
                && self.phase(target) == Some(Phase::ContinuousTimeMode) =>
            {
                ONLY_OK
            }
            1 if exact && !value.is_finite() => ONLY_ERROR,
            _ => statuses,
        };
        let taken = self.check(target, function, expect(allowed, statuses), status, None)?;
        // A read in initialization mode (the harness's own, before fmi3SetContinuousStates)
        // builds the simulation from the setup, a cache the serialized state holds.
        let changes =
            (1..=5).contains(&which) && self.phase(target) == Some(Phase::InitializationMode);
        if taken && (which == 6 || which == 7) && number != size {
            return Err(format!("{function} gave {number}, not {size}"));
        }
        if taken && which == 0 {
            self.instance(target).time = value;
        }
        Ok((function, status, changes))
    }

    /// x += h dx at t + h, fmi3CompletedIntegratorStep, and the event iteration it asks for.
    pub fn advance3(
        &mut self,
        target: Option<usize>,
        c: *mut c_void,
        h: f64,
    ) -> Result<Performed3, Violation> {
        let f = self.fmu3;
        let Some(instance) = self.slot(target) else {
            return Ok(("fmi3 Euler step (no instance)", OK, false));
        };
        let t = instance.time;
        if !instance.me || instance.phase != Phase::ContinuousTimeMode || !(t + h).is_finite() {
            return Ok(("fmi3 Euler step (skipped)", OK, false));
        }
        let (mut x, mut dx) = ([0.0; 24], [0.0; 24]);
        let states = unsafe { (f.fmi3GetContinuousStates.unwrap())(c, x.as_mut_ptr(), 24) };
        self.check(
            target,
            "fmi3GetContinuousStates",
            expect(ME_STATES, ANY),
            states,
            None,
        )?;
        let get = f.fmi3GetContinuousStateDerivatives.unwrap();
        let rates = unsafe { get(c, dx.as_mut_ptr(), 24) };
        let e = expect(ME_DERIVATIVES, ANY);
        self.check(target, "fmi3GetContinuousStateDerivatives", e, rates, None)?;
        let read = [states, rates];
        for (x, dx) in x.iter_mut().zip(dx) {
            *x += h * dx;
        }
        if read != [OK; 2] || x.iter().any(|v| !v.is_finite()) {
            return Ok(("fmi3 Euler step (not finite)", OK, false));
        }
        let status = unsafe { (f.fmi3SetTime.unwrap())(c, t + h) };
        self.check(
            target,
            "fmi3SetTime",
            expect(ME_TIME, ONLY_OK),
            status,
            None,
        )?;
        self.instance(target).time = t + h;
        let status = unsafe { (f.fmi3SetContinuousStates.unwrap())(c, x.as_ptr(), 24) };
        self.check(
            target,
            "fmi3SetContinuousStates",
            expect(ME_CONTINUOUS, ONLY_OK),
            status,
            None,
        )?;
        let (mut enter, mut terminate) = (false, false);
        let status = unsafe {
            (f.fmi3CompletedIntegratorStep.unwrap())(c, true, &mut enter, &mut terminate)
        };
        let e = expect(ME_CONTINUOUS, ONLY_OK);
        self.check(target, "fmi3CompletedIntegratorStep", e, status, None)?;
        self.tally.fmi3_me_steps += 1;
        if !enter {
            return Ok(("fmi3 Euler step", OK, false));
        }
        let status = unsafe { (f.fmi3EnterEventMode.unwrap())(c) };
        self.check(
            target,
            "fmi3EnterEventMode",
            expect(EVENT_ENTRY, ONLY_OK),
            status,
            None,
        )?;
        self.instance(target).phase = Phase::EventMode;
        self.tally.fmi3_events += 1;
        for _ in 0..10 {
            let (status, needed) = self.update_discrete_states(c, false);
            self.check(
                target,
                "fmi3UpdateDiscreteStates",
                expect(EVENT, ANY),
                status,
                None,
            )?;
            if status != OK {
                let phase = self.probe_phase3(target)?;
                self.instance(target).phase = phase;
                return Ok(("fmi3 Euler step (event iteration failed)", OK, false));
            }
            if !needed {
                break;
            }
        }
        let status = unsafe { (f.fmi3EnterContinuousTimeMode.unwrap())(c) };
        self.check(
            target,
            "fmi3EnterContinuousTimeMode",
            expect(EVENT, ONLY_OK),
            status,
            None,
        )?;
        self.instance(target).phase = Phase::ContinuousTimeMode;
        Ok(("fmi3 Euler step", OK, false))
    }
}
