//! The monolithic reference (docs/drivetrain.md, "The reference"): motor rotor, gear pair
//! and load inertia with their two shafts, one 28-state ODE integrated by the gear's
//! Dormand-Prince 5(4) with the gear's contact switches as its events.
//!
//! States: the gear's 24 (docs/model.md section 1), then the motor's [twist, w_m] and
//! the load's [twist, w_L] (`companions`). The shaft torques are the gear's torque
//! inputs at every stage: no communication step, no delay.

use super::companions::{shaft_scales, LoadSystem, MotorSystem};
use super::params::{LoadParams, MotorParams};
use crate::model::{
    ContactModes, GearModel, GearSystem, Outputs, Params, SpurLines, TorqueRamp, Torques, N_DOF,
    N_STATES,
};
use crate::simulation::SolverOptions;
use crate::solver::{Event, Integrator, OdeSystem, Settings, SolverError};

/// Number of states of the whole drivetrain.
pub const N_DRIVETRAIN: usize = N_STATES + 4;
const MOTOR: usize = N_STATES;
const LOAD: usize = N_STATES + 2;

/// Pinion and gear speeds of the gear's states, as its outputs `pinion.w`, `gear.w`.
#[inline(always)]
fn wheel_speeds(y: &[f64; N_STATES]) -> (f64, f64) {
    let v = N_DOF;
    (0.5 * (y[v + 2] + y[v + 5]), 0.5 * (y[v + 8] + y[v + 11]))
}

fn gear_part(y: &[f64; N_DRIVETRAIN]) -> &[f64; N_STATES] {
    y[..N_STATES].try_into().expect("the gear's states")
}

/// The whole drivetrain as the integrator sees it; the gear's contact modes are held
/// and switched by the gear's own `GearSystem`.
#[derive(Clone, Debug)]
pub struct DrivetrainSystem<'a> {
    pub gear: GearSystem<'a>,
    pub motor: MotorParams,
    pub load: LoadParams,
    pub load_stepped: bool,
}

impl DrivetrainSystem<'_> {
    /// The two shaft torques: motor torque on the pinion, load torque on the gear.
    pub fn shaft_torques(&self, y: &[f64; N_DRIVETRAIN]) -> Torques {
        let (w_p, w_g) = wheel_speeds(gear_part(y));
        let motor_y = [y[MOTOR], y[MOTOR + 1]];
        let load_y = [y[LOAD], y[LOAD + 1]];
        Torques {
            motor: MotorSystem::shaft_torque(&self.motor, &motor_y, w_p),
            load: LoadSystem::shaft_torque(&self.load, &load_y, w_g),
        }
    }
}

impl OdeSystem<N_DRIVETRAIN> for DrivetrainSystem<'_> {
    const N_EVENTS: usize = <GearSystem<'static> as OdeSystem<N_STATES>>::N_EVENTS;

    fn rhs(&self, t: f64, y: &[f64; N_DRIVETRAIN], dydt: &mut [f64; N_DRIVETRAIN]) {
        let gear_y = gear_part(y);
        let torques = self.shaft_torques(y);
        let (w_p, w_g) = wheel_speeds(gear_y);
        let gear_dy: &mut [f64; N_STATES] = (&mut dydt[..N_STATES])
            .try_into()
            .expect("the gear's derivatives");
        self.gear.model.rhs_held(
            self.gear.modes(),
            self.gear.spur(),
            t,
            gear_y,
            torques,
            gear_dy,
        );
        let motor_y = [y[MOTOR], y[MOTOR + 1]];
        let load_y = [y[LOAD], y[LOAD + 1]];
        let m = MotorSystem::derivatives(&self.motor, &motor_y, w_p, torques.motor);
        let l = LoadSystem::derivatives(&self.load, &load_y, w_g, self.load_stepped, torques.load);
        dydt[MOTOR..].copy_from_slice(&[m[0], m[1], l[0], l[1]]);
    }

    fn events(&self, t: f64, y: &[f64; N_DRIVETRAIN], g: &mut [f64]) {
        self.gear.events(t, gear_part(y), g)
    }

    fn events_and_rates(&self, t: f64, y: &[f64; N_DRIVETRAIN], g: &mut [f64], rates: &mut [f64]) {
        self.gear.events_and_rates(t, gear_part(y), g, rates)
    }

    fn event_states(&self) -> usize {
        self.gear.event_states()
    }

    fn switch(&mut self, t: f64, y: &[f64; N_DRIVETRAIN], events: &[Event]) -> Option<u32> {
        self.gear.switch(t, gear_part(y), events)
    }
}

/// What the reference reports at one instant.
#[derive(Clone, Copy, Debug)]
pub struct DrivetrainOutputs {
    pub time: f64,
    pub motor_speed: f64,
    pub load_speed: f64,
    /// The shaft torques (`motorTorque`, `loadTorque` of the gear).
    pub torques: Torques,
    pub gear: Outputs,
}

