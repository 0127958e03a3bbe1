//! Adaptive explicit Runge-Kutta 5(4) integrator (Dormand-Prince) with dense output,
//! location of events (sign changes of event functions), exact arrival at requested times
//! and a state that can be copied, saved to bytes and restored bit-exactly.
//!
//! CONTRACT (fixed; the model and the FMI layer are written against it):
//! - `OdeSystem<N>`: `rhs(t, y, dydt)`; `N_EVENTS` event functions `events(t, y, g)`
//!   whose sign changes the integrator locates; a step ends exactly at an event.
//! - `Settings { rtol, scale: [f64; N], h_max, h_min, max_steps_per_call }`: the error of
//!   state i is measured against `rtol * scale[i]` (see [`Settings`]).
//! - `Integrator<N>::new(settings, t0, y0)`, `advance_to(&sys, t_end, &mut on_event)`
//!   integrates exactly to `t_end` and keeps its natural step size for the next call;
//!   `serve_to` serves a call much shorter than the natural step from one step taken
//!   past it (`time()`, `state_at_time()` at the served time, `settle()`);
//!   `state()` / `set_state()` and `SolverState::{to_bytes, from_bytes}`.

mod ahead;
mod control;
mod dense;
mod event_steps;
mod events;
pub mod exponential;
mod inspect;
mod integrator;
mod rk_step;
mod state;
mod tableau;

pub use ahead::StepAhead;
pub use control::Controller;
pub use dense::DensePolynomial;
pub use events::Event;
pub use integrator::Integrator;
pub use state::{SolverState, Stats};

/// An ODE system, possibly hybrid: its right-hand side may depend on a discrete state
/// (modes) that changes only where an event function changes sign.
pub trait OdeSystem<const N: usize> {
    /// Number of event functions (at most `MAX_EVENTS`).
    const N_EVENTS: usize;
    /// The integrator calls `rhs` from one site in a loop over its stages rather than
    /// from one site per stage: for a system whose rhs is too large to inline six times
    /// (the same bits either way).
    const STAGES_IN_A_LOOP: bool = false;
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);
    /// `rhs` where the integrator needs it once in a while (its first step, after an
    /// event, at a call's start): a system may give an out-of-line copy, so that only the
    /// stages inline the right-hand side. The same values as `rhs`.
    #[inline(always)]
    fn rhs_apart(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.rhs(t, y, dydt)
    }
    /// Event functions; the integrator locates the times where one changes sign.
    fn events(&self, _t: f64, _y: &[f64; N], _g: &mut [f64]) {}
    /// The event functions and their time derivatives along the solution (`NaN` where
    /// unknown). With the rates, the integrator also finds a function that dips across
    /// zero and back within one step (a grazing contact), which the signs at the step's
    /// ends cannot show.
    fn events_and_rates(&self, t: f64, y: &[f64; N], g: &mut [f64], rates: &mut [f64]) {
        self.events(t, y, g);
        rates.fill(f64::NAN);
    }
    /// The event functions read only `y[..event_states()]`: locating an event computes
    /// only these components of the dense output (the others are passed as zero).
    fn event_states(&self) -> usize {
        N
    }
    /// Called once a step has ended exactly at the located `events` (all at time `t`,
    /// state `y`): the system may change its discrete state there. Returns `None` when
    /// nothing changed, else the mask of the event functions whose definition changed
    /// with it: the integrator then evaluates the derivative afresh (the
    /// first-same-as-last derivative belongs to the old modes) and reads the signs of
    /// those functions anew. The others keep their remembered signs: functions that
    /// just crossed sit at round-off from zero, where a fresh reading is noise.
    fn switch(&mut self, _t: f64, _y: &[f64; N], _events: &[Event]) -> Option<u32> {
        None
    }
    /// Whether the system watches the solution (`observe`): only then does the
    /// integrator build each accepted step's continuous extension for it.
    fn observes(&self) -> bool {
        false
    }
    /// The solution on [a, b] (a < b) within an accepted step, `end` the state at b and
    /// `state_at(t)` the step's continuous extension: each accepted step of a call is shown once, up to the call's
    /// end (a step taken past it, `serve_to`, is shown as the calls reach into it).
    fn observe(&mut self, _a: f64, _b: f64, _end: &[f64; N], _state_at: &dyn Fn(f64) -> [f64; N]) {}
}

/// Most discrete-state changes at one instant (a switch whose new mode is at once
/// inconsistent switches again); past it the integrator stops with an error.
pub const MAX_SWITCHES_PER_INSTANT: u32 = 8;

pub const MAX_EVENTS: usize = 16;

