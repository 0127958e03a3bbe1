//! A model with its integrator, its torque inputs and its contact modes: the one object
//! the FMU, the examples and the tests advance in time. No FMI here.

use crate::model::mesh::N_SWITCHES;
use crate::model::WITH_SPUR_LINES;
use crate::model::{
    ContactModes, GearModel, GearSystem, Geometry, MeshWork, ModeChange, Outputs, Params,
    SpurLines, TorqueRamp, Torques, N_STATES,
};
use crate::solver::{Integrator, Settings};
use stepper::Stepper;

mod continuation;
mod from_state;
mod options;
mod saved;
mod stepper;

/// Counters of the integrator since the start.
pub use crate::solver::Stats;
pub use options::{SimError, SolverMethod, SolverOptions};

/// A change of contact mode of one helix at a located switch (docs/model.md section 3).
pub type ContactEvent = ModeChange;

#[derive(Clone, Debug)]
pub struct Simulation {
    model: GearModel,
    /// `dopri5` or the exponential method (`SolverOptions::method`).
    integrator: Stepper,
    inputs: TorqueRamp,
    /// The contact modes at `time()` (the model's discrete state). A communication step
    /// much shorter than the solver's natural step is served from one step taken past it
    /// (`Integrator::serve_to`), which fires the switches at that step's end, and so
    /// changes these modes, only once `time()` reaches them.
    modes: ContactModes,
    /// The friction's spur lines at `time()` (docs/model.md section 12), held as the modes.
    spur: [SpurLines; 2],
    /// The friction loss and the motor's work over the last call (`advance`), when the
    /// friction is on: the efficiency over the last communication step.
    last_work: Option<MeshWork>,
    /// Fingerprint of the parameters, stored in saved states.
    params_hash: u64,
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
        let model = GearModel::loaded(params, Some(torques.motor)).map_err(SimError::Param)?;
        let y0 = model.initial_state(torques).map_err(SimError::Initial)?;
        let settings = Settings {
            rtol: options.rtol,
            scale: model.error_scales(torques),
            h_max: options.h_max,
            h_min: H_MIN_PER_NATURAL_TIME / model.geometry().w_n,
            max_steps_per_call: options.max_steps_per_call,
        };
        let modes = model.modes_of(t_start, &y0);
        let spur = model.spur_lines_of(t_start, &y0);
        let start = model.outputs_held(modes, spur, t_start, &y0, torques);
        if let Some((name, v)) = start.first_non_finite() {
            return Err(SimError::Initial(format!(
                "the parameters give {name} = {v} at the start: they are out of any physical range"
            )));
        }
        let inputs = TorqueRamp {
            t0: t_start,
            ..TorqueRamp::constant(torques)
        };
        let integrator =
            Stepper::new(options.method, &model, settings, t_start, y0, modes, inputs)?;
        Ok(Simulation {
            model,
            integrator,
            inputs,
            modes,
            spur,
            last_work: None,
            params_hash,
        })
    }

    /// The time reached (while the integrator is ahead, the time served).
    pub fn time(&self) -> f64 {
        self.integrator.time()
    }

    /// The contact modes now.
    pub fn modes(&self) -> ContactModes {
        self.modes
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
        // A step taken ahead assumed the old inputs: the integrator goes back to `time()`.
        self.integrator.system_changed();
        self.inputs = TorqueRamp {
            t0: self.time(),
            ..TorqueRamp::constant(torques)
        };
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
        self.integrator.system_changed();
        let t = self.time();
        self.inputs = TorqueRamp {
            t0: t,
            start: self.inputs.at(t),
            rate: rates,
        };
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
        self.advance(t_end, false)
    }

    /// As `advance_to`, but with `stop_at_change` the call ends early at the first
    /// contact change, after every change at that instant (`time()` is then the
    /// switching instant, before `t_end`). The trajectory is the one `advance_to` takes:
    /// its step there ends at the switch anyway (docs/fmi.md, "FMI 3.0").
    pub fn advance(
        &mut self,
        t_end: f64,
        stop_at_change: bool,
    ) -> Result<Vec<ContactEvent>, SimError> {
        if !(t_end.is_finite() && t_end >= self.time()) {
            return Err(SimError::Input {
                input: "t_end",
                message: format!(
                    "must be finite and >= the current time {}, got {t_end}",
                    self.time()
                ),
            });
        }
        let ramped = self.inputs.rate != Torques::ZERO;
        let start = self.time();
        let (result, events) = match &mut self.integrator {
            Stepper::Dopri5(integrator) => {
                let (result, sys) = advance_dopri5(
                    integrator,
                    &self.model,
                    (self.inputs, self.modes, self.spur),
                    ramped,
                    t_end,
                    stop_at_change,
                );
                self.modes = sys.modes();
                self.spur = sys.spur();
                if t_end > start {
                    self.last_work = sys.work;
                }
                (result, sys.changes)
            }
            Stepper::Exponential(method) => {
                let mut sys = self.model.mesh_inputs(self.modes, self.inputs);
                method.set_stop_at_switch(stop_at_change);
                let result = method.advance_to(&mut sys, t_end);
                method.set_stop_at_switch(false);
                self.modes = sys.modes();
                (result, sys.changes)
            }
        };
        result.map_err(|e| SimError::Solver {
            last_time: self.integrator.time(),
            message: e.to_string(),
        })?;
        // Stopped early: the ramp goes on to `t_end` in the next call.
        if ramped && self.time() == t_end {
            self.inputs = TorqueRamp {
                t0: t_end,
                ..TorqueRamp::constant(self.inputs.at(t_end))
            };
            self.integrator.system_changed();
        }
        Ok(events)
    }

    /// All outputs of docs/model.md section 7 at the current time.
    pub fn outputs(&self) -> Outputs {
        let mut out = self.model.outputs_held(
            self.modes,
            self.spur,
            self.time(),
            &self.state(),
            self.torques(),
        );
        if let Some(work) = self.last_work {
            out.efficiency = work.efficiency();
        }
        out
    }

    /// The friction's spur lines now (docs/model.md section 12).
    pub fn spur(&self) -> [SpurLines; 2] {
        self.spur
    }

    /// The friction loss and the motor's work over the last call, with the friction on.
    pub fn last_work(&self) -> Option<MeshWork> {
        self.last_work
    }

    /// The 24 states now (coordinates then velocities, SI).
    pub fn state(&self) -> [f64; N_STATES] {
        self.integrator.state_at_time()
    }

    pub fn stats(&self) -> Stats {
        self.integrator.stats()
    }

    /// The integrator's natural step for the next call (s).
    pub fn step_size(&self) -> f64 {
        self.integrator.step_size()
    }
}

