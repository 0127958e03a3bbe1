//! A model with its integrator, its torque inputs and its contact modes: the one object
//! the FMU, the examples and the tests advance in time. No FMI here.

use crate::model::{
    ContactModes, GearModel, GearSystem, Geometry, ModeChange, Outputs, Params, TorqueRamp,
    Torques, N_STATES,
};
use crate::solver::{DensePolynomial, Integrator, Settings, SolverState};

mod continuation;
mod options;
mod saved;

pub use options::{SimError, SolverOptions};
/// Counters of the integrator since the start.
pub use crate::solver::Stats;

/// A change of contact mode of one helix at a located switch (docs/model.md section 3).
pub type ContactEvent = ModeChange;

#[derive(Clone, Debug)]
pub struct Simulation {
    model: GearModel,
    integrator: Integrator<N_STATES>,
    inputs: TorqueRamp,
    /// The contact modes at the integrator's time (the model's discrete state).
    modes: ContactModes,
    /// Fingerprint of the parameters, stored in saved states.
    params_hash: u64,
    /// A communication step shorter than the solver's natural step is served from the
    /// continuous extension of one natural step taken past it, so that many short calls
    /// cost what one long call costs; the integrator is then ahead of `time()`.
    lookahead: Option<Lookahead>,
}

/// The integrator has stepped past the simulation's time: the state at that time comes
/// from the last step's continuous extension, in the modes of that step, and the contact
/// changes it located beyond that time are reported when the simulation reaches them.
#[derive(Clone, Debug)]
struct Lookahead {
    time: f64,
    step: DensePolynomial<N_STATES>,
    /// The modes within the step (those before any switch at its end).
    modes: ContactModes,
    pending: Vec<ContactEvent>,
}

/// The smallest step the controller may take, in units of 1 / w_n: a step this short
/// means the tolerance cannot be met.
const H_MIN_PER_NATURAL_TIME: f64 = 1e-9;

impl Simulation {
    /// Validates `params` and `options`, builds the model and its initial state
    /// (docs/model.md section 5) at t = `t_start` under the start torques.
    pub fn new(
        params: Params,
        options: SolverOptions,
        torques: Torques,
        t_start: f64,
    ) -> Result<Self, SimError> {
        options.validate()?;
        check_torques(torques, TORQUE_NAMES)?;
        if !t_start.is_finite() {
            return Err(SimError::Input {
                input: "startTime",
                message: format!("must be finite, got {t_start}"),
            });
        }
        let params_hash = fingerprint(&params);
        let model = GearModel::new(params).map_err(SimError::Param)?;
        let y0 = model.initial_state(torques).map_err(SimError::Initial)?;
        let settings = Settings {
            rtol: options.rtol,
            scale: model.error_scales(torques),
            h_max: options.h_max,
            h_min: H_MIN_PER_NATURAL_TIME / model.geometry().w_n,
            max_steps_per_call: options.max_steps_per_call,
        };
        let modes = model.modes_of(t_start, &y0);
        let start = model.outputs_in(modes, t_start, &y0, torques);
        if let Some((name, v)) = start.first_non_finite() {
            return Err(SimError::Initial(format!(
                "the parameters give {name} = {v} at the start: they are out of any physical range"
            )));
        }
        let integrator =
            Integrator::new(settings, t_start, y0).map_err(|e| SimError::Initial(e.to_string()))?;
        let inputs = TorqueRamp {
            t0: t_start,
            ..TorqueRamp::constant(torques)
        };
        Ok(Simulation {
            model,
            integrator,
            inputs,
            modes,
            params_hash,
            lookahead: None,
        })
    }

    pub fn time(&self) -> f64 {
        match &self.lookahead {
            Some(ahead) => ahead.time,
            None => self.integrator.time(),
        }
    }

