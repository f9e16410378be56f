//! `trimetric demo`: the main job on the bundled sample face scan.
//!
//! The sample is `data/facefuns_f26.ply` (MIT, see `data/README.md`), compiled into the
//! binary so the demo runs from any directory. The demo validates the scan, shows what
//! `repair` would do, and measures geodesic distances from the most protruding point (the
//! nose tip in this upright, z-forward frame) to the leftmost and rightmost points, along
//! edges and with the paper's direction method, and estimates the principal curvatures
//! (sections-fit) with the convex/concave/saddle decomposition, then finds the face's
//! landmarks, measures the Farkas distances and reports the Symmetry Index.

use anyhow::Result;
use serde::Serialize;
use trimetric::curvature::{
    self, default_flat_threshold, Class, SectionsFitOptions, VertexCurvature,
};
use trimetric::geodesic::{self, Method};
use trimetric::io::{self, Format};
use trimetric::repair::{self, Action, RepairOptions};
use trimetric::validate::{self, Report};
use trimetric::{SurfacePoint, TriMesh};

use crate::cli::DemoArgs;
use crate::output;
use crate::progress::Steps;

const SAMPLE_NAME: &str = "facefuns_f26.ply (bundled sample: average female face, 26-35 years)";
const SAMPLE: &[u8] = include_bytes!("../../../data/facefuns_f26.ply");

#[derive(Serialize)]
struct DemoJson<'a> {
    sample: &'a str,
    validation: &'a Report,
    repair_would: &'a [Action],
    geodesics: &'a [Measurement],
    curvature: &'a Shape,
    face: &'a Face,
}

/// The face chain on the sample: landmarks, Farkas measurements, Symmetry Index.
#[derive(Serialize)]
struct Face {
    landmarks: trimetric::face::LandmarkSet,
    measurements: Vec<trimetric::face::measure::Measurement>,
    symmetry_index: f64,
    asymmetry_rms_mm: f64,
    worst: Option<trimetric::face::symmetry::Worst>,
    seconds: f64,
}

