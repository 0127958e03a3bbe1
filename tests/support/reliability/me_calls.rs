//! The Model Exchange calls (docs/fmi.md, "Model Exchange"): made, checked against the
//! ME state machine (FMI 2.0.4 section 3.2.3), and followed in the books. On a
//! Co-Simulation instance each is refused whatever its state (`model::foreign`).

use super::model::*;
use super::ops::{Bytes, Call, REALS};
use super::perform::Performed;
use super::sequence::{Expect, Runner, Violation};
use fmi_sys::fmi2 as h;
use std::ptr::{null, null_mut};

/// The Model Exchange calls (docs/fmi.md, "Model Exchange").
#[derive(Clone, Copy, Debug)]
pub enum MeOp {
    /// fmi2SetTime(t + h), fmi2SetContinuousStates(x + h dx) (with `fault` as in
    /// SetStates), fmi2CompletedIntegratorStep, and where that asks for it the event
    /// iteration.
    Advance {
        h: f64,
        fault: u8,
    },
    SetTime(f64),
    /// The states read back, stepped by `step` times their derivatives; `fault` 1 puts a
    /// NaN in them, 2 an infinity, 3 passes NULL, 4 one state too few, 5 none and NULL,
    /// 6 and 7 turn the pinion back or ahead (a contact change at the next step).
    SetStates {
        step: f64,
        fault: u8,
    },
    /// `which`: 0 derivatives, 1 event indicators, 2 states, 3 nominals; `count` 0 the
    /// right number, 1 one more, 2 one less, 3 none.
    Read {
        which: u8,
        count: u8,
        null: bool,
    },
    EnterEventMode,
    NewDiscreteStates {
        null: bool,
    },
    EnterContinuousTimeMode,
    CompletedIntegratorStep {
        null: bool,
    },
}

impl MeOp {
    pub fn decode(bytes: &mut Bytes) -> MeOp {
        match bytes.u8() % 10 {
            0..=2 => MeOp::Advance {
                h: bytes.pick(&[1e-7, 1e-6, 1e-5, 1e-8]),
                fault: bytes.pick(&[0, 0, 0, 0, 6, 7]),
            },
            3 => MeOp::SetTime(bytes.pick(&REALS)),
            4 => MeOp::SetStates {
                step: bytes.pick(&[0.0, 1e-6]),
                fault: bytes.pick(&[0, 1, 2, 3, 4, 5, 6, 6, 7, 7]),
            },
            5 => MeOp::Read {
                which: bytes.u8() % 4,
                count: bytes.pick(&[0, 0, 0, 1, 2, 3]),
                null: bytes.u8() % 8 == 7,
            },
            6 => MeOp::EnterEventMode,
            7 => MeOp::NewDiscreteStates {
                null: bytes.u8() % 8 == 7,
            },
            8 => MeOp::EnterContinuousTimeMode,
            _ => MeOp::CompletedIntegratorStep {
                null: bytes.u8() % 8 == 7,
            },
        }
    }
}

