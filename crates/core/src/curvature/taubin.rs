//! Taubin's curvature tensor (Taubin, *Estimating the tensor of curvature of a surface from a
//! polyhedral approximation*, ICCV 1995).
//!
//! Every edge `ij` at vertex `i` gives a directional curvature
//! `κ_ij = 2 n · (x_i − x_j) / |x_i − x_j|²` (the circle through `x_j` tangent to the plane
//! at `x_i`; positive where the surface bends away from the normal `n`) along the unit
//! tangent `T_ij`, the edge projected onto the tangent plane. The matrix
//! `M = Σ w_ij κ_ij T_ij T_ijᵀ`, with `w_ij` proportional to the area of the faces at the
//! edge and summing to 1, approximates `(1/2π)∫ κ(θ) T Tᵀ dθ`, whose eigenvalues are
//! `(3 k1 + k2)/8` and `(k1 + 3 k2)/8` with the principal directions as eigenvectors; so the
//! second fundamental form is `4 M − tr(M) I`.
//!
//! Uses the 1-ring only. At boundary vertices the directions do not cover a full circle and
//! the estimate is biased; it is kept and flagged [`Flags::BOUNDARY`].

use super::{per_vertex, vertex_normals, CurvatureField, Flags, Frame, VertexCurvature};
use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::validate::has_repeated_index;

/// Taubin curvatures of every vertex (see the [module docs](self)).
pub(crate) fn estimate(mesh: &TriMesh) -> CurvatureField {
    let normals = vertex_normals(mesh);
    let conn = mesh.connectivity();
    per_vertex(mesh, Vec::new, |edges, v| {
        let flags = if conn.is_boundary_vertex(v) {
            Flags::BOUNDARY
        } else {
            Flags::empty()
        };
        edge_weights(mesh, v, edges);
        (tensor(mesh, v, normals[v as usize], edges), flags)
    })
}

/// Fills `edges` with the neighbours of `v` and the area of the faces at each edge `v`–`j`
/// (each neighbour once).
fn edge_weights(mesh: &TriMesh, v: u32, edges: &mut Vec<(u32, f64)>) {
    let conn = mesh.connectivity();
    edges.clear();
    for &h in conn.outgoing(v) {
        let f = conn.face(h);
        if has_repeated_index(mesh.faces()[f as usize]) {
            continue;
        }
        let area = mesh.face_area(f);
        for j in [conn.target(h), conn.origin(conn.prev(h))] {
            match edges.iter_mut().find(|(w, _)| *w == j) {
                Some((_, a)) => *a += area,
                None => edges.push((j, area)),
            }
        }
    }
}

/// The curvature of `v` from its weighted edges; `None` without a normal or a positive
/// total weight.
fn tensor(mesh: &TriMesh, v: u32, normal: Vec3, edges: &[(u32, f64)]) -> Option<VertexCurvature> {
    let frame = Frame::from_normal(normal.normalized()?);
    let x = mesh.position(v);
    let (mut m, mut total) = ([0.0; 3], 0.0);
    for &(j, w) in edges {
        let d = x - mesh.position(j);
        let [tu, tv, h] = frame.local(d);
        let tangent = tu.hypot(tv);
        if !(tangent > 0.0 && w > 0.0) {
            continue;
        }
        let kappa = 2.0 * h / d.norm_squared();
        let (cu, cv) = (tu / tangent, tv / tangent);
        m[0] += w * kappa * cu * cu;
        m[1] += w * kappa * cu * cv;
        m[2] += w * kappa * cv * cv;
        total += w;
    }
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let [a, b, c] = m.map(|x| x / total);
    let trace = a + c;
    frame.principal(4.0 * a - trace, 4.0 * b, 4.0 * c - trace)
}
