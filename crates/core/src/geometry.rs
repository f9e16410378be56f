//! Geometric quantities of a [`TriMesh`]: face normals and areas, vertex normals, edge
//! lengths, bounding box, volume.
//!
//! Conventions: faces are counter-clockwise seen from outside, so the face normal
//! `(p1 − p0) × (p2 − p0)` points outwards on a consistently oriented closed mesh.
//! Degenerate faces have a zero normal and contribute nothing to vertex normals.

use rayon::prelude::*;

use crate::math::{Aabb, Vec3};
use crate::mesh::TriMesh;

/// How face normals are weighted when averaged into a vertex normal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalWeighting {
    /// Each adjacent face counts once.
    Uniform,
    /// Faces weighted by their area (the area-weighted normal of the paper's setting).
    Area,
    /// Faces weighted by their interior angle at the vertex (Thürmer & Wüthrich 1998):
    /// independent of how the neighbourhood is triangulated.
    #[default]
    Angle,
}

impl TriMesh {
    /// `(p1 − p0) × (p2 − p0)` of face `f`: the normal scaled by twice the area.
    pub fn face_area_vector(&self, f: u32) -> Vec3 {
        let [a, b, c] = self.triangle(f);
        (b - a).cross(c - a)
    }

    /// Unit normal of face `f`, or `None` for a degenerate face.
    pub fn face_normal(&self, f: u32) -> Option<Vec3> {
        self.face_area_vector(f).normalized()
    }

    /// Area of face `f`.
    pub fn face_area(&self, f: u32) -> f64 {
        0.5 * self.face_area_vector(f).norm()
    }

    /// Unit normals of all faces (zero for degenerate faces).
    pub fn face_normals(&self) -> Vec<Vec3> {
        (0..self.face_count() as u32)
            .into_par_iter()
            .map(|f| self.face_normal(f).unwrap_or(Vec3::ZERO))
            .collect()
    }

    /// Areas of all faces.
    pub fn face_areas(&self) -> Vec<f64> {
        (0..self.face_count() as u32)
            .into_par_iter()
            .map(|f| self.face_area(f))
            .collect()
    }

    /// Total surface area (faces with non-finite coordinates are skipped).
    pub fn area(&self) -> f64 {
        self.face_areas()
            .into_iter()
            .filter(|a| a.is_finite())
            .sum::<f64>()
            + 0.0
    }

    /// Interior angles of face `f` at its three corners, in radians.
    pub fn face_angles(&self, f: u32) -> [f64; 3] {
        let p = self.triangle(f);
        std::array::from_fn(|i| angle_between(p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]))
    }

    /// Unit vertex normals, the weighted average of the adjacent face normals. Vertices with
    /// no non-degenerate face get a zero vector.
    pub fn vertex_normals(&self, weighting: NormalWeighting) -> Vec<Vec3> {
        let mut sum = vec![Vec3::ZERO; self.vertex_count()];
        for f in 0..self.face_count() as u32 {
            let area_vector = self.face_area_vector(f);
            let Some(n) = area_vector.normalized() else {
                continue;
            };
            let corners = self.faces()[f as usize];
            let weights = match weighting {
                NormalWeighting::Uniform => [1.0; 3],
                NormalWeighting::Area => [0.5 * area_vector.norm(); 3],
                NormalWeighting::Angle => self.face_angles(f),
            };
            for (v, w) in corners.iter().zip(weights) {
                sum[*v as usize] += n * w;
            }
        }
        sum.into_iter()
            .map(|s| s.normalized().unwrap_or(Vec3::ZERO))
            .collect()
    }

    /// Length of edge `e` of the mesh's connectivity.
    pub fn edge_length(&self, e: u32) -> f64 {
        let [a, b] = self.connectivity().edge_vertices(e);
        self.position(a).distance(self.position(b))
    }

    /// Mean length over the undirected edges (0 for a mesh without edges).
    pub fn mean_edge_length(&self) -> f64 {
        let n = self.connectivity().edge_count();
        if n == 0 {
            return 0.0;
        }
        let total: f64 = (0..n as u32)
            .into_par_iter()
            .map(|e| self.edge_length(e))
            .filter(|l| l.is_finite())
            .sum();
        total / n as f64
    }

    /// Length of the longest undirected edge (0 for a mesh without edges): the reach of a face
    /// beyond its corners, which bounds the part of a mesh that a region of it needs.
    ///
    /// ```
    /// let grid = trimetric::shapes::plane_grid(2, 2, 1.0, 1.0);
    /// assert!((grid.longest_edge_length() - 0.5f64.hypot(0.5)).abs() < 1e-12);
    /// ```
    pub fn longest_edge_length(&self) -> f64 {
        (0..self.connectivity().edge_count() as u32)
            .into_par_iter()
            .map(|e| self.edge_length(e))
            .filter(|l| l.is_finite())
            .reduce(|| 0.0, f64::max)
    }

    /// Bounding box of the finite vertex positions, or `None` when there is none.
    pub fn bounding_box(&self) -> Option<Aabb> {
        Aabb::from_points(self.positions())
    }

    /// Signed enclosed volume (divergence theorem): positive for a closed mesh with outward
    /// normals; meaningless for open meshes.
    pub fn signed_volume(&self) -> f64 {
        (0..self.face_count() as u32)
            .map(|f| {
                let [a, b, c] = self.triangle(f);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }
}

/// Angle between two vectors in [0, π], robust for small angles.
pub fn angle_between(a: Vec3, b: Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}