const ANY: &[h::fmi2Status] = &[OK, ERROR];
const ONLY_OK: &[h::fmi2Status] = &[OK];
const ONLY_ERROR: &[h::fmi2Status] = &[ERROR];
const NX: usize = 24;
const NI: usize = 12;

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
    pub fn me_target(&self, target: Option<usize>) -> bool {
        target
            .and_then(|s| self.instances[s].as_ref())
            .is_some_and(|i| i.me)
    }

    fn phase_of(&self, target: Option<usize>) -> Option<Phase> {
        target
            .and_then(|s| self.instances[s].as_ref())
            .map(|i| i.phase)
    }

    /// An importer's explicit Euler step of `h` from the instance's time, with the event
    /// iteration where fmi2CompletedIntegratorStep asks for it (in eventMode, as after
    /// initialization, the event iteration first).
    pub fn advance(&mut self, target: Option<usize>, h: f64, fault: u8) -> Result<(), Violation> {
        let time = target
            .and_then(|s| self.instances[s].as_ref())
            .map_or(0.0, |i| i.time);
        let me = |op| Call::ModelExchange { target, op };
        if self.phase_of(target) == Some(Phase::EventMode) {
            self.call(&me(MeOp::NewDiscreteStates { null: false }))?;
            self.call(&me(MeOp::EnterContinuousTimeMode))?;
        }
        self.me_event = false;
        self.call(&me(MeOp::SetTime(time + h)))?;
        self.call(&me(MeOp::SetStates { step: h, fault }))?;
        self.call(&me(MeOp::CompletedIntegratorStep { null: false }))?;
        if self.me_event {
            self.call(&me(MeOp::EnterEventMode))?;
            self.call(&me(MeOp::NewDiscreteStates { null: false }))?;
            self.call(&me(MeOp::EnterContinuousTimeMode))?;
        }
        Ok(())
    }

    /// The states and derivatives as the FMU gives them now (in continuousTimeMode, where
    /// reading them changes nothing), or None.
    fn states_and_derivatives(&mut self, c: h::fmi2Component) -> Option<([f64; NX], [f64; NX])> {
        let f = self.fmu;
        let (mut x, mut dx) = ([0.0; NX], [0.0; NX]);
        let ok = unsafe {
            (f.fmi2GetContinuousStates.unwrap())(c, x.as_mut_ptr(), NX) == OK
                && (f.fmi2GetDerivatives.unwrap())(c, dx.as_mut_ptr(), NX) == OK
        };
        self.host.take();
        ok.then_some((x, dx))
    }

    pub fn perform_me(
        &mut self,
        op: &MeOp,
        c: h::fmi2Component,
        target: Option<usize>,
    ) -> Result<Performed, Violation> {
        let f = self.fmu;
        let phase = self.phase_of(target);
        let me = self.me_target(target);
        Ok(match *op {
            MeOp::Advance { .. } => unreachable!("made by `advance`"),
            MeOp::SetTime(t) => {
                let status = unsafe { (f.fmi2SetTime.unwrap())(c, t) };
                let e = expect(ME_TIME, only(t.is_finite()));
                if self.check(target, "fmi2ME fmi2SetTime", e, status, None)? {
                    self.instance(target).time = t;
                }
                ("fmi2SetTime", status, false)
            }
            MeOp::SetStates { step, fault } => {
                let read = match (me, phase) {
                    (true, Some(Phase::ContinuousTimeMode)) => self.states_and_derivatives(c),
                    _ => None,
                };
                let (x, dx) = read.unwrap_or(([0.0; NX], [0.0; NX]));
                let mut x: Vec<f64> = x.iter().zip(dx).map(|(x, v)| x + step * v).collect();
                let k = usize::from(fault) * 5 % NX;
                match fault {
                    1 => x[k] = f64::NAN,
                    2 => x[k] = f64::NEG_INFINITY,
                    // Both pinion halves turned back or ahead by 3 mrad (0.15 mm along
                    // the line of action): the teeth part or hit the back side.
                    6 | 7 => {
                        let turn = if fault == 6 { -3e-3 } else { 3e-3 };
                        x[2] += turn;
                        x[5] += turn;
                    }
                    _ => {}
                }
                let (pointer, n) = match fault {
                    3 => (null(), NX),
                    4 => (x.as_ptr(), NX - 1),
                    5 => (null(), 0),
                    _ => (x.as_ptr(), NX),
                };
                let status = unsafe { (f.fmi2SetContinuousStates.unwrap())(c, pointer, n) };
                let valid = matches!(fault, 0 | 6 | 7) && x.iter().all(|v| v.is_finite());
                let e = expect(ME_CONTINUOUS, only(valid));
                self.check(target, "fmi2ME fmi2SetContinuousStates", e, status, None)?;
                ("fmi2SetContinuousStates", status, false)
            }
            MeOp::Read { which, count, null } => self.read(c, target, phase, which, count, null)?,
            MeOp::EnterEventMode => {
                let status = unsafe { (f.fmi2EnterEventMode.unwrap())(c) };
                let e = expect(ME_TIME, ONLY_OK);
                if self.check(target, "fmi2ME fmi2EnterEventMode", e, status, None)? {
                    self.instance(target).phase = Phase::EventMode;
                }
                ("fmi2EnterEventMode", status, false)
            }
            MeOp::NewDiscreteStates { null } => {
                let mut info = h::fmi2EventInfo::default();
                let at = if null {
                    null_mut()
                } else {
                    &mut info as *mut _
                };
                let status = unsafe { (f.fmi2NewDiscreteStates.unwrap())(c, at) };
                let e = expect(ME_EVENT, if null { ONLY_ERROR } else { ANY });
                let taken = self.check(target, "fmi2ME fmi2NewDiscreteStates", e, status, None)?;
                let in_phase = me && phase == Some(Phase::EventMode);
                if taken
                    && (info.nextEventTimeDefined != 0
                        || info.valuesOfContinuousStatesChanged != 0
                        || info.terminateSimulation != 0)
                {
                    return Err(format!("fmi2NewDiscreteStates reported {info:?}"));
                }
                // A chain of switches beyond the bound is an error that ends in `error`.
                let chain = in_phase && !null && status == ERROR;
                if chain {
                    self.instance(target).phase = Phase::Error;
                }
                ("fmi2NewDiscreteStates", status, chain)
            }
            MeOp::EnterContinuousTimeMode => {
                let status = unsafe { (f.fmi2EnterContinuousTimeMode.unwrap())(c) };
                let e = expect(ME_EVENT, ONLY_OK);
                if self.check(
                    target,
                    "fmi2ME fmi2EnterContinuousTimeMode",
                    e,
                    status,
                    None,
                )? {
                    self.instance(target).phase = Phase::ContinuousTimeMode;
                }
                ("fmi2EnterContinuousTimeMode", status, false)
            }
            MeOp::CompletedIntegratorStep { null } => {
                let (mut enter, mut terminate) = (0, 0);
                let at = if null {
                    null_mut()
                } else {
                    &mut terminate as *mut _
                };
                let status =
                    unsafe { (f.fmi2CompletedIntegratorStep.unwrap())(c, 1, &mut enter, at) };
                let e = expect(ME_CONTINUOUS, only(!null));
                if self.check(
                    target,
                    "fmi2ME fmi2CompletedIntegratorStep",
                    e,
                    status,
                    None,
                )? {
                    if terminate != 0 {
                        return Err("fmi2CompletedIntegratorStep asked to terminate".into());
                    }
                    self.me_event = enter != 0;
                    self.tally.me_steps += 1;
                    self.tally.me_events += u64::from(self.me_event);
                }
                ("fmi2CompletedIntegratorStep", status, false)
            }
        })
    }

    /// One of the four ME reads; a right count gets its values (the nominals positive and
    /// finite), a wrong count or NULL an error and nothing written.
    fn read(
        &mut self,
        c: h::fmi2Component,
        target: Option<usize>,
        phase: Option<Phase>,
        which: u8,
        count: u8,
        null: bool,
    ) -> Result<Performed, Violation> {
        let f = self.fmu;
        let (function, allowed, n): (&str, &'static [Phase], usize) = match which {
            0 => ("fmi2ME fmi2GetDerivatives", ME_DERIVATIVES, NX),
            1 => ("fmi2ME fmi2GetEventIndicators", ME_STATES, NI),
            2 => ("fmi2ME fmi2GetContinuousStates", ME_STATES, NX),
            _ => ("fmi2ME fmi2GetNominalsOfContinuousStates", ME_NOMINALS, NX),
        };
        let asked = match count {
            0 => n,
            1 => n + 1,
            2 => n - 1,
            _ => 0,
        };
        let mut values = vec![f64::NAN; n + 1];
        let p = if null {
            null_mut()
        } else {
            values.as_mut_ptr()
        };
        let status = unsafe {
            match which {
                0 => (f.fmi2GetDerivatives.unwrap())(c, p, asked),
                1 => (f.fmi2GetEventIndicators.unwrap())(c, p, asked),
                2 => (f.fmi2GetContinuousStates.unwrap())(c, p, asked),
                _ => (f.fmi2GetNominalsOfContinuousStates.unwrap())(c, p, asked),
            }
        };
        // Before initialization (and in error) the values come from a simulation built
        // from the setup, which parameters may forbid; building it is a cache, kept in a
        // saved state (F_st), so a refusal there may show a change.
        let built = matches!(
            phase,
            Some(Phase::Instantiated | Phase::InitializationMode | Phase::Error)
        );
        let valid = !null && count == 0;
        let statuses = match (valid, built) {
            (false, _) => ONLY_ERROR,
            (true, true) => ANY,
            (true, false) => ONLY_OK,
        };
        let taken = self.check(target, function, expect(allowed, statuses), status, None)?;
        if !taken && values.iter().any(|v| !v.is_nan()) {
            return Err(format!("{function} refused but wrote {values:?}"));
        }
        if taken && which == 3 && !values[..n].iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err(format!("nominals {values:?}"));
        }
        if taken && values[n..].iter().any(|v| !v.is_nan()) {
            return Err(format!("{function} wrote past its {n} values"));
        }
        Ok((function.trim_start_matches("fmi2ME "), status, built))
    }
}
