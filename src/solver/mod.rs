//! Adaptive explicit Runge-Kutta 5(4) integrator (Dormand-Prince) with dense output,
//! location of events (sign changes of event functions), exact arrival at requested times
//! and a state that can be copied, saved to bytes and restored bit-exactly.
//!
//! CONTRACT (fixed; the model and the FMI layer are written against it):
//! - `OdeSystem<N>`: `rhs(t, y, dydt)`; `N_EVENTS` event functions `events(t, y, g)`
//!   whose sign changes the integrator locates; a step ends exactly at an event.
//! - `Settings { rtol, atol: [f64; N], h_max, h_min, max_steps }`: the error of state i
//!   is measured against `atol[i] + rtol * |y_i| * rel[i]` ... see `Settings` docs.
//! - `Integrator<N>::new(settings, t0, y0)`, `advance_to(&sys, t_end, &mut on_event)`
//!   integrates exactly to `t_end` and keeps its natural step size for the next call;
//!   `state()` / `set_state()` and `SolverState::{to_bytes, from_bytes}`.

pub trait OdeSystem<const N: usize> {
    /// Number of event functions (at most `MAX_EVENTS`).
    const N_EVENTS: usize;
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);
    /// Event functions; the integrator locates the times where one changes sign.
    fn events(&self, _t: f64, _y: &[f64; N], _g: &mut [f64]) {}
}

pub const MAX_EVENTS: usize = 8;
