//! TOML → [`Scenario`], section by section. Only what the file format itself decides is checked
//! here (names of choices, integers that must fit, the fleet's count against its list, a fault's
//! required keys); every rule of the scenario is the library's, in `Scenario::plan`.

use super::keys::KeyLines;
use super::schema::{
    vec2, ControllerToml, FileToml, FleetToml, OutputToml, PlantToml, QuadrotorToml, A2, M2,
};
use super::{OutputSpec, ScenarioFile};
use crate::error::Refused as Result;
use gvdeploy::design::DesignParams;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::QuadrotorParams;
use gvdeploy::qp::QpSolverKind;
use gvdeploy::sim::{AgentSpec, Guarantee, PlantModel, Scenario, MAX_WORKSPACE_VERTICES};
use gvdeploy::voronoi::CellApproximation;
use nalgebra::Matrix2;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// Most agents a file may declare.
pub const MAX_AGENTS: i64 = 100_000;

/// The scenario of a parsed file; `keys` learns where each key stands.
pub fn build(raw: FileToml, base: Option<&Path>, keys: &mut KeyLines) -> Result<ScenarioFile> {
    let mut file = ScenarioFile::paper();
    // a file's Fig. 4 is its own (the paper's file says so)
    file.output.fig4_agents = None;
    let sc = &mut file.scenario;
    if let Some(d) = raw.duration {
        sc.duration = keys.take("duration", d);
    }
    if let Some(s) = raw.seed {
        let s = keys.take("seed", s);
        sc.seed = u64::try_from(s).map_err(|_| {
            keys.err(
                "seed",
                format!("{s} is out of range; allowed: an integer >= 0"),
            )
        })?;
    }
    if let Some(w) = raw.workspace {
        let w = keys.take("workspace", w);
        let pts: Vec<Vec2> = keys
            .take("workspace.vertices", w.vertices)
            .iter()
            .map(|p| Vec2::new(p[0], p[1]))
            .collect();
        // before the hull, whose convexity check grows with the square of the count
        if pts.len() > MAX_WORKSPACE_VERTICES {
            let msg = format!(
                "{} vertices; allowed: at most {MAX_WORKSPACE_VERTICES}",
                pts.len()
            );
            return Err(keys.err("workspace.vertices", msg));
        }
        sc.workspace = ConvexPolygon::from_boundary(&pts)
            .map_err(|e| keys.err("workspace.vertices", super::explain::geometry(&e)))?;
    }
    let controller_toml = raw.controller.map(|c| keys.take("controller", c));
    controller(controller_toml.unwrap_or_default(), sc, keys)?;
    let listed = raw.agents.unwrap_or_default();
    let fleet_toml = raw.fleet.map(|f| keys.take("fleet", f));
    fleet(fleet_toml.unwrap_or_default(), listed, sc, keys)?;
    sc.faults = raw
        .faults
        .unwrap_or_default()
        .into_iter()
        .enumerate()
        .map(|(k, f)| crate::faults::fault(k, f, sc, base, keys))
        .collect::<Result<_>>()?;
    sc.obstacles = (raw.obstacles.unwrap_or_default().into_iter().enumerate())
        .map(|(k, o)| super::obstacles::obstacle(k, o, keys))
        .collect::<Result<_>>()?;
    let plant_toml = raw.plant.map(|p| keys.take("plant", p));
    plant(plant_toml.unwrap_or_default(), &mut file, keys)?;
    if let Some(o) = raw.output {
        let count = file.scenario.agents.len();
        file.output = output(keys.take("output", o), count, keys)?;
    }
    if let Some(s) = raw.sweep {
        file.sweep = sweep(keys.take("sweep", s), keys)?;
    }
    if let Some(d) = raw.density {
        let d = keys.take("density", d);
        let w = &file.scenario.workspace;
        file.scenario.density = Some(crate::density::density(d, (base, w), keys)?);
    }
    crate::density::weigh_objective(&mut file.scenario);
    Ok(file)
}

fn matrix(m: M2) -> Matrix2<f64> {
    Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1])
}

/// The value named `name` among `options`, or an error listing them.
fn choice<T: Copy>(
    keys: &KeyLines,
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
            let allowed: Vec<String> = options.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            let name = crate::text::printable(name);
            let msg = format!(
                "\"{name}\" is not a {what}; allowed: {}",
                allowed.join(", ")
            );
            keys.err(key, msg)
        })
}

