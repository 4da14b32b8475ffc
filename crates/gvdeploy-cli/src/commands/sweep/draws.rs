//! What a sweep draws for each run beyond its seed (`[sweep]`), and how a row says so.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{FaultKind, Scenario};
use gvdeploy_scenario::ScenarioFile;

/// The scenario of run `seed`: the file's, reseeded, its faults redrawn per `[sweep]`.
pub(super) fn draw(file: &ScenarioFile, seed: u64) -> Scenario {
    let mut sc = file.scenario.clone();
    sc.seed = seed;
    let mut rng = SplitMix64::new(seed ^ 0x5EE9_0000_0000_0000);
    if let Some(j) = file.sweep.workspace_jitter {
        let moved: Vec<Vec2> = sc
            .workspace
            .vertices()
            .iter()
            .map(|v| v + Vec2::new(rng.range(-j, j), rng.range(-j, j)))
            .collect();
        // a hull that lost its interior is refused by validate, as that run's reason
        if let Ok(w) = ConvexPolygon::from_points(&moved) {
            sc.workspace = w;
        }
    }
    let agents = sc.agents.clone();
    for f in &mut sc.faults {
        if let Some((lo, hi)) = file.sweep.fault_start {
            f.start = rng.range(lo, hi);
        }
        let (Some((lo, hi)), Some(a)) = (file.sweep.fault_magnitude, agents.get(f.agent)) else {
            continue;
        };
        let r0 = a.half_extent * rng.range(lo, hi);
        f.kind = match f.kind.clone() {
            FaultKind::ConstantBias(_) => {
                let sign = |rng: &mut SplitMix64| if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
                FaultKind::ConstantBias(
                    r0.component_mul(&Vec2::new(sign(&mut rng), sign(&mut rng))),
                )
            }
            FaultKind::Drift { rate, .. } => FaultKind::Drift { rate, limit: r0 },
            FaultKind::UniformNoise { .. } => FaultKind::UniformNoise { half_extent: r0 },
            // a recorded trace is replayed as it is; a worst case always spans its rectangle
            other => other,
        };
    }
    sc
}

/// What `draw` changed, as `key=value;…` with the file's keys (faults from 1).
pub(super) fn describe_draws(file: &ScenarioFile, sc: &Scenario) -> String {
    let mut out = Vec::new();
    if file.sweep.fault_start.is_some() || file.sweep.fault_magnitude.is_some() {
        for (k, f) in sc.faults.iter().enumerate() {
            let key = format!("faults[{}]", k + 1);
            if file.sweep.fault_start.is_some() {
                out.push(format!("{key}.start={}", f.start));
            }
            let drawn = match &f.kind {
                FaultKind::ConstantBias(b) => Some(("bias", *b)),
                FaultKind::Drift { limit, .. } => Some(("limit", *limit)),
                FaultKind::UniformNoise { half_extent } => Some(("half_extent", *half_extent)),
                _ => None,
            };
            if let (Some((name, v)), true) = (drawn, file.sweep.fault_magnitude.is_some()) {
                out.push(format!("{key}.{name}=[{}, {}]", v.x, v.y));
            }
        }
    }
    if file.sweep.workspace_jitter.is_some() {
        let v: Vec<String> = (sc.workspace.vertices().iter())
            .map(|p| format!("[{}, {}]", p.x, p.y))
            .collect();
        out.push(format!("workspace.vertices=[{}]", v.join(", ")));
    }
    out.join(";")
}
