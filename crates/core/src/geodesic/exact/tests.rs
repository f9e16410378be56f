use proptest::prelude::*;

use super::*;
use crate::math::Vec3;
use crate::shapes;
use crate::spatial::SurfaceIndex;

/// Distances agree to this relative error where the truth is exact (planes, cylinders).
const EXACT_REL: f64 = 1e-9;

fn vertex_field(mesh: &TriMesh, v: u32) -> DistanceField {
    exact_distances(mesh, &[SurfacePoint::Vertex(v)]).unwrap()
}

/// Largest relative error (absolute below distance 1) of `field` against `truth` over the
/// used vertices.
fn worst_error(mesh: &TriMesh, field: &DistanceField, truth: impl Fn(u32) -> f64) -> f64 {
    let conn = mesh.connectivity();
    (0..mesh.vertex_count() as u32)
        .filter(|&v| !conn.is_unused_vertex(v))
        .map(|v| {
            let (d, t) = (field.get(v).unwrap_or(f64::INFINITY), truth(v));
            (d - t).abs() / t.max(1.0)
        })
        .fold(0.0, f64::max)
}

fn euclidean_error(mesh: &TriMesh, field: &DistanceField, source: Vec3) -> f64 {
    worst_error(mesh, field, |v| mesh.position(v).distance(source))
}

/// `mesh` without the faces whose centroid satisfies `cut`.
fn without_faces(mesh: &TriMesh, cut: impl Fn(Vec3) -> bool) -> TriMesh {
    let faces = (0..mesh.face_count() as u32)
        .filter(|&f| {
            let [a, b, c] = mesh.triangle(f);
            !cut((a + b + c) / 3.0)
        })
        .map(|f| mesh.faces()[f as usize])
        .collect();
    TriMesh::new(mesh.positions().to_vec(), faces).unwrap()
}

/// An open axis-aligned rectangle `[x0, x1] × [y0, y1]` that paths may not enter.
#[derive(Clone, Copy)]
struct Obstacle {
    min: [f64; 2],
    max: [f64; 2],
}

impl Obstacle {
    fn contains(&self, p: Vec3) -> bool {
        p.x > self.min[0] && p.x < self.max[0] && p.y > self.min[1] && p.y < self.max[1]
    }

    fn corners(&self) -> [Vec3; 4] {
        let [x0, y0] = self.min;
        let [x1, y1] = self.max;
        [(x0, y0), (x1, y0), (x1, y1), (x0, y1)].map(|(x, y)| Vec3::new(x, y, 0.0))
    }

    /// True when the segment passes through the open interior (Liang–Barsky clipping).
    fn blocks(&self, a: Vec3, b: Vec3) -> bool {
        let eps = 1e-12;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let d = [b.x - a.x, b.y - a.y];
        let p = [a.x, a.y];
        for axis in 0..2 {
            let (lo, hi) = (self.min[axis] + eps, self.max[axis] - eps);
            if d[axis].abs() < 1e-300 {
                if p[axis] <= lo || p[axis] >= hi {
                    return false;
                }
                continue;
            }
            let (mut ta, mut tb) = ((lo - p[axis]) / d[axis], (hi - p[axis]) / d[axis]);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
        }
        t1 - t0 > 1e-12
    }
}

/// Shortest path length in the plane around one obstacle: Dijkstra on the visibility graph
/// of the two points and the obstacle's corners.
fn around_obstacle(obstacle: &Obstacle, a: Vec3, b: Vec3) -> f64 {
    let mut nodes = vec![a, b];
    nodes.extend(obstacle.corners());
    let mut best = vec![f64::INFINITY; nodes.len()];
    let mut done = vec![false; nodes.len()];
    best[0] = 0.0;
    for _ in 0..nodes.len() {
        let i = (0..nodes.len())
            .filter(|&i| !done[i])
            .min_by(|&i, &j| best[i].total_cmp(&best[j]))
            .unwrap();
        done[i] = true;
        for j in 0..nodes.len() {
            if !obstacle.blocks(nodes[i], nodes[j]) {
                best[j] = best[j].min(best[i] + nodes[i].distance(nodes[j]));
            }
        }
    }
    best[1]
}