/// Landmarks, the default measurements (exact geodesics) and the Symmetry Index of `mesh`.
fn face(mesh: &TriMesh) -> Result<Face> {
    use trimetric::face::{self, measure, symmetry};
    let started = std::time::Instant::now();
    let analysis = face::detect_landmarks(mesh, &face::DetectOptions::default())?;
    let index = trimetric::spatial::SurfaceIndex::new(mesh);
    let set = analysis.landmarks;
    let measurements = measure::measure(
        mesh,
        &index,
        &set,
        &measure::default_pairs(),
        &Method::Exact,
    )?;
    let options = symmetry::SymmetryOptions::default();
    let report = symmetry::symmetry(mesh, &index, &set, &analysis.frame.plane(), &options)?;
    Ok(Face {
        landmarks: set,
        measurements,
        symmetry_index: report.symmetry_index,
        asymmetry_rms_mm: report.rms_mm,
        worst: report.worst,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Curvature of the sample: class counts and the nose tip's principal curvatures.
#[derive(Serialize)]
struct Shape {
    method: &'static str,
    classes: std::collections::BTreeMap<&'static str, usize>,
    nose_tip: Option<VertexCurvature>,
    seconds: f64,
}

/// The sections-fit curvature of `mesh`, summarised.
fn shape(mesh: &TriMesh) -> Result<Shape> {
    let method = curvature::Method::SectionsFit(SectionsFitOptions::default());
    let started = std::time::Instant::now();
    let field = curvature::estimate(mesh, &method)?;
    let flat = default_flat_threshold(mesh.bounding_box().map_or(0.0, |b| b.diagonal()));
    let counts = field.class_counts(flat);
    Ok(Shape {
        method: method.name(),
        classes: Class::ALL
            .iter()
            .map(|c| (c.name(), counts[*c as usize]))
            .collect(),
        nose_tip: field.values.get(nose_tip(mesh) as usize).copied().flatten(),
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// One demo distance: from the nose tip to an extreme point, by one method.
#[derive(Serialize)]
struct Measurement {
    to: &'static str,
    method: &'static str,
    straight: f64,
    geodesic: Option<f64>,
    path_length: Option<f64>,
    seconds: f64,
}

/// The vertex that maximises `key`.
fn extreme(mesh: &TriMesh, key: impl Fn(trimetric::Vec3) -> f64) -> u32 {
    (0..mesh.vertex_count() as u32)
        .max_by(|&a, &b| key(mesh.position(a)).total_cmp(&key(mesh.position(b))))
        .unwrap_or(0)
}

/// Geodesics from the nose tip to the leftmost and rightmost points, by edge and directions.
/// The most protruding vertex: the nose tip in the sample's upright, z-forward frame.
fn nose_tip(mesh: &TriMesh) -> u32 {
    extreme(mesh, |p| p.z)
}

fn measure(mesh: &TriMesh) -> Result<Vec<Measurement>> {
    let tip = nose_tip(mesh);
    let sides = [
        ("leftmost point", extreme(mesh, |p| -p.x)),
        ("rightmost point", extreme(mesh, |p| p.x)),
    ];
    let methods = [Method::Edge, Method::Directions(Default::default())];
    let mut out = Vec::new();
    for (name, v) in sides {
        for method in &methods {
            let started = std::time::Instant::now();
            let g = geodesic::solve(
                mesh,
                method,
                &[SurfacePoint::Vertex(tip)],
                &[SurfacePoint::Vertex(v)],
            )?;
            out.push(Measurement {
                to: name,
                method: method.name(),
                straight: mesh.position(tip).distance(mesh.position(v)),
                geodesic: g.target_distances[0],
                path_length: g.paths[0].as_ref().map(|p| p.length(mesh)),
                seconds: started.elapsed().as_secs_f64(),
            });
        }
    }
    Ok(out)
}

pub fn run(args: DemoArgs, mut steps: Steps) -> Result<()> {
    let (parsed, _) = steps.run("reading the sample", || io::parse(SAMPLE, Format::Ply));
    let (mesh, _) = parsed?;
    let (report, _) = steps.run("validating", || validate::validate(&mesh));
    let (fixed, _) = steps.run("trying a repair", || {
        repair::repair(&mesh, RepairOptions::default())
    });
    let (geodesics, _) = steps.run("measuring geodesics", || measure(&mesh));
    let geodesics = geodesics?;
    let (shape, _) = steps.run("estimating curvature", || shape(&mesh));
    let shape = shape?;
    let (face, _) = steps.run("landmarks, measurements, symmetry", || face(&mesh));
    let face = face?;
    drop(steps);
    if args.json {
        return output::print_json(&DemoJson {
            sample: SAMPLE_NAME,
            validation: &report,
            repair_would: &fixed.actions,
            geodesics: &geodesics,
            curvature: &shape,
            face: &face,
        });
    }
    let mut text = String::from("trimetric demo: validation report of the bundled face scan\n\n");
    text.push_str(&super::info::report_text(SAMPLE_NAME, &report));
    text.push_str("\nrepair would:\n");
    text.push_str(&super::repair::actions_text(&fixed.actions));
    text.push_str("\ngeodesic distances from the nose tip (mm):\n");
    let fmt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.2}"));
    for m in &geodesics {
        text.push_str(&format!(
            "  to the {:<16} {:<10} straight {:>7.2}  geodesic {:>7}  path {:>7}  ({:.3} s)\n",
            m.to,
            m.method,
            m.straight,
            fmt(m.geodesic),
            fmt(m.path_length),
            m.seconds
        ));
    }
    text.push_str(&format!(
        "\ncurvature ({}, {:.2} s): vertices convex {}  concave {}  saddle {}  flat {}\n",
        shape.method,
        shape.seconds,
        shape.classes["convex"],
        shape.classes["concave"],
        shape.classes["saddle"],
        shape.classes["flat"]
    ));
    if let Some(c) = shape.nose_tip {
        text.push_str(&format!(
            "  nose tip: k1 {:.4}  k2 {:.4} per mm ({})\n",
            c.k1,
            c.k2,
            c.class(0.0).name()
        ));
    }
    text.push_str(&face_text(&face));
    output::print(&text)
}

fn face_text(face: &Face) -> String {
    let mut text = format!(
        "\nface ({:.2} s): {} landmarks found, missing: {}\n",
        face.seconds,
        face.landmarks.landmarks.len(),
        if face.landmarks.missing.is_empty() {
            "none".to_string()
        } else {
            face.landmarks.missing.join(" ")
        }
    );
    for name in [
        "prn", "n", "sn", "en_r", "en_l", "ex_r", "ex_l", "ch_r", "ch_l",
    ] {
        if let Some(l) = face.landmarks.get(name) {
            let p = l.position;
            text.push_str(&format!(
                "  {name:5} ({:7.2}, {:7.2}, {:7.2})  confidence {:.2}\n",
                p.x, p.y, p.z, l.confidence
            ));
        }
    }
    text.push_str("measurements (mm, exact geodesic / straight line):\n");
    for m in face.measurements.iter().take(10) {
        if let (Some(g), Some(e)) = (m.geodesic, m.euclidean) {
            text.push_str(&format!("  {:<28} {:7.2} / {:7.2}\n", m.pair, g, e));
        }
    }
    text.push_str(&format!(
        "Symmetry Index {:.4} (0 = symmetric); mirror distance RMS {:.3} mm\n",
        face.symmetry_index, face.asymmetry_rms_mm
    ));
    if let Some(w) = &face.worst {
        text.push_str(&format!(
            "  largest asymmetry {:.2} mm on the {:?} side, {}\n",
            w.asymmetry_mm,
            w.side,
            w.place()
        ));
    }
    text
}
