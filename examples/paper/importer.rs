//! Runs the packaged FMU exactly as an importing tool does: the `fmi` crate unzips it,
//! parses its model description, dlopens the binary and calls the FMI 2.0 Co-Simulation
//! functions. Variables are found by name in the model description, never by a
//! hard-coded value reference.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiInstance};
use std::path::Path;

/// What went wrong while importing or running the FMU, with the function or the variable
/// concerned.
#[derive(Debug)]
pub struct ImportError(pub String);

impl std::fmt::Display for ImportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ImportError {}

fn fail(what: impl std::fmt::Display) -> impl Fn(fmi::fmi2::Fmi2Error) -> ImportError {
    let what = what.to_string();
    move |e| ImportError(format!("{what}: FMU answered {e:?}"))
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Real,
    Integer,
}

#[derive(Clone, Debug)]
struct OutputVariable {
    name: String,
    value_reference: u32,
    kind: Kind,
}

/// How long to run and how densely to sample.
#[derive(Clone, Copy, Debug)]
pub struct RunPlan {
    /// Mesh periods simulated before recording, for the transient to die out.
    pub settle_periods: usize,
    /// Mesh periods recorded (the steady window).
    pub window_periods: usize,
    /// Communication steps (= samples) per mesh period in the window.
    pub samples_per_period: usize,
}

/// The case constants, read from the FMU's parameters and calculated parameters.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Case {
    /// Nominal pinion speed (rad/s).
    pub speed: f64,
    pub pinion_teeth: f64,
    /// Natural frequency used for the dimensionless time, tau = w_n t (rad/s).
    pub w_n: f64,
    /// Mesh frequency at the nominal speed (rad/s).
    pub w_h: f64,
    /// Half normal backlash, the length scale of the dimensionless coordinates (m).
    pub b_n: f64,
    /// Base radii (m), the scales of the dimensionless rotations.
    pub r_b: f64,
    pub big_r_b: f64,
    pub helix_angle: f64,
    pub motor_torque: f64,
    pub load_torque: f64,
    /// F_st as the FMU reports it (N): the force per helix that transmits the motor torque
    /// with no dynamics, the reference of K_v.
    pub static_force: f64,
}

impl Case {
    pub fn mesh_period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.w_h
    }

    /// F_st,i = (T_p / 2) / (r_b cos beta) from the torque and the geometry (docs/model.md
    /// section 7), to check the FMU's `F_st` against.
    pub fn static_force_from_torque(&self) -> f64 {
        0.5 * self.motor_torque / (self.r_b * self.helix_angle.cos())
    }
}

/// The steady window: every output of the FMU at every communication point.
pub struct Recording {
    pub case: Case,
    pub plan: RunPlan,
    /// Communication step in the window (s): exactly mesh period / samples per period.
    pub step: f64,
    /// Output names in model-description order.
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// columns[variable][sample], Integers converted to f64.
    pub columns: Vec<Vec<f64>>,
}

impl Recording {
    pub fn column(&self, name: &str) -> Result<&[f64], ImportError> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
            .ok_or_else(|| ImportError(format!("the FMU has no output named `{name}`")))
    }
}

/// One instantiated FMU in Co-Simulation. The instance is declared first so that it is
/// freed before the import deletes the unzipped directory holding its binary.
pub struct Fmu {
    instance: InstanceCS,
    import: Fmi2Import,
    outputs: Vec<OutputVariable>,
    time: f64,
}

