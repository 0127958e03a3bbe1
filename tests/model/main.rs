//! The model layer (`src/model`): parameters, geometry, the mesh of each helix, the
//! initial state. One test binary, one module per former test file (docs/testing.md).

mod model_contact_lines;
mod model_equilibrium;
mod model_friction;
mod model_geometry;
mod model_iso6336;
mod model_mesh;
mod model_params;
