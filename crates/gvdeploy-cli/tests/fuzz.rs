//! A fuzzing harness on stable Rust (cargo-fuzz needs a nightly toolchain): seeded, structure-aware mutation of the examples — values swapped for edge cases
//! of every type, keys deleted, duplicated and invented, known keys set to random values, and
//! byte-level damage to the text — fed to the scenario parser and `Scenario::plan`, and to the
//! cells command's JSON path. Every input must be answered (accepted or refused with an error),
//! never by a panic, and within a time limit (5 s in the documented campaign).
//!
//! CI runs `GVDEPLOY_FUZZ_CASES` inputs (default 10,000) per target; the documented campaign:
//! `GVDEPLOY_FUZZ_CASES=1000000 GVDEPLOY_FUZZ_LIMIT_S=5 cargo test --release -p gvdeploy-cli
//! fuzz -- --nocapture`.

use gvdeploy::rng::SplitMix64;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};
use toml::Value;

const EXAMPLES: [&str; 4] = [
    include_str!("../../../examples/paper.toml"),
    include_str!("../../../examples/hexagon8.toml"),
    include_str!("../../../examples/fleet20.toml"),
    include_str!("../../../examples/corridor.toml"),
];

const FIG1: &str = include_str!("../../../examples/fig1.json");

/// Most time one input may take: 5 s in the documented campaign (`GVDEPLOY_FUZZ_LIMIT_S=5`);
/// 10 s by default, so that a busy CI machine (the two campaigns run side by side on two cores)
/// does not fail on an input that takes 3.5 s alone.
fn limit() -> Duration {
    let secs = std::env::var("GVDEPLOY_FUZZ_LIMIT_S")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10.0);
    Duration::from_secs_f64(secs)
}

fn cases() -> usize {
    std::env::var("GVDEPLOY_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
}

fn pick<'a, T>(rng: &mut SplitMix64, items: &'a [T]) -> &'a T {
    &items[(rng.next_u64() % items.len() as u64) as usize]
}

/// A value of any TOML type, biased to the edges.
fn edge_value(rng: &mut SplitMix64, depth: usize) -> Value {
    let floats = [
        0.0,
        -0.0,
        1e-300,
        -1.5,
        0.5,
        1.0,
        1e300,
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
        1e-12,
        0.57,
        0.2,
        5.0,
        -5.0,
        0.999_999,
        1e6,
    ];
    let ints = [
        0,
        1,
        -1,
        2,
        7,
        50,
        51,
        1000,
        1001,
        i64::MAX,
        i64::MIN,
        -3,
        100_000,
    ];
    let strings = [
        "",
        "x",
        "quadrotor",
        "integrator",
        "noise",
        "drift",
        "constant_bias",
        "clarabel",
        "active-set",
        "\u{7}\u{1b}[31m",
        "a\nb",
        "é",
    ];
    match rng.next_u64() % if depth > 2 { 4 } else { 7 } {
        0 => Value::Float(*pick(rng, &floats)),
        1 => Value::Integer(*pick(rng, &ints)),
        2 => Value::String(pick(rng, &strings).to_string()),
        3 => Value::Boolean(rng.uniform() < 0.5),
        4 => {
            let n = (rng.next_u64() % 4) as usize;
            Value::Array((0..n).map(|_| edge_value(rng, depth + 1)).collect())
        }
        5 => {
            // a plausible point list: the shape most fields take
            let n = (rng.next_u64() % 6) as usize;
            let point = |rng: &mut SplitMix64| {
                Value::Array(vec![
                    Value::Float(rng.range(-8.0, 8.0)),
                    Value::Float(rng.range(-8.0, 8.0)),
                ])
            };
            Value::Array((0..n).map(|_| point(rng)).collect())
        }
        _ => {
            let mut t = toml::Table::new();
            t.insert("x".into(), edge_value(rng, depth + 1));
            Value::Table(t)
        }
    }
}

/// A value in the range a user would write for `key`, so that mutants reach the designs and
/// the start search, not only the range checks.
fn plausible(rng: &mut SplitMix64, key: &str) -> Value {
    let pair = |rng: &mut SplitMix64, lo: f64, hi: f64| {
        Value::Array(vec![
            Value::Float(rng.range(lo, hi)),
            Value::Float(rng.range(lo, hi)),
        ])
    };
    match key {
        "duration" => Value::Float(rng.range(0.2, 3.0)),
        "seed" => Value::Integer((rng.next_u64() % 1000) as i64),
        "count" => Value::Integer(1 + (rng.next_u64() % 12) as i64),
        "half_extent" => pair(rng, 0.0, 0.3),
        "Ts" => Value::Float(rng.range(0.05, 0.5)),
        "horizon" => Value::Integer(1 + (rng.next_u64() % 10) as i64),
        "terminal_lambda" | "gain_lambda" => Value::Float(rng.range(0.05, 0.99)),
        "v_max" => pair(rng, 0.5, 6.0),
        "objective_rate" => Value::Float(rng.range(0.0, 1.0)),
        "input_change" => Value::Float(rng.range(0.0, 3.0)),
        "gain_rho" => Value::Float(rng.range(0.5, 1.5)),
        "chord_tolerance" => Value::Float(rng.range(1e-4, 0.1)),
        "kind" => Value::String(pick(rng, &["integrator", "quadrotor"]).to_string()),
        _ => edge_value(rng, 0),
    }
}

