//! fmi2Get/Set/FreeFMUstate and their serialization.
//!
//! An FMU state is everything of an instance that the standard says it holds: the
//! parameters, inputs and their derivatives, the simulation (time, states, step size,
//! counters) and the instance's phase. Serialized, it carries a magic, a format version,
//! the GUID of the model description and its length, so a foreign, older or truncated
//! buffer is refused.

use super::guard::{refuse, with_instance, ANY_BUT_FATAL};
use super::instance::{start_setup, Instance, ModelState};
use super::table::{self, Kind};
use super::values::{self, Setup};
use crate::model::Torques;
use crate::simulation::Simulation;
use fmi_sys::fmi2::*;

#[derive(Clone)]
pub struct SavedState {
    state: ModelState,
    setup: Setup,
    start_time: f64,
    rates: Torques,
    simulation: Option<Simulation>,
    static_force: f64,
    last_successful_time: f64,
    terminated: bool,
}

impl SavedState {
    fn of(instance: &Instance) -> SavedState {
        SavedState {
            state: instance.state,
            setup: instance.setup.clone(),
            start_time: instance.start_time,
            rates: instance.rates,
            simulation: instance
                .simulation
                .clone()
                .filter(|_| instance.state.is_initialized()),
            static_force: instance.static_force,
            last_successful_time: instance.last_successful_time,
            terminated: instance.terminated,
        }
    }
}

const MAGIC: &[u8; 8] = b"DHGFMU2S";
const FORMAT_VERSION: u32 = 1;

fn phase_code(state: ModelState) -> u8 {
    match state {
        ModelState::Instantiated => 0,
        ModelState::InitializationMode => 1,
        ModelState::StepComplete => 2,
        ModelState::StepFailed => 3,
        ModelState::Terminated => 4,
        ModelState::Error | ModelState::Fatal => 5,
    }
}

fn phase_of(code: u8) -> Option<ModelState> {
    Some(match code {
        0 => ModelState::Instantiated,
        1 => ModelState::InitializationMode,
        2 => ModelState::StepComplete,
        3 => ModelState::StepFailed,
        4 => ModelState::Terminated,
        5 => ModelState::Error,
        _ => return None,
    })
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

pub fn serialize(s: &SavedState) -> Vec<u8> {
    let mut body = Vec::new();
    body.push(phase_code(s.state));
    body.push(s.terminated as u8);
    for x in [s.start_time, s.static_force, s.last_successful_time] {
        body.extend_from_slice(&x.to_le_bytes());
    }
    let t = s.setup.torques;
    for x in [t.motor, t.load, s.rates.motor, s.rates.load] {
        body.extend_from_slice(&x.to_le_bytes());
    }
    let params: Vec<(u32, u64)> = parameters(&s.setup).collect();
    body.extend_from_slice(&(params.len() as u32).to_le_bytes());
    for (vr, bits) in params {
        body.extend_from_slice(&vr.to_le_bytes());
        body.extend_from_slice(&bits.to_le_bytes());
    }
    let simulation = s
        .simulation
        .as_ref()
        .map(Simulation::save)
        .unwrap_or_default();
    body.extend_from_slice(&(simulation.len() as u64).to_le_bytes());
    body.extend_from_slice(&simulation);

    let mut bytes = Vec::with_capacity(body.len() + 64);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(table::GUID.len() as u32).to_le_bytes());
    bytes.extend_from_slice(table::GUID.as_bytes());
    bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&body);
    bytes
}

struct Cursor<'a>(&'a [u8]);

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.0.len() < n {
            return Err("truncated".to_owned());
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(head)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }
}

