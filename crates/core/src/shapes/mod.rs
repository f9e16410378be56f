//! Analytic test surfaces: spheres, planes, cylinders, tori, ellipsoids and height fields.
//!
//! Tests, benchmarks and examples compare computed quantities (geodesic distances,
//! curvatures, closest points) with the analytic truth, so every generator documents its
//! vertex order and parametrisation: the truth at vertex `v` can be computed from `v` alone.
//!
//! All meshes are valid by construction: faces counter-clockwise seen from outside (outward
//! normals, positive [`signed_volume`](TriMesh::signed_volume) for closed shapes), no
//! duplicate or unused vertices, no degenerate faces, manifold and consistently oriented.
//! Generators panic on arguments that cannot give such a mesh (too few segments, a
//! non-positive radius, ...), as documented per function.
//!
//! Randomised shapes use a small SplitMix64 generator seeded by the caller, so they are
//! reproducible on every platform.
//!
//! [`AnalyticSurface`] is the curvature test bench built on these generators: each surface
//! described once by an implicit function, its truth (principal curvatures and directions in
//! the sign convention of [`crate::curvature`]) at every vertex, irregular re-triangulated
//! variants ([`Layout`]) and Gaussian noise along the normal ([`add_normal_noise`]).

use std::f64::consts::{PI, TAU};
use std::ops::RangeInclusive;

use crate::math::Vec3;
use crate::mesh::{Connectivity, TriMesh};

mod analytic;
mod retriangulate;

pub use analytic::{
    add_normal_noise, AnalyticSurface, Implicit, Layout, NoiseLevel, TestMesh, Truth,
    INTERIOR_MARGIN_EDGES,
};

/// Largest `jitter` accepted by [`jittered_sphere`] and [`perturbed_plane_grid`].
///
/// Each moved vertex travels less than `jitter` times its shortest incident edge. A triangle
/// keeps its orientation while at every corner the corner and the opposite side approach each
/// other by less than the altitude there, and they approach by less than `jitter` times the
/// sum of the two sides at the corner. For grid cells (right triangles) that holds below
/// `1 / (2√2) ≈ 0.354`, for icosphere faces (angles 54° to 72°) below 0.404 (checked by the
/// tests).
pub const MAX_JITTER: f64 = 0.35;

/// Icosphere: a regular icosahedron whose faces are split into four `subdivisions` times, every
/// new vertex projected onto the sphere of `radius` about the origin.
///
/// `10 · 4^s + 2` vertices, `20 · 4^s` faces, `30 · 4^s` edges for `s = subdivisions`. The
/// first 12 vertices are the icosahedron's; the vertices added by each subdivision follow,
/// one per edge of the previous level. Every vertex `p` satisfies `|p| = radius` (up to
/// rounding), the outward normal is `p / radius` and both principal curvatures are
/// `1 / radius`. Triangles are nearly equilateral (angles between 54° and 72°).
///
/// # Panics
/// If `radius` is not positive and finite, or the mesh would exceed `u32` indices
/// (`subdivisions > 13`).
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::icosphere(2.0, 2);
/// assert_eq!(mesh.vertex_count(), 162);
/// assert_eq!(mesh.face_count(), 320);
/// assert!(mesh.positions().iter().all(|p| (p.norm() - 2.0).abs() < 1e-14));
/// ```
pub fn icosphere(radius: f64, subdivisions: u32) -> TriMesh {
    assert_positive(radius, "radius");
    let (positions, faces) = unit_icosphere(subdivisions);
    build(positions.into_iter().map(|p| p * radius).collect(), faces)
}

/// UV ("latitude–longitude") sphere of `radius` about the origin, poles on the z axis.
///
/// `rings` latitude bands (≥ 2) and `segments` longitude divisions (≥ 3). Vertex 0 is the north
/// pole `(0, 0, r)`, the last vertex (`2 + (rings − 1) · segments − 1`) the south pole
/// `(0, 0, −r)`; in between, vertex `1 + (i − 1) · segments + j` for `i` in `1..rings`, `j` in
/// `0..segments` is at polar angle `θ = π i / rings` and azimuth `φ = 2π j / segments`:
/// `r (sin θ cos φ, sin θ sin φ, cos θ)`. `2 + (rings − 1) · segments` vertices and
/// `2 · segments · (rings − 1)` faces (triangle fans at the poles, split quads between).
///
/// # Panics
/// If `rings < 2`, `segments < 3`, or `radius` is not positive and finite.
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::uv_sphere(1.0, 8, 16);
/// assert_eq!(mesh.vertex_count(), 2 + 7 * 16);
/// assert_eq!(mesh.face_count(), 2 * 16 * 7);
/// assert_eq!(mesh.position(0), trimetric::Vec3::new(0.0, 0.0, 1.0));
/// ```
pub fn uv_sphere(radius: f64, rings: usize, segments: usize) -> TriMesh {
    assert_positive(radius, "radius");
    assert!(
        rings >= 2 && segments >= 3,
        "uv_sphere needs rings >= 2 and segments >= 3"
    );
    let south = (1 + (rings - 1) * segments) as u32;
    let mut positions = vec![Vec3::new(0.0, 0.0, radius)];
    for i in 1..rings {
        let theta = PI * i as f64 / rings as f64;
        positions.extend((0..segments).map(|j| {
            let phi = TAU * j as f64 / segments as f64;
            Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ) * radius
        }));
    }
    positions.push(Vec3::new(0.0, 0.0, -radius));
    // u = θ (north to south), v = φ: θ̂ × φ̂ = r̂ points outwards.
    let faces = quad_grid_faces(rings, segments, |i, j| match i {
        0 => 0,
        _ if i == rings => south,
        _ => (1 + (i - 1) * segments + j % segments) as u32,
    });
    build(positions, faces)
}

