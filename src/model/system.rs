//! The model as the integrator sees it (docs/model.md section 3): a hybrid system whose
//! contact modes, and a spur gear's friction lines (section 12), change only at located
//! switches, with the work of its friction over the accepted steps.

use super::friction::{SpurLines, N_FRICTION_SWITCHES};
use super::losses::trapezoid;
use super::mesh::{
    ContactMode, ContactModes, N_SWITCHES, SWITCHES_PER_HELIX, SWITCH_BACK, SWITCH_DRIVE,
    SWITCH_PUSH,
};
use super::modes::Branches;
use super::{ContactLaw, GearModel, MeshWork, TorqueRamp, N_DOF, N_STATES};
use crate::pair::Pair;
use crate::solver::{Event, OdeSystem};

/// The switching functions of a spur gear with friction: the contact modes', then the
/// friction's.
pub const WITH_SPUR_LINES: usize = N_SWITCHES + N_FRICTION_SWITCHES;

/// A change of contact mode of one helix, at a located switch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeChange {
    pub time: f64,
    /// 0 left, 1 right.
    pub helix: usize,
    pub from: ContactMode,
    pub to: ContactMode,
}

/// The model under a torque ramp in its current contact modes, as the integrator sees
/// it. `switch` changes the modes at located switches and records each change.
/// `E`, its number of switching functions: the contact modes' `N_SWITCHES` (the default),
/// or `WITH_SPUR_LINES` with the friction's of a spur gear (docs/model.md section 12);
/// `F`: the friction is applied, by a right-hand side called out of line. Both fixed at
/// compile time, so that without friction the right-hand side and the integrator's work
/// per step stay what they were without it; `Simulation` runs `<N_SWITCHES, false>`
/// without friction and `<WITH_SPUR_LINES, true>` with it (docs/decisions.md,
/// "Friction").
#[derive(Clone, Debug)]
pub struct GearSystem<'a, const E: usize = N_SWITCHES, const F: bool = false> {
    pub model: &'a GearModel,
    pub inputs: TorqueRamp,
    /// Private, so that `branches` always belongs to it (`modes()`, and the spur lines
    /// of the friction, `spur()`).
    modes: ContactModes,
    branches: Branches,
    /// The mode changes since this system was made, in order.
    pub changes: Vec<ModeChange>,
    /// When set, the friction loss and the motor's work over the accepted steps are
    /// added to it (docs/model.md section 12, the efficiency over a communication step).
    pub work: Option<MeshWork>,
    /// The powers (P_f, P_in) at the end of the last observed span, and its time.
    last_power: Option<(f64, (f64, f64))>,
    /// The time, first velocity and friction loss of the last right-hand side evaluated
    /// (with friction): at an accepted step's end, the loss there without evaluating it
    /// anew.
    last_rhs: std::cell::Cell<(f64, f64, f64)>,
}

impl<'a> GearSystem<'a> {
    /// The model under `inputs` in the modes state `y0` at `t0` lies in.
    pub fn new(model: &'a GearModel, inputs: TorqueRamp, t0: f64, y0: &[f64; N_STATES]) -> Self {
        let spur = model.spur_lines_of(t0, y0);
        Self::with_modes(model, inputs, model.modes_of(t0, y0), spur)
    }

    /// The model in `modes` with the friction's spur lines `spur` (docs/model.md section
    /// 12; `GearModel::spur_lines_of`).
    pub fn with_modes(
        model: &'a GearModel,
        inputs: TorqueRamp,
        modes: ContactModes,
        spur: [SpurLines; 2],
    ) -> Self {
        let branches = Branches {
            spur,
            ..model.branches(modes)
        };
        Self::with_branches(model, inputs, modes, branches)
    }

    /// In `modes` with the branches `branches` given (the semilinear split's system at
    /// rest, whose meshes carry no force: `GearModel::semilinear`).
    pub(super) fn with_branches(
        model: &'a GearModel,
        inputs: TorqueRamp,
        modes: ContactModes,
        branches: Branches,
    ) -> Self {
        GearSystem {
            model,
            inputs,
            modes,
            branches,
            changes: Vec::new(),
            work: None,
            last_power: None,
            last_rhs: std::cell::Cell::new((f64::NAN, f64::NAN, f64::NAN)),
        }
    }
}

