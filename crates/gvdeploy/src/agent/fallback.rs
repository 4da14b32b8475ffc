//! The safe fallback of a step whose MPC failed.

use super::leash::{braked, limited_towards};
use super::Fallback;
use crate::geometry::{ConvexPolygon, Vec2};

/// What the safe fallback needs of the agent at a step where the MPC failed.
pub(super) struct SafeFallback<'a> {
    pub(super) x_bar: Vec2,
    pub(super) ts: f64,
    pub(super) input_set: &'a [crate::geometry::HalfPlane],
    /// The input applied last and the limit on its change, if the MPC has one.
    pub(super) change: Option<(Vec2, f64)>,
    pub(super) horizon: usize,
    pub(super) centre: Option<Vec2>,
    /// With braking plans, the largest speed per axis a plan can have (`Np δ`): a recovery
    /// never goes faster, so that the others' bound on this nominal's motion holds.
    pub(super) speed: Option<f64>,
    /// The leash the agent flies, if any: an input is admitted only if it keeps the invariant.
    pub(super) leash: Option<&'a super::leash::LeashState>,
}

impl SafeFallback<'_> {
    /// The tail of the previous plan when its next input keeps the nominal state in `X` and is
    /// admissible; otherwise holding the nominal position if it is in `X`; otherwise moving it
    /// towards the Chebyshev centre. With a limit on the input's change, the hold and the
    /// recovery move from the last input towards theirs by at most that limit (a quadrotor
    /// brakes rather than stops). Leaves the plan it applies in `plan`.
    pub(super) fn apply(&self, plan: &mut Vec<Vec2>, x_set: &ConvexPolygon) -> (Vec2, Fallback) {
        if plan.len() >= 2 {
            let v = plan[1];
            let next = self.x_bar + v * self.ts;
            let admissible = self.input_set.iter().all(|h| h.value(v) <= 1e-12)
                && self
                    .change
                    .is_none_or(|(prev, d)| (v - prev).amax() <= d * (1.0 + 1e-9));
            if admissible && x_set.margin(next) >= 0.0 && self.admits(v) {
                plan.remove(0);
                plan.push(Vec2::zeros());
                return (v, Fallback::PlanTail);
            }
        }
        plan.clear();
        plan.resize(self.horizon, Vec2::zeros());
        match self.centre {
            Some(c) if x_set.margin(self.x_bar) < 0.0 => {
                // the largest step towards the centre that the tightened input set admits
                let d = (c - self.x_bar) / self.ts;
                let mut s: f64 = 1.0;
                for h in self.input_set {
                    let nd = h.normal().dot(&d);
                    if nd > h.offset() && nd > 0.0 {
                        s = s.min(h.offset() / nd);
                    }
                }
                let mut v = self.limited(d * s.max(0.0));
                if let Some(c) = self.speed {
                    v = Vec2::new(v.x.clamp(-c, c), v.y.clamp(-c, c));
                }
                if !self.admits(v) {
                    // the leash's hardest brake instead (always admitted)
                    let v = self.limited(Vec2::zeros());
                    plan[0] = v;
                    return (v, Fallback::Hold);
                }
                plan[0] = v;
                (v, Fallback::Recover)
            }
            _ => {
                let v = self.limited(Vec2::zeros());
                plan[0] = v;
                (v, Fallback::Hold)
            }
        }
    }

    /// Whether the leash (if any) admits the input `v` at this step.
    fn admits(&self, v: Vec2) -> bool {
        let delta = self.change.map(|(_, d)| d);
        self.leash
            .is_none_or(|l| l.admits(self.x_bar, v, self.ts, delta))
    }

    /// Braking, whatever the sets: the last input moved towards zero by the change limit (zero
    /// at once without one), the acknowledged-motion rule's input (`docs/protocol.md`).
    pub(super) fn brake(&self, plan: &mut Vec<Vec2>) -> Vec2 {
        plan.clear();
        plan.resize(self.horizon, Vec2::zeros());
        let v = self
            .change
            .map_or(Vec2::zeros(), |(prev, d)| braked(prev, Some(d)));
        plan[0] = v;
        v
    }

    /// `target` limited by the change limit after the last input ([`limited_towards`]).
    fn limited(&self, target: Vec2) -> Vec2 {
        match self.change {
            Some((prev, d)) => limited_towards(prev, target, Some(d)),
            None => target,
        }
    }
}
