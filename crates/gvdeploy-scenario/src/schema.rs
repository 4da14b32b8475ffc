//! The TOML scenario format as serde types: every field optional (the paper's value is the
//! default) and wrapped in [`Spanned`], so an error can name the line of the key at fault.

use serde::Deserialize;
use toml::Spanned;

/// A spanned optional value.
pub type Field<T> = Option<Spanned<T>>;

/// The whole file.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FileToml {
    pub duration: Field<f64>,
    pub seed: Field<i64>,
    pub workspace: Field<WorkspaceToml>,
    pub fleet: Field<FleetToml>,
    pub agents: Option<Vec<Spanned<AgentToml>>>,
    pub faults: Option<Vec<Spanned<FaultToml>>>,
    pub controller: Field<ControllerToml>,
    pub plant: Field<PlantToml>,
    pub output: Field<OutputToml>,
    pub sweep: Field<SweepToml>,
}

/// `[sweep]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SweepToml {
    pub fault_start: Field<[f64; 2]>,
    pub fault_magnitude: Field<[f64; 2]>,
    pub workspace_jitter: Field<f64>,
}

/// `[workspace]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceToml {
    pub vertices: Spanned<Vec<[f64; 2]>>,
}

/// `[fleet]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FleetToml {
    pub count: Field<i64>,
    pub half_extent: Field<[f64; 2]>,
}

/// One `[[agents]]` table.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AgentToml {
    pub initial: Field<[f64; 2]>,
    pub half_extent: Field<[f64; 2]>,
}

/// One `[[faults]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultToml {
    pub agent: Spanned<i64>,
    pub start: Spanned<f64>,
    pub kind: Spanned<String>,
    pub bias: Field<[f64; 2]>,
    pub rate: Field<[f64; 2]>,
    pub limit: Field<[f64; 2]>,
    pub half_extent: Field<[f64; 2]>,
    pub beyond_rectangle: Field<bool>,
    pub file: Field<String>,
    pub errors: Field<Vec<[f64; 3]>>,
}

/// `[controller]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ControllerToml {
    #[serde(rename = "Ts")]
    pub ts: Field<f64>,
    pub horizon: Field<i64>,
    #[serde(rename = "Q")]
    pub q: Field<[[f64; 2]; 2]>,
    #[serde(rename = "R")]
    pub r: Field<[[f64; 2]; 2]>,
    pub terminal_lambda: Field<f64>,
    pub v_max: Field<[f64; 2]>,
    pub objective_rate: Field<f64>,
    pub input_change: Field<f64>,
    pub comm_range: Field<f64>,
    pub h_max: Field<f64>,
    #[serde(rename = "L")]
    pub l: Field<[[f64; 2]; 2]>,
    pub gain_lambda: Field<f64>,
    pub gain_rho: Field<f64>,
    pub rpi_epsilon: Field<f64>,
    pub qp_solver: Field<String>,
    pub chord_tolerance: Field<f64>,
    pub guarantee: Field<String>,
}

/// `[plant]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PlantToml {
    pub kind: Field<String>,
    pub quadrotor: Field<QuadrotorToml>,
}

/// `[plant.quadrotor]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct QuadrotorToml {
    pub mass: Field<f64>,
    pub motor_gain: Field<f64>,
    pub moment_coeff: Field<f64>,
    pub arm: Field<f64>,
    pub inertia: Field<[f64; 3]>,
    pub gravity: Field<f64>,
    pub altitude: Field<f64>,
    pub q_z: Field<[f64; 2]>,
    pub r_z: Field<f64>,
    pub q_yaw: Field<[f64; 2]>,
    pub r_yaw: Field<f64>,
    pub q_tilt: Field<[f64; 3]>,
    pub r_tilt: Field<f64>,
}

/// `[output]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct OutputToml {
    pub directory: Field<String>,
    pub steps: Field<bool>,
    pub trajectory: Field<bool>,
    pub figures: Field<bool>,
    pub decimation: Field<i64>,
    pub positions: Field<bool>,
    pub detail_agents: Field<Vec<i64>>,
}
