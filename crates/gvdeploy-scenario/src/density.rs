//! `[density]`: the importance density a run reports its coverage cost for, and the centroid
//! objective weighs by — `kind = "uniform"` or `"gaussians"` with a `floor` and
//! `[[density.gaussians]]` tables (`mean`, `sigma` or a 2 × 2 `covariance`, `weight`,
//! `velocity`), or `"grid"`: a raster over `extent` from a CSV `file` or inline `values`; each
//! refusal naming its key and line.

use crate::error::Refused as Result;
use crate::keys::KeyLines;
use crate::schema::{vec2, DensityToml, GaussianToml};
use gvdeploy::agent::Objective;
use gvdeploy::density::{Density, DensityError, Gaussian, Raster, RasterError};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::sim::Scenario;
use nalgebra::Matrix2;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::Spanned;

/// The density of a `[density]` table, checked (a grid's file relative to `base`, its extent
/// covering `workspace`).
pub(crate) fn density(
    d: DensityToml,
    (base, workspace): (Option<&Path>, &ConvexPolygon),
    keys: &mut KeyLines,
) -> Result<Density> {
    let kind = match d.kind.clone() {
        Some(k) => keys.take("density.kind", k),
        None => "uniform".into(),
    };
    match kind.as_str() {
        "grid" => grid(d, base, workspace, keys),
        "uniform" => {
            let extra = [
                ("floor", d.floor.is_some()),
                ("gaussians", d.gaussians.is_some()),
                ("file", d.file.is_some()),
                ("values", d.values.is_some()),
                ("extent", d.extent.is_some()),
            ];
            if let Some((key, _)) = extra.iter().find(|(_, set)| *set) {
                let msg = "is not for kind = \"uniform\"";
                return Err(keys.err(&format!("density.{key}"), msg));
            }
            Ok(Density::Uniform)
        }
        "gaussians" => {
            let floor = d.floor.map_or(0.0, |f| keys.take("density.floor", f));
            let features = (d.gaussians.unwrap_or_default().into_iter().enumerate())
                .map(|(k, g)| gaussian(k, g, keys))
                .collect::<Result<Vec<_>>>()?;
            let out = Density::Gaussians { floor, features };
            out.validate().map_err(|e| refusal(&e, keys))?;
            Ok(out)
        }
        other => {
            let other = crate::text::printable(other);
            let msg = format!(
                "\"{other}\" is not a density; allowed: \"uniform\", \"gaussians\", \"grid\""
            );
            Err(keys.err("density.kind", msg))
        }
    }
}

fn gaussian(k: usize, g: Spanned<GaussianToml>, keys: &mut KeyLines) -> Result<Gaussian> {
    let key = format!("density.gaussians[{}]", k + 1);
    let g = keys.take(&key, g);
    let mean = vec2(keys.take(&format!("{key}.mean"), g.mean));
    let covariance = match (g.sigma, g.covariance) {
        (Some(_), Some(_)) => {
            return Err(keys.err(
                &format!("{key}.covariance"),
                "give sigma or covariance, not both",
            ))
        }
        (Some(s), None) => {
            let s = vec2(keys.take(&format!("{key}.sigma"), s));
            if !(s.x > 0.0 && s.y > 0.0 && s.x.is_finite() && s.y.is_finite()) {
                let msg = format!(
                    "[{}, {}] is out of range; allowed: both > 0, finite",
                    s.x, s.y
                );
                return Err(keys.err(&format!("{key}.sigma"), msg));
            }
            Matrix2::new(s.x * s.x, 0.0, 0.0, s.y * s.y)
        }
        (None, Some(c)) => {
            let c = keys.take(&format!("{key}.covariance"), c).0;
            Matrix2::new(c[0].0[0], c[0].0[1], c[1].0[0], c[1].0[1])
        }
        (None, None) => {
            return Err(keys.err(
                &key,
                "a gaussian needs sigma = [sx, sy] or a 2 × 2 covariance",
            ))
        }
    };
    let weight = g
        .weight
        .map_or(1.0, |w| keys.take(&format!("{key}.weight"), w));
    let velocity = g.velocity.map_or(Vec2::zeros(), |v| {
        vec2(keys.take(&format!("{key}.velocity"), v))
    });
    Ok(Gaussian {
        mean,
        covariance,
        weight,
        velocity,
    })
}

