//! A scenario file as TOML text: every key written explicitly, numbers as the shortest text
//! that reads back to the same value, so that [`crate::parse`] of [`to_toml`] gives the same
//! [`ScenarioFile`] (checked by the round-trip tests). For a front end that edits a scenario
//! as a value (the Python package) and saves it as a file.

use crate::ScenarioFile;
use gvdeploy::density::Density;
use gvdeploy::geometry::Vec2;
use gvdeploy::qp::QpSolverKind;
use gvdeploy::sim::{FaultKind, PlantModel};
use gvdeploy::voronoi::CellApproximation;
use nalgebra::Matrix2;
use std::fmt::Write;

fn num(x: f64) -> String {
    // `{:?}` is the shortest text that reads back to the same f64, with a decimal point
    format!("{x:?}")
}

fn pair(v: Vec2) -> String {
    format!("[{}, {}]", num(v.x), num(v.y))
}

fn matrix(m: &Matrix2<f64>) -> String {
    let row = |i: usize| format!("[{}, {}]", num(m[(i, 0)]), num(m[(i, 1)]));
    format!("[{}, {}]", row(0), row(1))
}

fn list<const N: usize>(v: [f64; N]) -> String {
    let items: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", items.join(", "))
}

fn toml_string(s: &str) -> String {
    // a TOML basic string: quotes, backslashes and control characters escaped
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The file as TOML; refused only for a seed beyond TOML's integers (2^63 − 1).
pub fn to_toml(file: &ScenarioFile) -> crate::Result<String> {
    to_toml_inner(file).map_err(crate::ScenarioFileError::of(crate::FileErrorKind::Format))
}

fn to_toml_inner(file: &ScenarioFile) -> crate::error::Refused<String> {
    let sc = &file.scenario;
    let Ok(seed) = i64::try_from(sc.seed) else {
        crate::error::refuse!(
            "seed {} does not fit a TOML integer; allowed: 0 to {}",
            sc.seed,
            i64::MAX
        );
    };
    let mut t = String::new();
    let mut line = |s: String| {
        t.push_str(&s);
        t.push('\n');
    };
    line("# written by gvdeploy (every key explicit)".into());
    line(format!("duration = {}", num(sc.duration)));
    line(format!("seed = {seed}"));
    line(String::new());
    line("[workspace]".into());
    let vertices: Vec<String> = sc.workspace.vertices().iter().map(|&v| pair(v)).collect();
    line(format!("vertices = [{}]", vertices.join(", ")));
    for a in &sc.agents {
        line(String::new());
        line("[[agents]]".into());
        if let Some(x) = a.initial {
            line(format!("initial = {}", pair(x)));
        }
        line(format!("half_extent = {}", pair(a.half_extent)));
    }
    for o in &sc.obstacles {
        line(String::new());
        line("[[obstacles]]".into());
        let vertices: Vec<String> = o.vertices().iter().map(|&v| pair(v)).collect();
        line(format!("vertices = [{}]", vertices.join(", ")));
    }
    for f in &sc.faults {
        line(String::new());
        line("[[faults]]".into());
        line(format!("agent = {}", f.agent + 1));
        line(format!("start = {}", num(f.start)));
        line(format!("kind = \"{}\"", f.kind.name()));
        match &f.kind {
            FaultKind::ConstantBias(b) => line(format!("bias = {}", pair(*b))),
            FaultKind::Drift { rate, limit } => {
                line(format!("rate = {}", pair(*rate)));
                line(format!("limit = {}", pair(*limit)));
            }
            FaultKind::UniformNoise { half_extent } => {
                line(format!("half_extent = {}", pair(*half_extent)));
            }
            // the rows inline: the scenario as run needs no other file
            FaultKind::Trace(t) => {
                let rows: Vec<String> = t
                    .rows()
                    .map(|(t, r)| format!("[{}, {}, {}]", num(t), num(r.x), num(r.y)))
                    .collect();
                line(format!("errors = [{}]", rows.join(", ")));
            }
            _ => {}
        }
        if f.beyond_rectangle {
            line("beyond_rectangle = true".into());
        }
    }
    controller(file, &mut line);
    plant(file, &mut line);
    output(file, &mut line);
    density(file, &mut line);
    let sw = &file.sweep;
    if sw.fault_start.is_some() || sw.fault_magnitude.is_some() || sw.workspace_jitter.is_some() {
        line(String::new());
        line("[sweep]".into());
        if let Some((lo, hi)) = sw.fault_start {
            line(format!("fault_start = {}", list([lo, hi])));
        }
        if let Some((lo, hi)) = sw.fault_magnitude {
            line(format!("fault_magnitude = {}", list([lo, hi])));
        }
        if let Some(j) = sw.workspace_jitter {
            line(format!("workspace_jitter = {}", num(j)));
        }
    }
    Ok(t)
}

fn controller(file: &ScenarioFile, line: &mut impl FnMut(String)) {
    let c = &file.scenario.controller;
    let (tube, agent, mpc) = (&c.tube, &c.agent, &c.agent.mpc);
    line(String::new());
    line("[controller]".into());
    line(format!("Ts = {}", num(tube.ts)));
    line(format!("horizon = {}", mpc.horizon));
    line(format!("Q = {}", matrix(&mpc.q)));
    line(format!("R = {}", matrix(&mpc.r)));
    line(format!("terminal_lambda = {}", num(mpc.terminal_lambda)));
    line(format!("v_max = {}", pair(tube.v_max)));
    line(format!("objective_rate = {}", num(agent.objective_rate)));
    if let Some(d) = mpc.input_change {
        line(format!("input_change = {}", num(d)));
    }
    if let Some(r) = c.comm_range {
        line(format!("comm_range = {}", num(r)));
    }
    if let Some(h) = c.h_max {
        line(format!("h_max = {}", num(h)));
    }
    line(format!("L = {}", matrix(&tube.l)));
    line(format!("gain_lambda = {}", num(tube.gain_lambda)));
    line(format!("gain_rho = {}", num(tube.gain_rho)));
    line(format!("rpi_epsilon = {}", num(tube.rpi_epsilon)));
    let solver = match mpc.solver {
        QpSolverKind::Clarabel => "clarabel",
        _ => "active-set",
    };
    line(format!("qp_solver = \"{solver}\""));
    line(format!("guarantee = \"{}\"", c.guarantee.name()));
    if let CellApproximation::Tolerance(tol) = agent.approximation {
        line(format!("chord_tolerance = {}", num(tol)));
    }
    if let gvdeploy::agent::Objective::Centroid(_) = agent.objective {
        line("objective = \"centroid\"".into());
    }
}

/// A raster inline: the rows from the north, as a file lists them.
fn grid(r: &gvdeploy::density::Raster, line: &mut impl FnMut(String)) {
    line("kind = \"grid\"".into());
    line(format!("extent = [{}, {}]", pair(r.lo), pair(r.hi)));
    let rows: Vec<String> = (0..r.rows)
        .rev()
        .map(|k| {
            let row = &r.values[k * r.cols..(k + 1) * r.cols];
            let row: Vec<String> = row.iter().map(|&v| num(v)).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    line(format!("values = [{}]", rows.join(", ")));
}

fn density(file: &ScenarioFile, line: &mut impl FnMut(String)) {
    let Some(d) = &file.scenario.density else {
        return;
    };
    line(String::new());
    line("[density]".into());
    let (floor, features) = match d {
        Density::Uniform => return line("kind = \"uniform\"".into()),
        Density::Grid(r) => return grid(r, line),
        Density::Gaussians { floor, features } => (floor, features),
    };
    line("kind = \"gaussians\"".into());
    line(format!("floor = {}", num(*floor)));
    for g in features {
        line(String::new());
        line("[[density.gaussians]]".into());
        line(format!("mean = {}", pair(g.mean)));
        line(format!("covariance = {}", matrix(&g.covariance)));
        line(format!("weight = {}", num(g.weight)));
        if g.velocity != Vec2::zeros() {
            line(format!("velocity = {}", pair(g.velocity)));
        }
    }
}

fn plant(file: &ScenarioFile, line: &mut impl FnMut(String)) {
    let kind = match file.scenario.plant {
        PlantModel::Quadrotor(_) => "quadrotor",
        _ => "integrator",
    };
    line(String::new());
    line("[plant]".into());
    line(format!("kind = \"{kind}\""));
    let q = match &file.scenario.plant {
        PlantModel::Quadrotor(q) => q,
        _ => &file.quadrotor,
    };
    line(String::new());
    line("[plant.quadrotor]".into());
    for (key, v) in [
        ("mass", q.mass),
        ("motor_gain", q.motor_gain),
        ("moment_coeff", q.moment_coeff),
        ("arm", q.arm),
        ("gravity", q.gravity),
        ("altitude", q.altitude),
        ("r_z", q.r_z),
        ("r_yaw", q.r_yaw),
        ("r_tilt", q.r_tilt),
    ] {
        line(format!("{key} = {}", num(v)));
    }
    line(format!("inertia = {}", list(q.inertia)));
    line(format!("q_z = {}", list(q.q_z)));
    line(format!("q_yaw = {}", list(q.q_yaw)));
    line(format!("q_tilt = {}", list(q.q_tilt)));
}

fn output(file: &ScenarioFile, line: &mut impl FnMut(String)) {
    let o = &file.output;
    line(String::new());
    line("[output]".into());
    line(format!(
        "directory = {}",
        toml_string(&o.directory.to_string_lossy())
    ));
    line(format!("steps = {}", o.steps));
    line(format!("trajectory = {}", o.trajectory));
    line(format!("figures = {}", o.figures));
    line(format!("positions = {}", o.positions));
    line(format!("decimation = {}", o.decimation));
    if let Some(d) = &o.detail_agents {
        let ids: Vec<String> = d.iter().map(|i| (i + 1).to_string()).collect();
        line(format!("detail_agents = [{}]", ids.join(", ")));
    }
    if let Some(d) = &o.fig4_agents {
        let ids: Vec<String> = d.iter().map(|i| (i + 1).to_string()).collect();
        line(format!("fig4_agents = [{}]", ids.join(", ")));
    }
}
