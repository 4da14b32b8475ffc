//! A trace fault's rows, from its CSV (a header line, then `t, r_x, r_y` per line in s, m, m:
//! three numbers a line need no CSV library; blank lines are skipped) or inline.

use super::keys::KeyLines;
use crate::error::Refused as Result;
use gvdeploy::geometry::Vec2;
use gvdeploy::sim::ErrorTrace;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A trace's rows: `file` (CSV `t, r_x, r_y` with a header line, relative to the scenario's
/// directory) or `errors` (`[[t, r_x, r_y], …]`, as `scenario.toml` writes it).
pub fn from_toml(
    key: &str,
    file: Option<Spanned<String>>,
    errors: Option<Spanned<Vec<crate::schema::Arr<f64, 3>>>>,
    base: Option<&Path>,
    keys: &mut KeyLines,
) -> Result<ErrorTrace> {
    let (rows, origin) = match (file, errors) {
        (Some(f), None) => {
            let fkey = format!("{key}.file");
            let name = keys.take(&fkey, f);
            let path = base.map_or_else(|| PathBuf::from(&name), |b| b.join(&name));
            let text = crate::read_text(&path).map_err(|e| keys.err(&fkey, e))?;
            let rows =
                parse(&text).map_err(|e| keys.err(&fkey, format!("{}:{e}", path.display())))?;
            (rows, fkey)
        }
        (None, Some(e)) => {
            let ekey = format!("{key}.errors");
            let rows = keys.take(&ekey, e);
            let rows = rows.iter().map(|r| (r[0], Vec2::new(r[1], r[2]))).collect();
            (rows, ekey)
        }
        (Some(_), Some(e)) => {
            // said where the second of the two is
            let ekey = format!("{key}.errors");
            keys.take(&ekey, e);
            let msg = "`file` and `errors` both given; a trace takes one of them";
            return Err(keys.err(&ekey, msg.to_string()));
        }
        (None, None) => {
            let msg = "kind \"trace\" needs `file` (a CSV of t, r_x, r_y) or `errors` ([[t, r_x, r_y], …]), one of them";
            return Err(keys.err(key, msg.to_string()));
        }
    };
    ErrorTrace::new(rows).map_err(|e| {
        let what = match origin.ends_with(".file") {
            // the CSV's first data row is its line 2
            true => format!("line {}: {}", e.row + 2, e.what),
            false => format!("row {}: {}", e.row + 1, e.what),
        };
        keys.err(&origin, what)
    })
}

/// The rows of the text; an error names the line (from 1) and what is wrong.
pub fn parse(text: &str) -> Result<Vec<(f64, Vec2)>, crate::RowError> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.split(',').count() == 3 => {}
        _ => {
            let what = "1: the first line must be a header of 3 columns (t, r_x, r_y)";
            return Err(what.to_string().into());
        }
    }
    let mut rows = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        let numbers: Option<Vec<f64>> = cols.iter().map(|c| c.parse().ok()).collect();
        match numbers.as_deref() {
            Some(&[t, x, y]) => rows.push((t, Vec2::new(x, y))),
            _ => {
                let quoted = crate::text::printable(line.trim());
                return Err(format!(
                    "{}: expected 3 numbers (t, r_x, r_y), got `{quoted}`",
                    i + 1
                )
                .into());
            }
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    #[test]
    fn rows_and_errors() {
        let rows = super::parse("t,r_x,r_y\n0,0.1,-0.1\n\n0.5, 0.2 ,0\n").unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1].1.x, 0.2);
        assert!(super::parse("0,1,2\n").is_ok()); // a numeric header is still a header
        assert!(super::parse("t,x\n").unwrap_err().what.starts_with("1:"));
        assert!(super::parse("t,x,y\n0,1\n")
            .unwrap_err()
            .what
            .starts_with("2:"));
        assert!(super::parse("t,x,y\n0,1,nan_\n")
            .unwrap_err()
            .what
            .starts_with("2:"));
    }
}
