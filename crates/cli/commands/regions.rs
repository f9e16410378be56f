//! `trimetric regions`: the surface cut into connected convex, concave, saddle and flat
//! regions.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Result};
use serde_json::json;
use trimetric::curvature::{self, Method};
use trimetric::io;
use trimetric::regions::{segment, RegionOptions, Segmentation};
use trimetric::TriMesh;

use super::Output;
use crate::cli::RegionsArgs;
use crate::output;
use crate::progress::Steps;

/// Regions listed in the text report.
const LISTED: usize = 12;

pub fn run(args: RegionsArgs, mut steps: Steps) -> Result<()> {
    let outputs = super::given([args.output.as_deref().map(|path| Output {
        flag: "-o",
        path,
        what: "the regions",
        extensions: &["json", "ply"],
    })]);
    super::check_outputs(&outputs, &[&args.mesh])?;
    if let Some(t) = args.flat.filter(|t| !(*t >= 0.0 && t.is_finite())) {
        bail!("--flat must be a non-negative number, got {t}");
    }
    if let Some(a) = args.min_area.filter(|a| !(*a >= 0.0 && a.is_finite())) {
        bail!("--min-area must be a non-negative number, got {a}");
    }
    let method = super::curvature::method_from(&args.estimator, None, None)?;
    let (mesh, _, _) = super::read(&args.mesh, &mut steps)?;
    let (field, curvature_seconds) = steps.run("estimating curvature", || {
        curvature::estimate(&mesh, &method)
    });
    let field = field?;
    let options = RegionOptions {
        flat: args.flat,
        smoothing: args.smooth,
        min_area: args.min_area,
    };
    let started = Instant::now();
    let (seg, _) = steps.run("segmenting", || segment(&mesh, &field, &options));
    let seg = seg?;
    let seconds = started.elapsed().as_secs_f64();
    if let Some(out) = &args.output {
        let bytes = file_bytes(out, &mesh, &seg, &method, &options, seconds)?;
        super::write_all(&[(out, bytes)], &mut steps)?;
    }
    drop(steps);
    let mut summary = seg.summary_json();
    add_run_info(&mut summary, &method, &options, seconds);
    summary["curvature_seconds"] = json!(curvature_seconds);
    if args.json {
        return output::print_json(&summary);
    }
    output::print(&text(&seg, &method, seconds, curvature_seconds, &args))
}

/// Method, options and timing, added to both JSON forms.
fn add_run_info(v: &mut serde_json::Value, method: &Method, options: &RegionOptions, seconds: f64) {
    v["method"] = json!(method.name());
    v["smoothing"] = json!(options.smoothing);
    v["seconds"] = json!(seconds);
}

/// The two kinds of regions file.
enum OutputKind {
    Json,
    Ply,
}

fn output_kind(path: &Path) -> Result<OutputKind> {
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    match io::Format::from_path(path) {
        Some(io::Format::Ply) => Ok(OutputKind::Ply),
        _ if is_json => Ok(OutputKind::Json),
        _ => bail!("{}: regions are written as .json or .ply", path.display()),
    }
}

/// The regions as the file `path` asks for: PLY (binary) or JSON.
fn file_bytes(
    path: &Path,
    mesh: &TriMesh,
    seg: &Segmentation,
    method: &Method,
    options: &RegionOptions,
    seconds: f64,
) -> Result<Vec<u8>> {
    Ok(match output_kind(path)? {
        OutputKind::Ply => io::to_bytes(
            mesh,
            &seg.vertex_attributes(),
            io::Format::Ply,
            io::Encoding::Binary,
        )?,
        OutputKind::Json => {
            let mut v = seg.to_json();
            add_run_info(&mut v, method, options, seconds);
            (serde_json::to_string(&v)? + "\n").into_bytes()
        }
    })
}

fn text(
    seg: &Segmentation,
    method: &Method,
    seconds: f64,
    curvature_seconds: f64,
    args: &RegionsArgs,
) -> String {
    let mut s = String::new();
    let counts = seg.counts();
    let _ = writeln!(
        s,
        "{} regions ({} before merging those under {} units²): convex {}  concave {}  saddle {}  flat {}",
        seg.regions.len(),
        seg.initial_regions,
        significant(seg.min_area),
        counts[0],
        counts[1],
        counts[2],
        counts[3]
    );
    let _ = writeln!(
        s,
        "  curvature {} ({curvature_seconds:.2} s), flat below {:.3e}, {} smoothing iterations, segmentation {seconds:.3} s",
        method.name(),
        seg.flat_threshold,
        args.smooth
    );
    let _ = writeln!(
        s,
        "  {:>4} {:<8} {:>8} {:>12} {:>10} {:>10}  centroid",
        "id", "class", "vertices", "area", "mean H", "mean K"
    );
    let num = |x: Option<f64>| x.map_or("-".to_string(), significant);
    for r in seg.regions.iter().take(LISTED) {
        let c = r.centroid;
        let _ = writeln!(
            s,
            "  {:>4} {:<8} {:>8} {:>12} {:>10} {:>10}  {}, {}, {}",
            r.id,
            r.class.name(),
            r.vertices.len(),
            significant(r.area),
            num(r.mean_h),
            num(r.mean_k),
            significant(c.x),
            significant(c.y),
            significant(c.z)
        );
    }
    if seg.regions.len() > LISTED {
        let _ = writeln!(s, "  ... {} more", seg.regions.len() - LISTED);
    }
    if let Some(out) = &args.output {
        let _ = writeln!(s, "wrote {}", out.display());
    }
    s
}

/// `x` with four significant digits (areas and coordinates in mm, cm or m alike).
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}
