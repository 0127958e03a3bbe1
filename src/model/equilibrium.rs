//! The initial state (docs/model.md section 5): the quasi-static equilibrium in the frame that
//! rolls with the rigid pair, or rest.
//!
//! Equilibrium: with k_i = K_mn, e_i = e_m,i and the teeth on the loaded flank, the
//! equations of motion are linear, `M x'' + K x = F0`. Every translation is at rest and
//! every rotation has the rolling acceleration of the rigid pair (alpha for the pinion
//! halves, alpha r_b / R_b for the gear halves), so `K x = F0 - M a`. K is singular: the
//! rigid rolling (one mode per torsionally independent chain) and, when the pinion has no
//! axial support and its halves no torsional coupling, the axial float of the pinion
//! (z_pl = z_pr with opposite turns of its halves, or, when k_pt > 0 holds the pinion
//! halves together, with opposite turns of the gear halves) have no stiffness. Gauges fix
//! them exactly (the gauged coordinates are eliminated; the reduced symmetric system is
//! solved by nalgebra's LU):
//! - no torsional coupling (k_pt = k_gt = 0): two independent chains, th_pl = th_pr = 0;
//! - otherwise one chain: th_pl + th_pr = 0;
//! - k_pz = 0 and not both k_pt, k_gt > 0 (and y, z not locked): z_pl + z_pr = 0.
//!
//! Any other mode without stiffness (k_py = 0, k_gy = 0, k_gz = 0 with k_glr ...) makes
//! the system singular: the equilibrium is refused with a message naming the cause.

use super::mesh::HAND;
use super::{GearModel, GEAR, PINION};
use super::{InitialState, Torques, N_DOF, N_STATES};
use crate::math;
use nalgebra::{DMatrix, DVector};

impl GearModel {
    /// The initial state of docs/model.md section 5 (`equilibrium` or `rest` per the
    /// parameter `initialState`) under the start torques, at t = 0 with th_pi = 0, the
    /// velocities those of rigid rolling at the nominal speed.
    pub fn initial_state(&self, torques: Torques) -> Result<[f64; N_STATES], String> {
        if !torques.motor.is_finite() || !torques.load.is_finite() {
            return Err(format!(
                "the start torques must be finite (motorTorque = {}, loadTorque = {})",
                torques.motor, torques.load
            ));
        }
        let mut y = [0.0; N_STATES];
        if self.params().initial_state == InitialState::Equilibrium {
            let x = self.equilibrium_coordinates(torques)?;
            y[..N_DOF].copy_from_slice(&x);
        }
        let w = self.params().speed;
        let n = self.geometry().ratio();
        for i in 0..2 {
            y[N_DOF + PINION[i] + 2] = w;
            y[N_DOF + GEAR[i] + 2] = w * n;
        }
        Ok(y)
    }