impl Fmu {
    /// Unzips, parses and instantiates (not yet initialised).
    pub fn open(path: &Path) -> Result<Fmu, ImportError> {
        let import: Fmi2Import = fmi::import::from_path(path)
            .map_err(|e| ImportError(format!("cannot import {}: {e}", path.display())))?;
        let instance = import.instantiate_cs("paper", false, false).map_err(|e| {
            // The fmi crate routes the FMU's own message to the `log` facade, which
            // this example does not install; name the usual causes instead.
            ImportError(format!(
                "fmi2Instantiate of {} failed ({e}): a stale FMU whose GUID no longer \
                     matches its binary, or a binary that cannot load; rebuild with \
                     `cargo build --release`",
                path.display()
            ))
        })?;
        let outputs = import
            .model_description()
            .model_variables
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .filter_map(|v| {
                let kind = match v.elem {
                    ScalarVariableElement::Real(_) => Kind::Real,
                    ScalarVariableElement::Integer(_) => Kind::Integer,
                    _ => return None,
                };
                Some(OutputVariable {
                    name: v.name.clone(),
                    value_reference: v.value_reference,
                    kind,
                })
            })
            .collect();
        Ok(Fmu {
            instance,
            import,
            outputs,
            time: 0.0,
        })
    }

    fn value_reference(&self, name: &str) -> Result<u32, ImportError> {
        self.import
            .model_description()
            .model_variable_by_name(name)
            .map(|v| v.value_reference)
            .map_err(|_| ImportError(format!("the FMU has no variable named `{name}`")))
    }

    /// Any Real variable by its name in the model description.
    pub fn real(&mut self, name: &str) -> Result<f64, ImportError> {
        let vr = self.value_reference(name)?;
        let mut value = [0.0];
        self.instance
            .get_real(&[vr], &mut value)
            .map_err(fail(format!("fmi2GetReal({name})")))?;
        Ok(value[0])
    }

    /// fmi2EnterInitializationMode, fmi2ExitInitializationMode with every parameter and
    /// input at its start value (the paper's case, docs/model.md section 8) but `integers`:
    /// Integer or Enumeration parameters set by number first (an Enumeration as FMI 2.0
    /// sets it, e.g. `meshStiffness` = 2 for `iso6336`).
    pub fn initialize_with(
        &mut self,
        start_time: f64,
        integers: &[(&str, i32)],
    ) -> Result<(), ImportError> {
        FmiInstance::enter_initialization_mode(&mut self.instance, None, start_time, None)
            .map_err(fail("fmi2EnterInitializationMode"))?;
        for &(name, value) in integers {
            let vr = self.value_reference(name)?;
            self.instance
                .set_integer(&[vr], &[value])
                .map_err(fail(format!("fmi2SetInteger({name})")))?;
        }
        FmiInstance::exit_initialization_mode(&mut self.instance)
            .map_err(fail("fmi2ExitInitializationMode"))?;
        self.time = start_time;
        Ok(())
    }

    /// The case constants, by name.
    pub fn case(&mut self) -> Result<Case, ImportError> {
        Ok(Case {
            speed: self.real("speed")?,
            pinion_teeth: self.pinion_teeth()?,
            w_n: self.real("w_n")?,
            w_h: self.real("w_h")?,
            b_n: self.real("b_n")?,
            r_b: self.real("r_b")?,
            big_r_b: self.real("R_b")?,
            helix_angle: self.real("beta")?,
            motor_torque: self.real("motorTorque")?,
            load_torque: self.real("loadTorque")?,
            static_force: self.real("F_st")?,
        })
    }

    /// The tooth number is an Integer or a Real depending on the model description.
    fn pinion_teeth(&mut self) -> Result<f64, ImportError> {
        let variable = self
            .import
            .model_description()
            .model_variable_by_name("z_p")
            .map_err(|_| ImportError("the FMU has no variable named `z_p`".into()))?;
        let vr = variable.value_reference;
        if matches!(variable.elem, ScalarVariableElement::Integer(_)) {
            let mut value = [0];
            self.instance
                .get_integer(&[vr], &mut value)
                .map_err(fail("fmi2GetInteger(z_p)"))?;
            Ok(value[0] as f64)
        } else {
            self.real("z_p")
        }
    }

    pub fn output_names(&self) -> Vec<String> {
        self.outputs.iter().map(|o| o.name.clone()).collect()
    }