impl<'a, const E: usize, const F: bool> GearSystem<'a, E, F> {
    /// The same system with the friction's switching functions of a spur gear
    /// (`WITH_SPUR_LINES`), or without them.
    pub fn with_events<const E2: usize, const F2: bool>(self) -> GearSystem<'a, E2, F2> {
        GearSystem {
            model: self.model,
            inputs: self.inputs,
            modes: self.modes,
            branches: self.branches,
            changes: self.changes,
            work: self.work,
            last_power: self.last_power,
            last_rhs: self.last_rhs,
        }
    }
    /// The torques of the inputs' ramp at `t` as a pair (motor, load): `TorqueRamp::at`,
    /// the same operations.
    #[inline(always)]
    fn torques_at(&self, t: f64) -> Pair {
        let r = &self.inputs;
        let start = Pair::new(r.start.motor, r.start.load);
        let rate = Pair::new(r.rate.motor, r.rate.load);
        start + rate * Pair::splat(t - r.t0)
    }

    /// `OdeSystem::rhs`, out of line: for the integrator's occasional evaluations.
    #[inline(never)]
    fn rhs_out_of_line(&self, t: f64, y: &[f64; N_STATES], dydt: &mut [f64; N_STATES]) {
        <Self as OdeSystem<N_STATES>>::rhs(self, t, y, dydt)
    }

    /// The right-hand side with friction off its common path, out of line.
    #[cold]
    #[inline(never)]
    fn friction_rhs_apart(
        &self,
        t: f64,
        y: &[f64; N_STATES],
        torques: Pair,
        dydt: &mut [f64; N_STATES],
    ) -> f64 {
        self.model.friction_rhs(&self.branches, t, y, torques, dydt)
    }

    /// The contact modes the system is in.
    pub fn modes(&self) -> ContactModes {
        self.modes
    }

    /// The spur lines of the friction the system holds.
    pub fn spur(&self) -> [SpurLines; 2] {
        self.branches.spur
    }
}

