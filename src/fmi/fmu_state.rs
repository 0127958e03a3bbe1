//! Saved FMU states and their serialization.
//!
//! A saved state is a clone of the instance's `Run`: the interface, the parameters,
//! inputs and their derivatives, the simulation (time, states, step size, counters), in
//! Model Exchange the importer's time, states, inputs, the contact modes and indicator
//! signs (`Me`), the phase and the cached values. Serialized (through `crate::codec`, as
//! the solver's and the simulation's states are), an envelope carries a magic, a format
//! version, the GUID of the model description and the body as a block, so a foreign,
//! older or truncated buffer is refused; the body is the run, parameters by value
//! reference.

use super::instance::{start_setup, Instance, Run};
use super::machine::{Interface, ModelState};
use super::model_exchange::{Me, N_INDICATORS};
use super::table::{self, Kind};
use super::values::{self, Setup};
use crate::codec::{Reader, Writer};
use crate::model::{ContactMode, SpurLines, Torques, N_STATES};
use crate::simulation::Simulation;

const MAGIC: &[u8; 8] = b"DHGFMU2S";
/// 2: the interface and the Model Exchange run (eventMode, continuousTimeMode).
/// 3: written through `crate::codec` (length-prefixed blocks).
/// 4: the friction's spur lines of the Model Exchange run, 12 indicators.
const FORMAT_VERSION: u32 = 4;

impl Instance {
    pub fn save(&self) -> Run {
        self.run.clone()
    }

    /// Puts `saved` into the instance. A state saved before initialization does not go
    /// into an initialized instance nor the reverse (the standard's state machine would
    /// not follow); from `error`, any state is a way back. A restored step-complete state
    /// recovers a `stepFailed` instance; `terminated` stays terminated.
    pub fn restore(&mut self, saved: &Run) -> Result<(), String> {
        let current = self.run.state;
        if saved.interface != self.run.interface {
            return Err(format!(
                "the state was saved by a {} instance, this one is {}",
                saved.interface.name(),
                self.run.interface.name()
            ));
        }
        if current != ModelState::Error && current.is_initialized() != saved.state.is_initialized()
        {
            return Err(format!(
                "the state was saved in state {}, the instance is in state {}",
                saved.state.name_in(self.host.version),
                current.name_in(self.host.version)
            ));
        }
        self.run = saved.clone();
        if !(current == ModelState::Error
            || (current.is_initialized() && current != ModelState::Terminated))
        {
            self.run.state = current;
        }
        Ok(())
    }
}

/// The phases a saved state can be in and their codes. Never saved inside the
/// intermediate-update callback (refused there), which returns to stepMode; fatal is
/// saved as error.
const PHASES: [(ModelState, u8); 8] = [
    (ModelState::Instantiated, 0),
    (ModelState::InitializationMode, 1),
    (ModelState::StepComplete, 2),
    (ModelState::StepFailed, 3),
    (ModelState::Terminated, 4),
    (ModelState::Error, 5),
    (ModelState::EventMode, 6),
    (ModelState::ContinuousTimeMode, 7),
];

fn phase_code(state: ModelState) -> u8 {
    let state = match state {
        ModelState::IntermediateUpdate => ModelState::StepComplete,
        ModelState::Fatal => ModelState::Error,
        other => other,
    };
    PHASES
        .iter()
        .find(|(s, _)| *s == state)
        .map_or(5, |(_, code)| *code)
}

fn phase_of(code: u8) -> Option<ModelState> {
    PHASES.iter().find(|(_, c)| *c == code).map(|(s, _)| *s)
}

/// The parameters in table order, each as 8 bytes (f64 bits or a two's-complement i64).
fn parameters(setup: &Setup) -> impl Iterator<Item = (u32, u64)> + '_ {
    table::VARIABLES.iter().filter_map(move |v| {
        let bits = match v.kind {
            Kind::RealParameter(p) => values::real_parameter(setup, p).to_bits(),
            Kind::IntegerParameter(p) => values::integer_parameter(setup, p) as u64,
            Kind::EnumerationParameter(p) => values::enumeration_parameter(setup, p) as u64,
            Kind::BooleanParameter(p) => values::boolean_parameter(setup, p) as u64,
            _ => return None,
        };
        Some((v.vr, bits))
    })
}

/// The run as bytes (the simulation's own versioned bytes only once initialized).
fn body(s: &Run) -> Vec<u8> {
    let mut w = Writer::default();
    w.u8(phase_code(s.state)).u8(s.terminated as u8);
    w.u8(match s.interface {
        Interface::CoSimulation => 0,
        Interface::ModelExchange => 1,
    });
    // F_st is NaN until the simulation is built: written as its bits.
    w.f64(s.start_time).u64(s.static_force.to_bits());
    w.f64(s.last_successful_time);
    let t = s.setup.torques;
    w.f64s(&[t.motor, t.load, s.rates.motor, s.rates.load]);
    let params: Vec<(u32, u64)> = parameters(&s.setup).collect();
    w.u32(params.len() as u32);
    for (vr, bits) in params {
        w.u32(vr).u64(bits);
    }
    let simulation = match &s.simulation {
        Some(simulation) if s.state.is_initialized() => simulation.save(),
        _ => Vec::new(),
    };
    w.block(&simulation);
    match &s.me {
        Some(me) if s.state.is_initialized() => {
            w.u8(1);
            write_me(&mut w, me);
        }
        _ => {
            w.u8(0);
        }
    }
    w.bytes
}

