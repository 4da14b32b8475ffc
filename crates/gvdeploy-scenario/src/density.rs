//! `[density]`: the importance density a run reports its coverage cost for, and the centroid
//! objective weighs by — `kind = "uniform"` or `"gaussians"` with a `floor` and
//! `[[density.gaussians]]` tables (`mean`, `sigma` or a 2 × 2 `covariance`, `weight`,
//! `velocity`), each refusal naming its key and line.

use crate::error::Refused as Result;
use crate::keys::KeyLines;
use crate::schema::{vec2, DensityToml, GaussianToml};
use gvdeploy::agent::Objective;
use gvdeploy::density::{Density, DensityError, Gaussian};
use gvdeploy::geometry::Vec2;
use gvdeploy::sim::Scenario;
use nalgebra::Matrix2;
use std::sync::Arc;
use toml::Spanned;

/// The density of a `[density]` table, checked.
pub(crate) fn density(d: DensityToml, keys: &mut KeyLines) -> Result<Density> {
    let kind = match d.kind {
        Some(k) => keys.take("density.kind", k),
        None => "uniform".into(),
    };
    match kind.as_str() {
        "uniform" => {
            let extra = [
                ("floor", d.floor.is_some()),
                ("gaussians", d.gaussians.is_some()),
            ];
            if let Some((key, _)) = extra.iter().find(|(_, set)| *set) {
                let msg = "is only for kind = \"gaussians\"";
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
            let msg = format!("\"{other}\" is not a density; allowed: \"uniform\", \"gaussians\"");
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

/// The library's refusal of a density, at its key.
fn refusal(e: &DensityError, keys: &KeyLines) -> crate::error::Refusal {
    let feature = |i: usize, leaf: &str| format!("density.gaussians[{}].{leaf}", i + 1);
    let key = match e {
        DensityError::Floor(_) | DensityError::Zero => "density.floor".to_string(),
        DensityError::Weight { index, .. } => feature(*index, "weight"),
        DensityError::Covariance { index } => feature(*index, "covariance"),
        DensityError::NotFinite { index } => feature(*index, "mean"),
    };
    keys.err(&key, e)
}

/// The centroid objective weighs by the scenario's density (uniform when it declares none).
pub(crate) fn weigh_objective(sc: &mut Scenario) {
    if let Objective::Centroid(d) = &mut sc.controller.agent.objective {
        *d = Arc::new(sc.density.clone().unwrap_or_default());
    }
}
