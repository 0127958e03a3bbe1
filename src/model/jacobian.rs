//! The derivatives the periodic orbits need (docs/orbits.md): the Jacobian of the
//! right-hand side in a contact mode held fixed, and the gradient and time derivative of
//! each switching function. Under `meshPhase = time` the right-hand side of a mode is
//! affine in the state (the stiffness, the damping and the transmission error depend on
//! time only), so its Jacobian is exact, depends on the time alone and is written out
//! term by term from the coefficients the right-hand side itself uses.

use super::mesh::{SWITCHES_PER_HELIX, SWITCH_BACK, SWITCH_DRIVE, SWITCH_PUSH};
use super::{
    ContactLaw, ContactModes, FrictionLaw, GearModel, GEAR, N_DOF, N_STATES, PINION, ROTATION,
};
use crate::math;

/// A 24 x 24 matrix, row-major: `j[r][c]` = d(dy_r) / d(y_c).
pub type StateMatrix = [[f64; N_STATES]; N_STATES];

impl GearModel {
    /// Whether the Jacobian and the switching gradients below are exact: the `time`
    /// mesh phase (under `angle` the stiffness depends on the pinion's angle, whose
    /// derivatives are not written out here).
    pub fn has_affine_modes(&self) -> bool {
        self.coeffs.time_phase
    }

    /// The gradient of the deflection delta_i (helix `i`) with respect to the 12
    /// coordinates (docs/model.md section 3); the same vector maps the velocities to the
    /// deflection rate.
    pub fn deflection_gradient(&self, i: usize) -> [f64; N_DOF] {
        let c = &self.coeffs;
        let mut g = [0.0; N_DOF];
        let (p, q) = (PINION[i], GEAR[i]);
        g[p] = c.cos_b;
        g[p + 1] = c.helix[i].ssb;
        g[p + 2] = c.cos_b * c.rb;
        g[q] = -c.cos_b;
        g[q + 1] = -c.helix[i].ssb;
        g[q + 2] = -c.cos_b * c.rb_g;
        g
    }

    /// The Jacobian of `rhs_in(modes, t, .)` with respect to the state, exact under the
    /// `time` mesh phase (`has_affine_modes`), where it does not depend on `y` without
    /// friction (`y` is then only passed to the mesh law, which reads the stiffness and
    /// damping at `t`); with the friction of `friction_in_jacobian` it has its torques'
    /// terms, which depend on the mesh force and the speeds in `y`.
    pub fn jacobian_in(&self, modes: ContactModes, t: f64, y: &[f64; N_STATES]) -> StateMatrix {
        let b = self.branches(modes);
        let m = self.meshes_in(t, y, &b);
        let v = N_DOF;
        let mut j = [[0.0; N_STATES]; N_STATES];
        for (k, row) in j.iter_mut().take(N_DOF).enumerate() {
            row[v + k] = 1.0;
        }
        // dF_i = active (k spring grad delta . dq + c grad delta . dv).
        for i in 0..2 {
            let grad = self.deflection_gradient(i);
            let (dq, dv) = (b.active[i] * b.spring[i] * m.k[i], b.active[i] * m.c[i]);
            for (row, a) in self.mesh_force_rows(i) {
                for (col, g) in grad.iter().enumerate() {
                    j[v + row][col] += a * dq * g;
                    j[v + row][v + col] += a * dv * g;
                }
            }
        }
        if self.friction_in_jacobian() {
            self.add_friction(
                &mut j,
                t,
                y,
                m.force,
                [0, 1].map(|i| b.active[i] * b.spring[i] * m.k[i]),
                [0, 1].map(|i| b.active[i] * m.c[i]),
            );
        }
        self.add_supports(&mut j);
        j
    }

    /// The acceleration rows (0..12 among the velocities) that helix `i`'s mesh force
    /// acts on and its coefficient in each (docs/model.md section 4).
    pub fn mesh_force_rows(&self, i: usize) -> [(usize, f64); 6] {
        let c = &self.coeffs;
        let h = &c.helix[i];
        [
            (PINION[i], c.a_py),
            (PINION[i] + 1, h.a_pz),
            (PINION[i] + 2, c.a_pth),
            (GEAR[i], c.a_gy),
            (GEAR[i] + 1, h.a_gz),
            (GEAR[i] + 2, c.a_gth),
        ]
    }

