//! The hand-written glue between the generated variable enums and the model: one
//! exhaustive `match` per group, so a variable added to variables.toml without its line
//! here does not compile.

use super::table::{
    BooleanParameter, EnumerationParameter, IntegerOutput, IntegerParameter, RealCalculated,
    RealInput, RealOutput, RealParameter,
};
use crate::model::{ContactLaw, Geometry, InitialState, MeshPhase, Outputs, Params, Torques};
use crate::simulation::SolverOptions;

/// What the parameters and options of one instance are set to (before and after the
/// simulation is built).
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    pub params: Params,
    pub options: SolverOptions,
    pub torques: Torques,
}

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
    }
}

pub fn integer_output(o: &Outputs, var: IntegerOutput) -> i32 {
    match var {
        IntegerOutput::MeshLeftContact => o.mesh[0].contact,
        IntegerOutput::MeshRightContact => o.mesh[1].contact,
    }
}

/// `static_force` is F_st at the motor torque of the initialization (a calculated
/// parameter stays fixed after it).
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
    }
}

fn real_field(s: &mut Setup, var: RealParameter) -> &mut f64 {
    use RealParameter::*;
    let p = &mut s.params;
    match var {
        MN => &mut p.m_n,
        AlphaN => &mut p.alpha_n,
        Beta => &mut p.beta,
        B => &mut p.face_width,
        BN => &mut p.b_n,
        G => &mut p.g,
        Speed => &mut p.speed,
        MP => &mut p.m_p,
        MG => &mut p.m_g,
        KMn => &mut p.k_mn,
        KMa => &mut p.k_ma,
        ZetaM => &mut p.zeta_m,
        KPy => &mut p.k_py,
        XiPy => &mut p.xi_py,
        KGy => &mut p.k_gy,
        XiGy => &mut p.xi_gy,
        KGz => &mut p.k_gz,
        XiGz => &mut p.xi_gz,
        KPz => &mut p.k_pz,
        XiPz => &mut p.xi_pz,
        KPlr => &mut p.k_plr,
        XiPlr => &mut p.xi_plr,
        KGlr => &mut p.k_glr,
        XiGlr => &mut p.xi_glr,
        KPt => &mut p.k_pt,
        KGt => &mut p.k_gt,
        PhiKL => &mut p.phi_k_l,
        PhiKR => &mut p.phi_k_r,
        EML => &mut p.e_m_l,
        EMR => &mut p.e_m_r,
        EAL => &mut p.e_a_l,
        EAR => &mut p.e_a_r,
        PhiEL => &mut p.phi_e_l,
        PhiER => &mut p.phi_e_r,
        SolverRtol => &mut s.options.rtol,
        SolverHMax => &mut s.options.h_max,
    }
}

pub fn real_parameter(s: &Setup, var: RealParameter) -> f64 {
    *real_field(&mut s.clone(), var)
}

pub fn set_real_parameter(s: &mut Setup, var: RealParameter, value: f64) {
    *real_field(s, var) = value;
}

pub fn integer_parameter(s: &Setup, var: IntegerParameter) -> i64 {
    match var {
        IntegerParameter::ZP => i64::from(s.params.z_p),
        IntegerParameter::ZG => i64::from(s.params.z_g),
        IntegerParameter::SolverMaxSteps => s.options.max_steps_per_call as i64,
    }
}

/// `value` has been checked against the declared min/max (>= 0 for all three).
pub fn set_integer_parameter(s: &mut Setup, var: IntegerParameter, value: i64) {
    let unsigned = value.max(0) as u64;
    match var {
        IntegerParameter::ZP => s.params.z_p = unsigned.min(u64::from(u32::MAX)) as u32,
        IntegerParameter::ZG => s.params.z_g = unsigned.min(u64::from(u32::MAX)) as u32,
        IntegerParameter::SolverMaxSteps => s.options.max_steps_per_call = unsigned,
    }
}

/// Enumeration values are the item values of variables.toml (1, 2, ...).
pub fn enumeration_parameter(s: &Setup, var: EnumerationParameter) -> i64 {
    match var {
        EnumerationParameter::MeshPhase => match s.params.mesh_phase {
            MeshPhase::Angle => 1,
            MeshPhase::Time => 2,
        },
        EnumerationParameter::InitialState => match s.params.initial_state {
            InitialState::Equilibrium => 1,
            InitialState::Rest => 2,
        },
        EnumerationParameter::ContactLaw => match s.params.contact_law {
            ContactLaw::Paper => 1,
            ContactLaw::KelvinVoigt => 2,
            ContactLaw::NoTension => 3,
        },
    }
}

/// Returns false for a value that is no item (nothing changes then).
pub fn set_enumeration_parameter(s: &mut Setup, var: EnumerationParameter, value: i64) -> bool {
    match var {
        EnumerationParameter::MeshPhase => match value {
            1 => s.params.mesh_phase = MeshPhase::Angle,
            2 => s.params.mesh_phase = MeshPhase::Time,
            _ => return false,
        },
        EnumerationParameter::InitialState => match value {
            1 => s.params.initial_state = InitialState::Equilibrium,
            2 => s.params.initial_state = InitialState::Rest,
            _ => return false,
        },
        EnumerationParameter::ContactLaw => match value {
            1 => s.params.contact_law = ContactLaw::Paper,
            2 => s.params.contact_law = ContactLaw::KelvinVoigt,
            3 => s.params.contact_law = ContactLaw::NoTension,
            _ => return false,
        },
    }
    true
}

pub fn boolean_parameter(s: &Setup, var: BooleanParameter) -> bool {
    match var {
        BooleanParameter::TorsionalOnly => s.params.torsional_only,
    }
}

pub fn set_boolean_parameter(s: &mut Setup, var: BooleanParameter, value: bool) {
    match var {
        BooleanParameter::TorsionalOnly => s.params.torsional_only = value,
    }
}
