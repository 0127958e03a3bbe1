//! Model Exchange (docs/fmi.md, "Model Exchange"): the importer's solver integrates the
//! 24 states of docs/model.md section 1 in the contact modes the FMU holds, watches the
//! switching functions of docs/model.md section 3 ("Contact modes") as event indicators,
//! and in event mode the FMU switches the modes where an indicator changed sign since the
//! last event, as the Co-Simulation integrator does at a located switch.

use super::instance::{Instance, Run};
use super::machine::{ModelState, Status};
use crate::model::friction::N_FRICTION_SWITCHES;
use crate::model::mesh::{N_SWITCHES, SWITCHES_PER_HELIX, SWITCH_PUSH};
use crate::model::{ContactLaw, ContactMode, ContactModes, GearModel, ModeChange, Outputs};
use crate::model::{SpurLines, Torques, N_STATES};
use crate::solver::MAX_SWITCHES_PER_INSTANT;

/// Number of event indicators (`numberOfEventIndicators`): the contact modes' switching
/// functions, then the friction's of a spur gear (docs/model.md sections 3 and 12).
pub const N_INDICATORS: usize = N_SWITCHES + N_FRICTION_SWITCHES;

/// The run of a Model Exchange instance once initialized: what the importer set (time,
/// states, inputs), the contact modes (the discrete states) and the signs of the
/// indicators at the last event, from which a crossing is measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Me {
    pub time: f64,
    pub x: [f64; N_STATES],
    pub modes: ContactModes,
    /// The friction's spur lines, held and switched as the modes (docs/model.md section 12).
    pub spur: [SpurLines; 2],
    pub torques: Torques,
    /// Bit k set: indicator k was > 0 at the last event.
    pub signs: u32,
    /// Added to each switching function to make its indicator: the rounding noise of the
    /// function (`GearModel::switching_noise`) toward the side it last crossed to, so
    /// that a located switch is not seen again in the noise around zero (a hysteresis of
    /// a few ulps; 0 until the function first crosses).
    pub bias: [f64; N_INDICATORS],
    /// Mode switches made at the current event instant (bounded, docs/model.md section 3).
    pub switches: u32,
}

/// What fmi2NewDiscreteStates reports (besides the constant flags: no time events, the
/// states and their nominals unchanged).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DiscreteUpdate {
    /// A further switch is pending at this instant: call fmi2NewDiscreteStates again.
    pub needed: bool,
}

/// Bit k set where g[k] > 0 (the solver's convention, src/solver/events.rs).
pub fn sign_bits(g: &[f64]) -> u32 {
    g.iter()
        .enumerate()
        .fold(0, |bits, (k, v)| bits | (u32::from(*v > 0.0) << k))
}

/// The model at one instant, as the values and the ME functions see it.
pub struct Now<'a> {
    pub model: &'a GearModel,
    pub t: f64,
    pub x: [f64; N_STATES],
    pub modes: ContactModes,
    pub spur: [SpurLines; 2],
    pub torques: Torques,
    /// Model Exchange's indicator bias (docs/fmi.md, "Model Exchange"); zero otherwise.
    pub bias: [f64; N_INDICATORS],
    /// Co-Simulation's efficiency over the last communication step, once a step was
    /// taken with the friction on (Model Exchange reports the instantaneous one).
    pub efficiency: Option<f64>,
}

impl Now<'_> {
    pub fn outputs(&self) -> Outputs {
        let mut out = self
            .model
            .outputs_held(self.modes, self.spur, self.t, &self.x, self.torques);
        if let Some(efficiency) = self.efficiency {
            out.efficiency = efficiency;
        }
        out
    }

    /// The right-hand side in the held modes and lines (docs/model.md section 4).
    pub fn derivatives(&self) -> [f64; N_STATES] {
        let mut dx = [0.0; N_STATES];
        let (modes, spur) = (self.modes, self.spur);
        self.model
            .rhs_held(modes, spur, self.t, &self.x, self.torques, &mut dx);
        dx
    }

    /// The event indicators: the switching functions in the held modes and lines plus
    /// the bias.
    pub fn indicators(&self) -> [f64; N_INDICATORS] {
        let mut g = [0.0; N_INDICATORS];
        self.model
            .switching_functions(self.t, &self.x, self.modes, &mut g);
        let friction = &mut g[N_SWITCHES..];
        self.model
            .friction_switching(self.t, &self.x, &self.spur, friction);
        for (v, b) in g.iter_mut().zip(self.bias) {
            *v += b;
        }
        g
    }
}

fn check_count(name: &str, n: usize, expected: usize) -> Result<(), String> {
    if n == expected {
        Ok(())
    } else {
        Err(format!("{name} = {n}: this FMU has {expected}"))
    }
}

