//! The state and its variational equations as one system for the integrator
//! (docs/orbits.md, "Variational equations"): the 24 states, the transfer matrix
//! Phi' = J(t) Phi of the current segment, and the integral of tr J. Integrated on the
//! same steps as the state, Phi is the derivative of the numerical flow of the segment
//! (the right-hand side of a mode is affine under `meshPhase = time`, so a Runge-Kutta
//! step of Phi is the derivative of the step of the state; with friction, whose torques
//! are not affine in the state, to the integrator's tolerance).

use crate::model::mesh::N_SWITCHES;
use crate::model::{ContactModes, GearSystem, N_DOF, N_STATES};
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
        let j = self.gear.model.jacobian_in(self.gear.modes(), t, x);
        let phi = &y[PHI..TRACE];
        let out = &mut dydt[PHI..TRACE];
        // The coordinates' rows: d(q)/dt = v, so their rows of J Phi are Phi's velocity rows.
        out[..N_DOF * N_STATES].copy_from_slice(&phi[N_DOF * N_STATES..]);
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