/// The faces a surface point lies on.
fn faces_of(mesh: &TriMesh, p: SurfacePoint) -> Vec<u32> {
    let conn = mesh.connectivity();
    match p {
        SurfacePoint::Vertex(v) => conn.outgoing(v).iter().map(|&h| h / 3).collect(),
        SurfacePoint::Edge { edge, .. } => {
            let h = conn.edge_halfedge(edge);
            std::iter::once(h)
                .chain(conn.twin(h))
                .map(|h| h / 3)
                .collect()
        }
        SurfacePoint::Face { face, .. } => vec![face],
    }
}

/// Checks a path: it starts at `target`, ends at `source`, its points lie on the surface,
/// consecutive points share a face, and its length is the distance.
fn check_path(mesh: &TriMesh, path: &SurfacePath, target: SurfacePoint, source: SurfacePoint) {
    let index = SurfaceIndex::new(mesh);
    let diagonal = mesh.bounding_box().unwrap().diagonal();
    assert_eq!(path.points[0], target);
    assert_eq!(*path.points.last().unwrap(), source);
    for p in &path.points {
        let hit = index.closest_point(mesh, p.position(mesh)).unwrap();
        assert!(hit.distance < 1e-9 * diagonal, "{p:?} is off the surface");
    }
    for w in path.points.windows(2) {
        let (a, b) = (faces_of(mesh, w[0]), faces_of(mesh, w[1]));
        assert!(a.iter().any(|f| b.contains(f)), "{w:?} share no face");
    }
}

#[test]
fn plane_grid_distances_are_euclidean() {
    let mesh = shapes::plane_grid(30, 20, 3.0, 2.0);
    for v in [0, 200, 333, 650] {
        let field = vertex_field(&mesh, v);
        let err = euclidean_error(&mesh, &field, mesh.position(v));
        assert!(err < EXACT_REL, "source {v}: {err}");
    }
}

#[test]
fn perturbed_plane_distances_are_euclidean_from_any_kind_of_source() {
    let mesh = shapes::perturbed_plane_grid(25, 25, 1.0, 1.0, 0.3, 4);
    let conn = mesh.connectivity();
    let sources = [
        SurfacePoint::Vertex(338),
        SurfacePoint::Edge { edge: 400, t: 0.3 },
        SurfacePoint::Face {
            face: 700,
            bary: [0.2, 0.5, 0.3],
        },
        // On the boundary.
        SurfacePoint::Edge {
            edge: (0..conn.edge_count() as u32)
                .find(|&e| conn.is_boundary_edge(e))
                .unwrap(),
            t: 0.6,
        },
    ];
    for p in sources {
        let field = exact_distances(&mesh, &[p]).unwrap();
        let err = euclidean_error(&mesh, &field, p.position(&mesh));
        assert!(err < EXACT_REL, "source {p:?}: {err}");
    }
}

/// A 3 × 3 plane grid (31 × 31 vertices) with a rectangular hole off its centre.
fn holed_plane() -> (Obstacle, TriMesh) {
    let grid = shapes::plane_grid(30, 30, 3.0, 3.0);
    let hole = Obstacle {
        min: [-0.5, -0.4],
        max: [0.6, 0.5],
    };
    let mesh = without_faces(&grid, |c| hole.contains(c));
    (hole, mesh)
}

#[test]
fn a_hole_makes_paths_wrap_around_its_corners() {
    let (hole, mesh) = holed_plane();
    assert_eq!(mesh.connectivity().boundary_loops().len(), 2);
    let mut solver = ExactSolver::new(&mesh).unwrap();
    // Left of the hole, and below its lower-left corner.
    for v in [14 * 31 + 2, 31 + 3] {
        let source = mesh.position(v);
        let field = solver.distances(&[SurfacePoint::Vertex(v)]);
        let err = worst_error(&mesh, &field, |u| {
            around_obstacle(&hole, source, mesh.position(u))
        });
        assert!(err < EXACT_REL, "source {v}: {err}");
    }
}

