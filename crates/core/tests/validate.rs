//! Validation finds each kind of problem on small meshes built to have it.

use trimetric::validate::{validate, ProblemKind, Severity};
use trimetric::{shapes, TriMesh, Vec3};

use crate::common::{mesh, tetrahedron};

fn count(m: &TriMesh, kind: ProblemKind) -> usize {
    validate(m).problem(kind).map_or(0, |p| p.count)
}

#[test]
fn clean_closed_shapes_have_no_problems() {
    for m in [
        tetrahedron(),
        shapes::icosphere(1.0, 3),
        shapes::torus(1.0, 0.3, 32, 16),
    ] {
        let r = validate(&m);
        assert!(r.problems.is_empty(), "{:?}", r.problems);
        assert!(r.closed);
        assert_eq!(r.components, 1);
    }
    assert_eq!(validate(&shapes::torus(1.0, 0.3, 32, 16)).genus, Some(1));
    assert_eq!(validate(&shapes::icosphere(1.0, 3)).genus, Some(0));
}

#[test]
fn measurements_match_the_geometry() {
    let r = validate(&crate::common::hex_grid(4));
    assert_eq!((r.vertices, r.faces, r.edges), (25, 32, 56));
    assert!((r.area - 16.0).abs() < 1e-12);
    assert_eq!(r.boundary_loops, 1);
    assert_eq!(r.boundary_edges, 16);
    assert_eq!(r.euler_characteristic, 1);
    let b = r.bbox.unwrap();
    assert_eq!(
        (b.min, b.max),
        (Vec3::new(0.0, 0.0, 0.0), Vec3::new(4.0, 4.0, 0.0))
    );
    // 40 unit edges and 16 diagonals.
    assert!((r.mean_edge_length - (40.0 + 16.0 * 2f64.sqrt()) / 56.0).abs() < 1e-12);
}

#[test]
fn each_problem_kind_is_found() {
    let base = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let with = |extra: &[[f64; 3]], faces: &[[u32; 3]]| {
        let mut p = base.to_vec();
        p.extend_from_slice(extra);
        mesh(&p, faces)
    };
    let nan = with(&[[f64::NAN, 0.0, 0.0]], &[[0, 1, 2], [1, 4, 2]]);
    assert_eq!(count(&nan, ProblemKind::NonFiniteCoordinates), 1);
    let repeated = with(&[], &[[0, 1, 2], [1, 3, 3]]);
    assert_eq!(count(&repeated, ProblemKind::RepeatedIndexFaces), 1);
    let zero = with(&[[2.0, 0.0, 0.0]], &[[0, 1, 2], [0, 4, 1]]);
    assert_eq!(count(&zero, ProblemKind::ZeroAreaFaces), 1);
    let needle = with(&[[0.5, 1e-3, 0.0]], &[[0, 1, 2], [0, 4, 1]]);
    assert_eq!(count(&needle, ProblemKind::NeedleFaces), 1);
    let dup = with(&[], &[[0, 1, 2], [1, 2, 0]]);
    assert_eq!(count(&dup, ProblemKind::DuplicateFaces), 1);
    let dup_v = with(&[[1.0, 0.0, 0.0]], &[[0, 1, 2], [4, 3, 2]]);
    assert_eq!(count(&dup_v, ProblemKind::DuplicateVertices), 1);
    let unused = with(&[], &[[0, 1, 2]]);
    assert_eq!(count(&unused, ProblemKind::UnusedVertices), 1);
    let flipped = with(&[], &[[0, 1, 2], [1, 2, 3]]);
    assert_eq!(count(&flipped, ProblemKind::InconsistentOrientation), 1);
    let fin = with(&[[0.0, 0.0, 1.0]], &[[0, 1, 2], [1, 0, 3], [1, 0, 4]]);
    assert_eq!(count(&fin, ProblemKind::NonManifoldEdges), 1);
    let bow = with(
        &[[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]],
        &[[0, 1, 2], [0, 4, 5]],
    );
    assert_eq!(count(&bow, ProblemKind::NonManifoldVertices), 1);
    assert_eq!(count(&bow, ProblemKind::BoundaryLoops), 1);
    let empty = mesh(&[], &[]);
    let r = validate(&empty);
    assert_eq!(
        r.problem(ProblemKind::NoFaces).unwrap().severity,
        Severity::Error
    );
    assert!(r.bbox.is_none());
    assert_eq!(r.area, 0.0);
}

#[test]
fn a_mobius_strip_is_not_orientable() {
    // A strip of 5 quads whose ends are glued with a half twist.
    let n = 5;
    let mut p = Vec::new();
    for i in 0..n {
        let t = i as f64 / n as f64 * std::f64::consts::TAU;
        let (c, s) = ((t / 2.0).cos(), (t / 2.0).sin());
        let centre = [3.0 * t.cos(), 3.0 * t.sin(), 0.0];
        for w in [-1.0, 1.0] {
            p.push([
                centre[0] + w * c * t.cos(),
                centre[1] + w * c * t.sin(),
                w * s,
            ]);
        }
    }
    let mut f = Vec::new();
    for i in 0..n as u32 {
        let (a, b) = (2 * i, 2 * i + 1);
        let (c, d) = if i + 1 == n as u32 {
            (1, 0)
        } else {
            (2 * i + 2, 2 * i + 3)
        };
        f.push([a, c, d]);
        f.push([a, d, b]);
    }
    let m = mesh(&p, &f);
    assert_eq!(count(&m, ProblemKind::NonOrientableComponents), 1);
    assert_eq!(validate(&m).genus, None);
}
