//! The `--eval` file formats of `architecture.md`: states in, dynamics out.

use crate::error::CliError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `{"states": [{"q": [..], "qd": [..], "qdd": [..]?}, ..]}`
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StatesFile {
    states: Vec<State>,
}

/// One robot state; with `qdd` the output also carries the inverse-dynamics torque.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    #[serde(default)]
    pub qdd: Option<Vec<f64>>,
}

/// Reads and checks a states file for a robot with `dof` joints.
pub fn read_states(path: &Path, dof: usize) -> Result<Vec<State>, CliError> {
    let file = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::new(format!("{file}: cannot read the states file ({e})")))?;
    let parsed: StatesFile = dob_design::design::json::from_str(&text)
        .map_err(|e| CliError::new(format!("{file}: not a valid states file ({e})")))?;
    for (k, state) in parsed.states.iter().enumerate() {
        let vectors = [
            ("q", Some(&state.q)),
            ("qd", Some(&state.qd)),
            ("qdd", state.qdd.as_ref()),
        ];
        for (name, values) in vectors {
            let Some(values) = values else { continue };
            if values.len() != dof {
                return Err(CliError::new(format!(
                    "{file}: state {k}: '{name}' has {} entries but the robot has {dof} joints",
                    values.len()
                )));
            }
        }
    }
    Ok(parsed.states)
}

/// `{"joints": [names], "gravity": [x, y, z], "states": [..]}`
#[derive(Serialize)]
pub struct EvalOutput {
    pub joints: Vec<String>,
    pub gravity: [f64; 3],
    pub states: Vec<EvaluatedState>,
}

/// The dynamics at one state: M(q), C(q, q̇), G(q) and, when q̈ was given, τ = M q̈ + C q̇ + G.
#[derive(Serialize)]
#[allow(non_snake_case)]
pub struct EvaluatedState {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qdd: Option<Vec<f64>>,
    pub M: Vec<Vec<f64>>,
    pub C: Vec<Vec<f64>>,
    pub G: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau: Option<Vec<f64>>,
}