/// The push indicators that disagree with their helix's mode (`noTension`: a contact
/// whose Kelvin-Voigt force pulls, or a release whose force pushes), as sign bits.
fn inconsistent(law: ContactLaw, modes: ContactModes, signs: u32) -> u32 {
    if law != ContactLaw::NoTension {
        return 0;
    }
    let mut bits = 0;
    for (i, mode) in modes.iter().enumerate() {
        let k = SWITCHES_PER_HELIX * i + SWITCH_PUSH;
        let positive = signs & (1 << k) != 0;
        let agrees = match mode {
            ContactMode::Drive | ContactMode::BackReleased => positive,
            ContactMode::DriveReleased | ContactMode::Back => !positive,
            ContactMode::Separated => true,
        };
        if !agrees {
            bits |= 1 << k;
        }
    }
    bits
}

impl Run {
    /// After fmi2ExitInitializationMode: the initial state (docs/model.md section 5) is
    /// the importer's, in the modes it lies in.
    pub(super) fn start_model_exchange(&mut self) {
        let Some(simulation) = self.simulation.as_ref() else {
            return;
        };
        self.me = Some(Me {
            time: simulation.time(),
            x: simulation.state(),
            modes: simulation.modes(),
            spur: simulation.spur(),
            torques: simulation.torques(),
            signs: 0,
            switches: 0,
            bias: [0.0; N_INDICATORS],
        });
        // The signs the first crossing is measured from: the indicators at the start.
        if let Ok(g) = self.indicators() {
            if let Some(me) = self.me.as_mut() {
                me.signs = sign_bits(&g);
            }
        }
    }

    /// The instant the values and the ME functions refer to: the importer's in Model
    /// Exchange, the simulation's otherwise (in initialization mode: the initial state).
    pub(super) fn now(&mut self) -> Result<Now<'_>, String> {
        self.simulation()?;
        let simulation = self.simulation.as_ref().expect("built above");
        let model = simulation.model();
        Ok(match &self.me {
            Some(me) => Now {
                model,
                t: me.time,
                x: me.x,
                modes: me.modes,
                spur: me.spur,
                torques: me.torques,
                bias: me.bias,
                efficiency: None,
            },
            None => Now {
                model,
                t: simulation.time(),
                x: simulation.state(),
                modes: simulation.modes(),
                spur: simulation.spur(),
                torques: simulation.torques(),
                bias: [0.0; N_INDICATORS],
                efficiency: simulation.last_work().map(|w| w.efficiency()),
            },
        })
    }

    /// The event indicators now.
    pub(super) fn indicators(&mut self) -> Result<[f64; N_INDICATORS], String> {
        Ok(self.now()?.indicators())
    }

    fn me(&mut self) -> Result<&mut Me, String> {
        self.me.as_mut().ok_or_else(|| "not initialized".to_owned())
    }

    pub fn set_time(&mut self, t: f64) -> Result<(), String> {
        if !t.is_finite() {
            return Err(format!("time = {t} is not finite"));
        }
        self.me()?.time = t;
        self.simulation_changed();
        Ok(())
    }

    /// All 24 states at once (docs/model.md section 1 order, SI), each finite.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        check_count("nx", x.len(), N_STATES)?;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!("x[{k}] = {} is not finite", x[k]));
        }
        self.me()?.x.copy_from_slice(x);
        self.simulation_changed();
        Ok(())
    }

    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Result<(), String> {
        check_count("nx", out.len(), N_STATES)?;
        let dx = self.now()?.derivatives();
        out.copy_from_slice(&dx);
        Ok(())
    }

    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Result<(), String> {
        check_count("ni", out.len(), N_INDICATORS)?;
        let g = self.indicators()?;
        out.copy_from_slice(&g);
        Ok(())
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Result<(), String> {
        check_count("nx", out.len(), N_STATES)?;
        let x = self.now()?.x;
        out.copy_from_slice(&x);
        Ok(())
    }

    /// The scales the Co-Simulation solver measures its error against
    /// (`GearModel::error_scales` at the start torques, docs/model.md section 6).
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Result<(), String> {
        check_count("nx", out.len(), N_STATES)?;
        let torques = self.setup.torques;
        let scales = self.now()?.model.error_scales(torques);
        out.copy_from_slice(&scales);
        Ok(())
    }

    pub fn enter_event_mode(&mut self) {
        if let Some(me) = self.me.as_mut() {
            me.switches = 0;
        }
        self.state = ModelState::EventMode;
    }

    pub fn enter_continuous_time_mode(&mut self) {
        self.state = ModelState::ContinuousTimeMode;
    }

    /// An accepted step of the importer's solver: true (enter event mode) where an
    /// indicator changed sign since the last event and the importer did not locate it.
    pub fn completed_integrator_step(&mut self) -> Result<bool, String> {
        let g = self.indicators()?;
        Ok(sign_bits(&g) != self.me()?.signs)
    }
}

