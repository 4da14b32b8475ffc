//! `plan.json`: a scenario's plan as the launcher hands it to the processes of a distributed run
//! (and `gvdeploy validate --write-plan` to processes started by hand): the plan's computed
//! parts ([`PlanParts`]: designs, certificates, inner loops, the start), with the SHA-256 of the
//! scenario they were planned for, so that a process flies exactly the plan the others fly, or
//! refuses it. Floats are written as the shortest text that reads back to the same `f64`.

use crate::error::Refusal;
use crate::{FileErrorKind, ScenarioFile, ScenarioFileError};
use gvdeploy::sim::{FleetPlan, PlanParts};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// The format a plan file declares.
pub const PLAN_FORMAT: &str = "gvdeploy-plan 1";

/// How to write a plan again, for the refusals.
const WRITE_ONE: &str = "write it with `gvdeploy validate FILE --write-plan PLAN`";

#[derive(Serialize, Deserialize)]
struct PlanFile {
    format: String,
    /// SHA-256 (hexadecimal) of the scenario as [`crate::to_toml`] writes it.
    scenario_sha256: String,
    parts: PlanParts,
}

/// The SHA-256 (hexadecimal) of the scenario as [`crate::to_toml`] writes it: every key that
/// the plan depends on, whatever the file's layout and comments.
pub fn scenario_sha256(file: &ScenarioFile) -> crate::Result<String> {
    let text = crate::to_toml(file)?;
    let digest = Sha256::digest(text.as_bytes());
    Ok(digest.iter().map(|b| format!("{b:02x}")).collect())
}

/// `plan` (of `file`) as the text of `plan.json`.
pub fn plan_json(file: &ScenarioFile, plan: &FleetPlan) -> crate::Result<String> {
    let out = PlanFile {
        format: PLAN_FORMAT.into(),
        scenario_sha256: scenario_sha256(file)?,
        parts: plan.parts(),
    };
    serde_json::to_string(&out).map_err(|e| format_error(format!("the plan has no JSON form: {e}")))
}

fn format_error(message: String) -> ScenarioFileError {
    ScenarioFileError::new(Refusal::msg(message), FileErrorKind::Format)
}

impl ScenarioFile {
    /// The plan handed in `path` (`plan.json`), for this scenario: refused when it is not a
    /// plan, is of another format, or of another scenario (its hash differs), or its parts do
    /// not fit ([`gvdeploy::sim::Scenario::with_plan`]); nothing is designed again.
    pub fn handed_plan(&self, path: &Path) -> crate::Result<FleetPlan> {
        let shown = path.display();
        let text = std::fs::read_to_string(path)
            .map_err(|e| format_error(format!("cannot read the plan {shown}: {e}")))?;
        let file: PlanFile = serde_json::from_str(&text).map_err(|e| {
            format_error(format!("{shown} is not a gvdeploy plan ({e}); {WRITE_ONE}"))
        })?;
        if file.format != PLAN_FORMAT {
            let what = format!(
                "{shown} is a plan of format {:?}; this gvdeploy reads {PLAN_FORMAT:?}: {WRITE_ONE}",
                file.format
            );
            return Err(format_error(what));
        }
        let ours = scenario_sha256(self)?;
        if file.scenario_sha256 != ours {
            let what = format!(
                "{shown} is the plan of another scenario (SHA-256 {}…, this scenario's {}…); {WRITE_ONE}",
                &file.scenario_sha256.get(..12).unwrap_or(&file.scenario_sha256),
                &ours[..12]
            );
            return Err(format_error(what));
        }
        self.scenario
            .clone()
            .with_plan(file.parts)
            .map_err(|e| self.explain(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, text: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("gvdeploy-plan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    /// Every example's plan, handed through `plan.json` to the scenario as an agent process
    /// reads it (the launcher's TOML form of it), is the plan.
    #[test]
    fn every_examples_plan_is_handed_through_its_file() {
        let mut handed = 0;
        for entry in std::fs::read_dir("../../examples").unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            let file = crate::load(&path).unwrap();
            let plan = file.plan().unwrap();
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            let plan_path = temp(&format!("{name}.json"), &plan_json(&file, &plan).unwrap());
            let as_read = crate::parse(&crate::to_toml(&file).unwrap(), "scenario.toml").unwrap();
            let again = as_read.handed_plan(&plan_path).unwrap();
            assert_eq!(again.parts(), plan.parts(), "{name}");
            handed += 1;
        }
        assert!(handed >= 5, "{handed} examples");
    }

    #[test]
    fn a_plan_of_another_scenario_or_no_plan_is_refused_in_one_line() {
        let paper = crate::ScenarioFile::paper();
        let plan = paper.plan().unwrap();
        let path = temp("paper.json", &plan_json(&paper, &plan).unwrap());
        let mut other = paper.clone();
        other.scenario.seed += 1;
        let e = other.handed_plan(&path).unwrap_err().to_string();
        assert!(e.contains("the plan of another scenario"), "{e}");
        let bad = temp("bad.json", "{\"format\": \"gvdeploy-plan 1\"}");
        let e = paper.handed_plan(&bad).unwrap_err().to_string();
        assert!(
            e.contains("is not a gvdeploy plan") && !e.contains('\n'),
            "{e}"
        );
        let text = plan_json(&paper, &plan).unwrap();
        let old = temp(
            "old.json",
            &text.replacen(PLAN_FORMAT, "gvdeploy-plan 0", 1),
        );
        let e = paper.handed_plan(&old).unwrap_err().to_string();
        assert!(e.contains("format \"gvdeploy-plan 0\""), "{e}");
        assert!(paper.handed_plan(&path).is_ok());
    }
}