#[test]
fn an_l_shaped_domain_bends_paths_at_the_reflex_corner() {
    let grid = shapes::plane_grid(24, 24, 2.0, 2.0);
    let quadrant = Obstacle {
        min: [0.0, 0.0],
        max: [2.0, 2.0],
    };
    let mesh = without_faces(&grid, |c| quadrant.contains(c));
    // Near the top of the upper arm: x in [-1, -11/12], y in [5/6, 11/12].
    let source = SurfacePoint::Face {
        face: 44,
        bary: [0.1, 0.3, 0.6],
    };
    let mut solver = ExactSolver::new(&mesh).unwrap();
    let field = solver.distances(&[source]);
    let p = source.position(&mesh);
    let err = worst_error(&mesh, &field, |u| {
        around_obstacle(&quadrant, p, mesh.position(u))
    });
    assert!(err < EXACT_REL, "{err}");
    let vertex_at = |x: f64, y: f64| {
        (0..mesh.vertex_count() as u32)
            .find(|&v| mesh.position(v).distance(Vec3::new(x, y, 0.0)) < 1e-12)
            .unwrap()
    };
    // The right end of the lower arm is seen from the source only round the corner (0, 0).
    let target = SurfacePoint::Vertex(vertex_at(1.0, -1.0 / 12.0));
    let path = solver.path(target).unwrap();
    check_path(&mesh, &path, target, source);
    assert!(path
        .points
        .contains(&SurfacePoint::Vertex(vertex_at(0.0, 0.0))));
    let truth = around_obstacle(&quadrant, p, target.position(&mesh));
    assert!((path.length(&mesh) - truth).abs() < 1e-9 * truth);
}

#[test]
fn cylinder_distances_equal_the_unrolled_ones() {
    let (segments, rows) = (48usize, 12usize);
    let mesh = shapes::cylinder(1.0, 2.0, segments, rows);
    let chord = 2.0 * (std::f64::consts::PI / segments as f64).sin();
    let source = 5 + 6 * segments as u32;
    let field = vertex_field(&mesh, source);
    let err = worst_error(&mesh, &field, |v| {
        let (i, j) = (v as usize % segments, v as usize / segments);
        let di = i.abs_diff(5).min(segments - i.abs_diff(5));
        let dz = 2.0 * j.abs_diff(6) as f64 / rows as f64;
        (chord * di as f64).hypot(dz)
    });
    assert!(err < EXACT_REL, "{err}");
}

/// Mean relative error against the great-circle distance on the unit sphere, from vertex 0.
fn sphere_mean_error(mesh: &TriMesh) -> f64 {
    let field = vertex_field(mesh, 0);
    let p0 = mesh.position(0);
    let errors: Vec<f64> = (1..mesh.vertex_count() as u32)
        .map(|v| {
            let truth = p0.dot(mesh.position(v)).clamp(-1.0, 1.0).acos();
            (field.get(v).unwrap() - truth).abs() / truth
        })
        .collect();
    errors.iter().sum::<f64>() / errors.len() as f64
}

#[test]
fn sphere_error_is_the_chord_error_and_shrinks_with_resolution() {
    let coarse = sphere_mean_error(&shapes::icosphere(1.0, 5));
    let fine = sphere_mean_error(&shapes::icosphere(1.0, 6));
    assert!(coarse < 4e-4, "10k vertices: {coarse}");
    assert!(fine < 0.5 * coarse, "40k vertices: {fine} vs {coarse}");
    let jittered = sphere_mean_error(&shapes::jittered_sphere(1.0, 5, 0.3, 2));
    assert!(jittered < 1e-3, "jittered: {jittered}");
}

#[test]
fn distances_are_symmetric_and_obey_the_triangle_inequality() {
    let mesh = shapes::jittered_sphere(1.0, 3, 0.3, 11);
    let samples = [0u32, 17, 99, 250, 511, 640];
    let mut solver = ExactSolver::new(&mesh).unwrap();
    let fields: Vec<DistanceField> = samples
        .iter()
        .map(|&v| solver.distances(&[SurfacePoint::Vertex(v)]))
        .collect();
    for (i, &a) in samples.iter().enumerate() {
        for (j, &b) in samples.iter().enumerate() {
            let (ab, ba) = (fields[i].get(b).unwrap(), fields[j].get(a).unwrap());
            assert!(
                (ab - ba).abs() <= 1e-9 * ab.max(1e-300),
                "{a} {b}: {ab} {ba}"
            );
            assert!(ab >= mesh.position(a).distance(mesh.position(b)) - 1e-12);
            for &c in &samples {
                let ac = fields[i].get(c).unwrap();
                let bc = fields[j].get(c).unwrap();
                assert!(ac <= ab + bc + 1e-12, "{a} {b} {c}");
            }
        }
    }
}

#[test]
fn distances_are_never_shorter_than_straight_lines() {
    let mesh = shapes::torus(2.0, 0.7, 40, 20);
    let field = vertex_field(&mesh, 3);
    let p = mesh.position(3);
    for v in 0..mesh.vertex_count() as u32 {
        assert!(field.get(v).unwrap() >= mesh.position(v).distance(p) - 1e-12);
    }
}