/// `dopri5` from the held inputs, modes and spur lines to `t_end` (with
/// `stop_at_change`: to the first contact change), on the system with the model's
/// friction compiled in or out (`GearSystem`). Returns the system at the end.
#[inline(always)]
fn advance_dopri5<'m>(
    integrator: &mut Integrator<N_STATES>,
    model: &'m GearModel,
    (inputs, modes, spur): (TorqueRamp, ContactModes, [SpurLines; 2]),
    ramped: bool,
    t_end: f64,
    stop_at_change: bool,
) -> (
    Result<(), crate::solver::SolverError>,
    GearSystem<'m, N_SWITCHES, false>,
) {
    let mut sys = GearSystem::with_modes(model, inputs, modes, spur);
    if model.friction().on() {
        sys.work = Some(MeshWork::default());
    }
    integrator.set_stop_at_switch(stop_at_change);
    // The system's functions and friction fixed at compile time (`GearSystem`).
    let (result, sys) = if model.friction().on() {
        let mut sys = sys.with_events::<WITH_SPUR_LINES, true>();
        let mut result = run(integrator, &mut sys, ramped, t_end);
        // A spur gear's lines switch too, but only a contact change ends the call
        // early: past a switch of the lines alone it goes on.
        while stop_at_change
            && result.is_ok()
            && sys.changes.is_empty()
            && integrator.time() < t_end
        {
            result = run(integrator, &mut sys, ramped, t_end);
        }
        (result, sys.with_events::<N_SWITCHES, false>())
    } else {
        let mut sys = sys;
        (run(integrator, &mut sys, ramped, t_end), sys)
    };
    integrator.set_stop_at_switch(false);
    (result, sys)
}

/// The integrator on `sys` to `t_end` (ramped inputs: exactly; else short calls from a
/// step taken ahead, docs/decisions.md, "Performance").
fn run<const E: usize, const F: bool>(
    integrator: &mut Integrator<N_STATES>,
    sys: &mut GearSystem<'_, E, F>,
    ramped: bool,
    t_end: f64,
) -> Result<(), crate::solver::SolverError> {
    if ramped {
        integrator.advance_to(sys, t_end, &mut |_, _| {})
    } else {
        integrator.serve_to(sys, t_end, &mut |_, _| {})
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
