//! The integrator's two ways of ending a call (docs/architecture.md, "solver"): exactly at
//! the requested time (`advance_to`), or, for a call much shorter than the natural step,
//! interpolated on one natural step taken past it (`serve_to`; docs/decisions.md,
//! "Performance", "Short communication steps").
//!
//! While ahead, `time()` and `state_at_time()` answer at the served time from the step's
//! continuous extension, events located at the step's end are fired (the system's
//! `switch`, `on_event`) only once the served time reaches them, so the system's discrete
//! state is always the one at the served time, and `settle()` brings the integrator back
//! to the served time (before the system changes).

use super::dense::DensePolynomial;
use super::events::Event;
use super::integrator::Integrator;
use super::state::SolverState;
use super::{OdeSystem, SolverError};
use crate::codec::{Reader, Writer};

/// `$dispatch(args)`: the `#[inline(always)]` method `$body` compiled twice, for the
/// caller's instruction set and, as `$avx` (`#[target_feature]`), for AVX; the AVX copy
/// runs when the CPU has it. The arguments are written once for both copies.
macro_rules! avx_dispatch {
    ($dispatch:ident, $avx:ident => $body:ident($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        // Without the AVX branch (targets other than x86-64) the dispatcher is a bare
        // call, and inlined it would copy the whole stepping loop into each of its three
        // callers: aarch64's library 1,250,472 B with it, 1,052,144 B without.
        #[cfg_attr(not(target_arch = "x86_64"), inline(never))]
        fn $dispatch<S: OdeSystem<N>>(&mut self, $($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the CPU supports AVX, checked just above.
                return unsafe { self.$avx($($arg),*) };
            }
            self.$body($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx")]
        fn $avx<S: OdeSystem<N>>(&mut self, $($arg: $ty),*) -> $ret {
            self.$body($($arg),*)
        }
    };
}

/// One natural step taken past the time served.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepAhead<const N: usize> {
    /// The time served (within the step, at most the integrator's own time).
    pub time: f64,
    /// The step's continuous extension.
    pub step: DensePolynomial<N>,
    /// Bit k: event k was located at the step's end and is not yet fired.
    pub pending: u32,
}

impl<const N: usize> StepAhead<N> {
    pub fn write(&self, w: &mut Writer) {
        w.f64(self.time);
        self.step.write(w);
        w.u32(self.pending);
    }

    /// Reads `write`; refuses a step that does not hold its served time or does not end
    /// at `t_end` (the integrator's own time) no earlier than it.
    pub fn read(r: &mut Reader, t_end: f64) -> Result<Self, String> {
        let time = r.f64("time of the step ahead")?;
        let step = DensePolynomial::read(r, "step ahead")?;
        let pending = r.u32("the pending events")?;
        if !(step.span().0 <= time && time <= t_end) {
            return Err(format!("saved time {time} lies outside its step ahead"));
        }
        Ok(StepAhead {
            time,
            step,
            pending,
        })
    }
}

impl<const N: usize> Integrator<N> {
    /// Integrates to exactly `t_end`, calling `on_event` at each located event (with the
    /// state there) after the system's `switch`. On error the integrator stays at its
    /// last accepted step. A call within a step taken ahead (`serve_to`) is still served
    /// from it.
    pub fn advance_to<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        on_event: &mut impl FnMut(&Event, &[f64; N]),
    ) -> Result<(), SolverError> {
        self.resume_short = None;
        if self.serve_ahead(sys, t_end, false, on_event)? {
            return Ok(());
        }
        self.run(sys, t_end, f64::INFINITY, on_event)
    }

    /// As `advance_to`, but a call shorter than half the natural step (and ending within
    /// one natural step) is served from the continuous extension of one natural step
    /// taken past `t_end`, when that step covers `t_end`; else (a rejection split the
    /// step, or it failed) the integrator and the system are put back as they were and
    /// `t_end` is reached exactly, with the step size the attempt learned. The system is
    /// cloned to put its discrete state back.
    pub fn serve_to<S: OdeSystem<N> + Clone>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        on_event: &mut impl FnMut(&Event, &[f64; N]),
    ) -> Result<(), SolverError> {
        if !(t_end.is_finite() && t_end >= self.time()) {
            return Err(SolverError::BadTime {
                t: self.time(),
                t_end,
            });
        }
        let call = t_end - self.time();
        let natural = self.h;
        // Only calls well below the natural step are served ahead: for calls about as long
        // as a step, stepping exactly to each end costs less than a step ahead per call.
        // A call that goes on after a stop at a switch takes the way the call that
        // stopped was taking (`resume_short`), so that stopping changes no step.
        let short = self
            .resume_short
            .take()
            .unwrap_or(natural > 0.0 && call < 0.5 * natural && t_end - self.t < natural);
        if self.serve_ahead(sys, t_end, short, on_event)? {
            return Ok(());
        }
        if short && self.step_ahead(sys, t_end, natural, on_event) {
            return Ok(());
        }
        self.run(sys, t_end, f64::INFINITY, on_event)
    }

    /// With `on`, `advance_to` and `serve_to` end early, at the first instant where the
    /// system's discrete state changed (its `switch` returned `Some`), after the switches
    /// there: `time()` tells where the call ended. For FMI 3.0's early return
    /// (docs/fmi.md, "FMI 3.0").
    pub fn set_stop_at_switch(&mut self, on: bool) {
        self.stop_at_switch = on;
    }

    /// The time answered for: the served time while ahead, else the integrator's own.
    pub fn time(&self) -> f64 {
        self.ahead.as_ref().map_or(self.t, |a| a.time)
    }

    /// The state at `time()` (from the step ahead's continuous extension while ahead).
    pub fn state_at_time(&self) -> [f64; N] {
        match &self.ahead {
            Some(a) => a.step.eval(a.time, N),
            None => self.y,
        }
    }

    /// The step taken ahead of `time()`, if any (saved with `state()`).
    pub fn step_ahead_state(&self) -> Option<&StepAhead<N>> {
        self.ahead.as_ref()
    }

    /// Puts back a saved step ahead (after `set_state` of the state saved with it).
    pub fn set_step_ahead(&mut self, ahead: Option<StepAhead<N>>) -> Result<(), SolverError> {
        if let Some(a) = &ahead {
            if !(a.step.span().0 <= a.time && a.time <= self.t) {
                return Err(SolverError::BadState(format!(
                    "served time {} lies outside its step ahead",
                    a.time
                )));
            }
        }
        self.ahead = ahead;
        self.deferred = 0;
        Ok(())
    }

    /// Brings the integrator back from a step taken ahead to the served time (from the
    /// continuous extension), forgetting what it computed past it: to be done before the
    /// system changes. The events pending at the step's end are dropped.
    pub fn settle(&mut self) {
        let Some(ahead) = self.ahead.take() else {
            return;
        };
        let state = SolverState {
            t: ahead.time,
            y: ahead.step.eval(ahead.time, N),
            dydt: None,
            event_signs: None,
            events_here: 0,
            ..self.state()
        };
        // A state built from finite accepted data is always usable.
        let _ = self.set_state(&state);
    }

    /// Serves `t_end` from the step taken ahead when it lies within it (true), firing
    /// the pending events once `t_end` reaches them; past the step, the step's end is an
    /// ordinary accepted state (false).
    fn serve_ahead<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        short: bool,
        on_event: &mut dyn FnMut(&Event, &[f64; N]),
    ) -> Result<bool, SolverError> {
        let Some(ahead) = &mut self.ahead else {
            return Ok(false);
        };
        if !(t_end.is_finite() && t_end >= ahead.time) {
            return Err(SolverError::BadTime {
                t: ahead.time,
                t_end,
            });
        }
        let pending = std::mem::take(&mut ahead.pending);
        if t_end >= self.t && pending != 0 {
            let before = self.switches_here;
            self.fire(sys, pending, on_event)?;
            if self.stop_at_switch && self.switches_here > before && t_end > self.t {
                // The call ends at the switch, the end of the step ahead.
                self.ahead = None;
                self.resume_short = Some(short);
                return Ok(true);
            }
        } else if let Some(ahead) = &mut self.ahead {
            ahead.pending = pending;
        }
        if let Some(ahead) = &mut self.ahead {
            // The part of the step ahead this call reaches into.
            let end = t_end.min(self.t);
            if sys.observes() && end > ahead.time {
                let step = ahead.step;
                sys.observe(ahead.time, end, &step.eval(end, N), &|t| step.eval(t, N));
            }
        }
        if t_end <= self.t {
            if let Some(ahead) = &mut self.ahead {
                ahead.time = t_end;
            }
            return Ok(true);
        }
        self.ahead = None;
        Ok(false)
    }

    /// One natural step past `t_end`, kept when it covers `t_end` (true); else everything
    /// is put back but the step size learned (false). Events of the step are reported
    /// only when it is kept.
    fn step_ahead<S: OdeSystem<N> + Clone>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        natural: f64,
        on_event: &mut dyn FnMut(&Event, &[f64; N]),
    ) -> bool {
        let before = Undo::of(self);
        let sys_before = sys.clone();
        let target = self.t + natural;
        let mut located: Vec<(Event, [f64; N])> = Vec::new();
        // The step is taken as without stops; a switch inside it is served below.
        let stop = std::mem::replace(&mut self.stop_at_switch, false);
        let switched_before = self.last_switch_at;
        let stepped = self.run(sys, target, t_end, &mut |e: &Event, y: &[f64; N]| {
            located.push((*e, *y))
        });
        self.stop_at_switch = stop;
        match (stepped, self.dense_polynomial()) {
            (Ok(()), Some(step)) if step.span().0 <= t_end && t_end <= target => {
                for (e, y) in &located {
                    on_event(e, y);
                }
                let pending = std::mem::take(&mut self.deferred);
                // Stopping at a switch before `t_end`: served at it when it begins the
                // step kept (a switch earlier in the call, followed by another event, is
                // reported with the call's end instead).
                let switch = self.last_switch_at;
                let stops_at_switch = stop
                    && switch != switched_before
                    && switch == step.span().0
                    && switch > before.t
                    && switch < t_end;
                self.ahead = Some(StepAhead {
                    time: if stops_at_switch { switch } else { t_end },
                    step,
                    pending,
                });
                true
            }
            _ => {
                let learned = self.h;
                before.put_back(self);
                *sys = sys_before;
                self.propose_step(learned);
                false
            }
        }
    }

    // `run`: `advance_to_any` compiled for AVX when the CPU has it (chosen at run time, so
    // the library still runs on any x86-64): three-operand instructions and four-wide
    // vectors. Without FMA contraction every operation rounds as in SSE2, so both paths
    // give bit-identical results (docs/decisions.md, "Performance").
    avx_dispatch!(run, run_avx => advance_to_any(
        sys: &mut S, t_end: f64, defer_after: f64, on_event: &mut dyn FnMut(&Event, &[f64; N])
    ) -> Result<(), SolverError>);
}

