//! The mesh of one helix (docs/model.md section 3): the one law of stiffness, excitation,
//! deflection, force and switching functions that the right-hand side, the outputs and
//! the events all use, with the contact mode as the model's discrete state.

use super::trig::{self, lanes};
use super::{ContactLaw, GearModel, GEAR, N_DOF, N_STATES, PINION, ROTATION, TRANSLATION_Y, TRANSLATION_Z};

/// Hand sign s_i of helix i (0 = left: +1, 1 = right: -1).
pub const HAND: [f64; 2] = [1.0, -1.0];

/// Dead-zone backlash function f(delta) with half backlash `b` (docs/model.md section 3):
/// `delta - b` in drive-side contact, `0` while the teeth are separated, `delta + b` in
/// back-side contact. The model itself takes the branch from the contact mode, never
/// from the sign of a trial state; this is the function of the state alone.
#[inline(always)]
pub fn dead_zone(delta: f64, b: f64) -> f64 {
    if delta > b {
        delta - b
    } else if delta < -b {
        delta + b
    } else {
        0.0
    }
}

/// Contact state of a mesh deflection: 1 drive side (delta > b), -1 back side
/// (delta < -b), 0 separated (|delta| <= b, the boundary belongs to the separated state,
/// where f is zero either way).
#[inline(always)]
pub fn contact_state(delta: f64, b: f64) -> i32 {
    if delta > b {
        1
    } else if delta < -b {
        -1
    } else {
        0
    }
}

/// The contact mode of one helix: the discrete state of the hybrid model
/// (docs/model.md section 3, "Contact modes"). It selects the branch of the dead zone,
/// of the damping and of the clipping, and stays fixed within an integration step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ContactMode {
    /// Drive-side contact: f = delta - b_n.
    #[default]
    Drive,
    /// Teeth separated: no spring force (`paper` keeps its damping force).
    Separated,
    /// Back-side contact: f = delta + b_n.
    Back,
    /// `noTension` only: delta > b_n but the Kelvin-Voigt force would pull, so none acts.
    DriveReleased,
    /// `noTension` only: delta < -b_n but the Kelvin-Voigt force would pull.
    BackReleased,
}

/// The modes of both helices, [left, right].
pub type ContactModes = [ContactMode; 2];

impl ContactMode {
    pub const ALL: [ContactMode; 5] = [
        ContactMode::Drive,
        ContactMode::Separated,
        ContactMode::Back,
        ContactMode::DriveReleased,
        ContactMode::BackReleased,
    ];

    /// The reported contact state (`mesh.*.contact`): 1 drive side, 0 no force from a
    /// contact (separated, or released by `noTension`), -1 back side.
    pub fn contact(self) -> i32 {
        match self {
            ContactMode::Drive => 1,
            ContactMode::Back => -1,
            _ => 0,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            ContactMode::Drive => "drive-side contact",
            ContactMode::Separated => "separated",
            ContactMode::Back => "back-side contact",
            ContactMode::DriveReleased => "released on the drive side (no tension)",
            ContactMode::BackReleased => "released on the back side (no tension)",
        }
    }

    /// A stable one-byte code, for saved states.
    pub fn code(self) -> u8 {
        match self {
            ContactMode::Drive => 1,
            ContactMode::Separated => 0,
            ContactMode::Back => 2,
            ContactMode::DriveReleased => 3,
            ContactMode::BackReleased => 4,
        }
    }

    pub fn from_code(code: u8) -> Option<ContactMode> {
        ContactMode::ALL.into_iter().find(|m| m.code() == code)
    }

    /// Whether a law can be in this mode at all.
    pub fn allowed(self, law: ContactLaw) -> bool {
        law == ContactLaw::NoTension
            || !matches!(self, ContactMode::DriveReleased | ContactMode::BackReleased)
    }

    /// The side of the dead zone: 1 at or beyond +b_n, -1 at or beyond -b_n, 0 inside.
    fn side(self) -> i32 {
        match self {
            ContactMode::Drive | ContactMode::DriveReleased => 1,
            ContactMode::Back | ContactMode::BackReleased => -1,
            ContactMode::Separated => 0,
        }
    }
}

impl std::fmt::Display for ContactMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The branch a mode selects: f = spring (delta - offset) and F = active F_kv, with
/// F_kv = k f + c delta_dot. Multiplying by exact 0 and 1 keeps the force of a mode
/// bit-identical to the branch written out.
#[derive(Clone, Copy, Debug)]
struct Branch {
    offset: f64,
    spring: f64,
    active: f64,
}

