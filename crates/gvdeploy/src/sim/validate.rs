//! [`Scenario::plan`]: every rule the guarantees rest on, checked once in the library, and
//! the planning step that designs the fleet, builds the sensors and draws the feasible start.

use super::cascade_check::check_cascades;
use super::certify_check::certify_fleet;
use super::error::{Invalid, ScenarioError};
use super::param::{Allowed, Param, QuadrotorParam};
use super::plan::{FleetPlan, Planned};
use super::scenario::{Guarantee, PlantModel, Scenario};
use super::start::initial_positions;
use crate::design::TubeDesign;
use crate::geometry::{Vec2, MAX_COORDINATE};
use crate::plant::{InnerLoopGains, QuadrotorParams, MAX_INNER_STEPS};
use crate::voronoi::CellApproximation;
use nalgebra::Matrix2;
use std::sync::Arc;

/// The most vertices a workspace may have: every cell starts as the workspace, so its vertex
/// count is the cost of every clip of every agent at every step.
pub const MAX_WORKSPACE_VERTICES: usize = 1024;

/// The most control steps a run may take (`duration / Ts`): ten million, 23 days at `Ts = 0.2 s`.
pub const MAX_STEPS: usize = 10_000_000;

impl Scenario {
    /// Plans the fleet: checks every parameter's range, the faults within their agents'
    /// rectangles, `I − L` Schur, `Q ⪰ 0`, `R ≻ 0` and the plant, designs every agent's tube with
    /// non-empty tightened sets (and certifies the quadrotors), and draws a feasible start; the
    /// plan owns the scenario and is what a [`Simulation`](super::Simulation) runs. The first
    /// rule broken is the error.
    pub fn plan(self) -> Result<FleetPlan, ScenarioError> {
        self.check_parameters()?;
        let inner_loops = match &self.plant {
            PlantModel::Quadrotor(q) => {
                check_quadrotor(q)?;
                let steps = self.controller.tube.ts / q.inner_dt;
                if steps > MAX_INNER_STEPS as f64 {
                    let reason = Invalid::InnerStepsPerPeriod {
                        steps,
                        max: MAX_INNER_STEPS,
                    };
                    return Err(ScenarioError::invalid(Param::Ts, reason));
                }
                Some(InnerLoopGains::design(q).map_err(ScenarioError::InnerLoops)?)
            }
            PlantModel::PointMass => None,
        };
        let mut designs = self.design_fleet()?;
        let h_max = self.check_range()?;
        self.check_room(&designs, true)?;
        let mut input_change = self.controller.agent.mpc.input_change;
        let mut certificates = vec![None; self.agents.len()];
        match (&self.plant, &inner_loops, self.controller.guarantee) {
            (PlantModel::Quadrotor(q), Some(gains), Guarantee::Rectangle) => {
                let fleet = certify_fleet(&self, &designs, q, gains)?;
                designs = fleet.designs;
                input_change = Some(fleet.input_change);
                certificates = fleet.certificates.into_iter().map(Some).collect();
            }
            (PlantModel::Quadrotor(q), Some(gains), Guarantee::Declared) => {
                let max = check_cascades(&self, &designs, q, gains)?;
                input_change = match input_change {
                    Some(value) if value > max => {
                        let reason = Invalid::InputChangeTooLarge { value, max };
                        return Err(ScenarioError::invalid(Param::InputChange, reason));
                    }
                    given => given.or(max.is_finite().then_some(max)),
                };
            }
            _ => {}
        }
        self.check_room(&designs, false)?;
        self.check_range_holds_tubes(&designs, h_max)?;
        let sensors = self.sensors(&designs, inner_loops.as_ref());
        let obstacles = self.check_obstacles(&designs)?;
        let initial = initial_positions(&self, &designs, &sensors, h_max, obstacles.as_deref())?;
        Ok(self.into_plan(Planned {
            designs,
            sensors,
            initial,
            h_max,
            inner_loops,
            input_change,
            certificates,
            obstacles,
        }))
    }

