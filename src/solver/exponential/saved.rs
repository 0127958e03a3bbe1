//! What a host changes between calls of the exponential method, and its saved state:
//! everything the next step depends on, so that a restored run continues to the bit.
//! The coefficient sets are a cache, computed afresh from the step sizes (the same
//! bits).

use super::stepper::Exponential;
use super::ExponentialStats;
use crate::codec::{Reader, Writer};
use crate::solver::{Settings, MAX_EVENTS};

const MAGIC: [u8; 8] = *b"DHG-EXP\0";
const VERSION: u32 = 1;

impl<const N: usize, const K: usize, const M: usize> Exponential<N, K, M> {
    /// A call ends at the first switch of the system's discrete state.
    pub fn set_stop_at_switch(&mut self, on: bool) {
        self.stop_at_switch = on;
    }

    /// The system changed (new constant inputs, a new ramp): the inputs here are read
    /// afresh, and their history, which the quadrature's estimate differentiates, starts
    /// again. The event functions keep their signs, as `dopri5`'s do.
    pub fn system_changed(&mut self) {
        self.n_valid = false;
        self.history_len = 0;
    }

    pub fn settings(&self) -> &Settings<N> {
        &self.settings
    }

    /// The step the controller proposes for the next attempt (0: not chosen yet).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// A method on another system that continues this one's run (a sweep's next point):
    /// it takes over the step size, the controller's memory and the counters.
    pub fn carry_controller(&mut self, from: &Self) {
        self.h = from.h;
        self.log_err_prev = from.log_err_prev;
        self.proposals = from.proposals;
        self.proposal_count = from.proposal_count;
        self.stats = from.stats;
    }

    /// Little-endian bytes (`crate::codec`) of the time, the modal state, its readings and
    /// inputs, the controller's memory, the event functions, the inputs' history and the
    /// counters.
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::default();
        w.bytes.extend_from_slice(&MAGIC);
        w.u32(VERSION).u32(N as u32).u32(K as u32).u32(M as u32);
        w.f64(self.t).f64s(&self.q).f64s(&self.r).f64s(&self.n);
        w.u8(u8::from(self.n_valid));
        w.f64(self.h).f64(self.log_err_prev);
        w.f64s(&self.g);
        w.u8(u8::from(self.signs.is_some()))
            .u32(self.signs.unwrap_or(0));
        w.u8(u8::from(self.aim.is_some()))
            .f64(self.aim.unwrap_or(0.0));
        w.u32(self.history_len as u32);
        for (t, n) in &self.history {
            w.f64(*t).f64s(n);
        }
        w.u64(self.proposal_count).f64s(&self.proposals);
        let s = &self.stats;
        for c in [
            s.steps,
            s.rejected,
            s.input_evals,
            s.coefficient_sets,
            s.events,
            s.cut,
            s.aimed,
            s.rhs_evals,
        ] {
            w.u64(c);
        }
        w.bytes
    }

    /// Restores a `save()` of a method on the same system; a buffer of another format or
    /// size, or with non-finite values, is refused and nothing changes.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), String> {
        if bytes.len() < 24 || bytes[..8] != MAGIC {
            return Err("not a state of the exponential method (bad magic)".into());
        }
        let mut r = Reader::new(&bytes[8..]);
        let version = r.u32("the exponential method's version")?;
        if version != VERSION {
            return Err(format!(
                "exponential method state version {version}, expected {VERSION}"
            ));
        }
        let sizes = [r.u32("a size")?, r.u32("a size")?, r.u32("a size")?];
        if sizes != [N as u32, K as u32, M as u32] {
            return Err(format!(
                "exponential method state of sizes {sizes:?}, expected {:?}",
                [N, K, M]
            ));
        }
        let mut next = self.clone();
        next.t = r.f64("the time")?;
        next.q = r.f64s::<N>("the modal state")?;
        next.r = r.f64s::<K>("the readings")?;
        next.n = r.f64s::<M>("the inputs")?;
        next.n_valid = flag(&mut r, "the inputs' validity")?;
        next.h = r.f64("the step size")?;
        next.log_err_prev = r.f64("the controller's memory")?;
        next.g = r.f64s::<MAX_EVENTS>("the event functions")?;
        let signs_known = flag(&mut r, "the event signs")?;
        let signs = r.u32("the event signs")?;
        next.signs = signs_known.then_some(signs);
        let aim_known = flag(&mut r, "the aimed time")?;
        let aim = r.f64("the aimed time")?;
        next.aim = aim_known.then_some(aim);
        next.history_len = r.u32("the inputs' history")? as usize;
        if next.history_len > next.history.len() {
            return Err(format!(
                "the inputs' history holds {} times, at most {}",
                next.history_len,
                next.history.len()
            ));
        }
        for entry in next.history.iter_mut() {
            *entry = (
                r.f64("the inputs' history")?,
                r.f64s::<M>("the inputs' history")?,
            );
        }
        next.proposal_count = r.u64("the controller's proposals")?;
        next.proposals = r.f64s("the controller's proposals")?;
        let mut c = [0u64; 8];
        for v in &mut c {
            *v = r.u64("the counters")?;
        }
        next.stats = ExponentialStats {
            steps: c[0],
            rejected: c[1],
            input_evals: c[2],
            coefficient_sets: c[3],
            events: c[4],
            cut: c[5],
            aimed: c[6],
            rhs_evals: c[7],
        };
        r.finish("the exponential method's state")?;
        // `Reader::f64` refuses non-finite values; a step size must also not be negative.
        if next.h < 0.0 {
            return Err(format!("the step size {} is negative", next.h));
        }
        // The cache of coefficient sets stays: they depend on the step size alone.
        *self = next;
        Ok(())
    }
}

fn flag(r: &mut Reader, what: &str) -> Result<bool, String> {
    match r.u8(what)? {
        0 => Ok(false),
        1 => Ok(true),
        v => Err(format!("{what}: flag {v}, expected 0 or 1")),
    }
}
