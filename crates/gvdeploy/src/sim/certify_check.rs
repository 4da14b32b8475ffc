//! The rectangle as the error model for a quadrotor fleet ([`Guarantee::Rectangle`]): every
//! distinct tube is certified ([`certify_quadrotor`]) for every error sequence in its rectangle
//! and every nominal input the MPC can issue, and the certified box replaces `S̃ ⊕ S` as the set
//! that tightens its cells. A refusal names a tuning that passes where a small search finds one.
//!
//! [`Guarantee::Rectangle`]: super::Guarantee::Rectangle

use super::error::{NotCertified, ScenarioError};
use super::monitor::SafetyMonitor;
use super::scenario::Scenario;
use crate::design::{DesignParams, TubeDesign};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::plant::{
    certify_quadrotor, CertificateFailure, CertificateInput, InnerLoopGains, QuadrotorCertificate,
    QuadrotorParams, MAX_TILT,
};
use nalgebra::Matrix2;
use std::sync::Arc;

/// A certified fleet: the designs with their certified tubes, each agent's certificate, and the
/// limit on the change of `v̄` per period they were certified for.
pub(super) struct CertifiedFleet {
    pub(super) designs: Vec<Arc<TubeDesign>>,
    pub(super) certificates: Vec<Arc<QuadrotorCertificate>>,
    pub(super) input_change: f64,
}

/// The limits on the change of `v̄` tried when the scenario gives none, largest first (m/s per
/// period): the largest that certifies every tube is taken.
const INPUT_CHANGES: [f64; 5] = [0.2, 0.1, 0.05, 0.02, 0.01];

/// Certifies every distinct design of the fleet (see the module's documentation).
pub(super) fn certify_fleet(
    scenario: &Scenario,
    designs: &[Arc<TubeDesign>],
    q: &QuadrotorParams,
    gains: &InnerLoopGains,
) -> Result<CertifiedFleet, ScenarioError> {
    let ts = scenario.controller.ts();
    let tilt_limit = ts * q.gravity * MAX_TILT.tan();
    let candidates: Vec<f64> = match scenario.controller.agent.mpc.input_change {
        Some(d) => vec![d],
        None => INPUT_CHANGES
            .iter()
            .copied()
            .filter(|&d| d <= tilt_limit)
            .collect(),
    };
    let mut failure = None;
    for &delta in &candidates {
        match certify_designs(designs, q, gains, delta) {
            Ok((designs, certificates)) => {
                return Ok(CertifiedFleet {
                    designs,
                    certificates,
                    input_change: delta,
                })
            }
            Err(e) => failure = Some((e, delta)),
        }
    }
    let ((agent, failure), delta) = match failure {
        Some(f) => f,
        None => {
            let spectral_radius = f64::NAN;
            (
                (0, CertificateFailure::Unstable { spectral_radius }),
                tilt_limit,
            )
        }
    };
    let d = &designs[agent];
    Err(ScenarioError::NotCertified {
        agent,
        problem: Box::new(NotCertified {
            failure,
            half_extent: [d.params().half_extent.x, d.params().half_extent.y],
            l: [d.params().settings.l[(0, 0)], d.params().settings.l[(1, 1)]],
            k: [d.k()[(0, 0)], d.k()[(1, 1)]],
            input_change: delta,
            ts,
            passing: passing_tuning(d.params(), q, gains),
        }),
    })
}

/// Each design's certificate for `delta`, the designs tightened by their certified boxes; the
/// first agent that fails, and why, otherwise.
#[allow(clippy::type_complexity)]
fn certify_designs(
    designs: &[Arc<TubeDesign>],
    q: &QuadrotorParams,
    gains: &InnerLoopGains,
    delta: f64,
) -> Result<(Vec<Arc<TubeDesign>>, Vec<Arc<QuadrotorCertificate>>), (usize, CertificateFailure)> {
    let mut done: Vec<(&Arc<TubeDesign>, Arc<TubeDesign>, Arc<QuadrotorCertificate>)> = Vec::new();
    let (mut out, mut certificates) = (Vec::new(), Vec::new());
    for (agent, design) in designs.iter().enumerate() {
        let index = match done.iter().position(|(d, _, _)| Arc::ptr_eq(d, design)) {
            Some(i) => i,
            None => {
                let c = certificate(design, q, gains, delta).map_err(|e| (agent, e))?;
                let tube = tightened_by(design, &c).ok_or((
                    agent,
                    CertificateFailure::DoesNotFit {
                        deviation: c.deviation,
                    },
                ))?;
                done.push((design, Arc::new(tube), Arc::new(c)));
                done.len() - 1
            }
        };
        out.push(done[index].1.clone());
        certificates.push(done[index].2.clone());
    }
    Ok((out, certificates))
}

/// The design with its cells tightened by the certificate's box, if that leaves room.
fn tightened_by(design: &TubeDesign, c: &QuadrotorCertificate) -> Option<TubeDesign> {
    let half = Vec2::new(c.deviation[0], c.deviation[1]);
    let tube = ConvexPolygon::centered_box(Vec2::zeros(), half).ok()?;
    design.with_tube(tube).ok()
}

fn certificate(
    d: &TubeDesign,
    q: &QuadrotorParams,
    gains: &InnerLoopGains,
    delta: f64,
) -> Result<QuadrotorCertificate, CertificateFailure> {
    let input = CertificateInput {
        ts: d.params().settings.ts,
        k: d.k(),
        l: d.params().settings.l,
        half_extent: [d.params().half_extent.x, d.params().half_extent.y],
        input_change: [delta, delta],
        altitude_bound: SafetyMonitor::ALTITUDE_BOUND,
    };
    certify_quadrotor(q, gains, &input)
}

/// A tuning that certifies this rectangle: `L = l I` with `l` = 0.5 or 0.3, `gain_lambda =
/// 0.99` (a slow tube gain, which the cascade needs), `input_change` 0.05 or 0.02 —
/// `[l, gain_lambda, input_change, deviation]`.
fn passing_tuning(
    params: &DesignParams,
    q: &QuadrotorParams,
    gains: &InnerLoopGains,
) -> Option<[f64; 4]> {
    for l in [0.5, 0.3] {
        let mut tried = params.clone();
        tried.settings.l = Matrix2::identity() * l;
        tried.settings.gain_lambda = 0.99;
        let Ok(design) = TubeDesign::new(tried) else {
            continue;
        };
        for delta in [0.05, 0.02] {
            if let Ok(c) = certificate(&design, q, gains, delta) {
                if tightened_by(&design, &c).is_some() {
                    return Some([l, 0.99, delta, c.deviation[0].max(c.deviation[1])]);
                }
            }
        }
    }
    None
}