    /// Each agent's guarantee level once [`plan`](Self::plan) accepts the scenario: the
    /// rectangle for model (1) and for a certified quadrotor fleet, unless one of the agent's
    /// faults is declared beyond it.
    pub fn guarantees(&self) -> Vec<Guarantee> {
        let proved = self.every_input_proved();
        (0..self.agents.len())
            .map(|i| {
                let beyond = self
                    .faults
                    .iter()
                    .any(|f| f.agent == i && f.beyond_rectangle);
                if proved && !beyond {
                    Guarantee::Rectangle
                } else {
                    Guarantee::Declared
                }
            })
            .collect()
    }

    pub(super) fn check_parameters(&self) -> Result<(), ScenarioError> {
        if self.agents.is_empty() {
            return Err(ScenarioError::NoAgents);
        }
        let ts = self.controller.tube.ts;
        number(Param::Ts, ts, Allowed::Positive)?;
        number(Param::Duration, self.duration, Allowed::Positive)?;
        if self.duration < ts {
            return Err(ScenarioError::invalid(
                Param::Duration,
                Invalid::ShorterThanTs {
                    duration: self.duration,
                    ts,
                },
            ));
        }
        if self.duration / ts > MAX_STEPS as f64 {
            return Err(ScenarioError::too_many_steps(self.duration, ts));
        }
        if self.workspace.len() > MAX_WORKSPACE_VERTICES {
            let reason = Invalid::TooManyVertices {
                vertices: self.workspace.len(),
                max: MAX_WORKSPACE_VERTICES,
            };
            return Err(ScenarioError::invalid(Param::Workspace, reason));
        }
        if !self.workspace.is_full_dimensional() {
            let vertices = self.workspace.len();
            return Err(ScenarioError::invalid(
                Param::Workspace,
                Invalid::DegenerateWorkspace { vertices },
            ));
        }
        self.check_controller()?;
        self.check_agents()?;
        self.check_faults()
    }

    fn check_controller(&self) -> Result<(), ScenarioError> {
        let (tube, agent) = (&self.controller.tube, &self.controller.agent);
        let mpc = &agent.mpc;
        if !(1..=50).contains(&mpc.horizon) {
            let value = mpc.horizon as f64;
            let reason = Invalid::OutOfRange {
                value,
                allowed: Allowed::Horizon,
            };
            return Err(ScenarioError::invalid(Param::Horizon, reason));
        }
        weight(Param::Q, &mpc.q, false)?;
        weight(Param::R, &mpc.r, true)?;
        observer(&tube.l)?;
        number(
            Param::TerminalLambda,
            mpc.terminal_lambda,
            Allowed::UnitLeftOpen,
        )?;
        vector(Param::VMax, tube.v_max, Allowed::PositiveEntries)?;
        number(
            Param::ObjectiveRate,
            agent.objective_rate,
            Allowed::NonNegative,
        )?;
        if let Some(d) = mpc.input_change {
            number(Param::InputChange, d, Allowed::Positive)?;
        }
        number(Param::GainLambda, tube.gain_lambda, Allowed::OpenUnit)?;
        number(Param::GainRho, tube.gain_rho, Allowed::Positive)?;
        number(Param::RpiEpsilon, tube.rpi_epsilon, Allowed::Positive)?;
        if let CellApproximation::Tolerance(t) = agent.approximation {
            CellApproximation::tolerance(t, &self.workspace)
                .map_err(|e| ScenarioError::invalid(Param::ChordTolerance, e.into()))?;
        }
        Ok(())
    }

    /// With a communication range, each cell lies in a disc of radius `(range − ‖h_i‖ −
    /// h_max)/2` about its nominal ([`Neighbourhood`](crate::voronoi::Neighbourhood)), which
    /// must hold the tube around the nominal, or no start is ever feasible: said on the range,
    /// with the range that would hold it, before any start is searched for.
    fn check_range_holds_tubes(
        &self,
        designs: &[Arc<TubeDesign>],
        h_max: f64,
    ) -> Result<(), ScenarioError> {
        let Some(value) = self.controller.comm_range else {
            return Ok(());
        };
        for (agent, (a, d)) in self.agents.iter().zip(designs).enumerate() {
            let tube = d
                .tube()
                .vertices()
                .iter()
                .map(|v| v.norm())
                .fold(0.0, f64::max);
            let h = a.half_extent.norm();
            if 0.5 * (value - h - h_max) < tube {
                let min = 2.0 * tube + h + h_max;
                let reason = Invalid::RangeTooShortForTube {
                    value,
                    min,
                    agent,
                    tube,
                };
                return Err(ScenarioError::invalid(Param::CommRange, reason));
            }
        }
        Ok(())
    }

