//! `trimetric shape`: write an analytic test surface, optionally irregular and noisy, with its
//! analytic curvatures.

use std::path::Path;

use anyhow::{bail, Result};
use trimetric::face::synthetic::{Bump, SyntheticFace};
use trimetric::io::{self, ScalarProperty, VertexAttributes};
use trimetric::shapes::{self, AnalyticSurface, Layout, NoiseLevel, Truth};
use trimetric::spatial::SurfaceIndex;
use trimetric::TriMesh;

use super::Output;
use crate::cli::{OutputArgs, ShapeArgs, ShapeKind};
use crate::output;
use crate::progress::Steps;

/// Largest --vertices accepted (memory, not correctness, sets the limit).
const MAX_VERTICES: usize = 20_000_000;

/// Largest --resolution for spheres and ellipsoids (10 · 4^10 + 2 ≈ 10M vertices).
const MAX_SUBDIVISIONS: u32 = 10;

/// Decorrelates the noise from the jitter when both use --seed.
const NOISE_SEED_OFFSET: u64 = 0x5EED_0F0F_0015;

pub fn run(args: ShapeArgs, mut steps: Steps) -> Result<()> {
    if args.kind == ShapeKind::Face {
        return face(&args, steps);
    }
    if args.landmarks_out.is_some() || !args.bump.is_empty() {
        bail!("--landmarks-out and --bump work with the face only");
    }
    let surface = analytic_surface(args.kind);
    let noise = noise_level(&args)?;
    check_sizes(&args)?;
    if surface.is_none() && (args.vertices.is_some() || noise.is_some() || args.truth_out.is_some())
    {
        bail!(
            "the plane has no curvature truth: --vertices, --noise-edge, --noise-bbox and \
             --truth-out work with icosphere, cylinder, torus, ellipsoid, saddle, paraboloid"
        );
    }
    check_mesh_and(
        &args.out.output,
        args.truth_out.as_deref().map(|path| Output {
            flag: "--truth-out",
            path,
            what: "the curvature truth",
            extensions: &["csv"],
        }),
    )?;
    let (generated, _) = steps.run("generating", || generate(&args, surface));
    let (clean, truth) = generated;
    let mesh = match noise {
        Some(level) => {
            let sigma = level.sigma(&clean);
            let seed = args.seed.wrapping_add(NOISE_SEED_OFFSET);
            steps
                .run("adding noise", || {
                    shapes::add_normal_noise(&clean, sigma, seed)
                })
                .0
        }
        None => clean,
    };
    // Build every output before writing any, so a failure writes nothing.
    let mut files = vec![mesh_file(&args.out, &mesh)?];
    if let (Some(path), Some(truth)) = (&args.truth_out, &truth) {
        files.push((path, truth_csv(truth)?.into_bytes()));
    }
    super::write_all(&files, &mut steps)?;
    drop(steps);
    let mut report = super::wrote(&args.out.output, &mesh);
    if let Some(path) = &args.truth_out {
        report += &format!("wrote {} (truth)\n", path.display());
    }
    output::print(&report)
}

/// The standard analytic surface of a kind (`None` for the plane).
fn analytic_surface(kind: ShapeKind) -> Option<AnalyticSurface> {
    let name = match kind {
        ShapeKind::Icosphere => "sphere",
        ShapeKind::Plane => return None,
        ShapeKind::Cylinder => "cylinder",
        ShapeKind::Torus => "torus",
        ShapeKind::Ellipsoid => "ellipsoid",
        ShapeKind::Saddle => "saddle",
        ShapeKind::Paraboloid => "paraboloid",
        ShapeKind::Face => return None,
    };
    AnalyticSurface::standard(name)
}

/// `shape face`: the synthetic symmetric face (grid step 10 / resolution mm), optionally
/// with bumps, and its landmarks.
fn face(args: &ShapeArgs, mut steps: Steps) -> Result<()> {
    if args.vertices.is_some()
        || args.irregular
        || args.noise_edge.is_some()
        || args.noise_bbox.is_some()
        || args.truth_out.is_some()
    {
        bail!("the face takes --resolution, --bump and --landmarks-out only");
    }
    if !(1..=40).contains(&args.resolution) {
        bail!("the face's --resolution (grid cells per 10 mm) must be 1..=40");
    }
    let bumps = args
        .bump
        .iter()
        .map(|b| {
            let v: Vec<f64> = b
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .ok()
                .filter(|v: &Vec<f64>| {
                    v.len() == 4 && v.iter().all(|x| x.is_finite()) && v[3] > 0.0
                })
                .ok_or_else(|| {
                    anyhow::anyhow!("--bump '{b}': expected x,y,height,sigma with sigma > 0")
                })?;
            Ok(Bump {
                centre: [v[0], v[1]],
                height: v[2],
                sigma: v[3],
            })
        })
        .collect::<Result<Vec<_>>>()?;
    check_mesh_and(
        &args.out.output,
        args.landmarks_out.as_deref().map(|path| Output {
            flag: "--landmarks-out",
            path,
            what: "the landmarks",
            extensions: &["json"],
        }),
    )?;
    let spec = SyntheticFace {
        step: 10.0 / f64::from(args.resolution),
        bumps,
        left_stretch: 0.0,
    };
    let (mesh, _) = steps.run("generating", || spec.mesh());
    // Build every output before writing any, so a failure writes nothing.
    let mut files = vec![mesh_file(&args.out, &mesh)?];
    let mut report = super::wrote(&args.out.output, &mesh);
    if let Some(path) = &args.landmarks_out {
        let index = SurfaceIndex::new(&mesh);
        let landmarks = spec.landmarks(&mesh, &index, false);
        files.push((path, landmarks.to_json().into_bytes()));
        report += &format!("wrote {} (landmarks)\n", path.display());
    }
    super::write_all(&files, &mut steps)?;
    drop(steps);
    output::print(&report)
}

