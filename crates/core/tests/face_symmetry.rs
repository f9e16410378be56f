//! Measurements and the Symmetry Index on the exactly mirror-symmetric synthetic face, with
//! asymmetries of known size and place.

use trimetric::face::measure::{self, default_pairs, Pair, Status};
use trimetric::face::symmetry::{self, fit_plane, Side, SymmetryOptions, SymmetryReport};
use trimetric::face::synthetic::{Bump, SyntheticFace};
use trimetric::face::{Landmark, LandmarkSet, Plane};
use trimetric::geodesic::Method;
use trimetric::spatial::SurfaceIndex;
use trimetric::{TriMesh, Vec3};

/// The left cheek, where the bumps go (x > 0 is the subject's left).
const CHEEK: [f64; 2] = [35.0, 0.0];

fn face(spec: &SyntheticFace, with_plane: bool) -> (TriMesh, SurfaceIndex, LandmarkSet) {
    let mesh = spec.mesh();
    let index = SurfaceIndex::new(&mesh);
    let set = spec.landmarks(&mesh, &index, with_plane);
    (mesh, index, set)
}

fn bumped(height: f64) -> SyntheticFace {
    SyntheticFace {
        step: 1.0,
        bumps: vec![Bump {
            centre: CHEEK,
            height,
            sigma: 8.0,
        }],
        left_stretch: 0.0,
    }
}

fn report(spec: &SyntheticFace, with_plane: bool) -> SymmetryReport {
    let (mesh, index, set) = face(spec, with_plane);
    let plane = symmetry::plane_for(&set).unwrap();
    symmetry::symmetry(&mesh, &index, &set, &plane, &SymmetryOptions::default()).unwrap()
}

#[test]
fn the_synthetic_face_is_exactly_mirror_symmetric() {
    let mesh = SyntheticFace::default().mesh();
    let index = SurfaceIndex::new(&mesh);
    let plane = Plane::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)).unwrap();
    for v in 0..mesh.vertex_count() as u32 {
        let m = plane.reflect(mesh.position(v));
        let u = index.nearest_vertex(&mesh, m).unwrap();
        assert_eq!(mesh.position(u), m);
    }
}

#[test]
fn a_symmetric_face_has_a_zero_index_and_map() {
    // The landmarks lie exactly on the mesh: snapping does not move them.
    let spec = SyntheticFace::default();
    let (_, _, set) = face(&spec, true);
    for (name, x, y) in trimetric::face::synthetic::LANDMARKS {
        let p = set.position(name).unwrap();
        assert!(
            (p - Vec3::new(x, y, spec.mesh_height(x, y))).norm() < 1e-9,
            "{name}"
        );
    }
    for with_plane in [true, false] {
        let r = report(&SyntheticFace::default(), with_plane);
        eprintln!(
            "symmetric (plane given: {with_plane}): SI {:.3e} rms {:.3e} mm max {:.3e} mm, \
             components {:?}",
            r.symmetry_index, r.rms_mm, r.max_mm, r.components
        );
        assert!(r.symmetry_index < 1e-6, "{}", r.symmetry_index);
        assert!(
            r.rms_mm < 1e-6 && r.max_mm < 1e-6,
            "{} {}",
            r.rms_mm,
            r.max_mm
        );
        for p in &r.pairs {
            assert_eq!(p.status, Status::Ok, "{}", p.name);
            assert!(p.relative_difference.unwrap() < 1e-6, "{p:?}");
        }
        for g in &r.regions {
            assert!(g.left.is_some() && g.right.is_some(), "{}", g.name);
            assert!(g.area_difference.unwrap() < 1e-6, "{g:?}");
            assert!(g.curvedness_difference.unwrap() < 1e-6, "{g:?}");
        }
        // Only the boundary, whose mirror lands on the boundary, is left out.
        assert!(
            r.excluded_vertices < 2 * (141 + 201),
            "{}",
            r.excluded_vertices
        );
    }
}

#[test]
fn the_fitted_plane_of_symmetric_landmarks_is_the_midplane() {
    let (_, _, set) = face(&SyntheticFace::default(), false);
    let plane = fit_plane(&set).unwrap();
    assert!((plane.normal - Vec3::new(1.0, 0.0, 0.0)).norm() < 1e-12);
    assert!(plane.signed_distance(Vec3::new(0.0, 0.0, 0.0)).abs() < 1e-12);
    let mut lonely = set.clone();
    lonely.landmarks.retain(|n, _| !n.ends_with("_l"));
    assert!(fit_plane(&lonely).is_err());
}