/// What a step ahead changes in the integrator, to put back when it is undone: a copy of
/// these fields rather than of the whole integrator (its stage vectors are scratch).
struct Undo<const N: usize> {
    t: f64,
    y: [f64; N],
    f: [f64; N],
    f_valid: bool,
    h: f64,
    err_prev: f64,
    event_signs: Option<u32>,
    fired_here: u32,
    switches_here: u32,
    stats: super::state::Stats,
}

impl<const N: usize> Undo<N> {
    fn of(i: &Integrator<N>) -> Self {
        Undo {
            t: i.t,
            y: i.y,
            f: i.f,
            f_valid: i.f_valid,
            h: i.h,
            err_prev: i.err_prev,
            event_signs: i.event_signs,
            fired_here: i.fired_here,
            switches_here: i.switches_here,
            stats: i.stats,
        }
    }

    /// Puts the fields back; the continuous extension of the last step is gone (the
    /// stages were overwritten) until the next step is accepted.
    fn put_back(self, i: &mut Integrator<N>) {
        i.t = self.t;
        i.y = self.y;
        i.f = self.f;
        i.f_valid = self.f_valid;
        i.h = self.h;
        i.err_prev = self.err_prev;
        i.event_signs = self.event_signs;
        i.fired_here = self.fired_here;
        i.switches_here = self.switches_here;
        i.stats = self.stats;
        i.last_step = None;
        i.deferred = 0;
        i.ahead = None;
    }
}
