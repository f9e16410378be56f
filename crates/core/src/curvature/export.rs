//! Curvature fields as per-vertex columns for CSV and PLY files.

use super::field::{Class, CurvatureField};
use crate::io::csv::TextColumn;
use crate::io::{ScalarProperty, VertexAttributes};

/// Names of the numeric columns, in file order (`vertex` comes first in CSV files).
pub const COLUMNS: [&str; 10] = [
    "k1", "k2", "mean", "gauss", "d1x", "d1y", "d1z", "d2x", "d2y", "d2z",
];

/// The numeric columns `k1, k2, mean, gauss, d1x..d2z`; missing values are NaN (empty in CSV).
pub fn numeric_columns(field: &CurvatureField) -> Vec<ScalarProperty> {
    let mut columns: Vec<ScalarProperty> = COLUMNS
        .iter()
        .map(|name| ScalarProperty {
            name: (*name).into(),
            values: Vec::with_capacity(field.len()),
        })
        .collect();
    for value in &field.values {
        let row = value.map_or([f64::NAN; 10], |c| {
            let [d1, d2] = c
                .directions
                .map_or([[f64::NAN; 3]; 2], |d| d.map(|v| v.to_array()));
            [
                c.k1,
                c.k2,
                c.mean(),
                c.gauss(),
                d1[0],
                d1[1],
                d1[2],
                d2[0],
                d2[1],
                d2[2],
            ]
        });
        for (column, x) in columns.iter_mut().zip(row) {
            column.values.push(x);
        }
    }
    columns
}

/// The `class` (convex, concave, saddle, flat, or empty where missing) and `flag` (`ok` or
/// e.g. `boundary+truncated`) text columns.
pub fn text_columns(field: &CurvatureField, flat: f64) -> Vec<TextColumn> {
    let class = field
        .classes(flat)
        .into_iter()
        .map(|c| c.map_or(String::new(), |c| c.name().to_owned()))
        .collect();
    let flag = field.flags.iter().map(|f| f.label()).collect();
    vec![
        TextColumn {
            name: "class".into(),
            values: class,
        },
        TextColumn {
            name: "flag".into(),
            values: flag,
        },
    ]
}

/// PLY vertex properties: the numeric columns, `class` as a number (0 convex, 1 concave,
/// 2 saddle, 3 flat, NaN missing), `flag` as bits (1 boundary, 2 truncated, 4 few points,
/// 8 missing), and colours by class for viewers (convex red, concave blue, saddle green,
/// flat light grey, missing dark grey).
pub fn vertex_attributes(field: &CurvatureField, flat: f64) -> VertexAttributes {
    let classes = field.classes(flat);
    let mut scalars = numeric_columns(field);
    scalars.push(ScalarProperty {
        name: "class".into(),
        values: classes
            .iter()
            .map(|c| c.map_or(f64::NAN, |c| c as usize as f64))
            .collect(),
    });
    scalars.push(ScalarProperty {
        name: "flag".into(),
        values: field.flags.iter().map(|f| f64::from(f.bits())).collect(),
    });
    VertexAttributes {
        scalars,
        colors: Some(classes.iter().map(|c| class_color(*c)).collect()),
    }
}

/// Display colour of a class.
pub fn class_color(class: Option<Class>) -> [u8; 3] {
    match class {
        Some(Class::Convex) => [215, 48, 39],
        Some(Class::Concave) => [49, 54, 149],
        Some(Class::Saddle) => [26, 152, 80],
        Some(Class::Flat) => [220, 220, 220],
        None => [90, 90, 90],
    }
}
