//! Points on a mesh surface: at a vertex, on an edge, or inside a face.

use crate::math::Vec3;
use crate::mesh::TriMesh;

/// A point on the surface of a [`TriMesh`].
///
/// Geodesic paths that cross faces are sequences of surface points; landmarks given as 3-D
/// coordinates are snapped to one with [`crate::spatial::SurfaceIndex`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SurfacePoint {
    /// Exactly at a vertex.
    Vertex(u32),
    /// On edge `edge` (an id of [`crate::mesh::Connectivity`]) at parameter `t` in [0, 1]
    /// from the first to the second of its [`edge_vertices`](crate::mesh::Connectivity::edge_vertices).
    Edge { edge: u32, t: f64 },
    /// Inside face `face` with barycentric coordinates for its three corners (summing to 1).
    Face { face: u32, bary: [f64; 3] },
}

impl SurfacePoint {
    /// Whether the point lies on the mesh's boundary (a boundary vertex or edge).
    ///
    /// # Example
    /// ```
    /// use trimetric::{shapes, SurfacePoint};
    /// let grid = shapes::plane_grid(3, 3, 1.0, 1.0);
    /// assert!(SurfacePoint::Vertex(0).on_boundary(&grid));
    /// assert!(!SurfacePoint::Face { face: 0, bary: [0.2, 0.3, 0.5] }.on_boundary(&grid));
    /// ```
    pub fn on_boundary(&self, mesh: &TriMesh) -> bool {
        let conn = mesh.connectivity();
        match *self {
            SurfacePoint::Vertex(v) => conn.is_boundary_vertex(v),
            SurfacePoint::Edge { edge, .. } => conn.is_boundary_edge(edge),
            SurfacePoint::Face { .. } => false,
        }
    }

    /// The point's position in space.
    pub fn position(&self, mesh: &TriMesh) -> Vec3 {
        match *self {
            SurfacePoint::Vertex(v) => mesh.position(v),
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = mesh.connectivity().edge_vertices(edge);
                mesh.position(a).lerp(mesh.position(b), t)
            }
            SurfacePoint::Face { face, bary } => {
                let [a, b, c] = mesh.triangle(face);
                a * bary[0] + b * bary[1] + c * bary[2]
            }
        }
    }

    /// Barycentric coordinates of the point in face `f`, or `None` when it is not on `f`.
    pub(crate) fn bary_in_face(self, mesh: &TriMesh, f: u32) -> Option<[f64; 3]> {
        let corners = mesh.faces()[f as usize];
        let corner = |v: u32| corners.iter().position(|&c| c == v);
        let mut bary = [0.0; 3];
        match self {
            SurfacePoint::Vertex(v) => bary[corner(v)?] = 1.0,
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = mesh.connectivity().edge_vertices(edge);
                bary[corner(a)?] = 1.0 - t;
                bary[corner(b)?] = t;
            }
            SurfacePoint::Face { face, bary: b } => {
                if face != f {
                    return None;
                }
                bary = b;
            }
        }
        Some(bary)
    }

    /// The same point in its simplest form: a face point with a (near-)zero barycentric
    /// coordinate becomes an edge point, and an edge point at an end becomes a vertex.
    /// Coordinates below `tol` count as zero.
    pub fn simplified(self, mesh: &TriMesh, tol: f64) -> SurfacePoint {
        match self {
            SurfacePoint::Vertex(_) => self,
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = mesh.connectivity().edge_vertices(edge);
                if t <= tol {
                    SurfacePoint::Vertex(a)
                } else if t >= 1.0 - tol {
                    SurfacePoint::Vertex(b)
                } else {
                    self
                }
            }
            SurfacePoint::Face { face, bary } => {
                let corners = mesh.faces()[face as usize];
                let nonzero: Vec<usize> = (0..3).filter(|&i| bary[i] > tol).collect();
                match nonzero.as_slice() {
                    [i] => SurfacePoint::Vertex(corners[*i]),
                    [i, j] => {
                        let conn = mesh.connectivity();
                        // Side (i, j) of the face is half-edge 3 f + i when j follows i.
                        let (from, to) = if (i + 1) % 3 == *j {
                            (*i, *j)
                        } else {
                            (*j, *i)
                        };
                        let Some(edge) = conn.edge(3 * face + from as u32) else {
                            return self;
                        };
                        let [a, _] = conn.edge_vertices(edge);
                        let s = bary[to] / (bary[from] + bary[to]);
                        let t = if a == corners[from] { s } else { 1.0 - s };
                        SurfacePoint::Edge { edge, t }
                    }
                    _ => self,
                }
            }
        }
    }
}
