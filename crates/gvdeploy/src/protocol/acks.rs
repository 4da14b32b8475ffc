//! The acknowledgements of the acknowledged-motion rule (`docs/protocol.md`): what an agent has
//! heard of each agent, what each has said it heard, and whether the agent must brake.

use super::StepView;
use crate::protocol::Message;

/// The acknowledgements: what this agent has heard of each agent, and what each has said it
/// heard.
#[derive(Debug, Clone)]
pub struct Acks {
    me: usize,
    /// Per agent, one past the latest step of its broadcasts heard (0: none yet; its start
    /// from the plan is known but no broadcast, so it acknowledges nothing).
    latest: Vec<u64>,
    /// Per agent, one past the latest step of this agent's that it is known to have heard: the
    /// largest of its `heard_floor`s, and of `step` over its broadcasts whose `heard_mask` has
    /// this agent's bit (0: none known).
    acked: Vec<u64>,
    /// This agent's own floor: the least of `latest` over the live others, as of the last step
    /// (what its next broadcast says: every live agent heard up to step `floor − 1`).
    floor: u64,
    /// The acknowledged-motion rule's window.
    window: u64,
    /// The leashes' acknowledgements ([`LeashAcks`]).
    leash: LeashAcks,
}

/// The acknowledgements of the leashes (`docs/protocol.md`, "The leash"): an agent moves its
/// anchor only once every live agent is known to have heard its current leash, of epoch `E`.
/// Each broadcast carries, per agent, the parity of the newest epoch of its leash the sender
/// has heard (`leash_mask`); that suffices: once this agent knows that `j` had heard epoch
/// `E − 1` by `j`'s broadcast of step `m`, every broadcast of `j`'s of a step `≥ m` was sent
/// knowing `E − 1` or `E` (knowledge only grows, and no epoch past `E` exists before `j`'s
/// acknowledgement of `E`), which the parity tells apart, however late or reordered.
#[derive(Debug, Clone, Default)]
struct LeashAcks {
    /// Per agent, the newest epoch of its leash heard (0: its start's, known from the plan).
    heard: Vec<u64>,
    /// Per agent, the newest epoch of this agent's leash it is known to have heard, and the step
    /// of its broadcast that showed it (every agent knows epoch 0 from the plan).
    known: Vec<(u64, u64)>,
    /// This agent's leash: its epoch and the first step whose broadcast carried it.
    own: Option<(u64, u64)>,
}

impl Acks {
    /// Agent `me`'s acknowledgements in a fleet of `n`, under the window `window`.
    pub fn new(n: usize, me: usize, window: u64) -> Self {
        Self {
            me,
            latest: vec![0; n],
            acked: vec![0; n],
            floor: 0,
            window,
            leash: LeashAcks {
                heard: vec![0; n],
                known: vec![(0, 0); n],
                own: None,
            },
        }
    }

    /// This agent flies a leash of epoch `epoch`, first carried by its broadcast of step
    /// `since` (`None`: no leash); set before [`Acks::hear`] at every step.
    pub fn fly_leash(&mut self, leash: Option<(u64, u64)>) {
        self.leash.own = leash;
    }

    /// The `leash_mask` of its next broadcast: bit `j` the parity of the newest epoch of agent
    /// `j`'s leash heard (none past 64 agents).
    pub fn leash_mask(&self) -> u64 {
        self.mask(|j| self.leash.heard[j] & 1 == 1)
    }

    /// Bit `j` set for every other agent `j` with `set(j)`, in fleets of up to 64 (0 beyond:
    /// the bits do not fit).
    fn mask(&self, set: impl Fn(usize) -> bool) -> u64 {
        if self.latest.len() > 64 {
            return 0;
        }
        (0..self.latest.len())
            .filter(|&j| j != self.me && set(j))
            .fold(0, |m, j| m | 1 << j)
    }

    /// Whether every live agent is known to have heard this agent's current leash: what moving
    /// its anchor waits for.
    pub fn all_know_leash(&self, view: &StepView) -> bool {
        let Some((epoch, _)) = self.leash.own else {
            return false;
        };
        (self.leash.known.iter().enumerate()).all(|(j, &(e, _))| {
            j == self.me || view.dead.get(j).copied().unwrap_or(false) || e >= epoch
        })
    }

    /// The floor its next broadcast sends (`heard_floor`).
    pub fn floor(&self) -> u64 {
        self.floor
    }

    /// Takes in what the step's view holds, and sets the floor the next broadcast sends.
    pub fn hear(&mut self, view: &StepView) {
        for (j, m) in view.latest.iter().enumerate() {
            if let Some(m) = m.as_ref().filter(|_| j != self.me) {
                self.note(j, m);
            }
        }
        let live = (0..self.latest.len())
            .filter(|&j| j != self.me && !view.dead.get(j).copied().unwrap_or(false));
        self.floor = live.map(|j| self.latest[j]).min().unwrap_or(u64::MAX / 4);
    }

