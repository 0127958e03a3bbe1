//! The checks of docs/model.md section 10, one module per check. One test binary
//! (docs/testing.md).

use double_helical_gear::model::{MeshStiffness, Params};

/// `p` with `meshStiffness = iso6336` (docs/model.md section 11): the checks that do not
/// depend on the stiffness law hold with the stiffness from the geometry too.
pub fn iso6336(p: Params) -> Params {
    Params {
        mesh_stiffness: MeshStiffness::Iso6336,
        ..p
    }
}

/// `iso6336` with a constant stiffness: the face width that makes the overlap ratio of a
/// helix one (b sin(beta) = pi m_n), where the contact lines' total length is constant.
pub fn iso6336_constant(p: Params) -> Params {
    let b = std::f64::consts::PI * p.m_n / p.beta.sin();
    iso6336(Params {
        face_width: 2.0 * b,
        ..p
    })
}

mod checks_contact;
mod checks_convergence;
mod checks_energy;
mod checks_modes;
mod checks_oscillator;
mod checks_rolling;
mod checks_static;
mod checks_symmetry;
