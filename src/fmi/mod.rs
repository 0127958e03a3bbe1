//! The FMI core every interface version shares: the variable table generated from
//! `modelDescription/variables.toml` and the glue to the model, the instance (`Host` +
//! `Run`), the state machine and its masks named by role, logging, the cache of the
//! current state's values, the life of a run (setup, initialization, steps; Model
//! Exchange: states, derivatives, indicators, event iteration) and the FMU-state envelope. No `extern "C"` and no interface types: `crate::fmi2` (and the
//! interfaces to come) translate their arguments, check what is theirs, and call this.

// `!(h > 0.0)` is meant: it rejects NaN along with the non-positive values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod access;
mod cache;
pub mod common_calls;
pub mod companion;
mod cosim;
mod fmu_state;
mod guard;
mod instance;
mod machine;
mod model_exchange;
pub mod start_values;
pub mod state_calls;
mod step_events;
pub mod table;
pub mod values;

pub use access::{refuse_strings, refuse_type, variable, Value};
pub use cache::Cache;
pub use cosim::{Stretch, TIME_TOLERANCE};
pub use fmu_state::{deserialize, serialize};
pub use guard::{answer, answer_initialization, catch, refuse, slice, slice_mut};
pub(crate) use guard::{instance_calls, version_wrappers};
pub use guard::{with_guarded, with_instance};
pub use guard::{with_instance_as, Guarded};
pub use instance::{c_texts, start_setup, Host, HostLogger, Instance, LogCallback, LogEntry};
pub use instance::{Logger, Run, StepOptions};
pub use machine::*;
pub use model_exchange::{DiscreteUpdate, Me, N_INDICATORS};
pub use table::{Category, Family};

#[cfg(test)]
mod tests;
