//! Tracing a path down a distance field, across faces.
//!
//! From the current surface point `s`, the next point is the minimiser of
//! `d(p) + |s − p|` over points `p` on the edges of the faces around `s`, with `d` linearly
//! interpolated along each edge — the paper's update applied at an arbitrary surface point
//! (§2.2). Each step stays inside one face, so the path lies on the surface and crosses faces
//! instead of zig-zagging along edges. When a source lies in a face around `s`, the path ends
//! with a straight step to it, so it ends exactly at the source. Works for any field (direction
//! method, heat method, edge distances).

use crate::geodesic::directions::edge_minimum;
use crate::geodesic::{DistanceField, SurfacePath};
use crate::mesh::{Connectivity, TriMesh};
use crate::surface_point::SurfacePoint;

/// Faces that contain a surface point.
fn faces_around(conn: &Connectivity, p: SurfacePoint, out: &mut Vec<u32>) {
    out.clear();
    match p {
        SurfacePoint::Vertex(v) => out.extend(conn.outgoing(v).iter().map(|&h| conn.face(h))),
        SurfacePoint::Edge { edge, .. } => {
            let h = conn.edge_halfedge(edge);
            out.push(conn.face(h));
            out.extend(conn.twin(h).map(|t| conn.face(t)));
        }
        SurfacePoint::Face { face, .. } => out.push(face),
    }
}

/// The surface point at parameter `t` along half-edge `h` (from its origin to its target).
fn point_on_halfedge(mesh: &TriMesh, h: u32, t: f64) -> Option<SurfacePoint> {
    let conn = mesh.connectivity();
    let edge = conn.edge(h)?;
    let [a, _] = conn.edge_vertices(edge);
    let t = if a == conn.origin(h) { t } else { 1.0 - t };
    Some(SurfacePoint::Edge { edge, t }.simplified(mesh, 1e-12))
}

/// A candidate next point: its field value `d(p)` and the point.
struct Step {
    value: f64,
    point: SurfacePoint,
}

/// The best step from `s` (at position `pos`) over the edges of `faces`.
fn best_step(
    mesh: &TriMesh,
    field: &DistanceField,
    faces: &[u32],
    pos: crate::Vec3,
    samples: Option<u32>,
) -> Option<Step> {
    let conn = mesh.connectivity();
    let d = field.as_slice();
    let scale = 1e-12 * (1.0 + pos.norm());
    let mut best: Option<(f64, Step)> = None;
    for &f in faces {
        for h in 3 * f..3 * f + 3 {
            let (a, b) = (conn.origin(h), conn.target(h));
            let (pa, pb) = (mesh.position(a), mesh.position(b));
            let Some((total, t)) = edge_minimum(pos, pa, pb, d[a as usize], d[b as usize], samples)
            else {
                continue;
            };
            let q = pa.lerp(pb, t);
            let step = pos.distance(q);
            if step <= scale || best.as_ref().is_some_and(|(v, _)| *v <= total) {
                continue;
            }
            let Some(point) = point_on_halfedge(mesh, h, t) else {
                continue;
            };
            best = Some((
                total,
                Step {
                    value: total - step,
                    point,
                },
            ));
        }
    }
    best.map(|(_, s)| s)
}

/// Traces from `target` down `field` to the nearest of `sources`; `None` when the target is
/// unreachable or the descent cannot reach a source.
pub fn trace_path(
    mesh: &TriMesh,
    field: &DistanceField,
    sources: &[SurfacePoint],
    target: SurfacePoint,
    samples: Option<u32>,
) -> Option<SurfacePath> {
    let conn = mesh.connectivity();
    let mut value = field.at(mesh, target)?;
    let mut current = target;
    let mut points = vec![target];
    let mut faces = Vec::new();
    let mut source_faces = Vec::new();
    let source_face_sets: Vec<Vec<u32>> = sources
        .iter()
        .map(|&s| {
            faces_around(conn, s, &mut source_faces);
            source_faces.clone()
        })
        .collect();
    let max_steps = 4 * (mesh.vertex_count() + mesh.face_count()) + 16;
    for _ in 0..max_steps {
        if sources.contains(&current) {
            return Some(SurfacePath { points });
        }
        faces_around(conn, current, &mut faces);
        let pos = current.position(mesh);
        let direct = sources
            .iter()
            .zip(&source_face_sets)
            .filter(|(_, sf)| sf.iter().any(|f| faces.contains(f)))
            .map(|(s, _)| (pos.distance(s.position(mesh)), *s))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        let step = best_step(mesh, field, &faces, pos, samples);
        let step_total = step
            .as_ref()
            .map(|s| s.value + pos.distance(s.point.position(mesh)));
        if let Some((straight, source)) = direct {
            if step_total.is_none_or(|t| straight <= t + 1e-12 * (1.0 + t)) {
                points.push(source);
                return Some(SurfacePath { points });
            }
        }
        let step = step.filter(|s| s.value < value - 1e-15 * (1.0 + value))?;
        value = step.value;
        current = step.point;
        points.push(current);
    }
    None
}
