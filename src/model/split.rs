//! The model as a semilinear system for the exponential integrator (docs/model.md
//! section 9, "The exponential method"): y' = L y + D n(t, R y) in held contact modes.
//! L: the coordinates' rows, the supports, the couplings, their dampers, and each
//! helix's mesh at its mean stiffness K_mean and damping c_0 where its mode has a
//! spring. D: each helix's force rows (the mesh's rest), the torques' and gravity's.
//! R: each helix's deflection without the transmission error, its rate, and the
//! pinion half's angle and speed (the mesh phase under `meshPhase = angle`).

use super::mesh::N_SWITCHES;
use super::modes::Branches;
use super::trig;
use super::GearSystem;
use super::{
    ContactMode, ContactModes, GearModel, ModeChange, TorqueRamp, N_DOF, N_STATES, PINION, ROTATION,
};
use crate::pair::Pair;
use crate::solver::exponential::{Semilinear, Splitting};
use crate::solver::Event;
use crate::solver::OdeSystem;

/// Readings: delta_0, delta_1 (without e), their rates, theta_p0, theta_p1, their rates.
pub const N_READINGS: usize = 8;
/// Inputs: the mesh forces' rest of each helix, the motor and load torques, gravity (1).
pub const N_INPUTS: usize = 5;

/// The model under a torque ramp, as a semilinear system whose contact modes change at
/// located switches (`Semilinear::switch`, as `GearSystem::switch`).
#[derive(Clone, Debug)]
pub struct MeshInputs<'a> {
    pub model: &'a GearModel,
    pub inputs: TorqueRamp,
    modes: ContactModes,
    branches: Branches,
    /// The mode changes since this system was made, in order.
    pub changes: Vec<ModeChange>,
    /// The mesh's part in L: active spring K_mean and active c_0 of each helix.
    linear_stiffness: Pair,
    linear_damping: Pair,
    /// The same model as `dopri5`'s system in the same modes, for the whole right-hand
    /// side (`Semilinear::rhs`) through its one out-of-line copy.
    whole: GearSystem<'a>,
}

impl GearModel {
    /// The semilinear form of the model (`MeshInputs`) starting in `modes`. L holds each
    /// helix's mesh in contact (K_mean, c_0) whatever the modes: a mode without a spring
    /// or a damper takes it back through its input, so that L and its modal form stay
    /// the same across switches.
    pub fn semilinear(
        &self,
        modes: ContactModes,
        inputs: TorqueRamp,
    ) -> (Splitting<N_STATES, N_READINGS, N_INPUTS>, MeshInputs<'_>) {
        let sys = self.mesh_inputs(modes, inputs);
        let (ks, cs) = (
            sys.linear_stiffness.to_array(),
            sys.linear_damping.to_array(),
        );
        let mut linear = self.support_jacobian();
        let v = N_DOF;
        let mut directions = [[0.0; N_STATES]; N_INPUTS];
        let mut readings = [[0.0; N_STATES]; N_READINGS];
        for i in 0..2 {
            let grad = self.deflection_gradient(i);
            for (row, a) in self.mesh_force_rows(i) {
                directions[i][v + row] = a;
                for (col, g) in grad.iter().enumerate() {
                    linear[v + row][col] += a * ks[i] * g;
                    linear[v + row][v + col] += a * cs[i] * g;
                }
            }
            readings[i][..N_DOF].copy_from_slice(&grad);
            readings[2 + i][N_DOF..].copy_from_slice(&grad);
            readings[4 + i][PINION[i] + ROTATION] = 1.0;
            readings[6 + i][N_DOF + PINION[i] + ROTATION] = 1.0;
        }
        // The torques' and gravity's directions: the right-hand side at rest with every
        // helix separated (no mesh force), per unit torque.
        let at_rest = |motor: f64, load: f64| {
            let mut dy = [0.0; N_STATES];
            let separated = [ContactMode::Separated; 2];
            let b = Branches {
                active: [0.0; 2],
                ..self.branches(separated)
            };
            // Through the system's one out-of-line copy of the right-hand side.
            let torques = TorqueRamp::constant(super::Torques { motor, load });
            GearSystem::with_branches(self, torques, separated, b).rhs_apart(
                0.0,
                &[0.0; N_STATES],
                &mut dy,
            );
            dy
        };
        let gravity = at_rest(0.0, 0.0);
        let motor = at_rest(1.0, 0.0);
        let load = at_rest(0.0, 1.0);
        for r in 0..N_STATES {
            directions[2][r] = motor[r] - gravity[r];
            directions[3][r] = load[r] - gravity[r];
            directions[4][r] = gravity[r];
        }
        let split = Splitting {
            linear,
            readings,
            directions,
        };
        (split, sys)
    }

    /// The inputs of the semilinear form alone (`semilinear`), without its constant
    /// matrices: for each call of an integrator that keeps them.
    pub fn mesh_inputs(&self, modes: ContactModes, inputs: TorqueRamp) -> MeshInputs<'_> {
        let contact = self.branches([ContactMode::Drive; 2]);
        let (active, spring) = (
            Pair::from_array(contact.active),
            Pair::from_array(contact.spring),
        );
        MeshInputs {
            model: self,
            inputs,
            modes,
            branches: self.branches(modes),
            changes: Vec::new(),
            linear_stiffness: active * spring * Pair::splat(self.coeffs.k_mn),
            linear_damping: active * Pair::splat(self.coeffs.c0),
            whole: GearSystem::with_modes(self, inputs, modes, self.no_spur_lines()),
        }
    }

    /// The spur lines the right-hand side takes without friction (they act only through
    /// it, which the exponential method refuses).
    fn no_spur_lines(&self) -> [super::SpurLines; 2] {
        self.spur_lines_of(0.0, &[0.0; N_STATES])
    }
}

