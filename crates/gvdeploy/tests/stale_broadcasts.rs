//! Broadcasts heard late or lost: fleets whose nominals move with random admissible inputs, each
//! agent hearing each neighbour's last broadcast from a random earlier (or, out of order, later)
//! step, with or without a limit on the change of their inputs. The grown rectangles must contain the true ones; every cell built from an agent's stale
//! view must lie inside its exact cell (6) against the *true* rectangles (brute force), so the
//! cells of the fleet stay pairwise disjoint — checked directly too.

use gvdeploy::design::TubeDesign;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::voronoi::{guaranteed_cell, CellApproximation, Heard, UncertainRect};

#[test]
fn cells_from_stale_broadcasts_stay_inside_the_exact_cells_of_the_true_positions() {
    let design = TubeDesign::paper().unwrap();
    let (ts, r0) = (design.params().settings.ts, design.params().half_extent);
    let speed = design.nominal_speed_bound();
    assert!((speed - Vec2::new(3.0, 3.0)).amax() < 1e-3, "{speed:?}"); // U ⊖ K S = ±3 m/s
    let mut rng = SplitMix64::new(12);
    let (mut cells_checked, mut stale_used, mut nonempty) = (0, 0, 0);
    for case in 0..40 {
        let n = 2 + (case % 7) * 3;
        let cols = (n as f64).sqrt().ceil() as usize;
        let pitch = 6.0;
        let side = cols as f64 * pitch;
        let w = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::repeat(side)).unwrap();
        // nominal trajectories over 12 steps, inputs in U ⊖ K S: uniform (no change limit) or
        // a random walk whose change per period is at most a limit δ
        let steps = 12;
        let delta = if case % 3 == 0 {
            None
        } else {
            Some(rng.range(0.05, 1.5))
        };
        let mut traj: Vec<Vec<Vec2>> = Vec::new();
        let mut inputs: Vec<Vec<Vec2>> = Vec::new();
        for j in 0..n {
            let c = Vec2::new((j % cols) as f64 + 0.5, (j / cols) as f64 + 0.5) * pitch;
            let mut t = vec![c + Vec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0))];
            let mut v = Vec2::zeros();
            let mut vs = Vec::new();
            for _ in 0..steps {
                let within = 0.999_999;
                v = match delta {
                    None => Vec2::new(rng.range(-speed.x, speed.x), rng.range(-speed.y, speed.y)),
                    Some(d) => {
                        let dv = Vec2::new(rng.range(-d, d), rng.range(-d, d)) * within;
                        let lim = speed * within;
                        let w = v + dv;
                        Vec2::new(w.x.clamp(-lim.x, lim.x), w.y.clamp(-lim.y, lim.y))
                    }
                };
                vs.push(v);
                let last = *t.last().unwrap();
                t.push(last + v * (ts * within));
            }
            traj.push(t);
            inputs.push(vs);
        }
        let k = steps as u64 - 3;
        let truth: Vec<UncertainRect> = (0..n)
            .map(|j| UncertainRect::new(traj[j][k as usize], r0).unwrap())
            .collect();
        let mut cells = Vec::with_capacity(n);
        for i in 0..n {
            // agent i's view: each other's broadcast from up to 2 steps before, or 1 after
            let view: Vec<UncertainRect> = (0..n)
                .filter(|&j| j != i)
                .map(|j| {
                    let s = (k as i64 + (rng.next_u64() % 4) as i64 - 2).max(0) as u64;
                    stale_used += usize::from(s != k);
                    let rect = UncertainRect::new(traj[j][s as usize], r0).unwrap();
                    let heard = match delta {
                        None => Heard::without_change_limit(s, rect, speed),
                        Some(d) => Heard {
                            step: s,
                            rect,
                            speed,
                            input: s
                                .checked_sub(1)
                                .map_or(Vec2::zeros(), |p| inputs[j][p as usize]),
                            input_change: d,
                            leash: None,
                        },
                    };
                    let grown = heard.at_step(k, ts);
                    // the true rectangle at k lies inside the grown one
                    let (g, t) = (grown, truth[j]);
                    let d = (t.center() - g.center()).abs() + t.half_extent();
                    assert!(d.x <= g.half_extent().x + 1e-9 && d.y <= g.half_extent().y + 1e-9);
                    grown
                })
                .collect();
            let approximation = if case % 2 == 0 {
                CellApproximation::Tolerance(1e-3)
            } else {
                CellApproximation::PaperChords
            };
            let cell = guaranteed_cell(&w, &truth[i], &view, approximation);
            for &p in cell.vertices() {
                for (j, r) in truth.iter().enumerate() {
                    if j != i {
                        assert!(truth[i].gv_slack(r, p) >= -1e-9, "case {case}: agent {i}");
                    }
                }
            }
            nonempty += usize::from(!cell.is_empty());
            cells_checked += 1;
            cells.push(cell);
        }
        for i in 0..n {
            for j in i + 1..n {
                if cells[i].is_empty() || cells[j].is_empty() {
                    continue;
                }
                let mut both = cells[i].clone();
                for h in cells[j].halfplanes() {
                    both = both.clip(&h);
                }
                assert!(
                    both.area() <= 1e-9,
                    "case {case}: cells {i} and {j} overlap"
                );
            }
        }
    }
    println!("{cells_checked} cells ({nonempty} not empty), {stale_used} stale broadcasts used");
    assert!(stale_used > 500 && nonempty > cells_checked / 2);
}

#[test]
fn a_held_sender_keeps_its_last_tube_grown_by_the_motion_before_the_hold() {
    let r = UncertainRect::new(Vec2::new(1.0, 2.0), Vec2::new(0.2, 0.1)).unwrap();
    let heard = Heard::without_change_limit(7, r, Vec2::new(3.0, 2.0));
    let held = heard.held(Vec2::new(0.6, 0.5), 2, 0.2);
    assert_eq!(held.center(), r.center());
    let expected = Vec2::new(0.2 + 0.6 + 1.2, 0.1 + 0.5 + 0.8);
    assert!((held.half_extent() - expected).amax() < 1e-5);
    assert_eq!(heard.at_step(7, 0.2), r);
    assert!((heard.at_step(9, 0.2).half_extent() - Vec2::new(1.4, 0.9)).amax() < 1e-5);
    assert_eq!(heard.at_step(5, 0.2), heard.at_step(9, 0.2));
    // with a change limit: a sender at rest grows by Ts δ, then Ts 2δ, per axis
    let slow = Heard {
        input: Vec2::zeros(),
        input_change: 0.5,
        leash: None,
        ..heard
    };
    let one = slow.at_step(8, 0.2);
    assert_eq!(one.center(), r.center());
    assert!((one.half_extent() - Vec2::new(0.3, 0.2)).amax() < 1e-6);
    let two = slow.at_step(9, 0.2);
    assert!((two.half_extent() - Vec2::new(0.5, 0.4)).amax() < 1e-6);
    // a moving sender is predicted along its input: the centre moves, the growth stays Ts δ
    let moving = Heard {
        input: Vec2::new(1.0, 0.0),
        ..slow
    };
    let m = moving.at_step(8, 0.2);
    assert!((m.center() - Vec2::new(1.2, 2.0)).amax() < 1e-6);
    assert!((m.half_extent() - one.half_extent()).amax() < 1e-9);
    // and backwards: step 6 from step 7's broadcast (v̄(6) counted within δ of the input)
    let back = moving.at_step(6, 0.2);
    assert!((back.center() - Vec2::new(0.8, 2.0)).amax() < 1e-6);
    assert!((back.half_extent() - one.half_extent()).amax() < 1e-6);
}
