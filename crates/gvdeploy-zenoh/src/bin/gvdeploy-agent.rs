//! `gvdeploy-agent FILE --id N --fleet HEX [--listen EP]... [--connect EP]... [--out DIR]`: one
//! agent of a scenario in a process of its own, in lockstep over the Zenoh bus. It validates
//! the scenario (deterministic: every process plans the same fleet), builds its agent as the
//! in-process simulation does, and at each control step publishes its broadcast, waits for the
//! others' of the same step (republishing its own while it waits, for late joiners), builds its
//! cell from them with the same grid as the in-process run, steps, and appends its record to
//! `agent-N.csv` (flushed every step). Its plant is the scenario's (point mass or quadrotor),
//! simulated in the process: the library's `Plant` boundary, where a vehicle's autopilot goes.
//!
//! Exit codes: 0 done, 2 bad input, 4 a neighbour stayed silent past the deadline.

use gvdeploy::plant::{Plant, PointMass, Quadrotor};
use gvdeploy::sim::{mean_spacing, PlantModel};
use gvdeploy::voronoi::{Neighbourhood, PointGrid, WireBroadcast};
use gvdeploy_zenoh::{session_config, BroadcastBus};
use std::io::Write;
use std::process::ExitCode;
use std::time::Duration;
use zenoh::Wait;

struct Args {
    file: String,
    id: usize,
    fleet: u64,
    listen: Vec<String>,
    connect: Vec<String>,
    out: std::path::PathBuf,
}

fn parse() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut a = Args {
        file: String::new(),
        id: usize::MAX,
        fleet: 0,
        listen: Vec::new(),
        connect: Vec::new(),
        out: ".".into(),
    };
    while let Some(arg) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--id" => {
                a.id = value("--id")?
                    .parse()
                    .map_err(|_| "--id: an agent number from 1")?
            }
            "--fleet" => {
                let v = value("--fleet")?;
                a.fleet = u64::from_str_radix(&v, 16).map_err(|_| "--fleet: a hexadecimal id")?;
            }
            "--listen" => a.listen.push(value("--listen")?),
            "--connect" => a.connect.push(value("--connect")?),
            "--out" => a.out = value("--out")?.into(),
            f if a.file.is_empty() && !f.starts_with("--") => a.file = f.into(),
            other => return Err(format!("unexpected argument {other}")),
        }
    }
    if a.file.is_empty() || a.id == usize::MAX || a.id == 0 {
        return Err("usage: gvdeploy-agent FILE --id N --fleet HEX [--listen EP]... [--connect EP]... [--out DIR]".into());
    }
    a.id -= 1;
    Ok(a)
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("gvdeploy-agent: error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<ExitCode, String> {
    let a = parse()?;
    let file = gvdeploy_scenario::load(std::path::Path::new(&a.file)).map_err(|e| e.to_string())?;
    let sc = &file.scenario;
    let n = sc.agents.len();
    if a.id >= n {
        return Err(format!(
            "--id {} is not an agent; allowed: 1 to {n}",
            a.id + 1
        ));
    }
    let plan = file.validate().map_err(|e| e.to_string())?;
    let i = a.id;
    let mut agent = plan.agent(sc, i).map_err(|e| e.to_string())?;
    let sensor = plan.sensors()[i].clone();
    let x0 = plan.initial_positions()[i];
    let mut plant: Box<dyn Plant> = match (&sc.plant, plan.inner_loops()) {
        (PlantModel::Quadrotor(q), Some(gains)) => {
            Box::new(Quadrotor::with_gains(q.clone(), gains.clone(), x0))
        }
        _ => Box::new(PointMass::new(x0)),
    };
    let design = agent.design().clone();
    let (ts, steps) = (sc.controller.ts(), sc.steps());
    let speed = design.nominal_speed_bound();
    let tube = design.s_sum.bounding_box().map_or(speed, |(_, hi)| hi);
    let config = session_config(&a.listen, &a.connect).map_err(|e| e.to_string())?;
    let bus = BroadcastBus::open(config, a.fleet, i as u32, n as u32).map_err(|e| e.to_string())?;
    // membership: the token lives as long as this process (liveliness rules: docs/protocol.md)
    let _alive = bus
        .session()
        .liveliness()
        .declare_token(format!("gvdeploy/{:016x}/alive/{i}", a.fleet))
        .wait()
        .map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&a.out).map_err(|e| e.to_string())?;
    let path = a.out.join(format!("agent-{}.csv", i + 1));
    let mut log = std::fs::File::create(&path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    writeln!(
        log,
        "k,t,real_x,real_y,nominal_x,nominal_y,command_x,command_y"
    )
    .map_err(|e| e.to_string())?;
    let senders: Vec<u32> = (0..n as u32).collect();
    let spacing = mean_spacing(&sc.workspace, n);
    let (mut grid, mut centres, mut rects) = (PointGrid::new(), Vec::new(), Vec::new());
    let mut previous: Option<WireBroadcast> = None;
    for k in 0..=steps as u64 {
        let t = k as f64 * ts;
        let own = agent.broadcast();
        let msg = WireBroadcast {
            fleet: a.fleet,
            id: i as u32,
            step: k,
            sent_ns: 0,
            nominal: own.center(),
            half_extent: own.half_extent(),
            speed,
            tube,
            h_bound: plan.h_max(),
        };
        // publish, and again while waiting, with the previous step's: a neighbour one step
        // behind (it cannot be more: this agent heard its step k − 1) may have missed it, and
        // it needs exactly that broadcast to run its step as the in-process run does
        let mut heard = Vec::new();
        for _ in 0..1500 {
            if let Some(p) = &previous {
                bus.publish(p).map_err(|e| e.to_string())?;
            }
            bus.publish(&msg).map_err(|e| e.to_string())?;
            heard = bus.wait_for_step(k, &senders, Duration::from_millis(20));
            if heard.iter().all(|m| m.is_some_and(|m| m.step >= k)) {
                break;
            }
        }
        previous = Some(msg);
        rects.clear();
        for (j, m) in heard.iter().enumerate() {
            let Some(m) = m else {
                eprintln!("gvdeploy-agent: error: agent {} silent at step {k}", j + 1);
                return Ok(ExitCode::from(4));
            };
            let r = if j == i {
                own
            } else {
                m.heard().at_step(k, ts)
            };
            // decoded broadcasts were checked (finite, non-negative): no second check here
            rects.push(r);
        }
        centres.clear();
        centres.extend(rects.iter().map(|r| r.center()));
        grid.rebuild(&centres, spacing);
        let hood = Neighbourhood {
            rects: &rects,
            grid: &grid,
            h_max: plan.h_max(),
            range: sc.controller.comm_range,
        };
        let real = plant.position();
        let y = sensor.measure(real, t);
        let step = agent.step_local(y, i, &hood);
        let (nominal, v) = (step.nominal, step.command);
        // `{:?}` prints the shortest representation that reads back to the same f64
        writeln!(
            log,
            "{k},{t:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            real.x, real.y, nominal.x, nominal.y, v.x, v.y
        )
        .and_then(|()| log.flush())
        .map_err(|e| e.to_string())?;
        if (k as usize) < steps {
            plant.advance(v, ts);
        }
    }
    Ok(ExitCode::SUCCESS)
}