    /// The mesh force's derivatives of each helix in a mode held fixed (docs/orbits.md
    /// section 2): dF_i/dq = `.0` d_i and dF_i/dv = `.1` d_i, d_i the deflection gradient.
    pub fn mesh_force_derivatives_in(
        &self,
        modes: ContactModes,
        t: f64,
        y: &[f64; N_STATES],
    ) -> [(f64, f64); 2] {
        let b = self.branches(modes);
        let m = self.meshes_in(t, y, &b);
        [0, 1].map(|i| (b.active[i] * b.spring[i] * m.k[i], b.active[i] * m.c[i]))
    }

    /// The part of `jacobian_in` without the meshes and the friction: the coordinates'
    /// rows [0 I] and the supports and couplings, the same in every mode and at every time.
    pub fn support_jacobian(&self) -> StateMatrix {
        let mut j = [[0.0; N_STATES]; N_STATES];
        for (k, row) in j.iter_mut().take(N_DOF).enumerate() {
            row[N_DOF + k] = 1.0;
        }
        self.add_supports(&mut j);
        j
    }

    /// Adds the supports and couplings to `j` (and, under `torsionalOnly`, clears the
    /// locked coordinates' rows).
    fn add_supports(&self, j: &mut StateMatrix) {
        let (c, v) = (&self.coeffs, N_DOF);
        // Supports and couplings of each body, half i against its partner 1 - i.
        for (base, [ky, cy, kz, cz, klr, clr, kt]) in [
            (PINION, [c.kpy, c.cpy, c.kpz, c.cpz, c.kplr, c.cplr, c.kpt]),
            (GEAR, [c.kgy, c.cgy, c.kgz, c.cgz, c.kglr, c.cglr, c.kgt]),
        ] {
            for i in 0..2 {
                let (s, o) = (base[i], base[1 - i]);
                j[v + s][s] -= ky;
                j[v + s][v + s] -= cy;
                j[v + s + 1][s + 1] -= klr + kz;
                j[v + s + 1][o + 1] += klr;
                j[v + s + 1][v + s + 1] -= clr + cz;
                j[v + s + 1][v + o + 1] += clr;
                j[v + s + 2][s + 2] -= kt;
                j[v + s + 2][o + 2] += kt;
            }
        }
        if c.torsional_only {
            for b in [PINION[0], PINION[1], GEAR[0], GEAR[1]] {
                for r in [b, b + 1, v + b, v + b + 1] {
                    j[r] = [0.0; N_STATES];
                }
            }
        }
    }

    /// Whether `jacobian_in` has the friction's terms: `frictionLaw = constant` on a
    /// helical gear (docs/orbits.md section 2). Under `iso14179` the coefficient's
    /// derivatives, and for a spur gear the held lines, are not written out.
    pub fn friction_in_jacobian(&self) -> bool {
        let f = &self.friction;
        f.law == FrictionLaw::Constant && !f.spur
    }

    /// The friction torques' terms (docs/orbits.md section 2): T_fp,i = -mu |F_i| P_i on
    /// the pinion half's rotation, T_fg,i = mu |F_i| G_i on the gear half's, over their
    /// inertias; d|F_i| = sign(F_i) dF_i with dF_i = `dq`_i grad delta_i . dq +
    /// `dv`_i grad delta_i . dv, and the arms' derivatives in the half's speeds.
    fn add_friction(
        &self,
        j: &mut StateMatrix,
        t: f64,
        y: &[f64; N_STATES],
        force: [f64; 2],
        dq: [f64; 2],
        dv: [f64; 2],
    ) {
        let (c, v, mu) = (&self.coeffs, N_DOF, self.friction.mu);
        let sigma = self.line_coordinates(t, y);
        for i in 0..2 {
            let grad = self.deflection_gradient(i);
            let (wp, wg) = (v + PINION[i] + ROTATION, v + GEAR[i] + ROTATION);
            let arms = self.friction.helical_arms(sigma[i], y[wp], y[wg]);
            let f = force[i];
            let sign = if f > 0.0 {
                1.0
            } else if f < 0.0 {
                -1.0
            } else {
                0.0
            };
            for (row, per, arm, d) in [
                (wp, -mu * c.inv_jp, arms.pinion, arms.d_pinion),
                (wg, mu * c.inv_jg, arms.gear, arms.d_gear),
            ] {
                let k = per * sign * arm;
                for (col, g) in grad.iter().enumerate() {
                    j[row][col] += k * dq[i] * g;
                    j[row][v + col] += k * dv[i] * g;
                }
                j[row][wp] += per * f.abs() * d[0];
                j[row][wg] += per * f.abs() * d[1];
            }
        }
    }

