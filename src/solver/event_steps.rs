//! The integrator's handling of events between its steps: locating the earliest sign
//! change on a step's dense output, the short probe step after a step that fell short,
//! and reporting.

use super::events::{locate, Event};
use super::integrator::{sign_bits, Integrator};
use super::{OdeSystem, SolverError, MAX_EVENTS, MAX_SWITCHES_PER_INSTANT};

/// Width of an event's time bracket, in units of the step it was found in; the floor
/// of a few ulps of t applies when that is finer than floating point can resolve.
const EVENT_WIDTH: f64 = 1e-12;

/// Where the earliest crossing of a step lies.
pub(super) enum Located {
    AtStart(u32),
    Inside(f64, u32),
    AtEnd(u32),
}

impl<const N: usize> Integrator<N> {
    /// Flips the remembered signs of the events in `mask`, lets the system switch its
    /// discrete state there, and reports them at the current point. After a switch the
    /// derivative and the other event functions are those of the new modes.
    pub(super) fn fire<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        mask: u32,
        on_event: &mut dyn FnMut(&Event, &[f64; N]),
    ) -> Result<(), SolverError> {
        let signs = self.event_signs.unwrap_or(0);
        let flipped = signs ^ mask;
        self.event_signs = Some(flipped);
        let mut events = [Event {
            time: self.t,
            index: 0,
            rising: false,
        }; MAX_EVENTS];
        let mut n = 0;
        for index in (0..MAX_EVENTS).filter(|k| mask & (1 << k) != 0) {
            events[n] = Event {
                time: self.t,
                index,
                rising: signs & (1 << index) == 0,
            };
            n += 1;
        }
        self.stats.events += n as u64;
        if let Some(redefined) = sys.switch(self.t, &self.y, &events[..n]) {
            self.switches_here += 1;
            self.last_switch_at = self.t;
            if self.switches_here > MAX_SWITCHES_PER_INSTANT {
                return Err(SolverError::SwitchChain {
                    t: self.t,
                    switches: self.switches_here,
                });
            }
            sys.rhs_apart(self.t, &self.y, &mut self.f);
            self.stats.rhs_evals += 1;
            self.f_valid = true;
            if redefined != 0 {
                let n_events = S::N_EVENTS;
                let mut g = [0.0; MAX_EVENTS];
                sys.events(self.t, &self.y, &mut g[..n_events]);
                // A function that just fired keeps the side it crossed to even when
                // redefined: it sits at round-off from zero.
                let reread = redefined & !mask;
                let fresh = sign_bits(&g[..n_events]);
                self.event_signs = Some((fresh & reread) | (flipped & !reread));
            }
            // The last step's continuous extension ends in the old modes' derivative.
            self.last_step = None;
        }
        for e in &events[..n] {
            on_event(e, &self.y);
        }
        Ok(())
    }

    /// Locates the earliest of the `crossed` events on the dense output of the step just
    /// tried (t -> t1), with the events whose brackets overlap it.
    pub(super) fn locate_first<S: OdeSystem<N>>(
        &self,
        sys: &S,
        h: f64,
        t1: f64,
        crossed: u32,
        g_end: &[f64; MAX_EVENTS],
    ) -> Located {
        let n_events = S::N_EVENTS;
        let signs = self.event_signs.unwrap_or(0);
        let step = self
            .step_data(self.t, h, &self.y, &self.f, &self.y_new, &self.f_new)
            .polynomial(sys.event_states());
        let width = (EVENT_WIDTH * h).max(4.0 * f64::EPSILON * self.t.abs().max(t1.abs()));
        let event_states = sys.event_states();
        let mut g_start = [0.0; MAX_EVENTS];
        sys.events(self.t, &self.y, &mut g_start[..n_events]);
        let mut g = [0.0; MAX_EVENTS];
        let mut brackets = [None; MAX_EVENTS];
        for index in (0..n_events).filter(|k| crossed & (1 << k) != 0) {
            let rising = signs & (1 << index) == 0;
            let event_at = |t: f64| {
                sys.events(t, &step.eval(t, event_states), &mut g[..n_events]);
                g[index]
            };
            brackets[index] = Some(locate(
                event_at,
                rising,
                self.t,
                g_start[index],
                t1,
                g_end[index],
                width,
            ));
        }
        let first = brackets
            .iter()
            .flatten()
            .map(|b| b.hi)
            .fold(f64::INFINITY, f64::min);
        let mut mask = 0u32;
        for (index, b) in brackets.iter().enumerate() {
            if let Some(b) = b {
                if b.lo <= first {
                    mask |= 1 << index;
                }
            }
        }
        if first - self.t <= width {
            Located::AtStart(mask)
        } else if t1 - first <= width {
            Located::AtEnd(mask)
        } else {
            Located::Inside(first, mask)
        }
    }

    /// The earliest function among `near` (same sign at both ends of the step just
    /// tried, ending near zero and moving away from it) that dips across zero and back
    /// inside it: the Hermite cubic of its values and rates at the ends is sampled, and a
    /// dip it shows is confirmed on the step's continuous extension. Returns the located
    /// first crossing and its mask.
    #[inline(never)]
    pub(super) fn find_dip<S: OdeSystem<N>>(
        &self,
        sys: &S,
        h: f64,
        t1: f64,
        near: u32,
        g_end: &[f64; MAX_EVENTS],
        rates_end: &[f64; MAX_EVENTS],
    ) -> Option<(f64, u32)> {
        let n_events = S::N_EVENTS;
        let mut g0 = [0.0; MAX_EVENTS];
        let mut r0 = [0.0; MAX_EVENTS];
        sys.events_and_rates(self.t, &self.y, &mut g0[..n_events], &mut r0[..n_events]);
        let step = self
            .step_data(self.t, h, &self.y, &self.f, &self.y_new, &self.f_new)
            .polynomial(sys.event_states());
        let mut g = [0.0; MAX_EVENTS];
        let mut best: Option<(f64, u32)> = None;
        for k in (0..n_events).filter(|&k| near & (1 << k) != 0) {
            // Heading towards zero at the start.
            if !(g0[k] * r0[k] < 0.0 && g0[k] * g_end[k] > 0.0) {
                continue;
            }
            let (m0, m1) = (r0[k] * h, rates_end[k] * h);
            let cubic = |s: f64| {
                let (s2, s3) = (s * s, s * s * s);
                (2.0 * s3 - 3.0 * s2 + 1.0) * g0[k]
                    + (s3 - 2.0 * s2 + s) * m0
                    + (-2.0 * s3 + 3.0 * s2) * g_end[k]
                    + (s3 - s2) * m1
            };
            let Some(s) = (1..16)
                .map(|j| j as f64 / 16.0)
                .filter(|&s| cubic(s) * g_end[k] < 0.0)
                .reduce(|a, b| {
                    if cubic(a).abs() >= cubic(b).abs() {
                        a
                    } else {
                        b
                    }
                })
            else {
                continue;
            };
            let t_dip = self.t + s * h;
            let mut event_at = |t: f64| {
                sys.events(t, &step.eval(t, sys.event_states()), &mut g[..n_events]);
                g[k]
            };
            let g_dip = event_at(t_dip);
            if g_dip * g_end[k] >= 0.0 {
                continue;
            }
            let width = (EVENT_WIDTH * h).max(4.0 * f64::EPSILON * self.t.abs().max(t1.abs()));
            let rising = g_dip > 0.0;
            let b = locate(event_at, rising, self.t, g0[k], t_dip, g_dip, width);
            if b.hi - self.t <= width {
                continue;
            }
            best = match best {
                Some((t, mask)) if t < b.lo => Some((t, mask)),
                Some((t, mask)) if b.hi >= t - width => Some((t.min(b.hi), mask | 1 << k)),
                _ => Some((b.hi, 1 << k)),
            };
        }
        best
    }

    /// A step length that should just cross the events `missed` (their values at the
    /// current point in `g_now`): twice the linear extrapolation to their zeros, from
    /// their slopes on the last step's dense output.
    pub(super) fn probe_length<S: OdeSystem<N>>(
        &self,
        sys: &S,
        missed: u32,
        g_now: &[f64; MAX_EVENTS],
    ) -> Option<f64> {
        let (_, h) = self.last_step?;
        let dt = 1e-3 * h;
        let mut g_before = [0.0; MAX_EVENTS];
        sys.events(
            self.t - dt,
            &self.dense(self.t - dt)?,
            &mut g_before[..S::N_EVENTS],
        );
        let floor = 4.0 * f64::EPSILON * self.t.abs();
        (0..S::N_EVENTS)
            .filter(|k| missed & (1 << k) != 0)
            .map(|k| {
                let slope = (g_now[k] - g_before[k]) / dt;
                -g_now[k] / slope
            })
            .filter(|rest| rest.is_finite() && *rest >= 0.0)
            .map(|rest| 2.0 * rest + floor)
            .reduce(f64::min)
    }
}
