//! The flow of the gear pair over a time span with its derivative, in the pieces of
//! COCO's `hspo` toolbox (docs/orbits.md, "Monodromy"): the segments between contact
//! switches, the transfer matrix of each (the variational equations integrated on the
//! state's own steps), the saltation matrix at each switch, and their product.

use super::saltation::{switches, Matrix, Switch};
use super::variational::{states, Structure, Variational, N_AUGMENTED, PHI, TRACE};
use super::OrbitError;
use crate::model::mesh::N_SWITCHES;
use crate::model::{ContactModes, GearModel, GearSystem, TorqueRamp, Torques, N_STATES};
use crate::solver::{Integrator, Settings};

/// A smooth piece of a trajectory: one contact mode from `start` to `end`.
#[derive(Clone, Debug)]
pub struct Segment {
    pub start: f64,
    pub end: f64,
    pub modes: ContactModes,
    /// d y(end) / d y(start) within the mode.
    pub transfer: Matrix,
    /// The integral of tr J over the segment: det(transfer) = exp of it (Liouville).
    pub trace_integral: f64,
}

/// The state at the end of a span, its derivative with respect to the state at the
/// start, and the pieces it is made of.
#[derive(Clone, Debug)]
pub struct Flow {
    pub end: [f64; N_STATES],
    /// The product S_n Phi_n ... S_1 Phi_1 Phi_0 over segments and switches.
    pub monodromy: Matrix,
    pub segments: Vec<Segment>,
    /// The switches in time order, between the segments.
    pub switches: Vec<Switch>,
}

impl Flow {
    /// The integral of tr J over the span.
    pub fn trace_integral(&self) -> f64 {
        self.segments.iter().map(|s| s.trace_integral).sum()
    }
}

/// The smallest step, in units of 1 / w_n (as `Simulation`).
const H_MIN_PER_NATURAL_TIME: f64 = 1e-9;

/// Integrates the state `y0` at `t0` to `t1` under constant `torques` at relative
/// tolerance `rtol`, with the variational equations; the modes are those `y0` lies in.
pub fn flow(
    model: &GearModel,
    torques: Torques,
    t0: f64,
    y0: &[f64; N_STATES],
    t1: f64,
    rtol: f64,
) -> Result<Flow, OrbitError> {
    if model.params().friction_law != crate::model::FrictionLaw::None
        && !model.friction_in_jacobian()
    {
        return Err(OrbitError::Unsupported(
            "the flow's derivative has the friction of frictionLaw = constant on a helical \
             gear only (not iso14179, nor a spur gear's held lines)"
                .into(),
        ));
    }
    if model.params().friction_law != crate::model::FrictionLaw::None {
        flow_in::<true>(model, torques, t0, y0, t1, rtol)
    } else {
        flow_in::<false>(model, torques, t0, y0, t1, rtol)
    }
}

/// `flow` with the friction applied (`F`) or not.
fn flow_in<const F: bool>(
    model: &GearModel,
    torques: Torques,
    t0: f64,
    y0: &[f64; N_STATES],
    t1: f64,
    rtol: f64,
) -> Result<Flow, OrbitError> {
    if !model.has_affine_modes() {
        return Err(OrbitError::Unsupported(
            "the orbits need meshPhase = time (a forcing periodic in time)".into(),
        ));
    }
    let scale = model.error_scales(torques);
    let mut aug_scale = [1.0; N_AUGMENTED];
    aug_scale[..N_STATES].copy_from_slice(&scale);
    for r in 0..N_STATES {
        for c in 0..N_STATES {
            // Phi[r][c] maps a change of state c to one of state r.
            aug_scale[PHI + r * N_STATES + c] = scale[r] / scale[c];
        }
    }
    let settings = Settings {
        rtol,
        scale: aug_scale,
        h_max: 0.0,
        h_min: H_MIN_PER_NATURAL_TIME / model.geometry().w_n,
        max_steps_per_call: 0,
    };
    let mut start = [0.0; N_AUGMENTED];
    start[..N_STATES].copy_from_slice(y0);
    set_identity(&mut start);
    let mut integrator = Box::new(
        Integrator::new(settings, t0, start).map_err(|e| OrbitError::Solver(e.to_string()))?,
    );
    integrator.set_stop_at_switch(true);
    let ramp = TorqueRamp {
        t0,
        ..TorqueRamp::constant(torques)
    };
    let mut sys = Variational {
        gear: GearSystem::new(model, ramp, t0, y0).with_events::<N_SWITCHES, F>(),
        crossings: Vec::new(),
        // Friction's terms and `torsionalOnly`'s cleared rows need the full Jacobian.
        structure: (!F && !model.params().torsional_only).then(|| Structure::new(model)),
    };
    let mut out = Flow {
        end: *y0,
        monodromy: Matrix::identity(),
        segments: Vec::new(),
        switches: Vec::new(),
    };
    let mut segment_start = t0;
    loop {
        let modes = sys.gear.modes();
        integrator
            .advance_to(&mut sys, t1, &mut |_, _| {})
            .map_err(|e| OrbitError::Solver(e.to_string()))?;
        let mut state = integrator.state();
        let y = &state.y;
        let transfer = Matrix::from_fn(|r, c| y[PHI + r * N_STATES + c]);
        out.monodromy = transfer * out.monodromy;
        out.segments.push(Segment {
            start: segment_start,
            end: state.t,
            modes,
            transfer,
            trace_integral: y[TRACE],
        });
        for crossing in sys.crossings.drain(..) {
            for s in switches(model, torques, &crossing) {
                out.monodromy = s.saltation * out.monodromy;
                out.switches.push(s);
            }
        }
        if state.t >= t1 {
            out.end = *states(&state.y);
            return Ok(out);
        }
        // The next segment's transfer starts at the identity; Phi's derivative changed.
        set_identity(&mut state.y);
        state.y[TRACE] = 0.0;
        state.dydt = None;
        segment_start = state.t;
        integrator
            .set_state(&state)
            .map_err(|e| OrbitError::Solver(e.to_string()))?;
    }
}

/// Phi = I in an augmented state.
fn set_identity(y: &mut [f64; N_AUGMENTED]) {
    y[PHI..TRACE].fill(0.0);
    for k in 0..N_STATES {
        y[PHI + k * N_STATES + k] = 1.0;
    }
}