/// A vertex, an edge point and a face point of `shapes::saddle(1.0, 20)`.
fn saddle_sources() -> [SurfacePoint; 3] {
    [
        SurfacePoint::Vertex(30),
        SurfacePoint::Edge { edge: 500, t: 0.25 },
        SurfacePoint::Face {
            face: 300,
            bary: [0.6, 0.2, 0.2],
        },
    ]
}

#[test]
fn several_sources_give_the_minimum_of_single_sources() {
    let mesh = shapes::saddle(1.0, 20);
    let sources = saddle_sources();
    let mut solver = ExactSolver::new(&mesh).unwrap();
    let singles: Vec<DistanceField> = sources.iter().map(|&p| solver.distances(&[p])).collect();
    let all = solver.distances(&sources);
    for v in 0..mesh.vertex_count() as u32 {
        let min = singles
            .iter()
            .map(|f| f.get(v).unwrap())
            .fold(f64::MAX, f64::min);
        assert!((all.get(v).unwrap() - min).abs() <= 1e-12 * min.max(1.0));
    }
}

/// The field of a run that releases its windows, checked against one that keeps them;
/// returns the most windows each held at once.
fn released_against_kept(mesh: &TriMesh, sources: &[SurfacePoint]) -> (usize, usize) {
    let mut solver = ExactSolver::new(mesh).unwrap();
    let kept = solver.distances(sources);
    let kept_peak = solver.peak_windows();
    let released = solver.vertex_distances(sources);
    for v in 0..mesh.vertex_count() as u32 {
        match (kept.get(v), released.get(v)) {
            (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-13 * a.max(1.0), "{v}: {a} {b}"),
            (a, b) => assert_eq!(a, b, "vertex {v}"),
        }
    }
    (kept_peak, solver.peak_windows())
}

#[test]
fn releasing_windows_behind_the_front_keeps_the_field_and_saves_memory() {
    let (_, holed) = holed_plane();
    let cases = [
        (holed, vec![SurfacePoint::Vertex(14 * 31 + 2)]),
        (shapes::saddle(1.0, 20), saddle_sources().to_vec()),
        (
            shapes::torus(1.0, 0.4, 60, 24),
            vec![SurfacePoint::Vertex(7)],
        ),
        (
            shapes::jittered_sphere(1.0, 4, 0.3, 2),
            vec![SurfacePoint::Vertex(0)],
        ),
    ];
    for (mesh, sources) in &cases {
        released_against_kept(mesh, sources);
    }
    // On a 10k-vertex sphere the front holds a small part of all the windows.
    let (kept, released) =
        released_against_kept(&shapes::icosphere(1.0, 5), &[SurfacePoint::Vertex(0)]);
    assert!(
        released * 8 < kept,
        "{released} of {kept} windows held at once"
    );
}

#[test]
#[should_panic(expected = "kept no windows")]
fn queries_after_a_run_that_released_its_windows_panic() {
    let mesh = shapes::icosphere(1.0, 2);
    let mut solver = ExactSolver::new(&mesh).unwrap();
    solver.vertex_distances(&[SurfacePoint::Vertex(0)]);
    solver.distance_at(SurfacePoint::Vertex(3));
}

#[test]
fn another_component_stays_unreachable() {
    let a = shapes::icosphere(1.0, 2);
    let n = a.vertex_count() as u32;
    let (positions, faces) = a.clone().into_parts();
    let mut all_positions = positions.clone();
    all_positions.extend(positions.iter().map(|&p| p + Vec3::new(5.0, 0.0, 0.0)));
    let mut all_faces = faces.clone();
    all_faces.extend(faces.iter().map(|f| f.map(|v| v + n)));
    let mesh = TriMesh::new(all_positions, all_faces).unwrap();
    let mut solver = ExactSolver::new(&mesh).unwrap();
    let field = solver.distances(&[SurfacePoint::Vertex(3)]);
    assert_eq!(field.unreachable_count(), n as usize);
    assert!((0..n).all(|v| field.get(v).is_some()));
    assert_eq!(solver.distance_at(SurfacePoint::Vertex(n + 3)), None);
    assert!(solver.path(SurfacePoint::Vertex(n + 3)).is_none());
    let single = vertex_field(&a, 3);
    assert!((0..n).all(|v| (field.get(v).unwrap() - single.get(v).unwrap()).abs() < 1e-12));
}

