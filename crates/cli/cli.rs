//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Measure triangle surfaces: validation, repair and conversion of meshes (PLY, OBJ, STL,
/// OFF); geodesics, curvature, face landmarks and kriging are being added.
#[derive(Debug, Parser)]
#[command(name = "trimetric", version, about, max_term_width = 100)]
pub struct Cli {
    /// Show no progress indicators.
    #[arg(short, long, global = true)]
    pub quiet: bool,

    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Report counts, topology, size and problems of a mesh.
    Info(InfoArgs),
    /// Fix what can be fixed safely and write the result.
    Repair(RepairArgs),
    /// Convert between mesh formats (chosen by file extension), keeping vertex attributes.
    Convert(ConvertArgs),
    /// Run the main job on the bundled sample face scan.
    Demo(DemoArgs),
    /// Write an analytic test surface (sphere, plane, cylinder, torus, ...).
    Shape(ShapeArgs),
    /// Geodesic distances from sources, and shortest paths to targets.
    Geodesic(GeodesicArgs),
    /// Principal curvatures, mean and Gaussian curvature, and convex/concave/saddle classes
    /// per vertex.
    #[command(visible_alias = "classify")]
    Curvature(CurvatureArgs),
    /// Automatic face landmarks (Farkas names), the face frame and mid-sagittal plane.
    Landmarks(LandmarksArgs),
    /// Kriging (DACE) surrogate models: fit, predict, and compact surface-region models.
    Krige(KrigeArgs),
    /// Cut the surface into connected convex, concave, saddle and flat regions, with their
    /// areas, mean curvatures, boundaries and neighbours.
    Regions(RegionsArgs),
    /// Anthropometric distances between face landmarks: geodesic, straight-line, path.
    Measure(MeasureArgs),
    /// Left/right Symmetry Index of a face and its per-vertex asymmetry map.
    Symmetry(SymmetryArgs),
}

/// Where a face's landmarks come from.
#[derive(Debug, Args)]
pub struct LandmarkArgs {
    /// Landmark file (JSON: `{"units", "landmarks": {"prn": {"position": [x,y,z]}, ...}}`);
    /// positions are snapped to the surface. Without it they are found automatically.
    #[arg(long, value_name = "JSON")]
    pub landmarks: Option<PathBuf>,
    /// Length unit of the scan, for the automatic landmarks (without --landmarks).
    #[arg(long, value_enum, default_value_t = UnitsArg::Mm)]
    pub units: UnitsArg,
    /// The scan is a statue or model not at life size: find the factor that makes it a
    /// life-size face before the automatic landmarks (several detections: slower).
    #[arg(long)]
    pub find_scale: bool,
}