    /// The contact modes now: within a step taken ahead, those of that step.
    pub fn modes(&self) -> ContactModes {
        match &self.lookahead {
            Some(ahead) if ahead.time < self.integrator.time() => ahead.modes,
            _ => self.modes,
        }
    }

    /// Brings the integrator back to `time()` (from the continuous extension) before the
    /// inputs change: what it computed past that time assumed the old inputs.
    fn settle_lookahead(&mut self) {
        let modes = self.modes();
        let Some(ahead) = self.lookahead.take() else {
            return;
        };
        let previous = self.integrator.state();
        let state = SolverState {
            t: ahead.time,
            y: ahead.step.eval(ahead.time, N_STATES),
            dydt: None,
            event_signs: None,
            events_here: 0,
            ..previous
        };
        // A state built from finite accepted data is always usable.
        let _ = self.integrator.set_state(&state);
        self.modes = modes;
    }

    pub fn params(&self) -> &Params {
        self.model.params()
    }

    pub fn geometry(&self) -> &Geometry {
        self.model.geometry()
    }

    pub fn model(&self) -> &GearModel {
        &self.model
    }

    /// Sets the torques from now on and clears any ramp rates (non-finite: `Input` error,
    /// nothing changes).
    pub fn set_torques(&mut self, torques: Torques) -> Result<(), SimError> {
        check_torques(torques, TORQUE_NAMES)?;
        // Masters set every input before every step, mostly to the value it already has:
        // the system is then unchanged and the integrator's last derivative stays valid,
        // which spares one rhs evaluation per call at short communication steps.
        if self.inputs.rate == Torques::ZERO && self.inputs.start == torques {
            return Ok(());
        }
        self.settle_lookahead();
        self.inputs = TorqueRamp {
            t0: self.time(),
            ..TorqueRamp::constant(torques)
        };
        self.integrator.system_changed();
        Ok(())
    }

    /// First derivatives of the torques (N m/s), applied from the current time until the
    /// end of the next `advance_to`: the torques ramp linearly within that step and end
    /// at their ramped values, after which the rates are cleared.
    pub fn set_torque_rates(&mut self, rates: Torques) -> Result<(), SimError> {
        check_torques(rates, RATE_NAMES)?;
        if rates == Torques::ZERO && self.inputs.rate == Torques::ZERO {
            return Ok(());
        }
        self.settle_lookahead();
        let t = self.time();
        self.inputs = TorqueRamp {
            t0: t,
            start: self.inputs.at(t),
            rate: rates,
        };
        self.integrator.system_changed();
        Ok(())
    }

    /// The torques now.
    pub fn torques(&self) -> Torques {
        self.inputs.at(self.time())
    }

    /// Integrates exactly to `t_end` (>= time()). Returns the contact changes located on
    /// the way. On failure the simulation stays at its last accepted state
    /// (`SimError::Solver`), in the modes it had there.
    pub fn advance_to(&mut self, t_end: f64) -> Result<Vec<ContactEvent>, SimError> {
        if !(t_end.is_finite() && t_end >= self.time()) {
            return Err(SimError::Input {
                input: "t_end",
                message: format!(
                    "must be finite and >= the current time {}, got {t_end}",
                    self.time()
                ),
            });
        }
        let call = t_end - self.time();
        let mut events = Vec::new();
        if let Some(ahead) = &mut self.lookahead {
            let reached = t_end.min(self.integrator.time());
            ahead.pending.retain(|e| {
                let due = e.time <= reached;
                if due {
                    events.push(*e);
                }
                !due
            });
            if t_end <= self.integrator.time() {
                ahead.time = t_end;
                return Ok(events);
            }
            // Past the step taken ahead: its end is an ordinary accepted state.
            self.lookahead = None;
        }
        let ramped = self.inputs.rate != Torques::ZERO;
        let natural = self.integrator.step_size();
        // Only calls well below the natural step are served ahead: for calls about as long
        // as a step, stepping exactly to each end costs less than a step ahead per call.
        let short =
            natural > 0.0 && call < 0.5 * natural && t_end - self.integrator.time() < natural;
        if short && !ramped && self.step_ahead(t_end, natural, &mut events) {
            return Ok(events);
        }
        let mut sys = GearSystem::with_modes(&self.model, self.inputs, self.modes);
        let result = self.integrator.advance_to(&mut sys, t_end, &mut |_, _| {});
        self.modes = sys.modes;
        events.extend(sys.changes);
        result.map_err(|e| SimError::Solver {
            last_time: self.integrator.time(),
            message: e.to_string(),
        })?;
        if ramped {
            self.inputs = TorqueRamp {
                t0: t_end,
                ..TorqueRamp::constant(self.inputs.at(t_end))
            };
            self.integrator.system_changed();
        }
        Ok(events)
    }

