//! The sensors: `y(k) = x(k) + r(k)`, with the faults of a scenario. Measurements leave the
//! plant only through here.

use super::rng::SplitMix64;
use crate::geometry::Vec2;

/// What a fault adds to the measurement once it has started.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// A constant bias `r` (the paper's fault: agent 4, `r = [−0.2, 0.2]`).
    ConstantBias(Vec2),
    /// A bias growing at `rate` (m/s) from the start time, saturated at `limit` per axis.
    Drift {
        /// Growth per axis (m/s).
        rate: Vec2,
        /// Saturation per axis (m, >= 0).
        limit: Vec2,
    },
    /// Noise drawn uniformly in the rectangle `{ |r_i| <= half_extent_i }` every step.
    UniformNoise {
        /// Bound per axis (m, >= 0).
        half_extent: Vec2,
    },
}

impl FaultKind {
    /// The largest `|r_i|` per axis it can add.
    pub fn bound(&self) -> Vec2 {
        match *self {
            FaultKind::ConstantBias(b) => b.abs(),
            FaultKind::Drift { limit, .. } => limit,
            FaultKind::UniformNoise { half_extent } => half_extent,
        }
    }
}

/// A fault of one agent's sensor from `start` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// The agent (0-based).
    pub agent: usize,
    /// When it starts (s).
    pub start: f64,
    /// What it adds.
    pub kind: FaultKind,
    /// Whether it may exceed its agent's rectangle `R0`: a failure the guarantees do not cover,
    /// declared to study it. Validation then accepts the fault and the plan lists it
    /// ([`FleetPlan::beyond_guarantees`](super::FleetPlan::beyond_guarantees)).
    pub beyond_rectangle: bool,
}

/// One agent's sensor: its faults and the seed of its noise.
///
/// The noise at time `t` is a pure function of (seed, t): measuring twice at the same instant
/// gives the same value, so the start can be checked with exactly the measurements the agents
/// will get.
#[derive(Debug, Clone)]
pub struct Sensor {
    faults: Vec<Fault>,
    seed: u64,
}

impl Sensor {
    /// A sensor with these faults whose noise is drawn from `seed`.
    pub fn new(faults: Vec<Fault>, seed: u64) -> Self {
        Self { faults, seed }
    }

    /// The measurement bias `r(t)`: the sum of the active faults.
    pub fn bias(&self, t: f64) -> Vec2 {
        let mut rng = SplitMix64::new(self.seed ^ t.to_bits().wrapping_mul(0x2545_F491_4F6C_DD1D));
        let mut r = Vec2::zeros();
        for f in &self.faults {
            if t + 1e-9 < f.start {
                continue;
            }
            r += match f.kind {
                FaultKind::ConstantBias(b) => b,
                FaultKind::Drift { rate, limit } => {
                    let d = rate * (t - f.start);
                    Vec2::new(d.x.clamp(-limit.x, limit.x), d.y.clamp(-limit.y, limit.y))
                }
                FaultKind::UniformNoise { half_extent } => Vec2::new(
                    rng.range(-half_extent.x, half_extent.x),
                    rng.range(-half_extent.y, half_extent.y),
                ),
            };
        }
        r
    }

    /// `y = x + r(t)`.
    pub fn measure(&self, x: Vec2, t: f64) -> Vec2 {
        x + self.bias(t)
    }
}