/// The requested noise, after checking that the fraction is usable.
fn noise_level(args: &ShapeArgs) -> Result<Option<NoiseLevel>> {
    let level = match (args.noise_edge, args.noise_bbox) {
        (Some(f), _) => NoiseLevel::EdgeFraction(f),
        (_, Some(f)) => NoiseLevel::BboxFraction(f),
        _ => return Ok(None),
    };
    let (NoiseLevel::EdgeFraction(f) | NoiseLevel::BboxFraction(f)) = level;
    if !(f.is_finite() && f >= 0.0) {
        bail!("the noise fraction must be a finite number >= 0, got {f}");
    }
    Ok(Some(level))
}

/// Refuses sizes the generators cannot build (or that would not fit in memory).
fn check_sizes(args: &ShapeArgs) -> Result<()> {
    if args.vertices.is_some_and(|n| n > MAX_VERTICES) {
        bail!("--vertices is limited to {MAX_VERTICES}");
    }
    let subdivided = matches!(args.kind, ShapeKind::Icosphere | ShapeKind::Ellipsoid);
    if subdivided && args.resolution > MAX_SUBDIVISIONS {
        bail!("--resolution (subdivisions) is limited to {MAX_SUBDIVISIONS} for this shape");
    }
    Ok(())
}

/// The truth at each vertex and whether the vertex is interior.
type Truths = (Vec<Truth>, Vec<bool>);

/// The clean mesh and, for analytic surfaces, its truth.
fn generate(args: &ShapeArgs, surface: Option<AnalyticSurface>) -> (TriMesh, Option<Truths>) {
    let Some(surface) = surface else {
        let n = args.resolution.max(3) as usize;
        return (shapes::plane_grid(n, n, 1.0, 1.0), None);
    };
    let test = match args.vertices {
        Some(n) => {
            let layout = if args.irregular {
                Layout::Irregular { seed: args.seed }
            } else {
                Layout::Regular
            };
            surface.mesh(n, layout)
        }
        None => surface.test_mesh(resolution_mesh(surface, args.resolution)),
    };
    (test.mesh, Some((test.truth, test.interior)))
}

/// The mesh `--resolution` has always given (the standard surfaces have the same dimensions).
fn resolution_mesh(surface: AnalyticSurface, resolution: u32) -> TriMesh {
    let n = resolution.max(3) as usize;
    match surface {
        AnalyticSurface::Sphere { radius } => shapes::icosphere(radius, resolution),
        AnalyticSurface::Cylinder { radius, height } => shapes::cylinder(radius, height, n, n),
        AnalyticSurface::Torus { major, minor } => shapes::torus(major, minor, n, (n / 2).max(3)),
        AnalyticSurface::Ellipsoid { a, b, c } => shapes::ellipsoid(a, b, c, resolution),
        AnalyticSurface::Saddle { half_width, a, b }
        | AnalyticSurface::Paraboloid { half_width, a, b } => {
            shapes::paraboloid(half_width, n, a, b)
        }
    }
}

/// The truth CSV (`vertex,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,interior`).
fn truth_csv((t, interior): &Truths) -> Result<String> {
    let column = |name: &str, f: &dyn Fn(usize) -> f64| ScalarProperty {
        name: name.to_owned(),
        values: (0..t.len()).map(f).collect(),
    };
    let columns = [
        column("k1", &|v| t[v].k1),
        column("k2", &|v| t[v].k2),
        column("d1x", &|v| t[v].d1.x),
        column("d1y", &|v| t[v].d1.y),
        column("d1z", &|v| t[v].d1.z),
        column("d2x", &|v| t[v].d2.x),
        column("d2y", &|v| t[v].d2.y),
        column("d2z", &|v| t[v].d2.z),
        column("interior", &|v| f64::from(u8::from(interior[v]))),
    ];
    Ok(io::csv::to_string(&columns)?)
}

/// Checks the mesh output `-o` and the optional second output of a shape before generating.
fn check_mesh_and(mesh: &Path, extra: Option<Output>) -> Result<()> {
    let outputs = super::given([Some(Output::mesh("-o", mesh)), extra]);
    super::check_outputs(&outputs, &[])
}

/// The shape's mesh file `-o`, serialised.
fn mesh_file<'a>(out: &'a OutputArgs, mesh: &TriMesh) -> Result<(&'a Path, Vec<u8>)> {
    let bytes = super::mesh_bytes(&out.output, out.ascii, mesh, &VertexAttributes::none())?;
    Ok((out.output.as_path(), bytes))
}