    /// The gradient with respect to the state of switching function `index`
    /// (`switching_functions`) in `modes` at (`t`, `y`), and its partial derivative in
    /// time, exact under the `time` mesh phase: for the thresholds delta_i -+ b_n,
    /// (grad delta_i, 0) and -de_i/dt; for `noTension`'s contact force F_kv,i =
    /// k_i f_i + c_i delta_i', k_i grad delta_i on the coordinates, c_i grad delta_i on
    /// the velocities and dk_i/dt f_i - k_i de_i/dt + dc_i/dt delta_i' - c_i d2e_i/dt2.
    /// A function that is constant (1) has a zero gradient.
    pub fn switching_gradient(
        &self,
        modes: ContactModes,
        index: usize,
        t: f64,
        y: &[f64; N_STATES],
    ) -> ([f64; N_STATES], f64) {
        let c = &self.coeffs;
        let (i, kind) = (index / SWITCHES_PER_HELIX, index % SWITCHES_PER_HELIX);
        let grad = self.deflection_gradient(i);
        let m = self.meshes(t, y, modes);
        // The rate without the transmission error's part: de_i/dt is the difference.
        let rigid_rate: f64 = (0..N_DOF).map(|k| grad[k] * y[N_DOF + k]).sum();
        let de = rigid_rate - m.rate[i];
        let mut g = [0.0; N_STATES];
        match kind {
            SWITCH_DRIVE | SWITCH_BACK => {
                g[..N_DOF].copy_from_slice(&grad);
                (g, -de)
            }
            SWITCH_PUSH
                if c.contact_law == ContactLaw::NoTension
                    && modes[i] != super::ContactMode::Separated =>
            {
                let b = self.branches(modes);
                for k in 0..N_DOF {
                    g[k] = b.spring[i] * m.k[i] * grad[k];
                    g[N_DOF + k] = m.c[i] * grad[k];
                }
                let h = &c.helix[i];
                let phase = c.w_h * t;
                let dk = self.stiffness_rate(i, t);
                // c = sqrt(cm k): dc/dt = cm dk / (2 c); constant without variation.
                let dc = if c.varying_k {
                    c.cm * dk / (2.0 * m.c[i])
                } else {
                    0.0
                };
                let (sp, cp) = math::sin_cos(phase);
                let d2e = -h.e_a * c.w_h * c.w_h * (sp * h.cos_e + cp * h.sin_e);
                let dt = dk * m.f[i] - b.spring[i] * m.k[i] * de + dc * m.rate[i] - m.c[i] * d2e;
                (g, dt)
            }
            _ => (g, 0.0),
        }
    }

    /// dk_i/dt under the `time` mesh phase: K_ma w_h cos(w_h t + phi_k,i) under `given`,
    /// the derivative of the contact-line series under `iso6336` (docs/model.md
    /// section 11), one sin_cos per harmonic (not the hot path).
    fn stiffness_rate(&self, i: usize, t: f64) -> f64 {
        let c = &self.coeffs;
        if !c.varying_k {
            return 0.0;
        }
        let psi = c.w_h * t + c.helix[i].phi_k;
        if !c.iso {
            return c.k_ma * c.w_h * math::cos(psi);
        }
        let l = &self.lanes;
        let mut rate = 0.0;
        for (j, pair) in l.series[..l.pairs].iter().enumerate() {
            for (h, (a, b)) in pair.iter().enumerate() {
                let n = (2 * j + h + 1) as f64;
                let (a, b) = (a.to_array()[i], b.to_array()[i]);
                let (s, co) = math::sin_cos(n * psi);
                rate += n * (b * co - a * s);
            }
        }
        rate * c.w_h
    }
}