pub fn deserialize(bytes: &[u8]) -> Result<SavedState, String> {
    let mut c = Cursor(bytes);
    if c.take(MAGIC.len()).ok() != Some(&MAGIC[..]) {
        return Err("not a serialized state of this FMU (bad magic)".to_owned());
    }
    let version = c.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, this FMU reads {FORMAT_VERSION}"
        ));
    }
    let guid_len = c.u32()? as usize;
    let guid = c.take(guid_len.min(1024))?;
    if guid != table::GUID.as_bytes() {
        return Err(format!(
            "saved by a model with GUID {}, this one is {}",
            String::from_utf8_lossy(guid),
            table::GUID
        ));
    }
    let body_len = c.u64()?;
    if c.0.len() as u64 != body_len {
        return Err(format!(
            "{} bytes of content, the header says {body_len}",
            c.0.len()
        ));
    }
    let state = phase_of(c.u8()?).ok_or("unknown phase")?;
    let terminated = c.u8()? != 0;
    let (start_time, static_force, last_successful_time) = (c.f64()?, c.f64()?, c.f64()?);
    let torques = Torques {
        motor: c.f64()?,
        load: c.f64()?,
    };
    let rates = Torques {
        motor: c.f64()?,
        load: c.f64()?,
    };
    let mut setup = start_setup();
    setup.torques = torques;
    let n = c.u32()? as usize;
    let expected = parameters(&setup).count();
    if n != expected {
        return Err(format!("{n} parameters, this FMU has {expected}"));
    }
    for _ in 0..n {
        let (vr, bits) = (c.u32()?, c.u64()?);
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
    let sim_len = c.u64()? as usize;
    let sim_bytes = c.take(sim_len)?;
    if !c.0.is_empty() {
        return Err("trailing bytes".to_owned());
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
    Ok(SavedState {
        state,
        setup,
        start_time,
        rates,
        simulation,
        static_force,
        last_successful_time,
        terminated,
    })
}

/// Puts `saved` into `instance`. A state saved before initialization does not go into an
/// initialized instance nor the reverse (the standard's state machine would not follow);
/// from `error`, any state is a way back. A restored step-complete state recovers a
/// `stepFailed` instance.
fn restore(instance: &mut Instance, saved: &SavedState) -> Result<(), String> {
    let current = instance.state;
    if current != ModelState::Error && current.is_initialized() != saved.state.is_initialized() {
        return Err(format!(
            "the state was saved in state {}, the instance is in state {}",
            saved.state.name(),
            current.name()
        ));
    }
    instance.setup = saved.setup.clone();
    instance.start_time = saved.start_time;
    instance.rates = saved.rates;
    instance.simulation = saved.simulation.clone();
    instance.static_force = saved.static_force;
    instance.last_successful_time = saved.last_successful_time;
    instance.terminated = saved.terminated;
    if current == ModelState::Error
        || (current.is_initialized() && current != ModelState::Terminated)
    {
        instance.state = saved.state;
    }
    Ok(())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() {
                return refuse(instance, F, "FMUstate is NULL");
            }
            let saved = SavedState::of(instance);
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(saved)) as fmi2FMUstate;
            } else {
                *(*state as *mut SavedState) = saved;
            }
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() {
                return refuse(instance, F, "FMUstate is NULL");
            }
            let saved = &*(state as *const SavedState);
            match restore(instance, saved) {
                Ok(()) => fmi2Status_fmi2OK,
                Err(message) => refuse(instance, F, &message),
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() {
                return refuse(instance, F, "FMUstate is NULL");
            }
            if !(*state).is_null() {
                drop(Box::from_raw(*state as *mut SavedState));
                *state = std::ptr::null_mut();
            }
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() || size.is_null() {
                return refuse(instance, F, "FMUstate or size is NULL");
            }
            *size = serialize(&*(state as *const SavedState)).len();
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if state.is_null() || serialized.is_null() {
                return refuse(instance, F, "FMUstate or serializedState is NULL");
            }
            let bytes = serialize(&*(state as *const SavedState));
            if size < bytes.len() {
                let message = format!("size {size} is less than the {} bytes needed", bytes.len());
                return refuse(instance, F, &message);
            }
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), serialized as *mut u8, bytes.len());
            fmi2Status_fmi2OK
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    unsafe {
        with_instance(c, F, ANY_BUT_FATAL, |instance| {
            if serialized.is_null() || state.is_null() {
                return refuse(instance, F, "serializedState or FMUstate is NULL");
            }
            let bytes = std::slice::from_raw_parts(serialized as *const u8, size);
            match deserialize(bytes) {
                Ok(saved) => {
                    if (*state).is_null() {
                        *state = Box::into_raw(Box::new(saved)) as fmi2FMUstate;
                    } else {
                        *(*state as *mut SavedState) = saved;
                    }
                    fmi2Status_fmi2OK
                }
                Err(message) => refuse(instance, F, &format!("refused: {message}")),
            }
        })
    }
}
