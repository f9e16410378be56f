//! Repair fixes what validation reports, says what it did, and is idempotent.

use trimetric::repair::{repair, RepairOptions};
use trimetric::shapes;
use trimetric::validate::{validate, ProblemKind};

use crate::common::mesh;

fn kinds(actions: &[trimetric::repair::Action]) -> Vec<&'static str> {
    actions.iter().map(|a| a.kind).collect()
}

#[test]
fn repair_fixes_a_mesh_with_every_fixable_problem() {
    let p = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],      // 4: duplicate of 1
        [f64::NAN, 0.0, 0.0], // 5: NaN
        [7.0, 7.0, 7.0],      // 6: unused
        [-1.0, 0.0, 0.0],     // 7, 8: a bow-tie wing at vertex 0
        [0.0, -1.0, 0.0],
        [2.0, 0.0, 0.0], // 9: collinear with 0 and 1
    ];
    let f = [
        [0, 1, 2],
        [4, 3, 2], // uses the duplicate: after welding, shares edge 1-2 with face 0
        [3, 5, 2], // touches NaN
        [1, 2, 2], // repeated index
        [0, 9, 1], // zero area
        [2, 1, 0], // duplicate of face 0 (reversed)
        [0, 7, 8], // bow-tie wing, oriented against nothing
    ];
    let m = mesh(&p, &f);
    let fixed = repair(&m, RepairOptions::default());
    assert_eq!(
        kinds(&fixed.actions),
        [
            "drop_non_finite_faces",
            "weld_duplicate_vertices",
            "drop_repeated_index_faces",
            "drop_zero_area_faces",
            "drop_duplicate_faces",
            "split_nonmanifold_vertices",
            "drop_unused_vertices"
        ]
    );
    let r = validate(&fixed.mesh);
    assert!(r.is_clean(), "{:?}", r.problems);
    assert_eq!(fixed.mesh.face_count(), 3);
    assert_eq!(
        r.boundary_loops, 2,
        "the bow-tie split leaves two separate loops"
    );
    // Each new vertex came from an input vertex at the same position.
    for (v, &o) in fixed.vertex_origin.iter().enumerate() {
        assert_eq!(fixed.mesh.position(v as u32), m.position(o));
    }
}

#[test]
fn repair_orients_closed_components_outwards() {
    let (p, mut f) = shapes::icosphere(1.0, 2).into_parts();
    for face in f.iter_mut().step_by(3) {
        face.swap(0, 1);
    }
    f.iter_mut().for_each(|t| t.swap(1, 2)); // now mostly inward
    let m = trimetric::TriMesh::new(p, f).unwrap();
    assert!(validate(&m)
        .problem(ProblemKind::InconsistentOrientation)
        .is_some());
    let fixed = repair(&m, RepairOptions::default());
    assert!(validate(&fixed.mesh).problems.is_empty());
    assert!(fixed.mesh.signed_volume() > 0.0);
}

#[test]
fn largest_component_keeps_only_the_biggest_piece() {
    let a = shapes::icosphere(1.0, 1);
    let (mut p, mut f) = a.into_parts();
    let off = p.len() as u32;
    p.extend([[5.0, 0.0, 0.0], [6.0, 0.0, 0.0], [5.0, 1.0, 0.0]].map(trimetric::Vec3::from));
    f.push([off, off + 1, off + 2]);
    let m = trimetric::TriMesh::new(p, f).unwrap();
    let fixed = repair(
        &m,
        RepairOptions {
            largest_component: true,
        },
    );
    assert_eq!(fixed.mesh.face_count(), 80);
    assert_eq!(fixed.mesh.vertex_count(), 42);
    assert_eq!(validate(&fixed.mesh).components, 1);
}

#[test]
fn repair_is_idempotent() {
    let m = mesh(
        &[
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [3.0, 3.0, 3.0],
        ],
        &[[0, 1, 2], [3, 2, 0]],
    );
    let once = repair(&m, RepairOptions::default());
    let twice = repair(&once.mesh, RepairOptions::default());
    assert!(twice.actions.is_empty(), "{:?}", twice.actions);
}
