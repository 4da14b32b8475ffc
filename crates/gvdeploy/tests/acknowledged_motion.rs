//! The acknowledged-motion rule's growth (`Heard::at_step_braking`, `docs/protocol.md`): a
//! sender moves freely (inputs in its box, changes within its limit `δ`) up to a step, then
//! brakes as the agent does (the last input moved towards zero by `δ` in the `amax` norm, zero
//! at once without a limit). Against brute force — random and worst-case (bang-bang) input
//! sequences, with and without a limit — every true rectangle must lie in the grown one, the
//! growth must never exceed the free growth (`at_step`), and it must stop once the sender can be
//! at rest.

use gvdeploy::geometry::Vec2;
use gvdeploy::rng::SplitMix64;
use gvdeploy::voronoi::{Heard, UncertainRect};

/// The agent's brake (`SafeFallback::limited` towards zero), written again here.
fn brake(prev: Vec2, delta: Option<f64>) -> Vec2 {
    match delta {
        Some(d) if prev.amax() > d => prev * (1.0 - d / prev.amax()),
        _ => Vec2::zeros(),
    }
}

fn inside(inner: &UncertainRect, outer: &UncertainRect) -> bool {
    let lo = |r: &UncertainRect| r.center() - r.half_extent();
    let hi = |r: &UncertainRect| r.center() + r.half_extent();
    let tol = 1e-9;
    (lo(outer) - lo(inner)).max() <= tol && (hi(inner) - hi(outer)).max() <= tol
}

#[test]
fn braking_senders_stay_inside_their_grown_rectangles_and_the_growth_stops() {
    let mut rng = SplitMix64::new(2024);
    let (mut checked, mut saturated) = (0usize, 0usize);
    for case in 0..1500 {
        let sigma = Vec2::new(rng.range(0.3, 4.0), rng.range(0.3, 4.0));
        let delta = (case % 3 != 0).then(|| rng.range(0.05, 1.5));
        let ts = if case % 2 == 0 { 0.2 } else { 0.1 };
        let r0 = Vec2::new(rng.range(0.05, 0.4), rng.range(0.05, 0.4));
        let a = match delta {
            Some(_) => Vec2::new(rng.range(-sigma.x, sigma.x), rng.range(-sigma.y, sigma.y)),
            None => Vec2::zeros(), // unknown without a limit: zero with δ = 2σ covers it
        };
        let s = rng.next_u64() % 50;
        let free_until = s + rng.next_u64() % 5;
        let c0 = Vec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
        let rect = UncertainRect::new(c0, r0).unwrap();
        let heard = Heard {
            step: s,
            rect,
            speed: sigma,
            input: a,
            input_change: delta.unwrap_or(2.0 * sigma.amax()),
            leash: None,
        };
        let horizon = 40u64;
        for run in 0..24 {
            // the free inputs: random, or bang-bang towards a corner at the largest change
            let dir = Vec2::new(
                if run % 2 == 0 { 1.0 } else { -1.0 },
                if run % 4 < 2 { 1.0 } else { -1.0 },
            );
            let (mut x, mut v) = (c0, a);
            for k in s..=s + horizon {
                let r = UncertainRect::new(x, r0).unwrap();
                let grown = heard.at_step_braking(k, ts, free_until);
                assert!(
                    inside(&r, &grown),
                    "case {case} run {run} k {k}: {r:?} outside {grown:?}"
                );
                assert!(inside(&grown, &heard.at_step(k, ts)), "case {case} k {k}");
                checked += 1;
                // the input of period k
                v = if k <= free_until {
                    let within = 0.999_999;
                    let target = if run < 8 {
                        v + dir * delta.unwrap_or(2.0 * sigma.amax())
                    } else {
                        let d = delta.unwrap_or(2.0 * sigma.amax());
                        v + Vec2::new(rng.range(-d, d), rng.range(-d, d))
                    };
                    let lim = sigma * within;
                    Vec2::new(target.x.clamp(-lim.x, lim.x), target.y.clamp(-lim.y, lim.y))
                } else {
                    brake(v, delta.map(|d| d * 0.999_999))
                };
                x += v * ts;
            }
        }
        // at rest for good: the growth has stopped
        let late = heard.at_step_braking(s + horizon + 500, ts, free_until);
        let later = heard.at_step_braking(s + horizon + 900, ts, free_until);
        let rest_after = 5 + (2.0 * sigma.amax() / delta.unwrap_or(1e9)).ceil() as u64;
        if horizon > free_until - s + rest_after {
            assert_eq!(late, later, "case {case}: still growing after rest");
            saturated += 1;
        }
    }
    assert!(checked > 1_000_000, "{checked}");
    assert!(saturated > 1000, "{saturated}");
}

#[test]
fn the_growth_equals_the_free_growth_until_the_braking_starts() {
    let rect = UncertainRect::new(Vec2::new(1.0, -2.0), Vec2::new(0.2, 0.2)).unwrap();
    let heard = Heard {
        step: 10,
        rect,
        speed: Vec2::new(3.0, 3.0),
        input: Vec2::new(0.5, -0.25),
        input_change: 0.5,
        leash: None,
    };
    for k in 0..=13 {
        assert_eq!(
            heard.at_step_braking(k, 0.2, 12),
            heard.at_step(k, 0.2),
            "{k}"
        );
    }
    // braking from at most 2 m/s (0.5 + 3 × 0.5) by 0.5 per period: at rest after 4 periods
    assert_ne!(heard.at_step_braking(14, 0.2, 12), heard.at_step(14, 0.2));
    let rest = heard.at_step_braking(30, 0.2, 12);
    assert_eq!(heard.at_step_braking(300, 0.2, 12), rest);
    // and a sender without a limit stops at once
    let free = Heard::without_change_limit(10, rect, Vec2::new(3.0, 3.0));
    assert_eq!(
        free.at_step_braking(14, 0.2, 12),
        free.at_step_braking(13, 0.2, 12)
    );
}
