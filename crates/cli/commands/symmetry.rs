//! `trimetric symmetry`: the left/right Symmetry Index and the asymmetry map of a face.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Result};
use trimetric::face::symmetry::{self, SymmetryOptions, SymmetryReport, Weights};
use trimetric::io::{self, ScalarProperty, VertexAttributes};
use trimetric::spatial::SurfaceIndex;

use super::face::{geodesic_method, landmarks_for};
use super::Output;
use crate::cli::SymmetryArgs;
use crate::output;
use crate::progress::Steps;
use trimetric::face::frame::refine_mirror_plane;

pub fn run(args: SymmetryArgs, mut steps: Steps) -> Result<()> {
    let mut inputs: Vec<&Path> = vec![&args.mesh];
    if let Some(l) = &args.landmarks.landmarks {
        inputs.push(l);
    }
    let outputs = super::given([
        args.output.as_deref().map(|path| Output {
            flag: "-o",
            path,
            what: "the report",
            extensions: &["json"],
        }),
        args.map_out.as_deref().map(|path| Output {
            flag: "--map-out",
            path,
            what: "the asymmetry map",
            extensions: &["ply"],
        }),
    ]);
    super::check_outputs(&outputs, &inputs)?;
    if !(args.cutoff.is_finite() && args.cutoff > 0.0) {
        bail!(
            "--cutoff must be a positive number of mm, got {}",
            args.cutoff
        );
    }
    let weights = match &args.weights {
        Some(spec) => Weights::default().with(spec)?,
        None => Weights::default(),
    };
    let (mesh, _, _) = super::read(&args.mesh, &mut steps)?;
    let index = SurfaceIndex::new(&mesh);
    let set = landmarks_for(&args.mesh, &mesh, &index, &args.landmarks, &mut steps)?;
    let source = args.landmarks.landmarks.as_deref().unwrap_or(&args.mesh);
    let plane =
        symmetry::plane_for(&set).map_err(|e| anyhow::anyhow!("{}: {e}", source.display()))?;
    let plane = match set.symmetry_plane {
        Some(given) => given,
        None => {
            steps
                .run("registering the face with its mirror image", || {
                    refine_mirror_plane(&mesh, &index, plane, set.units)
                })
                .0
                .map_err(|e| anyhow::anyhow!("{}: {e}", args.mesh.display()))?
                .plane
        }
    };
    let options = SymmetryOptions {
        method: geodesic_method(args.method),
        weights,
        cutoff_mm: args.cutoff,
        ..SymmetryOptions::default()
    };
    let (result, seconds) = steps.run("measuring symmetry", || {
        symmetry::symmetry(&mesh, &index, &set, &plane, &options)
    });
    let report = result?;
    let mut value = serde_json::to_value(&report)?;
    // Automatic landmarks always bring the plane their detection registered with the
    // face's mirror image; a landmark file may bring one.
    value["plane_source"] = match (&args.landmarks.landmarks, set.symmetry_plane) {
        (None, _) => "automatic landmarks (mirror registration)".into(),
        (Some(_), Some(_)) => "landmarks file".into(),
        (Some(_), None) => "fitted to the landmarks".into(),
    };
    value["method"] = options.method.name().into();
    value["units"] = set.units.name().into();
    value["seconds"] = seconds.into();
    // Build every output before writing any, so a failure writes nothing.
    let report_text = serde_json::to_string_pretty(&value)? + "\n";
    let map_bytes = match &args.map_out {
        Some(_) => {
            let attributes = VertexAttributes {
                scalars: vec![ScalarProperty {
                    name: "asymmetry".into(),
                    values: report.map_mm.clone(),
                }],
                colors: Some(colours(&report.map_mm)),
            };
            Some(io::to_bytes(
                &mesh,
                &attributes,
                io::Format::Ply,
                io::Encoding::Binary,
            )?)
        }
        None => None,
    };
    let mut files = Vec::new();
    if let Some(out) = &args.output {
        files.push((out.as_path(), report_text.clone().into_bytes()));
    }
    if let (Some(path), Some(bytes)) = (&args.map_out, map_bytes) {
        files.push((path.as_path(), bytes));
    }
    super::write_all(&files, &mut steps)?;
    drop(steps);
    if args.json {
        return output::print(&report_text);
    }
    output::print(&text(&report, &args)?)
}

/// Blue (this side lies behind the mirror image) through white to red (stands out), scaled
/// to the largest value; grey where not mapped.
fn colours(values: &[f64]) -> Vec<[u8; 3]> {
    let max = output::largest_finite_magnitude(values);
    values
        .iter()
        .map(|&v| {
            if !v.is_finite() {
                return [128, 128, 128];
            }
            let t = (v / max).clamp(-1.0, 1.0);
            let fade = (255.0 * (1.0 - t.abs())) as u8;
            if t >= 0.0 {
                [255, fade, fade]
            } else {
                [fade, fade, 255]
            }
        })
        .collect()
}

fn text(r: &SymmetryReport, args: &SymmetryArgs) -> Result<String> {
    let mut s = String::new();
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
    writeln!(
        s,
        "symmetry index {:.5}  (0 = symmetric)  map rms {:.3} mm  max {:.3} mm  ({} vertices \
         mapped, {} left out)",
        r.symmetry_index, r.rms_mm, r.max_mm, r.mapped_vertices, r.excluded_vertices
    )?;
    let c = &r.components;
    writeln!(
        s,
        "  components: distances {}  areas {}  volumes {}  curvedness {}  shape index {}  map {}",
        f(c.distances),
        f(c.areas),
        f(c.volumes),
        f(c.curvedness),
        f(c.shape_index),
        f(c.map)
    )?;
    for p in &r.pairs {
        let mm = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.2}"));
        writeln!(
            s,
            "  {:<12} left {:>8} mm  right {:>8} mm  difference {}",
            p.name,
            mm(p.left_mm),
            mm(p.right_mm),
            p.relative_difference
                .map_or(format!("({})", p.status.name()), |d| format!(
                    "{:.2}%",
                    100.0 * d
                ))
        )?;
    }
    for g in &r.regions {
        writeln!(
            s,
            "  region {:<12} area {}  volume {}  curvedness {}  stands out: {}",
            g.name,
            f(g.area_difference),
            f(g.volume_difference),
            f(g.curvedness_difference),
            g.protruding.map_or("-", |side| match side {
                symmetry::Side::Left => "left",
                symmetry::Side::Right => "right",
            })
        )?;
    }
    if let Some(w) = &r.worst {
        writeln!(
            s,
            "  worst: the {} side stands out {:.3} mm at [{:.1}, {:.1}, {:.1}], {}",
            match w.side {
                symmetry::Side::Left => "left",
                symmetry::Side::Right => "right",
            },
            w.asymmetry_mm,
            w.position.x,
            w.position.y,
            w.position.z,
            w.place()
        )?;
    }
    for out in [&args.output, &args.map_out].into_iter().flatten() {
        writeln!(s, "wrote {}", out.display())?;
    }
    Ok(s)
}
