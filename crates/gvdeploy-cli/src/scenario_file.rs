//! The TOML scenario format: every number the paper fixes is a field, with the paper's value as
//! default, so a file holds only what differs. Errors name the file, the key and its line.

use anyhow::{anyhow, Result};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::QuadrotorParams;
use gvdeploy::qp::QpSolverKind;
use gvdeploy::sim::{AgentSpec, Fault, FaultKind, Scenario};
use gvdeploy::voronoi::CellApproximation;
use nalgebra::Matrix2;
use serde::Deserialize;
use std::path::{Path, PathBuf};

use crate::run::PlantArg;

/// A parsed, validated scenario file.
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    pub scenario: Scenario,
    pub plant: PlantArg,
    pub quadrotor: QuadrotorParams,
    pub output: OutputSpec,
    /// The file's name and text, to place the errors found after parsing.
    source: Option<(String, String)>,
}

/// Which outputs a run writes, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    pub directory: PathBuf,
    pub steps: bool,
    pub trajectory: bool,
    pub figures: bool,
    pub decimation: usize,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            directory: PathBuf::from("out"),
            steps: true,
            trajectory: true,
            figures: true,
            decimation: 1,
        }
    }
}

impl ScenarioFile {
    /// The paper's scenario, as `gvdeploy run` with no file runs it.
    pub fn paper() -> Self {
        Self {
            scenario: Scenario::paper(),
            plant: PlantArg::Quadrotor,
            quadrotor: QuadrotorParams::default(),
            output: OutputSpec::default(),
            source: None,
        }
    }

