//! The solver layer (`src/solver`): accuracy, event location, saved state, on systems
//! whose solutions are known. One test binary (docs/testing.md).

mod solver_accuracy;
mod solver_events;
mod solver_exponential;
mod solver_serve;
mod solver_state;
