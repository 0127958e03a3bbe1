//! A simulation's saved state: everything needed to continue bit-exactly, as versioned
//! bytes (the FMU-state envelope adds its own magic and GUID around them).

use super::{SimError, Simulation, Stepper};
use crate::codec::{Reader, Writer};
use crate::model::N_STATES;
use crate::model::{ContactMode, ContactModes, MeshWork, SpurLines, TorqueRamp, Torques};
use crate::solver::{SolverState, StepAhead};

const MAGIC: [u8; 8] = *b"DHG-SIM\0";
/// 3: the contact modes (of the integrator, of the step ahead, of its pending changes).
/// 4: the step ahead is the integrator's (`solver::StepAhead`: served time, step, events
/// pending at its end); the modes are those at the simulation's time.
/// 5: the friction's spur lines and the work of the last call (docs/model.md section 12).
/// 6: the integrator's method (0 `dopri5`, 1 the exponential method) before its state.
const VERSION: u32 = 6;

/// The integrator's part of a saved state (read once per restore).
#[allow(clippy::large_enum_variant)]
enum SavedStepper {
    Dopri5(SolverState<N_STATES>, Option<StepAhead<N_STATES>>),
    Exponential(Vec<u8>),
}

impl Simulation {
    /// Time, states, contact modes, torques and rates, step size, counters and the step
    /// taken ahead. Parameters are not included: a state is restored into a simulation
    /// built from the same parameters (their fingerprint is checked).
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::default();
        w.bytes.extend_from_slice(&MAGIC);
        w.u32(VERSION).u64(self.params_hash);
        let r = &self.inputs;
        w.f64s(&[r.t0, r.start.motor, r.start.load, r.rate.motor, r.rate.load]);
        write_modes(&mut w, self.modes);
        for lines in &self.spur {
            lines.write(&mut w);
        }
        match self.last_work {
            None => w.u8(0),
            Some(work) => w.u8(1).f64(work.loss).f64(work.input),
        };
        match &self.integrator {
            Stepper::Dopri5(integrator) => {
                w.u8(0).block(&integrator.state().to_bytes());
                match integrator.step_ahead_state() {
                    None => {
                        w.u8(0);
                    }
                    Some(ahead) => {
                        w.u8(1);
                        ahead.write(&mut w);
                    }
                }
            }
            Stepper::Exponential(method) => {
                w.u8(1).block(&method.save());
            }
        }
        w.bytes
    }

    /// Restores a `save()`; a foreign, truncated or inconsistent buffer is refused with
    /// `SimError::State` and nothing changes.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), SimError> {
        if bytes.len() < 12 || bytes[..8] != MAGIC {
            return Err(SimError::State(
                "not a saved state of this FMU (bad magic)".into(),
            ));
        }
        let mut r = Reader::new(&bytes[8..]);
        let version = r.u32("the version").map_err(SimError::State)?;
        if version != VERSION {
            return Err(SimError::State(format!(
                "saved state version {version}, this FMU reads {VERSION}"
            )));
        }
        let (inputs, (modes, spur, last_work), saved) =
            self.read(&mut r).map_err(SimError::State)?;
        // Checked on a copy, so that a refused state changes nothing.
        let mut integrator = self.integrator.clone();
        match (&mut integrator, saved) {
            (Stepper::Dopri5(i), SavedStepper::Dopri5(solver, ahead)) => i
                .set_state(&solver)
                .and_then(|()| i.set_step_ahead(ahead))
                .map_err(|e| SimError::State(e.to_string()))?,
            (Stepper::Exponential(e), SavedStepper::Exponential(bytes)) => {
                e.restore(&bytes).map_err(SimError::State)?
            }
            (_, saved) => {
                let method = |s: &SavedStepper| match s {
                    SavedStepper::Dopri5(..) => "dopri5",
                    SavedStepper::Exponential(_) => "exponential",
                };
                return Err(SimError::State(format!(
                    "saved with solver.method {}, this instance runs {:?}",
                    method(&saved),
                    self.integrator.method()
                )));
            }
        }
        self.integrator = integrator;
        self.inputs = inputs;
        self.modes = modes;
        self.spur = spur;
        self.last_work = last_work;
        Ok(())
    }

    #[allow(clippy::type_complexity)]
    fn read(
        &self,
        r: &mut Reader,
    ) -> Result<
        (
            TorqueRamp,
            (ContactModes, [SpurLines; 2], Option<MeshWork>),
            SavedStepper,
        ),
        String,
    > {
        if r.u64("the parameter fingerprint")? != self.params_hash {
            return Err("saved from a model with other parameters".into());
        }
        let [t0, motor, load, motor_rate, load_rate] = r.f64s::<5>("torque input")?;
        let inputs = TorqueRamp {
            t0,
            start: Torques { motor, load },
            rate: Torques {
                motor: motor_rate,
                load: load_rate,
            },
        };
        let law = self.model.params().contact_law;
        let modes = read_modes(r, law)?;
        let spur = [SpurLines::read(r)?, SpurLines::read(r)?];
        let last_work = match r.u8("the work of the last step")? {
            0 => None,
            1 => {
                let [loss, input] = r.f64s::<2>("the work of the last step")?;
                Some(MeshWork { loss, input })
            }
            _ => return Err("saved state has a malformed work of the last step".into()),
        };
        let saved = match r.u8("the solver method")? {
            0 => {
                let solver = SolverState::from_bytes(r.block("the solver state")?)?;
                let ahead = match r.u8("the step ahead")? {
                    0 => None,
                    1 => Some(StepAhead::read(r, solver.t)?),
                    _ => return Err("saved state has a malformed tail".into()),
                };
                SavedStepper::Dopri5(solver, ahead)
            }
            1 => SavedStepper::Exponential(r.block("the exponential method's state")?.to_vec()),
            m => return Err(format!("saved state has solver method {m}, not 0 or 1")),
        };
        r.finish("the saved state")?;
        Ok((inputs, (modes, spur, last_work), saved))
    }
}

fn write_modes(w: &mut Writer, modes: ContactModes) {
    w.u8(modes[0].code()).u8(modes[1].code());
}

fn read_mode(r: &mut Reader, law: crate::model::ContactLaw) -> Result<ContactMode, String> {
    let code = r.u8("a contact mode")?;
    ContactMode::from_code(code)
        .filter(|m| m.allowed(law))
        .ok_or_else(|| format!("saved contact mode {code} is not one of this contact law's"))
}

fn read_modes(r: &mut Reader, law: crate::model::ContactLaw) -> Result<ContactModes, String> {
    Ok([read_mode(r, law)?, read_mode(r, law)?])
}
