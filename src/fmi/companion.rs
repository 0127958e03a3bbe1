//! The companion FMUs' core (docs/drivetrain.md, "Companion FMUs"): a small
//! Co-Simulation instance over a model with Real variables only, on the gear's FMI layer
//! (the `Host` with its logger and log categories, the state machine and its masks,
//! `with_guarded`'s NULL / state / panic checks, `TIME_TOLERANCE`). The model is a
//! `CompanionModel`; its variables come from its variables.toml through build.rs.

use super::guard::Guarded;
use super::instance::Host;
use super::machine::{Interface, ModelState};
use super::TIME_TOLERANCE;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Independent,
    Input,
    Output,
    Parameter,
}

/// One row of a companion's generated table.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub vr: u32,
    pub name: &'static str,
    pub causality: Causality,
    /// The start value (0 for outputs and the time).
    pub start: f64,
}

/// A model behind a companion FMU. Values are passed by position in `VARIABLES`.
pub trait CompanionModel: Sized {
    const VARIABLES: &'static [Variable];
    const GUID: &'static str;
    const MODEL_NAME: &'static str;
    /// The model at `t0` from the parameter and input values; a bad parameter is an
    /// error naming it.
    fn start(values: &[f64], t0: f64) -> Result<Self, String>;
    /// The inputs held over the next step.
    fn set_inputs(&mut self, values: &[f64]);
    fn advance_to(&mut self, t: f64) -> Result<(), String>;
    /// Writes every output (and the time) into `values`.
    fn outputs(&self, values: &mut [f64]);
}

/// The instance: the host, the state, every variable's value, and the model once
/// initialized.
pub struct CompanionInstance<M> {
    pub host: Host,
    pub state: ModelState,
    pub values: Vec<f64>,
    pub start_time: f64,
    pub time: f64,
    pub model: Option<M>,
}

impl<M> Guarded for CompanionInstance<M> {
    fn host(&self) -> &Host {
        &self.host
    }
    fn state(&self) -> ModelState {
        self.state
    }
    fn interface(&self) -> Interface {
        Interface::CoSimulation
    }
    fn set_fatal(&mut self) {
        self.state = ModelState::Fatal;
    }
}

fn position<M: CompanionModel>(vr: u32) -> Result<usize, String> {
    M::VARIABLES
        .iter()
        .position(|v| v.vr == vr)
        .ok_or_else(|| format!("value reference {vr} is no variable of {}", M::MODEL_NAME))
}

impl<M: CompanionModel> CompanionInstance<M> {
    pub fn new(host: Host) -> Self {
        CompanionInstance {
            host,
            state: ModelState::Instantiated,
            values: M::VARIABLES.iter().map(|v| v.start).collect(),
            start_time: 0.0,
            time: 0.0,
            model: None,
        }
    }

    /// A new instance with the archive's start values (`Host::start_values`) set over
    /// the built-in ones; an unknown name or a value the variable refuses is an error.
    pub fn starting(host: Host) -> Result<Self, String> {
        let mut instance = Self::new(host);
        instance.apply_start_values()?;
        Ok(instance)
    }

    fn apply_start_values(&mut self) -> Result<(), String> {
        let file = super::start_values::FILE;
        for (name, value) in self.host.start_values.clone() {
            let v = (M::VARIABLES.iter().find(|v| v.name == name))
                .ok_or_else(|| format!("{file}: {name} is no variable of {}", M::MODEL_NAME))?;
            (self.set_real(&[v.vr], &[value])).map_err(|e| format!("{file}: {e}"))?;
        }
        Ok(())
    }

    /// fmi2Reset: the start values (the archive's, checked at instantiation), no model,
    /// instantiated (the host is kept).
    pub fn reset(&mut self) {
        self.state = ModelState::Instantiated;
        self.values = M::VARIABLES.iter().map(|v| v.start).collect();
        self.start_time = 0.0;
        self.time = 0.0;
        self.model = None;
        let _ = self.apply_start_values();
    }

    /// The start time (finite); the stop time, when defined, not before it.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        if !start.is_finite() {
            return Err(format!("startTime must be finite, got {start}"));
        }
        if let Some(stop) = stop.filter(|s| !(s >= &start)) {
            return Err(format!("stopTime {stop} is before startTime {start}"));
        }
        self.start_time = start;
        self.time = start;
        Ok(())
    }

    /// Builds the model from the values set (fmi2ExitInitializationMode).
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        let mut model = M::start(&self.values, self.start_time)?;
        model.set_inputs(&self.values);
        model.outputs(&mut self.values);
        self.model = Some(model);
        self.time = self.start_time;
        self.state = ModelState::StepComplete;
        Ok(())
    }

    /// Checks every reference and value before it sets any: known, settable now (inputs
    /// always, parameters before the model is built), finite.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let mut positions = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let i = position::<M>(vr)?;
            let v = &M::VARIABLES[i];
            let settable = match v.causality {
                Causality::Input => true,
                Causality::Parameter => self.model.is_none(),
                _ => false,
            };
            if !settable {
                let when = if self.model.is_some() {
                    " after initialization"
                } else {
                    ""
                };
                return Err(format!("{} (vr {vr}) cannot be set{when}", v.name));
            }
            if !value.is_finite() {
                return Err(format!("{} (vr {vr}) must be finite, got {value}", v.name));
            }
            positions.push(i);
        }
        for (i, &value) in positions.into_iter().zip(values) {
            self.values[i] = value;
        }
        // An output that an input feeds through (the shaft torques through their dampers)
        // follows it at once; the model's own state is untouched until the next step.
        if let Some(model) = &self.model {
            model.outputs(&mut self.values);
        }
        Ok(())
    }

    /// Every reference is checked before any value is written. In initialization mode
    /// the outputs are those of the model the values set so far would start.
    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        let positions = vrs
            .iter()
            .map(|&vr| position::<M>(vr))
            .collect::<Result<Vec<_>, _>>()?;
        let mut values = self.values.clone();
        if self.model.is_none() {
            let mut model = M::start(&values, self.start_time)?;
            model.set_inputs(&values);
            model.outputs(&mut values);
        }
        for (o, i) in out.iter_mut().zip(positions) {
            *o = values[i];
        }
        Ok(())
    }

    /// A communication step from `t` (the FMU's time, to `TIME_TOLERANCE`) to `t + h`,
    /// the inputs held. A solver failure is `Err((true, message))`: the step is
    /// discarded, the time stays at the last communication point.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), (bool, String)> {
        if !(h.is_finite() && h > 0.0) {
            return Err((
                false,
                format!("communicationStepSize must be finite and > 0, got {h}"),
            ));
        }
        let now = self.time;
        if !((t - now).abs() <= TIME_TOLERANCE * now.abs().max(h)) {
            let message =
                format!("currentCommunicationPoint = {t} does not match the FMU's time {now}");
            return Err((false, message));
        }
        let Some(model) = self.model.as_mut() else {
            return Err((false, "no model (not initialized)".into()));
        };
        model.set_inputs(&self.values);
        model.advance_to(t + h).map_err(|e| (true, e))?;
        model.outputs(&mut self.values);
        self.time = t + h;
        Ok(())
    }
}
