//! Analytic curvature test bench: surfaces with known principal curvatures, meshes of them
//! (regular and irregular) with the truth at every vertex, and Gaussian noise along the normal.
//!
//! Every [`AnalyticSurface`] is described once, as an implicit function `F` (zero on the
//! surface, growing outwards) with its analytic gradient and Hessian ([`Implicit`]).
//! Everything else comes from that description through one piece of code: the normal
//! `n = ∇F / |∇F|`, the principal curvatures and directions as the eigen-pairs of the shape
//! operator `P · Hess F · P / |∇F|` (`P = I − n nᵀ`) in the tangent plane, and the closest
//! point on the surface ([`AnalyticSurface::project`]).
//!
//! Sign convention (the one of [`crate::curvature`]): a curvature is positive where the surface
//! bends away from the outward normal. A sphere with outward normals has `k = +1/r`; the height
//! field `z = a x² + b y²` with normals towards +z has `k = −2a, −2b` at the origin.
//!
//! The standard sizes ([`AnalyticSurface::SUITE`]) have bounding boxes of a few units and
//! curvature radii between about 0.25 and 4, so noise given as a fraction of the mean edge or
//! of the bounding-box diagonal means the same on every surface.
//!
//! ```
//! use trimetric::shapes::{AnalyticSurface, Layout};
//! let sphere = AnalyticSurface::Sphere { radius: 2.0 };
//! let test = sphere.mesh(2500, Layout::Irregular { seed: 1 });
//! assert_eq!(test.truth.len(), test.mesh.vertex_count());
//! assert!(test.truth.iter().all(|t| (t.k1 - 0.5).abs() < 1e-12 && (t.k2 - 0.5).abs() < 1e-12));
//! ```

use std::f64::consts::TAU;

use super::retriangulate::delaunay_flips;
use super::{
    build, cylinder, ellipsoid, icosphere, jitter_vertices, paraboloid, tangent_basis, torus,
    SplitMix64,
};
use crate::curvature::{symmetric_eigen, Class, Frame, VertexCurvature};
use crate::geometry::NormalWeighting;
use crate::math::Vec3;
use crate::mesh::TriMesh;

/// Vertices closer than this many mean edge lengths to a boundary are not
/// [`interior`](TestMesh::interior): their neighbourhoods (up to 5 rings) would be one-sided.
pub const INTERIOR_MARGIN_EDGES: f64 = 5.0;

/// Tangential jitter of [`Layout::Irregular`], as a fraction of each vertex's shortest edge:
/// below [`super::MAX_JITTER`] because torus and cylinder cells are not exactly square.
const IRREGULAR_JITTER: f64 = 0.3;

/// Iteration cap of the Newton loops in [`AnalyticSurface::project`].
const MAX_NEWTON_STEPS: usize = 100;

/// A surface with analytic principal curvatures, given by its implicit function.
///
/// Closed surfaces: sphere, torus, ellipsoid. Open ones (with a boundary): the cylinder tube
/// and the two height fields over the square `[−half_width, half_width]²`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "lowercase", tag = "kind")]
pub enum AnalyticSurface {
    /// Sphere of `radius` about the origin: `k1 = k2 = 1 / radius`.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// Open tube of `radius` around the z axis, from `z = −height/2` to `height/2`:
    /// `k1 = 1 / radius` around, `k2 = 0` along the axis.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        height: f64,
    },
    /// Torus around the z axis (tube of radius `minor` around a circle of radius `major`):
    /// `1 / minor` around the tube, `cos v / (major + minor cos v)` around the axis, so
    /// `1 / (major + minor)` on the outer and `−1 / (major − minor)` on the inner equator.
    Torus {
        /// Radius of the centre circle.
        major: f64,
        /// Radius of the tube.
        minor: f64,
    },
    /// Ellipsoid `x²/a² + y²/b² + z²/c² = 1`: at `(a, 0, 0)` the curvatures are `a / b²`
    /// and `a / c²`.
    Ellipsoid {
        /// Semi-axis along x.
        a: f64,
        /// Semi-axis along y.
        b: f64,
        /// Semi-axis along z.
        c: f64,
    },
    /// Saddle `z = a x² + b y²` with `a b < 0` over the square, normals towards +z:
    /// curvatures `−2a` and `−2b` at the origin.
    Saddle {
        /// Half the side of the square.
        half_width: f64,
        /// Coefficient of `x²`.
        a: f64,
        /// Coefficient of `y²` (opposite sign to `a`).
        b: f64,
    },
    /// Elliptic paraboloid `z = a x² + b y²` with `a b > 0` over the square, normals towards
    /// +z: curvatures `−2a` and `−2b` at the origin (a cup for `a, b > 0`).
    Paraboloid {
        /// Half the side of the square.
        half_width: f64,
        /// Coefficient of `x²`.
        a: f64,
        /// Coefficient of `y²` (same sign as `a`).
        b: f64,
    },
}

