//! The mesh of one helix (docs/model.md section 3): the one law of stiffness, excitation,
//! deflection and force that the right-hand side, the outputs and the switching functions
//! (`modes.rs`) all use.

use super::modes::Branches;
pub use super::modes::{
    ContactMode, ContactModes, N_SWITCHES, SWITCHES_PER_HELIX, SWITCH_BACK, SWITCH_DRIVE,
    SWITCH_PUSH,
};
use super::trig;
use super::{GearModel, GEAR, N_DOF, N_STATES, PINION, ROTATION, TRANSLATION_Y, TRANSLATION_Z};
use crate::pair::Pair;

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
        self.meshes_in(t, y, &self.branches(modes))
    }

    /// `meshes` out of line: for the paths that run at a start, a restart or a switch,
    /// not in every stage (a copy of the mesh less in each of them).
    #[inline(never)]
    pub fn meshes_cold(&self, t: f64, y: &[f64; N_STATES], modes: ContactModes) -> Meshes {
        self.meshes(t, y, modes)
    }

    /// `meshes` with the modes' branches `b` (`branches`).
    #[inline(always)]
    pub(super) fn meshes_in(&self, t: f64, y: &[f64; N_STATES], b: &Branches) -> Meshes {
        let c = &self.coeffs;
        let (k, e, de) = self.excitations(t, y);
        let stiffness = Pair::from_array(k);
        let damping = if c.varying_k {
            (self.lanes.cm * stiffness).sqrt()
        } else {
            self.lanes.c0
        };
        let (u, delta, rate) = self.deflections_with(y, e, de);
        let f = Pair::from_array(b.spring) * (delta - Pair::from_array(b.offset));
        let kelvin_voigt = stiffness * f + damping * rate;
        let force = Pair::from_array(b.active) * kelvin_voigt;
        let (damping, u, delta, rate) = (
            damping.to_array(),
            u.to_array(),
            delta.to_array(),
            rate.to_array(),
        );
        let (f, kelvin_voigt, force) = (f.to_array(), kelvin_voigt.to_array(), force.to_array());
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
        self.excitations_with(t, || self.phases(t, y))
    }

    /// `excitations` with the mesh phases and their rates from `phases` (called only
    /// under the `angle` phase).
    #[inline(always)]
    pub(super) fn excitations_with(
        &self,
        t: f64,
        phases: impl FnOnce() -> ([f64; 2], [f64; 2]),
    ) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let c = &self.coeffs;
        let h = &c.helix;
        // `iso6336` (c.iso) implies a varying stiffness: tested only on the branches that
        // vary it, so that `given` keeps its branches as they were.
        if c.time_phase && (c.te || c.varying_k) {
            // One sin_cos for both helices.
            let sc = trig::sin_cos(c.w_h * t);
            if c.iso {
                let (s, co) = (Pair::splat(sc.0), Pair::splat(sc.1));
                return self.contact_line_excitations(s, co, Pair::splat(c.w_h));
            }
            let (k0, e0, de0) = self.excitation(0, sc, c.w_h);
            let (k1, e1, de1) = self.excitation(1, sc, c.w_h);
            return ([k0, k1], [e0, e1], [de0, de1]);
        }
        let (phase, dphase) = phases();
        if c.te {
            let (s, co) = trig::sin_cos2(phase);
            if c.iso {
                let (s, co) = (Pair::from_array(s), Pair::from_array(co));
                return self.contact_line_excitations(s, co, Pair::from_array(dphase));
            }
            let (k0, e0, de0) = self.excitation(0, (s[0], co[0]), dphase[0]);
            let (k1, e1, de1) = self.excitation(1, (s[1], co[1]), dphase[1]);
            ([k0, k1], [e0, e1], [de0, de1])
        } else if c.varying_k {
            let l = &self.lanes;
            let (s, co) = trig::sin_cos_pair(Pair::from_array(phase) + l.phi_k);
            let k = if c.iso {
                self.contact_line_stiffness(s, co)
            } else {
                l.k_mn + l.k_ma * s
            };
            (k.to_array(), l.e_m.to_array(), [0.0; 2])
        } else {
            ([c.k_mn; 2], [h[0].e_m, h[1].e_m], [0.0; 2])
        }
    }

    /// `iso6336` (docs/model.md section 11) from sin and cos of the phase phi_i (`s`, `co`)
    /// and its rate: k_i = K_mean L(phi_i + phi_k,i) / L_mean and the transmission error,
    /// both by the addition theorems.
    #[inline(always)]
    fn contact_line_excitations(
        &self,
        s: Pair,
        co: Pair,
        dphi: Pair,
    ) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let l = &self.lanes;
        let sk = s * l.cos_k + co * l.sin_k;
        let ck = co * l.cos_k - s * l.sin_k;
        let k = self.contact_line_stiffness(sk, ck).to_array();
        if self.coeffs.te {
            let se = s * l.cos_e + co * l.sin_e;
            let ce = co * l.cos_e - s * l.sin_e;
            (
                k,
                (l.e_m + l.e_a * se).to_array(),
                (l.e_a * ce * dphi).to_array(),
            )
        } else {
            (k, l.e_m.to_array(), [0.0; 2])
        }
    }

    /// K_mean (1 + sum_k a_k cos(k psi) + b_k sin(k psi)) from sin and cos of psi, both
    /// helices, with no further trigonometry: cos(k psi) and sin(k psi) by the Chebyshev
    /// recurrence x_(k+1) = 2 cos(psi) x_k - x_(k-1). Up to 8 harmonics (the default) the
    /// recurrence is applied once, to the coefficients (`ContactLines::polynomials`), and
    /// k = P(cos) + sin Q(cos) is two polynomials evaluated by Estrin's scheme: short in
    /// latency, the right-hand side's chain of dependent evaluations runs through it.
    /// Beyond, Clenshaw's form of the recurrence over the harmonics (`clenshaw`)
    /// (docs/decisions.md, "ISO 6336 stiffness").
    #[inline(always)]
    pub(super) fn contact_line_stiffness(&self, s1: Pair, c1: Pair) -> Pair {
        let l = &self.lanes;
        if l.polynomial {
            let (p, q) = (&l.p, &l.q);
            let x2 = c1 * c1;
            let x4 = x2 * x2;
            let x8 = x4 * x4;
            let pf0 = (p[0] + p[1] * c1) + (p[2] + p[3] * c1) * x2;
            let pf1 = (p[4] + p[5] * c1) + (p[6] + p[7] * c1) * x2;
            let qf0 = (q[0] + q[1] * c1) + (q[2] + q[3] * c1) * x2;
            let qf1 = (q[4] + q[5] * c1) + (q[6] + q[7] * c1) * x2;
            let big_p = (pf0 + pf1 * x4) + p[8] * x8;
            let big_q = qf0 + qf1 * x4;
            return big_p + s1 * big_q;
        }
        self.clenshaw_stiffness(s1, c1)
    }

    /// `contact_line_stiffness` beyond 8 harmonics, out of line and cold: the unrolled
    /// series inlined in every evaluation of the mesh took some 140 KB of the library
    /// (docs/decisions.md, "A stiff-aware integrator, 3", "Binary size").
    #[cold]
    #[inline(never)]
    fn clenshaw_stiffness(&self, s1: Pair, c1: Pair) -> Pair {
        let l = &self.lanes;
        let (u1, u2, v1) = match l.pairs {
            ..=8 => clenshaw::<8>(&l.series, c1),
            _ => clenshaw::<16>(&l.series, c1),
        };
        l.k_mn + ((c1 * u1 - u2) + s1 * v1)
    }

    /// The deflections delta_i and their rates alone (what the thresholds' switching
    /// functions need): the stiffness is computed only when the transmission error
    /// shares its trigonometry.
    #[inline(always)]
    pub(super) fn deflections(&self, t: f64, y: &[f64; N_STATES]) -> ([f64; 2], [f64; 2]) {
        let c = &self.coeffs;
        let (e, de) = if c.te {
            let (_, e, de) = self.excitations(t, y);
            (e, de)
        } else {
            ([c.helix[0].e_m, c.helix[1].e_m], [0.0; 2])
        };
        let (_, delta, rate) = self.deflections_with(y, e, de);
        (delta.to_array(), rate.to_array())
    }

    /// Transverse displacement u_i, normal deflection delta_i and its rate, from the
    /// transmission error e_i and its rate.
    #[inline(always)]
    fn deflections_with(
        &self,
        y: &[f64; N_STATES],
        e: [f64; 2],
        de: [f64; 2],
    ) -> (Pair, Pair, Pair) {
        let (p, g, v) = (PINION, GEAR, N_DOF);
        let (ty, tz, th) = (TRANSLATION_Y, TRANSLATION_Z, ROTATION);
        let q =
            |base: [usize; 2], offset: usize| Pair::gather(y, [base[0] + offset, base[1] + offset]);
        let l = &self.lanes;
        let (rb, rb_g, cos_b, ssb) = (l.rb, l.rb_g, l.cos_b, l.ssb);
        let u = q(p, ty) + rb * q(p, th) - q(g, ty) - rb_g * q(g, th);
        let du = q(p, v + ty) + rb * q(p, v + th) - q(g, v + ty) - rb_g * q(g, v + th);
        let delta = cos_b * u + ssb * (q(p, tz) - q(g, tz)) - Pair::from_array(e);
        let rate = cos_b * du + ssb * (q(p, v + tz) - q(g, v + tz)) - Pair::from_array(de);
        (u, delta, rate)
    }

    /// Mesh phases phi_i and their rates, both helices (docs/model.md section 3).
    #[inline(always)]
    pub(super) fn phases(&self, t: f64, y: &[f64; N_STATES]) -> ([f64; 2], [f64; 2]) {
        let c = &self.coeffs;
        if c.time_phase {
            ([c.w_h * t; 2], [c.w_h; 2])
        } else {
            let th = [PINION[0] + ROTATION, PINION[1] + ROTATION];
            let z_p = self.lanes.z_p;
            let rates = [N_DOF + th[0], N_DOF + th[1]];
            (
                (z_p * Pair::gather(y, th)).to_array(),
                (z_p * Pair::gather(y, rates)).to_array(),
            )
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

    /// The normal forces of both helices in `modes`: what the right-hand side applies and
    /// the outputs report.
    #[inline(always)]
    pub fn mesh_forces(&self, modes: ContactModes, t: f64, y: &[f64; N_STATES]) -> [f64; 2] {
        self.meshes(t, y, modes).force
    }

    /// Stiffness, transmission error and its rate of both helices (`excitations`).
    pub(super) fn excitations_of(
        &self,
        t: f64,
        y: &[f64; N_STATES],
    ) -> ([f64; 2], [f64; 2], [f64; 2]) {
        self.excitations(t, y)
    }

    /// The mesh of helix `i` (0 left, 1 right) in the modes its state lies in.
    pub fn mesh(&self, i: usize, t: f64, y: &[f64; N_STATES]) -> MeshState {
        self.meshes(t, y, self.modes_of(t, y)).helix(i)
    }
}

/// The speeds of the pinion and gear halves, lane j = helix j (rad/s).
#[inline(always)]
pub(super) fn wheel_speeds(y: &[f64; N_STATES]) -> (Pair, Pair) {
    let v = N_DOF + ROTATION;
    (
        Pair::gather(y, [v + PINION[0], v + PINION[1]]),
        Pair::gather(y, [v + GEAR[0], v + GEAR[1]]),
    )
}

/// Clenshaw's recurrence over the first `P` pairs of harmonics of `series` (see
/// `contact_line_stiffness`): (u_1, u_2, v_1).
#[inline(always)]
fn clenshaw<const P: usize>(series: &[[(Pair, Pair); 2]], c1: Pair) -> (Pair, Pair, Pair) {
    let two_c = c1 + c1;
    let zero = Pair::splat(0.0);
    let (mut u1, mut u2, mut v1, mut v2) = (zero, zero, zero, zero);
    for h in series[..P].iter().rev() {
        let u_hi = (h[1].0 - u2) + two_c * u1;
        let v_hi = (h[1].1 - v2) + two_c * v1;
        let u_lo = (h[0].0 - u1) + two_c * u_hi;
        let v_lo = (h[0].1 - v1) + two_c * v_hi;
        (u1, u2, v1, v2) = (u_lo, u_hi, v_lo, v_hi);
    }
    (u1, u2, v1)
}
