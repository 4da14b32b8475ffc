//! The TOML scenario format as serde types: every field optional (the paper's value is the
//! default) and wrapped in [`Spanned`], so an error can name the line of the key at fault.

use serde::Deserialize;
use toml::Spanned;

/// A spanned optional value.
pub type Field<T> = Option<Spanned<T>>;

/// An array of exactly `N` values: a longer one is refused, not cut (serde's fixed-size arrays
/// drop what follows the `N`th value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arr<T, const N: usize>(pub [T; N]);

/// `[x, y]`.
pub type A2 = Arr<f64, 2>;

/// An `[x, y]` as the library's vector.
pub fn vec2(v: A2) -> gvdeploy::geometry::Vec2 {
    gvdeploy::geometry::Vec2::new(v[0], v[1])
}
/// A 2 × 2 matrix, `[[a, b], [c, d]]`.
pub type M2 = Arr<Arr<f64, 2>, 2>;

impl<T, const N: usize> std::ops::Deref for Arr<T, N> {
    type Target = [T; N];
    fn deref(&self) -> &[T; N] {
        &self.0
    }
}

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Arr<T, N> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Exact<T, const N: usize>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>, const N: usize> serde::de::Visitor<'de> for Exact<T, N> {
            type Value = Arr<T, N>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "an array of exactly {N} values")
            }
            fn visit_seq<S: serde::de::SeqAccess<'de>>(
                self,
                mut seq: S,
            ) -> Result<Self::Value, S::Error> {
                let mut got = Vec::with_capacity(N);
                while let Some(v) = seq.next_element::<T>()? {
                    got.push(v);
                }
                let n = got.len();
                <[T; N]>::try_from(got)
                    .map(Arr)
                    .map_err(|_| serde::de::Error::invalid_length(n, &self))
            }
        }
        d.deserialize_seq(Exact::<T, N>(std::marker::PhantomData))
    }
}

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
    pub obstacles: Option<Vec<Spanned<ObstacleToml>>>,
    pub controller: Field<ControllerToml>,
    pub plant: Field<PlantToml>,
    pub output: Field<OutputToml>,
    pub sweep: Field<SweepToml>,
    pub density: Field<DensityToml>,
}

/// `[density]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DensityToml {
    pub kind: Field<String>,
    pub floor: Field<f64>,
    pub gaussians: Option<Vec<Spanned<GaussianToml>>>,
    pub file: Field<String>,
    pub values: Field<Vec<Vec<f64>>>,
    pub extent: Field<M2>,
}

/// One `[[density.gaussians]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaussianToml {
    pub mean: Spanned<A2>,
    pub sigma: Field<A2>,
    pub covariance: Field<M2>,
    pub weight: Field<f64>,
    pub velocity: Field<A2>,
}

/// `[sweep]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SweepToml {
    pub fault_start: Field<A2>,
    pub fault_magnitude: Field<A2>,
    pub workspace_jitter: Field<f64>,
}

/// `[workspace]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceToml {
    pub vertices: Spanned<Vec<A2>>,
}

/// One `[[obstacles]]` table: a convex polygon inside the workspace.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleToml {
    pub vertices: Spanned<Vec<A2>>,
}

/// `[fleet]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FleetToml {
    pub count: Field<i64>,
    pub half_extent: Field<A2>,
}

/// One `[[agents]]` table.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AgentToml {
    pub initial: Field<A2>,
    pub half_extent: Field<A2>,
}

/// One `[[faults]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultToml {
    pub agent: Spanned<i64>,
    pub start: Spanned<f64>,
    pub kind: Spanned<String>,
    pub bias: Field<A2>,
    pub rate: Field<A2>,
    pub limit: Field<A2>,
    pub half_extent: Field<A2>,
    pub beyond_rectangle: Field<bool>,
    pub file: Field<String>,
    pub errors: Field<Vec<Arr<f64, 3>>>,
}

/// `[controller]`.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ControllerToml {
    #[serde(rename = "Ts")]
    pub ts: Field<f64>,
    pub horizon: Field<i64>,
    #[serde(rename = "Q")]
    pub q: Field<M2>,
    #[serde(rename = "R")]
    pub r: Field<M2>,
    pub terminal_lambda: Field<f64>,
    pub v_max: Field<A2>,
    pub objective_rate: Field<f64>,
    pub input_change: Field<f64>,
    pub comm_range: Field<f64>,
    pub h_max: Field<f64>,
    #[serde(rename = "L")]
    pub l: Field<M2>,
    pub gain_lambda: Field<f64>,
    pub gain_rho: Field<f64>,
    pub rpi_epsilon: Field<f64>,
    pub qp_solver: Field<String>,
    pub chord_tolerance: Field<f64>,
    pub guarantee: Field<String>,
    pub objective: Field<String>,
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
    pub inertia: Field<Arr<f64, 3>>,
    pub gravity: Field<f64>,
    pub altitude: Field<f64>,
    pub q_z: Field<A2>,
    pub r_z: Field<f64>,
    pub q_yaw: Field<A2>,
    pub r_yaw: Field<f64>,
    pub q_tilt: Field<Arr<f64, 3>>,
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
    pub fig4_agents: Field<Vec<i64>>,
}
