//! The state and its variational equations as one system for the integrator
//! (docs/orbits.md, "Variational equations"): the 24 states, the transfer matrix
//! Phi' = J(t) Phi of the current segment, and the integral of tr J. Integrated on the
//! same steps as the state, Phi is the derivative of the numerical flow of the segment
//! (the right-hand side of a mode is affine under `meshPhase = time`, so a Runge-Kutta
//! step of Phi is the derivative of the step of the state; with friction, whose torques
//! are not affine in the state, to the integrator's tolerance).

use crate::model::mesh::N_SWITCHES;
use crate::model::{ContactModes, GearModel, GearSystem, N_DOF, N_STATES};
use crate::solver::{Event, OdeSystem};

/// Augmented state: the 24 states, Phi row-major (24 x 24), the integral of tr J.
pub const N_AUGMENTED: usize = N_STATES + N_STATES * N_STATES + 1;
/// Index of Phi[0][0] and of the trace integral in the augmented state.
pub const PHI: usize = N_STATES;
pub const TRACE: usize = N_STATES + N_STATES * N_STATES;

/// One located change of the contact modes: the functions that crossed and the modes on
/// both sides (in the order `GearSystem::switch` made them, several at one instant when
/// a new mode switches again).
#[derive(Clone, Debug)]
pub struct Crossing {
    pub time: f64,
    pub state: [f64; N_STATES],
    pub events: Vec<Event>,
    pub before: ContactModes,
    pub after: ContactModes,
}

/// The gear system with its variational equations; records each mode change. `F`: the
/// friction is applied (`GearSystem`'s, without a spur gear's switching functions).
pub struct Variational<'a, const F: bool = false> {
    pub gear: GearSystem<'a, N_SWITCHES, F>,
    pub crossings: Vec<Crossing>,
    /// The product J Phi by its structure, without friction (`None`: the full Jacobian).
    pub structure: Option<Structure>,
}

/// J without friction, by parts (docs/orbits.md section 3): the supports' acceleration
/// rows, constant and sparse, and each helix's mesh force, a rank-one term per helix
/// whose rows are the force's coefficients and whose columns are its derivatives
/// dq_i d_i (coordinates) and dv_i d_i (velocities).
pub struct Structure {
    /// Per acceleration row, its supports' nonzero entries (column, value).
    supports: Vec<Vec<(usize, f64)>>,
    support_trace: f64,
    /// Per helix, the deflection gradient's nonzero entries (coordinate, value), the
    /// force's rows (acceleration row, coefficient) and sum over them of coefficient
    /// times gradient (the force's part of tr J per unit dv_i).
    gradients: [Vec<(usize, f64)>; 2],
    rows: [[(usize, f64); 6]; 2],
    trace_per_dv: [f64; 2],
}

impl Structure {
    pub fn new(model: &GearModel) -> Self {
        let j = model.support_jacobian();
        let supports = (N_DOF..N_STATES)
            .map(|r| {
                (0..N_STATES)
                    .filter(|&k| j[r][k] != 0.0)
                    .map(|k| (k, j[r][k]))
                    .collect()
            })
            .collect();
        let gradients = [0, 1].map(|i| {
            let g = model.deflection_gradient(i);
            (0..N_DOF)
                .filter(|&k| g[k] != 0.0)
                .map(|k| (k, g[k]))
                .collect::<Vec<_>>()
        });
        let rows = [0, 1].map(|i| model.mesh_force_rows(i));
        let trace_per_dv = [0, 1].map(|i| {
            let g = model.deflection_gradient(i);
            rows[i].iter().map(|&(r, a)| a * g[r]).sum()
        });
        Structure {
            supports,
            support_trace: (0..N_STATES).map(|r| j[r][r]).sum(),
            gradients,
            rows,
            trace_per_dv,
        }
    }

    /// The acceleration rows of J Phi into `out` (Phi's and `out`'s rows 12..24) and tr J,
    /// with the meshes' derivatives `d` (`GearModel::mesh_force_derivatives_in`).
    fn product(&self, d: [(f64, f64); 2], phi: &[f64], out: &mut [f64]) -> f64 {
        let row_of = |m: &[f64], r: usize| -> [f64; N_STATES] {
            m[r * N_STATES..(r + 1) * N_STATES]
                .try_into()
                .expect("a row")
        };
        for (r, entries) in self.supports.iter().enumerate() {
            let mut row = [0.0; N_STATES];
            for &(k, a) in entries {
                let src = row_of(phi, k);
                for (o, p) in row.iter_mut().zip(src) {
                    *o += a * p;
                }
            }
            out[(N_DOF + r) * N_STATES..(N_DOF + r + 1) * N_STATES].copy_from_slice(&row);
        }
        let mut trace = self.support_trace;
        for (i, (dq, dv)) in d.into_iter().enumerate() {
            // The force's row: dF_i/dy Phi.
            let mut w = [0.0; N_STATES];
            for &(k, g) in &self.gradients[i] {
                let (q, v) = (row_of(phi, k), row_of(phi, N_DOF + k));
                for c in 0..N_STATES {
                    w[c] += dq * g * q[c] + dv * g * v[c];
                }
            }
            for &(r, a) in &self.rows[i] {
                let row = &mut out[(N_DOF + r) * N_STATES..(N_DOF + r + 1) * N_STATES];
                for (o, x) in row.iter_mut().zip(w) {
                    *o += a * x;
                }
            }
            trace += dv * self.trace_per_dv[i];
        }
        trace
    }
}