#[derive(Debug, Args)]
pub struct MeasureArgs {
    /// Mesh file.
    pub mesh: PathBuf,
    #[command(flatten)]
    pub landmarks: LandmarkArgs,
    /// Geodesic method (default exact).
    #[arg(long, value_enum, default_value_t = GeodesicMethod::Exact)]
    pub method: GeodesicMethod,
    /// A pair to measure instead of the default Farkas list: `FROM:TO` or `NAME=FROM:TO`;
    /// repeat for several.
    #[arg(long = "pair", value_name = "SPEC")]
    pub pairs: Vec<String>,
    /// Also measure the default left/right regions (geodesic discs: area, volume).
    #[arg(long)]
    pub regions: bool,
    /// Write the measurements: .csv (`pair,from,to,geodesic,euclidean,path_length,status`) or
    /// .json (as --json, with the paths).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct SymmetryArgs {
    /// Mesh file.
    pub mesh: PathBuf,
    #[command(flatten)]
    pub landmarks: LandmarkArgs,
    /// Geodesic method for the pair distances and region discs (default exact).
    #[arg(long, value_enum, default_value_t = GeodesicMethod::Exact)]
    pub method: GeodesicMethod,
    /// Component weights, e.g. `distances=1,areas=1,volumes=1,curvedness=1,shape_index=0.5,map=1`
    /// (the defaults; name only those to change).
    #[arg(long, value_name = "NAME=W,...")]
    pub weights: Option<String>,
    /// Leave out of the map vertices whose mirror image is farther than this from the
    /// surface (mm).
    #[arg(long, default_value_t = 10.0, value_name = "MM")]
    pub cutoff: f64,
    /// Write the report (JSON).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Write the mesh with the per-vertex `asymmetry` (mm, NaN where not mapped) as PLY.
    #[arg(long, value_name = "PLY")]
    pub map_out: Option<PathBuf>,
    /// Print the report as JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct RegionsArgs {
    /// Mesh file.
    pub mesh: PathBuf,
    #[command(flatten)]
    pub estimator: CurvatureEstimatorArgs,
    /// Curvatures below this magnitude count as flat (default: 0.5 / bounding-box diagonal).
    #[arg(long)]
    pub flat: Option<f64>,
    /// Iterations of area-weighted 1-ring smoothing of the curvature before classifying.
    #[arg(long, value_name = "N", default_value_t = trimetric::regions::DEFAULT_SMOOTHING)]
    pub smooth: usize,
    /// Regions smaller than this area (mesh units², e.g. mm²) are merged into the neighbour
    /// they share the most boundary with (default: 0.1% of the mesh's area; 0: no cleanup).
    #[arg(long, value_name = "A")]
    pub min_area: Option<f64>,
    /// Write the regions: .json (every region with its vertex list, boundary loops and
    /// neighbours; usable by `krige surface --region regions:FILE:ID`) or .ply (the mesh
    /// with vertex properties `region` and `class`, coloured by class).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print a JSON summary (no per-vertex lists) instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct LandmarksArgs {
    /// Mesh file (a face scan).
    pub mesh: PathBuf,
    /// Length unit of the scan.
    #[arg(long, value_enum, default_value_t = UnitsArg::Mm)]
    pub units: UnitsArg,
    /// The scan is a statue or model not at life size: find the factor that makes it a
    /// life-size face first (several detections: slower).
    #[arg(long)]
    pub find_scale: bool,
    /// Write the landmarks as JSON
    /// (`{"units", "landmarks": {name: {"position", "vertex", "confidence"}}, "missing",
    /// "symmetry_plane"}`).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Print the landmark file (plus `frame`, `mirror_rms`, `scale`, `warnings`, `seconds`)
    /// as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Length unit of a scan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum UnitsArg {
    /// Millimetres.
    Mm,
    /// Centimetres.
    Cm,
    /// Metres.
    M,
}

impl UnitsArg {
    /// The library's unit.
    pub fn units(self) -> trimetric::face::Units {
        match self {
            UnitsArg::Mm => trimetric::face::Units::Mm,
            UnitsArg::Cm => trimetric::face::Units::Cm,
            UnitsArg::M => trimetric::face::Units::M,
        }
    }
}

/// The curvature estimator and its neighbourhood (`curvature`, `regions`).
#[derive(Debug, Args)]
pub struct CurvatureEstimatorArgs {
    /// Curvature estimator.
    #[arg(long, value_enum, default_value_t = CurvatureMethod::SectionsFit)]
    pub method: CurvatureMethod,
    /// Neighbourhood (not rusinkiewicz, taubin, cotan): ring cluster of this order, 1..=10
    /// (sections default 3, quadric and jet 2; sections-fit default: a radius adapted to the
    /// mesh's noise).
    #[arg(long, conflicts_with = "radius", value_parser = clap::value_parser!(u8).range(1..=10))]
    pub rings: Option<u8>,
    /// Neighbourhood (not rusinkiewicz, taubin, cotan): ball of this radius, in the mesh's
    /// units (> 0).
    #[arg(long, value_parser = positive)]
    pub radius: Option<f64>,
}

