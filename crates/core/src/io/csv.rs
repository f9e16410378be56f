//! CSV output of per-vertex values: a header line `vertex,<name>,...`, then one row per
//! vertex. Missing values (NaN) are written as empty fields. Text columns (labels such as a
//! class name) follow the numeric ones.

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
    to_string_with_text(columns, &[])
}

/// A column of text labels (one per vertex); labels must not contain commas or newlines.
#[derive(Clone, Debug, PartialEq)]
pub struct TextColumn {
    /// Header name.
    pub name: String,
    /// One label per vertex.
    pub values: Vec<String>,
}

/// Formats numeric columns followed by text columns as CSV text.
///
/// ```
/// use trimetric::io::{csv, ScalarProperty};
/// let k = ScalarProperty { name: "k".into(), values: vec![1.0, f64::NAN] };
/// let c = csv::TextColumn { name: "class".into(), values: vec!["convex".into(), "".into()] };
/// assert_eq!(csv::to_string_with_text(&[k], &[c]).unwrap(), "vertex,k,class\n0,1,convex\n1,,\n");
/// ```
pub fn to_string_with_text(numbers: &[ScalarProperty], text: &[TextColumn]) -> Result<String> {
    let rows = numbers
        .first()
        .map(|c| c.values.len())
        .or_else(|| text.first().map(|c| c.values.len()))
        .unwrap_or(0);
    let lengths = numbers
        .iter()
        .map(|c| (&c.name, c.values.len()))
        .chain(text.iter().map(|c| (&c.name, c.values.len())));
    for (name, len) in lengths {
        if len != rows {
            return Err(Error::InvalidInput(format!(
                "column '{name}' has {len} values, expected {rows}"
            )));
        }
    }
    if let Some(bad) = text
        .iter()
        .flat_map(|c| &c.values)
        .find(|v| v.contains([',', '\n', '\r']))
    {
        return Err(Error::InvalidInput(format!(
            "CSV label '{bad}' contains a comma or a line break"
        )));
    }
    let mut out = String::from("vertex");
    for name in numbers
        .iter()
        .map(|c| &c.name)
        .chain(text.iter().map(|c| &c.name))
    {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for row in 0..rows {
        write!(out, "{row}").unwrap();
        for c in numbers {
            let x = c.values[row];
            if x.is_nan() {
                out.push(',');
            } else {
                write!(out, ",{x}").unwrap();
            }
        }
        for c in text {
            out.push(',');
            out.push_str(&c.values[row]);
        }
        out.push('\n');
    }
    Ok(out)
}

/// Writes per-vertex columns to a CSV file atomically.
pub fn write(path: &Path, columns: &[ScalarProperty]) -> Result<()> {
    write_with_text(path, columns, &[])
}

/// Writes numeric then text columns to a CSV file atomically.
pub fn write_with_text(path: &Path, numbers: &[ScalarProperty], text: &[TextColumn]) -> Result<()> {
    crate::io::atomic::write(path, to_string_with_text(numbers, text)?.as_bytes())
}
