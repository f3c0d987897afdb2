//! Reading `x,y` point files: an optional header line, then one point per line.

use std::path::Path;

use anyhow::{Context, Result, bail};
use conav::C64;

/// A point and the 1-based line it was read from.
pub type Row = (usize, C64);

/// Points of a CSV file with `x,y` rows (extra columns are an error; blank lines are skipped).
pub fn read_points(path: &Path) -> Result<Vec<Row>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    // The same form as the errors of rows that cannot be evaluated: "pts.csv, line 3: …".
    parse_points(&text).map_err(|e| anyhow::anyhow!("{}, {e}", path.display()))
}

fn parse_points(text: &str) -> Result<Vec<Row>> {
    let mut points = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let row = index + 1;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 2 {
            bail!(
                "line {row}: expected two columns x,y, found {} in {line:?}",
                fields.len()
            );
        }
        match (fields[0].parse::<f64>(), fields[1].parse::<f64>()) {
            (Ok(x), Ok(y)) => {
                if !(x.is_finite() && y.is_finite()) {
                    bail!("line {row}: the point ({x}, {y}) is not finite");
                }
                points.push((row, C64::new(x, y)));
            }
            _ if points.is_empty() && index == first_content_line(text) => continue, // header
            _ => bail!("line {row}: cannot read numbers from {line:?}"),
        }
    }
    Ok(points)
}

fn first_content_line(text: &str) -> usize {
    text.lines().position(|l| !l.trim().is_empty()).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_optional_and_errors_name_the_line() {
        let pts = parse_points("x,y\n1,2\n\n3.5, -4e-3\n").unwrap();
        assert_eq!(
            pts,
            vec![(2, C64::new(1.0, 2.0)), (4, C64::new(3.5, -4e-3))]
        );
        assert_eq!(parse_points("1,2\n").unwrap().len(), 1);
        let err = parse_points("x,y\n1,2\n3,abc\n").unwrap_err().to_string();
        assert!(err.contains("line 3"), "{err}");
        let err = parse_points("1,2,3\n").unwrap_err().to_string();
        assert!(
            err.contains("line 1") && err.contains("two columns"),
            "{err}"
        );
        let err = parse_points("1,inf\n").unwrap_err().to_string();
        assert!(err.contains("not finite"), "{err}");
    }
}