/// An [`icosphere`] with irregular triangles: every vertex is moved tangentially by a random
/// offset shorter than `jitter` times its shortest incident edge, then projected back onto the
/// sphere, so all vertices stay exactly on the sphere of `radius` (up to rounding).
///
/// Same counts, vertex order and analytic truth (normal `p / radius`, curvatures
/// `1 / radius`) as [`icosphere`]; only positions differ. Deterministic for a given `seed`.
///
/// # Panics
/// If `jitter` is outside `[0, MAX_JITTER]` (larger moves could flip faces), or as
/// [`icosphere`].
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::jittered_sphere(1.0, 3, 0.3, 7);
/// assert_eq!(mesh.face_count(), 1280);
/// assert!(mesh.positions().iter().all(|p| (p.norm() - 1.0).abs() < 1e-14));
/// assert!(mesh.signed_volume() > 0.0);
/// ```
pub fn jittered_sphere(radius: f64, subdivisions: u32, jitter: f64, seed: u64) -> TriMesh {
    assert_positive(radius, "radius");
    let (mut positions, faces) = unit_icosphere(subdivisions);
    jitter_vertices(
        &mut positions,
        &faces,
        jitter,
        seed,
        |_, p| Some(tangent_basis(p)),
        unit,
    );
    build(positions.into_iter().map(|p| p * radius).collect(), faces)
}

/// Regular grid of `nx × ny` rectangular cells in the plane z = 0, centred on the origin:
/// `[−width/2, width/2] × [−height/2, height/2]`, normals +z.
///
/// Vertex `i + j · (nx + 1)` (`i` in `0..=nx`, `j` in `0..=ny`) is at
/// `(−width/2 + width · i/nx, −height/2 + height · j/ny, 0)`. `(nx + 1)(ny + 1)` vertices,
/// `2 nx ny` faces; every cell is split along its diagonal from `(i, j)` to `(i + 1, j + 1)`.
/// One boundary loop, Euler characteristic 1. This is [`height_field`] of `z = 0`.
///
/// # Panics
/// If `nx` or `ny` is 0, or `width` or `height` is not positive and finite.
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::plane_grid(4, 2, 2.0, 1.0);
/// assert_eq!(mesh.vertex_count(), 15);
/// assert_eq!(mesh.face_count(), 16);
/// assert!((mesh.area() - 2.0).abs() < 1e-14);
/// ```
pub fn plane_grid(nx: usize, ny: usize, width: f64, height: f64) -> TriMesh {
    assert_positive(width, "width");
    assert_positive(height, "height");
    height_field(
        nx,
        ny,
        -width / 2.0..=width / 2.0,
        -height / 2.0..=height / 2.0,
        |_, _| 0.0,
    )
}