#[test]
fn the_index_grows_with_the_size_of_a_cheek_bump_and_finds_it() {
    let symmetric = report(&SyntheticFace::default(), false);
    let mut last = symmetric.symmetry_index;
    for height in [0.5, 1.0, 2.0, 4.0] {
        let r = report(&bumped(height), false);
        let worst = r.worst.as_ref().unwrap();
        eprintln!(
            "bump {height} mm: SI {:.5} rms {:.4} mm max {:.3} mm, worst {:?} at {:?} \
             ({:?}, region {:?}), components {:?}",
            r.symmetry_index,
            r.rms_mm,
            r.max_mm,
            worst.side,
            worst.position.to_array(),
            worst.landmark,
            worst.region,
            r.components
        );
        assert!(
            r.symmetry_index > last,
            "{height}: {} <= {last}",
            r.symmetry_index
        );
        last = r.symmetry_index;
        assert_eq!(worst.side, Side::Left);
        assert_eq!(worst.region.as_deref(), Some("cheek_l"));
        let at = worst.position;
        assert!(
            ((at.x - CHEEK[0]).powi(2) + (at.y - CHEEK[1]).powi(2)).sqrt() < 4.0,
            "{at:?}"
        );
        let cheek = r.regions.iter().find(|g| g.name == "cheek").unwrap();
        assert_eq!(cheek.protruding, Some(Side::Left));
        assert!(cheek.left.as_ref().unwrap().volume_mm3 > cheek.right.as_ref().unwrap().volume_mm3);
        if height == 1.0 {
            // A 1 mm change stands far above the symmetric face's numerical noise.
            assert!(r.rms_mm > 0.05 && r.rms_mm > 1e4 * symmetric.rms_mm.max(1e-12));
            assert!(r.max_mm > 0.8 && r.max_mm < 1.2, "{}", r.max_mm);
            assert!(r.symmetry_index > 1e3 * symmetric.symmetry_index.max(1e-12));
        }
    }
}

#[test]
fn a_one_sided_stretch_lengthens_the_left_distances() {
    let mut last = 0.0;
    for stretch in [0.01, 0.02, 0.04] {
        let spec = SyntheticFace {
            step: 2.0,
            left_stretch: stretch,
            ..SyntheticFace::default()
        };
        let r = report(&spec, false);
        eprintln!(
            "stretch {stretch}: SI {:.5} rms {:.4} mm, components {:?}",
            r.symmetry_index, r.rms_mm, r.components
        );
        assert!(r.symmetry_index > last);
        last = r.symmetry_index;
        let ex_ch = r.pairs.iter().find(|p| p.name == "ex_ch").unwrap();
        assert_eq!(ex_ch.longer, Some(Side::Left));
    }
}

#[test]
fn the_index_is_invariant_to_a_rigid_motion() {
    let spec = SyntheticFace {
        step: 2.0,
        ..bumped(2.0)
    };
    let (mesh, index, set) = face(&spec, false);
    let options = SymmetryOptions::default();
    let plane = symmetry::plane_for(&set).unwrap();
    let before = symmetry::symmetry(&mesh, &index, &set, &plane, &options).unwrap();
    // Rotation by 0.7 rad about a skew axis (Rodrigues), then a translation.
    let k = Vec3::new(0.3, -0.5, 0.8).normalized().unwrap();
    let (sin, cos) = 0.7f64.sin_cos();
    let motion = |p: Vec3| {
        p * cos + k.cross(p) * sin + k * (k.dot(p) * (1.0 - cos)) + Vec3::new(12.0, -40.0, 300.0)
    };
    let (positions, faces) = mesh.clone().into_parts();
    let moved = TriMesh::new(positions.into_iter().map(motion).collect(), faces).unwrap();
    let moved_index = SurfaceIndex::new(&moved);
    let mut moved_set = set.clone();
    for l in moved_set.landmarks.values_mut() {
        l.position = motion(l.position);
    }
    moved_set.snap(&moved, &moved_index).unwrap();
    let plane = symmetry::plane_for(&moved_set).unwrap();
    let after = symmetry::symmetry(&moved, &moved_index, &moved_set, &plane, &options).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-9);
    assert!(
        close(before.symmetry_index, after.symmetry_index),
        "{} {}",
        before.symmetry_index,
        after.symmetry_index
    );
    assert!(close(before.rms_mm, after.rms_mm));
    for (a, b) in before.pairs.iter().zip(&after.pairs) {
        assert!(close(a.left_mm.unwrap(), b.left_mm.unwrap()), "{}", a.name);
        assert!(
            close(a.right_mm.unwrap(), b.right_mm.unwrap()),
            "{}",
            a.name
        );
    }
    let (wa, wb) = (before.worst.unwrap(), after.worst.unwrap());
    assert_eq!((wa.side, wa.region), (wb.side, wb.region));
    assert!((motion(wa.position) - wb.position).norm() < 1e-9);
}

