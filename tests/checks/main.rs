//! The checks of docs/model.md section 10, one module per check. One test binary
//! (docs/testing.md).

mod checks_contact;
mod checks_convergence;
mod checks_energy;
mod checks_modes;
mod checks_oscillator;
mod checks_rolling;
mod checks_static;
mod checks_symmetry;
