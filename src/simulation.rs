//! A model with its integrator and its torque inputs: the one object the FMU, the
//! examples and the tests advance in time. No FMI here.

use crate::model::{
    GearModel, GearSystem, Geometry, Outputs, ParamError, Params, TorqueRamp, Torques, N_STATES,
};
use crate::solver::{DensePolynomial, Event, Integrator, Settings, SolverState};

mod continuation;

/// Counters of the integrator since the start.
pub use crate::solver::Stats;

/// Solver settings exposed to users (FMI parameters `solver.*`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverOptions {
    /// Relative tolerance; each state's error is measured against rtol times its
    /// natural scale (b_n for displacements, b_n w_n for velocities, ...).
    pub rtol: f64,
    /// Largest step (s); 0 means no limit beyond the solver's own.
    pub h_max: f64,
    /// Most steps one `advance_to` may take before it gives up (0: no limit).
    pub max_steps_per_call: u64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            rtol: 1e-6,
            h_max: 0.0,
            max_steps_per_call: 0,
        }
    }
}

impl SolverOptions {
    /// Checks every option, naming the first that breaks its rule.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |option, message| Err(SimError::Option { option, message });
        if !(self.rtol > 0.0 && self.rtol <= 0.1) {
            return bad("rtol", format!("must be in (0, 0.1], got {}", self.rtol));
        }
        if !(self.h_max.is_finite() && self.h_max >= 0.0) {
            return bad(
                "h_max",
                format!("must be finite and >= 0 (0: no limit), got {}", self.h_max),
            );
        }
        Ok(())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A parameter breaks a rule; nothing was built.
    Param(ParamError),
    /// A solver option breaks a rule (names it).
    Option {
        option: &'static str,
        message: String,
    },
    /// The initial state could not be computed (singular equilibrium, ...).
    Initial(String),
    /// A non-finite or otherwise unusable input (names it).
    Input {
        input: &'static str,
        message: String,
    },
    /// The integrator could not reach the requested time; the simulation stays at the
    /// last accepted state, at `last_time`.
    Solver { last_time: f64, message: String },
    /// A saved state that is not ours (bad magic, version, length or content).
    State(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Param(e) => write!(f, "{e}"),
            SimError::Option { option, message } => write!(f, "solver option {option}: {message}"),
            SimError::Initial(m) => write!(f, "initial state: {m}"),
            SimError::Input { input, message } => write!(f, "input {input}: {message}"),
            SimError::Solver { last_time, message } => {
                write!(f, "solver stopped at t = {last_time} s: {message}")
            }
            SimError::State(m) => write!(f, "FMU state: {m}"),
        }
    }
}

impl std::error::Error for SimError {}

/// A change of contact state of one helix, located by the integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEvent {
    pub time: f64,
    /// 0 left, 1 right.
    pub helix: usize,
    /// Contact state before and after (1 drive side, 0 separated, -1 back side).
    pub from: i32,
    pub to: i32,
}

