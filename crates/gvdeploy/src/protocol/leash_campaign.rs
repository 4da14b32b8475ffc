//! The leash's claim attacked by brute force (`docs/protocol.md`, "The leash"): senders written
//! here from the rule alone (not the agent's code) fly random and bang-bang inputs to the
//! corners of their boxes and move their anchors whenever [`Acks::all_know_leash`] allows,
//! over links that lose 10–90 % and delay up to 3 steps; every receiver bounds each neighbour
//! by the newest broadcast it heard ([`Heard::at_step_braking`] with the leash, never braking).
//! The true rectangle of every neighbour at every step must lie inside.

use super::{Acks, StepView};
use crate::geometry::Vec2;
use crate::protocol::Message;
use crate::voronoi::Leash;

/// A sender's leash as the rule states it: the box `[lo, hi]`, how far the next box reaches
/// below and above its anchor on each axis, the first step whose broadcast carried it.
#[derive(Clone, Copy)]
struct Box_ {
    lo: Vec2,
    hi: Vec2,
    below: Vec2,
    above: Vec2,
    since: u64,
    epoch: u64,
}

/// Random next extents, each side its own (0.05 to 0.6 m).
fn extents(rand: &mut dyn FnMut() -> f64) -> (Vec2, Vec2) {
    let mut side = || 0.05 + 0.55 * rand();
    (Vec2::new(side(), side()), Vec2::new(side(), side()))
}

/// The hardest brake's positions from `x` after input `v` (zero at once without a limit).
fn brake_path(mut x: Vec2, mut v: Vec2, ts: f64, limit: Option<f64>) -> Vec<Vec2> {
    let mut out = vec![x];
    while v != Vec2::zeros() {
        v = match limit {
            Some(d) if v.amax() > d => v * ((v.amax() - d) / v.amax()),
            _ => Vec2::zeros(),
        };
        x += v * ts;
        out.push(x);
    }
    out
}

fn inside(b: &Box_, p: Vec2) -> bool {
    p.x >= b.lo.x && p.y >= b.lo.y && p.x <= b.hi.x && p.y <= b.hi.y
}

