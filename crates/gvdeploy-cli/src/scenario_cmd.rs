//! `gvdeploy validate` and `gvdeploy init`.

use crate::files::{print_stdout, write_atomic};
use anyhow::{bail, Result};
use gvdeploy::sim::PlantModel;
use gvdeploy_scenario::load;
use std::path::PathBuf;

/// The paper's scenario as a commented file (the same as `examples/paper.toml`).
pub const PAPER_TOML: &str = include_str!("../../../examples/paper.toml");

#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// The scenario file to check.
    scenario: PathBuf,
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
    let plan = file.validate()?;
    let plant = match file.scenario.plant {
        PlantModel::PointMass => "Integrator",
        _ => "Quadrotor",
    };
    let mut out = format!(
        "{name}: ok — {} agents, {} faults, {plant} plant, {:.1} s at Ts = {} s; the start is feasible",
        plan.initial_positions().len(),
        file.scenario.faults.len(),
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
    for d in plan.distinct_designs() {
        let (_, hi) = d.s_sum.bounding_box().unwrap_or_default();
        out += &format!(
            "\n  R0 = ±[{}, {}]: K = diag({:.4}, {:.4}), S~ ⊕ S within ±[{:.4}, {:.4}], {} RPI terms",
            d.params.half_extent.x, d.params.half_extent.y, d.k[(0, 0)], d.k[(1, 1)], hi.x, hi.y, d.rpi.s
        );
    }
    print_stdout(&out)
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
