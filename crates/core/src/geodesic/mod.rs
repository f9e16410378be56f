//! Geodesic distances and shortest paths on triangle meshes.
//!
//! Methods (see [`Method`]):
//! - [`edge`]: Dijkstra along edges, and the paper's parallel relaxation
//!   `d(s) = min_{l ∈ L(s)} {d(s + l) + |l|}` over incident edges, which converges to the same
//!   fixed point (Botkin et al. 2014, §2.1).
//! - [`exact`]: the exact polyhedral distance by window propagation, the accuracy anchor.
//! - [`heat`]: the heat method (Crane, Weischedel, Wardetzky 2013), factorisation reused across
//!   sources.
//!
//! Sources and targets are [`SurfacePoint`]s. Several sources give the distance to the nearest.
//! Vertices that no path reaches (other components) have no distance: [`DistanceField::get`]
//! returns `None` for them, never a huge number.

mod beam;
pub mod directions;
pub mod edge;
pub mod exact;
pub mod heat;
mod queue;
pub mod refine;
mod region;
pub mod shorten;
mod solve;
pub mod trace;

pub use solve::{solve, solve_unshortened, straighten, Geodesics, Method};

use crate::mesh::TriMesh;
use crate::surface_point::SurfacePoint;

/// Geodesic distance at every vertex from a set of sources.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceField {
    /// Distance per vertex; `f64::INFINITY` where no source is reachable.
    distances: Vec<f64>,
}

impl DistanceField {
    /// Wraps per-vertex distances (`f64::INFINITY` = unreachable).
    pub fn new(distances: Vec<f64>) -> Self {
        DistanceField { distances }
    }

    /// Distance at vertex `v`, or `None` when no source reaches it.
    pub fn get(&self, v: u32) -> Option<f64> {
        let d = self.distances[v as usize];
        d.is_finite().then_some(d)
    }

    /// All distances, `f64::INFINITY` where unreachable.
    pub fn as_slice(&self) -> &[f64] {
        &self.distances
    }

    /// Distances with unreachable vertices as NaN (for files, where NaN is written as
    /// "missing").
    pub fn to_nan_for_unreachable(&self) -> Vec<f64> {
        self.distances
            .iter()
            .map(|&d| if d.is_finite() { d } else { f64::NAN })
            .collect()
    }

    /// Number of vertices no source reaches.
    pub fn unreachable_count(&self) -> usize {
        self.distances.iter().filter(|d| !d.is_finite()).count()
    }

    /// The distance at a surface point by linear interpolation of the vertex values of its
    /// edge or face; `None` if a needed vertex is unreachable.
    pub fn at(&self, mesh: &TriMesh, p: SurfacePoint) -> Option<f64> {
        match p {
            SurfacePoint::Vertex(v) => self.get(v),
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = mesh.connectivity().edge_vertices(edge);
                Some(self.get(a)? * (1.0 - t) + self.get(b)? * t)
            }
            SurfacePoint::Face { face, bary } => {
                let [a, b, c] = mesh.faces()[face as usize];
                Some(self.get(a)? * bary[0] + self.get(b)? * bary[1] + self.get(c)? * bary[2])
            }
        }
    }
}

/// A path on the surface, from a target back to a source or the other way round.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfacePath {
    /// The points in order; consecutive points lie on a common face.
    pub points: Vec<SurfacePoint>,
}

impl SurfacePath {
    /// The 3-D positions of the points.
    pub fn positions(&self, mesh: &TriMesh) -> Vec<crate::Vec3> {
        self.points.iter().map(|p| p.position(mesh)).collect()
    }

    /// Length of the polyline through the points.
    pub fn length(&self, mesh: &TriMesh) -> f64 {
        self.positions(mesh)
            .windows(2)
            .map(|w| w[0].distance(w[1]))
            .sum()
    }
}