#[derive(Debug, Args)]
pub struct CurvatureArgs {
    /// Mesh file.
    pub mesh: PathBuf,
    #[command(flatten)]
    pub estimator: CurvatureEstimatorArgs,
    /// Polynomial degree of the fits (sections and sections-fit 2..=5, default 2 and 4; jet
    /// 2..=4, default 2; not used by the other methods).
    #[arg(long, value_parser = clap::value_parser!(u8).range(2..=5))]
    pub degree: Option<u8>,
    /// Number of cutting planes over [0, π), at least 3 (sections default 36, sections-fit
    /// 18; not used by the other methods).
    #[arg(long, value_parser = clap::value_parser!(u16).range(3..))]
    pub angles: Option<u16>,
    /// Curvatures below this magnitude count as flat (default: 0.5 / bounding-box diagonal).
    #[arg(long)]
    pub flat: Option<f64>,
    /// Write per-vertex values: .csv (`vertex,k1,k2,mean,gauss,d1x,...,d2z,class,flag`) or
    /// .ply (the same as vertex properties, coloured by class).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CurvatureMethod {
    /// The paper's normal sections: max/min of the section curvatures.
    Sections,
    /// Normal sections with Euler's formula fitted to all of them, normal refinement, chord
    /// correction and a noise-adapted radius (our successor).
    SectionsFit,
    /// Quadric fitting over a neighbourhood (as libigl principal_curvature; default 2 rings).
    Quadric,
    /// Osculating jet of degree 2..4 (Cazals-Pouget; default degree 2 over 2 rings).
    Jet,
    /// Per-face curvature tensors (Rusinkiewicz 2004).
    Rusinkiewicz,
    /// 1-ring curvature tensor (Taubin 1995).
    Taubin,
    /// Cotangent mean curvature and angle-defect Gaussian curvature (Meyer et al. 2003).
    Cotan,
}

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Mesh file (.ply, .obj, .stl, .off).
    pub mesh: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Where and how to write a mesh.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Output file; the format follows the extension (.ply, .obj, .stl, .off).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Write the text variant of the format (PLY, STL) instead of binary.
    #[arg(long)]
    pub ascii: bool,
}

