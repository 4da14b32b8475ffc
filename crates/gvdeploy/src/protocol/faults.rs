//! Faults injected into the transport, seeded: each broadcast of sender `j` at step `k` is lost
//! on the link `j → i` with probability `loss`, else made visible to `i` after `delay` plus a
//! uniform draw in `[0, jitter]` (which reorders messages). The draws depend only on the seed,
//! the link and the step, so a broadcast republished while its sender waits meets the same fate,
//! and a run's losses do not depend on timing.

use crate::rng::SplitMix64;
use std::time::Duration;

/// The faults of every link of a fleet.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkFaults {
    /// Probability that a broadcast is lost on a link, in `[0, 1)`.
    pub loss: f64,
    /// Delay added to every broadcast.
    pub delay: Duration,
    /// Largest extra delay, drawn uniformly per broadcast and link.
    pub jitter: Duration,
    /// The seed of the draws.
    pub seed: u64,
}

impl LinkFaults {
    /// Whether the faults are all off.
    pub fn none(&self) -> bool {
        self.loss == 0.0 && self.delay.is_zero() && self.jitter.is_zero()
    }

    /// The fate of sender `from`'s step-`step` broadcast at receiver `to`: `None` lost, else its
    /// delay. An agent always hears itself at once.
    pub fn draw(&self, from: u32, to: u32, step: u64) -> Option<Duration> {
        if from == to || self.none() {
            return Some(Duration::ZERO);
        }
        let link = (u64::from(from) << 32) | u64::from(to);
        let mut rng = SplitMix64::new(
            self.seed ^ link.rotate_left(17) ^ step.wrapping_mul(0x9e37_79b9_7f4a_7c15),
        );
        if rng.uniform() < self.loss {
            return None;
        }
        Some(self.delay + self.jitter.mul_f64(rng.uniform()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_seeded_per_link_and_step_and_lose_the_declared_share() {
        let f = LinkFaults {
            loss: 0.1,
            delay: Duration::from_millis(5),
            jitter: Duration::from_millis(50),
            seed: 3,
        };
        let (mut lost, mut total, mut max) = (0, 0, Duration::ZERO);
        for step in 0..2000 {
            for (a, b) in [(0, 1), (1, 0), (2, 3)] {
                let d = f.draw(a, b, step);
                assert_eq!(d, f.draw(a, b, step));
                total += 1;
                match d {
                    None => lost += 1,
                    Some(d) => {
                        assert!(d >= f.delay && d <= f.delay + f.jitter);
                        max = max.max(d);
                    }
                }
            }
            assert_eq!(f.draw(2, 2, step), Some(Duration::ZERO));
        }
        let share = lost as f64 / total as f64;
        assert!((0.085..0.115).contains(&share), "{share}");
        assert!(max > Duration::from_millis(50));
        assert_eq!(LinkFaults::default().draw(0, 1, 7), Some(Duration::ZERO));
    }
}