impl<const E: usize, const F: bool> OdeSystem<N_STATES> for GearSystem<'_, E, F> {
    const N_EVENTS: usize = E;
    /// With friction the right-hand side is inlined once, into the stages' loop
    /// (docs/decisions.md, "Friction").
    const STAGES_IN_A_LOOP: bool = F;

    /// Inlined into the integrator's stages, so that its AVX variant covers it too.
    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64; N_STATES], dydt: &mut [f64; N_STATES]) {
        let torques = self.torques_at(t);
        let loss = if F {
            if self.model.rolls_forward(y) {
                self.model
                    .rhs_with::<true, true>(&self.branches, t, y, torques, dydt)
            } else {
                self.friction_rhs_apart(t, y, torques, dydt)
            }
        } else {
            self.model
                .rhs_with::<false, false>(&self.branches, t, y, torques, dydt)
        };
        if F {
            // Kept for `observe`: the last evaluation of an accepted step is at its end.
            self.last_rhs.set((t, y[N_DOF], loss));
        }
    }

    /// Out of line (`rhs_out_of_line`): one copy per system, not one per call site.
    #[inline(always)]
    fn rhs_apart(&self, t: f64, y: &[f64; N_STATES], dydt: &mut [f64; N_STATES]) {
        self.rhs_out_of_line(t, y, dydt)
    }

    #[inline]
    fn events(&self, t: f64, y: &[f64; N_STATES], g: &mut [f64]) {
        self.model.switching_functions(t, y, self.modes, g);
        if E > N_SWITCHES {
            let spur = &self.branches.spur;
            self.model
                .friction_switching(t, y, spur, &mut g[N_SWITCHES..]);
        }
    }

    /// The deflection thresholds move at delta_dot; the rate of the contact force is not
    /// computed (it needs the accelerations). Inlined into the stepping loop, which calls
    /// it once per step (and so into its AVX variant).
    #[inline(always)]
    fn events_and_rates(&self, t: f64, y: &[f64; N_STATES], g: &mut [f64], rates: &mut [f64]) {
        let rate = self
            .model
            .switching_functions_and_rates(t, y, self.modes, g);
        for (i, r) in rate.into_iter().enumerate() {
            let base = SWITCHES_PER_HELIX * i;
            rates[base + SWITCH_DRIVE] = r;
            rates[base + SWITCH_BACK] = r;
            rates[base + SWITCH_PUSH] = f64::NAN;
        }
        if E > N_SWITCHES {
            let spur = &self.branches.spur;
            self.model
                .friction_switching(t, y, spur, &mut g[N_SWITCHES..]);
            rates[N_SWITCHES..].fill(f64::NAN);
        }
    }

    /// The deflections depend on the coordinates only; the contact force of
    /// `noTension` and a spur gear's pitch point (the speeds) on the velocities too.
    fn event_states(&self) -> usize {
        if (E > N_SWITCHES && self.model.spur_friction())
            || self.model.params().contact_law == ContactLaw::NoTension
        {
            N_STATES
        } else {
            N_DOF
        }
    }

    fn observes(&self) -> bool {
        self.work.is_some()
    }

    /// The trapezoidal rule over each observed span, its start's powers kept from the
    /// end of the span before (`losses::trapezoid`).
    fn observe(
        &mut self,
        a: f64,
        b: f64,
        y_end: &[f64; N_STATES],
        state_at: &dyn Fn(f64) -> [f64; N_STATES],
    ) {
        let (model, branches, inputs) = (self.model, &self.branches, &self.inputs);
        let start = match self.last_power {
            Some((t, p)) if t == a => p,
            _ => model.power_pair(branches, a, &state_at(a), inputs.at(a).motor),
        };
        let (t_rhs, key, loss) = self.last_rhs.get();
        let end = if t_rhs == b && key == y_end[N_DOF] {
            (loss, model.input_power(y_end, inputs.at(b).motor))
        } else {
            model.power_pair(branches, b, y_end, inputs.at(b).motor)
        };
        self.last_power = Some((b, end));
        let w = trapezoid(a, b, start, end);
        if let Some(work) = self.work.as_mut() {
            work.loss += w.loss;
            work.input += w.input;
        }
    }

    /// The contact force of `noTension` is a switching function only in contact: it is
    /// redefined where a helix's mode changes.
    fn switch(&mut self, t: f64, y: &[f64; N_STATES], events: &[Event]) -> Option<u32> {
        let mut changed = None;
        let friction = events
            .iter()
            .filter(|e| e.index >= N_SWITCHES)
            .fold(0u32, |bits, e| bits | 1 << (e.index - N_SWITCHES));
        if friction != 0 {
            // The lines of a spur helix move on; no function is redefined by it.
            let spur = self.branches.spur;
            self.branches.spur = self.model.spur_switched(t, y, spur, friction);
            if self.branches.spur != spur {
                changed = Some(0);
            }
        }
        if let Some(push) =
            self.model
                .switched_modes(&mut self.modes, &mut self.changes, t, y, events)
        {
            self.branches = Branches {
                spur: self.branches.spur,
                ..self.model.branches(self.modes)
            };
            changed = Some(changed.unwrap_or(0) | push);
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, Torques};

    /// `GearSystem::rhs` computes the torque ramp on a pair: the bits of `TorqueRamp::at`.
    #[test]
    fn system_rhs_is_the_models_under_a_ramp() {
        let model = GearModel::new(Params::default()).unwrap();
        let start = Torques {
            motor: 310.0,
            load: 905.0,
        };
        let y = model.initial_state(start).unwrap();
        let ramp = TorqueRamp {
            t0: 0.3,
            start,
            rate: Torques {
                motor: -1.7e3,
                load: 2.9e4,
            },
        };
        let sys = GearSystem::new(&model, ramp, 0.3, &y);
        for t in [0.3, 0.3001234, 0.31] {
            let (mut a, mut b) = ([0.0; N_STATES], [0.0; N_STATES]);
            sys.rhs(t, &y, &mut a);
            model.rhs_in(sys.modes(), t, &y, ramp.at(t), &mut b);
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "t = {t}");
        }
    }
}