/// `kind = "grid"`: `extent` and the values, from `file` (a CSV of numbers, the northmost row
/// first, each row from the west) or inline `values` (the same rows).
fn grid(
    d: DensityToml,
    base: Option<&Path>,
    w: &ConvexPolygon,
    keys: &mut KeyLines,
) -> Result<Density> {
    let Some(e) = d.extent else {
        let msg = "kind = \"grid\" needs extent = [[xmin, ymin], [xmax, ymax]]";
        return Err(keys.err("density", msg));
    };
    let e = keys.take("density.extent", e).0;
    let (lo, hi) = (
        Vec2::new(e[0].0[0], e[0].0[1]),
        Vec2::new(e[1].0[0], e[1].0[1]),
    );
    let (rows, key) = match (d.file, d.values) {
        (Some(f), None) => {
            let name = keys.take("density.file", f);
            let path = base.map_or_else(|| PathBuf::from(&name), |b| b.join(&name));
            let text = crate::read_text(&path).map_err(|e| keys.err("density.file", e))?;
            let at = |e: String| keys.err("density.file", format!("{}:{e}", path.display()));
            (csv_rows(&text).map_err(at)?, "density.file")
        }
        (None, Some(v)) => (keys.take("density.values", v), "density.values"),
        _ => {
            let msg = "kind = \"grid\" takes one of file (a CSV) and values";
            return Err(keys.err("density", msg));
        }
    };
    let cols = rows.first().map_or(0, Vec::len);
    if let Some(r) = rows.iter().position(|r| r.len() != cols) {
        let msg = format!(
            "row {} has {} values, the first {cols}",
            r + 1,
            rows[r].len()
        );
        return Err(keys.err(key, msg));
    }
    // the file lists the north first; the raster stores the south first
    let values: Vec<f64> = rows.iter().rev().flatten().copied().collect();
    let raster = Raster {
        lo,
        hi,
        cols,
        rows: rows.len(),
        values,
    };
    if let Err(e) = raster.validate() {
        let at = if e == RasterError::Extent {
            "density.extent"
        } else {
            key
        };
        return Err(keys.err(at, e));
    }
    let outside = |v: &&Vec2| v.x < lo.x || v.y < lo.y || v.x > hi.x || v.y > hi.y;
    if let Some(v) = w.vertices().iter().find(outside) {
        let msg = format!(
            "the grid does not cover the workspace: its vertex [{}, {}] is outside",
            v.x, v.y
        );
        return Err(keys.err("density.extent", msg));
    }
    Ok(Density::Grid(raster))
}

/// A CSV of numbers, blank lines skipped; an error names the line.
fn csv_rows(text: &str) -> std::result::Result<Vec<Vec<f64>>, String> {
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let row: Option<Vec<f64>> = line.split(',').map(|c| c.trim().parse().ok()).collect();
        let Some(row) = row else {
            let got = crate::text::printable(line.trim());
            return Err(format!(
                "{}: expected numbers separated by commas, got `{got}`",
                i + 1
            ));
        };
        rows.push(row);
    }
    Ok(rows)
}

/// The library's refusal of a density, at its key.
fn refusal(e: &DensityError, keys: &KeyLines) -> crate::error::Refusal {
    let feature = |i: usize, leaf: &str| format!("density.gaussians[{}].{leaf}", i + 1);
    let key = match e {
        DensityError::Floor(_) | DensityError::Zero => "density.floor".to_string(),
        DensityError::Weight { index, .. } => feature(*index, "weight"),
        DensityError::Covariance { index } => feature(*index, "covariance"),
        DensityError::NotFinite { index } => feature(*index, "mean"),
        DensityError::Raster(RasterError::Extent) => "density.extent".into(),
        DensityError::Raster(_) => "density.values".into(),
    };
    keys.err(&key, e)
}

/// The centroid objective weighs by the scenario's density (uniform when it declares none).
pub(crate) fn weigh_objective(sc: &mut Scenario) {
    if let Objective::Centroid(d) = &mut sc.controller.agent.objective {
        *d = Arc::new(sc.density.clone().unwrap_or_default());
    }
}
