//! CSV output of per-vertex values: a header line `vertex,<name>,...`, then one row per
//! vertex. Missing values (NaN) are written as empty fields.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{Error, Result};
use crate::io::ScalarProperty;

/// Formats per-vertex columns as CSV text.
///
/// ```
/// use trimetric::io::{csv, ScalarProperty};
/// let d = ScalarProperty { name: "distance".into(), values: vec![0.0, 1.5] };
/// assert_eq!(csv::to_string(&[d]).unwrap(), "vertex,distance\n0,0\n1,1.5\n");
/// ```
pub fn to_string(columns: &[ScalarProperty]) -> Result<String> {
    let rows = columns.first().map_or(0, |c| c.values.len());
    if let Some(c) = columns.iter().find(|c| c.values.len() != rows) {
        return Err(Error::InvalidInput(format!(
            "column '{}' has {} values, expected {rows}",
            c.name,
            c.values.len()
        )));
    }
    let mut out = String::from("vertex");
    for c in columns {
        out.push(',');
        out.push_str(&c.name);
    }
    out.push('\n');
    for row in 0..rows {
        write!(out, "{row}").unwrap();
        for c in columns {
            let x = c.values[row];
            if x.is_nan() {
                out.push(',');
            } else {
                write!(out, ",{x}").unwrap();
            }
        }
        out.push('\n');
    }
    Ok(out)
}

/// Writes per-vertex columns to a CSV file atomically.
pub fn write(path: &Path, columns: &[ScalarProperty]) -> Result<()> {
    crate::io::atomic::write(path, to_string(columns)?.as_bytes())
}
