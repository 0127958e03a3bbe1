//! The life of a run: setting up the experiment, initialization, steps, input
//! derivatives and termination. Each takes arguments already translated from the
//! interface's types; `function` names the export in messages.

use super::guard::refuse;
use super::instance::{Instance, Run};
use super::machine::{Interface, ModelState, Status};
use super::table::Category;
use super::table::{self, Kind};
use super::values;
use crate::model::Torques;
use crate::simulation::{ContactEvent, SimError};

/// currentCommunicationPoint must equal the FMU's time to this fraction of the larger of
/// |time| and h: a master that sums its step sizes drifts by round-off (about n ulps
/// after n steps), far below it, while any real mismatch is far above.
pub const TIME_TOLERANCE: f64 = 1e-9;

impl Run {
    /// `tolerance` (when defined) is the solver's relative tolerance; a later set of
    /// solver.rtol overrides it. The stop time is accepted but not enforced.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), String> {
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is not finite"));
        }
        if let Some(stop_time) = stop_time.filter(|stop| !(*stop >= start_time)) {
            return Err(format!(
                "stopTime = {stop_time} is before startTime {start_time}"
            ));
        }
        if let Some(tolerance) = tolerance {
            if !(tolerance > 0.0 && tolerance <= 0.1) {
                return Err(format!("tolerance = {tolerance}: it must be in (0, 0.1]"));
            }
            self.setup.options.rtol = tolerance;
        }
        self.start_time = start_time;
        self.last_successful_time = start_time;
        self.setup_changed();
        Ok(())
    }

    pub fn enter_initialization(&mut self) {
        self.state = ModelState::InitializationMode;
    }

    /// Builds the simulation (parameters validated, initial state); a parameter that
    /// breaks a rule is reported with its name and the rule, and the run goes to `error`.
    /// Co-Simulation goes on to stepComplete, Model Exchange to eventMode with the initial
    /// state as the importer's (docs/fmi.md, "Model Exchange").
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        self.exit_initialization_into(false)
    }

    /// `exit_initialization`; with `event_mode`, Co-Simulation starts in eventMode (FMI
    /// 3.0 with event mode used).
    pub fn exit_initialization_into(&mut self, event_mode: bool) -> Result<(), String> {
        let rates = self.rates;
        let result = self.simulation().and_then(|simulation| {
            simulation
                .set_torque_rates(rates)
                .map_err(|e| e.to_string())
        });
        self.simulation_changed();
        match result {
            Ok(()) => {
                self.last_successful_time = self.start_time;
                self.state = match self.interface {
                    Interface::CoSimulation if event_mode => ModelState::EventMode,
                    Interface::CoSimulation => ModelState::StepComplete,
                    Interface::ModelExchange => {
                        self.start_model_exchange();
                        ModelState::EventMode
                    }
                };
                Ok(())
            }
            Err(message) => {
                self.state = ModelState::Error;
                Err(message)
            }
        }
    }

    /// The warnings of the parameters the simulation was built with (none before).
    pub fn initialization_warnings(&self) -> Vec<String> {
        self.simulation
            .as_ref()
            .map(|s| s.params().warnings())
            .unwrap_or_default()
    }

    pub fn terminate(&mut self) {
        self.state = ModelState::Terminated;
    }

    /// First-order derivatives of the torque inputs: the torques ramp linearly within
    /// the next step (given before initialization: within the first step).
    pub fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        derivatives: &[f64],
    ) -> Result<(), String> {
        let mut rates = self.rates;
        for ((&vr, &order), &rate) in vrs.iter().zip(orders).zip(derivatives) {
            let input = match table::lookup(vr).map(|v| (v, v.kind)) {
                Some((_, Kind::RealInput(input))) => input,
                Some((v, _)) => {
                    return Err(format!("{} (value reference {vr}) is no input", v.name))
                }
                None => return Err(format!("unknown value reference {vr}")),
            };
            if order != 1 {
                return Err(format!("order {order}: only first derivatives are taken"));
            }
            if !rate.is_finite() {
                return Err(format!("derivative {rate} is not finite"));
            }
            values::set_input(&mut rates, input, rate);
        }
        if let (Some(simulation), true) = (self.simulation.as_mut(), self.state.is_initialized()) {
            simulation
                .set_torque_rates(rates)
                .map_err(|e| e.to_string())?;
            self.simulation_changed();
        }
        self.rates = rates;
        Ok(())
    }
}

/// What one stretch of a communication step did (`Instance::advance`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stretch {
    pub status: Status,
    /// A contact changed within the stretch (at its end when it stopped at the change).
    pub changed: bool,
}

impl Instance {
    /// A communication step from `t` (the FMU's time, to `TIME_TOLERANCE`) to `t + h`.
    /// A solver failure discards the step: `stepFailed`, the last accepted time kept.
    pub fn do_step(&mut self, function: &str, t: f64, h: f64) -> Status {
        match self.check_step(function, t, h) {
            Ok(()) => self.advance(function, t + h, false).status,
            Err(status) => status,
        }
    }