    /// One fmi2DoStep to `t_end`, from the time the FMU is at.
    pub fn step_to(&mut self, t_end: f64) -> Result<(), ImportError> {
        // The FMU advances to current + h; keeping our clock as the same sum keeps the
        // next currentCommunicationPoint identical to the FMU's time.
        let h = t_end - self.time;
        self.instance
            .do_step(self.time, h, true)
            .map_err(fail(format!(
                "fmi2DoStep(t = {:.9} s, h = {h:e} s)",
                self.time
            )))?;
        self.time += h;
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Every output, in `output_names()` order, appended to `columns`.
    pub fn record_outputs(&mut self, columns: &mut [Vec<f64>]) -> Result<(), ImportError> {
        let (reals, integers): (Vec<_>, Vec<_>) = self
            .outputs
            .iter()
            .enumerate()
            .partition(|(_, o)| o.kind == Kind::Real);
        let real_vrs: Vec<u32> = reals.iter().map(|(_, o)| o.value_reference).collect();
        let int_vrs: Vec<u32> = integers.iter().map(|(_, o)| o.value_reference).collect();
        let mut real_values = vec![0.0; real_vrs.len()];
        let mut int_values = vec![0; int_vrs.len()];
        self.instance
            .get_real(&real_vrs, &mut real_values)
            .map_err(fail("fmi2GetReal(outputs)"))?;
        if !int_vrs.is_empty() {
            self.instance
                .get_integer(&int_vrs, &mut int_values)
                .map_err(fail("fmi2GetInteger(outputs)"))?;
        }
        for ((i, _), v) in reals.iter().zip(real_values) {
            columns[*i].push(v);
        }
        for ((i, _), v) in integers.iter().zip(int_values) {
            columns[*i].push(v as f64);
        }
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), ImportError> {
        FmiInstance::terminate(&mut self.instance)
            .map(|_| ())
            .map_err(fail("fmi2Terminate"))
    }
}

/// The paper's case: instantiate, initialise with the defaults, settle, then record the
/// steady window. `progress(done, total)` is called once per mesh period.
pub fn run_paper_case(
    path: &Path,
    plan: RunPlan,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Recording, ImportError> {
    run_paper_case_with(path, plan, &[], progress)
}

/// `run_paper_case` with Integer or Enumeration parameters set at initialization.
pub fn run_paper_case_with(
    path: &Path,
    plan: RunPlan,
    integers: &[(&str, i32)],
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Recording, ImportError> {
    if plan.samples_per_period == 0 || plan.window_periods == 0 {
        return Err(ImportError(
            "the run needs at least one mesh period of one sample".into(),
        ));
    }
    let mut fmu = Fmu::open(path)?;
    fmu.initialize_with(0.0, integers)?;
    let case = fmu.case()?;
    let period = case.mesh_period();
    if !(period.is_finite() && period > 0.0) {
        return Err(ImportError(format!(
            "mesh frequency w_h = {} rad/s is unusable",
            case.w_h
        )));
    }
    let total = plan.settle_periods + plan.window_periods;
    // The settling steps are whole mesh periods: the FMU's solver chooses its own steps.
    for k in 1..=plan.settle_periods {
        fmu.step_to(k as f64 * period)?;
        progress(k, total);
    }
    let names = fmu.output_names();
    let mut columns = vec![Vec::new(); names.len()];
    let mut time = Vec::new();
    let window_start = plan.settle_periods as f64 * period;
    let step = period / plan.samples_per_period as f64;
    let samples = plan.window_periods * plan.samples_per_period;
    for k in 0..samples {
        if k > 0 {
            fmu.step_to(window_start + k as f64 * step)?;
        }
        time.push(fmu.time());
        fmu.record_outputs(&mut columns)?;
        if (k + 1) % plan.samples_per_period == 0 {
            progress(
                plan.settle_periods + (k + 1) / plan.samples_per_period,
                total,
            );
        }
    }
    fmu.terminate()?;
    Ok(Recording {
        case,
        plan,
        step,
        names,
        time,
        columns,
    })
}
