//! The periodic orbits (`src/orbits`, docs/orbits.md): the monodromy against Liouville's
//! formula and against finite differences, shooting, the linear branch, periodicity;
//! along the default diagram, stability and periodicity seen in simulation; the grazings
//! against the permanent-contact boundary; the refused friction.

mod orbits_accuracy;
mod orbits_band;
mod orbits_continuation;
mod orbits_friction;
mod orbits_grazing;
mod orbits_jacobian;
mod orbits_monodromy;
mod orbits_periodicity;
mod orbits_refused;
mod orbits_shooting;
mod orbits_stability;
mod orbits_sweep;
mod support;
