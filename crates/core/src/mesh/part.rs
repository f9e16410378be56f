//! A part of a mesh as a mesh of its own, with the maps between the two numberings, so that an
//! algorithm whose set-up costs grow with the mesh can run on the region that matters.

use super::TriMesh;
use crate::error::Result;
use crate::surface_point::SurfacePoint;

/// Marks a vertex or face of the whole mesh that is not in the part.
const ABSENT: u32 = u32::MAX;

/// The faces of a mesh whose corners all lie in a vertex set, as a [`TriMesh`], and the maps
/// between its numbering and the whole mesh's. Face corners keep their order, so barycentric
/// coordinates mean the same in both.
///
/// # Example
/// ```
/// use trimetric::mesh::Part;
/// use trimetric::{shapes, SurfacePoint};
/// let grid = shapes::plane_grid(2, 2, 1.0, 1.0); // 3 x 3 vertices
/// let part = Part::new(&grid, &[1, 2, 4, 5]).unwrap();
/// assert_eq!(part.mesh().face_count(), 2);
/// let p = part.point_in_part(&grid, SurfacePoint::Vertex(4)).unwrap();
/// assert_eq!(part.point_in_whole(&grid, p), SurfacePoint::Vertex(4));
/// assert!(part.point_in_part(&grid, SurfacePoint::Vertex(0)).is_none());
/// ```
#[derive(Clone, Debug)]
pub struct Part {
    mesh: TriMesh,
    /// Whole-mesh index of each part vertex and face.
    vertices: Vec<u32>,
    faces: Vec<u32>,
    /// Part index of each whole-mesh vertex and face, or [`ABSENT`].
    vertex_index: Vec<u32>,
    face_index: Vec<u32>,
}

impl Part {
    /// The part of `whole` on `vertices` (see [`TriMesh::submesh_with_faces`]).
    ///
    /// # Errors
    /// When a vertex does not exist.
    pub fn new(whole: &TriMesh, vertices: &[u32]) -> Result<Part> {
        let (mesh, vertices, faces) = whole.submesh_with_faces(vertices)?;
        let index = |items: &[u32], len: usize| {
            let mut index = vec![ABSENT; len];
            for (k, &i) in items.iter().enumerate() {
                index[i as usize] = k as u32;
            }
            index
        };
        Ok(Part {
            vertex_index: index(&vertices, whole.vertex_count()),
            face_index: index(&faces, whole.face_count()),
            mesh,
            vertices,
            faces,
        })
    }

    /// The part as a mesh.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The whole-mesh index of each part vertex, in part order.
    pub fn whole_vertices(&self) -> &[u32] {
        &self.vertices
    }

    /// The part index of whole-mesh vertex `v`, if the part has it.
    pub fn vertex_in_part(&self, v: u32) -> Option<u32> {
        self.vertex_index
            .get(v as usize)
            .copied()
            .filter(|&k| k != ABSENT)
    }

    /// Whole-mesh point `p` in the part's numbering, or `None` when its face is not in the
    /// part (an edge point counts as a point of the edge's first face).
    pub fn point_in_part(&self, whole: &TriMesh, p: SurfacePoint) -> Option<SurfacePoint> {
        let face = match p {
            SurfacePoint::Vertex(v) => return self.vertex_in_part(v).map(SurfacePoint::Vertex),
            SurfacePoint::Edge { edge, .. } => {
                let conn = whole.connectivity();
                conn.face(conn.edge_halfedge(edge))
            }
            SurfacePoint::Face { face, .. } => face,
        };
        let bary = p.bary_in_face(whole, face)?;
        let local = self.face_index.get(face as usize).copied()?;
        (local != ABSENT).then_some(SurfacePoint::Face { face: local, bary })
    }

    /// Part point `p` in the whole mesh's numbering (an edge point stays an edge point).
    ///
    /// # Panics
    /// If `p` names a vertex, edge or face the part does not have.
    pub fn point_in_whole(&self, whole: &TriMesh, p: SurfacePoint) -> SurfacePoint {
        match p {
            SurfacePoint::Vertex(k) => SurfacePoint::Vertex(self.vertices[k as usize]),
            SurfacePoint::Face { face, bary } => SurfacePoint::Face {
                face: self.faces[face as usize],
                bary,
            },
            SurfacePoint::Edge { edge, .. } => {
                let conn = self.mesh.connectivity();
                let face = conn.face(conn.edge_halfedge(edge));
                let bary = p
                    .bary_in_face(&self.mesh, face)
                    .expect("an edge lies on its own face");
                SurfacePoint::Face {
                    face: self.faces[face as usize],
                    bary,
                }
                .simplified(whole, 0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn points_keep_their_position_both_ways() {
        let whole = shapes::jittered_sphere(1.0, 3, 0.3, 5);
        let near: Vec<u32> = (0..whole.vertex_count() as u32)
            .filter(|&v| whole.position(v).z > 0.2)
            .collect();
        let part = Part::new(&whole, &near).unwrap();
        let conn = whole.connectivity();
        let mut checked = 0;
        for e in 0..conn.edge_count() as u32 {
            let points = [
                SurfacePoint::Edge { edge: e, t: 0.3 },
                SurfacePoint::Face {
                    face: conn.face(conn.edge_halfedge(e)),
                    bary: [0.2, 0.5, 0.3],
                },
            ];
            for p in points {
                let Some(local) = part.point_in_part(&whole, p) else {
                    continue;
                };
                let back = part.point_in_whole(&whole, local);
                assert!(p.position(&whole).distance(local.position(part.mesh())) < 1e-15);
                assert!(p.position(&whole).distance(back.position(&whole)) < 1e-15);
                checked += 1;
            }
        }
        assert!(checked > 100, "{checked}");
        // An edge point of the part is an edge point of the whole mesh.
        let pc = part.mesh().connectivity();
        for e in 0..pc.edge_count() as u32 {
            let p = SurfacePoint::Edge { edge: e, t: 0.25 };
            let SurfacePoint::Edge { edge, .. } = part.point_in_whole(&whole, p) else {
                panic!("edge {e} left its edge");
            };
            let ends = pc
                .edge_vertices(e)
                .map(|k| part.whole_vertices()[k as usize]);
            let mut whole_ends = conn.edge_vertices(edge);
            whole_ends.sort_unstable();
            let mut sorted = ends;
            sorted.sort_unstable();
            assert_eq!(sorted, whole_ends);
        }
    }
}
