//! `gvdeploy validate` and `gvdeploy init`.

use crate::outputs::files::{print_stdout, write_atomic};
use anyhow::{bail, Result};
use gvdeploy::sim::{FleetPlan, Guarantee, PlantModel};
use gvdeploy_scenario::load;
use std::path::PathBuf;

/// The paper's scenario as a commented file (the same as `examples/paper.toml`).
pub const PAPER_TOML: &str = include_str!("../../../../examples/paper.toml");

#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// The scenario file to check.
    scenario: PathBuf,
    /// Print the verdict as JSON: every agent's guarantee level, certified deviation and tube.
    #[arg(long)]
    json: bool,
    /// Also write the fleet's plan (designs, certificates, the start) to PLAN, for agent and
    /// vehicle processes started by hand (`gvdeploy agent FILE --plan PLAN`): they fly it as
    /// handed instead of each planning the fleet.
    #[arg(long, value_name = "PLAN")]
    write_plan: Option<PathBuf>,
}

impl ValidateArgs {
    /// Whether the answer, error included, is JSON.
    pub fn json(&self) -> bool {
        self.json
    }
}

#[derive(Debug, clap::Args)]
pub struct InitArgs {
    /// Where to write the scenario (default: scenario.toml).
    #[arg(default_value = "scenario.toml")]
    file: PathBuf,
    /// Overwrite an existing file.
    #[arg(long)]
    force: bool,
}

/// Checks everything a run would need: the file, every agent's tube design (LMIs, invariant
/// sets, non-empty tightened sets) and the feasibility of the start.
pub fn validate(args: &ValidateArgs) -> Result<()> {
    let name = args.scenario.display().to_string();
    let file = load(&args.scenario)?;
    let plan = file.plan()?;
    if let Some(path) = &args.write_plan {
        let text = gvdeploy_scenario::plan_file::plan_json(&file, &plan)?;
        crate::outputs::files::write_atomic(path, text.as_bytes())?;
    }
    crate::outputs::warnings::print(&crate::outputs::warnings::run_warnings(
        &file.scenario,
        &file.output,
    ));
    if args.json {
        return print_stdout(&format!("{}\n", validate_json(&file.scenario, &plan)));
    }
    use crate::outputs::summary::{counted, plant_words};
    let plant = plant_words(file.scenario.plant.name());
    let mut out = format!(
        "{name}: ok — {}, {}, {plant} plant, {:.1} s at Ts = {} s; the start is feasible",
        counted(plan.initial_positions().len(), "agent"),
        counted(file.scenario.faults.len(), "fault"),
        file.scenario.duration,
        file.scenario.controller.ts()
    );
    for &f in plan.beyond_guarantees() {
        let fault = &file.scenario.faults[f];
        out += &format!(
            "; OUTSIDE THE GUARANTEES: fault {} may exceed agent {}'s rectangle (beyond_rectangle = true)",
            f + 1,
            fault.agent + 1
        );
    }
    if let Some(d) = plan.input_change() {
        out += &format!("; v̄ changes by at most {d:.4} m/s per period");
    }
    out += &format!("\n  {}", guarantee_line(&plan));
    for d in plan.distinct_designs() {
        let (_, hi) = d.s_sum().bounding_box().unwrap_or_default();
        out += &format!(
            "\n  R0 = ±[{}, {}]: K = diag({:.4}, {:.4}), S̃ ⊕ S within ±[{:.4}, {:.4}] (the tube of model (1)), {} RPI terms",
            d.params().half_extent.x, d.params().half_extent.y, d.k()[(0, 0)], d.k()[(1, 1)], hi.x, hi.y, d.rpi().s
        );
        let index = plan
            .designs()
            .iter()
            .position(|e| std::sync::Arc::ptr_eq(e, d));
        if let Some(c) = index.and_then(|i| plan.certificate(i)) {
            out += &format!(
                "; certified |x − x̄| within ±[{:.4}, {:.4}] m at every 1 ms (errors {:.4}, input changes {:.4}, nonlinear residual {:.4}; duty {:.3} of {:.3}): the tube the cells are tightened by",
                c.deviation[0], c.deviation[1], c.from_errors[0], c.from_input_change[0], c.from_residual[0], c.duty, c.headroom
            );
        }
    }
    print_stdout(&out)
}

/// Which agents hold which guarantee, in one line.
fn guarantee_line(plan: &FleetPlan) -> String {
    let n = plan.initial_positions().len();
    let declared: Vec<usize> = (0..n)
        .filter(|&i| plan.guarantee(i) == Some(Guarantee::Declared))
        .map(|i| i + 1)
        .collect();
    crate::outputs::summary::guarantee_line(&declared, n)
}

/// `validate --json`: the verdict, and per agent its level, certified deviation and tube.
fn validate_json(sc: &gvdeploy::sim::Scenario, plan: &FleetPlan) -> serde_json::Value {
    let agents: Vec<serde_json::Value> = (0..plan.initial_positions().len())
        .map(|i| {
            let d = &plan.designs()[i];
            let (_, tube) = d.tube().bounding_box().unwrap_or_default();
            let c = plan.certificate(i);
            serde_json::json!({
                "id": i + 1,
                "guarantee": plan.guarantee(i).map(|g| g.name()),
                // model (1): (18) proves S~ ⊕ S, which is the tube
                "certified_deviation": match (c, plan.guarantee(i), &sc.plant) {
                    (Some(c), _, _) => Some(c.deviation),
                    (None, Some(Guarantee::Rectangle), PlantModel::PointMass) => Some([tube.x, tube.y]),
                    _ => None,
                },
                "tube": [tube.x, tube.y],
                "half_extent": [d.params().half_extent.x, d.params().half_extent.y],
                "k": [d.k()[(0, 0)], d.k()[(1, 1)]],
                "l": [d.params().settings.l[(0, 0)], d.params().settings.l[(1, 1)]],
                "duty": c.map(|c| c.duty),
                "headroom": c.map(|c| c.headroom),
            })
        })
        .collect();
    serde_json::json!({
        "ok": true,
        "plant": sc.plant.name(),
        "guarantee": sc.controller.guarantee.name(),
        "input_change": plan.input_change(),
        "agents": agents,
    })
}

/// Writes the paper's scenario file, refusing to overwrite without `--force`.
pub fn init(args: &InitArgs) -> Result<()> {
    if args.file.exists() && !args.force {
        bail!(
            "{} exists; use --force to overwrite it",
            args.file.display()
        );
    }
    write_atomic(&args.file, PAPER_TOML.as_bytes())?;
    print_stdout(&format!(
        "wrote {} (the paper's scenario; edit it, then: gvdeploy run {})",
        args.file.display(),
        args.file.display()
    ))
}