fn controller(ct: ControllerToml, sc: &mut Scenario, keys: &mut KeyLines) -> Result<()> {
    if let Some(r) = ct.comm_range {
        sc.controller.comm_range = Some(keys.take("controller.comm_range", r));
    }
    if let Some(h) = ct.h_max {
        sc.controller.h_max = Some(keys.take("controller.h_max", h));
    }
    let (tube, agent) = (&mut sc.controller.tube, &mut sc.controller.agent);
    let mpc = &mut agent.mpc;
    let mut set = |key: &str, v: Option<Spanned<f64>>, slot: &mut f64| {
        if let Some(v) = v {
            *slot = keys.take(&format!("controller.{key}"), v);
        }
    };
    set("Ts", ct.ts, &mut tube.ts);
    set(
        "terminal_lambda",
        ct.terminal_lambda,
        &mut mpc.terminal_lambda,
    );
    set(
        "objective_rate",
        ct.objective_rate,
        &mut agent.objective_rate,
    );
    set("gain_lambda", ct.gain_lambda, &mut tube.gain_lambda);
    set("gain_rho", ct.gain_rho, &mut tube.gain_rho);
    set("rpi_epsilon", ct.rpi_epsilon, &mut tube.rpi_epsilon);
    if let Some(h) = ct.horizon {
        let h = keys.take("controller.horizon", h);
        mpc.horizon = usize::try_from(h).map_err(|_| {
            keys.err(
                "controller.horizon",
                format!("{h} is out of range; allowed: an integer from 1 to 50"),
            )
        })?;
    }
    let mut set_matrix = |key: &str, v: Option<Spanned<M2>>, slot: &mut Matrix2<f64>| {
        if let Some(v) = v {
            *slot = matrix(keys.take(&format!("controller.{key}"), v));
        }
    };
    set_matrix("Q", ct.q, &mut mpc.q);
    set_matrix("R", ct.r, &mut mpc.r);
    set_matrix("L", ct.l, &mut tube.l);
    if let Some(v) = ct.v_max {
        tube.v_max = vec2(keys.take("controller.v_max", v));
    }
    if let Some(s) = ct.qp_solver {
        let s = keys.take("controller.qp_solver", s);
        let options = [
            ("active-set", QpSolverKind::ActiveSet),
            ("clarabel", QpSolverKind::Clarabel),
        ];
        mpc.solver = choice(keys, "controller.qp_solver", &s, "solver", &options)?;
    }
    if let Some(d) = ct.input_change {
        mpc.input_change = Some(keys.take("controller.input_change", d));
    }
    if let Some(t) = ct.chord_tolerance {
        let t = keys.take("controller.chord_tolerance", t);
        agent.approximation = CellApproximation::Tolerance(t);
    }
    // the one key whose default is not the paper's: a file is held to its rectangles unless it
    // says otherwise
    sc.controller.guarantee = match ct.guarantee {
        Some(g) => {
            let g = keys.take("controller.guarantee", g);
            let options = [
                ("rectangle", Guarantee::Rectangle),
                ("declared", Guarantee::Declared),
            ];
            choice(keys, "controller.guarantee", &g, "guarantee", &options)?
        }
        None => Guarantee::Rectangle,
    };
    if let Some(o) = ct.objective {
        let o = keys.take("controller.objective", o);
        let options = [("chebyshev", false), ("centroid", true)];
        if choice(
            keys,
            "controller.objective",
            &o,
            "known objective",
            &options,
        )? {
            // weighed by the file's density once it is read (density::weigh_objective)
            let uniform = std::sync::Arc::new(gvdeploy::density::Density::Uniform);
            sc.controller.agent.objective = gvdeploy::agent::Objective::Centroid(uniform);
        }
    }
    Ok(())
}

fn fleet(
    fleet: FleetToml,
    listed: Vec<Spanned<super::schema::AgentToml>>,
    sc: &mut Scenario,
    keys: &mut KeyLines,
) -> Result<()> {
    let default_half = match fleet.half_extent {
        Some(h) => vec2(keys.take("fleet.half_extent", h)),
        None => DesignParams::paper().half_extent,
    };
    let count = match fleet.count {
        Some(n) => {
            let n = keys.take("fleet.count", n);
            if !(1..=MAX_AGENTS).contains(&n) {
                let msg = format!("{n} is out of range; allowed: 1 to {MAX_AGENTS} agents");
                return Err(keys.err("fleet.count", msg));
            }
            if (n as usize) < listed.len() {
                let msg = format!("{n} is fewer than the {} [[agents]] listed", listed.len());
                return Err(keys.err("fleet.count", msg));
            }
            n as usize
        }
        None if listed.is_empty() => Scenario::paper().agents.len(),
        None => listed.len(),
    };
    let mut listed = listed.into_iter();
    sc.agents = (0..count)
        .map(|i| {
            let key = format!("agents[{}]", i + 1);
            let a = listed
                .next()
                .map(|a| keys.take(&key, a))
                .unwrap_or_default();
            AgentSpec {
                initial: a
                    .initial
                    .map(|x| vec2(keys.take(&format!("{key}.initial"), x))),
                half_extent: a.half_extent.map_or(default_half, |h| {
                    vec2(keys.take(&format!("{key}.half_extent"), h))
                }),
            }
        })
        .collect();
    Ok(())
}

