//! A trace fault's CSV: a header line, then `t, r_x, r_y` per line (s, m, m). Three numbers a
//! line need no CSV library; blank lines are skipped.

use gvdeploy::geometry::Vec2;

/// The rows of the text; an error names the line (from 1) and what is wrong.
pub fn parse(text: &str) -> Result<Vec<(f64, Vec2)>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.split(',').count() == 3 => {}
        _ => return Err("1: the first line must be a header of 3 columns (t, r_x, r_y)".into()),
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
                ));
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
        assert!(super::parse("t,x\n").unwrap_err().starts_with("1:"));
        assert!(super::parse("t,x,y\n0,1\n").unwrap_err().starts_with("2:"));
        assert!(super::parse("t,x,y\n0,1,nan_\n")
            .unwrap_err()
            .starts_with("2:"));
    }
}