impl Run {
    /// One pass of the event iteration on the run: the changes made, and whether a
    /// further switch is pending.
    fn switch_modes(&mut self) -> Result<(Vec<ModeChange>, bool), String> {
        let (signs, bias) = {
            let me = self.me()?;
            (me.signs, me.bias)
        };
        let g = self.indicators()?;
        let now = self.now()?;
        let model = now.model;
        let now_signs = sign_bits(&g);
        let crossed = now_signs ^ signs;
        let mask = (1 << SWITCHES_PER_HELIX) - 1;
        let mut modes = now.modes;
        // The friction's lines follow their coordinates' cells: the importer's root may sit
        // exactly on a cell's end, where the function reads zero on its old side.
        let spur = model.spur_moved(now.t, &now.x, now.spur);
        let mut changes = Vec::new();
        for (i, mode) in modes.iter_mut().enumerate() {
            let base = SWITCHES_PER_HELIX * i;
            let bits = (crossed >> base) & mask;
            if bits == 0 {
                continue;
            }
            let rising = (now_signs >> base) & mask;
            let to = model.next_mode(i, *mode, bits, rising, now.t, &now.x);
            if to != *mode {
                changes.push(ModeChange {
                    time: now.t,
                    helix: i,
                    from: *mode,
                    to,
                });
                *mode = to;
            }
        }
        let fresh = Now {
            modes,
            spur,
            bias: [0.0; N_INDICATORS],
            ..now
        }
        .indicators();
        // The friction's functions need no bias: a switch moves them into the next cell,
        // on the side they crossed to (`Friction::spur_switching`).
        let mut noise = [0.0; N_INDICATORS];
        noise[..N_SWITCHES].copy_from_slice(&model.switching_noise(&now.x));
        let law = model.params().contact_law;
        // The push indicator of a helix whose mode changed is redefined (its sign taken
        // afresh); a crossed one keeps the side it crossed to. Both are held that side of
        // zero by their rounding noise.
        let redefined = changes.iter().fold(0u32, |bits, c| {
            bits | 1 << (SWITCHES_PER_HELIX * c.helix + SWITCH_PUSH)
        });
        let mut new_bias = bias;
        let mut reported = [0.0; N_INDICATORS];
        for k in 0..N_INDICATORS {
            let bit = 1 << k;
            if redefined & bit != 0 {
                new_bias[k] = if fresh[k] > 0.0 { noise[k] } else { -noise[k] };
            } else if crossed & bit != 0 {
                new_bias[k] = if now_signs & bit != 0 {
                    noise[k]
                } else {
                    -noise[k]
                };
            }
            reported[k] = fresh[k] + new_bias[k];
        }
        let signs = sign_bits(&reported);
        let pending = inconsistent(law, modes, signs);
        let me = self.me()?;
        me.modes = modes;
        me.spur = spur;
        me.bias = new_bias;
        // A pending switch is seen as a crossing at the next call (next_mode toggles the
        // release there).
        me.signs = signs ^ pending;
        if !changes.is_empty() {
            me.switches += 1;
        }
        let switches = me.switches;
        self.simulation_changed();
        if switches > MAX_SWITCHES_PER_INSTANT {
            self.state = ModelState::Error;
            let t = changes.first().map_or(f64::NAN, |c| c.time);
            return Err(format!(
                "more than {MAX_SWITCHES_PER_INSTANT} switches of the contact modes at t = {t} s \
                 (the modes switch back and forth)"
            ));
        }
        Ok((changes, pending != 0))
    }
}

impl Instance {
    /// fmi2NewDiscreteStates: the modes of each helix whose indicators changed sign since
    /// the last event move on (`GearModel::next_mode`, docs/model.md section 3), each
    /// change logged under logEvents as in Co-Simulation. A push indicator of `noTension`
    /// that disagrees with its new mode leaves a switch pending; a chain of more than
    /// `MAX_SWITCHES_PER_INSTANT` switches is an error (the instance goes to `error`).
    pub fn new_discrete_states(&mut self, function: &str) -> (Status, DiscreteUpdate) {
        match self.run.switch_modes() {
            Ok((changes, needed)) => {
                for change in &changes {
                    self.log_event(change);
                }
                (Status::Ok, DiscreteUpdate { needed })
            }
            Err(message) => (super::refuse(self, function, &message), Default::default()),
        }
    }
}