/// The reference: the gear model, the motor and the load integrated together.
#[derive(Clone, Debug)]
pub struct Drivetrain {
    plant: Plant,
    integrator: Integrator<N_DRIVETRAIN>,
}

/// What the reference integrates: the models and their discrete state.
#[derive(Clone, Debug)]
struct Plant {
    model: GearModel,
    motor: MotorParams,
    load: LoadParams,
    modes: ContactModes,
    spur: [SpurLines; 2],
    load_stepped: bool,
}

impl Plant {
    /// The system in the held contact modes; the gear's torques are the shafts' (its own
    /// input ramp is zero).
    fn system(&self) -> DrivetrainSystem<'_> {
        DrivetrainSystem {
            gear: GearSystem::with_modes(
                &self.model,
                TorqueRamp::constant(Torques::ZERO),
                self.modes,
                self.spur,
            ),
            motor: self.motor,
            load: self.load,
            load_stepped: self.load_stepped,
        }
    }
}

impl Drivetrain {
    /// At t = 0: the gear in its initial state (docs/model.md section 5) under the start
    /// shaft torques, the shafts twisted as the companions start them (`companions`).
    /// `gear.speed` is the pinion's start speed; the motor and load start speeds are
    /// taken from it (the load's through the ratio).
    pub fn new(
        gear: Params,
        mut motor: MotorParams,
        mut load: LoadParams,
        options: SolverOptions,
    ) -> Result<Self, String> {
        options.validate().map_err(|e| e.to_string())?;
        let model = GearModel::new(gear).map_err(|e| e.to_string())?;
        motor.initial_speed = model.params().speed;
        load.initial_speed = model.params().speed * model.geometry().ratio();
        motor.validate().map_err(|e| e.to_string())?;
        load.validate().map_err(|e| e.to_string())?;
        let load_stepped = load.step_time <= 0.0;
        let torques = Torques {
            motor: motor.characteristic(motor.initial_speed),
            load: LoadSystem::drag(&load, load.initial_speed, load_stepped),
        };
        let gear_y0 = model.initial_state(torques)?;
        let mut y0 = [0.0; N_DRIVETRAIN];
        y0[..N_STATES].copy_from_slice(&gear_y0);
        y0[MOTOR] = torques.motor / motor.shaft.stiffness;
        y0[MOTOR + 1] = motor.initial_speed;
        y0[LOAD] = torques.load / load.shaft.stiffness;
        y0[LOAD + 1] = load.initial_speed;
        let mut scale = [0.0; N_DRIVETRAIN];
        scale[..N_STATES].copy_from_slice(&model.error_scales(torques));
        let m = shaft_scales(motor.stall_torque, motor.shaft.stiffness, motor.inertia);
        let l = shaft_scales(
            load.drag_torque + load.step_torque.abs(),
            load.shaft.stiffness,
            load.inertia,
        );
        scale[MOTOR..].copy_from_slice(&[m[0], m[1], l[0], l[1]]);
        let settings = Settings {
            rtol: options.rtol,
            scale,
            h_max: options.h_max,
            h_min: 0.0,
            max_steps_per_call: options.max_steps_per_call,
        };
        let integrator = Integrator::new(settings, 0.0, y0).map_err(|e| e.to_string())?;
        let modes = model.modes_of(0.0, &gear_y0);
        let spur = model.spur_lines_of(0.0, &gear_y0);
        let plant = Plant {
            model,
            motor,
            load,
            modes,
            spur,
            load_stepped,
        };
        Ok(Drivetrain { plant, integrator })
    }

    pub fn time(&self) -> f64 {
        self.integrator.time()
    }

    pub fn model(&self) -> &GearModel {
        &self.plant.model
    }

    fn advance_plain(&mut self, t_end: f64) -> Result<(), SolverError> {
        let mut sys = self.plant.system();
        let result = self.integrator.advance_to(&mut sys, t_end, &mut |_, _| {});
        let (modes, spur) = (sys.gear.modes(), sys.gear.spur());
        self.plant.modes = modes;
        self.plant.spur = spur;
        result
    }

    /// Integrates exactly to `t_end`, the load step switched on at its time exactly.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), SolverError> {
        if !self.plant.load_stepped && self.plant.load.step_time <= t_end {
            self.advance_plain(self.plant.load.step_time)?;
            self.plant.load_stepped = true;
            self.integrator.system_changed();
        }
        self.advance_plain(t_end)
    }

    pub fn outputs(&self) -> DrivetrainOutputs {
        let y = self.integrator.state_at_time();
        let torques = self.plant.system().shaft_torques(&y);
        let t = self.time();
        DrivetrainOutputs {
            time: t,
            motor_speed: y[MOTOR + 1],
            load_speed: y[LOAD + 1],
            torques,
            gear: self
                .plant
                .model
                .outputs_in(self.plant.modes, t, gear_part(&y), torques),
        }
    }
}
