//! `trimetric curvature` (alias `classify`): principal curvatures and classes per vertex.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Result};
use clap::ValueEnum;
use serde_json::json;
use trimetric::curvature::{
    self, default_flat_threshold, export, Class, CurvatureField, Flags, JetOptions, Method,
    Neighbourhood, QuadricOptions, SectionsFitOptions, SectionsOptions,
};
use trimetric::io;
use trimetric::TriMesh;

use super::Output;
use crate::cli::{CurvatureArgs, CurvatureEstimatorArgs, CurvatureMethod};
use crate::output;
use crate::progress::Steps;

/// Percentiles reported for `k1` and `k2`.
const PERCENTILES: [f64; 7] = [1.0, 5.0, 25.0, 50.0, 75.0, 95.0, 99.0];

pub fn run(args: CurvatureArgs, mut steps: Steps) -> Result<()> {
    let method = method(&args)?;
    let outputs = super::given([args.output.as_deref().map(|path| Output {
        flag: "-o",
        path,
        what: "curvature",
        extensions: &["csv", "ply"],
    })]);
    super::check_outputs(&outputs, &[&args.mesh])?;
    let (mesh, _, _) = super::read(&args.mesh, &mut steps)?;
    let flat = match args.flat {
        Some(t) if t >= 0.0 && t.is_finite() => t,
        Some(t) => bail!("--flat must be a non-negative number, got {t}"),
        None => default_flat_threshold(mesh.bounding_box().map_or(0.0, |b| b.diagonal())),
    };
    let started = Instant::now();
    let (field, _) = steps.run("estimating curvature", || {
        curvature::estimate(&mesh, &method)
    });
    let field = field?;
    let seconds = started.elapsed().as_secs_f64();
    if let Some(out) = &args.output {
        let bytes = file_bytes(out, &mesh, &field, flat)?;
        super::write_all(&[(out, bytes)], &mut steps)?;
    }
    drop(steps);
    let summary = summary(&method, &field, flat, seconds);
    if args.json {
        return output::print_json(&summary);
    }
    output::print(&text(&summary, &args)?)
}

/// The method with its options from the command line.
fn method(args: &CurvatureArgs) -> Result<Method> {
    method_from(&args.estimator, args.degree, args.angles)
}

/// The method with its options from the command-line values (also used by `regions`).
pub(super) fn method_from(
    estimator: &CurvatureEstimatorArgs,
    degree: Option<u8>,
    angles: Option<u16>,
) -> Result<Method> {
    use CurvatureMethod::{Jet, Quadric, Sections, SectionsFit};
    let kind = estimator.method;
    let neighbourhood = match (estimator.rings, estimator.radius) {
        (Some(k), _) => Some(Neighbourhood::Rings(k)),
        (_, Some(r)) => Some(Neighbourhood::Radius(r)),
        _ => None,
    };
    // Options the chosen method does not use are refused, not silently ignored.
    let options: [(&str, bool, &[CurvatureMethod]); 4] = [
        (
            "--rings",
            estimator.rings.is_some(),
            &[Sections, SectionsFit, Quadric, Jet],
        ),
        (
            "--radius",
            estimator.radius.is_some(),
            &[Sections, SectionsFit, Quadric, Jet],
        ),
        ("--degree", degree.is_some(), &[Sections, SectionsFit, Jet]),
        ("--angles", angles.is_some(), &[Sections, SectionsFit]),
    ];
    for (flag, given, methods) in options {
        if given && !methods.contains(&kind) {
            let names: Vec<String> = methods.iter().map(|m| method_name(*m)).collect();
            bail!(
                "{flag} is not used by --method {}; it works with --method {}",
                method_name(kind),
                names.join(", ")
            );
        }
    }
    if let Some(d) = degree {
        let max = if kind == Jet {
            4
        } else {
            curvature::MAX_DEGREE
        };
        if !(2..=max).contains(&d) {
            bail!(
                "--degree must be 2..={max} for --method {}, got {d}",
                method_name(kind)
            );
        }
    }
    if angles.is_some_and(|a| a < 3) {
        bail!("--angles must be at least 3");
    }
    Ok(match kind {
        CurvatureMethod::Sections => {
            let d = SectionsOptions::default();
            Method::Sections(SectionsOptions {
                neighbourhood: neighbourhood.unwrap_or(d.neighbourhood),
                degree: degree.unwrap_or(d.degree),
                angles: angles.unwrap_or(d.angles),
                ..d
            })
        }
        CurvatureMethod::SectionsFit => {
            let d = SectionsFitOptions::default();
            Method::SectionsFit(SectionsFitOptions {
                neighbourhood,
                degree: degree.unwrap_or(d.degree),
                angles: angles.unwrap_or(d.angles),
                ..d
            })
        }
        CurvatureMethod::Quadric => {
            let d = QuadricOptions::default();
            Method::Quadric(QuadricOptions {
                neighbourhood: neighbourhood.unwrap_or(d.neighbourhood),
                ..d
            })
        }
        CurvatureMethod::Jet => {
            let d = JetOptions::default();
            Method::Jet(JetOptions {
                neighbourhood: neighbourhood.unwrap_or(d.neighbourhood),
                degree: degree.unwrap_or(d.degree),
                ..d
            })
        }
        CurvatureMethod::Rusinkiewicz => Method::Rusinkiewicz,
        CurvatureMethod::Taubin => Method::Taubin,
        CurvatureMethod::Cotan => Method::Cotan,
    })
}