    /// The checks of a communication step from `t` over `h` (answered `Error`, nothing
    /// changed, when one fails).
    pub fn check_step(&mut self, function: &str, t: f64, h: f64) -> Result<(), Status> {
        if !(h > 0.0 && h.is_finite()) {
            let message = format!("communicationStepSize = {h}: it must be positive");
            return Err(refuse(self, function, &message));
        }
        if !(t + h).is_finite() {
            let message = format!(
                "currentCommunicationPoint + communicationStepSize = {t} + {h} is not finite"
            );
            return Err(refuse(self, function, &message));
        }
        let Some(now) = self.run.simulation.as_ref().map(|s| s.time()) else {
            return Err(refuse(self, function, "no simulation (not initialized)"));
        };
        if !((t - now).abs() <= TIME_TOLERANCE * now.abs().max(h)) {
            let message =
                format!("currentCommunicationPoint = {t} does not match the FMU's time {now}");
            return Err(refuse(self, function, &message));
        }
        self.host
            .trace(format_args!("{function}(t = {t}, h = {h})"));
        Ok(())
    }

    /// Integrates from the FMU's time to `t_end` (checked by `check_step`), or with
    /// `stop_at_change` to the first contact change before it (FMI 3.0's early return:
    /// `last_successful_time` is then the switching instant).
    pub fn advance(&mut self, function: &str, t_end: f64, stop_at_change: bool) -> Stretch {
        let run = &mut self.run;
        let Some(simulation) = run.simulation.as_mut() else {
            let status = refuse(self, function, "no simulation (not initialized)");
            return Stretch {
                status,
                changed: false,
            };
        };
        let (t, now) = (simulation.time(), simulation.time());
        // t matches the FMU's time only to the tolerance, so at large times t + h can
        // fall short of it (h below the resolution of t): the step then ends where the
        // FMU already is.
        let result = simulation.advance(t_end.max(now), stop_at_change);
        let reached = simulation.time();
        run.simulation_changed();
        // The input derivatives hold for this step only (an early return goes on with
        // them to its end).
        if !(result.is_ok() && reached < t_end.max(now)) {
            run.rates = Torques::ZERO;
        }
        let (status, changed) = match result {
            Ok(events) => {
                run.last_successful_time = reached;
                for event in &events {
                    self.log_event(event);
                }
                (Status::Ok, !events.is_empty())
            }
            Err(SimError::Solver { last_time, message }) => {
                run.last_successful_time = last_time;
                run.terminated = true;
                run.state = ModelState::StepFailed;
                let message = format!(
                    "{function}: step from {t} s to {t_end} s discarded at {last_time} s: {message}"
                );
                self.host
                    .log(Status::Discard, Category::StatusWarning, &message);
                (Status::Discard, false)
            }
            Err(other) => {
                run.state = ModelState::Error;
                (refuse(self, function, &other.to_string()), false)
            }
        };
        Stretch { status, changed }
    }

    /// The integrator's step attempts so far (accepted and rejected), and the most one
    /// communication step may take (`solver.maxSteps`, 0: no limit). FMI 3.0's fmi3DoStep
    /// holds the limit over all the stretches of one step (docs/fmi.md, "Stepping").
    pub fn step_attempts(&self) -> (u64, u64) {
        let attempts = self.run.simulation.as_ref().map_or(0, |s| {
            let stats = s.stats();
            stats.steps + stats.rejected
        });
        (attempts, self.run.setup.options.max_steps_per_call)
    }

    /// Discards the rest of a communication step from `t` to `t_end` whose stretches used
    /// up `solver.maxSteps`, as a solver failure at the time reached (docs/fmi.md,
    /// "Stepping").
    pub fn discard_over_budget(&mut self, function: &str, t: f64, t_end: f64) -> Status {
        let run = &mut self.run;
        let reached = run.last_successful_time;
        run.terminated = true;
        run.state = ModelState::StepFailed;
        run.rates = Torques::ZERO;
        let steps = run.setup.options.max_steps_per_call;
        let message = format!(
            "{function}: step from {t} s to {t_end} s discarded at {reached} s: more than \
             {steps} integrator steps (solver.maxSteps) over its stretches"
        );
        self.host
            .log(Status::Discard, Category::StatusWarning, &message);
        Status::Discard
    }

    pub(super) fn log_event(&self, event: &ContactEvent) {
        let helix = if event.helix == 0 { "left" } else { "right" };
        let (from, to) = (event.from.contact(), event.to.contact());
        let what = if to == 0 && from != 0 {
            "contact loss"
        } else if from == 0 && to != 0 {
            "impact"
        } else {
            "contact change"
        };
        let message = format!(
            "t = {} s: {what} on the {helix} helix ({} -> {})",
            event.time, event.from, event.to
        );
        self.host.log(Status::Ok, Category::Events, &message);
    }
}
