//! The simulation layer (`src/simulation.rs`): the model advanced in time, its saved
//! state, short communication steps, extreme inputs, the continuation of a sweep.
//! One test binary (docs/testing.md).

mod simulation_exponential;
mod simulation_extremes;
mod simulation_friction;
mod simulation_power_balance;
mod simulation_short_calls;
mod simulation_state;
mod sweep_continuation;