    /// The fleet-wide bound on half-diagonals (declared or derived) and the range's rules.
    pub(super) fn check_range(&self) -> Result<f64, ScenarioError> {
        let diagonals = self.agents.iter().map(|a| a.half_extent.norm());
        let (agent, largest) =
            diagonals
                .enumerate()
                .fold((0, 0.0), |m, (i, d)| if d > m.1 { (i, d) } else { m });
        let h_max = match self.controller.h_max {
            Some(value) => {
                number(Param::HMax, value, Allowed::NonNegative)?;
                if value < largest {
                    let reason = Invalid::BelowHalfDiagonal {
                        value,
                        agent,
                        largest,
                    };
                    return Err(ScenarioError::invalid(Param::HMax, reason));
                }
                value
            }
            None => largest,
        };
        if let Some(value) = self.controller.comm_range {
            number(Param::CommRange, value, Allowed::Positive)?;
            let min = largest + h_max;
            if value <= min {
                let reason = Invalid::RangeTooShort { value, min };
                return Err(ScenarioError::invalid(Param::CommRange, reason));
            }
        }
        Ok(h_max)
    }

    fn check_agents(&self) -> Result<(), ScenarioError> {
        for (agent, a) in self.agents.iter().enumerate() {
            let param = Param::HalfExtent { agent };
            vector(param, a.half_extent, Allowed::Extents)?;
            if let Some(x) = a.initial {
                let param = Param::Initial { agent };
                vector(param, x, Allowed::Coordinates)?;
                if self.workspace.margin(x) < 0.0 {
                    let point = [x.x, x.y];
                    return Err(ScenarioError::invalid(
                        param,
                        Invalid::OutsideWorkspace { point },
                    ));
                }
            }
        }
        Ok(())
    }

    /// Every agent's tube design, computed once per distinct rectangle and shared; an error names
    /// the first agent whose design fails.
    fn design_fleet(&self) -> Result<Vec<Arc<TubeDesign>>, ScenarioError> {
        let mut designs: Vec<Arc<TubeDesign>> = Vec::new();
        let mut out = Vec::with_capacity(self.agents.len());
        for (agent, a) in self.agents.iter().enumerate() {
            let shared = designs
                .iter()
                .find(|d| d.params().half_extent == a.half_extent);
            let d = match shared {
                Some(d) => d.clone(),
                None => {
                    let params = self
                        .controller
                        .design_params(a.half_extent, &self.workspace);
                    let d = TubeDesign::new(params)
                        .map_err(|source| ScenarioError::Design { agent, source })?;
                    let d = Arc::new(d);
                    designs.push(d.clone());
                    d
                }
            };
            out.push(d);
        }
        Ok(out)
    }

    /// A necessary condition for a feasible start, checked before the search for one: the cells
    /// are pairwise disjoint and each holds `{x̄} ⊕ tube`, so those areas must fit in `W`. Before
    /// a quadrotor's certificate, its tube is at least its rectangle (the first estimate's error
    /// alone spans it), which is what is counted then.
    fn check_room(&self, designs: &[Arc<TubeDesign>], before: bool) -> Result<(), ScenarioError> {
        let uncertified = before
            && matches!(self.plant, PlantModel::Quadrotor(_))
            && self.controller.guarantee == Guarantee::Rectangle;
        let area = |d: &Arc<TubeDesign>| match uncertified {
            true => 4.0 * d.params().half_extent.x * d.params().half_extent.y,
            false => d.tube().area(),
        };
        let needed: f64 = designs.iter().map(area).sum();
        let area = self.workspace.area();
        if needed > area {
            let agents = designs.len();
            return Err(ScenarioError::FleetDoesNotFit {
                agents,
                needed,
                area,
            });
        }
        Ok(())
    }
}

