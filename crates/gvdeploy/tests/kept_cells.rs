//! Kept cells (`docs/protocol.md`, "Kept cells"): an agent that planned into its next cell
//! `N(k − 1)` — every rectangle replaced by one holding all its owner's rectangles of step `k`,
//! intersected with its cell of `k − 1` — may use `conv(Q(k) ∪ N(k − 1))` at step `k`, with `Q(k)`
//! its fresh cell from what it heard by then. Random fleets moving with admissible inputs, each
//! agent hearing each neighbour late (and some news arriving at `k`): every vertex of every such
//! hull must lie in the agent's exact cell of the true rectangles of step `k`, by the inequality
//! `max |v − R_i| ≤ min |v − R_j|` written here; and the same hull built without the growth to
//! `k` must fail somewhere (the check has teeth).
//!
//! To `TOL` = 1e-6 m: the cells' chord construction itself rounds a vertex up to 1.9e-7 m past
//! the exact boundary (seen here on fresh cells of the true rectangles, not on kept ones).

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::voronoi::{guaranteed_cell, CellApproximation, Heard, UncertainRect};

const TOL: f64 = 1e-6;

fn mindist(p: Vec2, r: &UncertainRect) -> f64 {
    let d = ((p - r.center()).abs() - r.half_extent()).sup(&Vec2::zeros());
    d.norm()
}

fn maxdist(p: Vec2, r: &UncertainRect) -> f64 {
    ((p - r.center()).abs() + r.half_extent()).norm()
}

/// How far `p` is inside agent `i`'s exact cell of `truth` (negative: outside).
fn exact_slack(p: Vec2, i: usize, truth: &[UncertainRect]) -> f64 {
    let own = maxdist(p, &truth[i]);
    (truth.iter().enumerate())
        .filter(|&(j, _)| j != i)
        .map(|(_, r)| mindist(p, r) - own)
        .fold(f64::INFINITY, f64::min)
}

struct Fleet {
    traj: Vec<Vec<Vec2>>,
    inputs: Vec<Vec<Vec2>>,
    half: Vec<Vec2>,
    speed: Vec2,
    delta: f64,
    ts: f64,
}

impl Fleet {
    fn heard(&self, j: usize, s: usize) -> Heard {
        Heard {
            step: s as u64,
            rect: UncertainRect::new(self.traj[j][s], self.half[j]).unwrap(),
            speed: self.speed,
            input: s
                .checked_sub(1)
                .map_or(Vec2::zeros(), |p| self.inputs[j][p]),
            input_change: self.delta,
            leash: None,
        }
    }
}

fn fleet(rng: &mut SplitMix64, n: usize, steps: usize, pitch: f64) -> Fleet {
    let cols = (n as f64).sqrt().ceil() as usize;
    let (speed, delta, ts) = (Vec2::new(3.0, 3.0), rng.range(0.1, 1.5), 0.2);
    let (mut traj, mut inputs, mut half) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..n {
        let c = Vec2::new((j % cols) as f64 + 0.5, (j / cols) as f64 + 0.5) * pitch;
        let mut t = vec![c + Vec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0))];
        let (mut v, mut vs) = (Vec2::zeros(), Vec::new());
        // random walks, or bang-bang towards the fleet's middle (the worst for the cells)
        let towards = rng.next_u64() % 2 == 0;
        for _ in 0..steps {
            let within = 0.999_999;
            let dv = if towards {
                let d = Vec2::repeat(pitch * cols as f64 * 0.5) - *t.last().unwrap();
                Vec2::new(d.x.signum(), d.y.signum()) * delta
            } else {
                Vec2::new(rng.range(-delta, delta), rng.range(-delta, delta))
            } * within;
            let w = v + dv;
            let lim = speed * within;
            v = Vec2::new(w.x.clamp(-lim.x, lim.x), w.y.clamp(-lim.y, lim.y));
            vs.push(v);
            let last = *t.last().unwrap();
            t.push(last + v * (ts * within));
        }
        traj.push(t);
        inputs.push(vs);
        half.push(Vec2::new(rng.range(0.1, 0.3), rng.range(0.1, 0.3)));
    }
    Fleet {
        traj,
        inputs,
        half,
        speed,
        delta,
        ts,
    }
}