impl ContactEvent {
    /// Event k of `GearSystem` is helix k / 2 crossing +b_n (k even) or -b_n (k odd).
    fn from_solver(e: &Event) -> Self {
        let helix = e.index / 2;
        // The contact state on the positive side of the crossed threshold and on its
        // negative side.
        let (above, below) = if e.index % 2 == 0 { (1, 0) } else { (0, -1) };
        let (from, to) = if e.rising {
            (below, above)
        } else {
            (above, below)
        };
        ContactEvent {
            time: e.time,
            helix,
            from,
            to,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Simulation {
    model: GearModel,
    integrator: Integrator<N_STATES>,
    inputs: TorqueRamp,
    /// Fingerprint of the parameters, stored in saved states.
    params_hash: u64,
    /// A communication step shorter than the solver's natural step is served from the
    /// continuous extension of one natural step taken past it, so that many short calls
    /// cost what one long call costs; the integrator is then ahead of `time()`.
    lookahead: Option<Lookahead>,
}

/// The integrator has stepped past the simulation's time: the state at that time comes
/// from the last step's continuous extension, and the contact changes it located beyond
/// that time are reported when the simulation reaches them.
#[derive(Clone, Debug)]
struct Lookahead {
    time: f64,
    step: DensePolynomial<N_STATES>,
    pending: Vec<ContactEvent>,
}

/// The smallest step the controller may take, in units of 1 / w_n: a step this short
/// means the tolerance cannot be met.
const H_MIN_PER_NATURAL_TIME: f64 = 1e-9;

impl Simulation {
    /// Validates `params` and `options`, builds the model and its initial state
    /// (MODEL.md section 5) at t = `t_start` under the start torques.
    pub fn new(
        params: Params,
        options: SolverOptions,
        torques: Torques,
        t_start: f64,
    ) -> Result<Self, SimError> {
        options.validate()?;
        check_torques(torques, TORQUE_NAMES)?;
        if !t_start.is_finite() {
            return Err(SimError::Input {
                input: "startTime",
                message: format!("must be finite, got {t_start}"),
            });
        }
        let params_hash = fingerprint(&params);
        let model = GearModel::new(params).map_err(SimError::Param)?;
        let y0 = model.initial_state(torques).map_err(SimError::Initial)?;
        let settings = Settings {
            rtol: options.rtol,
            scale: model.state_scales(),
            h_max: options.h_max,
            h_min: H_MIN_PER_NATURAL_TIME / model.geometry().w_n,
            max_steps_per_call: options.max_steps_per_call,
        };
        if let Some((name, v)) = model.outputs(t_start, &y0, torques).first_non_finite() {
            return Err(SimError::Initial(format!(
                "the parameters give {name} = {v} at the start: they are out of any physical range"
            )));
        }
        let integrator =
            Integrator::new(settings, t_start, y0).map_err(|e| SimError::Initial(e.to_string()))?;
        let inputs = TorqueRamp {
            t0: t_start,
            ..TorqueRamp::constant(torques)
        };
        Ok(Simulation {
            model,
            integrator,
            inputs,
            params_hash,
            lookahead: None,
        })
    }

    pub fn time(&self) -> f64 {
        match &self.lookahead {
            Some(ahead) => ahead.time,
            None => self.integrator.time(),
        }
    }

    /// Brings the integrator back to `time()` (from the continuous extension) before the
    /// inputs change: what it computed past that time assumed the old inputs.
    fn settle_lookahead(&mut self) {
        let Some(ahead) = self.lookahead.take() else {
            return;
        };
        let previous = self.integrator.state();
        let state = SolverState {
            t: ahead.time,
            y: ahead.step.eval(ahead.time, N_STATES),
            dydt: None,
            event_signs: None,
            events_here: 0,
            ..previous
        };
        // A state built from finite accepted data is always usable.
        let _ = self.integrator.set_state(&state);
    }

    pub fn params(&self) -> &Params {
        self.model.params()
    }

    pub fn geometry(&self) -> &Geometry {
        self.model.geometry()
    }

    pub fn model(&self) -> &GearModel {
        &self.model
    }

    /// Sets the torques from now on and clears any ramp rates (non-finite: `Input` error,
    /// nothing changes).
    pub fn set_torques(&mut self, torques: Torques) -> Result<(), SimError> {
        check_torques(torques, TORQUE_NAMES)?;
        // Masters set every input before every step, mostly to the value it already has:
        // the system is then unchanged and the integrator's last derivative stays valid,
        // which spares one rhs evaluation per call at short communication steps.
        let unchanged = self.inputs.rate
            == Torques {
                motor: 0.0,
                load: 0.0,
            }
            && self.inputs.start == torques;
        if unchanged {
            return Ok(());
        }
        self.settle_lookahead();
        self.inputs = TorqueRamp {
            t0: self.time(),
            ..TorqueRamp::constant(torques)
        };
        self.integrator.system_changed();
        Ok(())
    }

    /// First derivatives of the torques (N m/s), applied from the current time until the
    /// end of the next `advance_to`: the torques ramp linearly within that step and end
    /// at their ramped values, after which the rates are cleared.
    pub fn set_torque_rates(&mut self, rates: Torques) -> Result<(), SimError> {
        check_torques(rates, RATE_NAMES)?;
        let no_ramp = Torques {
            motor: 0.0,
            load: 0.0,
        };
        if rates == no_ramp && self.inputs.rate == no_ramp {
            return Ok(());
        }
        self.settle_lookahead();
        let t = self.time();
        self.inputs = TorqueRamp {
            t0: t,
            start: self.inputs.at(t),
            rate: rates,
        };
        self.integrator.system_changed();
        Ok(())
    }

    /// The torques now.
    pub fn torques(&self) -> Torques {
        self.inputs.at(self.time())
    }

    /// Integrates exactly to `t_end` (> time()). Returns the contact changes it located.
    /// On failure the simulation stays at its last accepted state (`SimError::Solver`).
    pub fn advance_to(&mut self, t_end: f64) -> Result<Vec<ContactEvent>, SimError> {
        if !(t_end.is_finite() && t_end >= self.time()) {
            return Err(SimError::Input {
                input: "t_end",
                message: format!(
                    "must be finite and >= the current time {}, got {t_end}",
                    self.time()
                ),
            });
        }
        let call = t_end - self.time();
        let mut events = Vec::new();
        if let Some(ahead) = &mut self.lookahead {
            let reached = t_end.min(self.integrator.time());
            ahead.pending.retain(|e| {
                let due = e.time <= reached;
                if due {
                    events.push(*e);
                }
                !due
            });
            if t_end <= self.integrator.time() {
                ahead.time = t_end;
                return Ok(events);
            }
            // Past the step taken ahead: its end is an ordinary accepted state.
            self.lookahead = None;
        }
        let sys = GearSystem {
            model: &self.model,
            inputs: self.inputs,
        };
        let ramped = self.inputs.rate.motor != 0.0 || self.inputs.rate.load != 0.0;
        let natural = self.integrator.step_size();
        // Only calls well below the natural step are served ahead: for calls about as long
        // as a step, stepping exactly to each end costs less than a step ahead per call.
        let short =
            natural > 0.0 && call < 0.5 * natural && t_end - self.integrator.time() < natural;
        if short && !ramped {
            let before = self.integrator.clone();
            let mut ahead_events = Vec::new();
            let mut record =
                |e: &Event, _: &[f64; N_STATES]| ahead_events.push(ContactEvent::from_solver(e));
            let target = self.integrator.time() + natural;
            let stepped = self.integrator.advance_to(&sys, target, &mut record);
            let step = self.integrator.dense_polynomial();
            match (stepped, step) {
                (Ok(()), Some(step)) if step.span().0 <= t_end && t_end <= target => {
                    let (due, pending): (Vec<_>, Vec<_>) =
                        ahead_events.into_iter().partition(|e| e.time <= t_end);
                    events.extend(due);
                    self.lookahead = Some(Lookahead {
                        time: t_end,
                        step,
                        pending,
                    });
                    return Ok(events);
                }
                // A rejected attempt split the step, or it failed: integrate exactly from
                // where the call began, with the step size the attempt learned.
                _ => {
                    let learned = self.integrator.step_size();
                    self.integrator = before;
                    self.integrator.propose_step(learned);
                }
            }
        }
        let mut record = |e: &Event, _: &[f64; N_STATES]| events.push(ContactEvent::from_solver(e));
        self.integrator
            .advance_to(&sys, t_end, &mut record)
            .map_err(|e| SimError::Solver {
                last_time: self.integrator.time(),
                message: e.to_string(),
            })?;
        let rate = self.inputs.rate;
        if rate.motor != 0.0 || rate.load != 0.0 {
            self.inputs = TorqueRamp {
                t0: t_end,
                ..TorqueRamp::constant(self.inputs.at(t_end))
            };
            self.integrator.system_changed();
        }
        Ok(events)
    }

    /// All outputs of MODEL.md section 7 at the current time.
    pub fn outputs(&self) -> Outputs {
        self.model
            .outputs(self.time(), &self.state(), self.torques())
    }

    /// The 24 states now (coordinates then velocities, SI).
    pub fn state(&self) -> [f64; 24] {
        match &self.lookahead {
            Some(ahead) => ahead.step.eval(ahead.time, N_STATES),
            None => *self.integrator.y(),
        }
    }

    pub fn stats(&self) -> Stats {
        self.integrator.stats()
    }

    /// The integrator's natural step for the next call (s).
    pub fn step_size(&self) -> f64 {
        self.integrator.step_size()
    }

    /// Everything needed to continue bit-exactly (time, states, torques and rates, step
    /// size, counters), as versioned bytes. Parameters are not included: a state is
    /// restored into a simulation built from the same parameters.
    pub fn save(&self) -> Vec<u8> {
        let solver = self.integrator.state().to_bytes();
        let mut out = Vec::with_capacity(HEADER + solver.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&self.params_hash.to_le_bytes());
        let r = &self.inputs;
        for v in [r.t0, r.start.motor, r.start.load, r.rate.motor, r.rate.load] {
            out.extend_from_slice(&v.to_bits().to_le_bytes());
        }
        out.extend_from_slice(&(solver.len() as u32).to_le_bytes());
        out.extend_from_slice(&solver);
        // The step taken ahead, if any: the time served, the step's continuous extension
        // and the contact changes located beyond that time.
        let words = |out: &mut Vec<u8>, v: f64| out.extend_from_slice(&v.to_bits().to_le_bytes());
        match &self.lookahead {
            None => out.push(0),
            Some(ahead) => {
                out.push(1);
                words(&mut out, ahead.time);
                for w in ahead.step.to_words() {
                    words(&mut out, w);
                }
                out.extend_from_slice(&(ahead.pending.len() as u32).to_le_bytes());
                for e in &ahead.pending {
                    words(&mut out, e.time);
                    out.extend_from_slice(&[e.helix as u8, (e.from + 1) as u8, (e.to + 1) as u8]);
                }
            }
        }
        out
    }

    /// Restores a `save()`; a foreign, truncated or non-finite buffer is refused with
    /// `SimError::State` and nothing changes.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), SimError> {
        let bad = |m: String| Err(SimError::State(m));
        if bytes.len() < 12 || bytes[..8] != MAGIC {
            return bad("not a saved state of this FMU (bad magic)".into());
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
        if version != VERSION {
            return bad(format!(
                "saved state version {version}, this FMU reads {VERSION}"
            ));
        }
        if bytes.len() < HEADER {
            return bad(format!("saved state truncated: {} bytes", bytes.len()));
        }
        let word = |k: usize| u64::from_le_bytes(bytes[12 + 8 * k..20 + 8 * k].try_into().unwrap());
        if word(0) != self.params_hash {
            return bad("saved from a model with other parameters".into());
        }
        let [t0, motor, load, motor_rate, load_rate] =
            [1, 2, 3, 4, 5].map(|k| f64::from_bits(word(k)));
        if let Some(v) = [t0, motor, load, motor_rate, load_rate]
            .iter()
            .find(|v| !v.is_finite())
        {
            return bad(format!("saved torque input {v} is not finite"));
        }
        let len = u32::from_le_bytes(bytes[HEADER - 4..HEADER].try_into().unwrap()) as usize;
        if bytes.len() < HEADER + len + 1 {
            return bad(format!(
                "saved state is {} bytes long, its header says at least {}",
                bytes.len(),
                HEADER + len + 1
            ));
        }
        let solver =
            SolverState::from_bytes(&bytes[HEADER..HEADER + len]).map_err(SimError::State)?;
        let lookahead =
            read_lookahead(&bytes[HEADER + len..], solver.t).map_err(SimError::State)?;
        self.integrator
            .set_state(&solver)
            .map_err(|e| SimError::State(e.to_string()))?;
        self.lookahead = lookahead;
        self.inputs = TorqueRamp {
            t0,
            start: Torques { motor, load },
            rate: Torques {
                motor: motor_rate,
                load: load_rate,
            },
        };
        Ok(())
    }
}

const MAGIC: [u8; 8] = *b"DHG-SIM\0";
const VERSION: u32 = 2;
/// Magic, version, parameter fingerprint, five f64 of the torque ramp, solver length.
const HEADER: usize = 8 + 4 + 8 + 5 * 8 + 4;

/// The tail of a saved state: 0, or 1 and the step taken ahead (see `save`). The
/// extension must cover the time served, which lies before the integrator's `t_ahead`.
fn read_lookahead(bytes: &[u8], t_ahead: f64) -> Result<Option<Lookahead>, String> {
    let word = |k: usize| -> Result<f64, String> {
        let b = bytes
            .get(1 + 8 * k..9 + 8 * k)
            .ok_or_else(|| "saved state truncated in its step ahead".to_owned())?;
        Ok(f64::from_bits(u64::from_le_bytes(b.try_into().unwrap())))
    };
    match bytes.first() {
        Some(0) if bytes.len() == 1 => return Ok(None),
        Some(1) => {}
        _ => return Err("saved state has a malformed tail".into()),
    }
    let time = word(0)?;
    let words = DensePolynomial::<N_STATES>::WORDS;
    let values = (1..=words).map(word).collect::<Result<Vec<_>, _>>()?;
    let step = DensePolynomial::from_words(&values)
        .ok_or_else(|| "saved step ahead is not finite".to_owned())?;
    let (t0, _) = step.span();
    if !(time.is_finite() && t0 <= time && time <= t_ahead) {
        return Err(format!("saved time {time} lies outside its step ahead"));
    }
    let at = 1 + 8 * (1 + words);
    let count = bytes
        .get(at..at + 4)
        .map(|b| u32::from_le_bytes(b.try_into().unwrap()) as usize)
        .ok_or_else(|| "saved state truncated in its step ahead".to_owned())?;
    const EVENT: usize = 8 + 3;
    if bytes.len() != at + 4 + count * EVENT {
        return Err("saved state has a malformed list of pending contact changes".into());
    }
    let mut pending = Vec::with_capacity(count);
    for chunk in bytes[at + 4..].chunks_exact(EVENT) {
        let time = f64::from_bits(u64::from_le_bytes(chunk[..8].try_into().unwrap()));
        let [helix, from, to] = [chunk[8], chunk[9], chunk[10]];
        if !time.is_finite() || helix > 1 || from > 2 || to > 2 {
            return Err("saved pending contact change is malformed".into());
        }
        pending.push(ContactEvent {
            time,
            helix: helix as usize,
            from: i32::from(from) - 1,
            to: i32::from(to) - 1,
        });
    }
    Ok(Some(Lookahead {
        time,
        step,
        pending,
    }))
}

/// Input names of the motor and load torques, and of their rates.
const TORQUE_NAMES: [&str; 2] = ["motorTorque", "loadTorque"];
const RATE_NAMES: [&str; 2] = ["motorTorque rate", "loadTorque rate"];

fn check_torques(t: Torques, names: [&'static str; 2]) -> Result<(), SimError> {
    for (input, v) in names.into_iter().zip([t.motor, t.load]) {
        if !v.is_finite() {
            return Err(SimError::Input {
                input,
                message: format!("must be finite, got {v}"),
            });
        }
    }
    Ok(())
}

/// FNV-1a of the parameters' exact text form (Rust prints f64 so that it reads back
/// bit-exactly), so that a state is not restored into another model.
fn fingerprint(params: &Params) -> u64 {
    format!("{params:?}")
        .bytes()
        .fold(0xcbf29ce484222325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
        })
}
