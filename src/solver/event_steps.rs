//! The integrator's handling of events between its steps: locating the earliest sign
//! change on a step's dense output, the short probe step after a step that fell short,
//! and reporting.

use super::events::{locate, Event};
use super::integrator::Integrator;
use super::{OdeSystem, MAX_EVENTS};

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
    /// Flips the remembered signs of the events in `mask` and reports them at the
    /// current point.
    pub(super) fn fire(&mut self, mask: u32, on_event: &mut impl FnMut(&Event, &[f64; N])) {
        let signs = self.event_signs.unwrap_or(0);
        self.event_signs = Some(signs ^ mask);
        for index in (0..MAX_EVENTS).filter(|k| mask & (1 << k) != 0) {
            let rising = signs & (1 << index) == 0;
            self.stats.events += 1;
            on_event(
                &Event {
                    time: self.t,
                    index,
                    rising,
                },
                &self.y,
            );
        }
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
            .polynomial(S::EVENT_STATES);
        let width = (EVENT_WIDTH * h).max(4.0 * f64::EPSILON * self.t.abs().max(t1.abs()));
        let mut g_start = [0.0; MAX_EVENTS];
        sys.events(self.t, &self.y, &mut g_start[..n_events]);
        let mut g = [0.0; MAX_EVENTS];
        let mut brackets = [None; MAX_EVENTS];
        for index in (0..n_events).filter(|k| crossed & (1 << k) != 0) {
            let rising = signs & (1 << index) == 0;
            let event_at = |t: f64| {
                sys.events(t, &step.eval(t, S::EVENT_STATES), &mut g[..n_events]);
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
