//! What `gvdeploy run`'s options change in a scenario file, in one place: the command line
//! applies them, and hands them to its agent processes as the same options, so that every
//! process runs exactly the scenario of the in-process run.

use crate::error::{refuse, Refused};
use crate::error::{FileErrorKind, Result, ScenarioFileError};
use crate::ScenarioFile;
use gvdeploy::sim::PlantModel;

/// The plant an override picks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantChoice {
    /// The paper's position model (1).
    Integrator,
    /// The nonlinear quadrotor with the file's parameters.
    Quadrotor,
}

/// Overrides of a scenario file's values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// The seed of the random start and of sensor noise.
    pub seed: Option<u64>,
    /// Simulated time (s).
    pub duration: Option<f64>,
    /// The plant.
    pub plant: Option<PlantChoice>,
    /// Every how many 1 ms samples a trajectory row is written.
    pub decimation: Option<usize>,
}

impl Overrides {
    /// Applies the overrides; a duration shorter than one period or not finite is refused.
    pub fn apply(&self, file: &mut ScenarioFile) -> Result<()> {
        self.apply_inner(file)
            .map_err(ScenarioFileError::of(FileErrorKind::Invalid))
    }

    fn apply_inner(&self, file: &mut ScenarioFile) -> Refused<()> {
        let scenario = &mut file.scenario;
        if let Some(seed) = self.seed {
            scenario.seed = seed;
        }
        if let Some(d) = self.duration {
            if !(d.is_finite() && d >= scenario.controller.ts()) {
                refuse!(
                    "--duration must be a number of seconds >= Ts = {} s, got {d}",
                    scenario.controller.ts()
                );
            }
            scenario.duration = d;
        }
        match self.plant {
            Some(PlantChoice::Integrator) => scenario.plant = PlantModel::PointMass,
            Some(PlantChoice::Quadrotor) => {
                scenario.plant = PlantModel::Quadrotor(file.quadrotor.clone())
            }
            None => {}
        }
        if let Some(d) = self.decimation {
            file.output.decimation = d;
        }
        Ok(())
    }
}
