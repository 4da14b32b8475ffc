//! [`FleetRun`]: a run's steps from any source — the in-process simulation, or the records of
//! agent processes merged — read in order, with what the outputs need at the end. The command
//! line writes every output of either through it, so they are the same for the same steps.

use crate::summary::TransportOut;
use gvdeploy::geometry::ConvexPolygon;
use gvdeploy::plant::QuadrotorSample;
use gvdeploy::sim::{SafetyMonitor, Scenario, StepRecord};

/// A run, step by step, and what its outputs need at the end.
pub trait FleetRun {
    /// Control steps of the run.
    fn total_steps(&self) -> usize;
    /// Runs (or reads) the next step.
    fn advance(&mut self) -> crate::Result<()>;
    /// The record of the last step run.
    fn record(&self) -> &StepRecord;
    /// Whether agent `i` was alive at the last step returned (an agent process can die).
    fn live(&self, _i: usize) -> bool {
        true
    }
    /// The scenario run.
    fn scenario(&self) -> &Scenario;
    /// The safety figures.
    fn monitor(&self) -> &SafetyMonitor;
    /// Each agent's `S̃ ⊕ S`, for Fig. 3.
    fn s_sums(&self) -> Vec<ConvexPolygon>;
    /// The 1 ms samples logged since the last call, per agent that keeps a log (0-based, in
    /// fleet order), the same count each; handed over, not copied.
    fn take_samples(&mut self) -> Vec<(usize, Vec<QuadrotorSample>)>;
    /// Inner steps with clamped inputs, over the fleet.
    fn clamped_steps(&self) -> usize;
    /// The transport's figures, for a run over a network.
    fn transport(&self) -> Option<TransportOut> {
        None
    }
}