#[test]
fn the_hull_of_the_fresh_cell_and_the_last_next_cell_lies_in_the_exact_cell() {
    let mut rng = SplitMix64::new(31);
    let (mut vertices, mut hulls, mut unsafe_without_growth) = (0usize, 0usize, 0usize);
    for case in 0..400 {
        let n = 2 + case % 7;
        let pitch = rng.range(3.0, 6.0);
        let steps = 12;
        let f = fleet(&mut rng, n, steps, pitch);
        let cols = (n as f64).sqrt().ceil() as usize;
        let side = cols as f64 * pitch;
        let w = ConvexPolygon::rectangle(Vec2::repeat(-2.0), Vec2::repeat(side + 2.0)).unwrap();
        let k = steps - 2;
        let truth: Vec<UncertainRect> = (0..n)
            .map(|j| UncertainRect::new(f.traj[j][k], f.half[j]).unwrap())
            .collect();
        let approx = CellApproximation::PaperChords;
        for i in 0..n {
            let own = |s: usize| UncertainRect::new(f.traj[i][s], f.half[i]).unwrap();
            // what i heard of each neighbour by k − 1 (up to 4 steps late), and by k (news or not)
            let mut before = Vec::new();
            let mut now = Vec::new();
            let (mut reach, mut stale_next) = (Vec::new(), Vec::new());
            for j in (0..n).filter(|&j| j != i) {
                let s = k - 1 - (rng.next_u64() % 5) as usize;
                let h = f.heard(j, s);
                let at = h.at_step((k - 1) as u64, f.ts);
                before.push(at);
                reach.push(UncertainRect::around(
                    at.center(),
                    &[h.at_step(k as u64, f.ts)],
                ));
                stale_next.push(at); // the same, not grown to k: unsafe
                let s2 = if rng.next_u64() % 2 == 0 { k } else { s };
                now.push(f.heard(j, s2).at_step(k as u64, f.ts));
            }
            let q_prev = guaranteed_cell(&w, &own(k - 1), &before, approx);
            let own_heard = f.heard(i, k - 1);
            let own_reach = UncertainRect::around(
                own_heard.rect.center(),
                &[own_heard.at_step(k as u64, f.ts)],
            );
            let next = guaranteed_cell(&w, &own_reach, &reach, approx).intersection(&q_prev);
            let q = guaranteed_cell(&w, &own(k), &now, approx);
            let wrong = guaranteed_cell(&w, &own(k - 1), &stale_next, approx);
            let hull = |a: &ConvexPolygon, b: &ConvexPolygon| {
                let pts: Vec<Vec2> = a.vertices().iter().chain(b.vertices()).copied().collect();
                ConvexPolygon::from_points(&pts).unwrap_or_else(|_| ConvexPolygon::empty())
            };
            let kept = hull(&q, &next);

            for &v in kept.vertices() {
                let slack = exact_slack(v, i, &truth);
                assert!(
                    slack >= -TOL,
                    "case {case}, agent {i}: vertex {v:?} outside by {slack}"
                );
                vertices += 1;
            }
            hulls += usize::from(!kept.is_empty());
            let bad = hull(&q, &wrong);
            unsafe_without_growth += usize::from(
                bad.vertices()
                    .iter()
                    .any(|&v| exact_slack(v, i, &truth) < -1e-4),
            );
        }
    }
    println!(
        "{hulls} hulls, {vertices} vertices; without the growth {unsafe_without_growth} unsafe"
    );
    assert!(hulls > 500 && vertices > 10_000, "{hulls} {vertices}");
    assert!(unsafe_without_growth > 10, "{unsafe_without_growth}");
}
