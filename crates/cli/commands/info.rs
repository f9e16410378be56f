//! `trimetric info`: counts, topology, size and problems of a mesh.

use std::fmt::Write as _;

use anyhow::Result;
use serde::Serialize;
use trimetric::validate::{self, Report};

use crate::cli::InfoArgs;
use crate::output;
use crate::progress::Steps;

/// Seconds spent in each step (reported by `--json`, used by the load benchmark).
#[derive(Serialize)]
pub struct Timings {
    pub read_seconds: f64,
    pub connectivity_seconds: f64,
    pub validate_seconds: f64,
}

/// The `info --json` object: the report's fields, then the file and timings.
#[derive(Serialize)]
pub struct InfoJson<'a> {
    pub file: String,
    #[serde(flatten)]
    pub report: &'a Report,
    pub timings: Timings,
}

pub fn run(args: InfoArgs, mut steps: Steps) -> Result<()> {
    let (mesh, _, read_seconds) = super::read_any(&args.mesh, &mut steps)?;
    let (_, connectivity_seconds) = steps.run("building connectivity", || mesh.connectivity());
    let (report, validate_seconds) = steps.run("validating", || validate::validate(&mesh));
    drop(steps);
    let file = args.mesh.display().to_string();
    if args.json {
        let timings = Timings {
            read_seconds,
            connectivity_seconds,
            validate_seconds,
        };
        output::print_json(&InfoJson {
            file,
            report: &report,
            timings,
        })
    } else {
        output::print(&report_text(&file, &report))
    }
}

/// The report as text for people.
pub fn report_text(file: &str, r: &Report) -> String {
    let mut s = String::new();
    let yes_no = |b: bool| if b { "yes" } else { "no" };
    writeln!(s, "{file}").unwrap();
    writeln!(s, "  vertices             {}", r.vertices).unwrap();
    writeln!(s, "  faces                {}", r.faces).unwrap();
    writeln!(s, "  edges                {}", r.edges).unwrap();
    writeln!(s, "  components           {}", r.components).unwrap();
    writeln!(
        s,
        "  boundary loops       {} ({} edges)",
        r.boundary_loops, r.boundary_edges
    )
    .unwrap();
    writeln!(s, "  euler characteristic {}", r.euler_characteristic).unwrap();
    match r.genus {
        Some(g) => writeln!(s, "  genus                {g}").unwrap(),
        None => writeln!(
            s,
            "  genus                undefined (not an orientable manifold)"
        )
        .unwrap(),
    }
    writeln!(s, "  closed               {}", yes_no(r.closed)).unwrap();
    writeln!(s, "  area                 {:.6}", r.area).unwrap();
    writeln!(s, "  mean edge length     {:.6}", r.mean_edge_length).unwrap();
    if let Some(b) = &r.bbox {
        let size = b.max - b.min;
        writeln!(
            s,
            "  bounding box         [{:.4}, {:.4}, {:.4}] .. [{:.4}, {:.4}, {:.4}] (size {:.4} x {:.4} x {:.4})",
            b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z, size.x, size.y, size.z
        )
        .unwrap();
    }
    if r.problems.is_empty() {
        writeln!(s, "  problems             none").unwrap();
    } else {
        writeln!(s, "  problems").unwrap();
        for p in &r.problems {
            let examples: Vec<String> = p
                .examples
                .iter()
                .map(|e| serde_json::to_string(e).unwrap_or_default())
                .collect();
            let severity = serde_json::to_string(&p.severity).unwrap_or_default();
            let element = serde_json::to_string(&p.element).unwrap_or_default();
            let examples = if examples.is_empty() {
                String::new()
            } else {
                format!(
                    " (e.g. {} {})",
                    element.trim_matches('"'),
                    examples.join(", ")
                )
            };
            writeln!(
                s,
                "    {:<9} {:<26} {:>7}  {}{}",
                severity.trim_matches('"'),
                serde_json::to_string(&p.kind)
                    .unwrap_or_default()
                    .trim_matches('"'),
                p.count,
                p.description,
                examples
            )
            .unwrap();
        }
    }
    s
}
