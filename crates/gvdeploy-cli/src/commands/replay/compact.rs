//! The compact record of a large fleet in the page: every agent's real position at every step,
//! from `positions.csv` (which a run writes for the whole fleet, while `steps.jsonl` holds only
//! the detail agents), as little-endian `f32` pairs in base64 — 8 bytes an agent a step, which
//! a browser decodes much faster than a JSON array of the same numbers, and a third of its size.

use anyhow::{bail, Context, Result};
use base64::Engine;
use gvdeploy_scenario::positions::PositionRow;
use std::path::Path;

/// The real positions `[step][agent][x, y]` (NaN where an agent has no row), base64.
pub fn positions(path: &Path, steps: usize, n: usize) -> Result<String> {
    let text = std::fs::read_to_string(path).with_context(|| {
        format!(
            "cannot read {} (a fleet recorded in part needs the positions the run writes; set output.positions = true)",
            path.display()
        )
    })?;
    let mut xy = vec![f32::NAN; steps * n * 2];
    let (mut step, mut last_t) = (0usize, None);
    for (k, line) in text.lines().enumerate().skip(1) {
        let at = |what: &str| format!("{} line {}: {what}", path.display(), k + 1);
        let row = PositionRow::parse(line).map_err(|e| anyhow::anyhow!(at(&e.what)))?;
        if last_t.is_some_and(|l| l != row.t) {
            step += 1;
        }
        last_t = Some(row.t);
        let Some(i) = row.agent.checked_sub(1).filter(|&i| i < n) else {
            bail!(at(&format!(
                "agent {} is not in the fleet of {n}",
                row.agent
            )));
        };
        if step >= steps {
            bail!(at(&format!("more steps than steps.jsonl's {steps}")));
        }
        xy[(step * n + i) * 2] = row.real.x as f32;
        xy[(step * n + i) * 2 + 1] = row.real.y as f32;
    }
    let bytes: Vec<u8> = xy.iter().flat_map(|v| v.to_le_bytes()).collect();
    Ok(base64::engine::general_purpose::STANDARD.encode(bytes))
}