/// A [`plane_grid`] whose interior vertices are moved in the plane by a random offset shorter
/// than `jitter` times the shorter cell side; boundary vertices stay, so the outline is still
/// the rectangle.
///
/// Same counts, vertex order and connectivity as [`plane_grid`]; all faces keep positive
/// area and +z normals. Deterministic for a given `seed`.
///
/// # Panics
/// If `jitter` is outside `[0, MAX_JITTER]`, or as [`plane_grid`].
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::perturbed_plane_grid(10, 10, 1.0, 1.0, 0.3, 1);
/// assert!((mesh.area() - 1.0).abs() < 1e-12);
/// assert!((0..100).all(|f| mesh.face_area_vector(f).z > 0.0));
/// ```
pub fn perturbed_plane_grid(
    nx: usize,
    ny: usize,
    width: f64,
    height: f64,
    jitter: f64,
    seed: u64,
) -> TriMesh {
    let (mut positions, faces) = plane_grid(nx, ny, width, height).into_parts();
    let in_plane = [Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
    let interior = |v: usize| {
        let (i, j) = (v % (nx + 1), v / (nx + 1));
        0 < i && i < nx && 0 < j && j < ny
    };
    jitter_vertices(
        &mut positions,
        &faces,
        jitter,
        seed,
        |v, _| interior(v).then_some(in_plane),
        |p| p,
    );
    build(positions, faces)
}

/// Open cylindrical tube of `radius` around the z axis, from z = −height/2 to height/2, with
/// outward normals and two boundary loops (the rims).
///
/// `segments` (≥ 3) divisions around, `rows` (≥ 1) bands along z. Vertex
/// `i + j · segments` (`i` in `0..segments`, `j` in `0..=rows`) is at
/// `(r cos φ, r sin φ, −height/2 + height · j/rows)` with `φ = 2π i / segments`.
/// `segments · (rows + 1)` vertices, `2 · segments · rows` faces, Euler characteristic 0.
/// Outward normal `(cos φ, sin φ, 0)`; principal curvatures `1 / radius` and 0.
///
/// # Panics
/// If `segments < 3`, `rows == 0`, or `radius` or `height` is not positive and finite.
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::cylinder(1.0, 2.0, 32, 4);
/// assert_eq!(mesh.vertex_count(), 32 * 5);
/// assert_eq!(mesh.connectivity().boundary_loops().len(), 2);
/// ```
pub fn cylinder(radius: f64, height: f64, segments: usize, rows: usize) -> TriMesh {
    assert_positive(radius, "radius");
    assert_positive(height, "height");
    assert!(
        segments >= 3 && rows >= 1,
        "cylinder needs segments >= 3 and rows >= 1"
    );
    let positions = (0..=rows)
        .flat_map(|j| {
            let z = lerp(-height / 2.0, height / 2.0, j as f64 / rows as f64);
            (0..segments).map(move |i| {
                let phi = TAU * i as f64 / segments as f64;
                Vec3::new(radius * phi.cos(), radius * phi.sin(), z)
            })
        })
        .collect();
    // u = φ, v = z: φ̂ × ẑ = r̂ points outwards.
    let faces = quad_grid_faces(segments, rows, |i, j| (i % segments + j * segments) as u32);
    build(positions, faces)
}

/// Torus around the z axis: tube of radius `minor` whose centre circle has radius `major`.
///
/// Angle convention: `u` goes around the z axis, `v` around the tube, `v = 0` on the outer
/// equator and `v = π/2` on top. Vertex `i · segments_minor + j` (`i` in `0..segments_major`,
/// `j` in `0..segments_minor`) is at `u = 2π i / segments_major`, `v = 2π j / segments_minor`:
/// `((R + r cos v) cos u, (R + r cos v) sin u, r sin v)`. `segments_major · segments_minor`
/// vertices, twice as many faces, Euler characteristic 0, closed.
///
/// Outward normal `(cos v cos u, cos v sin u, sin v)`; principal curvatures `1 / r` (around
/// the tube) and `cos v / (R + r cos v)` (around the axis), positive where convex, so the
/// Gaussian curvature is `cos v / (r (R + r cos v))`. Enclosed volume `2π² R r²`.
///
/// # Panics
/// If either segment count is below 3, or not `major > minor > 0` (finite).
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::torus(2.0, 0.5, 48, 24);
/// assert_eq!(mesh.vertex_count(), 48 * 24);
/// assert_eq!(mesh.connectivity().euler_characteristic(), 0);
/// let exact = 2.0 * std::f64::consts::PI.powi(2) * 2.0 * 0.25;
/// assert!((mesh.signed_volume() / exact - 1.0).abs() < 0.02);
/// ```
pub fn torus(major: f64, minor: f64, segments_major: usize, segments_minor: usize) -> TriMesh {
    assert_positive(minor, "minor radius");
    assert!(
        major.is_finite() && major > minor,
        "torus needs major > minor, got {major} and {minor}"
    );
    assert!(
        segments_major >= 3 && segments_minor >= 3,
        "torus needs at least 3 segments in both directions"
    );
    let positions = (0..segments_major)
        .flat_map(|i| {
            let u = TAU * i as f64 / segments_major as f64;
            (0..segments_minor).map(move |j| {
                let v = TAU * j as f64 / segments_minor as f64;
                let rho = major + minor * v.cos();
                Vec3::new(rho * u.cos(), rho * u.sin(), minor * v.sin())
            })
        })
        .collect();
    // ∂p/∂u × ∂p/∂v is the outward normal.
    let faces = quad_grid_faces(segments_major, segments_minor, |i, j| {
        ((i % segments_major) * segments_minor + j % segments_minor) as u32
    });
    build(positions, faces)
}

/// Ellipsoid with semi-axes `a`, `b`, `c` along x, y, z: the [`icosphere`] of radius 1 scaled
/// by `(a, b, c)`.
///
/// Same counts and vertex order as [`icosphere`]. Every vertex satisfies
/// `x²/a² + y²/b² + z²/c² = 1` (up to rounding); the outward normal is parallel to
/// `(x/a², y/b², z/c²)` and the Gaussian curvature is
/// `1 / (a² b² c² (x²/a⁴ + y²/b⁴ + z²/c⁴)²)`.
///
/// # Panics
/// If a semi-axis is not positive and finite, or as [`icosphere`].
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::ellipsoid(3.0, 2.0, 1.0, 3);
/// let level = |p: &trimetric::Vec3| (p.x / 3.0).powi(2) + (p.y / 2.0).powi(2) + p.z * p.z;
/// assert!(mesh.positions().iter().all(|p| (level(p) - 1.0).abs() < 1e-14));
/// ```
pub fn ellipsoid(a: f64, b: f64, c: f64, subdivisions: u32) -> TriMesh {
    for (axis, name) in [(a, "a"), (b, "b"), (c, "c")] {
        assert_positive(axis, name);
    }
    let (positions, faces) = unit_icosphere(subdivisions);
    build(
        positions
            .into_iter()
            .map(|p| Vec3::new(a * p.x, b * p.y, c * p.z))
            .collect(),
        faces,
    )
}

/// Saddle `z = x² − y²` over the square `[−half_width, half_width]²` with `n × n` cells,
/// normals pointing +z: the [`paraboloid`] with `a = 1`, `b = −1`. Principal curvatures at
/// the origin are `2` and `−2` (either sign convention).
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::saddle(1.0, 10);
/// assert!(mesh.positions().iter().all(|p| p.z == p.x * p.x - p.y * p.y));
/// ```
pub fn saddle(half_width: f64, n: usize) -> TriMesh {
    paraboloid(half_width, n, 1.0, -1.0)
}

/// Paraboloid `z = a x² + b y²` over the square `[−half_width, half_width]²` with `n × n`
/// cells, normals pointing +z: a [`height_field`] (see there for vertex order and the
/// curvature formulas). Principal curvatures at the origin are `2a` and `2b` when counted
/// positive towards the +z normal, as in [`height_field`]; in the convention of
/// [`crate::curvature`] and [`AnalyticSurface`] (positive away from the normal) they are
/// `−2a` and `−2b`.
///
/// # Panics
/// If `n == 0` or `half_width` is not positive and finite.
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::paraboloid(1.0, 8, 0.5, 2.0);
/// assert_eq!(mesh.vertex_count(), 81);
/// assert_eq!(mesh.position(80), trimetric::Vec3::new(1.0, 1.0, 2.5));
/// ```
pub fn paraboloid(half_width: f64, n: usize, a: f64, b: f64) -> TriMesh {
    assert_positive(half_width, "half_width");
    let range = -half_width..=half_width;
    height_field(n, n, range.clone(), range, |x, y| a * x * x + b * y * y)
}

/// Height field `z = f(x, y)` sampled on a regular grid of `nx × ny` cells over
/// `x_range × y_range`, normals pointing +z (the side `f` increases towards).
///
/// Vertex `i + j · (nx + 1)` (`i` in `0..=nx`, `j` in `0..=ny`) is at `(x_i, y_j, f(x_i, y_j))`
/// where `x_i` runs from `x_range.start()` (`i = 0`, exactly) to `x_range.end()` (`i = nx`,
/// exactly) in equal steps, and likewise `y_j`. `(nx + 1)(ny + 1)` vertices, `2 nx ny` faces,
/// each cell split along its diagonal from `(i, j)` to `(i + 1, j + 1)`.
///
/// Analytic truth for a Monge patch, with subscripts for partial derivatives and the +z
/// normal `(−f_x, −f_y, 1) / W`, `W = √(1 + f_x² + f_y²)`: Gaussian curvature
/// `(f_xx f_yy − f_xy²) / W⁴`, mean curvature
/// `((1 + f_y²) f_xx − 2 f_x f_y f_xy + (1 + f_x²) f_yy) / (2 W³)`
/// (positive where the surface bends towards +z, the normal: the opposite of the sign
/// convention of [`crate::curvature`], where these curvatures change sign).
///
/// # Panics
/// If `nx` or `ny` is 0, a range is not finite with `start < end`, or `f` gives a non-finite
/// height.
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::height_field(4, 4, 0.0..=1.0, 0.0..=2.0, |x, y| x * y);
/// assert_eq!(mesh.vertex_count(), 25);
/// assert_eq!(mesh.position(24), trimetric::Vec3::new(1.0, 2.0, 2.0));
/// ```
pub fn height_field(
    nx: usize,
    ny: usize,
    x_range: RangeInclusive<f64>,
    y_range: RangeInclusive<f64>,
    f: impl Fn(f64, f64) -> f64,
) -> TriMesh {
    assert!(
        nx >= 1 && ny >= 1,
        "height_field needs at least one cell in each direction"
    );
    for range in [&x_range, &y_range] {
        assert!(
            range.start().is_finite() && range.end().is_finite() && range.start() < range.end(),
            "height_field needs finite ranges with start < end, got {range:?}"
        );
    }
    let coordinate = |range: &RangeInclusive<f64>, k: usize, n: usize| {
        lerp(*range.start(), *range.end(), k as f64 / n as f64)
    };
    let positions = (0..=ny)
        .flat_map(|j| {
            let y = coordinate(&y_range, j, ny);
            let (x_range, f) = (&x_range, &f);
            (0..=nx).map(move |i| {
                let x = coordinate(x_range, i, nx);
                let z = f(x, y);
                assert!(
                    z.is_finite(),
                    "height_field: f({x}, {y}) = {z} is not finite"
                );
                Vec3::new(x, y, z)
            })
        })
        .collect();
    // u = x, v = y: x̂ × ŷ = ẑ.
    let faces = quad_grid_faces(nx, ny, |i, j| (i + j * (nx + 1)) as u32);
    build(positions, faces)
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny deterministic generator, statistically good
/// enough for jittering test meshes (not for cryptography). Keeps the crate free of a `rand`
/// dependency while making randomised shapes reproducible across platforms.
#[derive(Clone, Debug)]
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started from `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`, with 53 random bits.
    pub(crate) fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Positions and faces of the icosphere of radius 1 (see [`icosphere`] for the layout).
fn unit_icosphere(subdivisions: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    assert!(
        subdivisions <= 13,
        "icosphere: {subdivisions} subdivisions exceed u32 indices"
    );
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut positions: Vec<Vec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .into_iter()
    .map(|p| unit(Vec3::from(p)))
    .collect();
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        // One new vertex per edge, numbered by edge id; half-edge 3 f + i is side i of face f.
        let conn = Connectivity::new(positions.len(), &faces);
        let first = positions.len() as u32;
        let midpoints: Vec<Vec3> = (0..conn.edge_count() as u32)
            .map(|e| {
                let [a, b] = conn.edge_vertices(e);
                unit(positions[a as usize] + positions[b as usize])
            })
            .collect();
        positions.extend(midpoints);
        let mid = |h: u32| first + conn.edge(h).expect("icosphere faces have distinct corners");
        faces = (0..faces.len() as u32)
            .flat_map(|f| {
                let [a, b, c] = faces[f as usize];
                let (ab, bc, ca) = (mid(3 * f), mid(3 * f + 1), mid(3 * f + 2));
                [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
            })
            .collect();
    }
    (positions, faces)
}

/// Triangles of a `nu × nv` grid of quads whose corner `(i, j)` (`i` in `0..=nu`, `j` in
/// `0..=nv`) is vertex `index(i, j)`; `index` implements wrap-around and collapsed rows.
///
/// Quad `(i, j)` becomes `[(i, j), (i+1, j), (i+1, j+1)]` and `[(i, j), (i+1, j+1), (i, j+1)]`,
/// counter-clockwise seen from the side the `u × v` direction points to. Triangles that
/// repeat a vertex (a quad collapsed at a pole) are dropped.
fn quad_grid_faces(nu: usize, nv: usize, index: impl Fn(usize, usize) -> u32) -> Vec<[u32; 3]> {
    let mut faces = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            faces.extend(
                [[a, b, c], [a, c, d]]
                    .into_iter()
                    .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0]),
            );
        }
    }
    faces
}

