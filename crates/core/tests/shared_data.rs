//! Every shared mesh loads and reports the counts measured independently in
//! `../shared/data/SOURCES.md`; every malformed file gets a clear error or a correct load.

use std::time::Instant;

use trimetric::repair::{repair, RepairOptions};
use trimetric::validate::{validate, ProblemKind};
use trimetric::{io, Error};

use crate::common::shared_data;

/// file, V, F, components, boundary loops, boundary edges, bow-tie vertices, unused, χ.
type Row = (
    &'static str,
    usize,
    usize,
    usize,
    usize,
    usize,
    usize,
    usize,
    i64,
);

const TABLE: &[Row] = &[
    ("general/sphere.obj", 642, 1280, 1, 0, 0, 0, 0, 2),
    ("general/torus.obj", 2304, 4608, 1, 0, 0, 0, 0, 0),
    ("general/bunny-manifold.obj", 3301, 6598, 1, 0, 0, 0, 0, 2),
    (
        "general/stanford-bunny.obj",
        35947,
        69451,
        1,
        5,
        223,
        0,
        1113,
        -3,
    ),
    ("general/armadillo.obj", 14587, 29170, 1, 0, 0, 0, 0, 2),
    (
        "general/spot_low_resolution.obj",
        829,
        1654,
        1,
        0,
        0,
        0,
        0,
        2,
    ),
    ("general/fandisk.obj", 6475, 12946, 1, 0, 0, 0, 0, 2),
    ("faces/stfaces_neutral.ply", 7118, 14037, 1, 2, 199, 0, 0, 0),
    ("faces/stfaces_smile.ply", 7118, 14037, 1, 2, 199, 0, 0, 0),
    ("faces/facefuns_f26.ply", 30204, 59697, 1, 2, 711, 0, 0, 0),
    (
        "faces/facefuns_f26.ascii.obj",
        30204,
        59697,
        1,
        2,
        711,
        0,
        0,
        0,
    ),
    ("faces/facefuns_m46.ply", 30204, 59697, 1, 2, 711, 0, 0, 0),
    ("faces/igea.ply", 134345, 268686, 1, 0, 0, 0, 0, 2),
    ("faces/nefertiti-lowres.obj", 35002, 70000, 1, 0, 0, 0, 0, 2),
    (
        "faces/demosthenes-low-res.obj",
        8394,
        16719,
        1,
        1,
        67,
        0,
        0,
        1,
    ),
    ("faces/laurana50k.ply", 27861, 49954, 1, 4, 302, 0, 2735, -2),
    (
        "faces/pymeshlab_face000_rangemap.ply",
        85849,
        166259,
        17,
        39,
        4117,
        6,
        667,
        -6,
    ),
    (
        "bad/meshlab_non_manif_hole.ply",
        432,
        755,
        1,
        2,
        119,
        5,
        0,
        -5,
    ),
    (
        "bad/meshlab_many_small_holes.ply",
        2004,
        3524,
        1,
        32,
        556,
        6,
        0,
        -36,
    ),
];

fn count(r: &trimetric::validate::Report, kind: ProblemKind) -> usize {
    r.problem(kind).map_or(0, |p| p.count)
}

#[test]
fn shared_meshes_match_the_independent_counts() {
    let Some(dir) = shared_data() else { return };
    for &(file, v, f, comp, loops, bnd, bowtie, unused, chi) in TABLE {
        let mesh = io::read(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        let r = validate(&mesh);
        let got = (
            r.vertices,
            r.faces,
            r.components,
            r.boundary_loops,
            r.boundary_edges,
        );
        assert_eq!(got, (v, f, comp, loops, bnd), "{file}");
        assert_eq!(
            count(&r, ProblemKind::NonManifoldVertices),
            bowtie,
            "{file}"
        );
        assert_eq!(count(&r, ProblemKind::UnusedVertices), unused, "{file}");
        assert_eq!(r.euler_characteristic, chi, "{file}");
        // SOURCES.md: no file has these.
        for kind in [
            ProblemKind::NonManifoldEdges,
            ProblemKind::DuplicateVertices,
            ProblemKind::ZeroAreaFaces,
            ProblemKind::InconsistentOrientation,
        ] {
            assert_eq!(count(&r, kind), 0, "{file}: {kind:?}");
        }
        if loops == 0 {
            assert!(
                r.closed && mesh.signed_volume() > 0.0,
                "{file}: closed and outward"
            );
        }
    }
}

#[test]
fn igea_triangle_strips_decode_to_the_known_surface() {
    let Some(dir) = shared_data() else { return };
    let mesh = io::read(dir.join("faces/igea.ply")).unwrap();
    assert!(
        (mesh.area() - 0.0235028).abs() < 1e-7,
        "area {}",
        mesh.area()
    );
    assert!(
        (mesh.signed_volume() - 2.785e-4).abs() < 1e-7,
        "volume {}",
        mesh.signed_volume()
    );
}

#[test]
fn binary_ply_and_ascii_obj_of_the_same_face_agree() {
    let Some(dir) = shared_data() else { return };
    let ply = io::read(dir.join("faces/facefuns_f26.ply")).unwrap();
    let obj = io::read(dir.join("faces/facefuns_f26.ascii.obj")).unwrap();
    assert_eq!(ply.faces(), obj.faces());
    let worst = ply
        .positions()
        .iter()
        .zip(obj.positions())
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(worst < 1e-4, "largest difference {worst} mm");
}

/// What each malformed file must give: an error whose text contains all the fragments, or a
/// load that reports the problem (`None` = a correct, clean load).
enum Expect {
    Error(&'static [&'static str]),
    Load(Option<ProblemKind>),
}

