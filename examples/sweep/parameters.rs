//! Parameters by their FMI names (docs/fmi.md, "Variables"), mapped onto `Params` through
//! its serde form, so that any parameter of docs/model.md section 8 can be set or swept
//! from the command line.
//!
//! Units are the FMI ones (SI, angles in rad) except `speed`, which is in rpm here.
//! `T_p` (alias `motorTorque`) sets the motor torque and the load torque that balances it,
//! T_g = T_p R_b / r_b, so that the pair keeps its speed at every point.

use double_helical_gear::model::{Params, Torques};
use serde_json::Value;
use std::f64::consts::PI;

/// One case of a sweep: the model's parameters and the torque inputs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Case {
    pub params: Params,
    pub torques: Torques,
}

impl Case {
    pub fn speed_rpm(&self) -> f64 {
        self.params.speed * 30.0 / PI
    }
}

/// FMI names whose `Params` field is not the same word.
const RENAMED: [(&str, &str); 10] = [
    ("B", "face_width"),
    ("K_mn", "k_mn"),
    ("K_ma", "k_ma"),
    ("meshPhase", "mesh_phase"),
    ("contactLaw", "contact_law"),
    ("torsionalOnly", "torsional_only"),
    ("initialState", "initial_state"),
    ("frictionLaw", "friction_law"),
    ("oilViscosity", "oil_viscosity"),
    ("lubricantFactor", "lubricant_factor"),
];

const MOTOR_TORQUE: [&str; 2] = ["T_p", "motorTorque"];

fn field_name(fmi_name: &str) -> &str {
    RENAMED
        .iter()
        .find(|(fmi, _)| *fmi == fmi_name)
        .map_or(fmi_name, |(_, field)| field)
}

/// The FMI names accepted, for error messages.
fn known_names() -> String {
    let fields = serde_json::to_value(Params::default()).expect("Params serializes");
    let mut names: Vec<String> = fields
        .as_object()
        .expect("Params is a struct")
        .keys()
        .map(|field| {
            RENAMED
                .iter()
                .find(|(_, f)| f == field)
                .map_or(field.clone(), |(fmi, _)| fmi.to_string())
        })
        .collect();
    names.push(MOTOR_TORQUE[0].to_string());
    names.sort();
    names.join(", ")
}

/// `case` with the parameter `name` (FMI name) set to the text `value` (a number, `true`
/// or `false`, or an enumeration item such as `time`). Validation of the physics is left
/// to `GearModel::new`, which names the rule a value breaks.
pub fn set(case: &Case, name: &str, value: &str) -> Result<Case, String> {
    if let Ok(number) = value.parse::<f64>() {
        return set_number(case, name, number);
    }
    let json = match value {
        "true" => Value::Bool(true),
        "false" => Value::Bool(false),
        item => Value::String(item.to_string()),
    };
    set_json(case, name, json)
}

/// `case` with the numeric parameter `name` set to `value` (speed in rpm).
pub fn set_number(case: &Case, name: &str, value: f64) -> Result<Case, String> {
    if MOTOR_TORQUE.contains(&name) {
        let mut out = case.clone();
        let geometry = double_helical_gear::model::Geometry::new(&case.params);
        out.torques = Torques {
            motor: value,
            load: value / geometry.ratio(),
        };
        return Ok(out);
    }
    let json = match name {
        "speed" => serde_json::json!(value * PI / 30.0),
        "z_p" | "z_g" => {
            if value.fract() != 0.0 || value < 0.0 || value > f64::from(u32::MAX) {
                return Err(format!("{name} is a tooth number, got {value}"));
            }
            serde_json::json!(value as u32)
        }
        _ => serde_json::json!(value),
    };
    set_json(case, name, json)
}

fn set_json(case: &Case, name: &str, value: Value) -> Result<Case, String> {
    let mut fields = serde_json::to_value(&case.params).map_err(|e| e.to_string())?;
    let field = field_name(name);
    let slot = fields
        .as_object_mut()
        .expect("Params is a struct")
        .get_mut(field)
        .ok_or_else(|| format!("unknown parameter {name}; known: {}", known_names()))?;
    *slot = value;
    let params: Params =
        serde_json::from_value(fields).map_err(|e| format!("parameter {name}: {e}"))?;
    Ok(Case {
        params,
        torques: case.torques,
    })
}

/// The value of the numeric parameter `name` in `case`, in the units `set_number` takes.
pub fn get_number(case: &Case, name: &str) -> Result<f64, String> {
    if MOTOR_TORQUE.contains(&name) {
        return Ok(case.torques.motor);
    }
    if name == "speed" {
        return Ok(case.speed_rpm());
    }
    let fields = serde_json::to_value(&case.params).map_err(|e| e.to_string())?;
    fields
        .get(field_name(name))
        .ok_or_else(|| format!("unknown parameter {name}; known: {}", known_names()))?
        .as_f64()
        .ok_or_else(|| format!("parameter {name} is not a number"))
}

/// The column header of a swept parameter in the CSV files.
pub fn column_name(name: &str) -> String {
    match name {
        "speed" => "speed_rpm".to_string(),
        n if MOTOR_TORQUE.contains(&n) => "T_p".to_string(),
        n => n.to_string(),
    }
}

/// A `NAME=VALUE` pair of the command line.
pub fn parse_assignment(text: &str) -> Result<(String, String), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, got {text}"))?;
    Ok((name.trim().to_string(), value.trim().to_string()))
}