/// The method as it is spelled on the command line.
fn method_name(method: CurvatureMethod) -> String {
    method
        .to_possible_value()
        .map_or_else(|| format!("{method:?}"), |v| v.get_name().to_string())
}

/// The two kinds of curvature file.
enum OutputKind {
    Csv,
    Ply,
}

/// Which file kind `path` asks for.
fn output_kind(path: &Path) -> Result<OutputKind> {
    let is_csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    match io::Format::from_path(path) {
        Some(io::Format::Ply) => Ok(OutputKind::Ply),
        _ if is_csv => Ok(OutputKind::Csv),
        _ => bail!("{}: curvature is written as .csv or .ply", path.display()),
    }
}

/// The per-vertex values as the file `path` asks for: PLY (binary) or CSV.
fn file_bytes(path: &Path, mesh: &TriMesh, field: &CurvatureField, flat: f64) -> Result<Vec<u8>> {
    Ok(match output_kind(path)? {
        OutputKind::Ply => io::to_bytes(
            mesh,
            &export::vertex_attributes(field, flat),
            io::Format::Ply,
            io::Encoding::Binary,
        )?,
        OutputKind::Csv => io::csv::to_string_with_text(
            &export::numeric_columns(field),
            &export::text_columns(field, flat),
        )?
        .into_bytes(),
    })
}

/// The JSON summary (also the source of the text report).
fn summary(method: &Method, field: &CurvatureField, flat: f64, seconds: f64) -> serde_json::Value {
    let values: Vec<_> = field.values.iter().flatten().collect();
    let percentiles = |pick: fn(&curvature::VertexCurvature) -> f64| {
        let mut v: Vec<f64> = values.iter().map(|c| pick(c)).collect();
        v.sort_by(f64::total_cmp);
        let at = |p: f64| {
            (!v.is_empty()).then(|| v[((p / 100.0) * (v.len() - 1) as f64).round() as usize])
        };
        PERCENTILES
            .iter()
            .map(|&p| (format!("p{p}"), json!(at(p))))
            .collect::<serde_json::Map<_, _>>()
    };
    let counts = field.class_counts(flat);
    let classes: serde_json::Map<_, _> = Class::ALL
        .iter()
        .map(|c| (c.name().to_owned(), json!(counts[*c as usize])))
        .collect();
    let flagged = |f: Flags| field.flags.iter().filter(|g| g.contains(f)).count();
    json!({
        "method": method.name(),
        "options": method,
        "vertices": field.len(),
        "missing": field.missing_count(),
        "k1": percentiles(|c| c.k1),
        "k2": percentiles(|c| c.k2),
        "classes": classes,
        "flat_threshold": flat,
        "flags": {
            "boundary": flagged(Flags::BOUNDARY),
            "truncated": flagged(Flags::TRUNCATED),
            "few_points": flagged(Flags::FEW_POINTS),
        },
        "seconds": seconds,
    })
}

fn text(summary: &serde_json::Value, args: &CurvatureArgs) -> Result<String> {
    let mut s = String::new();
    writeln!(
        s,
        "method {}  vertices {}  missing {}  ({:.3} s)",
        summary["method"].as_str().unwrap_or(""),
        summary["vertices"],
        summary["missing"],
        summary["seconds"].as_f64().unwrap_or(0.0)
    )?;
    for k in ["k1", "k2"] {
        let p = |name: &str| {
            summary[k][name]
                .as_f64()
                .map_or("-".into(), |v| format!("{v:.4}"))
        };
        writeln!(
            s,
            "  {k}: p5 {}  median {}  p95 {}",
            p("p5"),
            p("p50"),
            p("p95")
        )?;
    }
    let classes = &summary["classes"];
    writeln!(
        s,
        "  classes (flat below {:.3e}): convex {}  concave {}  saddle {}  flat {}",
        summary["flat_threshold"].as_f64().unwrap_or(0.0),
        classes["convex"],
        classes["concave"],
        classes["saddle"],
        classes["flat"]
    )?;
    let flags = &summary["flags"];
    writeln!(
        s,
        "  flagged: boundary {}  truncated neighbourhood {}  few points {}",
        flags["boundary"], flags["truncated"], flags["few_points"]
    )?;
    if let Some(out) = &args.output {
        writeln!(s, "wrote {}", out.display())?;
    }
    Ok(s)
}