pub(super) fn number(param: Param, value: f64, allowed: Allowed) -> Result<(), ScenarioError> {
    let ok = value.is_finite()
        && match allowed {
            Allowed::Positive => value > 0.0,
            Allowed::NonNegative => value >= 0.0,
            Allowed::OpenUnit => value > 0.0 && value < 1.0,
            Allowed::UnitLeftOpen => value > 0.0 && value <= 1.0,
            _ => true,
        };
    if ok {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            param,
            Invalid::OutOfRange { value, allowed },
        ))
    }
}

pub(super) fn vector(param: Param, v: Vec2, allowed: Allowed) -> Result<(), ScenarioError> {
    let ok = v.iter().all(|&x| {
        x.is_finite()
            && match allowed {
                Allowed::PositiveEntries => x > 0.0,
                Allowed::NonNegativeEntries => x >= 0.0,
                Allowed::Extents => (0.0..=MAX_COORDINATE).contains(&x),
                Allowed::Coordinates => x.abs() <= MAX_COORDINATE,
                _ => true,
            }
    });
    if ok {
        Ok(())
    } else {
        let value = [v.x, v.y];
        Err(ScenarioError::invalid(
            param,
            Invalid::VectorOutOfRange { value, allowed },
        ))
    }
}

/// `Q ⪰ 0` (`definite = false`) or `R ≻ 0` (`definite = true`), symmetric and finite.
fn weight(param: Param, m: &Matrix2<f64>, definite: bool) -> Result<(), ScenarioError> {
    let fail = |reason| Err(ScenarioError::invalid(param, reason));
    if m.iter().any(|v| !v.is_finite()) {
        return fail(Invalid::NotFiniteMatrix);
    }
    if (m[(0, 1)] - m[(1, 0)]).abs() > 1e-12 {
        return fail(Invalid::NotSymmetric);
    }
    let (tr, det) = (m.trace(), m.determinant());
    let min_eigenvalue = tr / 2.0 - ((tr / 2.0).powi(2) - det).max(0.0).sqrt();
    match definite {
        true if min_eigenvalue <= 0.0 => fail(Invalid::NotPositiveDefinite { min_eigenvalue }),
        false if min_eigenvalue < -1e-12 => {
            fail(Invalid::NotPositiveSemidefinite { min_eigenvalue })
        }
        _ => Ok(()),
    }
}

/// `I − L` Schur: the observer error (13) contracts.
fn observer(l: &Matrix2<f64>) -> Result<(), ScenarioError> {
    if l.iter().any(|v| !v.is_finite()) {
        return Err(ScenarioError::invalid(Param::L, Invalid::NotFiniteMatrix));
    }
    let spectral_radius = (Matrix2::identity() - l)
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if spectral_radius >= 1.0 {
        let reason = Invalid::ObserverNotSchur { spectral_radius };
        return Err(ScenarioError::invalid(Param::L, reason));
    }
    Ok(())
}

/// Positive physical parameters, non-negative LQR state weights, and a hover duty below 1.
fn check_quadrotor(q: &QuadrotorParams) -> Result<(), ScenarioError> {
    use QuadrotorParam as P;
    let positive = [
        (P::Mass, q.mass),
        (P::MotorGain, q.motor_gain),
        (P::MomentCoeff, q.moment_coeff),
        (P::Arm, q.arm),
        (P::Gravity, q.gravity),
        (P::InnerDt, q.inner_dt),
        (P::Altitude, q.altitude),
        (P::RZ, q.r_z),
        (P::RYaw, q.r_yaw),
        (P::RTilt, q.r_tilt),
    ];
    let inertia = q.inertia.iter().map(|&v| (P::Inertia, v));
    for (p, v) in positive.into_iter().chain(inertia) {
        number(Param::Quadrotor(p), v, Allowed::Positive)?;
    }
    let weights = [
        (P::QZ, &q.q_z[..]),
        (P::QYaw, &q.q_yaw[..]),
        (P::QTilt, &q.q_tilt[..]),
    ];
    for (p, values) in weights {
        for &v in values {
            number(Param::Quadrotor(p), v, Allowed::NonNegative)?;
        }
    }
    let duty = q.hover_duty();
    if duty >= 1.0 {
        let reason = Invalid::HoverDutyTooHigh { duty };
        return Err(ScenarioError::invalid(Param::Quadrotor(P::Mass), reason));
    }
    Ok(())
}