    /// A library error found while running this scenario, as a one-line message that names the
    /// file, and the key (with its line) where one is to blame.
    pub fn explain(&self, e: gvdeploy::Error) -> anyhow::Error {
        let Some((name, text)) = &self.source else {
            return anyhow!("{e}");
        };
        let c = Ctx { text, name };
        match &e {
            gvdeploy::Error::InfeasibleStart { agent, .. }
                if self.scenario.agents[*agent].initial.is_some() =>
            {
                c.err(&format!("agents[{}].initial", agent + 1), &e)
            }
            gvdeploy::Error::ForAgent { source, .. } => match source.as_ref() {
                gvdeploy::Error::LmiInfeasible { .. }
                    if find_key_line(text, "controller.gain_rho").is_some() =>
                {
                    c.err("controller.gain_rho", &e)
                }
                _ => anyhow!("{name}: {e}"),
            },
            _ => anyhow!("{name}: {e}"),
        }
    }
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileToml {
    duration: Option<f64>,
    seed: Option<i64>,
    workspace: Option<WorkspaceToml>,
    fleet: Option<FleetToml>,
    agents: Option<Vec<AgentToml>>,
    faults: Option<Vec<FaultToml>>,
    controller: Option<ControllerToml>,
    plant: Option<PlantToml>,
    output: Option<OutputToml>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkspaceToml {
    vertices: Vec<[f64; 2]>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FleetToml {
    count: Option<i64>,
    half_extent: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct AgentToml {
    initial: Option<[f64; 2]>,
    half_extent: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultToml {
    agent: i64,
    start: f64,
    kind: String,
    bias: Option<[f64; 2]>,
    rate: Option<[f64; 2]>,
    limit: Option<[f64; 2]>,
    half_extent: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ControllerToml {
    #[serde(rename = "Ts")]
    ts: Option<f64>,
    horizon: Option<i64>,
    #[serde(rename = "Q")]
    q: Option<[[f64; 2]; 2]>,
    #[serde(rename = "R")]
    r: Option<[[f64; 2]; 2]>,
    terminal_lambda: Option<f64>,
    v_max: Option<[f64; 2]>,
    objective_rate: Option<f64>,
    #[serde(rename = "L")]
    l: Option<[[f64; 2]; 2]>,
    gain_lambda: Option<f64>,
    gain_rho: Option<f64>,
    rpi_epsilon: Option<f64>,
    qp_solver: Option<String>,
    chord_tolerance: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct PlantToml {
    kind: Option<String>,
    quadrotor: Option<QuadrotorToml>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct QuadrotorToml {
    mass: Option<f64>,
    motor_gain: Option<f64>,
    moment_coeff: Option<f64>,
    arm: Option<f64>,
    inertia: Option<[f64; 3]>,
    gravity: Option<f64>,
    altitude: Option<f64>,
    q_z: Option<[f64; 2]>,
    r_z: Option<f64>,
    q_yaw: Option<[f64; 2]>,
    r_yaw: Option<f64>,
    q_tilt: Option<[f64; 3]>,
    r_tilt: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct OutputToml {
    directory: Option<String>,
    steps: Option<bool>,
    trajectory: Option<bool>,
    figures: Option<bool>,
    decimation: Option<i64>,
}

/// Reads and validates a scenario file.
pub fn load(path: &Path) -> Result<ScenarioFile> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow!("cannot read {}: {e}", path.display()))?;
    parse(&text, &path.display().to_string())
}

/// Parses and validates scenario text; `name` is the file name for the messages.
pub fn parse(text: &str, name: &str) -> Result<ScenarioFile> {
    let raw: FileToml = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        let key = e.span().and_then(|s| key_at(text, s.start));
        let msg = e.message().replace('\n', " ");
        match (line, key) {
            (Some(l), Some(k)) => anyhow!("{name}:{l}: {k}: {msg}"),
            (Some(l), None) => anyhow!("{name}:{l}: {msg}"),
            _ => anyhow!("{name}: {msg}"),
        }
    })?;
    let ctx = Ctx { text, name };
    let mut file = build(raw, &ctx)?;
    file.source = Some((name.to_string(), text.to_string()));
    Ok(file)
}

struct Ctx<'a> {
    text: &'a str,
    name: &'a str,
}

impl Ctx<'_> {
    /// An error about `key` (a dotted path like `controller.horizon`), with its line if found.
    fn err(&self, key: &str, what: impl std::fmt::Display) -> anyhow::Error {
        match find_key_line(self.text, key) {
            Some(l) => anyhow!("{}:{l}: {key}: {what}", self.name),
            None => anyhow!("{}: {key}: {what}", self.name),
        }
    }

    /// The value named `name` among `options`, or an error listing them.
    fn choice<T: Copy>(
        &self,
        key: &str,
        name: &str,
        what: &str,
        options: &[(&str, T)],
    ) -> Result<T> {
        options
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, v)| v)
            .ok_or_else(|| {
                let allowed: Vec<String> =
                    options.iter().map(|(n, _)| format!("\"{n}\"")).collect();
                self.err(
                    key,
                    format!(
                        "\"{name}\" is not a {what}; allowed: {}",
                        allowed.join(", ")
                    ),
                )
            })
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("{v} is out of range; allowed: a finite number > 0"),
            ))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("{v} is out of range; allowed: a finite number >= 0"),
            ))
        }
    }

    fn open_unit(&self, key: &str, v: f64, upper_closed: bool) -> Result<f64> {
        let ok = v > 0.0 && (v < 1.0 || (upper_closed && v == 1.0));
        if ok {
            Ok(v)
        } else {
            let allowed = if upper_closed {
                "0 < value <= 1"
            } else {
                "0 < value < 1"
            };
            Err(self.err(key, format!("{v} is out of range; allowed: {allowed}")))
        }
    }

    fn vec2(&self, key: &str, v: [f64; 2], non_negative: bool) -> Result<Vec2> {
        for x in v {
            if !x.is_finite() || (non_negative && x < 0.0) {
                let allowed = if non_negative {
                    "finite numbers >= 0"
                } else {
                    "finite numbers"
                };
                return Err(self.err(key, format!("{v:?} is out of range; allowed: {allowed}")));
            }
        }
        Ok(Vec2::new(v[0], v[1]))
    }

    fn matrix(&self, key: &str, m: [[f64; 2]; 2], kind: Definiteness) -> Result<Matrix2<f64>> {
        let mat = Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1]);
        if mat.iter().any(|v| !v.is_finite()) {
            return Err(self.err(key, "entries must be finite numbers"));
        }
        if kind == Definiteness::Any {
            return Ok(mat);
        }
        if (mat[(0, 1)] - mat[(1, 0)]).abs() > 1e-12 {
            return Err(self.err(key, "must be symmetric"));
        }
        let (tr, det) = (mat.trace(), mat.determinant());
        let min_eig = tr / 2.0 - ((tr / 2.0).powi(2) - det).max(0.0).sqrt();
        let ok = match kind {
            Definiteness::PositiveDefinite => min_eig > 0.0,
            _ => min_eig >= -1e-12,
        };
        if !ok {
            let what = if kind == Definiteness::PositiveDefinite {
                "positive definite"
            } else {
                "positive semidefinite"
            };
            return Err(self.err(
                key,
                format!("must be {what} (smallest eigenvalue {min_eig:.4})"),
            ));
        }
        Ok(mat)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Definiteness {
    Any,
    PositiveSemidefinite,
    PositiveDefinite,
}