#[derive(Debug, Args)]
pub struct RepairArgs {
    /// Mesh file to repair (it is never overwritten).
    pub mesh: PathBuf,
    #[command(flatten)]
    pub out: OutputArgs,
    /// Keep only the connected component with the most faces.
    #[arg(long)]
    pub largest_component: bool,
    /// Print the actions and the new report as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input mesh file.
    pub input: PathBuf,
    #[command(flatten)]
    pub out: OutputArgs,
}

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ShapeArgs {
    /// Which surface.
    #[arg(value_enum)]
    pub kind: ShapeKind,
    /// Resolution: subdivisions for spheres and ellipsoids, segments (around) for the others.
    #[arg(long, default_value_t = 4, conflicts_with = "vertices")]
    pub resolution: u32,
    /// Target vertex count instead of --resolution (the closest count the surface's
    /// generator offers; spheres and ellipsoids come in steps of 4x).
    #[arg(long)]
    pub vertices: Option<usize>,
    /// Jitter the vertices along the surface and re-triangulate (Delaunay edge flips), as
    /// on scans; needs --vertices.
    #[arg(long, requires = "vertices")]
    pub irregular: bool,
    /// Seed of --irregular and of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Gaussian noise along the vertex normals, sigma as a fraction of the mean edge length
    /// (0.01 = 1%).
    #[arg(long, conflicts_with = "noise_bbox")]
    pub noise_edge: Option<f64>,
    /// Gaussian noise along the vertex normals, sigma as a fraction of the bounding-box
    /// diagonal (0.0005 = 0.05%).
    #[arg(long)]
    pub noise_bbox: Option<f64>,
    /// Write the analytic curvature at each (clean) vertex as CSV: columns
    /// vertex,k1,k2,d1x,d1y,d1z,d2x,d2y,d2z,interior (interior 1 or 0: farther than 5 mean
    /// edges from a boundary). Positive curvature bends away from the outward normal.
    #[arg(long, value_name = "CSV")]
    pub truth_out: Option<PathBuf>,
    /// Face: write its landmarks (JSON) here.
    #[arg(long, value_name = "JSON")]
    pub landmarks_out: Option<PathBuf>,
    /// Face: add a Gaussian bump `x,y,height,sigma` (mm; x > 0 is the subject's left);
    /// repeat for several.
    #[arg(long, value_name = "X,Y,H,S", allow_hyphen_values = true)]
    pub bump: Vec<String>,
    #[command(flatten)]
    pub out: OutputArgs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ShapeKind {
    /// Sphere of radius 1 (alias: sphere).
    #[value(alias = "sphere")]
    Icosphere,
    /// Unit square in z = 0 (no curvature truth).
    Plane,
    /// Open tube of radius 1 and length 2 around z.
    Cylinder,
    /// Torus of radii 1 and 0.25 around z.
    Torus,
    /// Ellipsoid with semi-axes 1.5, 1, 0.75.
    Ellipsoid,
    /// z = 0.5 (x² − y²) over [−1, 1]².
    Saddle,
    /// z = 0.6 x² + 0.4 y² over [−1, 1]².
    Paraboloid,
    /// A synthetic, exactly mirror-symmetric face in mm (grid step 10 / resolution mm); its
    /// landmarks with --landmarks-out.
    Face,
}

#[derive(Debug, Args)]
pub struct GeodesicArgs {
    /// Mesh file.
    pub mesh: PathBuf,
    /// Source point: a vertex (`v123` or `123`) or coordinates `x,y,z` (snapped to the
    /// surface). Repeat for several sources: distances are to the nearest.
    #[arg(long = "from", required = true, allow_hyphen_values = true)]
    pub from: Vec<String>,
    /// Target point (same forms); repeat for several. Without targets the whole field is
    /// computed.
    #[arg(long = "to", allow_hyphen_values = true)]
    pub to: Vec<String>,
    /// Method.
    #[arg(long, value_enum, default_value_t = GeodesicMethod::Directions)]
    pub method: GeodesicMethod,
    /// Directions method: order of the ring cluster, 1..=3 (default 2).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u8).range(1..=3))]
    pub rings: Option<u8>,
    /// Directions method: directions per cluster edge, at least 1 (default: the continuous
    /// limit).
    #[arg(long, value_name = "N", value_parser = at_least_one)]
    pub directions: Option<u32>,
    /// Heat method: diffusion time in units of the squared mean edge length, > 0 (default 1).
    #[arg(long, value_name = "F", value_parser = positive)]
    pub time_factor: Option<f64>,
    /// Heat method: boundary condition of the heat flow (default average).
    #[arg(long, value_enum)]
    pub boundary: Option<HeatBoundary>,
    /// Heat method: the triangles its operators are built on (default intrinsic-delaunay).
    #[arg(long, value_enum)]
    pub laplacian: Option<HeatLaplacian>,
    /// Directions method: start from the exact distance within this many mean edge lengths of
    /// the sources, >= 0 (default 6; 0: the paper's start from the sources alone).
    #[arg(long, value_name = "E", value_parser = non_negative, allow_hyphen_values = true)]
    pub exact_start: Option<f64>,
    /// Refine method: Steiner points per edge, at least 1 (default 3).
    #[arg(long, value_name = "N", value_parser = at_least_one)]
    pub steiner: Option<u32>,
    /// Write the distance field: .ply (vertex property `distance`) or .csv (`vertex,distance`).
    #[arg(long)]
    pub field_out: Option<PathBuf>,
    /// Write the path(s): .json (`{"points", "length"}`), .obj (polyline) or .csv.
    #[arg(long)]
    pub path_out: Option<PathBuf>,
    /// Keep the directions/heat paths as traced down the field (the paper's back-tracing)
    /// instead of straightening them into locally shortest geodesics.
    #[arg(long)]
    pub no_shorten: bool,
    /// Print a JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum GeodesicMethod {
    /// Shortest paths along edges (Dijkstra).
    Edge,
    /// The paper's large sets of admissible directions.
    Directions,
    /// Shortest paths through Steiner points on the edges (the paper's refinement baseline).
    Refine,
    /// The exact polyhedral distance (window propagation).
    Exact,
    /// The heat method (Crane et al. 2013).
    Heat,
}

/// The triangles of the heat method's operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum HeatLaplacian {
    /// The intrinsic Delaunay triangulation of the mesh's tufted cover, rim edges included
    /// (robust on scans with slivers and ragged rims).
    IntrinsicDelaunay,
    /// The mesh's own triangles (the plain cotangent Laplacian).
    Mesh,
}

/// Boundary condition of the heat method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum HeatBoundary {
    /// Zero flux across the boundary.
    Neumann,
    /// Zero heat on the boundary.
    Dirichlet,
    /// The mean of both (Crane et al.'s recommendation).
    Average,
}

#[derive(Debug, Args)]
pub struct KrigeArgs {
    #[command(subcommand)]
    pub command: KrigeCommand,
}

#[derive(Debug, Subcommand)]
pub enum KrigeCommand {
    /// Fit a kriging model to a CSV table (header; inputs, then the output column).
    Fit(KrigeFitArgs),
    /// Predict at the points of a CSV table: columns inputs, `prediction`, `mse`.
    Predict(KrigePredictArgs),
    /// Represent a region of a mesh by a kriged height field with few parameters.
    Surface(KrigeSurfaceArgs),
}

