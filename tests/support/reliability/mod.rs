//! The call-sequence harness shared by the property test (through the packaged library)
//! and the fuzz target (through the linked crate): see docs/reliability.md.
#![allow(dead_code)]

pub mod calls;
pub mod exports;
pub mod exports3;
pub mod fmi3_calls;
pub mod fmi3_modes;
pub mod fmi3_states;
pub mod fmi3_steps;
pub mod fmi3_values;
pub mod host;
// Its own copy of the decoder: the fuzz target builds this harness without fmu.rs.
#[allow(clippy::duplicate_mod)]
#[path = "../logger.rs"]
pub mod logger;
pub mod me_calls;
pub mod model;
pub mod ops;
pub mod ops3;
pub mod perform;
pub mod sequence;
pub mod state_calls;
