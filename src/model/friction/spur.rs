//! The held lines of a spur helix (docs/model.md section 12, "A spur gear"): its friction
//! jumps where a line enters or leaves the path or crosses the pitch point, so the lines
//! in contact and their sides are a discrete state, held between switches that the
//! integrator locates like the contact modes'.

use super::Friction;
use crate::codec::{Reader, Writer};

/// Switching functions per helix: a line enters, a line leaves, a line crosses the pitch
/// point. Index `N_SWITCHES + FRICTION_SWITCHES_PER_HELIX * i + k` of the model's.
pub const FRICTION_SWITCHES_PER_HELIX: usize = 3;
pub const N_FRICTION_SWITCHES: usize = 2 * FRICTION_SWITCHES_PER_HELIX;

/// How far the cells of the spur lines overlap, in base pitches (`spur_switching`): a
/// line switches 1e-12 p_bt late, about 4e-16 s in the paper's case.
pub const CELL_OVERLAP: f64 = 1e-12;

/// The lines of one spur helix since the last switch. Line j enters the path when the
/// line coordinate sigma reaches j, leaves it at sigma - eps_alpha = j and passes the
/// pitch point at sigma - x* / p_bt = j.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SpurLines {
    /// Lines j <= entered have entered the path, lines j <= left have left it.
    pub entered: i64,
    pub left: i64,
    /// Lines j <= recess are past the pitch point.
    pub recess: i64,
    /// sign(w_p + w_g): the sign of V_s in the recess.
    pub sense: i8,
}

impl SpurLines {
    /// The exact contents, for saved states.
    pub fn write(&self, w: &mut Writer) {
        for c in self.cells() {
            w.u64(c as u64);
        }
        w.u8(self.sense as u8);
    }

    /// The inverse of `write`; refuses a sense other than -1, 0 or 1.
    pub fn read(r: &mut Reader) -> Result<SpurLines, String> {
        let what = "the friction's spur lines";
        let cells = [r.u64(what)?, r.u64(what)?, r.u64(what)?].map(|c| c as i64);
        let sense = r.u8(what)? as i8;
        if !(-1..=1).contains(&sense) {
            return Err(format!("saved sliding sense {sense} is not -1, 0 or 1"));
        }
        Ok(SpurLines {
            sense,
            ..SpurLines::default()
        }
        .with_cells(cells))
    }

    fn cells(&self) -> [i64; 3] {
        [self.entered, self.left, self.recess]
    }

    fn with_cells(self, c: [i64; 3]) -> SpurLines {
        SpurLines {
            entered: c[0],
            left: c[1],
            recess: c[2],
            ..self
        }
    }
}

impl Friction {
    /// The three coordinates whose integer parts are a spur helix's held cells
    /// (`SpurLines`): sigma, sigma - eps_alpha, sigma - x* / p_bt.
    pub fn spur_coordinates(&self, sigma: f64, w_p: f64, w_g: f64) -> [f64; 3] {
        let x_pitch = w_g * self.tangents / (w_p + w_g) - self.start;
        [sigma, sigma - self.eps_alpha, sigma - x_pitch / self.p_bt]
    }

    /// The lines a state lies in (at a start or a restart).
    pub fn spur_lines_at(&self, sigma: f64, w_p: f64, w_g: f64) -> SpurLines {
        let c = self.spur_coordinates(sigma, w_p, w_g);
        SpurLines {
            sense: if w_p + w_g < 0.0 { -1 } else { 1 },
            ..SpurLines::default()
        }
        .with_cells(c.map(|c| c.floor() as i64))
    }

    /// The switching functions of the held cells: (-1)^n (c - n + e) (n + 1 + e - c) for
    /// cell n of coordinate c, > 0 or < 0 by the parity of n inside it and zero just
    /// beyond both its ends. Moving to the next cell continues the function with its sign,
    /// so a function that fired keeps the side it crossed to after the switch. The cells
    /// overlap by e = `CELL_OVERLAP` at each end, a hysteresis: a root solver that lands
    /// exactly on the end (Model Exchange's CVode does) sees the next cell's function
    /// already on its new side, not at zero.
    pub fn spur_switching(&self, coordinates: [f64; 3], held: SpurLines, g: &mut [f64]) {
        for ((g, c), n) in g.iter_mut().zip(coordinates).zip(held.cells()) {
            let parity = if n % 2 == 0 { 1.0 } else { -1.0 };
            let offset = c - n as f64;
            *g = parity * (offset + CELL_OVERLAP) * (1.0 + CELL_OVERLAP - offset);
        }
    }

    /// The lines whose cells the coordinates are in, the held ones where the coordinates
    /// are still in theirs: for an importer's event (Model Exchange), whose root solver may
    /// land on a cell's end exactly, where its function reads zero.
    pub fn spur_moved(&self, coordinates: [f64; 3], held: SpurLines) -> SpurLines {
        let mut cells = held.cells();
        for (n, c) in cells.iter_mut().zip(coordinates) {
            let offset = c - *n as f64;
            if !(0.0..1.0).contains(&offset) {
                *n = c.floor() as i64;
            }
        }
        held.with_cells(cells)
    }

    /// The lines after the functions `crossed` (bit k of the helix's three) fired, the
    /// coordinates moving forward (`forward`, the mesh phase growing) or back: each cell
    /// becomes the one its coordinate enters at the end it is at. The coordinate sits
    /// within round-off of that end, on either side (the step was aimed at the located
    /// crossing), so the end is the nearer one and the side the direction of motion; at
    /// the end it starts from (a start exactly on an end) the cell stays.
    pub fn spur_switched(
        &self,
        coordinates: [f64; 3],
        held: SpurLines,
        crossed: u32,
        forward: bool,
    ) -> SpurLines {
        let mut cells = held.cells();
        for (k, (n, c)) in cells.iter_mut().zip(coordinates).enumerate() {
            if crossed & (1 << k) != 0 {
                let at_upper_end = c - *n as f64 > 0.5;
                *n += match (at_upper_end, forward) {
                    (true, true) => 1,
                    (false, false) => -1,
                    _ => 0,
                };
            }
        }
        held.with_cells(cells)
    }
}