/// The Model Exchange run: time, states, inputs, modes (their codes), signs, switches.
fn write_me(w: &mut Writer, me: &Me) {
    w.f64(me.time).f64s(&me.x);
    w.f64s(&[me.torques.motor, me.torques.load]);
    for mode in me.modes {
        w.u8(mode.code());
    }
    for lines in &me.spur {
        lines.write(w);
    }
    w.u32(me.signs).u32(me.switches).f64s(&me.bias);
}

fn read_me(r: &mut Reader) -> Result<Me, String> {
    let time = r.f64("the Model Exchange time")?;
    let x = r.f64s::<N_STATES>("the Model Exchange states")?;
    let [motor, load] = r.f64s::<2>("the Model Exchange inputs")?;
    let mut modes = [ContactMode::Drive; 2];
    for m in modes.iter_mut() {
        let code = r.u8("a contact mode")?;
        *m = ContactMode::from_code(code).ok_or("unknown contact mode")?;
    }
    let spur = [SpurLines::read(r)?, SpurLines::read(r)?];
    let signs = r.u32("the indicator signs")?;
    let switches = r.u32("the switches at the instant")?;
    let bias = r.f64s::<N_INDICATORS>("the indicator bias")?;
    Ok(Me {
        time,
        x,
        modes,
        spur,
        torques: Torques { motor, load },
        signs,
        switches,
        bias,
    })
}

pub fn serialize(s: &Run) -> Vec<u8> {
    let mut w = Writer::default();
    w.u64(u64::from_le_bytes(*MAGIC)).u32(FORMAT_VERSION);
    w.block(table::GUID.as_bytes()).block(&body(s));
    w.bytes
}

/// The envelope checked, then the body read back into a run.
pub fn deserialize(bytes: &[u8]) -> Result<Run, String> {
    let mut r = Reader::new(bytes);
    if r.u64("the magic").ok() != Some(u64::from_le_bytes(*MAGIC)) {
        return Err("not a serialized state of this FMU (bad magic)".to_owned());
    }
    let version = r.u32("the format version")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, this FMU reads {FORMAT_VERSION}"
        ));
    }
    let guid = r.block("the GUID")?;
    if guid != table::GUID.as_bytes() {
        return Err(format!(
            "saved by a model with GUID {}, this one is {}",
            String::from_utf8_lossy(&guid[..guid.len().min(64)]),
            table::GUID
        ));
    }
    let body = r.block("the body")?;
    r.finish("the serialized state")?;
    read_body(&mut Reader::new(body))
}

fn read_body(r: &mut Reader) -> Result<Run, String> {
    let state = phase_of(r.u8("the phase")?).ok_or("unknown phase")?;
    let terminated = r.u8("the terminated flag")? != 0;
    let interface = match r.u8("the interface")? {
        0 => Interface::CoSimulation,
        1 => Interface::ModelExchange,
        _ => return Err("unknown interface".to_owned()),
    };
    let start_time = r.f64("the start time")?;
    let static_force = f64::from_bits(r.u64("F_st")?);
    let last_successful_time = r.f64("the last successful time")?;
    let [motor, load, motor_rate, load_rate] = r.f64s::<4>("the torques and their rates")?;
    let rates = Torques {
        motor: motor_rate,
        load: load_rate,
    };
    let mut setup = start_setup();
    setup.torques = Torques { motor, load };
    let n = r.u32("the number of parameters")? as usize;
    let expected = parameters(&setup).count();
    if n != expected {
        return Err(format!("{n} parameters, this FMU has {expected}"));
    }
    for _ in 0..n {
        let (vr, bits) = (r.u32("a parameter")?, r.u64("a parameter's value")?);
        let v = table::lookup(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
        match v.kind {
            Kind::RealParameter(p) => {
                values::set_real_parameter(&mut setup, p, f64::from_bits(bits))
            }
            Kind::IntegerParameter(p) => values::set_integer_parameter(&mut setup, p, bits as i64),
            Kind::EnumerationParameter(p) => {
                if !values::set_enumeration_parameter(&mut setup, p, bits as i64) {
                    return Err(format!("{}: no item {}", v.name, bits as i64));
                }
            }
            Kind::BooleanParameter(p) => values::set_boolean_parameter(&mut setup, p, bits != 0),
            _ => return Err(format!("{} is no parameter", v.name)),
        }
    }
    let sim_bytes = r.block("the simulation")?;
    let me = match r.u8("the Model Exchange flag")? {
        0 => None,
        1 => Some(read_me(r)?),
        _ => return Err("bad Model Exchange flag".to_owned()),
    };
    r.finish("the FMU state")?;
    let me_states = state == ModelState::ContinuousTimeMode;
    let me_expected = interface == Interface::ModelExchange && state.is_initialized();
    let cs_states = matches!(state, ModelState::StepComplete | ModelState::StepFailed);
    if me.is_some() != me_expected
        || (me_states && interface != Interface::ModelExchange)
        || (cs_states && interface != Interface::CoSimulation)
    {
        return Err("the phase does not fit the interface".to_owned());
    }
    let simulation = if state.is_initialized() {
        let s = &setup;
        let mut simulation = Simulation::new(s.params.clone(), s.options, s.torques, start_time)
            .map_err(|e| e.to_string())?;
        simulation.restore(sim_bytes).map_err(|e| e.to_string())?;
        Some(simulation)
    } else {
        None
    };
    Ok(Run {
        interface,
        me,
        state,
        setup,
        start_time,
        rates,
        simulation,
        static_force,
        last_successful_time,
        terminated,
        ..Run::default()
    })
}