fn build(raw: FileToml, c: &Ctx) -> Result<ScenarioFile> {
    let mut f = ScenarioFile::paper();
    let sc = &mut f.scenario;
    if let Some(d) = raw.duration {
        sc.duration = c.positive("duration", d)?;
    }
    if let Some(s) = raw.seed {
        sc.seed = u64::try_from(s).map_err(|_| {
            c.err(
                "seed",
                format!("{s} is out of range; allowed: an integer >= 0"),
            )
        })?;
    }
    if let Some(w) = raw.workspace {
        let pts: Vec<Vec2> = w.vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
        sc.workspace = ConvexPolygon::from_boundary(&pts, "workspace")
            .map_err(|e| c.err("workspace.vertices", e))?;
    }
    // controller
    let ct = raw.controller.unwrap_or_default();
    let p = &mut sc.controller;
    if let Some(v) = ct.ts {
        p.ts = c.positive("controller.Ts", v)?;
    }
    if let Some(h) = ct.horizon {
        if !(1..=50).contains(&h) {
            return Err(c.err(
                "controller.horizon",
                format!("{h} is out of range; allowed: an integer from 1 to 50"),
            ));
        }
        p.horizon = h as usize;
    }
    if let Some(m) = ct.q {
        p.q = c.matrix("controller.Q", m, Definiteness::PositiveSemidefinite)?;
    }
    if let Some(m) = ct.r {
        p.r = c.matrix("controller.R", m, Definiteness::PositiveDefinite)?;
    }
    if let Some(m) = ct.l {
        p.l = c.matrix("controller.L", m, Definiteness::Any)?;
        let radius = (Matrix2::identity() - p.l)
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        if radius >= 1.0 {
            return Err(c.err("controller.L", format!("I − L must be Schur stable for the observer (spectral radius {radius:.4} >= 1)")));
        }
    }
    if let Some(v) = ct.terminal_lambda {
        p.terminal_lambda = c.open_unit("controller.terminal_lambda", v, true)?;
    }
    if let Some(v) = ct.v_max {
        let v = c.vec2("controller.v_max", v, true)?;
        c.positive("controller.v_max", v.min())?;
        p.v_max = v;
    }
    if let Some(v) = ct.objective_rate {
        p.objective_rate = c.non_negative("controller.objective_rate", v)?;
    }
    if let Some(v) = ct.gain_lambda {
        p.gain_lambda = c.open_unit("controller.gain_lambda", v, false)?;
    }
    if let Some(v) = ct.gain_rho {
        p.gain_rho = c.positive("controller.gain_rho", v)?;
    }
    if let Some(v) = ct.rpi_epsilon {
        p.rpi_epsilon = c.positive("controller.rpi_epsilon", v)?;
    }
    if let Some(s) = ct.qp_solver {
        p.solver = c.choice(
            "controller.qp_solver",
            &s,
            "solver",
            &[
                ("active-set", QpSolverKind::ActiveSet),
                ("clarabel", QpSolverKind::Clarabel),
            ],
        )?;
    }
    if let Some(t) = ct.chord_tolerance {
        p.approximation =
            CellApproximation::Tolerance(c.positive("controller.chord_tolerance", t)?);
    }
    if sc.duration < p.ts {
        return Err(c.err(
            "duration",
            format!(
                "{} s is shorter than one control period Ts = {} s",
                sc.duration, p.ts
            ),
        ));
    }
    // fleet
    let fleet = raw.fleet.unwrap_or_default();
    let default_half = match fleet.half_extent {
        Some(h) => c.vec2("fleet.half_extent", h, true)?,
        None => Vec2::new(0.2, 0.2),
    };
    let listed = raw.agents.unwrap_or_default();
    let count = match fleet.count {
        Some(n) if !(1..=1000).contains(&n) => {
            return Err(c.err(
                "fleet.count",
                format!("{n} is out of range; allowed: 1 to 1000 agents"),
            ))
        }
        Some(n) if (n as usize) < listed.len() => {
            return Err(c.err(
                "fleet.count",
                format!("{n} is fewer than the {} [[agents]] listed", listed.len()),
            ))
        }
        Some(n) => n as usize,
        None if listed.is_empty() => 4,
        None => listed.len(),
    };
    sc.agents = (0..count)
        .map(|i| {
            let a = listed.get(i);
            let key = format!("agents[{}]", i + 1);
            let half_extent = match a.and_then(|a| a.half_extent) {
                Some(h) => c.vec2(&format!("{key}.half_extent"), h, true)?,
                None => default_half,
            };
            let initial = match a.and_then(|a| a.initial) {
                Some(x) => {
                    let x = c.vec2(&format!("{key}.initial"), x, false)?;
                    if sc.workspace.margin(x) < 0.0 {
                        return Err(c.err(
                            &format!("{key}.initial"),
                            format!("[{}, {}] is outside the workspace", x.x, x.y),
                        ));
                    }
                    Some(x)
                }
                None => None,
            };
            Ok(AgentSpec {
                initial,
                half_extent,
            })
        })
        .collect::<Result<_>>()?;
    // faults
    sc.faults.clear();
    for (k, ft) in raw.faults.unwrap_or_default().into_iter().enumerate() {
        let key = format!("faults[{}]", k + 1);
        if ft.agent < 1 || ft.agent as usize > count {
            return Err(c.err(
                &format!("{key}.agent"),
                format!("{} is not an agent; allowed: 1 to {count}", ft.agent),
            ));
        }
        let agent = ft.agent as usize - 1;
        let r0 = sc.agents[agent].half_extent;
        let start = c.non_negative(&format!("{key}.start"), ft.start)?;
        let within = |name: &str, v: Vec2| -> Result<Vec2> {
            if v.x.abs() <= r0.x + 1e-12 && v.y.abs() <= r0.y + 1e-12 {
                Ok(v)
            } else {
                Err(c.err(
                    &format!("{key}.{name}"),
                    format!("[{}, {}] exceeds agent {}'s rectangle R0 = ±[{}, {}]; the guarantees assume |r| <= R0", v.x, v.y, ft.agent, r0.x, r0.y),
                ))
            }
        };
        let need = |name: &str, v: Option<[f64; 2]>| -> Result<Vec2> {
            match v {
                Some(v) => c.vec2(&format!("{key}.{name}"), v, false),
                None => Err(c.err(&key, format!("kind \"{}\" needs `{name}`", ft.kind))),
            }
        };
        let kind = match ft.kind.as_str() {
            "constant_bias" => FaultKind::ConstantBias(within("bias", need("bias", ft.bias)?)?),
            "drift" => {
                let limit = match ft.limit {
                    Some(l) => within("limit", c.vec2(&format!("{key}.limit"), l, true)?)?,
                    None => r0,
                };
                FaultKind::Drift { rate: need("rate", ft.rate)?, limit }
            }
            "noise" => {
                let half_extent = match ft.half_extent {
                    Some(h) => within("half_extent", c.vec2(&format!("{key}.half_extent"), h, true)?)?,
                    None => r0,
                };
                FaultKind::UniformNoise { half_extent }
            }
            other => {
                return Err(c.err(
                    &format!("{key}.kind"),
                    format!("\"{other}\" is not a fault kind; allowed: \"constant_bias\", \"drift\", \"noise\""),
                ))
            }
        };
        sc.faults.push(Fault { agent, start, kind });
    }
    // plant
    let plant = raw.plant.unwrap_or_default();
    if let Some(k) = plant.kind {
        f.plant = c.choice(
            "plant.kind",
            &k,
            "plant",
            &[
                ("quadrotor", PlantArg::Quadrotor),
                ("integrator", PlantArg::Integrator),
            ],
        )?;
    }
    if let Some(q) = plant.quadrotor {
        let qp = &mut f.quadrotor;
        let pos = |key: &str, v: Option<f64>, slot: &mut f64| -> Result<()> {
            if let Some(v) = v {
                *slot = c.positive(&format!("plant.quadrotor.{key}"), v)?;
            }
            Ok(())
        };
        pos("mass", q.mass, &mut qp.mass)?;
        pos("motor_gain", q.motor_gain, &mut qp.motor_gain)?;
        pos("moment_coeff", q.moment_coeff, &mut qp.moment_coeff)?;
        pos("arm", q.arm, &mut qp.arm)?;
        pos("gravity", q.gravity, &mut qp.gravity)?;
        pos("altitude", q.altitude, &mut qp.altitude)?;
        pos("r_z", q.r_z, &mut qp.r_z)?;
        pos("r_yaw", q.r_yaw, &mut qp.r_yaw)?;
        pos("r_tilt", q.r_tilt, &mut qp.r_tilt)?;
        if let Some(i) = q.inertia {
            for (slot, v) in qp.inertia.iter_mut().zip(i) {
                *slot = c.positive("plant.quadrotor.inertia", v)?;
            }
        }
        let nonneg = |key: &str, v: &[f64]| -> Result<()> {
            v.iter().try_for_each(|&x| {
                c.non_negative(&format!("plant.quadrotor.{key}"), x)
                    .map(|_| ())
            })
        };
        if let Some(v) = q.q_z {
            nonneg("q_z", &v)?;
            qp.q_z = v;
        }
        if let Some(v) = q.q_yaw {
            nonneg("q_yaw", &v)?;
            qp.q_yaw = v;
        }
        if let Some(v) = q.q_tilt {
            nonneg("q_tilt", &v)?;
            qp.q_tilt = v;
        }
        if qp.hover_duty() >= 1.0 {
            return Err(c.err(
                "plant.quadrotor.mass",
                format!(
                    "hover needs duty cycles of {:.3} > 1: the motors cannot lift this mass",
                    qp.hover_duty()
                ),
            ));
        }
    }
    // output
    if let Some(o) = raw.output {
        if let Some(d) = o.directory {
            f.output.directory = PathBuf::from(d);
        }
        f.output.steps = o.steps.unwrap_or(true);
        f.output.trajectory = o.trajectory.unwrap_or(true);
        f.output.figures = o.figures.unwrap_or(true);
        if let Some(d) = o.decimation {
            if d < 1 {
                return Err(c.err(
                    "output.decimation",
                    format!("{d} is out of range; allowed: an integer >= 1"),
                ));
            }
            f.output.decimation = d as usize;
        }
    }
    Ok(f)
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|&b| b == b'\n')
        .count()
        + 1
}

