//! What FMI 3.0 adds to a run (docs/fmi.md, "FMI 3.0"): Co-Simulation's event mode
//! between steps, the discrete-state update of both interfaces, and the output
//! derivatives a master extrapolates with.

use super::instance::{Instance, Run};
use super::machine::{Interface, ModelState, Status};
use super::model_exchange::DiscreteUpdate;
use super::table::{self, Kind};
use super::values;
use crate::model::{GearSystem, TorqueRamp};

impl Run {
    /// fmi3EnterEventMode: Model Exchange at an event of the importer's solver; a
    /// Co-Simulation instance between steps (the master saw `eventHandlingNeeded`).
    pub fn enter_event_mode_3(&mut self, event_mode_used: bool) -> Result<(), String> {
        match self.interface {
            Interface::ModelExchange => {
                self.enter_event_mode();
                Ok(())
            }
            Interface::CoSimulation if event_mode_used => {
                self.state = ModelState::EventMode;
                Ok(())
            }
            Interface::CoSimulation => Err(
                "the instance was instantiated with eventModeUsed = false: it has no event mode"
                    .to_owned(),
            ),
        }
    }

    /// fmi3EnterStepMode: Co-Simulation leaves event mode for steps.
    pub fn enter_step_mode(&mut self) {
        self.state = ModelState::StepComplete;
    }

    /// Inside a step, for the intermediate-update callback: values may be read, nothing
    /// changed.
    pub fn enter_intermediate_update(&mut self) {
        self.state = ModelState::IntermediateUpdate;
    }

    /// Back from the callback to the step (unless a call inside made the instance fatal).
    pub fn leave_intermediate_update(&mut self) {
        if self.state == ModelState::IntermediateUpdate {
            self.state = ModelState::StepComplete;
        }
    }

    /// The time derivatives of the Real (FMI 3.0: Float64, the `real` type's name in the
    /// messages) outputs `vrs` (order 1 only, `orders` of the same length) at the state
    /// reached, into `out`: all checked before any is written.
    pub fn output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
        real: &str,
    ) -> Result<(), String> {
        let mut outputs = Vec::with_capacity(vrs.len());
        for (&vr, &order) in vrs.iter().zip(orders) {
            let v = table::lookup(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
            let Kind::RealOutput(output) = v.kind else {
                return Err(format!(
                    "{} (value reference {vr}) is no {real} output: only outputs have \
                     output derivatives",
                    v.name
                ));
            };
            if order != 1 {
                return Err(format!(
                    "{}: order {order}, but maxOutputDerivativeOrder = 1",
                    v.name
                ));
            }
            outputs.push(output);
        }
        let now = self.now()?;
        let system = GearSystem::with_modes(
            now.model,
            TorqueRamp::constant(now.torques),
            now.modes,
            now.spur,
        );
        let rates = system.output_rates(now.t, &now.x);
        for (value, output) in out.iter_mut().zip(outputs) {
            *value = values::output(&rates, output);
        }
        Ok(())
    }
}

impl Instance {
    /// fmi3UpdateDiscreteStates: Model Exchange switches the contact modes (as
    /// fmi2NewDiscreteStates); in Co-Simulation the integrator switched them already at
    /// the located instant, so there is nothing left to update.
    pub fn update_discrete_states(&mut self, function: &str) -> (Status, DiscreteUpdate) {
        match self.run.interface {
            Interface::ModelExchange => self.new_discrete_states(function),
            Interface::CoSimulation => (Status::Ok, DiscreteUpdate::default()),
        }
    }
}
