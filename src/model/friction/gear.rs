//! The friction of the gear model (docs/model.md section 12): the contact lines'
//! coordinates from the mesh phase, the friction of both helices under their normal
//! forces, and the held lines of a spur gear with their switching functions.

use super::{Frictions, SpurLines, FRICTION_SWITCHES_PER_HELIX, N_FRICTION_SWITCHES};
use crate::model::mesh::wheel_speeds;
use crate::model::modes::Branches;
use crate::model::{GearModel, N_STATES};
use crate::pair::Pair;

impl GearModel {
    /// The friction of both helices under their normal forces `force` (docs/model.md
    /// section 12), with the spur lines held in `b`: what the right-hand side applies and
    /// the outputs report.
    #[inline(always)]
    pub(in crate::model) fn frictions_in(
        &self,
        t: f64,
        y: &[f64; N_STATES],
        force: Pair,
        b: &Branches,
    ) -> Frictions {
        let (w_p, w_g) = wheel_speeds(y);
        let sigma = self.line_coordinates(t, y);
        self.friction.frictions(sigma, force, w_p, w_g, &b.spur)
    }

    /// The contact lines' coordinates sigma_i = (phi_i + phi_k,i) / (2 pi): line j of
    /// helix i enters its path of contact at sigma_i = j (docs/model.md section 12).
    #[inline(always)]
    pub fn line_coordinates(&self, t: f64, y: &[f64; N_STATES]) -> [f64; 2] {
        let (phase, _) = self.phases(t, y);
        let h = &self.coeffs.helix;
        let turn = 1.0 / (2.0 * std::f64::consts::PI);
        [
            (phase[0] + h[0].phi_k) * turn,
            (phase[1] + h[1].phi_k) * turn,
        ]
    }

    /// The spur lines state `y` lies in (docs/model.md section 12; the default lines
    /// when the friction is off or the gear is helical): at a start or a restart.
    pub fn spur_lines_of(&self, t: f64, y: &[f64; N_STATES]) -> [SpurLines; 2] {
        if !self.spur_friction() {
            return [SpurLines::default(); 2];
        }
        let sigma = self.line_coordinates(t, y);
        let (w_p, w_g) = wheel_speeds(y);
        let (w_p, w_g) = (w_p.to_array(), w_g.to_array());
        [0, 1].map(|i| self.friction.spur_lines_at(sigma[i], w_p[i], w_g[i]))
    }

    /// A spur gear with friction: its lines are held and switched.
    pub fn spur_friction(&self) -> bool {
        self.friction.on() && self.friction.spur
    }

    /// The friction's switching functions of the held `spur` lines, three per helix
    /// (`g[k]`, k < `N_FRICTION_SWITCHES`; 1 where nothing switches).
    #[inline(always)]
    pub fn friction_switching(
        &self,
        t: f64,
        y: &[f64; N_STATES],
        spur: &[SpurLines; 2],
        g: &mut [f64],
    ) {
        if !self.spur_friction() {
            g.fill(1.0);
            return;
        }
        for (i, g) in g[..N_FRICTION_SWITCHES]
            .chunks_mut(FRICTION_SWITCHES_PER_HELIX)
            .enumerate()
        {
            let c = self.spur_coordinates(i, t, y);
            self.friction.spur_switching(c, spur[i], g);
        }
    }

    /// The spur lines after the friction functions `crossed` (bit k: function k of
    /// `friction_switching`) fired at `t`, `y`.
    pub fn spur_switched(
        &self,
        t: f64,
        y: &[f64; N_STATES],
        spur: [SpurLines; 2],
        crossed: u32,
    ) -> [SpurLines; 2] {
        [0, 1].map(|i| {
            let bits = (crossed >> (FRICTION_SWITCHES_PER_HELIX * i)) & 7;
            if bits == 0 {
                return spur[i];
            }
            let c = self.spur_coordinates(i, t, y);
            let forward = self.phases(t, y).1[i] >= 0.0;
            self.friction.spur_switched(c, spur[i], bits, forward)
        })
    }

    /// The spur lines moved to the cells their coordinates are in at `t`, `y`
    /// (`Friction::spur_moved`; Model Exchange's events).
    pub fn spur_moved(&self, t: f64, y: &[f64; N_STATES], spur: [SpurLines; 2]) -> [SpurLines; 2] {
        if !self.spur_friction() {
            return spur;
        }
        [0, 1].map(|i| {
            let c = self.spur_coordinates(i, t, y);
            self.friction.spur_moved(c, spur[i])
        })
    }

    fn spur_coordinates(&self, i: usize, t: f64, y: &[f64; N_STATES]) -> [f64; 3] {
        let sigma = self.line_coordinates(t, y);
        let (w_p, w_g) = wheel_speeds(y);
        let (w_p, w_g) = (w_p.to_array(), w_g.to_array());
        self.friction.spur_coordinates(sigma[i], w_p[i], w_g[i])
    }

    crate::avx::avx_method! {
        /// `rhs_with` with friction, out of line: the system with friction calls it from
        /// each stage rather than inlining it into each, which keeps its copy of the
        /// integrator small (docs/decisions.md, "Friction"); AVX code where the CPU has
        /// it, as the integrator's own copy is (`crate::avx`).
        pub(in crate::model) fn friction_rhs, friction_rhs_avx(
            &self,
            b: &Branches,
            t: f64,
            y: &[f64; N_STATES],
            torques: Pair,
            dy: &mut [f64; N_STATES]
        ) -> f64 {
            self.rhs_with::<true>(b, t, y, torques, dy)
        }
    }
}
