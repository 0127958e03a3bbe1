//! The integrator's state: everything that decides how it continues, as plain data
//! and as versioned bytes.

use crate::codec::{Reader, Writer};

/// Counters since the start.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts (error test failed or non-finite values).
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evals: u64,
    /// Located events.
    pub events: u64,
}

/// What an integrator needs to continue exactly as it would have.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverState<const N: usize> {
    pub t: f64,
    pub y: [f64; N],
    /// rhs(t, y) when it is known to be valid for the system as it is (reused as the
    /// first stage of the next step); `None` makes the next advance evaluate it.
    pub dydt: Option<[f64; N]>,
    /// The natural step for the next attempt (0: not chosen yet).
    pub h: f64,
    /// Scaled error of the last accepted natural step (the PI controller's memory).
    pub err_prev: f64,
    /// Bit k set: event function k was last seen > 0. `None`: not evaluated yet.
    pub event_signs: Option<u32>,
    /// Bit k set: event k was reported at time t (its sign right after is noise).
    pub events_here: u32,
    pub stats: Stats,
}

const MAGIC: [u8; 8] = *b"DHG-ODE\0";
const VERSION: u32 = 1;

impl<const N: usize> SolverState<N> {
    /// Length of `to_bytes()`.
    pub const BYTES: usize = 8 + 4 + 4 + 3 * 8 + N * 8 + 4 + N * 8 + 4 + 4 + 4 + 4 * 8;

    /// Little-endian bytes (`crate::codec`): magic, format version, N, then f64 bit
    /// patterns and counters.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer {
            bytes: Vec::with_capacity(Self::BYTES),
        };
        w.bytes.extend_from_slice(&MAGIC);
        w.u32(VERSION).u32(N as u32);
        w.f64s(&[self.t, self.h, self.err_prev]).f64s(&self.y);
        w.u32(u32::from(self.dydt.is_some()))
            .f64s(&self.dydt.unwrap_or([0.0; N]));
        w.u32(u32::from(self.event_signs.is_some()))
            .u32(self.event_signs.unwrap_or(0))
            .u32(self.events_here);
        let s = &self.stats;
        for c in [s.steps, s.rejected, s.rhs_evals, s.events] {
            w.u64(c);
        }
        w.bytes
    }

    /// Reads `to_bytes()`; refuses a buffer of another format, version, size or with
    /// non-finite or negative values.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() < 16 || bytes[..8] != MAGIC {
            return Err("not an integrator state (bad magic)".into());
        }
        let mut r = Reader::new(&bytes[8..]);
        let version = r.u32("the integrator state's version")?;
        if version != VERSION {
            return Err(format!(
                "integrator state version {version}, expected {VERSION}"
            ));
        }
        let n = r.u32("the integrator state's size")? as usize;
        if n != N {
            return Err(format!("integrator state has {n} states, expected {N}"));
        }
        if bytes.len() != Self::BYTES {
            return Err(format!(
                "integrator state is {} bytes long, expected {}",
                bytes.len(),
                Self::BYTES
            ));
        }
        // The bits as they are: `check` names a non-finite value by its role.
        let bits = |r: &mut Reader| r.u64("the integrator state").map(f64::from_bits);
        let (t, h, err_prev) = (bits(&mut r)?, bits(&mut r)?, bits(&mut r)?);
        let mut y = [0.0; N];
        for v in &mut y {
            *v = bits(&mut r)?;
        }
        let dydt_known = r.u32("the integrator state")?;
        let mut dydt = [0.0; N];
        for v in &mut dydt {
            *v = bits(&mut r)?;
        }
        let dydt = match dydt_known {
            0 => None,
            1 => Some(dydt),
            other => return Err(format!("integrator state: bad derivative flag {other}")),
        };
        let known = r.u32("the integrator state")?;
        let signs = r.u32("the integrator state")?;
        let events_here = r.u32("the integrator state")?;
        let event_signs = match known {
            0 => None,
            1 => Some(signs),
            other => return Err(format!("integrator state: bad event flag {other}")),
        };
        let mut count = || r.u64("the integrator state's counters");
        let stats = Stats {
            steps: count()?,
            rejected: count()?,
            rhs_evals: count()?,
            events: count()?,
        };
        let state = SolverState {
            t,
            y,
            dydt,
            h,
            err_prev,
            event_signs,
            events_here,
            stats,
        };
        state.check()?;
        Ok(state)
    }

    /// The rules a usable state obeys.
    pub fn check(&self) -> Result<(), String> {
        if !self.t.is_finite() {
            return Err(format!("time {} is not finite", self.t));
        }
        if !(self.h.is_finite() && self.h >= 0.0) {
            return Err(format!("step size {} is not finite and >= 0", self.h));
        }
        if !(self.err_prev.is_finite() && self.err_prev > 0.0) {
            return Err(format!(
                "controller memory {} is not finite and > 0",
                self.err_prev
            ));
        }
        if let Some(i) = self.y.iter().position(|v| !v.is_finite()) {
            return Err(format!("state {i} is {}", self.y[i]));
        }
        if let Some(d) = &self.dydt {
            if let Some(i) = d.iter().position(|v| !v.is_finite()) {
                return Err(format!("derivative {i} is {}", d[i]));
            }
        }
        Ok(())
    }
}