fn branch(law: ContactLaw, mode: ContactMode, b_n: f64) -> Branch {
    let contact = |offset| Branch {
        offset,
        spring: 1.0,
        active: 1.0,
    };
    match mode {
        ContactMode::Drive => contact(b_n),
        ContactMode::Back => contact(-b_n),
        ContactMode::Separated => Branch {
            offset: 0.0,
            spring: 0.0,
            active: if law == ContactLaw::Paper { 1.0 } else { 0.0 },
        },
        ContactMode::DriveReleased => Branch {
            active: 0.0,
            ..contact(b_n)
        },
        ContactMode::BackReleased => Branch {
            active: 0.0,
            ..contact(-b_n)
        },
    }
}

/// Switching functions per helix: index `SWITCHES_PER_HELIX * i + k` with k one of these.
pub const SWITCHES_PER_HELIX: usize = 3;
/// delta_i - b_n: crosses at drive-side impact and separation.
pub const SWITCH_DRIVE: usize = 0;
/// delta_i + b_n: crosses at back-side impact and separation.
pub const SWITCH_BACK: usize = 1;
/// F_kv,i in contact (`noTension` only; 1 otherwise): crosses where the tooth would pull.
pub const SWITCH_PUSH: usize = 2;
/// Number of switching functions of the model.
pub const N_SWITCHES: usize = 2 * SWITCHES_PER_HELIX;

/// The mesh of both helices at one instant, lane j = helix j.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Meshes {
    /// Mesh stiffness k_i (N/m) and damping c_i (N s/m).
    pub k: [f64; 2],
    pub c: [f64; 2],
    /// Transmission error e_i (m).
    pub e: [f64; 2],
    /// Transverse relative displacement u_i (the dynamic transmission error, m).
    pub u: [f64; 2],
    /// Normal deflection delta_i (m) and its rate (m/s).
    pub delta: [f64; 2],
    pub rate: [f64; 2],
    /// Dead-zone deflection of the mode's branch (m).
    pub f: [f64; 2],
    /// Kelvin-Voigt force of the mode's branch, k f + c delta_dot (N).
    pub kelvin_voigt: [f64; 2],
    /// Normal mesh force F_i (N).
    pub force: [f64; 2],
}

/// The state of one helix's mesh (lane `i` of `Meshes`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshState {
    pub k: f64,
    pub c: f64,
    pub e: f64,
    pub u: f64,
    pub delta: f64,
    pub rate: f64,
    pub f: f64,
    pub force: f64,
}

impl Meshes {
    pub fn helix(&self, i: usize) -> MeshState {
        MeshState {
            k: self.k[i],
            c: self.c[i],
            e: self.e[i],
            u: self.u[i],
            delta: self.delta[i],
            rate: self.rate[i],
            f: self.f[i],
            force: self.force[i],
        }
    }
}

impl GearModel {
    /// The mesh of both helices at time `t` in state `y`, with the branches of `modes`.
    /// The right-hand side's hot path: one `sin` per helix (one `sin_cos` with a
    /// transmission error), a `sqrt` only when the stiffness varies, no division.
    #[inline(always)]
    pub fn meshes(&self, t: f64, y: &[f64; N_STATES], modes: ContactModes) -> Meshes {
        let c = &self.coeffs;
        let (k, e, de) = self.excitations(t, y);
        let damping = if c.varying_k {
            lanes(|j| (c.cm * k[j]).sqrt())
        } else {
            [c.c0; 2]
        };
        let (u, delta, rate) = self.deflections_with(y, e, de);
        let b = [
            branch(c.contact_law, modes[0], c.b_n),
            branch(c.contact_law, modes[1], c.b_n),
        ];
        let f = lanes(|j| b[j].spring * (delta[j] - b[j].offset));
        let kelvin_voigt = lanes(|j| k[j] * f[j] + damping[j] * rate[j]);
        let force = lanes(|j| b[j].active * kelvin_voigt[j]);
        Meshes {
            k,
            c: damping,
            e,
            u,
            delta,
            rate,
            f,
            kelvin_voigt,
            force,
        }
    }