    /// Serves a short call to `t_end` from one natural step taken past it; false (and
    /// nothing changed but the step size learned) when that step does not cover `t_end`.
    fn step_ahead(&mut self, t_end: f64, natural: f64, events: &mut Vec<ContactEvent>) -> bool {
        let before = self.integrator.clone();
        let target = self.integrator.time() + natural;
        let mut sys = GearSystem::with_modes(&self.model, self.inputs, self.modes);
        let stepped = self.integrator.advance_to(&mut sys, target, &mut |_, _| {});
        match (stepped, self.integrator.dense_polynomial()) {
            (Ok(()), Some(step)) if step.span().0 <= t_end && t_end <= target => {
                // The modes within the last step: the switches at its end undone.
                let mut inside = sys.modes;
                for change in sys.changes.iter().rev() {
                    if change.time > step.span().0 {
                        inside[change.helix] = change.from;
                    }
                }
                let (due, pending): (Vec<_>, Vec<_>) =
                    sys.changes.into_iter().partition(|e| e.time <= t_end);
                events.extend(due);
                self.modes = sys.modes;
                self.lookahead = Some(Lookahead {
                    time: t_end,
                    step,
                    modes: inside,
                    pending,
                });
                true
            }
            // A rejected attempt split the step, or it failed: integrate exactly from
            // where the call began, with the step size the attempt learned.
            _ => {
                let learned = self.integrator.step_size();
                self.integrator = before;
                self.integrator.propose_step(learned);
                false
            }
        }
    }

    /// All outputs of docs/model.md section 7 at the current time.
    pub fn outputs(&self) -> Outputs {
        self.model
            .outputs_in(self.modes(), self.time(), &self.state(), self.torques())
    }

    /// The 24 states now (coordinates then velocities, SI).
    pub fn state(&self) -> [f64; N_STATES] {
        match &self.lookahead {
            Some(ahead) => ahead.step.eval(ahead.time, N_STATES),
            None => *self.integrator.y(),
        }
    }

    pub fn stats(&self) -> Stats {
        self.integrator.stats()
    }

    /// The integrator's natural step for the next call (s).
    pub fn step_size(&self) -> f64 {
        self.integrator.step_size()
    }
}

/// Input names of the motor and load torques, and of their rates.
const TORQUE_NAMES: [&str; 2] = ["motorTorque", "loadTorque"];
const RATE_NAMES: [&str; 2] = ["motorTorque rate", "loadTorque rate"];

fn check_torques(t: Torques, names: [&'static str; 2]) -> Result<(), SimError> {
    for (input, v) in names.into_iter().zip([t.motor, t.load]) {
        if !v.is_finite() {
            return Err(SimError::Input {
                input,
                message: format!("must be finite, got {v}"),
            });
        }
    }
    Ok(())
}

/// FNV-1a of the parameters' exact text form (Rust prints f64 so that it reads back
/// bit-exactly), so that a state is not restored into another model.
fn fingerprint(params: &Params) -> u64 {
    format!("{params:?}")
        .bytes()
        .fold(0xcbf29ce484222325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
        })
}