const BAD: &[(&str, Expect)] = &[
    (
        "assimp_OutOfMemory.off",
        Expect::Error(&["line 16", "353535235358 vertices"]),
    ),
    (
        "assimp_crash-heap-overflow.ply",
        Expect::Error(&["line 7", "property type"]),
    ),
    ("assimp_empty.obj", Expect::Load(Some(ProblemKind::NoFaces))),
    ("assimp_empty.off", Expect::Error(&["empty"])),
    ("assimp_empty.ply", Expect::Error(&["not a PLY file"])),
    (
        "assimp_malformed.obj",
        Expect::Error(&["line 23", "vertex index 12", "out of range"]),
    ),
    (
        "assimp_malformed2.obj",
        Expect::Error(&["line 23", "at least 3"]),
    ),
    (
        "meshlab_many_small_holes.ply",
        Expect::Load(Some(ProblemKind::NonManifoldVertices)),
    ),
    (
        "meshlab_non_manif_hole.ply",
        Expect::Load(Some(ProblemKind::NonManifoldVertices)),
    ),
    (
        "tinyobj_invalid-face-definition.obj",
        Expect::Error(&["line 15", "at least 3"]),
    ),
    (
        "tinyobj_invalid-relative-texture-index.obj",
        Expect::Error(&["line 2", "out of range"]),
    ),
    (
        "tinyobj_issue-140-zero-face-idx.obj",
        Expect::Error(&["line 16", "start at 1"]),
    ),
    ("tinyobj_issue-161-inconsistent-f.obj", Expect::Load(None)),
    (
        "tinyobj_test-nan.obj",
        Expect::Load(Some(ProblemKind::NonFiniteCoordinates)),
    ),
    (
        "trimesh_empty.ply",
        Expect::Load(Some(ProblemKind::NoFaces)),
    ),
    (
        "trimesh_ply_empty_header.ply",
        Expect::Load(Some(ProblemKind::NoFaces)),
    ),
];

#[test]
fn malformed_files_give_a_clear_error_or_a_load_with_problems() {
    let Some(dir) = shared_data() else { return };
    let mut names: Vec<String> = std::fs::read_dir(dir.join("bad"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut listed: Vec<&str> = BAD.iter().map(|(n, _)| *n).collect();
    listed.sort();
    assert_eq!(names, listed, "every file in bad/ has an expectation");
    for (name, expect) in BAD {
        let path = dir.join("bad").join(name);
        let started = Instant::now();
        let result = io::read(&path);
        assert!(
            started.elapsed().as_secs_f64() < 2.0,
            "{name} took too long"
        );
        match (result, expect) {
            (Err(Error::Parse(e)), Expect::Error(fragments)) => {
                let msg = e.to_string();
                assert!(
                    msg.starts_with(&path.display().to_string()),
                    "{name}: {msg}"
                );
                for f in *fragments {
                    assert!(msg.contains(f), "{name}: '{f}' missing from: {msg}");
                }
            }
            (Ok(mesh), Expect::Load(kind)) => {
                let r = validate(&mesh);
                match kind {
                    Some(k) => assert!(r.problem(*k).is_some(), "{name}: {:?}", r.problems),
                    None => assert!(r.is_clean() && r.closed, "{name}: {:?}", r.problems),
                }
            }
            (Ok(_), Expect::Error(_)) => panic!("{name} loaded but should fail"),
            (Err(e), _) => panic!("{name}: unexpected error {e}"),
        }
    }
}

#[test]
fn repair_of_real_scans_leaves_only_notes() {
    let Some(dir) = shared_data() else { return };
    let cases = [
        ("general/stanford-bunny.obj", 34834, 5),
        ("faces/laurana50k.ply", 27861 - 2735, 4),
        ("faces/pymeshlab_face000_rangemap.ply", 85849 - 667 + 6, 44),
    ];
    for (file, vertices, loops) in cases {
        let mesh = io::read(dir.join(file)).unwrap();
        let fixed = repair(&mesh, RepairOptions::default());
        let r = validate(&fixed.mesh);
        assert!(r.is_clean(), "{file}: {:?}", r.problems);
        assert_eq!((r.vertices, r.boundary_loops), (vertices, loops), "{file}");
        assert_eq!(r.faces, mesh.face_count(), "{file}: no face lost");
    }
}
