//! The integrator's construction, and what it tells about itself and lets be set: its
//! settings, time, state and counters, its saved state, and the continuous extension of
//! its last step.

use super::control::Controller;
use super::dense::{DensePolynomial, StepData};
use super::integrator::Integrator;
use super::state::{SolverState, Stats};
use super::{OdeSystem, Settings, SolverError};

impl<const N: usize> Integrator<N> {
    /// An integrator at (t0, y0); the first step size is chosen at the first advance.
    pub fn new(settings: Settings<N>, t0: f64, y0: [f64; N]) -> Result<Self, SolverError> {
        settings.validate()?;
        let state = SolverState {
            t: t0,
            y: y0,
            dydt: None,
            h: 0.0,
            err_prev: 1e-4,
            event_signs: None,
            events_here: 0,
            stats: Stats::default(),
        };
        state.check().map_err(SolverError::BadState)?;
        let mut inv_tol = [0.0; N];
        for (inv, s) in inv_tol.iter_mut().zip(settings.scale.iter()) {
            *inv = 1.0 / (settings.rtol * s);
        }
        Ok(Integrator {
            settings,
            controller: Controller::default(),
            inv_tol,
            t: t0,
            y: y0,
            f: [0.0; N],
            f_valid: false,
            h: 0.0,
            err_prev: state.err_prev,
            ln_memo: (u64::MAX, 0.0),
            event_signs: None,
            fired_here: 0,
            switches_here: 0,
            stats: Stats::default(),
            k: [[0.0; N]; 5],
            y_new: [0.0; N],
            f_new: [0.0; N],
            last_step: None,
            y_old: [0.0; N],
            f_old: [0.0; N],
            ahead: None,
            deferred: 0,
            stop_at_switch: false,
            resume_short: None,
            last_switch_at: f64::NAN,
        })
    }

    /// Replaces the step-size controller's gains (for tuning studies).
    pub fn with_controller(mut self, controller: Controller) -> Self {
        self.controller = controller;
        self
    }

    pub fn settings(&self) -> &Settings<N> {
        &self.settings
    }
    /// The state at the end of the last accepted step: at `time()` unless a step was
    /// taken ahead of it (`serve_to`; `state_at_time()` answers at `time()` always).
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// The step size the next attempt will start from (0 before the first step).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Takes `h` as the next natural step when it is a usable one (finite, > 0): what an
    /// attempt that was undone had learned about the step size.
    pub fn propose_step(&mut self, h: f64) {
        if h.is_finite() && h > 0.0 {
            self.h = h;
        }
    }

    /// To be called when the system's right-hand side changed (new inputs): a step taken
    /// ahead is settled (it assumed the old system) and the stored derivative is
    /// evaluated again at the next advance.
    pub fn system_changed(&mut self) {
        self.settle();
        self.f_valid = false;
        self.resume_short = None;
    }

    /// The integrator's own state (at the end of a step taken ahead, whose served part
    /// is `step_ahead_state()`).
    pub fn state(&self) -> SolverState<N> {
        SolverState {
            t: self.t,
            y: self.y,
            dydt: if self.f_valid { Some(self.f) } else { None },
            h: self.h,
            err_prev: self.err_prev,
            event_signs: self.event_signs,
            events_here: self.fired_here,
            stats: self.stats,
        }
    }

    /// Continues from `state` (refused, and nothing changes, if it is unusable).
    pub fn set_state(&mut self, state: &SolverState<N>) -> Result<(), SolverError> {
        state.check().map_err(SolverError::BadState)?;
        self.t = state.t;
        self.y = state.y;
        self.h = state.h;
        self.err_prev = state.err_prev;
        self.event_signs = state.event_signs;
        self.fired_here = state.events_here;
        self.switches_here = 0;
        self.stats = state.stats;
        self.f_valid = state.dydt.is_some();
        self.f = state.dydt.unwrap_or([0.0; N]);
        self.last_step = None;
        self.ahead = None;
        self.deferred = 0;
        Ok(())
    }

    /// The state at `t` within the last accepted step, from the continuous extension;
    /// `None` outside it or when there is no such step (after `set_state`, or after a
    /// step ahead was undone).
    pub fn dense(&self, t: f64) -> Option<[f64; N]> {
        let (t0, h) = self.last_step?;
        if !(t >= t0 && t <= self.t) {
            return None;
        }
        Some(
            self.step_data(t0, h, &self.y_old, &self.f_old, &self.y, &self.f)
                .eval(t),
        )
    }

    /// The continuous extension of the last accepted step, all components (`None` when
    /// there is no such step, after `set_state`).
    pub fn dense_polynomial(&self) -> Option<DensePolynomial<N>> {
        let (t0, h) = self.last_step?;
        Some(
            self.step_data(t0, h, &self.y_old, &self.f_old, &self.y, &self.f)
                .polynomial(N),
        )
    }

    /// Shows the step just accepted (length `h`) to the system's `observe`, up to the
    /// time served `defer_after` of a step taken ahead.
    pub(super) fn show_step<S: OdeSystem<N>>(&self, sys: &mut S, h: f64, defer_after: f64) {
        let t0 = self.last_step.map_or(self.t - h, |(t0, _)| t0);
        let end = self.t.min(defer_after);
        if end > t0 {
            let step = self.step_data(t0, h, &self.y_old, &self.f_old, &self.y, &self.f);
            let y_end = if end == self.t {
                self.y
            } else {
                step.eval(end)
            };
            sys.observe(t0, end, &y_end, &|t| step.eval(t));
        }
    }

    pub(super) fn step_data<'a>(
        &'a self,
        t0: f64,
        h: f64,
        y0: &'a [f64; N],
        f0: &'a [f64; N],
        y1: &'a [f64; N],
        f1: &'a [f64; N],
    ) -> StepData<'a, N> {
        StepData {
            t0,
            h,
            y0,
            y1,
            f0,
            f1,
            stages: [&self.k[1], &self.k[2], &self.k[3], &self.k[4]],
        }
    }
}
