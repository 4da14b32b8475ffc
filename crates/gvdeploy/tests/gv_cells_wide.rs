//! Guaranteed cells on the inputs that hid the chord-tolerance bug: zero extent on either axis,
//! nearly collinear and nearly coincident pairs, far pairs, thin and rotated workspaces. Checked
//! against the exact inequality (6) with (9)–(10), not against the code's own boundary:
//! every cell lies in the exact cell, finer chords never shrink a cell (containment, not only
//! area), and a cell with a chord tolerance `t` keeps its agent's own centre whenever that centre
//! is deeper than `2 t` inside every exact `H_αβ`.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::voronoi::{guaranteed_cells, CellApproximation, UncertainRect};

/// A random workspace: a rectangle of width 1–30 m and aspect 1 to 1/100, rotated half the time.
fn workspace(rng: &mut SplitMix64) -> ConvexPolygon {
    let w = rng.range(1.0, 30.0);
    let aspect = [1.0, 0.3, 0.05, 0.01][(rng.next_u64() % 4) as usize];
    let h = (w * aspect).max(0.5);
    let theta = if rng.uniform() < 0.5 {
        0.0
    } else {
        rng.range(0.0, std::f64::consts::PI)
    };
    let (s, c) = theta.sin_cos();
    let corners = [(-w, -h), (w, -h), (w, h), (-w, h)]
        .map(|(x, y)| Vec2::new(0.5 * (c * x - s * y), 0.5 * (s * x + c * y)));
    ConvexPolygon::from_boundary(&corners).unwrap()
}

fn extent(rng: &mut SplitMix64) -> f64 {
    if rng.uniform() < 1.0 / 3.0 {
        0.0
    } else {
        rng.range(0.0, 0.3)
    }
}

/// A point of `w`, drawn in its box.
fn inside(rng: &mut SplitMix64, w: &ConvexPolygon) -> Vec2 {
    let (lo, hi) = w.bounding_box().unwrap();
    loop {
        let p = Vec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y));
        if w.margin(p) > 0.0 {
            return p;
        }
    }
}

/// 2–8 agents: some on the line of an earlier one (to 1e-5), some right beside one.
fn fleet(rng: &mut SplitMix64, w: &ConvexPolygon) -> Vec<UncertainRect> {
    let n = 2 + (rng.next_u64() % 7) as usize;
    let mut agents: Vec<UncertainRect> = Vec::new();
    while agents.len() < n {
        let half = Vec2::new(extent(rng), extent(rng));
        let mut c = inside(rng, w);
        if let Some(other) =
            (!agents.is_empty()).then(|| agents[(rng.next_u64() as usize) % agents.len()])
        {
            let o = other.center();
            let roll = rng.uniform();
            if roll < 0.3 {
                // nearly collinear along x or y
                let jitter = rng.range(-1e-5, 1e-5);
                if rng.uniform() < 0.5 {
                    c.y = o.y + jitter;
                } else {
                    c.x = o.x + jitter;
                }
            } else if roll < 0.45 {
                // nearly touching along x
                let gap = other.half_extent().x + half.x + rng.range(1e-6, 1e-2);
                c = Vec2::new(o.x + gap, o.y + rng.range(-0.05, 0.05));
            }
        }
        if w.margin(c) > 0.0 {
            agents.push(UncertainRect::new(c, half).unwrap());
        }
    }
    agents
}

/// The smallest exact slack of `p` in agent `i`'s `H_iβ` over every other `β`.
fn exact_slack(agents: &[UncertainRect], i: usize, p: Vec2) -> f64 {
    (0..agents.len())
        .filter(|&j| j != i)
        .map(|j| agents[i].gv_slack(&agents[j], p))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn wide_random_fleets_keep_every_cell_property() {
    let mut rng = SplitMix64::new(1010);
    let (mut centres_checked, mut fleets) = (0, 0);
    for case in 0..3000 {
        let w = workspace(&mut rng);
        let agents = fleet(&mut rng, &w);
        let paper = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
        for tol in [1e-2, 1e-4] {
            let fine = guaranteed_cells(&w, &agents, CellApproximation::Tolerance(tol));
            for i in 0..agents.len() {
                // inside W and inside the exact cell
                for cells in [&paper, &fine] {
                    for &p in cells[i].vertices() {
                        assert!(w.margin(p) >= -1e-9, "case {case}: vertex {p:?} outside W");
                        let slack = exact_slack(&agents, i, p);
                        assert!(
                            slack >= -1e-9 * (1.0 + p.norm()),
                            "case {case}: agent {i}: vertex {p:?} outside the exact cell ({slack})"
                        );
                    }
                }
                // finer chords never shrink the cell
                for &p in paper[i].vertices() {
                    assert!(
                        fine[i].margin(p) >= -1e-9 * (1.0 + p.norm()),
                        "case {case}: agent {i}: tolerance {tol} cell misses {p:?} of the paper's"
                    );
                }
                // the own centre is kept when it is deeper than 2 tol in every H
                let c = agents[i].center();
                if exact_slack(&agents, i, c) > 2.0 * tol + 1e-9 && w.margin(c) > 2.0 * tol {
                    centres_checked += 1;
                    assert!(
                        fine[i].contains(c),
                        "case {case}: agent {i}: tolerance {tol} cell {:?} lost its centre {c:?}",
                        fine[i].vertices()
                    );
                }
            }
        }
        fleets += 1;
    }
    assert!(
        centres_checked > 5000,
        "{centres_checked} centres checked in {fleets} fleets"
    );
}

/// The case that was reported: agents 1 and 3 nearly on one horizontal line 9.8 m apart, zero
/// vertical extents; with a tolerance, agent 1's cell was the strip `x <= 1.333`.
#[test]
fn nearly_collinear_far_pair_keeps_its_cell_with_a_tolerance() {
    let w = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::new(14.7587, 6.2017)).unwrap();
    let rect = |x, y| UncertainRect::new(Vec2::new(x, y), Vec2::new(0.0715, 0.0)).unwrap();
    let agents = [
        rect(2.4672441064646455, 2.467244106484298),
        rect(7.379367030878056, 3.7344632261864112),
        rect(12.291470684615224, 2.4672293153847757),
    ];
    let paper = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
    for tol in [1e-2, 1e-3, 1e-6] {
        let fine = guaranteed_cells(&w, &agents, CellApproximation::Tolerance(tol));
        assert!(fine[0].contains(agents[0].center()), "tolerance {tol}");
        let reach = fine[0].vertices().iter().map(|v| v.x).fold(0.0, f64::max);
        assert!(reach > 5.6, "tolerance {tol}: the cell reaches x = {reach}");
        for (f, p) in fine.iter().zip(&paper) {
            assert!(f.area() >= p.area() - 1e-9);
        }
    }
}
