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

/// Edge points closer than this fraction of the edge to a vertex become that vertex: a
/// descent that passes next to a vertex would otherwise crawl around it in tiny steps. The
/// snap moves the path by at most this fraction of an edge.
const SNAP: f64 = 1e-4;

/// The surface point at parameter `t` along half-edge `h` (from its origin to its target).
fn point_on_halfedge(mesh: &TriMesh, h: u32, t: f64) -> Option<SurfacePoint> {
    let conn = mesh.connectivity();
    let edge = conn.edge(h)?;
    let [a, _] = conn.edge_vertices(edge);
    let t = if a == conn.origin(h) { t } else { 1.0 - t };
    Some(SurfacePoint::Edge { edge, t }.simplified(mesh, SNAP))
}

/// The lowest corner of `faces` below `value`: the fallback step when no point on an edge
/// lowers the field (a local dent of the interpolated field).
fn lowest_corner(mesh: &TriMesh, field: &DistanceField, faces: &[u32], value: f64) -> Option<Step> {
    faces
        .iter()
        .flat_map(|&f| mesh.faces()[f as usize])
        .filter_map(|v| field.get(v).map(|d| (d, v)))
        .filter(|&(d, _)| d < value)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(d, v)| Step {
            value: d,
            point: SurfacePoint::Vertex(v),
        })
}

/// A candidate next point: its field value `d(p)` and the point.
struct Step {
    value: f64,
    point: SurfacePoint,
}

/// True when the current point lies on half-edge `h` (at one of its ends or on its edge):
/// moving along that edge is not a step across a face.
fn lies_on(conn: &Connectivity, current: SurfacePoint, h: u32) -> bool {
    match current {
        SurfacePoint::Vertex(v) => conn.origin(h) == v || conn.target(h) == v,
        SurfacePoint::Edge { edge, .. } => conn.edge(h) == Some(edge),
        SurfacePoint::Face { .. } => false,
    }
}

/// The best step from `current` (at position `pos`) over the edges of `faces` it does not
/// lie on.
fn best_step(
    mesh: &TriMesh,
    field: &DistanceField,
    faces: &[u32],
    current: SurfacePoint,
    samples: Option<u32>,
) -> Option<Step> {
    let pos = current.position(mesh);
    let conn = mesh.connectivity();
    let d = field.as_slice();
    let scale = 1e-12 * (1.0 + pos.norm());
    let mut best: Option<(f64, Step)> = None;
    for &f in faces {
        for h in (3 * f..3 * f + 3).filter(|&h| !lies_on(conn, current, h)) {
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

/// The corner of `faces` nearest to the current point.
fn nearest_corner(mesh: &TriMesh, faces: &[u32], current: SurfacePoint) -> u32 {
    if let SurfacePoint::Vertex(v) = current {
        return v;
    }
    let p = current.position(mesh);
    faces
        .iter()
        .flat_map(|&f| mesh.faces()[f as usize])
        .min_by(|&a, &b| {
            p.distance(mesh.position(a))
                .total_cmp(&p.distance(mesh.position(b)))
        })
        .expect("a surface point lies on a face")
}

/// The edge path (after `start`) to the nearest vertex whose field value is below `value`,
/// by a small Dijkstra along edges; `None` if there is none within reach.
fn escape_along_edges(
    mesh: &TriMesh,
    field: &DistanceField,
    start: u32,
    value: f64,
) -> Option<Vec<u32>> {
    use std::collections::{BinaryHeap, HashMap};
    let conn = mesh.connectivity();
    let mut best: HashMap<u32, (f64, u32)> = HashMap::from([(start, (0.0, u32::MAX))]);
    let mut heap = BinaryHeap::from([crate::geodesic::edge::Entry {
        key: 0.0,
        vertex: start,
    }]);
    let mut settled = 0;
    while let Some(crate::geodesic::edge::Entry { key, vertex: u }) = heap.pop() {
        if key > best[&u].0 {
            continue;
        }
        if u != start && field.get(u).is_some_and(|d| d < value) {
            let mut path = vec![u];
            while let Some(&(_, p)) = best.get(path.last()?) {
                if p == start || p == u32::MAX {
                    break;
                }
                path.push(p);
            }
            path.reverse();
            return Some(path);
        }
        settled += 1;
        if settled > 10_000 {
            return None;
        }
        for w in conn.neighbors(u) {
            let d = key + mesh.position(u).distance(mesh.position(w));
            if best.get(&w).is_none_or(|&(old, _)| d < old) {
                best.insert(w, (d, u));
                heap.push(crate::geodesic::edge::Entry { key: d, vertex: w });
            }
        }
    }
    None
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
        let step = best_step(mesh, field, &faces, current, samples);
        let step_total = step
            .as_ref()
            .map(|s| s.value + pos.distance(s.point.position(mesh)));
        if let Some((straight, source)) = direct {
            if step_total.is_none_or(|t| straight <= t + 1e-12 * (1.0 + t)) {
                points.push(source);
                return Some(SurfacePath { points });
            }
        }
        let step = step
            .filter(|s| s.value < value - 1e-15 * (1.0 + value))
            .or_else(|| lowest_corner(mesh, field, &faces, value));
        match step {
            Some(step) => {
                value = step.value;
                current = step.point;
                points.push(current);
            }
            None => {
                // A local minimum of the interpolated field: the potential there came from a
                // longer stencil (a chord over several rings). Walk along edges to the
                // nearest vertex below it and continue from there.
                let start = nearest_corner(mesh, &faces, current);
                let detour = escape_along_edges(mesh, field, start, value)?;
                if SurfacePoint::Vertex(start) != current {
                    points.push(SurfacePoint::Vertex(start));
                }
                let last = *detour.last()?;
                points.extend(detour.iter().map(|&v| SurfacePoint::Vertex(v)));
                value = field.get(last)?;
                current = SurfacePoint::Vertex(last);
            }
        }
    }
    None
}
