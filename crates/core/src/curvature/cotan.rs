//! Cotangent mean curvature and angle-defect Gaussian curvature (Meyer, Desbrun, Schröder &
//! Barr, *Discrete differential-geometry operators for triangulated 2-manifolds*, 2003).
//!
//! At vertex `i` with mixed Voronoi area `A`:
//! - the mean-curvature normal `K = 1/(2A) Σ_j (cot α_ij + cot β_ij)(x_i − x_j) = 2 H n`,
//!   so `|H| = |K| / 2`, and `H` takes the sign of `K · n` for the vertex normal `n` (a
//!   sphere with outward normals has `H > 0`);
//! - the Gaussian curvature `K_G = (2π − Σ θ_f) / A` from the angle defect;
//! - `k1,2 = H ± √max(H² − K_G, 0)`. No principal directions.
//!
//! Cotangents are the crate's regularised ones ([`crate::laplacian::corner_cotangents`]), so
//! slivers do not blow up. **Boundary and non-manifold vertices are missing** (flagged
//! [`Flags::BOUNDARY`] where on a boundary): the angle defect is not defined there and the
//! cotangent sum measures the boundary curve's curvature instead of the surface's.

use std::f64::consts::PI;

use super::voronoi::mixed_areas;
use super::{per_vertex, vertex_normals, CurvatureField, Flags, VertexCurvature};
use crate::geometry::angle_between;
use crate::laplacian::corner_cotangents;
use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::validate::has_repeated_index;

/// Sums over the faces around one vertex.
#[derive(Default)]
struct Star {
    /// `Σ (cot α + cot β)(x_i − x_j)`, twice the area times the mean-curvature normal.
    laplacian: Vec3,
    /// Mixed Voronoi area.
    area: f64,
    /// Sum of the corner angles.
    angle: f64,
}

/// Cotangent curvatures of every vertex (see the [module docs](self)).
pub(crate) fn estimate(mesh: &TriMesh) -> CurvatureField {
    let normals = vertex_normals(mesh);
    let cotangents = corner_cotangents(mesh);
    let conn = mesh.connectivity();
    per_vertex(
        mesh,
        || (),
        |_, v| {
            if conn.is_boundary_vertex(v) {
                return (None, Flags::BOUNDARY);
            }
            if !conn.is_manifold_vertex(v) {
                return (None, Flags::empty());
            }
            let star = star(mesh, &cotangents, v);
            (curvature(&star, normals[v as usize]), Flags::empty())
        },
    )
}

/// The sums of [`Star`] over the faces at `v`.
fn star(mesh: &TriMesh, cotangents: &[[f64; 3]], v: u32) -> Star {
    let conn = mesh.connectivity();
    let mut star = Star::default();
    for &h in conn.outgoing(v) {
        let f = conn.face(h);
        if has_repeated_index(mesh.faces()[f as usize]) {
            continue;
        }
        let p = mesh.triangle(f);
        let cot = &cotangents[f as usize];
        // The corner of v is the origin of h; j and k follow counter-clockwise.
        let i = (h % 3) as usize;
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        // The side i–j is opposite corner k, the side i–k opposite corner j.
        star.laplacian += (p[i] - p[j]) * cot[k] + (p[i] - p[k]) * cot[j];
        star.area += mixed_areas(&p, cot)[i];
        star.angle += angle_between(p[j] - p[i], p[k] - p[i]);
    }
    star
}

/// Principal curvatures from the sums of a star and the vertex normal; `None` without area
/// or normal.
fn curvature(star: &Star, normal: Vec3) -> Option<VertexCurvature> {
    let normal = normal.normalized()?;
    if star.area.is_nan() || star.area <= 0.0 {
        return None;
    }
    let mean_normal = star.laplacian / (2.0 * star.area);
    let mean = 0.5 * mean_normal.norm() * mean_normal.dot(normal).signum();
    let gauss = (2.0 * PI - star.angle) / star.area;
    let spread = (mean * mean - gauss).max(0.0).sqrt();
    Some(VertexCurvature {
        k1: mean + spread,
        k2: mean - spread,
        directions: None,
        normal,
    })
}
