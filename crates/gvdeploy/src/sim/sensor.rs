//! The sensors: `y(k) = x(k) + r(k)`, with the faults of a scenario. Measurements leave the
//! plant only through here.

use crate::geometry::Vec2;
use crate::rng::SplitMix64;
use std::sync::Arc;

/// What a fault adds to the measurement once it has started.
#[derive(Debug, Clone, PartialEq)]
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
    /// A recorded error sequence (a sensor's log): each row's error held from its time (since
    /// the fault's start) until the next row's; zero before the first row, the last row's after.
    Trace(Arc<ErrorTrace>),
    /// The admissible sequence, inside the agent's rectangle, that maximises its own `|x − x̄|`
    /// on each axis: the time-reversed signs of the impulse response from `r` to `x − x̄`,
    /// computed for the agent's loop when the scenario is validated, repeated block after block.
    WorstCase,
}

/// The rows of a [`FaultKind::Trace`]: times (s, since the fault's start, strictly increasing,
/// finite, >= 0) and errors (m, finite).
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorTrace {
    times: Vec<f64>,
    errors: Vec<Vec2>,
}

/// Why rows do not make a trace: the row (0-based) and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("row {row}: {what}")]
pub struct TraceError {
    /// The row, 0-based.
    pub row: usize,
    /// What is wrong.
    pub what: &'static str,
}

impl ErrorTrace {
    /// A trace from its rows.
    pub fn new(rows: Vec<(f64, Vec2)>) -> Result<Self, TraceError> {
        if rows.is_empty() {
            let what = "a trace needs at least one row";
            return Err(TraceError { row: 0, what });
        }
        for (row, (t, r)) in rows.iter().enumerate() {
            if !(t.is_finite() && *t >= 0.0) {
                let what = "the time must be a finite number >= 0";
                return Err(TraceError { row, what });
            }
            if !(r.x.is_finite() && r.y.is_finite()) {
                let what = "the errors must be finite numbers";
                return Err(TraceError { row, what });
            }
            if row > 0 && *t <= rows[row - 1].0 {
                let what = "times must increase from row to row";
                return Err(TraceError { row, what });
            }
        }
        Ok(Self {
            times: rows.iter().map(|r| r.0).collect(),
            errors: rows.iter().map(|r| r.1).collect(),
        })
    }

    /// The error held at time `t` since the fault's start.
    pub fn at(&self, t: f64) -> Vec2 {
        let held = self.times.partition_point(|&ti| ti <= t + 1e-9);
        held.checked_sub(1)
            .map_or(Vec2::zeros(), |i| self.errors[i])
    }

    /// The largest `|r_i|` per axis over the rows.
    pub fn bound(&self) -> Vec2 {
        self.errors
            .iter()
            .fold(Vec2::zeros(), |m, r| m.sup(&r.abs()))
    }

    /// The rows.
    pub fn rows(&self) -> impl Iterator<Item = (f64, Vec2)> + '_ {
        self.times.iter().copied().zip(self.errors.iter().copied())
    }
}

/// The worst-case errors of one agent's loop, per axis, one value a control period, repeated.
#[derive(Debug, Clone, PartialEq)]
pub struct WorstCaseErrors {
    /// The control period (s).
    pub ts: f64,
    /// Per axis, one block of errors (m), `|r_i| <= a_i`.
    pub blocks: [Vec<f64>; 2],
}

impl WorstCaseErrors {
    /// The error `t` seconds after the fault's start.
    pub fn at(&self, t: f64) -> Vec2 {
        let k = ((t / self.ts) + 1e-9).floor().max(0.0) as usize;
        let pick = |b: &Vec<f64>| if b.is_empty() { 0.0 } else { b[k % b.len()] };
        Vec2::new(pick(&self.blocks[0]), pick(&self.blocks[1]))
    }
}
impl FaultKind {
    /// The largest `|r_i|` per axis it can add to a sensor of rectangle `r0`.
    pub fn bound(&self, r0: Vec2) -> Vec2 {
        match self {
            FaultKind::ConstantBias(b) => b.abs(),
            FaultKind::Drift { limit, .. } => *limit,
            FaultKind::UniformNoise { half_extent } => *half_extent,
            FaultKind::Trace(t) => t.bound(),
            FaultKind::WorstCase => r0,
        }
    }

    /// Its name in scenario files: `"constant_bias"`, `"drift"`, `"noise"`, `"trace"`,
    /// `"worst_case"`.
    pub fn name(&self) -> &'static str {
        match self {
            FaultKind::ConstantBias(_) => "constant_bias",
            FaultKind::Drift { .. } => "drift",
            FaultKind::UniformNoise { .. } => "noise",
            FaultKind::Trace(_) => "trace",
            FaultKind::WorstCase => "worst_case",
        }
    }
}

/// A fault of one agent's sensor from `start` on.
#[derive(Debug, Clone, PartialEq)]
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
    worst_case: Option<Arc<WorstCaseErrors>>,
}

impl Sensor {
    /// A sensor with these faults whose noise is drawn from `seed` (a
    /// [`FaultKind::WorstCase`] adds nothing until [`Sensor::with_worst_case`] gives it its
    /// sequence).
    pub fn new(faults: Vec<Fault>, seed: u64) -> Self {
        Self {
            faults,
            seed,
            worst_case: None,
        }
    }

    /// The same sensor with the worst-case errors of its agent's loop.
    pub fn with_worst_case(mut self, errors: Arc<WorstCaseErrors>) -> Self {
        self.worst_case = Some(errors);
        self
    }

    /// The measurement bias `r(t)`: the sum of the active faults.
    pub fn bias(&self, t: f64) -> Vec2 {
        let mut rng = SplitMix64::new(self.seed ^ t.to_bits().wrapping_mul(0x2545_F491_4F6C_DD1D));
        let mut r = Vec2::zeros();
        for f in &self.faults {
            if t + 1e-9 < f.start {
                continue;
            }
            r += match &f.kind {
                FaultKind::ConstantBias(b) => *b,
                FaultKind::Drift { rate, limit } => {
                    let d = rate * (t - f.start);
                    Vec2::new(d.x.clamp(-limit.x, limit.x), d.y.clamp(-limit.y, limit.y))
                }
                FaultKind::UniformNoise { half_extent } => Vec2::new(
                    rng.range(-half_extent.x, half_extent.x),
                    rng.range(-half_extent.y, half_extent.y),
                ),
                FaultKind::Trace(trace) => trace.at(t - f.start),
                FaultKind::WorstCase => self
                    .worst_case
                    .as_ref()
                    .map_or(Vec2::zeros(), |w| w.at(t - f.start)),
            };
        }
        r
    }

    /// `y = x + r(t)`.
    pub fn measure(&self, x: Vec2, t: f64) -> Vec2 {
        x + self.bias(t)
    }
}