/// Keys of the format, by section, to set to random values.
const KNOWN: &[(&str, &str)] = &[
    ("", "duration"),
    ("", "seed"),
    ("workspace", "vertices"),
    ("fleet", "count"),
    ("fleet", "half_extent"),
    ("controller", "Ts"),
    ("controller", "horizon"),
    ("controller", "Q"),
    ("controller", "R"),
    ("controller", "L"),
    ("controller", "terminal_lambda"),
    ("controller", "v_max"),
    ("controller", "objective_rate"),
    ("controller", "input_change"),
    ("controller", "gain_lambda"),
    ("controller", "gain_rho"),
    ("controller", "rpi_epsilon"),
    ("controller", "qp_solver"),
    ("controller", "chord_tolerance"),
    ("plant", "kind"),
    ("output", "decimation"),
];

/// Every node of a value, as a path of keys and indices.
fn paths(v: &Value, prefix: &mut Vec<PathStep>, out: &mut Vec<Vec<PathStep>>) {
    out.push(prefix.clone());
    match v {
        Value::Table(t) => {
            for (k, c) in t {
                prefix.push(PathStep::Key(k.clone()));
                paths(c, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                prefix.push(PathStep::Index(i));
                paths(c, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

#[derive(Debug, Clone)]
enum PathStep {
    Key(String),
    Index(usize),
}

fn node_mut<'a>(v: &'a mut Value, path: &[PathStep]) -> Option<&'a mut Value> {
    let mut cur = v;
    for step in path {
        cur = match (step, cur) {
            (PathStep::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (PathStep::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// One structural mutation of a TOML document.
fn mutate_value(rng: &mut SplitMix64, doc: &mut Value) {
    let mut all = Vec::new();
    paths(doc, &mut Vec::new(), &mut all);
    let path = pick(rng, &all).clone();
    let roll = rng.next_u64() % 6;
    if roll <= 1 {
        // set a known key, creating its table, to an edge case or a plausible value
        let (table, key) = *pick(rng, KNOWN);
        let value = if roll == 0 {
            edge_value(rng, 0)
        } else {
            plausible(rng, key)
        };
        if let Value::Table(root) = doc {
            let target = if table.is_empty() {
                Some(root)
            } else {
                let entry = root
                    .entry(table.to_string())
                    .or_insert_with(|| Value::Table(toml::Table::new()));
                match entry {
                    Value::Table(t) => Some(t),
                    _ => None,
                }
            };
            if let Some(t) = target {
                t.insert(key.to_string(), value);
            }
        }
        return;
    }
    let Some(node) = node_mut(doc, &path) else {
        return;
    };
    match (roll, node) {
        (5, Value::Table(t)) if !t.is_empty() => {
            let keys: Vec<String> = t.keys().cloned().collect();
            t.remove(pick(rng, &keys));
        }
        (2, Value::Table(t)) => {
            t.insert(format!("unknown{}", rng.next_u64() % 3), edge_value(rng, 0));
        }
        (3, Value::Array(a)) if !a.is_empty() => {
            let i = (rng.next_u64() % a.len() as u64) as usize;
            if rng.uniform() < 0.5 {
                let copy = a[i].clone();
                a.push(copy);
            } else {
                a.remove(i);
            }
        }
        (_, node) => *node = edge_value(rng, path.len()),
    }
}

/// Byte-level damage: truncation, a stray character, a line deleted or repeated.
fn mutate_text(rng: &mut SplitMix64, text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    if chars.is_empty() {
        return String::new();
    }
    let at = (rng.next_u64() % chars.len() as u64) as usize;
    match rng.next_u64() % 4 {
        0 => chars[..at].iter().collect(),
        1 => {
            let stray = *pick(
                rng,
                &['[', ']', '"', '=', '\n', '\u{0}', '\u{7f}', '#', ',', '.'],
            );
            let mut c = chars;
            c.insert(at, stray);
            c.into_iter().collect()
        }
        _ => {
            let mut lines: Vec<&str> = text.lines().collect();
            let i = (rng.next_u64() % lines.len().max(1) as u64) as usize;
            if i < lines.len() {
                if rng.uniform() < 0.5 {
                    lines.remove(i);
                } else {
                    lines.insert(i, lines[i]);
                }
            }
            lines.join("\n")
        }
    }
}

/// Runs `check` on `n` generated inputs; fails on any panic or slow input, naming it.
fn campaign(
    name: &str,
    n: usize,
    mut generate: impl FnMut(usize) -> String,
    check: impl Fn(&str) -> bool,
) {
    let (mut accepted, mut slowest) = (0, Duration::ZERO);
    let mut slowest_input = String::new();
    let mut failures = Vec::new();
    for case in 0..n {
        let input = generate(case);
        let start = Instant::now();
        match catch_unwind(AssertUnwindSafe(|| check(&input))) {
            Ok(ok) => accepted += usize::from(ok),
            Err(_) => failures.push(format!("case {case} panicked on {input:?}")),
        }
        let took = start.elapsed();
        if took > slowest {
            slowest = took;
            slowest_input = input.clone();
        }
        if took > limit() {
            failures.push(format!("case {case} took {took:?} on {input:?}"));
        }
    }
    println!(
        "{name}: {n} inputs, {accepted} accepted, {} refused, slowest {slowest:?}, {} failures",
        n - accepted,
        failures.len()
    );
    if std::env::var_os("GVDEPLOY_FUZZ_SHOW_SLOWEST").is_some() {
        println!("{name}: slowest input:\n{slowest_input}");
    }
    assert!(failures.is_empty(), "{name}: {}", failures.join("\n"));
}

#[test]
fn fuzz_the_scenario_parser_and_validator() {
    let docs: Vec<Value> = EXAMPLES
        .iter()
        .map(|t| t.parse::<toml::Table>().map(Value::Table))
        .collect::<Result<_, _>>()
        .unwrap_or_default();
    assert_eq!(docs.len(), 4);
    let mut rng = SplitMix64::new(0xF0F0);
    campaign(
        "scenario files",
        cases(),
        |_| {
            let mut doc = pick(&mut rng, &docs).clone();
            for _ in 0..1 + rng.next_u64() % 3 {
                mutate_value(&mut rng, &mut doc);
            }
            let text = toml::to_string(&doc).unwrap_or_default();
            if rng.uniform() < 0.2 {
                mutate_text(&mut rng, &text)
            } else {
                text
            }
        },
        |text| {
            gvdeploy_scenario::parse(text, "fuzz.toml")
                .and_then(|file| file.plan().map(|_| ()))
                .is_ok()
        },
    );
}

#[test]
fn fuzz_the_cells_json() {
    let base: serde_json::Value = serde_json::from_str(FIG1).unwrap_or_default();
    let mut rng = SplitMix64::new(0x0CE1);
    campaign(
        "cells JSON",
        cases(),
        |_| {
            let mut doc = base.clone();
            mutate_json(&mut rng, &mut doc);
            let text = doc.to_string();
            if rng.uniform() < 0.2 {
                mutate_text(&mut rng, &text)
            } else {
                text
            }
        },
        |text| {
            let tolerance = [None, Some(1e-2), Some(1e-4), Some(0.0), Some(1e-9)];
            let t = tolerance[text.len() % tolerance.len()];
            gvdeploy_scenario::cells_file::compute(text, "fuzz.json", t).is_ok()
        },
    );
}

/// The cells input: agents added, removed, moved onto each other or to the edges; numbers
/// swapped for edge cases.
fn mutate_json(rng: &mut SplitMix64, doc: &mut serde_json::Value) {
    use serde_json::json;
    let edge = [0.0, -0.0, 1e-300, 1e300, -1.0, 0.2, 5.0, 1e-9, 4.999_999];
    let agents = doc.get_mut("agents").and_then(|a| a.as_array_mut());
    let Some(agents) = agents else { return };
    for _ in 0..1 + rng.next_u64() % 4 {
        match rng.next_u64() % 5 {
            0 => {
                let c = [rng.range(-6.0, 6.0), rng.range(-6.0, 6.0)];
                let h = [*pick(rng, &edge), rng.range(0.0, 0.5)];
                agents.push(json!({"center": c, "half_extent": h}));
            }
            1 if !agents.is_empty() => {
                agents.pop();
            }
            2 if !agents.is_empty() => {
                let i = (rng.next_u64() % agents.len() as u64) as usize;
                let copy = agents[i].clone();
                agents.push(copy);
            }
            3 if !agents.is_empty() => {
                let i = (rng.next_u64() % agents.len() as u64) as usize;
                let axis = (rng.next_u64() % 2) as usize;
                agents[i]["center"][axis] = json!(*pick(rng, &edge));
            }
            _ => {
                let w = &mut doc["workspace"];
                if let Some(v) = w.as_array_mut() {
                    if !v.is_empty() {
                        let i = (rng.next_u64() % v.len() as u64) as usize;
                        v[i][0] = json!(*pick(rng, &edge));
                    }
                }
                return;
            }
        }
    }
}
