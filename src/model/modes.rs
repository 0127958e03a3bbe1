//! The contact modes, the model's discrete state (docs/model.md section 3, "Contact
//! modes"): the branch each selects, the modes a state lies in, the switching functions
//! and the mode after a switch.

use super::friction::SpurLines;
use super::mesh::contact_state;
use super::{ContactLaw, GearModel, N_STATES};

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

    /// The contact mode on `side` (1 drive, -1 back), released or not.
    fn in_contact(side: i32, released: bool) -> ContactMode {
        match (side > 0, released) {
            (true, false) => ContactMode::Drive,
            (true, true) => ContactMode::DriveReleased,
            (false, false) => ContactMode::Back,
            (false, true) => ContactMode::BackReleased,
        }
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
pub(super) struct Branch {
    pub(super) offset: f64,
    pub(super) spring: f64,
    pub(super) active: f64,
}

pub(super) fn branch(law: ContactLaw, mode: ContactMode, b_n: f64) -> Branch {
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

/// The branches of both helices' modes as lanes (lane j = helix j), for the right-hand
/// side: a step evaluates it six times in modes that stay fixed, so `GearSystem` keeps
/// them with its modes instead of matching on the modes in every evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Branches {
    pub(super) offset: [f64; 2],
    pub(super) spring: [f64; 2],
    pub(super) active: [f64; 2],
    /// The lines of a spur gear's friction held since the last switch (docs/model.md
    /// section 12); unused otherwise.
    pub(super) spur: [SpurLines; 2],
}

impl GearModel {
    /// The branches of `modes` (`branch` of each helix).
    #[inline(always)]
    pub(super) fn branches(&self, modes: ContactModes) -> Branches {
        let c = &self.coeffs;
        let b = modes.map(|m| branch(c.contact_law, m, c.b_n));
        Branches {
            offset: [b[0].offset, b[1].offset],
            spring: [b[0].spring, b[1].spring],
            active: [b[0].active, b[1].active],
            spur: [SpurLines::default(); 2],
        }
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

impl GearModel {
    /// The modes a state lies in, from the state alone (at a start or a restart, where
    /// no switch history exists): the side of the dead zone, and for `noTension` the
    /// sign of the contact's Kelvin-Voigt force. The boundary |delta| = b_n belongs to
    /// the separated mode, where the spring force is zero either way.
    pub fn modes_of(&self, t: f64, y: &[f64; N_STATES]) -> ContactModes {
        let c = &self.coeffs;
        let no_tension = c.contact_law == ContactLaw::NoTension;
        let mode = |j: usize| {
            let delta = self.meshes_cold(t, y, [ContactMode::Separated; 2]).delta[j];
            match contact_state(delta, c.b_n) {
                0 => ContactMode::Separated,
                side => {
                    let branch = ContactMode::in_contact(side, false);
                    let kv = self.meshes_cold(t, y, [branch; 2]).kelvin_voigt[j];
                    ContactMode::in_contact(side, no_tension && kv * f64::from(side) < 0.0)
                }
            }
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
        self.switching_from(modes, delta, kelvin_voigt, g);
        rate
    }

    /// The switching functions in `modes` from the deflections and, for `noTension`, the
    /// Kelvin-Voigt forces (the exponential method's readings give them too,
    /// `split.rs`).
    #[inline(always)]
    pub(super) fn switching_from(
        &self,
        modes: ContactModes,
        delta: [f64; 2],
        kelvin_voigt: [f64; 2],
        g: &mut [f64],
    ) {
        let c = &self.coeffs;
        let no_tension = c.contact_law == ContactLaw::NoTension;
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
    }

    /// The modes after the contact switches among `events` (indices below `N_SWITCHES`;
    /// others ignored) at time `t`, state `y`: each helix's `next_mode`, the changes
    /// appended to `changes`. Returns None when no mode changed, else the mask of the
    /// redefined functions (the push function of each helix that changed).
    pub(super) fn switched_modes(
        &self,
        modes: &mut ContactModes,
        changes: &mut Vec<super::ModeChange>,
        t: f64,
        y: &[f64; N_STATES],
        events: &[crate::solver::Event],
    ) -> Option<u32> {
        let mut changed = None;
        for (i, mode) in modes.iter_mut().enumerate() {
            let (mut crossed, mut rising) = (0u32, 0u32);
            let helix = |e: &&crate::solver::Event| {
                e.index < N_SWITCHES && e.index / SWITCHES_PER_HELIX == i
            };
            for e in events.iter().filter(helix) {
                let k = e.index % SWITCHES_PER_HELIX;
                crossed |= 1 << k;
                if e.rising {
                    rising |= 1 << k;
                }
            }
            if crossed == 0 {
                continue;
            }
            let from = *mode;
            let to = self.next_mode(i, from, crossed, rising, t, y);
            if to != from {
                *mode = to;
                changes.push(super::ModeChange {
                    time: t,
                    helix: i,
                    from,
                    to,
                });
                let push = 1 << (SWITCHES_PER_HELIX * i + SWITCH_PUSH);
                changed = Some(changed.unwrap_or(0) | push);
            }
        }
        changed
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
        if side == 0 {
            return ContactMode::Separated;
        }
        let released = if law != ContactLaw::NoTension {
            false
        } else if side != mode.side() {
            // A new contact: it pushes when its Kelvin-Voigt force does.
            let entering = ContactMode::in_contact(side, false);
            let kv = self.meshes_cold(t, y, [entering; 2]).kelvin_voigt[i];
            let push = kv * f64::from(side);
            push.is_nan() || push <= 0.0
        } else if bit(SWITCH_PUSH) {
            // Same side: the force's sign changed; pushing is rising on the drive side.
            up(SWITCH_PUSH) != (side > 0)
        } else {
            matches!(mode, ContactMode::DriveReleased | ContactMode::BackReleased)
        };
        ContactMode::in_contact(side, released)
    }
}
