//! The glue between the generated variable enums and the model. Inputs, outputs and
//! calculated parameters: one hand-written exhaustive `match` per group, so a variable
//! added to variables.toml without its line here does not compile. Parameters: generated
//! from variables.toml (`field`, OUT_DIR/glue.rs), through the two traits below, as are
//! the fills of the value cache (one statement per variable).

use super::cache::Cache;
use super::model_exchange::N_INDICATORS;
use super::table::{
    BooleanParameter, EnumerationParameter, IntegerOutput, IntegerParameter, RealCalculated,
    RealIndependent, RealInput, RealLocal, RealOutput, RealParameter,
};
use crate::model::{Geometry, Outputs, Params, Torques, N_STATES};
use crate::simulation::SolverOptions;

/// What the parameters and options of one instance are set to (before and after the
/// simulation is built).
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    pub params: Params,
    pub options: SolverOptions,
    pub torques: Torques,
}

#[inline(always)]
pub fn input(torques: &Torques, var: RealInput) -> f64 {
    match var {
        RealInput::MotorTorque => torques.motor,
        RealInput::LoadTorque => torques.load,
    }
}

pub fn set_input(torques: &mut Torques, var: RealInput, value: f64) {
    match var {
        RealInput::MotorTorque => torques.motor = value,
        RealInput::LoadTorque => torques.load = value,
    }
}

#[inline(always)]
pub fn output(o: &Outputs, var: RealOutput) -> f64 {
    use RealOutput::*;
    let [l, r] = &o.mesh;
    let b = &o.bearings;
    match var {
        MeshLeftF => l.force,
        MeshLeftFy => l.force_y,
        MeshLeftFz => l.force_z,
        MeshLeftKv => l.dynamic_factor,
        MeshLeftDelta => l.deflection,
        MeshLeftDeltaDot => l.deflection_rate,
        MeshLeftDte => l.dte,
        MeshLeftK => l.stiffness,
        MeshRightF => r.force,
        MeshRightFy => r.force_y,
        MeshRightFz => r.force_z,
        MeshRightKv => r.dynamic_factor,
        MeshRightDelta => r.deflection,
        MeshRightDeltaDot => r.deflection_rate,
        MeshRightDte => r.dte,
        MeshRightK => r.stiffness,
        MeshFy => o.force_y_total,
        MeshFz => o.force_z_net,
        PinionW => o.pinion_speed,
        PinionPhi => o.pinion_angle,
        GearW => o.gear_speed,
        GearPhi => o.gear_angle,
        PinionLeftY => o.coordinates[0],
        PinionLeftZ => o.coordinates[1],
        PinionLeftTh => o.coordinates[2],
        PinionRightY => o.coordinates[3],
        PinionRightZ => o.coordinates[4],
        PinionRightTh => o.coordinates[5],
        GearLeftY => o.coordinates[6],
        GearLeftZ => o.coordinates[7],
        GearLeftTh => o.coordinates[8],
        GearRightY => o.coordinates[9],
        GearRightZ => o.coordinates[10],
        GearRightTh => o.coordinates[11],
        P1 => o.p[0],
        P2 => o.p[1],
        P3 => o.p[2],
        P4 => o.p[3],
        P5 => o.p[4],
        P6 => o.p[5],
        P7 => o.p[6],
        P8 => o.p[7],
        P9 => o.p[8],
        P10 => o.p[9],
        P11 => o.p[10],
        P12 => o.p[11],
        BearingPinionLeftFy => b.pinion_fy[0],
        BearingPinionLeftFz => b.pinion_fz[0],
        BearingPinionRightFy => b.pinion_fy[1],
        BearingPinionRightFz => b.pinion_fz[1],
        BearingGearLeftFy => b.gear_fy[0],
        BearingGearLeftFz => b.gear_fz[0],
        BearingGearRightFy => b.gear_fy[1],
        BearingGearRightFz => b.gear_fz[1],
        MeshLeftFf => l.friction_force,
        MeshLeftTfp => l.friction_pinion_torque,
        MeshLeftTfg => l.friction_gear_torque,
        MeshLeftLossPower => l.loss_power,
        MeshRightFf => r.friction_force,
        MeshRightTfp => r.friction_pinion_torque,
        MeshRightTfg => r.friction_gear_torque,
        MeshRightLossPower => r.loss_power,
        MeshLossPower => o.loss_power,
        MeshEfficiency => o.efficiency,
        BearingPinionLeftFx => b.pinion_fx[0],
        BearingPinionRightFx => b.pinion_fx[1],
        BearingGearLeftFx => b.gear_fx[0],
        BearingGearRightFx => b.gear_fx[1],
    }
}

/// The time of the instant the outputs refer to (`Run::now`).
#[inline(always)]
pub fn independent(o: &Outputs, var: RealIndependent) -> f64 {
    match var {
        RealIndependent::Time => o.time,
    }
}

#[inline(always)]
pub fn integer_output(o: &Outputs, var: IntegerOutput) -> i32 {
    match var {
        IntegerOutput::MeshLeftContact => o.mesh[0].contact,
        IntegerOutput::MeshRightContact => o.mesh[1].contact,
    }
}