#[test]
fn measurements_cover_the_default_pairs_and_report_missing_ones() {
    let (mesh, index, mut set) = face(&SyntheticFace::default(), true);
    set.landmarks.remove("gn");
    let pairs = default_pairs();
    let m = measure::measure(&mesh, &index, &set, &pairs, &Method::Exact).unwrap();
    assert_eq!(m.len(), pairs.len());
    for x in &m {
        if x.to == "gn" {
            assert_eq!(x.status, Status::Missing);
            assert_eq!(x.missing, vec!["gn".to_string()]);
            assert!(x.geodesic.is_none());
            continue;
        }
        assert_eq!(x.status, Status::Ok, "{}", x.pair);
        let (g, e, l) = (
            x.geodesic.unwrap(),
            x.euclidean.unwrap(),
            x.path_length.unwrap(),
        );
        assert!(g >= e - 1e-9, "{}: {g} < {e}", x.pair);
        assert!((l - g).abs() < 1e-6 * g, "{}: {l} vs {g}", x.pair);
        let from = set.position(&x.from).unwrap();
        let to = set.position(&x.to).unwrap();
        assert!(x.path[0].distance(from) < 1e-9 && x.path.last().unwrap().distance(to) < 1e-9);
    }
    let mouth = m.iter().find(|x| x.pair == "mouth_width").unwrap();
    assert!(mouth.geodesic.unwrap() > 50.0 && mouth.geodesic.unwrap() < 60.0);
}

#[test]
fn a_landmark_inside_a_face_is_measured_from_that_point() {
    let mesh = trimetric::shapes::plane_grid(20, 20, 20.0, 20.0);
    let index = SurfaceIndex::new(&mesh);
    let mut set = LandmarkSet::default();
    for (name, x) in [("a", -5.3), ("b", 4.45)] {
        let l = Landmark {
            position: Vec3::new(x, 0.27, 0.0),
            vertex: 0,
            confidence: 1.0,
        };
        set.landmarks.insert(name.into(), l);
    }
    let pair = [Pair::new("ab", "a", "b")];
    for method in [Method::Exact, Method::Edge] {
        let m = measure::measure(&mesh, &index, &set, &pair, &method).unwrap();
        assert!((m[0].euclidean.unwrap() - 9.75).abs() < 1e-12);
        if method == Method::Exact {
            assert!((m[0].geodesic.unwrap() - 9.75).abs() < 1e-9, "{:?}", m[0]);
        } else {
            assert!(m[0].geodesic.unwrap() >= 9.75);
        }
    }
}

/// A landmark over a hole (the stomion of an open mouth, between the lips) is measured from the
/// rim facing the other landmark, not from the nearer rim: then the other side's distances ran
/// round the end of the hole (82 mm for the 26 mm upper lip height of the smiling stfaces scan).
/// Snapping a landmark file leaves such a landmark where it is.
#[test]
fn a_landmark_over_a_hole_is_measured_from_the_rim_facing_the_other_landmark() {
    let grid = trimetric::shapes::plane_grid(40, 40, 40.0, 40.0);
    // A slot 16 mm wide and 4 mm high, from y = -3 to 1: the upper rim is the nearer one to
    // the landmark at the origin.
    let in_slot = |f: &[u32; 3]| {
        let c = f.iter().fold(Vec3::ZERO, |a, &v| a + grid.position(v)) * (1.0 / 3.0);
        c.x.abs() < 8.0 && (-3.0..1.0).contains(&c.y)
    };
    let faces: Vec<[u32; 3]> = grid
        .faces()
        .iter()
        .copied()
        .filter(|f| !in_slot(f))
        .collect();
    let mesh = TriMesh::new(grid.positions().to_vec(), faces).unwrap();
    let index = SurfaceIndex::new(&mesh);
    let mut set = LandmarkSet::default();
    for (name, y) in [("up", 10.0), ("mid", 0.0), ("down", -10.0)] {
        let l = Landmark {
            position: Vec3::new(0.0, y, 0.0),
            vertex: 0,
            confidence: 1.0,
        };
        set.landmarks.insert(name.into(), l);
    }
    set.snap(&mesh, &index).unwrap();
    assert_eq!(set.position("mid"), Some(Vec3::ZERO));
    let pairs = [
        Pair::new("upper", "up", "mid"),
        Pair::new("lower", "mid", "down"),
    ];
    let m = measure::measure(&mesh, &index, &set, &pairs, &Method::Exact).unwrap();
    for (x, rim) in m.iter().zip([1.0, 3.0]) {
        let expected = 10.0 - rim;
        assert!((x.geodesic.unwrap() - expected).abs() < 1e-9, "{x:?}");
        assert!((x.euclidean.unwrap() - expected).abs() < 1e-9, "{x:?}");
    }
}

