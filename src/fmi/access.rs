//! Getting and setting values by value reference: the checks that belong to the
//! interface, the cache of the current state's values, and the translation to the setup
//! and the simulation.

use super::cache::Cache;
use super::instance::Run;
use super::machine::Version;
use super::table::{self, Causality, Family, Kind, Part, Variable};
use super::values;
use crate::model::Torques;

pub fn variable(vr: u32) -> Result<&'static Variable, String> {
    table::lookup(vr).ok_or_else(|| format!("unknown value reference {vr}"))
}

pub fn wrong_type(v: &Variable, asked: &str) -> String {
    let article = |name: &str| if name == "Integer" { "n" } else { "" };
    let is = table::type_name(v.kind);
    format!(
        "value reference {} ({}) is a{} {is}, not a{} {asked}",
        v.vr,
        v.name,
        article(is),
        article(asked),
    )
}

/// The value references a getter checked last, and the parts of the cache they need: a
/// master reads the same references at every step, and comparing them with the last
/// ones (one memory comparison) costs less than checking each again.
#[derive(Clone, Debug, Default)]
pub struct CheckedReferences {
    family: Option<Family>,
    vrs: Vec<u32>,
    /// Their slots in the cache, in their order.
    slots: Vec<u16>,
    /// The parts of the cache they need, as `table::part_bit`s.
    parts: u32,
}

impl CheckedReferences {
    /// The parts `vrs` need, once each is known and of `family`, and whether they are
    /// kept (then `slots` are theirs); else the error that names the first that is not.
    #[inline(always)]
    fn parts_of(&mut self, family: Family, vrs: &[u32]) -> Result<(u32, bool), String> {
        // A few references are checked faster than compared (the comparison is a call).
        const FEW: usize = 8;
        let kept = vrs.len() > FEW;
        if kept && self.family == Some(family) && self.vrs == vrs {
            return Ok((self.parts, true));
        }
        // The family's bit stands in every entry only if all are known and of the family.
        let (mut all, mut any) = (u32::MAX, 0);
        for &vr in vrs {
            let packed = table::packed(vr);
            all &= packed;
            any |= packed;
        }
        if all & table::family_bit(family) == 0 && !vrs.is_empty() {
            return Err(refusal(family, vrs));
        }
        let parts = any & table::PART_BITS;
        if kept {
            self.keep(family, vrs, parts);
        }
        Ok((parts, kept))
    }

    #[inline(never)]
    fn keep(&mut self, family: Family, vrs: &[u32], parts: u32) {
        self.family = Some(family);
        self.vrs.clear();
        self.vrs.extend_from_slice(vrs);
        self.slots.clear();
        let slot = |&vr| (table::packed(vr) & table::SLOT_BITS) as u16;
        self.slots.extend(vrs.iter().map(slot));
        self.parts = parts;
    }
}

/// The first reference of `vrs` that is unknown or not of `family`, as an error.
#[cold]
fn refusal(family: Family, vrs: &[u32]) -> String {
    for &vr in vrs {
        match table::access(vr) {
            None => return format!("unknown value reference {vr}"),
            Some(a) if a.family != family => {
                let v = &table::VARIABLES[usize::from(a.index)];
                return wrong_type(v, family.name());
            }
            Some(_) => {}
        }
    }
    unreachable!("refusal of references that are all known and of {family:?}")
}

/// A value to be set, checked against its variable.
#[derive(Clone, Copy)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

impl Run {
    /// Reads the values of `vrs` into `out` (of the same length) through `pick`, which
    /// takes a variable's value from the cache by its slot. Every reference is checked
    /// (known, of `family`, its value available) before anything is written, so an
    /// error leaves `out` untouched.
    #[inline(always)]
    pub fn get<T>(
        &mut self,
        family: Family,
        vrs: &[u32],
        out: &mut [T],
        pick: impl Fn(&Cache, usize) -> T,
    ) -> Result<(), String> {
        let (parts, kept) = self.checked.parts_of(family, vrs)?;
        if !self.cache.has_all(parts) {
            self.fill(parts)?;
        }
        if kept {
            for (value, &slot) in out.iter_mut().zip(&self.checked.slots) {
                *value = pick(&self.cache, usize::from(slot));
            }
        } else {
            for (value, &vr) in out.iter_mut().zip(vrs) {
                *value = pick(&self.cache, (table::packed(vr) & table::SLOT_BITS) as usize);
            }
        }
        Ok(())
    }

    /// Fills the parts of the cache that `needed` (part bits) names and it lacks; the
    /// outputs and the Model Exchange values from one look at the simulation.
    fn fill(&mut self, needed: u32) -> Result<(), String> {
        let missing = |cache: &Cache, part| needed & table::part_bit(part) != 0 && !cache.has(part);
        if missing(&self.cache, Part::Parameters) {
            self.cache.fill_parameters(&self.setup);
        }
        if missing(&self.cache, Part::Inputs) {
            let torques = self.torques();
            self.cache.fill_inputs(&torques);
        }
        let outputs = missing(&self.cache, Part::Simulation);
        let locals = missing(&self.cache, Part::Locals);
        if !(outputs || locals) {
            return Ok(());
        }
        // Set by building the simulation (in `now`).
        let (simulation, model_exchange) = {
            let now = self.now()?;
            (
                outputs.then(|| (now.outputs(), *now.model.geometry())),
                locals.then(|| (now.x, now.derivatives(), now.indicators())),
            )
        };
        if let Some((outputs, geometry)) = simulation {
            let static_force = self.static_force;
            self.cache
                .fill_simulation(&outputs, &geometry, static_force);
        }
        if let Some((x, dx, g)) = model_exchange {
            self.cache.fill_locals(&x, &dx, &g);
        }
        Ok(())
    }