    fn note(&mut self, j: usize, m: &Message) {
        self.latest[j] = self.latest[j].max(m.step.saturating_add(1));
        let mut acked = m.heard_floor;
        if self.latest.len() <= 64 && m.heard_mask >> self.me & 1 == 1 {
            // it had heard this agent's broadcast of `step − 1`
            acked = acked.max(m.step);
        }
        self.acked[j] = self.acked[j].max(acked);
        if let Some(l) = m.leash {
            self.leash.heard[j] = self.leash.heard[j].max(l.epoch);
        }
        self.note_leash(j, m, acked);
    }

    /// What `j`'s broadcast `m` shows of its hearing of this agent's leash: it heard the current
    /// epoch if it heard a broadcast of this agent's from the epoch's first step on (`acked`
    /// past it), or if its parity bit says the epoch after the one it is known to have heard,
    /// which it can be only when that is the current one and `m` is no older than the
    /// broadcast that showed the last (else the parity alone would be ambiguous).
    fn note_leash(&mut self, j: usize, m: &Message, acked: u64) {
        let Some((epoch, since)) = self.leash.own else {
            return;
        };
        let (known, at) = self.leash.known[j];
        if known >= epoch || m.step < at {
            return;
        }
        let bit = self.latest.len() <= 64 && m.leash_mask >> self.me & 1 == (known + 1) & 1;
        if acked > since || (bit && known + 1 == epoch) {
            self.leash.known[j] = (epoch, m.step);
        }
    }

    /// The `heard_mask` of this agent's broadcast of step `step`: bit `j` when it has heard
    /// agent `j`'s broadcast of `step − 1` (none past 64 agents: the floor alone then).
    pub fn mask_for(&self, step: u64) -> u64 {
        self.mask(|j| self.latest[j] >= step)
    }

    /// The last step at which agent `j` may have moved freely: `j` moves at step `t` only if
    /// this agent is known to have heard it up to step `t − window`, and every acknowledgement
    /// this agent sent, or will send before it hears a newer broadcast, is at most the latest
    /// step heard (`latest[j] − 1`): so `t ≤ latest[j] − 1 + window`. Never heard: its inputs
    /// of steps `0 … window − 1` only (at the start nobody has acknowledged anybody).
    pub fn free_until(&self, j: usize) -> u64 {
        (self.latest[j] + self.window).saturating_sub(1)
    }