/// Moves every vertex `v` for which `tangents(v, p)` gives a plane (two orthonormal
/// directions) by a random offset in it, shorter than `jitter` times the vertex's shortest
/// incident edge (measured before any move), then maps the result through `project`.
fn jitter_vertices(
    positions: &mut [Vec3],
    faces: &[[u32; 3]],
    jitter: f64,
    seed: u64,
    tangents: impl Fn(usize, Vec3) -> Option<[Vec3; 2]>,
    project: impl Fn(Vec3) -> Vec3,
) {
    assert!(
        (0.0..=MAX_JITTER).contains(&jitter),
        "jitter must be in [0, {MAX_JITTER}], got {jitter}"
    );
    let mut shortest = vec![f64::INFINITY; positions.len()];
    for face in faces {
        for i in 0..3 {
            let (a, b) = (face[i] as usize, face[(i + 1) % 3] as usize);
            let length = positions[a].distance(positions[b]);
            shortest[a] = shortest[a].min(length);
            shortest[b] = shortest[b].min(length);
        }
    }
    let mut rng = SplitMix64::new(seed);
    for (v, p) in positions.iter_mut().enumerate() {
        let Some([e1, e2]) = tangents(v, *p) else {
            continue;
        };
        // Uniform in the disk: radius ∝ √u.
        let r = jitter * shortest[v] * rng.next_f64().sqrt();
        let angle = TAU * rng.next_f64();
        *p = project(*p + e1 * (r * angle.cos()) + e2 * (r * angle.sin()));
    }
}