impl MeshInputs<'_> {
    /// The deflections, their rates, the Kelvin-Voigt forces and the mesh forces' rests
    /// (the inputs 0 and 1) at `t` from the readings `r`.
    #[inline(always)]
    fn mesh_at(&self, t: f64, r: &[f64; N_READINGS]) -> (Pair, Pair, Pair, Pair) {
        let m = self.model;
        let (c, l, b) = (&m.coeffs, &m.lanes, &self.branches);
        let (th, dth) = (Pair::new(r[4], r[5]), Pair::new(r[6], r[7]));
        let (stiffness, e, de) = if c.te && !c.iso && !c.time_phase {
            // The default excitation on the helices' lanes throughout (`excitation` of
            // each helix, the same terms): the stages' chain of dependences is short.
            let (s, co) = trig::sin_cos_pair(l.z_p * th);
            let sk = s * l.cos_k + co * l.sin_k;
            let se = s * l.cos_e + co * l.sin_e;
            let ce = co * l.cos_e - s * l.sin_e;
            (
                l.k_mn + l.k_ma * sk,
                l.e_m + l.e_a * se,
                l.e_a * ce * (l.z_p * dth),
            )
        } else {
            excitations_apart(m, t, l.z_p * th, l.z_p * dth)
        };
        let damping = if c.varying_k {
            (l.cm * stiffness).sqrt()
        } else {
            l.c0
        };
        let (delta_lin, rate_lin) = (Pair::new(r[0], r[1]), Pair::new(r[2], r[3]));
        let delta = delta_lin - e;
        let rate = rate_lin - de;
        let f = Pair::from_array(b.spring) * (delta - Pair::from_array(b.offset));
        let kelvin_voigt = stiffness * f + damping * rate;
        let force = Pair::from_array(b.active) * kelvin_voigt;
        let rest = force - (self.linear_stiffness * delta_lin + self.linear_damping * rate_lin);
        (delta, rate, kelvin_voigt, rest)
    }

    /// The inputs from the mesh forces' rests at `t`: theirs, the torques, gravity (1).
    #[inline(always)]
    fn inputs_from(&self, t: f64, rest: Pair) -> [f64; N_INPUTS] {
        let [r0, r1] = rest.to_array();
        let torques = self.inputs.at(t);
        [r0, r1, torques.motor, torques.load, 1.0]
    }

    /// The contact modes the system is in.
    pub fn modes(&self) -> ContactModes {
        self.modes
    }
}

/// The stiffness and the transmission error off the default excitation (the ISO
/// stiffness, the time phase, no transmission error), out of line: each of the method's
/// evaluations of the mesh would otherwise carry a copy.
#[inline(never)]
fn excitations_apart(m: &GearModel, t: f64, phase: Pair, phase_rate: Pair) -> (Pair, Pair, Pair) {
    let (k, e, de) = m.excitations_with(t, || (phase.to_array(), phase_rate.to_array()));
    (
        Pair::from_array(k),
        Pair::from_array(e),
        Pair::from_array(de),
    )
}

impl Semilinear<N_STATES, N_READINGS, N_INPUTS> for MeshInputs<'_> {
    const N_EVENTS: usize = N_SWITCHES;

    /// The model's own right-hand side in the modes held.
    fn rhs(&self, t: f64, y: &[f64; N_STATES], dy: &mut [f64; N_STATES]) {
        self.whole.rhs_apart(t, y, dy);
    }

    /// `GearModel::switching_functions` from the readings.
    fn events(&self, t: f64, r: &[f64; N_READINGS], g: &mut [f64]) {
        let (delta, _, kelvin_voigt, _) = self.mesh_at(t, r);
        self.model
            .switching_from(self.modes, delta.to_array(), kelvin_voigt.to_array(), g);
    }

    /// One evaluation of the mesh for both.
    #[inline(always)]
    fn inputs_and_events(
        &self,
        t: f64,
        r: &[f64; N_READINGS],
        n: &mut [f64; N_INPUTS],
        g: &mut [f64],
    ) {
        let (delta, _, kelvin_voigt, rest) = self.mesh_at(t, r);
        self.model
            .switching_from(self.modes, delta.to_array(), kelvin_voigt.to_array(), g);
        *n = self.inputs_from(t, rest);
    }

    /// `GearSystem::switch`: each helix's next mode after its crossed functions.
    fn switch(&mut self, t: f64, y: &[f64; N_STATES], events: &[Event]) -> Option<u32> {
        let changed = self
            .model
            .switched_modes(&mut self.modes, &mut self.changes, t, y, events);
        if changed.is_some() {
            self.branches = self.model.branches(self.modes);
            self.whole = GearSystem::with_modes(
                self.model,
                self.inputs,
                self.modes,
                self.model.no_spur_lines(),
            );
        }
        changed
    }

    /// The mesh forces' rests; the torques too under a ramp.
    fn varying_inputs(&self) -> usize {
        let rate = self.inputs.rate;
        if rate.motor == 0.0 && rate.load == 0.0 {
            2
        } else {
            N_INPUTS
        }
    }

    #[inline(always)]
    fn inputs(&self, t: f64, r: &[f64; N_READINGS], n: &mut [f64; N_INPUTS]) {
        let (_, _, _, rest) = self.mesh_at(t, r);
        *n = self.inputs_from(t, rest);
    }
}