#[test]
fn non_manifold_and_misoriented_meshes_are_rejected() {
    let p = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
    let fin = TriMesh::new(
        vec![
            p(0.0, 0.0, 0.0),
            p(1.0, 0.0, 0.0),
            p(0.0, 1.0, 0.0),
            p(0.0, -1.0, 0.0),
            p(0.0, 0.0, 1.0),
        ],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
    .unwrap();
    assert!(matches!(
        ExactSolver::new(&fin),
        Err(crate::Error::Topology(_))
    ));
    let flipped = TriMesh::new(
        vec![
            p(0.0, 0.0, 0.0),
            p(1.0, 0.0, 0.0),
            p(0.0, 1.0, 0.0),
            p(0.0, -1.0, 0.0),
        ],
        vec![[0, 1, 2], [0, 1, 3]],
    )
    .unwrap();
    assert!(matches!(
        ExactSolver::new(&flipped),
        Err(crate::Error::Topology(_))
    ));
}

#[test]
fn sliver_triangles_keep_planar_distances_exact() {
    // A grid whose rows are 0.1 apart except one of height 1e-7: a band of slivers.
    let ys = [0.0, 0.1, 0.2, 0.2 + 1e-7, 0.3, 0.4, 0.5];
    let nx = 12;
    let positions: Vec<Vec3> = ys
        .iter()
        .flat_map(|&y| (0..=nx).map(move |i| Vec3::new(i as f64 * 0.05, y, 0.0)))
        .collect();
    let id = |i: usize, j: usize| (i + j * (nx + 1)) as u32;
    let faces = (0..nx)
        .flat_map(|i| (0..ys.len() - 1).map(move |j| (i, j)))
        .flat_map(|(i, j)| {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            [[a, b, c], [a, c, d]]
        })
        .collect();
    let mesh = TriMesh::new(positions, faces).unwrap();
    for v in [id(3, 0), id(6, 3), id(0, 6)] {
        let field = vertex_field(&mesh, v);
        let err = euclidean_error(&mesh, &field, mesh.position(v));
        assert!(err < EXACT_REL, "source {v}: {err}");
    }
}

#[test]
fn paths_on_a_sphere_are_as_long_as_the_distance() {
    let mesh = shapes::jittered_sphere(1.0, 4, 0.3, 5);
    let source = SurfacePoint::Face {
        face: 10,
        bary: [0.3, 0.3, 0.4],
    };
    let mut solver = ExactSolver::new(&mesh).unwrap();
    solver.distances(&[source]);
    let targets = [
        SurfacePoint::Vertex(2000),
        SurfacePoint::Vertex(7),
        SurfacePoint::Edge { edge: 3000, t: 0.7 },
        SurfacePoint::Face {
            face: 4000,
            bary: [0.1, 0.1, 0.8],
        },
    ];
    for target in targets {
        let path = solver.path(target).unwrap();
        check_path(&mesh, &path, target, source);
        let d = solver.distance_at(target).unwrap();
        let len = path.length(&mesh);
        assert!(
            (len - d).abs() < 1e-6 * d,
            "{target:?}: path {len}, distance {d}"
        );
        assert!(path.points.len() > 3);
    }
}

#[test]
fn paths_around_a_hole_pass_through_its_corners() {
    let grid = shapes::plane_grid(20, 20, 2.0, 2.0);
    let hole = Obstacle {
        min: [-0.5, -0.5],
        max: [0.5, 0.5],
    };
    let mesh = without_faces(&grid, |c| hole.contains(c));
    let vertex_at = |x: f64, y: f64| {
        (0..mesh.vertex_count() as u32)
            .find(|&v| mesh.position(v).distance(Vec3::new(x, y, 0.0)) < 1e-12)
            .unwrap()
    };
    let (s, t) = (vertex_at(-0.8, 0.0), vertex_at(0.8, 0.1));
    let mut solver = ExactSolver::new(&mesh).unwrap();
    solver.distances(&[SurfacePoint::Vertex(s)]);
    let path = solver.path(SurfacePoint::Vertex(t)).unwrap();
    check_path(
        &mesh,
        &path,
        SurfacePoint::Vertex(t),
        SurfacePoint::Vertex(s),
    );
    let truth = around_obstacle(&hole, mesh.position(s), mesh.position(t));
    assert!((path.length(&mesh) - truth).abs() < 1e-9 * truth);
    for corner in [vertex_at(0.5, 0.5), vertex_at(-0.5, 0.5)] {
        assert!(path.points.contains(&SurfacePoint::Vertex(corner)));
    }
}

#[test]
fn distance_at_interior_points_is_exact_not_interpolated() {
    let mesh = shapes::perturbed_plane_grid(10, 10, 1.0, 1.0, 0.3, 8);
    let mut solver = ExactSolver::new(&mesh).unwrap();
    let source = SurfacePoint::Vertex(45);
    solver.distances(&[source]);
    let s = source.position(&mesh);
    for face in (0..200).step_by(7) {
        let p = SurfacePoint::Face {
            face,
            bary: [0.2, 0.35, 0.45],
        };
        let d = solver.distance_at(p).unwrap();
        assert!((d - p.position(&mesh).distance(s)).abs() < 1e-12);
    }
    let e = SurfacePoint::Edge { edge: 77, t: 0.4 };
    assert!((solver.distance_at(e).unwrap() - e.position(&mesh).distance(s)).abs() < 1e-12);
}

#[test]
fn a_face_point_on_a_side_gets_the_distance_of_the_edge_point() {
    // Given as a point of either face of its edge, also of the face away from the source,
    // which the shortest path does not cross.
    let mesh = shapes::perturbed_plane_grid(10, 10, 1.0, 1.0, 0.3, 8);
    let conn = mesh.connectivity();
    let source = SurfacePoint::Vertex(45);
    let mut solver = ExactSolver::new(&mesh).unwrap();
    solver.distances(&[source]);
    let s = source.position(&mesh);
    for edge in (0..conn.edge_count() as u32).step_by(5) {
        let e = SurfacePoint::Edge { edge, t: 0.3 };
        let h = conn.edge_halfedge(edge);
        for face in std::iter::once(h).chain(conn.twin(h)).map(|h| conn.face(h)) {
            let bary = e.bary_in_face(&mesh, face).unwrap();
            let p = SurfacePoint::Face { face, bary };
            let want = e.position(&mesh).distance(s);
            let d = solver.distance_at(p).unwrap();
            assert!(
                (d - want).abs() < 1e-12,
                "edge {edge} face {face}: {d} {want}"
            );
            let path = solver.path(p).unwrap();
            assert!((path.length(&mesh) - want).abs() < 1e-12);
        }
    }
}

#[test]
fn stopping_at_the_targets_gives_their_final_distances() {
    let mesh = shapes::jittered_sphere(1.0, 4, 0.2, 9);
    let mut solver = ExactSolver::new(&mesh).unwrap();
    let sources = [SurfacePoint::Vertex(12)];
    let full = solver.distances(&sources);
    let near = (0..mesh.vertex_count() as u32)
        .find(|&v| (0.4..0.6).contains(&full.get(v).unwrap()))
        .unwrap();
    let targets = [
        SurfacePoint::Vertex(near),
        SurfacePoint::Face {
            face: 90,
            bary: [0.5, 0.25, 0.25],
        },
    ];
    let at_face = solver.distance_at(targets[1]).unwrap();
    assert!(at_face < 0.6);
    let (field, touched) = solver.distances_until(&sources, &targets);
    assert!(touched < 0.2, "{touched}");
    assert_eq!(field.get(near), full.get(near));
    assert!((solver.distance_at(targets[1]).unwrap() - at_face).abs() < 1e-12);
    for v in 0..mesh.vertex_count() as u32 {
        if let Some(d) = field.get(v) {
            assert_eq!(Some(d), full.get(v));
        }
    }
    let path = solver.path(targets[0]).unwrap();
    check_path(&mesh, &path, targets[0], sources[0]);
}

/// Point-to-point runs against full runs: the same distances at the targets, exact values
/// wherever the field reports one, and paths as long as the distances.
fn point_to_point_against_full(
    mesh: &TriMesh,
    sources: &[SurfacePoint],
    targets: &[SurfacePoint],
) -> f64 {
    let mut solver = ExactSolver::new(mesh).unwrap();
    solver.distances(sources);
    let truth: Vec<f64> = targets
        .iter()
        .map(|&t| solver.distance_at(t).unwrap())
        .collect();
    let full = solver.distances(sources);
    let (field, touched) = solver.distances_until(sources, targets);
    for (&t, want) in targets.iter().zip(truth) {
        let got = solver.distance_at(t).unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.max(1.0),
            "{t:?}: {got} {want}"
        );
        let path = solver.path(t).unwrap();
        assert!((path.length(mesh) - want).abs() <= 1e-9 * want.max(1.0));
    }
    // The same query on the part of the mesh where the paths can run.
    let found = point_to_point(mesh, sources, targets).unwrap();
    for (k, &t) in targets.iter().enumerate() {
        let want = solver.distance_at(t).unwrap();
        let got = found.distances[k].unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.max(1.0),
            "part {t:?}: {got} {want}"
        );
        let path = found.paths[k].as_ref().unwrap();
        let source = *solver.path(t).unwrap().points.last().unwrap();
        check_path(mesh, path, t, source);
        assert!((path.length(mesh) - want).abs() <= 1e-9 * want.max(1.0));
    }
    assert!(
        found.touched_fraction <= 1.01 * touched,
        "{} {touched}",
        found.touched_fraction
    );
    for v in 0..mesh.vertex_count() as u32 {
        for d in [field.get(v), found.field.get(v)].into_iter().flatten() {
            let want = full.get(v).unwrap();
            assert!(
                (d - want).abs() <= 1e-12 * want.max(1.0),
                "vertex {v}: {d} {want}"
            );
        }
    }
    touched
}