/// Value, gradient and Hessian of an implicit function at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Implicit {
    /// `F(p)`: zero on the surface, negative inside (below, for height fields).
    pub value: f64,
    /// `∇F(p)`, pointing outwards.
    pub gradient: Vec3,
    /// `Hess F(p)`, symmetric, row by row.
    pub hessian: [[f64; 3]; 3],
}

/// The analytic curvature at a point of an [`AnalyticSurface`], in our sign convention.
///
/// Where `k1 = k2` (umbilics: the whole sphere, the ellipsoid's and paraboloid's special
/// points) the directions are an arbitrary orthonormal tangent pair.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Truth {
    /// Maximal principal curvature.
    pub k1: f64,
    /// Minimal principal curvature (`k2 ≤ k1`).
    pub k2: f64,
    /// Unit tangent direction of `k1`.
    pub d1: Vec3,
    /// Unit tangent direction of `k2`, `normal × d1`.
    pub d2: Vec3,
    /// Outward unit normal.
    pub normal: Vec3,
}

impl Truth {
    /// The truth as a [`VertexCurvature`], e.g. to build a perfect estimate.
    pub fn curvature(&self) -> VertexCurvature {
        VertexCurvature {
            k1: self.k1,
            k2: self.k2,
            directions: Some([self.d1, self.d2]),
            normal: self.normal,
        }
    }

    /// The true shape class for the flatness threshold `flat` (see [`Class`]).
    pub fn class(&self, flat: f64) -> Class {
        self.curvature().class(flat)
    }
}

/// How [`AnalyticSurface::mesh`] places vertices and triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// The structured generator of the surface ([`icosphere`], [`cylinder`], [`torus`],
    /// [`ellipsoid`], [`paraboloid`]), with its documented vertex order.
    Regular,
    /// The regular mesh with every non-boundary vertex moved tangentially by a random offset
    /// (uniform in the disk of 0.3 × its shortest edge) and projected back onto the surface,
    /// then re-triangulated by Delaunay edge flips (Lawson), so that edge lengths vary and
    /// valences range over about 4 to 8, like on scans. Same vertex count and order as
    /// `Regular`; reproducible for a given `seed`.
    Irregular {
        /// Seed of the jitter.
        seed: u64,
    },
}

/// A mesh of an analytic surface with the truth at every vertex.
#[derive(Debug)]
pub struct TestMesh {
    /// The mesh; every vertex lies on the surface (up to rounding).
    pub mesh: TriMesh,
    /// The analytic curvature at each vertex's position.
    pub truth: Vec<Truth>,
    /// Whether each vertex is farther than [`INTERIOR_MARGIN_EDGES`] mean edge lengths from
    /// the surface's boundary (always true on closed surfaces). Errors are measured there.
    pub interior: Vec<bool>,
}

/// Noise amplitude relative to a mesh's size, as in the accuracy tests of the curvature issue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoiseLevel {
    /// σ as a fraction of the mean edge length (0.01 = 1% of the edge).
    EdgeFraction(f64),
    /// σ as a fraction of the bounding-box diagonal (scan-like: 0.0005 = 0.05%).
    BboxFraction(f64),
}

impl NoiseLevel {
    /// The standard deviation this level means on `mesh` (0 for a mesh without edges or
    /// vertices).
    pub fn sigma(self, mesh: &TriMesh) -> f64 {
        match self {
            NoiseLevel::EdgeFraction(f) => f * mesh.mean_edge_length(),
            NoiseLevel::BboxFraction(f) => f * mesh.bounding_box().map_or(0.0, |b| b.diagonal()),
        }
    }
}

