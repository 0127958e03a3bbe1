//! The exponential integrator (docs/model.md section 9, "The exponential method"), for a
//! semilinear system y' = L y + D n(t, R y): L constant (the supports, the couplings,
//! their dampers and the mean mesh), n a few inputs (the mesh forces' nonlinear and
//! time-varying rest, the torques, gravity) along the fixed directions D, depending on
//! the state only through a few readings R y (the deflections, their rates, the phases).
//! L's flow is exact in its modal form (`modal.rs`), so the step follows the accuracy
//! the inputs ask for, not the stability of L's fastest modes.

mod attempt;
mod coefficients;
mod eigen;
mod estimate;
mod ladder;
mod modal;
mod phi;
mod saved;
mod search;
mod stepper;

pub use coefficients::Coefficients;
pub use modal::{Block, ModalError, ModalForm};
pub use phi::{phis, PhiCombination, C64};
pub use stepper::{Exponential, ExponentialStats};

/// The inputs n(t, r) of a semilinear system.
pub trait Semilinear<const N: usize, const K: usize, const M: usize> {
    /// The inputs at time `t` from the readings `r` = R y.
    fn inputs(&self, t: f64, r: &[f64; K], n: &mut [f64; M]);
    /// How many of the inputs, the first ones, may vary within a step: the others are
    /// constant in time and state (constant torques, gravity), and the update applies
    /// their three weights at once.
    fn varying_inputs(&self) -> usize {
        M
    }
    /// The whole right-hand side L y + D n(t, R y) in the physical states, for the short
    /// step that ends at a located event (`stepper.rs`, "Steps to an event").
    fn rhs(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]);
    /// Number of event functions (at most `solver::MAX_EVENTS`).
    const N_EVENTS: usize = 0;
    /// The event functions at time `t` from the readings `r`: the integrator locates
    /// their sign changes and ends a step there.
    fn events(&self, _t: f64, _r: &[f64; K], _g: &mut [f64]) {}
    /// `inputs` and `events` at once (a step's end needs both): a system may share
    /// their work.
    #[inline(always)]
    fn inputs_and_events(&self, t: f64, r: &[f64; K], n: &mut [f64; M], g: &mut [f64]) {
        self.inputs(t, r, n);
        self.events(t, r, g);
    }
    /// At located `events` (time `t`, state `y`): the system may change its discrete
    /// state. Returns None when nothing changed, else the mask of the event functions
    /// whose definition changed with it (read anew; the others keep their signs).
    fn switch(&mut self, _t: f64, _y: &[f64; N], _events: &[crate::solver::Event]) -> Option<u32> {
        None
    }
}

/// The constant parts of a semilinear system: L (row-major), R (one row per reading) and
/// D (one column per input, stored as a row).
#[derive(Clone, Debug, PartialEq)]
pub struct Splitting<const N: usize, const K: usize, const M: usize> {
    pub linear: [[f64; N]; N],
    pub readings: [[f64; N]; K],
    pub directions: [[f64; N]; M],
}