#[derive(Debug, Args)]
pub struct KrigeFitArgs {
    /// CSV data: a header line, then rows of numbers; the last column (or `--output`) is
    /// the response, the others are inputs.
    pub data: PathBuf,
    /// The output column by name (default: the last column).
    #[arg(long = "output", value_name = "NAME")]
    pub output_column: Option<String>,
    /// Regression trend: none, 0, 1 or 2 (DACE's regpoly0/1/2).
    #[arg(long, default_value = "0")]
    pub regression: String,
    /// Correlation model.
    #[arg(long, default_value = "gauss")]
    pub correlation: String,
    /// Fixed θ: one value (isotropic) or one per input, comma-separated (expg: plus the
    /// power).
    #[arg(long, conflicts_with = "theta_bounds", value_name = "T")]
    pub theta: Option<String>,
    /// Bounds of the maximum-likelihood search for θ.
    #[arg(long, value_name = "LO,HI", default_value = "1e-4,100")]
    pub theta_bounds: String,
    /// One θ for all inputs (in the search).
    #[arg(long)]
    pub isotropic: bool,
    /// Nugget added to R's diagonal: `auto` (estimated by maximum likelihood), `dace`
    /// (DACE's (10 + m)·eps, the default with `--search boxmin`) or a value; default 100·eps.
    #[arg(long, value_name = "auto|dace|V")]
    pub nugget: Option<String>,
    /// θ search: DACE's boxmin, or multistart quasi-Newton with the likelihood gradient.
    #[arg(long, value_enum, default_value_t = KrigeSearch::Multistart)]
    pub search: KrigeSearch,
    /// Multistart: starting points.
    #[arg(long, default_value_t = 12)]
    pub starts: usize,
    /// Where to write the model (JSON).
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// Print a JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum KrigeSearch {
    /// DACE's Hooke–Jeeves-like pattern search (reproduces dacefit).
    Boxmin,
    /// Multistart projected BFGS in log θ.
    Multistart,
}

#[derive(Debug, Args)]
pub struct KrigePredictArgs {
    /// A model written by `krige fit`.
    pub model: PathBuf,
    /// CSV points: a header; the model's input columns by name, or exactly as many columns
    /// as the model has inputs.
    pub points: PathBuf,
    /// Where to write the predictions (CSV).
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// Add the gradient columns `d_prediction_d<input>`.
    #[arg(long)]
    pub gradient: bool,
    /// Leave out the `mse` column: predictions cost O(m) per point instead of O(m²).
    #[arg(long)]
    pub no_mse: bool,
}

#[derive(Debug, Args)]
pub struct KrigeSurfaceArgs {
    /// Mesh file.
    pub mesh: PathBuf,
    /// The region: `vertices:FILE` (one index per line, or CSV), `regions:FILE.json:ID`
    /// (region ID of a file written by `trimetric regions -o FILE.json`), `ball:x,y,z,r`
    /// (within Euclidean radius r of the closest surface point, connected) or
    /// `geodesic:P,r` (P is `v123` or `x,y,z`).
    #[arg(long, allow_hyphen_values = true)]
    pub region: String,
    /// Stop before the model has more than N parameters.
    #[arg(long, value_name = "N")]
    pub max_params: Option<usize>,
    /// Stop once the RMS height error is at most R (mesh units; default 0.1 without
    /// --max-params).
    #[arg(long, value_name = "R")]
    pub rms: Option<f64>,
    /// Regression trend of the height field.
    #[arg(long, default_value = "2")]
    pub regression: String,
    /// Correlation model.
    #[arg(long, default_value = "gauss")]
    pub correlation: String,
    /// Where to write the surface model (JSON).
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// Also write the region with its vertices on the model surface (.ply, .obj, ...).
    #[arg(long)]
    pub mesh_out: Option<PathBuf>,
    /// Print a JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// A number > 0 and finite (for `value_parser`).
fn positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x > 0.0 && x.is_finite() => Ok(x),
        Ok(_) => Err("must be a positive finite number".into()),
        Err(e) => Err(e.to_string()),
    }
}

/// A number >= 0 and finite (for `value_parser`).
fn non_negative(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x >= 0.0 && x.is_finite() => Ok(x),
        Ok(_) => Err("must be a finite number >= 0".into()),
        Err(e) => Err(e.to_string()),
    }
}

/// A whole number >= 1 (for `value_parser`).
fn at_least_one(text: &str) -> Result<u32, String> {
    match text.trim().parse::<u32>() {
        Ok(n) if n >= 1 => Ok(n),
        Ok(_) => Err("must be at least 1".into()),
        Err(e) => Err(e.to_string()),
    }
}