/// `mesh` with every vertex moved along its (area-weighted) vertex normal by an independent
/// Gaussian offset of standard deviation `sigma`: the oscillating noise of scans.
///
/// Box–Muller on SplitMix64, so the result is the same on every platform for a given `seed`.
/// Faces are kept; vertices without a normal (unused ones) stay.
///
/// # Panics
/// If `sigma` is negative or not finite.
///
/// # Example
/// ```
/// use trimetric::shapes::{add_normal_noise, icosphere, NoiseLevel};
/// let clean = icosphere(1.0, 4);
/// let sigma = NoiseLevel::EdgeFraction(0.01).sigma(&clean);
/// let noisy = add_normal_noise(&clean, sigma, 7);
/// assert_eq!(noisy.faces(), clean.faces());
/// assert!(noisy.positions().iter().all(|p| (p.norm() - 1.0).abs() < 10.0 * sigma));
/// ```
pub fn add_normal_noise(mesh: &TriMesh, sigma: f64, seed: u64) -> TriMesh {
    assert!(
        sigma.is_finite() && sigma >= 0.0,
        "noise sigma must be finite and non-negative, got {sigma}"
    );
    let normals = mesh.vertex_normals(NormalWeighting::Area);
    let mut rng = SplitMix64::new(seed);
    let positions = mesh
        .positions()
        .iter()
        .zip(&normals)
        .map(|(&p, &n)| p + n * (sigma * gaussian(&mut rng)))
        .collect();
    build(positions, mesh.faces().to_vec())
}