    /// Stiffness k_i, transmission error e_i and its rate, both helices.
    #[inline(always)]
    fn excitations(&self, t: f64, y: &[f64; N_STATES]) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let c = &self.coeffs;
        let h = &c.helix;
        if c.time_phase && (c.te || c.varying_k) {
            // One sin_cos for both helices.
            let sc = trig::sin_cos(c.w_h * t);
            let (k0, e0, de0) = self.excitation(0, sc, c.w_h);
            let (k1, e1, de1) = self.excitation(1, sc, c.w_h);
            return ([k0, k1], [e0, e1], [de0, de1]);
        }
        let phase = lanes(|j| self.phase(j, t, y).0);
        let dphase = lanes(|j| self.phase(j, t, y).1);
        if c.te {
            let (s, co) = trig::sin_cos2(phase);
            let (k0, e0, de0) = self.excitation(0, (s[0], co[0]), dphase[0]);
            let (k1, e1, de1) = self.excitation(1, (s[1], co[1]), dphase[1]);
            ([k0, k1], [e0, e1], [de0, de1])
        } else if c.varying_k {
            let s = trig::sin_cos2(lanes(|j| phase[j] + h[j].phi_k)).0;
            (
                lanes(|j| c.k_mn + c.k_ma * s[j]),
                [h[0].e_m, h[1].e_m],
                [0.0; 2],
            )
        } else {
            ([c.k_mn; 2], [h[0].e_m, h[1].e_m], [0.0; 2])
        }
    }

    /// The deflections delta_i and their rates alone (what the thresholds' switching
    /// functions need): the stiffness is computed only when the transmission error
    /// shares its trigonometry.
    #[inline(always)]
    fn deflections(&self, t: f64, y: &[f64; N_STATES]) -> ([f64; 2], [f64; 2]) {
        let c = &self.coeffs;
        let (e, de) = if c.te {
            let (_, e, de) = self.excitations(t, y);
            (e, de)
        } else {
            ([c.helix[0].e_m, c.helix[1].e_m], [0.0; 2])
        };
        let (_, delta, rate) = self.deflections_with(y, e, de);
        (delta, rate)
    }

    /// Transverse displacement u_i, normal deflection delta_i and its rate, from the
    /// transmission error e_i and its rate.
    #[inline(always)]
    fn deflections_with(
        &self,
        y: &[f64; N_STATES],
        e: [f64; 2],
        de: [f64; 2],
    ) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let c = &self.coeffs;
        let h = &c.helix;
        let (p, g, v) = (PINION, GEAR, N_DOF);
        let (ty, tz, th) = (TRANSLATION_Y, TRANSLATION_Z, ROTATION);
        let u = lanes(|j| y[p[j] + ty] + c.rb * y[p[j] + th] - y[g[j] + ty] - c.rb_g * y[g[j] + th]);
        let du = lanes(|j| {
            y[v + p[j] + ty] + c.rb * y[v + p[j] + th]
                - y[v + g[j] + ty]
                - c.rb_g * y[v + g[j] + th]
        });
        let delta = lanes(|j| c.cos_b * u[j] + h[j].ssb * (y[p[j] + tz] - y[g[j] + tz]) - e[j]);
        let rate = lanes(|j| {
            c.cos_b * du[j] + h[j].ssb * (y[v + p[j] + tz] - y[v + g[j] + tz]) - de[j]
        });
        (u, delta, rate)
    }

    /// Mesh phase phi_i and its rate (docs/model.md section 3).
    #[inline(always)]
    fn phase(&self, i: usize, t: f64, y: &[f64; N_STATES]) -> (f64, f64) {
        let c = &self.coeffs;
        if c.time_phase {
            (c.w_h * t, c.w_h)
        } else {
            let th = PINION[i] + ROTATION;
            (c.z_p * y[th], c.z_p * y[N_DOF + th])
        }
    }

    /// Stiffness k_i, transmission error e_i and its rate from sin and cos of the phase:
    /// sin(phi + phi_k) and sin, cos(phi + phi_e) by the addition theorems.
    #[inline(always)]
    fn excitation(&self, i: usize, (s, co): (f64, f64), dphi: f64) -> (f64, f64, f64) {
        let c = &self.coeffs;
        let h = &c.helix[i];
        let sk = s * h.cos_k + co * h.sin_k;
        if c.te {
            let se = s * h.cos_e + co * h.sin_e;
            let ce = co * h.cos_e - s * h.sin_e;
            (c.k_mn + c.k_ma * sk, h.e_m + h.e_a * se, h.e_a * ce * dphi)
        } else {
            (c.k_mn + c.k_ma * sk, h.e_m, 0.0)
        }
    }

    /// The mesh of helix `i` (0 left, 1 right) in the modes its state lies in.
    pub fn mesh(&self, i: usize, t: f64, y: &[f64; N_STATES]) -> MeshState {
        self.meshes(t, y, self.modes_of(t, y)).helix(i)
    }

    /// The modes a state lies in, from the state alone (at a start or a restart, where
    /// no switch history exists): the side of the dead zone, and for `noTension` the
    /// sign of the contact's Kelvin-Voigt force. The boundary |delta| = b_n belongs to
    /// the separated mode, where the spring force is zero either way.
    pub fn modes_of(&self, t: f64, y: &[f64; N_STATES]) -> ContactModes {
        let c = &self.coeffs;
        let contact = self.meshes(t, y, [ContactMode::Drive; 2]);
        let back = self.meshes(t, y, [ContactMode::Back; 2]);
        let mode = |j: usize| match contact_state(contact.delta[j], c.b_n) {
            1 if c.contact_law == ContactLaw::NoTension && contact.kelvin_voigt[j] < 0.0 => {
                ContactMode::DriveReleased
            }
            1 => ContactMode::Drive,
            -1 if c.contact_law == ContactLaw::NoTension && back.kelvin_voigt[j] > 0.0 => {
                ContactMode::BackReleased
            }
            -1 => ContactMode::Back,
            _ => ContactMode::Separated,
        };
        [mode(0), mode(1)]
    }

    /// Contact state of each helix in the modes its state lies in: 1 drive side, 0 no
    /// contact force, -1 back side.
    pub fn contact_states(&self, t: f64, y: &[f64; N_STATES]) -> [i32; 2] {
        self.modes_of(t, y).map(ContactMode::contact)
    }

    /// The switching functions in `modes` (docs/model.md section 3): per helix
    /// delta - b_n, delta + b_n, and for `noTension` in a contact mode the Kelvin-Voigt
    /// force (1 where it switches nothing).
    #[inline(always)]
    pub fn switching_functions(
        &self,
        t: f64,
        y: &[f64; N_STATES],
        modes: ContactModes,
        g: &mut [f64],
    ) {
        self.switching_functions_and_rates(t, y, modes, g);
    }

    /// `switching_functions`, returning the deflection rates (the rates of the two
    /// thresholds' functions) of both helices.
    #[inline(always)]
    pub fn switching_functions_and_rates(
        &self,
        t: f64,
        y: &[f64; N_STATES],
        modes: ContactModes,
        g: &mut [f64],
    ) -> [f64; 2] {
        let c = &self.coeffs;
        let no_tension = c.contact_law == ContactLaw::NoTension;
        let (delta, rate, kelvin_voigt) = if no_tension {
            let m = self.meshes(t, y, modes);
            (m.delta, m.rate, m.kelvin_voigt)
        } else {
            let (delta, rate) = self.deflections(t, y);
            (delta, rate, [1.0; 2])
        };
        for i in 0..2 {
            let base = SWITCHES_PER_HELIX * i;
            g[base + SWITCH_DRIVE] = delta[i] - c.b_n;
            g[base + SWITCH_BACK] = delta[i] + c.b_n;
            g[base + SWITCH_PUSH] = if no_tension && modes[i] != ContactMode::Separated {
                kelvin_voigt[i]
            } else {
                1.0
            };
        }
        rate
    }

    /// The mode of helix `i` after its switching functions `crossed` (bit k: function k
    /// of the helix, with `rising` bit k its direction) changed sign at time `t`, in state
    /// `y`. Crossing a threshold of the dead zone moves to the side it leads to; entering
    /// a contact under `noTension` starts released unless the contact pushes; a sign
    /// change of the contact force toggles the release.
    pub fn next_mode(
        &self,
        i: usize,
        mode: ContactMode,
        crossed: u32,
        rising: u32,
        t: f64,
        y: &[f64; N_STATES],
    ) -> ContactMode {
        let law = self.coeffs.contact_law;
        let bit = |k: usize| crossed & (1 << k) != 0;
        let up = |k: usize| rising & (1 << k) != 0;
        let mut side = mode.side();
        if bit(SWITCH_DRIVE) {
            side = if up(SWITCH_DRIVE) { 1 } else { side.min(0) };
        }
        if bit(SWITCH_BACK) {
            side = if up(SWITCH_BACK) { side.max(0) } else { -1 };
        }
        let drive_side = |released: bool| {
            if released {
                ContactMode::DriveReleased
            } else {
                ContactMode::Drive
            }
        };
        let back_side = |released: bool| {
            if released {
                ContactMode::BackReleased
            } else {
                ContactMode::Back
            }
        };
        if law != ContactLaw::NoTension {
            return match side {
                1 => ContactMode::Drive,
                -1 => ContactMode::Back,
                _ => ContactMode::Separated,
            };
        }
        let was_released = matches!(
            mode,
            ContactMode::DriveReleased | ContactMode::BackReleased
        );
        match side {
            0 => ContactMode::Separated,
            s if s == mode.side() => {
                // Same side: only the force's sign can have changed.
                if bit(SWITCH_PUSH) {
                    let pushes = if s > 0 {
                        up(SWITCH_PUSH)
                    } else {
                        !up(SWITCH_PUSH)
                    };
                    if s > 0 {
                        drive_side(!pushes)
                    } else {
                        back_side(!pushes)
                    }
                } else if s > 0 {
                    drive_side(was_released)
                } else {
                    back_side(was_released)
                }
            }
            s => {
                // A new contact: it pushes when its Kelvin-Voigt force does.
                let entering = if s > 0 {
                    ContactMode::Drive
                } else {
                    ContactMode::Back
                };
                let kv = self.meshes(t, y, [entering; 2]).kelvin_voigt[i];
                if s > 0 {
                    drive_side(!(kv > 0.0))
                } else {
                    back_side(!(kv < 0.0))
                }
            }
        }
    }
}