    /// The 12 coordinates of the quasi-static equilibrium (see the module docs).
    pub fn equilibrium_coordinates(&self, torques: Torques) -> Result<[f64; N_DOF], String> {
        let p = self.params();
        let geo = self.geometry();
        let (sb, cb) = math::sin_cos(p.beta);
        let (rb, rbg) = (geo.rb_pinion, geo.rb_gear);
        let (mp, mg, jp, jg) = (
            geo.m_pinion_half,
            geo.m_gear_half,
            geo.j_pinion_half,
            geo.j_gear_half,
        );
        let n = geo.ratio();
        // K_mn under `given`, the ISO mean under `iso6336` (docs/model.md section 11).
        let k_mean = geo.k_mean;

        // Loaded flank: the sign of the mesh force that gives both wheels the same rolling
        // acceleration, F_yi = m_e (T_pi r_b / J_pi + T_gi R_b / J_gi).
        let f_req = geo.m_e * (0.5 * torques.motor * rb / jp + 0.5 * torques.load * rbg / jg);
        let flank = if f_req < 0.0 { -1.0 } else { 1.0 };
        let alpha = self.rolling_acceleration(torques);

        let mut k = DMatrix::<f64>::zeros(N_DOF, N_DOF);
        let mut b = DVector::<f64>::zeros(N_DOF);
        let mut mass = [0.0; N_DOF];
        let mut acc = [0.0; N_DOF];
        let e_m = [p.e_m_l, p.e_m_r];
        for i in 0..2 {
            let (pi, gi) = (PINION[i], GEAR[i]);
            let (pj, gj) = (PINION[1 - i], GEAR[1 - i]);
            // Mesh: delta = G x - e_m, force K_mn (delta - flank b_n).
            let mut gvec = [0.0; N_DOF];
            gvec[pi] = cb;
            gvec[pi + 1] = HAND[i] * sb;
            gvec[pi + 2] = cb * rb;
            gvec[gi] = -cb;
            gvec[gi + 1] = -HAND[i] * sb;
            gvec[gi + 2] = -cb * rbg;
            for r in 0..N_DOF {
                for c in 0..N_DOF {
                    k[(r, c)] += k_mean * gvec[r] * gvec[c];
                }
                b[r] += k_mean * (e_m[i] + flank * p.b_n) * gvec[r];
            }
            // Supports, per half.
            k[(pi, pi)] += p.k_py;
            k[(gi, gi)] += p.k_gy;
            k[(pi + 1, pi + 1)] += p.k_pz;
            k[(gi + 1, gi + 1)] += p.k_gz;
            // Couplings of the halves (each pair visited twice, once from each side).
            for (a, o, kc) in [
                (pi + 1, pj + 1, p.k_plr),
                (gi + 1, gj + 1, p.k_glr),
                (pi + 2, pj + 2, p.k_pt),
                (gi + 2, gj + 2, p.k_gt),
            ] {
                k[(a, a)] += kc;
                k[(a, o)] -= kc;
            }
            // Gravity and torques.
            b[pi] += mp * p.g;
            b[gi] += mg * p.g;
            b[pi + 2] += 0.5 * torques.motor;
            b[gi + 2] -= 0.5 * torques.load;
            // Rolling of the rigid pair.
            mass[pi + 2] = jp;
            mass[gi + 2] = jg;
            acc[pi + 2] = alpha;
            acc[gi + 2] = alpha * n;
        }
        for r in 0..N_DOF {
            b[r] -= mass[r] * acc[r];
        }

        // Gauges, applied exactly by a reduced basis: x = B q, each column of B either one
        // free coordinate or a pair moving oppositely (a sum gauge), so that th_pi = 0 and
        // z_pl + z_pr = 0 hold to the last bit.
        let (th_l, th_r) = (PINION[0] + 2, PINION[1] + 2);
        let (z_l, z_r) = (PINION[0] + 1, PINION[1] + 1);
        let mut columns: Vec<Vec<(usize, f64)>> = Vec::new();
        let coupled = p.k_pt > 0.0 || p.k_gt > 0.0;
        let float = !p.torsional_only && p.k_pz == 0.0 && (p.k_pt == 0.0 || p.k_gt == 0.0);
        for c in 0..N_DOF {
            let translation = c % 3 != 2;
            if p.torsional_only && translation {
                continue; // locked
            }
            if c == th_l || c == th_r {
                continue; // rotation gauge, below
            }
            if float && (c == z_l || c == z_r) {
                continue; // axial float gauge, below
            }
            columns.push(vec![(c, 1.0)]);
        }
        if coupled {
            // One torsional chain: the mean pinion angle is zero.
            columns.push(vec![(th_l, 1.0), (th_r, -1.0)]);
        } // else two independent chains: th_pl = th_pr = 0.
        if float {
            columns.push(vec![(z_l, 1.0), (z_r, -1.0)]);
        }

        // Reduced system (B^T K B) q = B^T b in the natural scales, so that every unknown
        // is O(1) and the conditioning test means something.
        let scales = self.state_scales();
        let nq = columns.len();
        let mut a = DMatrix::<f64>::zeros(nq, nq);
        let mut rhs = DVector::<f64>::zeros(nq);
        for (r, cr) in columns.iter().enumerate() {
            for &(ir, wr) in cr {
                let sr = wr * scales[ir];
                rhs[r] += sr * b[ir];
                for (c, cc) in columns.iter().enumerate() {
                    for &(ic, wc) in cc {
                        a[(r, c)] += sr * k[(ir, ic)] * wc * scales[ic];
                    }
                }
            }
        }
        // nalgebra's SVD does not return on non-finite entries.
        if !(a.iter().all(|v| v.is_finite()) && rhs.iter().all(|v| v.is_finite())) {
            return Err(format!(
                "the equilibrium equations are not finite (parameters out of range): {}",
                singular_message(p)
            ));
        }
        let sv = a.clone().singular_values();
        let (smax, smin) = (sv.max(), sv.min());
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // a NaN singular value is singular too
        let singular = !(smin > 1e-12 * smax);
        if singular {
            return Err(singular_message(p));
        }
        let sol = a.lu().solve(&rhs).ok_or_else(|| singular_message(p))?;
        let mut x = [0.0; N_DOF];
        for (r, cr) in columns.iter().enumerate() {
            for &(ir, wr) in cr {
                x[ir] += wr * scales[ir] * sol[r];
            }
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(singular_message(p));
        }
        Ok(x)
    }
}

fn singular_message(p: &super::Params) -> String {
    let mut causes = Vec::new();
    if !p.torsional_only {
        if p.k_py == 0.0 {
            causes.push("k_py = 0 leaves the pinion halves free radially");
        }
        if p.k_gy == 0.0 {
            causes.push("k_gy = 0 leaves the gear halves free radially");
        }
        if p.k_gz == 0.0 {
            causes.push("k_gz = 0 leaves the gear free axially");
        }
    }
    let why = if causes.is_empty() {
        "the stiffness matrix has a mode without stiffness".to_string()
    } else {
        causes.join("; ")
    };
    format!(
        "the quasi-static equilibrium is singular ({why}); add the missing stiffness or use \
         initialState = rest"
    )
}