/// The dotted key whose value starts at `offset`: `[table].key` from the line and the nearest
/// table header above it.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text[start..].lines().next()?;
    let key = line.split('=').next()?.trim();
    if key.is_empty() || key.starts_with('[') || !line.contains('=') {
        return None;
    }
    let table = text[..start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| {
            l.trim_matches(|ch| ch == '[' || ch == ']')
                .trim()
                .to_string()
        });
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

/// The line where a dotted key (`controller.horizon`, `agents[2].initial`) is set, if found.
fn find_key_line(text: &str, key: &str) -> Option<usize> {
    let (table, leaf) = match key.rsplit_once('.') {
        Some((t, l)) => (Some(t), l),
        None => (None, key),
    };
    // `agents[2]` means the 2nd `[[agents]]` table
    let (table_name, index) = match table {
        Some(t) => match t.split_once('[') {
            Some((name, rest)) => (
                Some(name.to_string()),
                rest.trim_end_matches(']').parse::<usize>().ok(),
            ),
            None => (Some(t.to_string()), None),
        },
        None => (None, None),
    };
    let mut current: Option<String> = None;
    let mut seen = 0usize;
    let mut header_line = None;
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.starts_with('[') {
            let name = l
                .trim_matches(|ch| ch == '[' || ch == ']')
                .trim()
                .to_string();
            if Some(&name) == table_name.as_ref() {
                seen += 1;
                if index.is_none_or(|k| k == seen) {
                    header_line = Some(i + 1);
                }
            }
            current = Some(name);
            continue;
        }
        let in_table = match (&table_name, &current) {
            (None, None) => true,
            (Some(t), Some(c)) => t == c && index.is_none_or(|k| k == seen),
            _ => false,
        };
        if in_table && l.split('=').next().map(str::trim) == Some(leaf) && l.contains('=') {
            return Some(i + 1);
        }
    }
    header_line
}
