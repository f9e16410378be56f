//! # trimetric
//!
//! Measure triangle surfaces: shortest (geodesic) paths, principal curvatures and, built on
//! them, landmarks, anthropometric distances and a left/right Symmetry Index on 3-D face and
//! body scans, plus kriging models of surface regions.
//!
//! The methods follow Botkin, Hoffmann, Mayer, Kovacs, Eder, Raith, Volf, *Application
//! oriented methods for computing shortest paths and principal curvatures on triangle
//! surfaces* (TUM, 2014), alongside the best known alternatives for comparison.
//!
//! ## Layout
//! - [`mesh`]: [`TriMesh`] (positions + triangles) and its half-edge [`mesh::Connectivity`],
//!   ring clusters, boundary loops, components.
//! - [`geometry`]: normals, areas, edge lengths, bounding box (methods on [`TriMesh`]).
//! - [`surface_point`], [`spatial`]: points on the surface and closest-point queries.
//! - [`io`]: PLY, OBJ, STL, OFF readers and writers, CSV of per-vertex values.
//! - [`validate`], [`repair`]: find what is wrong with a mesh, fix what is safe to fix.
//! - [`shapes`]: analytic test surfaces (spheres, planes, cylinders, tori, ...).
//! - [`regions`]: the surface cut into connected convex, concave, saddle and flat regions.
//! - [`face`]: face frame and mid-sagittal plane (mirror ICP), automatic Farkas landmarks,
//!   measurements between them, the Symmetry Index and asymmetry map.
//! - [`laplacian`], [`cholesky`]: cotangent operators and sparse Cholesky factors for
//!   repeated solves.
//! - [`kriging`]: DACE kriging models (fit, predict with MSE and gradients, JSON) and
//!   compact kriged models of surface regions.
//!
//! ## Conventions
//! - Geometry is `f64`, indices are `u32`.
//! - Faces are counter-clockwise seen from outside; normals point outwards.
//! - Lengths are in the units of the input file (face scans are usually millimetres).
//!
//! ```
//! let mesh = trimetric::shapes::icosphere(1.0, 3);
//! let report = trimetric::validate::validate(&mesh);
//! assert!(report.problems.is_empty());
//! assert_eq!(report.euler_characteristic, 2);
//! ```

pub mod cholesky;
pub mod curvature;
pub mod error;
pub mod face;
pub mod geodesic;
pub mod geometry;
pub mod intrinsic;
pub mod io;
pub mod kriging;
pub mod laplacian;
pub mod math;
pub mod mesh;
pub mod regions;
pub mod repair;
pub mod shapes;
pub mod spatial;
pub mod surface_point;
pub mod validate;

pub use error::{Error, Location, ParseError, Result};
pub use math::{Aabb, Vec3};
pub use mesh::TriMesh;
pub use surface_point::SurfacePoint;