#[test]
fn landmarks_on_different_pieces_are_unreachable() {
    let a = trimetric::shapes::plane_grid(4, 4, 1.0, 1.0);
    let (mut positions, mut faces) = a.clone().into_parts();
    let n = positions.len() as u32;
    positions.extend(a.positions().iter().map(|&p| p + Vec3::new(5.0, 0.0, 0.0)));
    faces.extend(a.faces().iter().map(|t| t.map(|v| v + n)));
    let mesh = TriMesh::new(positions, faces).unwrap();
    let index = SurfaceIndex::new(&mesh);
    let mut set = LandmarkSet::default();
    for (name, x) in [("a", 0.0), ("b", 5.0)] {
        let l = Landmark {
            position: Vec3::new(x, 0.0, 0.0),
            vertex: 0,
            confidence: 1.0,
        };
        set.landmarks.insert(name.into(), l);
    }
    let m = measure::measure(
        &mesh,
        &index,
        &set,
        &[Pair::new("ab", "a", "b")],
        &Method::Exact,
    )
    .unwrap();
    assert_eq!(m[0].status, Status::Unreachable);
    assert!(m[0].geodesic.is_none() && m[0].euclidean.is_some());
}

/// A half-size copy of the face whose landmark set says so (`scale` 2, as the scale search
/// finds for a statue) gets the same region discs, scaled: a quarter of the areas.
#[test]
fn regions_of_a_statue_are_sized_for_its_life_size_face() {
    let (mesh, index, set) = face(&SyntheticFace::default(), true);
    let half = TriMesh::new(
        mesh.positions().iter().map(|&p| p * 0.5).collect(),
        mesh.faces().to_vec(),
    )
    .unwrap();
    let half_index = SurfaceIndex::new(&half);
    let mut half_set = set.clone();
    half_set.scale = 2.0;
    for l in half_set.landmarks.values_mut() {
        l.position = l.position * 0.5;
    }
    let regions = measure::default_regions();
    let at = |m: &TriMesh, i: &SurfaceIndex, s: &LandmarkSet| {
        measure::measure_regions(m, i, s, &regions, &Method::Exact).unwrap()
    };
    let (full, small) = (at(&mesh, &index, &set), at(&half, &half_index, &half_set));
    for (a, b) in full.iter().zip(&small) {
        let (a, b) = (a.left.as_ref().unwrap(), b.left.as_ref().unwrap());
        assert!(
            (b.area / a.area - 0.25).abs() < 1e-6,
            "{}: {} vs {}",
            a.area,
            b.area,
            0.25
        );
    }
}

/// The worst point of a real scan's map is not on its rim (where a cut-off scan's two sides
/// end differently), and the landmark naming it is near.
#[test]
fn the_worst_asymmetry_is_off_the_rim_and_named_by_a_near_landmark() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/facefuns_f26.ply");
    let mesh = trimetric::io::read(&path).unwrap();
    let index = SurfaceIndex::new(&mesh);
    let found = trimetric::face::detect_landmarks(&mesh, &Default::default()).unwrap();
    let plane = symmetry::plane_for(&found.landmarks).unwrap();
    let options = SymmetryOptions::default();
    let r = symmetry::symmetry(&mesh, &index, &found.landmarks, &plane, &options).unwrap();
    let worst = r.worst.unwrap();
    let conn = mesh.connectivity();
    assert!(!conn.is_boundary_vertex(worst.vertex), "{worst:?}");
    if let Some(d) = worst.landmark_distance_mm {
        assert!(d <= 25.0, "{worst:?}");
    }
    eprintln!(
        "worst {:.2} mm at vertex {} near {:?}",
        worst.asymmetry_mm, worst.vertex, worst.landmark
    );
}