fn plant(p: PlantToml, file: &mut ScenarioFile, keys: &mut KeyLines) -> Result<()> {
    if let Some(q) = p.quadrotor {
        let q = keys.take("plant.quadrotor", q);
        quadrotor(q, &mut file.quadrotor, keys);
    }
    let kind = match p.kind {
        Some(k) => {
            let k = keys.take("plant.kind", k);
            let options = [("quadrotor", true), ("integrator", false)];
            choice(keys, "plant.kind", &k, "plant", &options)?
        }
        None => true,
    };
    file.scenario.plant = if kind {
        PlantModel::Quadrotor(file.quadrotor.clone())
    } else {
        PlantModel::PointMass
    };
    Ok(())
}

fn quadrotor(q: QuadrotorToml, qp: &mut QuadrotorParams, keys: &mut KeyLines) {
    let mut set = |key: &str, v: Option<Spanned<f64>>, slot: &mut f64| {
        if let Some(v) = v {
            *slot = keys.take(&format!("plant.quadrotor.{key}"), v);
        }
    };
    set("mass", q.mass, &mut qp.mass);
    set("motor_gain", q.motor_gain, &mut qp.motor_gain);
    set("moment_coeff", q.moment_coeff, &mut qp.moment_coeff);
    set("arm", q.arm, &mut qp.arm);
    set("gravity", q.gravity, &mut qp.gravity);
    set("altitude", q.altitude, &mut qp.altitude);
    set("r_z", q.r_z, &mut qp.r_z);
    set("r_yaw", q.r_yaw, &mut qp.r_yaw);
    set("r_tilt", q.r_tilt, &mut qp.r_tilt);
    if let Some(v) = q.inertia {
        qp.inertia = keys.take("plant.quadrotor.inertia", v).0;
    }
    if let Some(v) = q.q_z {
        qp.q_z = keys.take("plant.quadrotor.q_z", v).0;
    }
    if let Some(v) = q.q_yaw {
        qp.q_yaw = keys.take("plant.quadrotor.q_yaw", v).0;
    }
    if let Some(v) = q.q_tilt {
        qp.q_tilt = keys.take("plant.quadrotor.q_tilt", v).0;
    }
}

fn output(o: OutputToml, count: usize, keys: &mut KeyLines) -> Result<OutputSpec> {
    let mut out = OutputSpec::default();
    if let Some(d) = o.directory {
        out.directory = PathBuf::from(keys.take("output.directory", d));
    }
    let mut flag = |key: &str, v: Option<Spanned<bool>>| {
        v.is_none_or(|v| keys.take(&format!("output.{key}"), v))
    };
    out.steps = flag("steps", o.steps);
    out.trajectory = flag("trajectory", o.trajectory);
    out.figures = flag("figures", o.figures);
    out.positions = flag("positions", o.positions);
    // agents counted from 1, up to the fleet's count
    let mut agents = |key: &str, list: Option<Spanned<Vec<i64>>>| -> Result<_> {
        let Some(list) = list else { return Ok(None) };
        let key = format!("output.{key}");
        let list = keys.take(&key, list);
        let mut agents = Vec::with_capacity(list.len());
        for a in list {
            if !(1..=count as i64).contains(&a) {
                let msg = format!("{a} is not an agent; allowed: 1 to {count}");
                return Err(keys.err(&key, msg));
            }
            agents.push(a as usize - 1);
        }
        Ok(Some(agents))
    };
    out.detail_agents = agents("detail_agents", o.detail_agents)?;
    out.fig4_agents = agents("fig4_agents", o.fig4_agents)?;
    if let Some(d) = o.decimation {
        let d = keys.take("output.decimation", d);
        out.decimation = usize::try_from(d).ok().filter(|&d| d >= 1).ok_or_else(|| {
            keys.err(
                "output.decimation",
                format!("{d} is out of range; allowed: an integer >= 1"),
            )
        })?;
    }
    Ok(out)
}

fn sweep(s: super::schema::SweepToml, keys: &mut KeyLines) -> Result<super::SweepSpec> {
    let mut range = |key: &str, v: Option<Spanned<A2>>, max: f64| -> Result<_> {
        let Some(v) = v else { return Ok(None) };
        let key = format!("sweep.{key}");
        let [lo, hi] = keys.take(&key, v).0;
        if lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi <= max {
            Ok(Some((lo, hi)))
        } else {
            let allowed = if max.is_finite() {
                format!("0 <= lo <= hi <= {max}")
            } else {
                "0 <= lo <= hi, finite".into()
            };
            Err(keys.err(
                &key,
                format!("[{lo}, {hi}] is out of range; allowed: {allowed}"),
            ))
        }
    };
    let fault_start = range("fault_start", s.fault_start, f64::INFINITY)?;
    let fault_magnitude = range("fault_magnitude", s.fault_magnitude, 1.0)?;
    let workspace_jitter = match s.workspace_jitter {
        None => None,
        Some(j) => {
            let j = keys.take("sweep.workspace_jitter", j);
            if !(j.is_finite() && j >= 0.0) {
                let msg = format!("{j} is out of range; allowed: a finite number >= 0");
                return Err(keys.err("sweep.workspace_jitter", msg));
            }
            Some(j)
        }
    };
    Ok(super::SweepSpec {
        fault_start,
        fault_magnitude,
        workspace_jitter,
    })
}
