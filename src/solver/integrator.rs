//! The stepping loop: Dormand-Prince steps under PI control, ended exactly at requested
//! times and at located events.

use super::ahead::StepAhead;
use super::control::Controller;
use super::event_steps::Located;
use super::events::Event;
use super::state::Stats;
use super::{OdeSystem, Settings, SolverError, MAX_EVENTS};

/// A step that would end within this fraction of its length before the requested time
/// is stretched to it, so that no sliver of a step is left over.
const STRETCH: f64 = 0.01;

#[derive(Clone, Debug)]
pub struct Integrator<const N: usize> {
    pub(super) settings: Settings<N>,
    pub(super) controller: Controller,
    /// 1 / (rtol * scale[i]).
    pub(super) inv_tol: [f64; N],
    pub(super) t: f64,
    pub(super) y: [f64; N],
    /// rhs(t, y), reused as the first stage (FSAL) while `f_valid`.
    pub(super) f: [f64; N],
    pub(super) f_valid: bool,
    pub(super) h: f64,
    pub(super) err_prev: f64,
    /// The bits of the last error the controller took the logarithm of, and that
    /// logarithm: a cache (`Controller::accepted`), keyed by the value, so never stale.
    pub(super) ln_memo: (u64, f64),
    pub(super) event_signs: Option<u32>,
    /// Events reported at the current time: their functions sit within round-off of
    /// zero here, and their signs over the next sliver of time are noise, not crossings.
    pub(super) fired_here: u32,
    /// Changes of the system's discrete state at the current time (bounded).
    pub(super) switches_here: u32,
    pub(super) stats: Stats,
    // Stages of the step being tried: k2..k6, its end state and rhs there.
    pub(super) k: [[f64; N]; 5],
    pub(super) y_new: [f64; N],
    pub(super) f_new: [f64; N],
    // The last accepted step, for `dense`: its start (the stages are still in `k`).
    pub(super) last_step: Option<(f64, f64)>,
    pub(super) y_old: [f64; N],
    pub(super) f_old: [f64; N],
    /// The step taken ahead of the time served (`serve_to`), if any.
    pub(super) ahead: Option<StepAhead<N>>,
    /// Events located at the end of a step taken ahead, not yet fired.
    pub(super) deferred: u32,
    /// A call ends at the first accepted step whose events changed the system's discrete
    /// state (`stop_at_switch`); not part of the saved state, the caller sets it per call.
    pub(super) stop_at_switch: bool,
    /// After a call stopped at a switch: whether the call was being served from a step
    /// ahead (`serve_to`'s choice), for the call that goes on from there.
    pub(super) resume_short: Option<bool>,
    /// The time of the last change of the system's discrete state (NaN: none yet).
    pub(super) last_switch_at: f64,
}

/// How a step attempt was sized.
#[derive(Clone, Copy, PartialEq, Debug)]
enum StepKind {
    /// The controller's step.
    Natural,
    /// Shortened (or stretched) to end at the requested time.
    ToEnd,
    /// Shortened to end at the located events `mask` (bit k: event k). `refined`: the
    /// location came from a step that ended near the events, accurate to round-off.
    ToEvent { mask: u32, refined: bool },
    /// A short step just across events that the previous step fell short of.
    Probe,
}

/// Where the next attempt goes when it is not the controller's choice.
#[derive(Clone, Copy, Debug)]
enum Aim {
    Event { t: f64, mask: u32, refined: bool },
    Probe { h: f64 },
}