#[test]
fn point_to_point_runs_search_only_where_the_paths_can_run() {
    let (_, holed) = holed_plane();
    // From the left of the hole to its right: the paths bend at its corners.
    let (left, right) = (14 * 31 + 2, 15 * 31 + 28);
    point_to_point_against_full(
        &holed,
        &[SurfacePoint::Vertex(left)],
        &[SurfacePoint::Vertex(right)],
    );
    // Along a grid line the edge path is the geodesic: the region shrinks to the segment.
    point_to_point_against_full(
        &shapes::plane_grid(30, 30, 3.0, 3.0),
        &[SurfacePoint::Vertex(10 * 31 + 2)],
        &[SurfacePoint::Vertex(10 * 31 + 27)],
    );
    let torus = shapes::torus(1.0, 0.4, 60, 24);
    point_to_point_against_full(
        &torus,
        &[SurfacePoint::Vertex(7), SurfacePoint::Vertex(700)],
        &[
            SurfacePoint::Vertex(300),
            SurfacePoint::Edge { edge: 2000, t: 0.3 },
        ],
    );
    // A short hop on a 10k-vertex sphere touches a sliver of it.
    let sphere = shapes::icosphere(1.0, 5);
    let near = (0..sphere.vertex_count() as u32)
        .find(|&v| (0.25..0.3).contains(&sphere.position(v).distance(sphere.position(0))))
        .unwrap();
    let touched = point_to_point_against_full(
        &sphere,
        &[SurfacePoint::Vertex(0)],
        &[SurfacePoint::Vertex(near)],
    );
    assert!(touched < 0.01, "{touched}");
}

