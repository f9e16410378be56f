//! Rusinkiewicz's per-face curvature tensors (Rusinkiewicz, *Estimating curvatures and their
//! derivatives on triangle meshes*, 3DPVT 2004), as in trimesh2.
//!
//! Per face, in an orthonormal frame `(u, v)` of its plane, the second fundamental form `II`
//! is fitted by least squares to the three edges: `II e = Δn` for every edge vector `e` and
//! the difference `Δn` of the vertex normals along it (six equations, three unknowns). With
//! outward normals a sphere gives `II = I / r`, our sign. Each face's form is then rotated
//! into the tangent frame of each of its vertices (the face frame turned about `n_f × n_v`
//! until its normal is the vertex normal) and averaged with the vertex's mixed Voronoi area
//! in the face as weight.

use rayon::prelude::*;

use super::lsq::Lsq;
use super::voronoi::mixed_areas;
use super::{per_vertex, vertex_normals, CurvatureField, Flags, Frame, VertexCurvature};
use crate::laplacian::corner_cotangents;
use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::validate::has_repeated_index;

/// The fitted second fundamental form `[[l, m], [m, n]]` of one face in its frame.
#[derive(Clone, Copy, Debug)]
struct FaceForm {
    frame: Frame,
    form: [f64; 3],
}

/// Rusinkiewicz curvatures of every vertex (see the [module docs](self)).
pub(crate) fn estimate(mesh: &TriMesh) -> CurvatureField {
    let normals = vertex_normals(mesh);
    let cotangents = corner_cotangents(mesh);
    let forms: Vec<Option<FaceForm>> = (0..mesh.face_count() as u32)
        .into_par_iter()
        .map(|f| face_form(mesh, &normals, f))
        .collect();
    let conn = mesh.connectivity();
    per_vertex(
        mesh,
        || (),
        |_, v| {
            let flags = if conn.is_boundary_vertex(v) {
                Flags::BOUNDARY
            } else {
                Flags::empty()
            };
            let normal = normals[v as usize].normalized();
            let value = normal.and_then(|n| average(mesh, &forms, &cotangents, v, n));
            (value, flags)
        },
    )
}

/// The least-squares second fundamental form of face `f`, or `None` for a degenerate face.
fn face_form(mesh: &TriMesh, normals: &[Vec3], f: u32) -> Option<FaceForm> {
    let corners = mesh.faces()[f as usize];
    if has_repeated_index(corners) {
        return None;
    }
    let p = mesh.triangle(f);
    let n = corners.map(|c| normals[c as usize]);
    let normal = mesh.face_normal(f)?;
    let u = (p[1] - p[0]).normalized()?;
    let frame = Frame {
        e1: u,
        e2: normal.cross(u),
        n: normal,
    };
    let mut lsq = Lsq::<3>::new(3);
    for i in 0..3 {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        let [eu, ev, _] = frame.local(p[b] - p[a]);
        let [du, dv, _] = frame.local(n[b] - n[a]);
        lsq.add(&[eu, ev, 0.0], du, 1.0);
        lsq.add(&[0.0, eu, ev], dv, 1.0);
    }
    let form = lsq.solve()?;
    Some(FaceForm {
        frame,
        form: [form[0], form[1], form[2]],
    })
}

/// The Voronoi-weighted average of the forms of the faces at `v`, written in the frame of
/// the vertex normal `normal`.
fn average(
    mesh: &TriMesh,
    forms: &[Option<FaceForm>],
    cotangents: &[[f64; 3]],
    v: u32,
    normal: Vec3,
) -> Option<VertexCurvature> {
    let conn = mesh.connectivity();
    let frame = Frame::from_normal(normal);
    let (mut sum, mut total) = ([0.0; 3], 0.0);
    for &h in conn.outgoing(v) {
        let f = conn.face(h);
        let Some(face) = &forms[f as usize] else {
            continue;
        };
        let weight = mixed_areas(&mesh.triangle(f), &cotangents[f as usize])[(h % 3) as usize];
        let [l, m, n] = in_frame(face, &frame);
        sum[0] += weight * l;
        sum[1] += weight * m;
        sum[2] += weight * n;
        total += weight;
    }
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let [l, m, n] = sum.map(|x| x / total);
    frame.principal(l, m, n)
}

/// The form of `face` in the tangent frame `to`, after turning the face frame so that its
/// normal becomes `to.n` (Rusinkiewicz 2004, §3; trimesh2's `rotate_coord_sys` and
/// `proj_curv`).
fn in_frame(face: &FaceForm, to: &Frame) -> [f64; 3] {
    let (u, v) = rotate_onto(face.frame, to.n);
    let [l, m, n] = face.form;
    let form =
        |a: (f64, f64), b: (f64, f64)| l * a.0 * b.0 + m * (a.0 * b.1 + a.1 * b.0) + n * a.1 * b.1;
    let c1 = (to.e1.dot(u), to.e1.dot(v));
    let c2 = (to.e2.dot(u), to.e2.dot(v));
    [form(c1, c1), form(c1, c2), form(c2, c2)]
}

/// The tangents of `frame` rotated about `frame.n × normal` so that `frame.n` turns into
/// `normal` (both unit); reversed when the normals are opposite.
fn rotate_onto(frame: Frame, normal: Vec3) -> (Vec3, Vec3) {
    let cos = frame.n.dot(normal);
    if cos <= -1.0 {
        return (-frame.e1, -frame.e2);
    }
    let perp = normal - frame.n * cos;
    let turn = (frame.n + normal) / (1.0 + cos);
    let rotate = |t: Vec3| t - turn * t.dot(perp);
    (rotate(frame.e1), rotate(frame.e2))
}