/// Two unit vectors that complete the unit vector `n` to a right-handed orthonormal basis
/// (Duff et al. 2017, branch-free and continuous except across z = 0).
fn tangent_basis(n: Vec3) -> [Vec3; 2] {
    let s = 1f64.copysign(n.z);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    [
        Vec3::new(1.0 + s * n.x * n.x * a, s * b, -s * n.x),
        Vec3::new(b, s + n.y * n.y * a, -n.y),
    ]
}

/// `p` scaled to length 1 (the generators never produce a zero vector here).
fn unit(p: Vec3) -> Vec3 {
    p / p.norm()
}

/// `a` at `t = 0` and `b` at `t = 1`, both exactly.
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a * (1.0 - t) + b * t
}

fn assert_positive(value: f64, name: &str) {
    assert!(
        value.is_finite() && value > 0.0,
        "{name} must be positive and finite, got {value}"
    );
}

/// The mesh of generated data, which is valid by construction.
fn build(positions: Vec<Vec3>, faces: Vec<[u32; 3]>) -> TriMesh {
    TriMesh::new(positions, faces).expect("generated meshes have valid indices")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checks what every generator promises: distinct corners with positive area, no
    /// duplicate or unused vertices, manifold and consistently oriented.
    fn assert_valid(mesh: &TriMesh) {
        let conn = mesh.connectivity();
        let scale = mesh.bounding_box().unwrap().diagonal();
        for f in 0..mesh.face_count() as u32 {
            let [a, b, c] = mesh.faces()[f as usize];
            assert!(a != b && b != c && c != a, "face {f} repeats a vertex");
            assert!(
                mesh.face_area(f) > 1e-9 * scale * scale,
                "face {f} is degenerate"
            );
        }
        for e in 0..conn.edge_count() as u32 {
            assert!(conn.edge_face_count(e) <= 2, "edge {e} is non-manifold");
            assert!(
                conn.is_consistently_oriented_edge(e),
                "edge {e} flips orientation"
            );
        }
        for v in 0..mesh.vertex_count() as u32 {
            assert!(
                conn.is_manifold_vertex(v),
                "vertex {v} is unused or non-manifold"
            );
        }
        let p = mesh.positions();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                assert!(
                    p[i].distance(p[j]) > 1e-9 * scale,
                    "vertices {i} and {j} coincide"
                );
            }
        }
    }

    /// Checks every face normal against the expected outward direction at its centroid.
    fn assert_outward(mesh: &TriMesh, outward: impl Fn(Vec3) -> Vec3) {
        for f in 0..mesh.face_count() as u32 {
            let [a, b, c] = mesh.triangle(f);
            let n = mesh.face_normal(f).unwrap();
            assert!(
                n.dot(outward((a + b + c) / 3.0)) > 0.0,
                "face {f} points inwards"
            );
        }
    }

    fn assert_closed(mesh: &TriMesh, euler: i64) {
        let conn = mesh.connectivity();
        assert_eq!(conn.euler_characteristic(), euler);
        assert!(conn.boundary_loops().is_empty());
        assert!(mesh.signed_volume() > 0.0);
    }

    #[test]
    fn icosphere_counts_orientation_and_radius() {
        for s in 0..=4 {
            let mesh = icosphere(1.5, s);
            let k = 4usize.pow(s);
            assert_eq!(mesh.vertex_count(), 10 * k + 2);
            assert_eq!(mesh.face_count(), 20 * k);
            assert_eq!(mesh.connectivity().edge_count(), 30 * k);
            if s <= 3 {
                assert_valid(&mesh);
            }
            assert_closed(&mesh, 2);
            assert_outward(&mesh, |c| c);
            assert!(mesh
                .positions()
                .iter()
                .all(|p| (p.norm() - 1.5).abs() < 1e-14));
        }
        let fine = icosphere(1.0, 5);
        let exact = 4.0 / 3.0 * PI;
        assert!(fine.signed_volume() < exact && fine.signed_volume() > 0.999 * exact);
    }

    #[test]
    fn icosphere_faces_leave_room_for_max_jitter() {
        // The sufficient no-flip condition for vertex moves below `jitter` × the shortest
        // incident edge: at every corner a, jitter · (|ab| + |ac|) < altitude from a.
        for s in 0..=6 {
            let mesh = icosphere(1.0, s);
            for f in 0..mesh.face_count() as u32 {
                let p = mesh.triangle(f);
                let double_area = mesh.face_area_vector(f).norm();
                for i in 0..3 {
                    let (a, b, c) = (p[i], p[(i + 1) % 3], p[(i + 2) % 3]);
                    let altitude = double_area / b.distance(c);
                    let margin = altitude / (a.distance(b) + a.distance(c));
                    assert!(margin > MAX_JITTER * 1.05, "level {s} face {f}: {margin}");
                }
            }
        }
    }

    #[test]
    fn uv_sphere_layout() {
        let (rings, segments) = (6, 9);
        let mesh = uv_sphere(2.0, rings, segments);
        assert_eq!(mesh.vertex_count(), 2 + (rings - 1) * segments);
        assert_eq!(mesh.face_count(), 2 * segments * (rings - 1));
        assert_valid(&mesh);
        assert_closed(&mesh, 2);
        assert_outward(&mesh, |c| c);
        assert_eq!(
            mesh.position(mesh.vertex_count() as u32 - 1),
            Vec3::new(0.0, 0.0, -2.0)
        );
        for i in 1..rings {
            for j in 0..segments {
                let (theta, phi) = (
                    PI * i as f64 / rings as f64,
                    TAU * j as f64 / segments as f64,
                );
                let p = mesh.position((1 + (i - 1) * segments + j) as u32);
                assert!((p.norm() - 2.0).abs() < 1e-14);
                assert!((p.z / 2.0 - theta.cos()).abs() < 1e-14);
                assert!((p.y.atan2(p.x).rem_euclid(TAU) - phi).abs() < 1e-12);
            }
        }
        // The smallest case is a bipyramid.
        let bipyramid = uv_sphere(1.0, 2, 3);
        assert_valid(&bipyramid);
        assert_closed(&bipyramid, 2);
    }

    #[test]
    fn jittered_sphere_stays_on_sphere_and_valid() {
        for s in 0..=5 {
            for seed in 0..4 {
                let mesh = jittered_sphere(3.0, s, MAX_JITTER, seed);
                assert_eq!(mesh.vertex_count(), 10 * 4usize.pow(s) + 2);
                assert!(mesh
                    .positions()
                    .iter()
                    .all(|p| (p.norm() - 3.0).abs() < 1e-13));
                assert_closed(&mesh, 2);
                assert_outward(&mesh, |c| c);
                assert!((0..mesh.face_count() as u32).all(|f| mesh.face_area(f) > 0.0));
            }
        }
        let small = jittered_sphere(1.0, 2, 0.3, 5);
        assert_valid(&small);
        // Deterministic, seed-dependent, and really irregular.
        assert_eq!(
            small.positions(),
            jittered_sphere(1.0, 2, 0.3, 5).positions()
        );
        assert_ne!(
            small.positions(),
            jittered_sphere(1.0, 2, 0.3, 6).positions()
        );
        let regular = icosphere(1.0, 2);
        let moved = regular
            .positions()
            .iter()
            .zip(small.positions())
            .map(|(a, b)| a.distance(*b));
        assert!(moved.fold(0.0, f64::max) > 0.01);
        let still = jittered_sphere(1.0, 2, 0.0, 5);
        let unmoved = regular
            .positions()
            .iter()
            .zip(still.positions())
            .map(|(a, b)| a.distance(*b));
        assert!(unmoved.fold(0.0, f64::max) < 1e-15);
    }

    #[test]
    fn plane_grid_layout() {
        let (nx, ny, w, h) = (5, 3, 2.0, 1.5);
        let mesh = plane_grid(nx, ny, w, h);
        assert_eq!(mesh.vertex_count(), (nx + 1) * (ny + 1));
        assert_eq!(mesh.face_count(), 2 * nx * ny);
        assert_valid(&mesh);
        let conn = mesh.connectivity();
        assert_eq!(conn.euler_characteristic(), 1);
        assert_eq!(conn.boundary_loops().len(), 1);
        assert_eq!(conn.boundary_loops()[0].len(), 2 * (nx + ny));
        assert_outward(&mesh, |_| Vec3::new(0.0, 0.0, 1.0));
        assert!((mesh.area() - w * h).abs() < 1e-14);
        for j in 0..=ny {
            for i in 0..=nx {
                let p = mesh.position((i + j * (nx + 1)) as u32);
                let x = -w / 2.0 + w * i as f64 / nx as f64;
                let y = -h / 2.0 + h * j as f64 / ny as f64;
                assert!((p - Vec3::new(x, y, 0.0)).norm() < 1e-15);
            }
        }
        let bbox = mesh.bounding_box().unwrap();
        assert_eq!(
            (bbox.min, bbox.max),
            (Vec3::new(-1.0, -0.75, 0.0), Vec3::new(1.0, 0.75, 0.0))
        );
    }

    #[test]
    fn perturbed_plane_grid_moves_only_interior_vertices() {
        let (nx, ny) = (12, 7);
        let regular = plane_grid(nx, ny, 3.0, 1.0);
        for seed in 0..20 {
            let mesh = perturbed_plane_grid(nx, ny, 3.0, 1.0, MAX_JITTER, seed);
            assert_eq!(mesh.faces(), regular.faces());
            assert_outward(&mesh, |_| Vec3::new(0.0, 0.0, 1.0));
            assert!((mesh.area() - 3.0).abs() < 1e-12);
            let spacing = (3.0 / nx as f64).min(1.0 / ny as f64);
            for (v, (a, b)) in regular.positions().iter().zip(mesh.positions()).enumerate() {
                let (i, j) = (v % (nx + 1), v / (nx + 1));
                let moved = a.distance(*b);
                assert_eq!(b.z, 0.0);
                if i == 0 || i == nx || j == 0 || j == ny {
                    assert_eq!(moved, 0.0, "boundary vertex {v} moved");
                } else {
                    assert!(moved < MAX_JITTER * spacing);
                }
            }
        }
        assert_valid(&perturbed_plane_grid(nx, ny, 3.0, 1.0, 0.2, 3));
    }

    #[test]
    fn cylinder_layout() {
        let (r, h, segments, rows) = (0.7, 2.0, 10, 4);
        let mesh = cylinder(r, h, segments, rows);
        assert_eq!(mesh.vertex_count(), segments * (rows + 1));
        assert_eq!(mesh.face_count(), 2 * segments * rows);
        assert_valid(&mesh);
        let conn = mesh.connectivity();
        assert_eq!(conn.euler_characteristic(), 0);
        let loops = conn.boundary_loops();
        assert_eq!(loops.len(), 2);
        assert!(loops.iter().all(|l| l.len() == segments));
        assert_outward(&mesh, |c| Vec3::new(c.x, c.y, 0.0));
        for j in 0..=rows {
            for i in 0..segments {
                let p = mesh.position((i + j * segments) as u32);
                let phi = TAU * i as f64 / segments as f64;
                let z = -h / 2.0 + h * j as f64 / rows as f64;
                assert!((p - Vec3::new(r * phi.cos(), r * phi.sin(), z)).norm() < 1e-15);
            }
        }
    }

    #[test]
    fn torus_layout() {
        let (major, minor, nu, nv) = (2.0, 0.6, 20, 12);
        let mesh = torus(major, minor, nu, nv);
        assert_eq!(mesh.vertex_count(), nu * nv);
        assert_eq!(mesh.face_count(), 2 * nu * nv);
        assert_valid(&mesh);
        assert_closed(&mesh, 0);
        assert_outward(&mesh, |c| {
            let centre = Vec3::new(c.x, c.y, 0.0).normalized().unwrap() * major;
            c - centre
        });
        for i in 0..nu {
            for j in 0..nv {
                let p = mesh.position((i * nv + j) as u32);
                let (u, v) = (TAU * i as f64 / nu as f64, TAU * j as f64 / nv as f64);
                let expected = Vec3::new(
                    (major + minor * v.cos()) * u.cos(),
                    (major + minor * v.cos()) * u.sin(),
                    minor * v.sin(),
                );
                assert!((p - expected).norm() < 1e-15);
            }
        }
        let fine = torus(major, minor, 200, 100);
        let exact = 2.0 * PI * PI * major * minor * minor;
        assert!((fine.signed_volume() / exact - 1.0).abs() < 1e-3);
    }

    #[test]
    fn ellipsoid_on_surface_and_outward() {
        let (a, b, c) = (3.0, 2.0, 0.5);
        let mesh = ellipsoid(a, b, c, 3);
        assert_eq!(mesh.vertex_count(), 642);
        assert_valid(&mesh);
        assert_closed(&mesh, 2);
        assert_outward(&mesh, |p| {
            Vec3::new(p.x / (a * a), p.y / (b * b), p.z / (c * c))
        });
        for p in mesh.positions() {
            let level = (p.x / a).powi(2) + (p.y / b).powi(2) + (p.z / c).powi(2);
            assert!((level - 1.0).abs() < 1e-14);
        }
        let exact = 4.0 / 3.0 * PI * a * b * c;
        let volume = ellipsoid(a, b, c, 5).signed_volume();
        assert!(volume < exact && volume > 0.999 * exact);
    }

    #[test]
    fn height_fields_on_surface_with_upward_normals() {
        let check = |mesh: &TriMesh, f: &dyn Fn(f64, f64) -> f64, n: usize| {
            assert_eq!(mesh.vertex_count(), (n + 1) * (n + 1));
            assert_eq!(mesh.face_count(), 2 * n * n);
            assert_valid(mesh);
            assert_eq!(mesh.connectivity().euler_characteristic(), 1);
            assert_eq!(mesh.connectivity().boundary_loops().len(), 1);
            assert_outward(mesh, |_| Vec3::new(0.0, 0.0, 1.0));
            assert!(mesh.positions().iter().all(|p| p.z == f(p.x, p.y)));
        };
        check(&saddle(1.5, 12), &|x, y| x * x - y * y, 12);
        check(
            &paraboloid(1.0, 9, 0.5, 2.0),
            &|x, y| 0.5 * x * x + 2.0 * y * y,
            9,
        );
        // Corners of the square are hit exactly.
        let mesh = paraboloid(0.3, 7, 1.0, 1.0);
        assert_eq!(mesh.position(0), Vec3::new(-0.3, -0.3, 0.18));
        assert_eq!(mesh.position(63), Vec3::new(0.3, 0.3, 0.18));
        let wave = height_field(8, 5, 0.0..=2.0, -1.0..=3.0, |x, y| (x + y).sin());
        assert_eq!(wave.vertex_count(), 9 * 6);
        assert_eq!(wave.position(9 * 6 - 1), Vec3::new(2.0, 3.0, 5f64.sin()));
        assert_valid(&wave);
    }

    #[test]
    #[should_panic(expected = "jitter")]
    fn too_much_jitter_panics() {
        perturbed_plane_grid(4, 4, 1.0, 1.0, 0.5, 0);
    }

    #[test]
    fn splitmix_is_deterministic_and_in_range() {
        let mut rng = SplitMix64::new(0);
        // Reference value of SplitMix64 from seed 0.
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        let samples: Vec<f64> = (0..10_000).map(|_| rng.next_f64()).collect();
        assert!(samples.iter().all(|&x| (0.0..1.0).contains(&x)));
        let mean = samples.iter().sum::<f64>() / samples.len() as f64;
        assert!((mean - 0.5).abs() < 0.02);
    }
}
