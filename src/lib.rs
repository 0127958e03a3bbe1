//! Nonlinear dynamic model of a double-helical (herringbone) gear pair
//! (12 degrees of freedom, time-varying mesh stiffness, backlash, transmission error),
//! with its adaptive integrator and an FMI 2.0 Co-Simulation interface.
//!
//! Layers, from the physics out:
//! - [`model`]: parameters, geometry, mesh, equations of motion. Pure functions, no FFI.
//! - [`solver`]: the adaptive Runge-Kutta 5(4) integrator with dense output and events.
//! - [`simulation`]: a model plus its integrator and inputs, advanced to requested times.
//! - [`fmi`]: the core every FMI interface version shares (variables, instance, state
//!   machine, values, FMU states, logging); calls [`simulation`].
//! - [`fmi2`]: the `extern "C"` FMI 2.0 functions; translates and checks, then calls
//!   [`fmi`].
//! - [`resource_uri`]: the resource-location URI as a Unix or Windows path.
//! - `pair`: two f64 lanes as one SSE2 register, for the model's right-hand side (its
//!   intrinsics are the `unsafe` kept out of [`model`]).

pub mod codec;
#[cfg(feature = "drivetrain")]
pub mod companions;
#[cfg(feature = "drivetrain")]
pub mod drivetrain;
pub mod fmi;
pub mod fmi2;
pub mod fmi3;
mod math;
pub mod model;
pub mod orbits;
pub mod pair;
pub mod resource_uri;
pub mod simulation;
pub mod solver;

/// The FMI 2.0 header types, for the companion FMUs' exports (`fmi2_companion_exports!`).
pub use fmi_sys;