#[test]
fn every_true_rectangle_lies_in_its_leashed_bound_under_random_loss() {
    let mut rng = crate::rng::SplitMix64::new(0x2545_f491_4f6c_dd1d);
    let mut rand = move || rng.uniform();
    let (ts, sigma, h) = (0.2, 3.0, Vec2::repeat(0.2));
    let (mut checked, mut moves, mut far, mut swapped_misses) = (0, 0, 0_f64, 0);
    for case in 0..240 {
        let n = 2 + case % 6;
        let limit = (case % 2 == 0).then_some(0.5);
        let loss = 0.1 + 0.8 * rand();
        let mut x: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(10.0 * rand(), 10.0 * rand()))
            .collect();
        let mut v = vec![Vec2::zeros(); n];
        let mut boxes: Vec<Box_> = (0..n)
            .map(|i| {
                let (below, above) = extents(&mut rand);
                Box_ {
                    lo: x[i] - Vec2::repeat(0.5),
                    hi: x[i] + Vec2::repeat(0.5),
                    below,
                    above,
                    since: 0,
                    epoch: 0,
                }
            })
            .collect();
        let mut acks: Vec<Acks> = (0..n).map(|i| Acks::new(n, i, 1)).collect();
        let broadcast = |j: usize, k: u64, x: &[Vec2], v: &[Vec2], b: &Box_, a: &Acks| Message {
            fleet: 1,
            id: j as u32,
            step: k,
            sent_ns: 0,
            nominal: x[j],
            half_extent: h,
            speed: Vec2::repeat(sigma),
            tube: Vec2::repeat(0.6),
            h_bound: 0.3,
            input: v[j],
            input_change: limit.unwrap_or(2.0 * sigma),
            heard_floor: a.floor(),
            heard_mask: a.mask_for(k),
            leash: Some(Leash {
                lo: b.lo,
                hi: b.hi,
                below: b.below,
                above: b.above,
                epoch: b.epoch,
            }),
            leash_mask: a.leash_mask(),
        };
        let mut wire: Vec<(u64, usize, Message)> = Vec::new();
        let mut heard: Vec<Vec<Option<Message>>> = vec![vec![None; n]; n];
        let starts: Vec<Message> = (0..n)
            .map(|j| broadcast(j, 0, &x, &v, &boxes[j], &acks[j]))
            .collect();
        let send = |wire: &mut Vec<_>, rand: &mut dyn FnMut() -> f64, b: Message, from: usize| {
            for to in (0..n).filter(|&to| to != from) {
                if rand() >= loss {
                    wire.push((b.step + (3.0 * rand()) as u64, to, b));
                }
            }
        };
        for (j, b) in starts.iter().enumerate() {
            send(&mut wire, &mut rand, *b, j);
        }
        for k in 0..40u64 {
            for (_, to, b) in wire.iter().filter(|w| w.0 == k) {
                let slot = &mut heard[*to][b.id as usize];
                if slot.is_none_or(|old| old.step < b.step) {
                    *slot = Some(*b);
                }
            }
            let mut allowed = vec![false; n];
            for i in 0..n {
                let view = StepView {
                    latest: heard[i].clone(),
                    dead: vec![false; n],
                    complete: false,
                };
                acks[i].fly_leash(Some((boxes[i].epoch, boxes[i].since)));
                acks[i].hear(&view);
                allowed[i] = acks[i].all_know_leash(&view);
                for j in (0..n).filter(|&j| j != i) {
                    let last = heard[i][j].unwrap_or(starts[j]).heard();
                    let r = last.at_step_braking(k, ts, u64::MAX);
                    let gap = (r.center() - x[j]).abs() + h - r.half_extent();
                    assert!(
                        gap.max() <= 1e-9,
                        "case {case}: agent {i}'s rectangle of {j} at step {k} misses its true one by {:.3e} m",
                        gap.max()
                    );
                    far = far.max((x[j] - last.rect.center()).amax());
                    checked += 1;
                    // the check has teeth: a receiver that swaps the next box's sides misses
                    let mut wrong = last;
                    if let Some(l) = &mut wrong.leash {
                        std::mem::swap(&mut l.below, &mut l.above);
                    }
                    let r = wrong.at_step_braking(k, ts, u64::MAX);
                    let gap = (r.center() - x[j]).abs() + h - r.half_extent();
                    swapped_misses += usize::from(gap.max() > 1e-9);
                }
            }
            for i in 0..n {
                // an input within the bounds, half of them towards a corner of the box, kept
                // only if the hardest brake after it stays in the box (else that brake's input)
                let prev = v[i];
                let delta = limit.unwrap_or(2.0 * sigma);
                let pick = |a: f64, r: f64, toward: f64| {
                    let (lo, hi) = ((a - delta).max(-sigma), (a + delta).min(sigma));
                    if r < 0.5 {
                        toward.clamp(lo, hi)
                    } else {
                        lo + (hi - lo) * (r - 0.5) * 2.0
                    }
                };
                let b = boxes[i];
                let corner = Vec2::new(
                    if rand() < 0.5 { b.lo.x } else { b.hi.x },
                    if rand() < 0.5 { b.lo.y } else { b.hi.y },
                );
                let want = (corner - x[i]) / ts;
                let try_v = Vec2::new(pick(prev.x, rand(), want.x), pick(prev.y, rand(), want.y));
                let ok = brake_path(x[i] + try_v * ts, try_v, ts, limit)
                    .iter()
                    .all(|p| inside(&b, *p));
                v[i] = if ok {
                    try_v
                } else {
                    brake_path(x[i], prev, ts, limit)
                        .get(1)
                        .map_or(Vec2::zeros(), |p| (p - x[i]) / ts)
                };
                x[i] += v[i] * ts;
                if allowed[i] {
                    let path = brake_path(x[i], v[i], ts, limit);
                    let lo = path.iter().fold(x[i], |m, p| m.inf(p));
                    let hi = path.iter().fold(x[i], |m, p| m.sup(p));
                    // any anchor in the current box whose next box holds the brake
                    let flo = (hi - b.above).sup(&b.lo);
                    let fhi = (lo + b.below).inf(&b.hi);
                    if flo.x <= fhi.x && flo.y <= fhi.y {
                        let pick = Vec2::new(rand(), rand());
                        let anchor = flo + (fhi - flo).component_mul(&pick);
                        let (below, above) = extents(&mut rand);
                        boxes[i] = Box_ {
                            lo: anchor - b.below,
                            hi: anchor + b.above,
                            below,
                            above,
                            since: k + 1,
                            epoch: b.epoch + 1,
                        };
                        moves += 1;
                    }
                }
                let msg = broadcast(i, k + 1, &x, &v, &boxes[i], &acks[i]);
                send(&mut wire, &mut rand, msg, i);
            }
        }
    }
    println!("{checked} rectangles checked, {moves} box moves, a neighbour up to {far:.2} m from its last broadcast; with the next box's sides swapped {swapped_misses} missed");
    assert!(checked > 50_000 && moves > 1000 && far > 1.0 && swapped_misses > 0);
}