/// A standard normal sample (Box–Muller, one of the pair).
fn gaussian(rng: &mut SplitMix64) -> f64 {
    let u = 1.0 - rng.next_f64(); // in (0, 1]: the logarithm stays finite
    let v = rng.next_f64();
    (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
}

impl AnalyticSurface {
    /// The standard test suite: sphere, cylinder, torus, ellipsoid, saddle, paraboloid, sized
    /// to bounding boxes of a few units with comparable curvature radii. The sphere, cylinder
    /// and torus have the dimensions of `trimetric shape`'s legacy meshes.
    pub const SUITE: [AnalyticSurface; 6] = [
        AnalyticSurface::Sphere { radius: 1.0 },
        AnalyticSurface::Cylinder {
            radius: 1.0,
            height: 2.0,
        },
        AnalyticSurface::Torus {
            major: 1.0,
            minor: 0.25,
        },
        AnalyticSurface::Ellipsoid {
            a: 1.5,
            b: 1.0,
            c: 0.75,
        },
        AnalyticSurface::Saddle {
            half_width: 1.0,
            a: 0.5,
            b: -0.5,
        },
        AnalyticSurface::Paraboloid {
            half_width: 1.0,
            a: 0.6,
            b: 0.4,
        },
    ];

    /// The member of [`SUITE`](Self::SUITE) with this [`name`](Self::name), if any.
    ///
    /// ```
    /// let torus = trimetric::shapes::AnalyticSurface::standard("torus").unwrap();
    /// assert_eq!(torus.name(), "torus");
    /// ```
    pub fn standard(name: &str) -> Option<AnalyticSurface> {
        Self::SUITE.into_iter().find(|s| s.name() == name)
    }

    /// Lower-case name of the kind of surface (`sphere`, `cylinder`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            AnalyticSurface::Sphere { .. } => "sphere",
            AnalyticSurface::Cylinder { .. } => "cylinder",
            AnalyticSurface::Torus { .. } => "torus",
            AnalyticSurface::Ellipsoid { .. } => "ellipsoid",
            AnalyticSurface::Saddle { .. } => "saddle",
            AnalyticSurface::Paraboloid { .. } => "paraboloid",
        }
    }

    /// Value, gradient and Hessian of the implicit function at `p`: the one description of
    /// the surface. Not finite where the torus's `F` is singular (on the z axis).
    pub fn implicit(&self, p: Vec3) -> Implicit {
        match *self {
            AnalyticSurface::Sphere { radius } => quadric(p, [1.0; 3], radius * radius),
            AnalyticSurface::Cylinder { radius, .. } => {
                quadric(p, [1.0, 1.0, 0.0], radius * radius)
            }
            AnalyticSurface::Ellipsoid { a, b, c } => {
                quadric(p, [(a * a).recip(), (b * b).recip(), (c * c).recip()], 1.0)
            }
            AnalyticSurface::Torus { major, minor } => torus_implicit(p, major, minor),
            AnalyticSurface::Saddle { a, b, .. } | AnalyticSurface::Paraboloid { a, b, .. } => {
                Implicit {
                    value: p.z - a * p.x * p.x - b * p.y * p.y,
                    gradient: Vec3::new(-2.0 * a * p.x, -2.0 * b * p.y, 1.0),
                    hessian: diagonal([-2.0 * a, -2.0 * b, 0.0]),
                }
            }
        }
    }

    /// Outward unit normal `∇F / |∇F|` at `p`.
    pub fn normal(&self, p: Vec3) -> Vec3 {
        let g = self.implicit(p).gradient;
        g / g.norm()
    }

    /// Principal curvatures and directions at `p`, a point on the surface (elsewhere: those of
    /// the level set of `F` through `p`), from the shape operator `P · Hess F · P / |∇F|`.
    ///
    /// ```
    /// use trimetric::{shapes::AnalyticSurface, Vec3};
    /// let cylinder = AnalyticSurface::Cylinder { radius: 0.5, height: 2.0 };
    /// let t = cylinder.truth(Vec3::new(0.5, 0.0, 0.3));
    /// assert!((t.k1 - 2.0).abs() < 1e-12 && t.k2.abs() < 1e-12);
    /// assert!((t.d2.z.abs() - 1.0).abs() < 1e-12); // k2 = 0 along the axis
    /// ```
    pub fn truth(&self, p: Vec3) -> Truth {
        let Implicit {
            gradient, hessian, ..
        } = self.implicit(p);
        let length = gradient.norm();
        let frame = Frame::from_normal(gradient / length);
        let form = |u: Vec3, v: Vec3| bilinear(&hessian, u, v) / length;
        let (e1, e2) = (frame.e1, frame.e2);
        let (k1, k2, theta) = symmetric_eigen(form(e1, e1), form(e1, e2), form(e2, e2));
        let d1 = frame.tangent(theta);
        Truth {
            k1,
            k2,
            d1,
            d2: frame.n.cross(d1),
            normal: frame.n,
        }
    }

    /// The closest point of the (unbounded) surface to `p`, so that the truth can be
    /// evaluated at any point near it.
    ///
    /// Newton steps along the gradient put `p` on the surface; then curvature-corrected
    /// tangential steps (Newton on the squared distance) slide it until `p` lies on its normal
    /// line, each followed by a return to the surface. Converges for points closer to the
    /// surface than its curvature radii; farther away the result is still on the surface but
    /// may be a farther foot point. Height fields and the cylinder are treated as unbounded.
    ///
    /// ```
    /// use trimetric::{shapes::AnalyticSurface, Vec3};
    /// let torus = AnalyticSurface::Torus { major: 1.0, minor: 0.25 };
    /// let q = torus.project(Vec3::new(1.3, 0.1, 0.05));
    /// assert!(torus.implicit(q).value.abs() < 1e-12);
    /// ```
    pub fn project(&self, p: Vec3) -> Vec3 {
        let tolerance = 1e-14 * (1.0 + p.norm());
        let mut x = self.onto_surface(p, tolerance);
        for _ in 0..MAX_NEWTON_STEPS {
            let Implicit {
                gradient, hessian, ..
            } = self.implicit(x);
            let length = gradient.norm();
            let n = gradient / length;
            let offset = p - x;
            let height = offset.dot(n);
            let tangential = offset - n * height;
            let step = tangential.norm();
            if step.is_nan() || step <= tolerance {
                break;
            }
            let t = tangential / step;
            let kappa = bilinear(&hessian, t, t) / length;
            x = self.onto_surface(x + tangential / (1.0 + kappa * height).max(0.5), tolerance);
        }
        x
    }

    /// `p` moved along the gradient by Newton steps on `F` until `F = 0`.
    fn onto_surface(&self, mut p: Vec3, tolerance: f64) -> Vec3 {
        for _ in 0..MAX_NEWTON_STEPS {
            let Implicit {
                value, gradient, ..
            } = self.implicit(p);
            let delta = gradient * (value / gradient.norm_squared());
            if !delta.is_finite() {
                break;
            }
            p -= delta;
            if delta.norm() <= tolerance {
                break;
            }
        }
        p
    }

    /// Distance from `p` (on the surface) to the boundary: to the rims along the cylinder's
    /// axis, to the square's sides in the xy plane for height fields; `None` on closed surfaces.
    pub fn boundary_distance(&self, p: Vec3) -> Option<f64> {
        match *self {
            AnalyticSurface::Cylinder { height, .. } => Some(0.5 * height - p.z.abs()),
            AnalyticSurface::Saddle { half_width, .. }
            | AnalyticSurface::Paraboloid { half_width, .. } => {
                Some(half_width - p.x.abs().max(p.y.abs()))
            }
            _ => None,
        }
    }

    /// A mesh of about `target_vertices` vertices (the closest count the surface's regular
    /// generator offers, at least its smallest mesh) with the truth at every vertex.
    ///
    /// Spheres and ellipsoids are icospheres (`10 · 4^s + 2` vertices, `s ≤ 11`); cylinder and
    /// torus cells and height-field cells are about square. See [`Layout`] for the irregular
    /// variant.
    ///
    /// # Panics
    /// If a parameter is invalid: a radius, semi-axis, height or half width not positive and
    /// finite, a torus without `major > minor`, a saddle without `a b < 0`, a paraboloid
    /// without `a b > 0`.
    ///
    /// # Example
    /// ```
    /// use trimetric::shapes::{AnalyticSurface, Layout};
    /// let saddle = AnalyticSurface::standard("saddle").unwrap();
    /// let test = saddle.mesh(101 * 101, Layout::Regular); // 100 × 100 cells
    /// assert_eq!(test.mesh.vertex_count(), 101 * 101);
    /// let centre = test.mesh.positions().iter().position(|p| p.norm() < 1e-9).unwrap();
    /// assert!((test.truth[centre].k1 - 1.0).abs() < 1e-12);
    /// assert!(test.interior[centre] && !test.interior[0]);
    /// ```
    pub fn mesh(&self, target_vertices: usize, layout: Layout) -> TestMesh {
        self.check();
        let regular = self.regular_mesh(target_vertices as f64);
        let mesh = match layout {
            Layout::Regular => regular,
            Layout::Irregular { seed } => self.irregular(regular, seed),
        };
        self.test_mesh(mesh)
    }

    /// Truth and interior mask of a mesh whose vertices lie on this surface (for example a
    /// legacy generator's mesh of the same dimensions).
    pub fn test_mesh(&self, mesh: TriMesh) -> TestMesh {
        let margin = INTERIOR_MARGIN_EDGES * mesh.mean_edge_length();
        let positions = mesh.positions();
        let truth = positions.iter().map(|&p| self.truth(p)).collect();
        let interior = positions
            .iter()
            .map(|&p| self.boundary_distance(p).is_none_or(|d| d > margin))
            .collect();
        TestMesh {
            mesh,
            truth,
            interior,
        }
    }

    /// Panics unless the parameters describe a valid surface (see [`mesh`](Self::mesh)).
    fn check(&self) {
        let positive = |value: f64, name: &str| {
            assert!(
                value.is_finite() && value > 0.0,
                "{} {name} must be positive and finite, got {value}",
                self.name()
            );
        };
        match *self {
            AnalyticSurface::Sphere { radius } => positive(radius, "radius"),
            AnalyticSurface::Cylinder { radius, height } => {
                positive(radius, "radius");
                positive(height, "height");
            }
            AnalyticSurface::Torus { major, minor } => {
                positive(minor, "minor radius");
                positive(major - minor, "major − minor radius");
            }
            AnalyticSurface::Ellipsoid { a, b, c } => {
                for (value, name) in [(a, "a"), (b, "b"), (c, "c")] {
                    positive(value, name);
                }
            }
            AnalyticSurface::Saddle { half_width, a, b } => {
                positive(half_width, "half_width");
                positive(-a * b, "−a b");
            }
            AnalyticSurface::Paraboloid { half_width, a, b } => {
                positive(half_width, "half_width");
                positive(a * b, "a b");
            }
        }
    }

    /// The regular generator's mesh closest to `target` vertices.
    fn regular_mesh(&self, target: f64) -> TriMesh {
        let count = |x: f64, min: f64| x.round().max(min) as usize;
        match *self {
            AnalyticSurface::Sphere { radius } => icosphere(radius, icosphere_level(target)),
            AnalyticSurface::Ellipsoid { a, b, c } => ellipsoid(a, b, c, icosphere_level(target)),
            AnalyticSurface::Cylinder { radius, height } => {
                let rows = count((target * height / (TAU * radius)).sqrt(), 1.0);
                cylinder(radius, height, count(target / (rows + 1) as f64, 3.0), rows)
            }
            AnalyticSurface::Torus { major, minor } => {
                let around_tube = count((target * minor / major).sqrt(), 3.0);
                torus(
                    major,
                    minor,
                    count(target / around_tube as f64, 3.0),
                    around_tube,
                )
            }
            AnalyticSurface::Saddle { half_width, a, b }
            | AnalyticSurface::Paraboloid { half_width, a, b } => {
                paraboloid(half_width, count(target.sqrt() - 1.0, 1.0), a, b)
            }
        }
    }

    /// `regular` jittered tangentially (boundary vertices stay) and re-triangulated.
    fn irregular(&self, regular: TriMesh, seed: u64) -> TriMesh {
        let conn = regular.connectivity();
        let boundary: Vec<bool> = (0..regular.vertex_count() as u32)
            .map(|v| conn.is_boundary_vertex(v))
            .collect();
        let (mut positions, faces) = regular.into_parts();
        jitter_vertices(
            &mut positions,
            &faces,
            IRREGULAR_JITTER,
            seed,
            |v, p| (!boundary[v]).then(|| tangent_basis(self.normal(p))),
            |p| self.project(p),
        );
        let faces = delaunay_flips(&positions, faces, |p| self.normal(p));
        build(positions, faces)
    }
}