fn rotation(axis: Vec3, angle: f64) -> impl Fn(Vec3) -> Vec3 {
    let k = axis.normalized().unwrap();
    let (sin, cos) = angle.sin_cos();
    move |v: Vec3| v * cos + k.cross(v) * sin + k * (k.dot(v) * (1.0 - cos))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn rigid_motions_and_scaling_preserve_distances(
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in 0.0f64..6.3,
        shift in prop::array::uniform3(-100.0f64..100.0),
        scale in 0.01f64..100.0,
        source in 0u32..642,
    ) {
        prop_assume!(Vec3::from(axis).norm() > 0.1);
        let mesh = shapes::jittered_sphere(1.0, 3, 0.3, 3);
        let rotate = rotation(Vec3::from(axis), angle);
        let moved = TriMesh::new(
            mesh.positions().iter().map(|&p| rotate(p) * scale + Vec3::from(shift)).collect(),
            mesh.faces().to_vec(),
        ).unwrap();
        let before = vertex_field(&mesh, source);
        let after = vertex_field(&moved, source);
        for v in 0..mesh.vertex_count() as u32 {
            let (a, b) = (before.get(v).unwrap() * scale, after.get(v).unwrap());
            prop_assert!((a - b).abs() <= 1e-9 * a.max(scale * 1e-3), "{} {} {}", v, a, b);
        }
    }
}
