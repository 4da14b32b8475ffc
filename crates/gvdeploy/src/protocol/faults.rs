//! Faults injected into the transport, seeded: each broadcast of sender `j` at step `k` is lost
//! on the link `j → i` with probability `loss`, else made visible to `i` after `delay` plus a
//! uniform draw in `[0, jitter]` (which reorders messages). With `burst` the losses come in
//! bursts (a Gilbert–Elliott-like channel: a lossy period of 1 to `burst` steps starts on a link
//! at a step with the probability that makes the lost share about `loss`), and `mute` silences
//! one agent's broadcasts for a span of steps (a radio that fails). The draws depend only on the
//! seed, the link and the step, so a broadcast republished while its sender waits meets the
//! same fate, and a run's losses do not depend on timing.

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
    /// With `n > 0`, losses in bursts of 1 to `n` steps (uniform), `loss` the long-run share.
    pub burst: u64,
    /// An agent every broadcast of which is lost from a step until before another:
    /// `(agent, from, until)`.
    pub mute: Option<(u32, u64, u64)>,
}

impl LinkFaults {
    /// Whether the faults are all off.
    pub fn none(&self) -> bool {
        self.loss == 0.0 && self.delay.is_zero() && self.jitter.is_zero() && self.mute.is_none()
    }

    fn rng(&self, link: u64, step: u64, stream: u64) -> SplitMix64 {
        SplitMix64::new(
            self.seed
                ^ link.rotate_left(17)
                ^ step.wrapping_mul(0x9e37_79b9_7f4a_7c15)
                ^ stream.wrapping_mul(0xd1b5_4a32_d192_ed03),
        )
    }

    /// Whether a burst covers `step` on `link`: one started at one of the `burst` steps up to
    /// it, with the probability `q = −ln(1 − loss) / E[length]` per step (then about `loss` of
    /// the steps are covered), and lasted long enough.
    fn in_burst(&self, link: u64, step: u64) -> bool {
        let n = self.burst;
        let mean = (n as f64 + 1.0) / 2.0;
        let q = -(1.0 - self.loss).ln() / mean;
        (0..n.min(step + 1)).any(|back| {
            let mut rng = self.rng(link, step - back, 1);
            rng.uniform() < q && 1 + (rng.uniform() * n as f64) as u64 > back
        })
    }

    /// The fate of sender `from`'s step-`step` broadcast at receiver `to`: `None` lost, else its
    /// delay. An agent always hears itself at once.
    pub fn draw(&self, from: u32, to: u32, step: u64) -> Option<Duration> {
        if from == to || self.none() {
            return Some(Duration::ZERO);
        }
        if self
            .mute
            .is_some_and(|(a, lo, hi)| a == from && (lo..hi).contains(&step))
        {
            return None;
        }
        let link = (u64::from(from) << 32) | u64::from(to);
        let mut rng = self.rng(link, step, 0);
        let lost = rng.uniform() < self.loss;
        if (self.burst == 0 && lost) || (self.burst > 0 && self.in_burst(link, step)) {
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
            ..LinkFaults::default()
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

    #[test]
    fn bursts_lose_about_the_declared_share_in_runs_and_a_muted_agent_is_never_heard() {
        for (loss, burst) in [(0.1, 5), (0.3, 20), (0.6, 10)] {
            let f = LinkFaults {
                loss,
                seed: 9,
                burst,
                mute: Some((2, 100, 125)),
                ..LinkFaults::default()
            };
            let (mut lost, mut runs, mut longest, mut run) = (0, 0, 0, 0);
            let steps = 20_000;
            for step in 0..steps {
                let gone = f.draw(0, 1, step).is_none();
                assert_eq!(gone, f.draw(0, 1, step).is_none());
                lost += usize::from(gone);
                run = if gone { run + 1 } else { 0 };
                runs += usize::from(gone && run == 1);
                longest = longest.max(run);
            }
            let share = lost as f64 / steps as f64;
            // about the declared share, in runs far longer than independent losses give
            assert!((share - loss).abs() < 0.05, "{loss}, {burst}: {share}");
            assert!(
                lost as f64 / runs as f64 > 1.5,
                "{loss}, {burst}: {lost} in {runs} runs"
            );
            assert!(longest as u64 >= burst, "{longest}");
            assert!((100..125).all(|k| f.draw(2, 0, k).is_none() && f.draw(2, 3, k).is_none()));
            // it still hears the others
            assert!((100..125).any(|k| f.draw(1, 2, k).is_some()));
        }
    }
}
