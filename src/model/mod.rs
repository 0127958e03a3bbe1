//! The physics of MODEL.md: parameters, derived geometry, the mesh of each helix, the
//! twelve equations of motion, the initial state and the reported outputs.
//! Pure functions over plain data: no FMI, no `unsafe`.

mod dynamics;
mod energy;
mod equilibrium;
mod geometry;
pub mod mesh;
mod outputs;
mod params;

pub use dynamics::{GearModel, GearSystem, MeshState, TorqueRamp, GEAR, PINION};
pub use energy::Energy;
pub use geometry::Geometry;
pub use outputs::{BearingReactions, HelixOutputs, Outputs};
pub use params::{InitialState, MeshPhase, ParamError, Params, MIN_TEETH};

/// Number of states: 12 coordinates (MODEL.md section 1 order) then their 12 velocities.
pub const N_STATES: usize = 24;
/// Number of coordinates (degrees of freedom).
pub const N_DOF: usize = 12;

/// The two torque inputs at one instant (N m): motor torque on the pinion, load torque
/// braking the gear.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Torques {
    pub motor: f64,
    pub load: f64,
}

impl Default for Torques {
    fn default() -> Self {
        Torques {
            motor: 300.0,
            load: 900.0,
        }
    }
}
