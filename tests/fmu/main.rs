//! The packaged FMU, loaded as an importer loads it (the `fmi` crate and the raw exports
//! of its shared library), and the README's table of its variables. One test binary
//! (docs/testing.md).

#[path = "../support/fmu3.rs"]
mod fmu3_support;
#[path = "../support/fmu.rs"]
mod fmu_support;

mod fmpy_suite;
mod fmu3_misuse;
mod fmu3_misuse_me;
mod fmu3_misuse_unsupported;
mod fmu3_misuse_values;
mod fmu_contact;
mod fmu_dependencies;
mod fmu_exponential;
mod fmu_iso6336;
mod fmu_ldd;
mod fmu_me_misuse;
mod fmu_misuse;
mod fmu_model_exchange;
mod fmu_output_derivatives;
mod fmu_rigid_body;
mod fmu_state;
mod fmu_threads;
mod readme_variables;
