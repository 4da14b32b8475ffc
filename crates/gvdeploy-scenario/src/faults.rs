//! A `[[faults]]` table → [`Fault`]: its agent, start and kind, each kind with its own keys
//! only (a key another kind reads is refused, as a misspelt one is).

use super::keys::KeyLines;
use super::schema::{vec2, FaultToml, A2};
use crate::error::Refused as Result;
use gvdeploy::geometry::Vec2;
use gvdeploy::sim::{Fault, FaultKind, Scenario};
use std::path::Path;
use std::sync::Arc;
use toml::Spanned;

pub(crate) fn fault(
    k: usize,
    f: Spanned<FaultToml>,
    sc: &Scenario,
    base: Option<&Path>,
    keys: &mut KeyLines,
) -> Result<Fault> {
    let key = format!("faults[{}]", k + 1);
    let ft = keys.take(&key, f);
    let count = sc.agents.len();
    let agent = keys.take(&format!("{key}.agent"), ft.agent);
    if agent < 1 {
        let msg = format!("{agent} is not an agent; allowed: 1 to {count}");
        return Err(keys.err(&format!("{key}.agent"), msg));
    }
    let agent = usize::try_from(agent - 1).unwrap_or(usize::MAX);
    let r0 = sc
        .agents
        .get(agent)
        .map_or(Vec2::zeros(), |a| a.half_extent);
    let start = keys.take(&format!("{key}.start"), ft.start);
    let kind = keys.take(&format!("{key}.kind"), ft.kind);
    let mut take = |name: &str, v: Option<Spanned<A2>>| {
        v.map(|v| vec2(keys.take(&format!("{key}.{name}"), v)))
    };
    let (bias, rate) = (take("bias", ft.bias), take("rate", ft.rate));
    let (limit, noise) = (take("limit", ft.limit), take("half_extent", ft.half_extent));
    let given = [
        ("bias", bias.is_some()),
        ("rate", rate.is_some()),
        ("limit", limit.is_some()),
        ("half_extent", noise.is_some()),
        ("file", ft.file.is_some()),
        ("errors", ft.errors.is_some()),
    ];
    foreign_fault_keys(&key, &kind, &given, keys)?;
    let need = |name: &str, v: Option<Vec2>| {
        v.ok_or_else(|| keys.err(&key, format!("kind \"{kind}\" needs `{name}`")))
    };
    let kind = match kind.as_str() {
        "constant_bias" => FaultKind::ConstantBias(need("bias", bias)?),
        "drift" => FaultKind::Drift {
            rate: need("rate", rate)?,
            limit: limit.unwrap_or(r0),
        },
        "noise" => FaultKind::UniformNoise {
            half_extent: noise.unwrap_or(r0),
        },
        "trace" => {
            let rows = crate::trace_csv::from_toml(&key, ft.file, ft.errors, base, keys)?;
            FaultKind::Trace(Arc::new(rows))
        }
        "worst_case" => FaultKind::WorstCase,
        other => {
            let other = crate::text::printable(other);
            let msg = format!(
                "\"{other}\" is not a fault kind; allowed: \"constant_bias\", \"drift\", \"noise\", \"trace\", \"worst_case\""
            );
            return Err(keys.err(&format!("{key}.kind"), msg));
        }
    };
    let beyond_rectangle = ft
        .beyond_rectangle
        .is_some_and(|b| keys.take(&format!("{key}.beyond_rectangle"), b));
    Ok(Fault {
        agent,
        start,
        kind,
        beyond_rectangle,
    })
}

/// A key of a fault that its kind does not read (`rate` on a `constant_bias`) is refused, as a
/// misspelt one is, rather than dropped.
fn foreign_fault_keys(
    key: &str,
    kind: &str,
    given: &[(&str, bool)],
    keys: &KeyLines,
) -> Result<()> {
    let own: &[&str] = match kind {
        "constant_bias" => &["bias"],
        "drift" => &["rate", "limit"],
        "noise" => &["half_extent"],
        "trace" => &["file", "errors"],
        "worst_case" => &[],
        _ => return Ok(()),
    };
    let Some((name, _)) = given.iter().find(|(n, g)| *g && !own.contains(n)) else {
        return Ok(());
    };
    let allowed = match own {
        [] => "none".to_string(),
        _ => own
            .iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", "),
    };
    let msg = format!("kind \"{kind}\" does not use `{name}`; its keys: {allowed}");
    Err(keys.err(&format!("{key}.{name}"), msg))
}