/// The first 24 components of an augmented state.
pub fn states(y: &[f64; N_AUGMENTED]) -> &[f64; N_STATES] {
    y[..N_STATES].try_into().expect("24 states")
}

impl<const F: bool> OdeSystem<N_AUGMENTED> for Variational<'_, F> {
    const N_EVENTS: usize = N_SWITCHES;

    fn rhs(&self, t: f64, y: &[f64; N_AUGMENTED], dydt: &mut [f64; N_AUGMENTED]) {
        let x = states(y);
        let mut dx = [0.0; N_STATES];
        self.gear.rhs(t, x, &mut dx);
        dydt[..N_STATES].copy_from_slice(&dx);
        let phi = &y[PHI..TRACE];
        let out = &mut dydt[PHI..TRACE];
        // The coordinates' rows: d(q)/dt = v, so their rows of J Phi are Phi's velocity rows.
        out[..N_DOF * N_STATES].copy_from_slice(&phi[N_DOF * N_STATES..]);
        if let Some(structure) = &self.structure {
            let d = self
                .gear
                .model
                .mesh_force_derivatives_in(self.gear.modes(), t, x);
            dydt[TRACE] = structure.product(d, phi, out);
            return;
        }
        let j = self.gear.model.jacobian_in(self.gear.modes(), t, x);
        for r in N_DOF..N_STATES {
            let row = &mut out[r * N_STATES..(r + 1) * N_STATES];
            row.fill(0.0);
            for (k, &a) in j[r].iter().enumerate() {
                if a != 0.0 {
                    let src = &phi[k * N_STATES..(k + 1) * N_STATES];
                    for (o, p) in row.iter_mut().zip(src) {
                        *o += a * p;
                    }
                }
            }
        }
        dydt[TRACE] = (0..N_STATES).map(|r| j[r][r]).sum();
    }

    fn events(&self, t: f64, y: &[f64; N_AUGMENTED], g: &mut [f64]) {
        self.gear.events(t, states(y), g)
    }

    fn events_and_rates(&self, t: f64, y: &[f64; N_AUGMENTED], g: &mut [f64], rates: &mut [f64]) {
        self.gear.events_and_rates(t, states(y), g, rates)
    }

    fn event_states(&self) -> usize {
        self.gear.event_states()
    }

    fn switch(&mut self, t: f64, y: &[f64; N_AUGMENTED], events: &[Event]) -> Option<u32> {
        let before = self.gear.modes();
        let changed = self.gear.switch(t, states(y), events);
        if changed.is_some() {
            self.crossings.push(Crossing {
                time: t,
                state: *states(y),
                events: events.to_vec(),
                before,
                after: self.gear.modes(),
            });
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ContactLaw, ContactMode, MeshPhase, Params, Torques};

    /// The structured J Phi (docs/orbits.md section 3) against the product with the full
    /// `jacobian_in`, and its tr J against the Jacobian's trace: every law, every pair of
    /// the modes a law has, with stagger and a transmission error, at two times, for a
    /// Phi with all entries nonzero: to 1e-12 of the largest entry (measured 5.7e-16).
    #[test]
    fn structured_product_is_the_full_one() {
        use ContactMode::*;
        for (law, modes) in [
            (ContactLaw::Paper, vec![Drive, Separated, Back]),
            (ContactLaw::KelvinVoigt, vec![Drive, Separated, Back]),
            (
                ContactLaw::NoTension,
                vec![Drive, Separated, Back, DriveReleased, BackReleased],
            ),
        ] {
            let params = Params {
                mesh_phase: MeshPhase::Time,
                contact_law: law,
                phi_k_r: 0.7,
                e_a_l: 2e-6,
                ..Params::default()
            };
            let model = GearModel::loaded(params, Some(Torques::default().motor)).unwrap();
            let structure = Structure::new(&model);
            let mut overall = 0.0f64;
            let y: [f64; N_STATES] = std::array::from_fn(|k| 1e-6 * (k as f64 + 1.0));
            let phi: Vec<f64> = (0..N_STATES * N_STATES)
                .map(|k| 1.0 + ((k * 7919) % 1000) as f64 * 1e-3)
                .collect();
            for &a in &modes {
                for &b in &modes {
                    for t in [1.3e-4, 4.1e-4] {
                        let j = model.jacobian_in([a, b], t, &y);
                        let mut out = vec![0.0; N_STATES * N_STATES];
                        let d = model.mesh_force_derivatives_in([a, b], t, &y);
                        let trace = structure.product(d, &phi, &mut out);
                        let (mut worst, mut largest) = (0.0f64, 0.0f64);
                        for r in N_DOF..N_STATES {
                            for c in 0..N_STATES {
                                let full: f64 =
                                    (0..N_STATES).map(|k| j[r][k] * phi[k * N_STATES + c]).sum();
                                worst = worst.max((full - out[r * N_STATES + c]).abs());
                                largest = largest.max(full.abs());
                            }
                        }
                        assert!(worst <= 1e-12 * largest, "{law:?} {a:?} {b:?}: {worst:e}");
                        overall = overall.max(worst / largest);
                        let full_trace: f64 = (0..N_STATES).map(|r| j[r][r]).sum();
                        assert!(
                            (trace - full_trace).abs() <= 1e-12 * full_trace.abs(),
                            "{law:?} {a:?} {b:?}: {trace} {full_trace}"
                        );
                    }
                }
            }
            println!("{law:?}: J Phi to {overall:.1e} of its largest entry");
        }
    }
}