/// The checks at the start of every call of both methods: a finite end not before the
/// current time `t`, and at most `MAX_EVENTS` event functions.
#[inline(always)]
pub(crate) fn check_call(t: f64, t_end: f64, n_events: usize) -> Result<(), SolverError> {
    if !(t_end.is_finite() && t_end >= t) {
        return Err(SolverError::BadTime { t, t_end });
    }
    if n_events > MAX_EVENTS {
        return Err(SolverError::Settings {
            field: "N_EVENTS",
            message: format!("the system has {n_events} events, at most {MAX_EVENTS}"),
        });
    }
    Ok(())
}

/// How the integrator controls its error and how far it may go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings<const N: usize> {
    /// Relative tolerance: the local error of state i (RMS over the states) is kept
    /// below `rtol * scale[i]`.
    pub rtol: f64,
    /// The natural size of each state (> 0). Using a fixed scale rather than |y_i| keeps
    /// states that pass through zero (deflections, velocities) from demanding absurd
    /// accuracy, and makes the tolerance mean the same thing for every state.
    pub scale: [f64; N],
    /// Largest step (s); 0 means unlimited.
    pub h_max: f64,
    /// Smallest step the controller may choose (s); a rejection below it is an error.
    /// The last step before a requested time or an event may be shorter.
    pub h_min: f64,
    /// Most step attempts (accepted or rejected) in one `advance_to`; 0 means unlimited.
    pub max_steps_per_call: u64,
}

impl<const N: usize> Settings<N> {
    /// Checks every field, naming the first one that breaks its rule.
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad =
            |field: &'static str, message: String| Err(SolverError::Settings { field, message });
        if !(self.rtol > 0.0 && self.rtol <= 0.1) {
            return bad("rtol", format!("must be in (0, 0.1], got {}", self.rtol));
        }
        if let Some((i, s)) = self
            .scale
            .iter()
            .enumerate()
            .find(|(_, s)| !(s.is_finite() && **s > 0.0))
        {
            return bad(
                "scale",
                format!("scale[{i}] must be finite and > 0, got {s}"),
            );
        }
        if !(self.h_max.is_finite() && self.h_max >= 0.0) {
            return bad(
                "h_max",
                format!("must be finite and >= 0, got {}", self.h_max),
            );
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0) {
            return bad(
                "h_min",
                format!("must be finite and >= 0, got {}", self.h_min),
            );
        }
        if self.h_max > 0.0 && self.h_min > self.h_max {
            return bad(
                "h_min",
                format!("must not exceed h_max = {}, got {}", self.h_max, self.h_min),
            );
        }
        Ok(())
    }
}

/// Why the integrator could not go on. After any of these it stays at its last accepted
/// step (`t` in the variants that carry one).
#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// A setting breaks its rule.
    Settings {
        field: &'static str,
        message: String,
    },
    /// The requested end time is before the current time or not finite.
    BadTime { t: f64, t_end: f64 },
    /// An initial or restored state is unusable (non-finite, wrong size...).
    BadState(String),
    /// The error test would need a step below `h_min`.
    StepTooSmall { t: f64, h: f64, h_min: f64 },
    /// The right-hand side or the state became non-finite and shorter steps did not help.
    NonFinite { t: f64 },
    /// `max_steps_per_call` step attempts did not reach the requested time.
    TooManySteps { t: f64, steps: u64 },
    /// More than `MAX_SWITCHES_PER_INSTANT` changes of the discrete state at one time.
    SwitchChain { t: f64, switches: u32 },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolverError::Settings { field, message } => write!(f, "setting {field}: {message}"),
            SolverError::BadTime { t, t_end } => write!(
                f,
                "cannot advance from t = {t} s to t_end = {t_end} s (must be finite and >= t)"
            ),
            SolverError::BadState(m) => write!(f, "unusable state: {m}"),
            SolverError::StepTooSmall { t, h, h_min } => write!(
                f,
                "step size {h:e} s below the minimum {h_min:e} s at t = {t} s \
                 (tolerance cannot be met)"
            ),
            SolverError::NonFinite { t } => {
                write!(
                    f,
                    "the state or its derivative became non-finite after t = {t} s"
                )
            }
            SolverError::SwitchChain { t, switches } => write!(
                f,
                "{switches} changes of the contact modes at t = {t} s without progress \
                 (the modes switch back and forth; limit {MAX_SWITCHES_PER_INSTANT})"
            ),
            SolverError::TooManySteps { t, steps } => {
                write!(
                    f,
                    "{steps} step attempts in one call did not get past t = {t} s"
                )
            }
        }
    }
}

impl std::error::Error for SolverError {}