/// The icosphere level whose vertex count `10 · 4^s + 2` is closest to `target` (in ratio).
fn icosphere_level(target: f64) -> u32 {
    let level = (((target - 2.0) / 10.0).max(1.0).log(4.0)).round();
    level.min(11.0) as u32
}

/// `Σ w_i p_i² − level`.
fn quadric(p: Vec3, w: [f64; 3], level: f64) -> Implicit {
    Implicit {
        value: w[0] * p.x * p.x + w[1] * p.y * p.y + w[2] * p.z * p.z - level,
        gradient: Vec3::new(2.0 * w[0] * p.x, 2.0 * w[1] * p.y, 2.0 * w[2] * p.z),
        hessian: diagonal(w.map(|w| 2.0 * w)),
    }
}

/// `(ρ − R)² + z² − r²` with `ρ = √(x² + y²)`: the squared distance to the centre circle
/// minus `r²`, so `|∇F| = 2r` on the surface.
fn torus_implicit(p: Vec3, major: f64, minor: f64) -> Implicit {
    let rho = p.x.hypot(p.y);
    let q = rho - major;
    let (cx, cy) = (p.x / rho, p.y / rho);
    // ∂²(q²)/∂x_i∂x_j = 2 (c_i c_j + q (δ_ij − c_i c_j) / ρ) in the xy plane.
    let s = q / rho;
    let xx = 2.0 * (cx * cx + s * cy * cy);
    let yy = 2.0 * (cy * cy + s * cx * cx);
    let xy = 2.0 * cx * cy * (1.0 - s);
    Implicit {
        value: q * q + p.z * p.z - minor * minor,
        gradient: Vec3::new(2.0 * q * cx, 2.0 * q * cy, 2.0 * p.z),
        hessian: [[xx, xy, 0.0], [xy, yy, 0.0], [0.0, 0.0, 2.0]],
    }
}

fn diagonal(d: [f64; 3]) -> [[f64; 3]; 3] {
    [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
}

/// `uᵀ H v`.
fn bilinear(h: &[[f64; 3]; 3], u: Vec3, v: Vec3) -> f64 {
    (0..3)
        .map(|i| u[i] * (h[i][0] * v.x + h[i][1] * v.y + h[i][2] * v.z))
        .sum()
}