/// A Model Exchange state (docs/model.md section 1 order: the 12 coordinates, then their
/// rates), its derivative or an event indicator, from the states `x`, their derivatives
/// `dx` and the event indicators `g` (`Run::indicators`, in the order of the switching
/// functions: per helix delta - b_n, delta + b_n, the push force).
#[inline(always)]
pub fn local(
    x: &[f64; N_STATES],
    dx: &[f64; N_STATES],
    g: &[f64; N_INDICATORS],
    var: RealLocal,
) -> f64 {
    use RealLocal::*;
    match var {
        StatePinionLeftY => x[0],
        StatePinionLeftZ => x[1],
        StatePinionLeftTh => x[2],
        StatePinionRightY => x[3],
        StatePinionRightZ => x[4],
        StatePinionRightTh => x[5],
        StateGearLeftY => x[6],
        StateGearLeftZ => x[7],
        StateGearLeftTh => x[8],
        StateGearRightY => x[9],
        StateGearRightZ => x[10],
        StateGearRightTh => x[11],
        StatePinionLeftYDot => x[12],
        StatePinionLeftZDot => x[13],
        StatePinionLeftThDot => x[14],
        StatePinionRightYDot => x[15],
        StatePinionRightZDot => x[16],
        StatePinionRightThDot => x[17],
        StateGearLeftYDot => x[18],
        StateGearLeftZDot => x[19],
        StateGearLeftThDot => x[20],
        StateGearRightYDot => x[21],
        StateGearRightZDot => x[22],
        StateGearRightThDot => x[23],
        DerStatePinionLeftY => dx[0],
        DerStatePinionLeftZ => dx[1],
        DerStatePinionLeftTh => dx[2],
        DerStatePinionRightY => dx[3],
        DerStatePinionRightZ => dx[4],
        DerStatePinionRightTh => dx[5],
        DerStateGearLeftY => dx[6],
        DerStateGearLeftZ => dx[7],
        DerStateGearLeftTh => dx[8],
        DerStateGearRightY => dx[9],
        DerStateGearRightZ => dx[10],
        DerStateGearRightTh => dx[11],
        DerStatePinionLeftYDot => dx[12],
        DerStatePinionLeftZDot => dx[13],
        DerStatePinionLeftThDot => dx[14],
        DerStatePinionRightYDot => dx[15],
        DerStatePinionRightZDot => dx[16],
        DerStatePinionRightThDot => dx[17],
        DerStateGearLeftYDot => dx[18],
        DerStateGearLeftZDot => dx[19],
        DerStateGearLeftThDot => dx[20],
        DerStateGearRightYDot => dx[21],
        DerStateGearRightZDot => dx[22],
        DerStateGearRightThDot => dx[23],
        EventLeftDriveGap => g[0],
        EventLeftBackGap => g[1],
        EventLeftPush => g[2],
        EventRightDriveGap => g[3],
        EventRightBackGap => g[4],
        EventRightPush => g[5],
        EventLeftEntry => g[6],
        EventLeftExit => g[7],
        EventLeftPitch => g[8],
        EventRightEntry => g[9],
        EventRightExit => g[10],
        EventRightPitch => g[11],
    }
}

/// Whether a local is one of the event indicators (else a state or state derivative).
pub fn is_event_indicator(var: RealLocal) -> bool {
    use RealLocal::*;
    matches!(
        var,
        EventLeftDriveGap
            | EventLeftBackGap
            | EventLeftPush
            | EventRightDriveGap
            | EventRightBackGap
            | EventRightPush
            | EventLeftEntry
            | EventLeftExit
            | EventLeftPitch
            | EventRightEntry
            | EventRightExit
            | EventRightPitch
    )
}

/// `static_force` is F_st at the motor torque of the initialization (a calculated
/// parameter stays fixed after it).
#[inline(always)]
pub fn calculated(g: &Geometry, static_force: f64, var: RealCalculated) -> f64 {
    match var {
        RealCalculated::PinionReferenceRadius => g.r_pinion,
        RealCalculated::GearReferenceRadius => g.r_gear,
        RealCalculated::PinionBaseRadius => g.rb_pinion,
        RealCalculated::GearBaseRadius => g.rb_gear,
        RealCalculated::EquivalentMass => g.m_e,
        RealCalculated::NaturalFrequency => g.w_n,
        RealCalculated::MeshFrequency => g.w_h,
        RealCalculated::StaticForce => static_force,
        RealCalculated::ContactRatio => g.eps_alpha,
        RealCalculated::OverlapRatio => g.eps_beta,
        RealCalculated::TheoreticalSingleStiffness => g.c_th,
        RealCalculated::SingleStiffness => g.c_prime,
        RealCalculated::MeshStiffnessIso => g.c_gamma_alpha,
        RealCalculated::MeanStiffness => g.k_mean,
        RealCalculated::WorkingCentreDistance => g.a_w,
        RealCalculated::ResonanceSpeed => g.n_e1,
    }
}

/// An Integer parameter's field: an unsigned count (set-time checks refuse negative
/// values; larger than the field holds saturates).
pub trait IntegerField {
    fn get(&self) -> i64;
    fn set(&mut self, value: i64);
}

impl IntegerField for u32 {
    fn get(&self) -> i64 {
        i64::from(*self)
    }
    fn set(&mut self, value: i64) {
        *self = (value.max(0) as u64).min(u64::from(u32::MAX)) as u32;
    }
}

impl IntegerField for u64 {
    fn get(&self) -> i64 {
        *self as i64
    }
    fn set(&mut self, value: i64) {
        *self = value.max(0) as u64;
    }
}

/// The Rust enum of an Enumeration type: its items' values (1, 2, ...) of variables.toml.
/// The impls are generated, one exhaustive `match` each way.
pub trait Item: Sized {
    fn value(self) -> i64;
    fn from_value(value: i64) -> Option<Self>;
}

/// An Integer value as fmi2Integer holds it.
pub fn saturate(wide: i64) -> i32 {
    wide.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
}

include!(concat!(env!("OUT_DIR"), "/glue.rs"));
