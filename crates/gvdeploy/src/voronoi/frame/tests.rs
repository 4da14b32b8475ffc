//! The boundary nodes: sorted, distinct, on the exact boundary, and each span between two of them
//! of one kind.

use super::*;

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

fn same_kind(a: Kind, b: Kind) -> bool {
    match (a, b) {
        (Kind::Straight, Kind::Straight) => true,
        (
            Kind::Parabola {
                focus_uw: f1,
                directrix_along_w: d1,
                e: e1,
            },
            Kind::Parabola {
                focus_uw: f2,
                directrix_along_w: d2,
                e: e2,
            },
        ) => f1 == f2 && d1 == d2 && e1 == e2,
        _ => false,
    }
}

#[test]
fn nodes_lie_on_the_boundary_and_split_it_into_pieces_of_one_kind() {
    let mut seed = 7u64;
    let mut checked = 0;
    for _ in 0..2000 {
        let mut r = || lcg(&mut seed);
        // zero extents on some axes, as users give them
        let ext = |v: f64| if v < 0.2 { 0.0 } else { v * 0.6 };
        let alpha = UncertainRect::new(
            Vec2::new(4.0 * r() - 2.0, 4.0 * r() - 2.0),
            Vec2::new(ext(r()), ext(r())),
        )
        .unwrap();
        let beta = UncertainRect::new(
            Vec2::new(4.0 * r() - 2.0, 4.0 * r() - 2.0),
            Vec2::new(ext(r()), ext(r())),
        )
        .unwrap();
        let Some(frame) = PairFrame::new(&alpha, &beta) else {
            assert!(alpha.intersects(&beta));
            continue;
        };
        let mut nodes = [0.0; MAX_NODES];
        let n = frame.nodes(&mut nodes);
        assert!(n >= 1);
        for k in 1..n {
            assert!(nodes[k] > nodes[k - 1], "{:?}", &nodes[..n]);
        }
        for &w in &nodes[..n] {
            let p = frame.point(w);
            let slack = alpha.gv_slack(&beta, p);
            assert!(
                slack.abs() <= 1e-9 * (1.0 + p.norm()),
                "slack {slack} at {p:?}"
            );
        }
        for k in 1..n {
            let (wa, wb) = (nodes[k - 1], nodes[k]);
            let mid = frame.kind(0.5 * (wa + wb));
            for t in [0.1, 0.3, 0.7, 0.9] {
                let w = wa + t * (wb - wa);
                assert!(
                    same_kind(mid, frame.kind(w)),
                    "span {wa}..{wb} changes kind at {w}"
                );
            }
        }
        checked += 1;
    }
    assert!(checked > 1000, "{checked} pairs checked");
}