    /// Whether this agent must brake at step `k`: some live agent is not known to have heard a
    /// broadcast of it from `k − window` or later (`acked[j] − 1 < k − window`).
    pub fn unacknowledged(&self, view: &StepView, k: u64) -> bool {
        (0..self.acked.len()).any(|j| {
            j != self.me
                && !view.dead.get(j).copied().unwrap_or(false)
                && self.acked[j].saturating_add(self.window) <= k
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Vec2;
    use crate::voronoi::Leash;

    fn msg(id: u32, step: u64, floor: u64, mask: u64) -> Message {
        Message {
            fleet: 1,
            id,
            step,
            sent_ns: 0,
            nominal: Vec2::zeros(),
            half_extent: Vec2::repeat(0.2),
            speed: Vec2::repeat(3.0),
            tube: Vec2::repeat(0.6),
            h_bound: 0.3,
            input: Vec2::zeros(),
            input_change: 0.5,
            heard_floor: floor,
            heard_mask: mask,
            leash: None,
            leash_mask: 0,
        }
    }

    fn view(latest: Vec<Option<Message>>, dead: Vec<bool>) -> StepView {
        StepView {
            latest,
            dead,
            complete: false,
        }
    }

    /// A broadcast of a leashed sender's whose parity bit for agent 0 is `bit`.
    fn leashed(id: u32, step: u64, floor: u64, bit: u64, epoch: u64) -> Message {
        Message {
            leash: Some(Leash {
                lo: Vec2::repeat(-0.3),
                hi: Vec2::repeat(0.3),
                below: Vec2::repeat(0.2),
                above: Vec2::repeat(0.2),
                epoch,
            }),
            leash_mask: bit,
            ..msg(id, step, floor, 0)
        }
    }

    #[test]
    fn a_leash_is_known_by_the_parity_of_what_was_heard_or_by_a_step_heard_since() {
        let mut a = Acks::new(3, 0, 1);
        let hear = |a: &mut Acks, m: Vec<Option<Message>>| {
            a.hear(&view(m, vec![false; 3]));
            a.all_know_leash(&view(vec![None; 3], vec![false; 3]))
        };
        // epoch 0 (the start's) is known from the plan
        a.fly_leash(Some((0, 0)));
        assert!(hear(&mut a, vec![None, None, None]));
        // epoch 1 from step 4: agent 1 says parity 1, agent 2 parity 0 (it knows epoch 0 only)
        a.fly_leash(Some((1, 4)));
        let m1 = leashed(1, 5, 0, 0b1, 6);
        assert!(!hear(
            &mut a,
            vec![None, Some(m1), Some(leashed(2, 6, 0, 0, 0))]
        ));
        // agent 2's floor says it heard agent 0's broadcast of step 4 or later
        assert!(hear(&mut a, vec![None, None, Some(leashed(2, 7, 5, 0, 0))]));
        // epoch 2 from step 9: agent 1's broadcast of step 3 (parity 0: it knew epoch 0 then)
        // is older than the one that showed epoch 1, and shows nothing
        a.fly_leash(Some((2, 9)));
        let old = leashed(1, 3, 0, 0, 0);
        assert!(!hear(
            &mut a,
            vec![None, Some(old), Some(leashed(2, 10, 0, 0, 1))]
        ));
        assert!(!a.all_know_leash(&view(vec![None; 3], vec![false; 3])));
        assert!(hear(
            &mut a,
            vec![None, Some(leashed(1, 10, 0, 0, 7)), None]
        ));
        // what it says of the others: agent 1's newest epoch heard is 7 (odd), agent 2's 1 (odd)
        assert_eq!(a.leash_mask(), 0b110);
        // a dead agent is not waited for
        a.fly_leash(Some((3, 12)));
        let dead = view(
            vec![None, Some(leashed(1, 13, 0, 1, 7)), None],
            vec![false, false, true],
        );
        a.hear(&dead);
        assert!(a.all_know_leash(&dead));
    }

    #[test]
    fn acknowledgements_say_only_what_was_heard_and_brake_whoever_is_not_heard() {
        // agent 0 of 3 hears agent 1 at step 7 and agent 2 at step 4
        // every window of the defaults, and a longer one
        for w in [1, 2, 3] {
            let mut a = Acks::new(3, 0, w);
            let v = view(
                vec![None, Some(msg(1, 7, 3, 0b001)), Some(msg(2, 4, 2, 0))],
                vec![false; 3],
            );
            a.hear(&v);
            assert_eq!(a.floor, 5, "one past the oldest of the latest heard");
            // its broadcast of step 8 acknowledges agent 1's step 7, not agent 2's
            assert_eq!(a.mask_for(8), 0b010);
            assert_eq!(a.mask_for(5), 0b110);
            // agent 1 heard agent 0 up to step 6 (its mask), agent 2 up to 1 (its floor)
            assert_eq!(a.acked, vec![0, 7, 2]);
            assert!(!a.unacknowledged(&v, 1 + w), "agent 2 heard step 1");
            assert!(a.unacknowledged(&v, 2 + w), "agent 2 has not heard step 2");
            // a dead agent neither holds the others back nor counts in the floor
            let gone = view(v.latest.clone(), vec![false, false, true]);
            a.hear(&gone);
            assert_eq!(a.floor, 8);
            assert!(!a.unacknowledged(&gone, 6 + w));
            assert!(
                a.unacknowledged(&gone, 7 + w),
                "agent 1 has not heard step 7"
            );
            // the neighbour's growth stops the window after the latest step heard of it
            assert_eq!(a.free_until(1), 7 + w);
        }
    }

    #[test]
    fn at_the_start_nobody_is_acknowledged_and_a_silent_neighbour_moves_for_the_window_only() {
        for w in [1, 2, 3] {
            let a = Acks::new(3, 0, w);
            let v = view(vec![None; 3], vec![false; 3]);
            assert_eq!(a.floor, 0, "nothing heard");
            // steps 0 … w − 1 need no acknowledgement; step w needs step 0 heard by everyone
            assert!(!a.unacknowledged(&v, w - 1));
            assert!(a.unacknowledged(&v, w));
            // a neighbour never heard moved freely at steps 0 … w − 1 at most
            assert_eq!(a.free_until(1), w - 1);
            let mut b = a.clone();
            b.hear(&view(
                vec![None, Some(msg(1, 0, 0, 0)), None],
                vec![false; 3],
            ));
            assert_eq!(b.free_until(1), w, "heard step 0: free up to step w");
            assert_eq!(b.floor, 0, "agent 2 still unheard");
        }
    }

    /// A seeded fleet under the acknowledged-motion rule with random loss and delay: every
    /// sender moves freely (random and bang-bang inputs within its bounds) unless its `Acks` say
    /// it is unacknowledged, then brakes as the rule says; every receiver grows the latest
    /// broadcast it heard of each neighbour (its start from the plan before any) up to
    /// `free_until`. The true rectangle of every neighbour at every step must lie inside.
    #[test]
    fn every_true_rectangle_lies_in_its_grown_one_under_random_loss_from_the_start() {
        let mut rng = crate::rng::SplitMix64::new(0x9e37_79b9_7f4a_7c15);
        let mut rand = move || rng.uniform();
        let (ts, sigma, h) = (0.2, 3.0, Vec2::repeat(0.2));
        let (mut checked, mut grown, mut braked) = (0, 0, 0);
        for case in 0..240 {
            let n = 2 + case % 5;
            let window = 1 + (case / 5) as u64 % 3;
            let limit = (case % 2 == 0).then_some(0.5);
            let delta = limit.unwrap_or(2.0 * sigma);
            let loss = 0.1 + 0.8 * rand();
            let mut x: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(10.0 * rand(), 10.0 * rand()))
                .collect();
            let mut v = vec![Vec2::zeros(); n];
            let mut acks: Vec<Acks> = (0..n).map(|i| Acks::new(n, i, window)).collect();
            // (delivered at step, to, broadcast)
            let mut wire: Vec<(u64, usize, Message)> = Vec::new();
            let mut heard: Vec<Vec<Option<Message>>> = vec![vec![None; n]; n];
            let send =
                |wire: &mut Vec<_>, rand: &mut dyn FnMut() -> f64, b: Message, from: usize| {
                    for to in (0..n).filter(|&to| to != from) {
                        if rand() >= loss {
                            wire.push((b.step + (3.0 * rand()) as u64, to, b));
                        }
                    }
                };
            let broadcast = |j: usize, k: u64, x: &[Vec2], v: &[Vec2], a: &Acks| Message {
                id: j as u32,
                step: k,
                nominal: x[j],
                half_extent: h,
                speed: Vec2::repeat(sigma),
                input: v[j],
                input_change: delta,
                heard_floor: a.floor,
                heard_mask: a.mask_for(k),
                ..msg(j as u32, k, 0, 0)
            };
            // the start from the plan, as every receiver knows it before hearing anything
            let starts: Vec<Message> = (0..n).map(|j| broadcast(j, 0, &x, &v, &acks[j])).collect();
            for (j, b) in starts.iter().enumerate() {
                send(&mut wire, &mut rand, *b, j);
            }
            for k in 0..30u64 {
                for (_, to, b) in wire.iter().filter(|w| w.0 == k) {
                    let slot = &mut heard[*to][b.id as usize];
                    if slot.is_none_or(|old| old.step < b.step) {
                        *slot = Some(*b);
                    }
                }
                let mut inputs = Vec::with_capacity(n);
                for i in 0..n {
                    let view = view(heard[i].clone(), vec![false; n]);
                    acks[i].hear(&view);
                    for j in (0..n).filter(|&j| j != i) {
                        let last = heard[i][j].unwrap_or(starts[j]).heard();
                        let r = last.at_step_braking(k, ts, acks[i].free_until(j));
                        let gap = (r.center() - x[j]).abs() + h - r.half_extent();
                        assert!(
                            gap.max() <= 1e-9,
                            "case {case}: agent {i}'s rectangle of {j} at step {k} misses its true one by {:.3e} m",
                            gap.max()
                        );
                        checked += 1;
                        grown += usize::from(last.step != k);
                    }
                    let brake = acks[i].unacknowledged(&view, k);
                    braked += usize::from(brake);
                    let prev = v[i];
                    inputs.push(if brake {
                        let c = prev.amax();
                        match limit {
                            Some(d) if c > d => prev * ((c - d) / c),
                            _ => Vec2::zeros(),
                        }
                    } else {
                        // free: within the change limit and the speed bound, half of them extreme
                        let pick = |a: f64, r: f64| {
                            let (lo, hi) = ((a - delta).max(-sigma), (a + delta).min(sigma));
                            if r < 0.25 {
                                lo
                            } else if r < 0.5 {
                                hi
                            } else {
                                lo + (hi - lo) * (r - 0.5) * 2.0
                            }
                        };
                        Vec2::new(pick(prev.x, rand()), pick(prev.y, rand()))
                    });
                }
                for i in 0..n {
                    v[i] = inputs[i];
                    x[i] += v[i] * ts;
                    let b = broadcast(i, k + 1, &x, &v, &acks[i]);
                    send(&mut wire, &mut rand, b, i);
                }
            }
        }
        assert!(
            checked > 50_000 && grown > checked / 4 && braked > 5_000,
            "{checked} {grown} {braked}"
        );
    }
}
