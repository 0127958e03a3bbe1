//! The physics of docs/model.md: parameters, derived geometry, the mesh of each helix, the
//! twelve equations of motion, the initial state and the reported outputs.
//! Pure functions over plain data: no FMI, no `unsafe`.

mod energy;
mod equilibrium;
pub mod friction;
mod gear;
mod gear_data;
mod geometry;
mod jacobian;
mod lanes;
mod losses;
pub mod mesh;
mod modes;
mod noise;
mod output_rates;
mod outputs;
mod params;
mod rhs;
pub mod split;
mod system;
pub mod trig;

pub use energy::{Energy, PowerFlows};
pub use friction::{FrictionLaw, Frictions, SpurLines};
pub use gear::{GearModel, TorqueRamp};
pub use geometry::{contact_lines, involute, iso6336, Geometry};
pub use jacobian::StateMatrix;
pub use losses::{MeshPowers, MeshWork};
pub use mesh::{ContactMode, ContactModes, MeshState, Meshes};
pub use outputs::{BearingReactions, HelixOutputs, Outputs};
pub use params::{
    ContactLaw, InitialState, MeshPhase, MeshStiffness, ParamError, Params, MIN_TEETH,
};
pub use system::{GearSystem, ModeChange, WITH_SPUR_LINES};

/// Index of the first coordinate (y) of each half in the state, docs/model.md section 1
/// order: [left, right].
pub const PINION: [usize; 2] = [0, 3];
pub const GEAR: [usize; 2] = [6, 9];
/// Offsets of a half's coordinates from its first: translation along the line of action,
/// axial translation, rotation. A velocity is `N_DOF` after its coordinate.
pub const TRANSLATION_Y: usize = 0;
pub const TRANSLATION_Z: usize = 1;
pub const ROTATION: usize = 2;

/// Number of states: 12 coordinates (docs/model.md section 1 order) then their 12 velocities.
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

impl Torques {
    pub const ZERO: Torques = Torques {
        motor: 0.0,
        load: 0.0,
    };
}

impl Default for Torques {
    fn default() -> Self {
        Torques {
            motor: 300.0,
            load: 900.0,
        }
    }
}