impl<const N: usize> Integrator<N> {
    /// Integrates to exactly `t_end` (`advance_to`, for whatever instruction set the
    /// caller is compiled for; inlined into each caller for that reason). Events located
    /// exactly at `t_end` when that is after `defer_after` are not fired but kept in
    /// `deferred` (a step taken ahead, docs/architecture.md "solver").
    #[inline(always)]
    pub(super) fn advance_to_any<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        defer_after: f64,
        on_event: &mut dyn FnMut(&Event, &[f64; N]),
    ) -> Result<(), SolverError> {
        super::check_call(self.t, t_end, S::N_EVENTS)?;
        if t_end == self.t {
            return Ok(());
        }
        if !self.f_valid {
            sys.rhs(self.t, &self.y, &mut self.f);
            self.stats.rhs_evals += 1;
            if !all_finite(&self.f) {
                return Err(SolverError::NonFinite { t: self.t });
            }
            self.f_valid = true;
        }
        let mut g_now = [0.0; MAX_EVENTS];
        let n_events = S::N_EVENTS;
        if self.event_signs.is_none() {
            sys.events(self.t, &self.y, &mut g_now[..n_events]);
            self.event_signs = Some(sign_bits(&g_now[..n_events]));
        }
        if self.h == 0.0 {
            self.h = self.initial_step(sys, t_end);
        }
        let h_at_start = self.h;
        let mut attempts = 0u64;
        let mut after_reject = false;
        let mut aim: Option<Aim> = None;
        let mut g_new = [0.0; MAX_EVENTS];
        let mut rates_new = [0.0; MAX_EVENTS];

        while self.t < t_end {
            attempts += 1;
            let limit = self.settings.max_steps_per_call;
            if limit > 0 && attempts > limit {
                let e = SolverError::TooManySteps {
                    t: self.t,
                    steps: limit,
                };
                return Err(self.fail(h_at_start, e));
            }
            if self.settings.h_max > 0.0 {
                self.h = self.h.min(self.settings.h_max);
            }
            let (h, t1, kind) = match aim.take() {
                Some(Aim::Event { t, mask, refined }) => {
                    (t - self.t, t, StepKind::ToEvent { mask, refined })
                }
                Some(Aim::Probe { h }) if self.t + h < t_end && h < self.h => {
                    (h, self.t + h, StepKind::Probe)
                }
                _ if self.t + (1.0 + STRETCH) * self.h >= t_end => {
                    (t_end - self.t, t_end, StepKind::ToEnd)
                }
                _ => (self.h, self.t + self.h, StepKind::Natural),
            };
            if t1 <= self.t {
                // The step is below the resolution of t: no progress is possible.
                let e = SolverError::StepTooSmall {
                    t: self.t,
                    h,
                    h_min: self.settings.h_min,
                };
                return Err(self.fail(h_at_start, e));
            }
            let err = self.try_step(sys, h, t1);

            if !(err.is_finite() && all_finite(&self.y_new)) {
                self.stats.rejected += 1;
                after_reject = true;
                self.h = h.min(self.h) * 0.1;
                if self.h < self.settings.h_min.max(f64::MIN_POSITIVE) {
                    return Err(self.fail(h_at_start, SolverError::NonFinite { t: self.t }));
                }
                continue;
            }
            // The events that changed sign over this attempt.
            let crossed = if n_events > 0 {
                sys.events_and_rates(
                    t1,
                    &self.y_new,
                    &mut g_new[..n_events],
                    &mut rates_new[..n_events],
                );
                let signs = self.event_signs.unwrap_or(0);
                (sign_bits(&g_new[..n_events]) ^ signs) & low_bits(n_events) & !self.fired_here
            } else {
                0
            };
            let (expected, refined) = match kind {
                StepKind::ToEvent { mask, refined } => (mask, refined),
                _ => (0, false),
            };
            // A step that ends next to its events locates them to round-off.
            let ends_near = matches!(kind, StepKind::Probe | StepKind::ToEvent { .. });

            if err > 1.0 {
                self.stats.rejected += 1;
                after_reject = true;
                let shrunk = self.controller.rejected(h, err).min(self.h);
                if crossed != 0 {
                    // Most rejections next to a contact come from the kink inside the
                    // step: a step to the (roughly) located event is smooth.
                    if let Located::Inside(t, mask) = self.locate_first(sys, h, t1, crossed, &g_new)
                    {
                        if t - self.t <= shrunk {
                            aim = Some(Aim::Event {
                                t,
                                mask,
                                refined: false,
                            });
                            continue;
                        }
                    }
                }
                let h_min = self.settings.h_min;
                if shrunk < h_min && kind == StepKind::Natural {
                    let e = SolverError::StepTooSmall {
                        t: self.t,
                        h: shrunk,
                        h_min,
                    };
                    return Err(self.fail(h_at_start, e));
                }
                // A shortened step may legitimately be below h_min; the natural step that
                // follows it is held to the rule.
                self.h = shrunk.max(h_min);
                continue;
            }

            // A function that went across zero and back within the step: its first
            // crossing is located and the step aimed at it.
            // First a cheap filter on the end alone: moving away from zero, and near
            // enough to it that it could have come from the other side within the step.
            let mut near = 0u32;
            for k in 0..n_events {
                let (g, r) = (g_new[k], rates_new[k]);
                if g * r > 0.0 && g.abs() < r.abs() * h {
                    near |= 1 << k;
                }
            }
            near &= !crossed & !self.fired_here;
            if near != 0 && !matches!(kind, StepKind::ToEvent { .. }) {
                if let Some((t, mask)) = self.find_dip(sys, h, t1, near, &g_new, &rates_new) {
                    aim = Some(Aim::Event {
                        t,
                        mask,
                        refined: false,
                    });
                    continue;
                }
            }

            let mut fired = 0u32;
            let mut missed = 0u32;
            // Events to locate in this step: all that changed sign, except those that a
            // refined step was aimed at (they are at its end, whatever round-off says).
            let mut to_locate = if refined {
                crossed & !expected
            } else {
                crossed
            };
            // Functions that fired where this step began and end it on their old side:
            // round-off if they are located at either end (a step of a few ulps after
            // simultaneous events), a real return (a contact force that grazed zero and
            // came back) if inside the step.
            // Not after steps of a few ulps between simultaneous events, whose end signs
            // are round-off whatever the location says.
            let back = if n_events > 0 && h > 1e-6 * self.h {
                let signs = self.event_signs.unwrap_or(0);
                (sign_bits(&g_new[..n_events]) ^ signs) & self.fired_here & !expected
            } else {
                0
            };
            if back != 0
                && matches!(
                    self.locate_first(sys, h, t1, back, &g_new),
                    Located::Inside(..)
                )
            {
                to_locate |= back;
            }
            if to_locate != 0 {
                match self.locate_first(sys, h, t1, to_locate, &g_new) {
                    Located::AtStart(mask) => {
                        // Within round-off of the current point: it happens here, and
                        // the step is tried again from the new side.
                        if let Err(e) = self.fire(sys, mask, on_event) {
                            return Err(self.fail(h_at_start, e));
                        }
                        self.fired_here |= mask;
                        continue;
                    }
                    Located::Inside(t, mask) => {
                        aim = Some(Aim::Event {
                            t,
                            mask,
                            refined: ends_near,
                        });
                        continue;
                    }
                    Located::AtEnd(mask) => fired = mask,
                }
            }
            if refined {
                fired |= expected;
            } else {
                // Aimed at events it fell short of.
                missed = expected & !crossed;
            }

            // Accept.
            self.y_old = self.y;
            self.f_old = self.f;
            self.last_step = Some((self.t, h));
            self.t = t1;
            self.y = self.y_new;
            self.f = self.f_new;
            self.stats.steps += 1;
            self.switches_here = 0;
            if sys.observes() {
                self.show_step(sys, h, defer_after);
            }
            if kind == StepKind::Natural {
                self.h = self.controller.accepted(
                    h,
                    err,
                    &mut self.err_prev,
                    &mut self.ln_memo,
                    after_reject,
                );
            }
            after_reject = false;
            if fired != 0 && self.t > defer_after && self.t >= t_end {
                // Beyond the time served from a step taken ahead: reported when reached.
                self.deferred = fired;
            } else if fired != 0 {
                if let Err(e) = self.fire(sys, fired, on_event) {
                    return Err(self.fail(h_at_start, e));
                }
            }
            self.fired_here = fired;
            if missed != 0 {
                // The dense output of a step across a kink places the root only as well
                // as a polynomial fits the kink: this step ended just short of it. A
                // short step across it locates it to round-off.
                aim = self
                    .probe_length(sys, missed, &g_new)
                    .map(|h| Aim::Probe { h });
            }
            // Stopping at a switch (`stop_at_switch`): once the system switched here and
            // no probe is due (the next call then takes the steps this one would have),
            // and only up to the time served (past it, a step taken ahead, the switch
            // waits until the served time reaches it).
            if fired != 0
                && self.stop_at_switch
                && self.switches_here > 0
                && aim.is_none()
                && self.t <= defer_after
            {
                self.resume_short = Some(false);
                return Ok(());
            }
        }
        Ok(())
    }

    /// Leaves the integrator at its last accepted step with the step size it had then.
    fn fail(&mut self, h_at_start: f64, e: SolverError) -> SolverError {
        self.h = h_at_start;
        e
    }
}

/// Branch-free: x * 0 is 0 for finite x and NaN otherwise.
pub(super) fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    let mut partial = [0.0; 4];
    for (i, x) in v.iter().enumerate() {
        partial[i % 4] += x * 0.0;
    }
    partial.iter().sum::<f64>() == 0.0
}

#[inline(always)]
pub(super) fn sign_bits(g: &[f64]) -> u32 {
    g.iter().enumerate().fold(
        0,
        |bits, (k, v)| if *v > 0.0 { bits | (1 << k) } else { bits },
    )
}

pub(super) fn low_bits(n: usize) -> u32 {
    if n >= 32 {
        u32::MAX
    } else {
        (1u32 << n) - 1
    }
}
