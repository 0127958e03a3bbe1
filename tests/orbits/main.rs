//! The periodic orbits (`src/orbits`, docs/orbits.md): the monodromy against Liouville's
//! formula and against finite differences, shooting, the linear branch, periodicity.

mod orbits_continuation;
mod orbits_jacobian;
mod orbits_monodromy;
mod orbits_refused;
mod orbits_shooting;
mod support;