    /// The torque inputs now: the importer's in Model Exchange, the simulation's once
    /// initialized, else those set so far.
    fn torques(&self) -> Torques {
        match (&self.me, &self.simulation) {
            (Some(me), _) => me.torques,
            (None, Some(s)) if self.state.is_initialized() => s.torques(),
            _ => self.setup.torques,
        }
    }

    /// Sets `values` (converted by `convert`) at `vrs`. All are checked before any is
    /// set: a refused call changes nothing.
    pub fn set<T: Copy>(
        &mut self,
        version: Version,
        family: Family,
        vrs: &[u32],
        values: &[T],
        convert: impl Fn(T) -> Value,
    ) -> Result<(), String> {
        let mut checked = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let value = convert(value);
            let v = variable(vr)?;
            if Family::of(v.kind) != family {
                return Err(wrong_type(v, family.name()));
            }
            self.check_settable(v, version)?;
            check_value(v, value)?;
            checked.push((v, value));
        }
        for (v, value) in checked {
            self.apply(v, value)?;
        }
        Ok(())
    }

    /// Whether `v` may be set now (FMI 2.0: fixed parameters before the end of
    /// initialization, inputs also while stepping).
    fn check_settable(&self, v: &Variable, version: Version) -> Result<(), String> {
        let state = self.state;
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter if !state.is_initialized() => Ok(()),
            Causality::Parameter => Err(format!(
                "{} (value reference {}) is a fixed parameter: it cannot be set in state {}",
                v.name,
                v.vr,
                state.name_in(version)
            )),
            Causality::Output
            | Causality::CalculatedParameter
            | Causality::Local
            | Causality::Independent => Err(format!(
                "{} (value reference {}) is {}: it cannot be set",
                v.name,
                v.vr,
                match v.causality {
                    Causality::Output => "an output",
                    Causality::Local => match v.kind {
                        Kind::RealLocal(var) if values::is_event_indicator(var) => {
                            "an event indicator"
                        }
                        _ => "a state or state derivative (SetContinuousStates)",
                    },
                    Causality::Independent => {
                        "the independent variable (SetTime in Model Exchange, the \
                         communication point in Co-Simulation)"
                    }
                    _ => "a calculated parameter",
                }
            )),
        }
    }

    fn apply(&mut self, v: &Variable, value: Value) -> Result<(), String> {
        use Value::*;
        if let (Kind::RealInput(var), Real(x)) = (v.kind, value) {
            if let Some(me) = self.me.as_mut() {
                // Model Exchange: the importer's input, held until it sets another.
                values::set_input(&mut me.torques, var, x);
                self.simulation_changed();
            } else if self.state.is_initialized() {
                let simulation = self.simulation.as_mut().ok_or("no simulation")?;
                let mut torques = simulation.torques();
                values::set_input(&mut torques, var, x);
                simulation.set_torques(torques).map_err(|e| e.to_string())?;
                // set_torques clears the ramp, and so the derivatives given so far.
                self.rates = Torques {
                    motor: 0.0,
                    load: 0.0,
                };
                self.simulation_changed();
            } else {
                values::set_input(&mut self.setup.torques, var, x);
                self.setup_changed();
            }
            return Ok(());
        }
        let setup = &mut self.setup;
        match (v.kind, value) {
            (Kind::RealParameter(var), Real(x)) => values::set_real_parameter(setup, var, x),
            (Kind::IntegerParameter(var), Integer(i)) => {
                values::set_integer_parameter(setup, var, i)
            }
            (Kind::EnumerationParameter(var), Integer(i)) => {
                values::set_enumeration_parameter(setup, var, i);
            }
            (Kind::BooleanParameter(var), Boolean(b)) => {
                values::set_boolean_parameter(setup, var, b)
            }
            _ => return Err(format!("{} cannot take this value", v.name)),
        }
        self.setup_changed();
        Ok(())
    }
}

/// The checks that belong to the interface: finite Reals, non-negative Integers (the
/// model's counts are unsigned) and Enumeration items. The physical rules (ranges,
/// K_ma < K_mn, ...) are the model's, reported by fmi2ExitInitializationMode.
fn check_value(v: &Variable, value: Value) -> Result<(), String> {
    match (v.kind, value) {
        (_, Value::Real(x)) if !x.is_finite() => {
            Err(format!("{} = {x}: the value must be finite", v.name))
        }
        (Kind::EnumerationParameter(_), Value::Integer(i)) => {
            if v.items.iter().any(|(_, item)| i64::from(*item) == i) {
                Ok(())
            } else {
                let items: Vec<String> =
                    v.items.iter().map(|(n, i)| format!("{i} ({n})")).collect();
                Err(format!("{} = {i}: not one of {}", v.name, items.join(", ")))
            }
        }
        (_, Value::Integer(i)) if i < 0 => {
            Err(format!("{} = {i}: the value cannot be negative", v.name))
        }
        _ => Ok(()),
    }
}

/// This FMU has no String variables: the first reference is refused (unknown, or of
/// another type); none is no error.
pub fn refuse_strings(vrs: &[u32]) -> Result<(), String> {
    refuse_type(vrs, "String")
}

/// A type this FMU has no variable of (`type_name`, as the standard names it): the first
/// reference is refused (unknown, or of another type); none is no error.
pub fn refuse_type(vrs: &[u32], type_name: &str) -> Result<(), String> {
    match vrs.first() {
        None => Ok(()),
        Some(&vr) => Err(variable(vr)
            .map(|v| wrong_type(v, type_name))
            .unwrap_or_else(|e| e)),
    }
}
