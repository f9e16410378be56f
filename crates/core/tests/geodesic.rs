//! Geodesic distances and paths against analytic truth: spheres (great-circle distance),
//! planes (Euclidean), cylinders (unrolled), at two resolutions.

use proptest::prelude::*;
use trimetric::geodesic::directions::{DirectionOptions, DirectionSolver};
use trimetric::geodesic::edge::{self, EdgeGraph};
use trimetric::geodesic::exact::ExactSolver;
use trimetric::geodesic::{solve, DistanceField, Method};
use trimetric::{shapes, SurfacePoint, TriMesh, Vec3};

/// Mean and max relative error over vertices at least `min_distance` from the source.
fn relative_errors(field: &DistanceField, truth: &[f64], min_distance: f64) -> (f64, f64) {
    let errors: Vec<f64> = truth
        .iter()
        .enumerate()
        .filter(|(_, &t)| t >= min_distance)
        .map(|(v, &t)| (field.get(v as u32).expect("reachable") - t).abs() / t)
        .collect();
    (
        errors.iter().sum::<f64>() / errors.len() as f64,
        errors.iter().copied().fold(0.0, f64::max),
    )
}

fn great_circle(mesh: &TriMesh, from: u32) -> Vec<f64> {
    let a = mesh.position(from);
    mesh.positions()
        .iter()
        .map(|p| a.dot(*p).clamp(-1.0, 1.0).acos())
        .collect()
}

fn euclidean(mesh: &TriMesh, from: u32) -> Vec<f64> {
    let a = mesh.position(from);
    mesh.positions().iter().map(|p| a.distance(*p)).collect()
}

fn directions(mesh: &TriMesh, rings: u8) -> DirectionSolver<'_> {
    DirectionSolver::new(
        mesh,
        DirectionOptions {
            rings,
            directions_per_edge: None,
            ..Default::default()
        },
    )
}

#[test]
fn directions_k2_meets_the_accuracy_goal_and_converges_on_spheres() {
    let mut previous = [f64::INFINITY; 2];
    for subdivisions in [5, 6] {
        let meshes = [
            shapes::icosphere(1.0, subdivisions),
            shapes::jittered_sphere(1.0, subdivisions, 0.3, 1),
        ];
        for (kind, mesh) in meshes.iter().enumerate() {
            let truth = great_circle(mesh, 0);
            let d = directions(mesh, 2).distances(&[SurfacePoint::Vertex(0)]);
            let (mean, max) = relative_errors(&d, &truth, 3.0 * mesh.mean_edge_length());
            assert!(mean < 0.005, "{subdivisions}: mean {mean}");
            assert!(max < 0.03, "{subdivisions}: max {max}");
            assert!(mean < previous[kind], "error shrinks under refinement");
            previous[kind] = mean;
        }
    }
}

#[test]
fn edge_distances_are_the_known_zigzag_error_and_directions_beat_them() {
    let mesh = shapes::icosphere(1.0, 5);
    let truth = great_circle(&mesh, 0);
    let h = mesh.mean_edge_length();
    let graph = EdgeGraph::new(&mesh);
    let (edge_mean, _) = relative_errors(
        &edge::dijkstra(&mesh, &graph, &[SurfacePoint::Vertex(0)]),
        &truth,
        3.0 * h,
    );
    assert!(
        edge_mean > 0.05 && edge_mean < 0.12,
        "edge mean {edge_mean}"
    );
    let mut last = edge_mean;
    for rings in 1..=3 {
        let (mean, _) = relative_errors(
            &directions(&mesh, rings).distances(&[SurfacePoint::Vertex(0)]),
            &truth,
            3.0 * h,
        );
        assert!(mean < last, "rings {rings}: {mean} not below {last}");
        last = mean;
    }
}

#[test]
fn directions_on_a_perturbed_plane_are_nearly_euclidean() {
    for n in [60, 120] {
        let mesh = shapes::perturbed_plane_grid(n, n, 1.0, 1.0, 0.3, 5);
        let truth = euclidean(&mesh, 0);
        let d = directions(&mesh, 2).distances(&[SurfacePoint::Vertex(0)]);
        let (mean, max) = relative_errors(&d, &truth, 3.0 * mesh.mean_edge_length());
        assert!(mean < 0.003 && max < 0.03, "n {n}: mean {mean} max {max}");
    }
}

#[test]
fn directions_on_a_cylinder_match_the_unrolled_distance() {
    let (r, height) = (1.0, 2.0);
    let mesh = shapes::cylinder(r, height, 128, 64);
    let src = 0u32;
    let a = mesh.position(src);
    let truth: Vec<f64> = mesh
        .positions()
        .iter()
        .map(|p| {
            let dphi = (p.y.atan2(p.x) - a.y.atan2(a.x)).rem_euclid(std::f64::consts::TAU);
            let arc = r * dphi.min(std::f64::consts::TAU - dphi);
            (arc * arc + (p.z - a.z).powi(2)).sqrt()
        })
        .collect();
    let d = directions(&mesh, 2).distances(&[SurfacePoint::Vertex(src)]);
    let (mean, max) = relative_errors(&d, &truth, 3.0 * mesh.mean_edge_length());
    // The source sits on a rim; the largest relative errors are next to it.
    assert!(mean < 0.005 && max < 0.05, "mean {mean} max {max}");
}

#[test]
fn the_label_setting_result_is_the_fixed_point_of_the_papers_iteration() {
    for mesh in [
        shapes::jittered_sphere(1.0, 4, 0.3, 2),
        shapes::perturbed_plane_grid(40, 40, 1.0, 1.0, 0.3, 1),
    ] {
        for rings in 1..=3 {
            let solver = directions(&mesh, rings);
            let src = [SurfacePoint::Vertex(3)];
            let d = solver.distances(&src);
            let residual = solver.fixed_point_residual(&src, &d);
            assert!(residual <= 1e-12, "rings {rings}: residual {residual}");
        }
    }
}

#[test]
fn a_solve_restricted_to_a_region_is_the_fixed_point_there() {
    // Edges leaving the region are never completed: their dependents get the inner end.
    let mesh = shapes::perturbed_plane_grid(40, 40, 1.0, 1.0, 0.3, 1);
    let centre = mesh.position(3);
    let region: Vec<bool> = mesh
        .positions()
        .iter()
        .map(|p| p.distance(centre) < 0.6)
        .collect();
    for rings in 1..=3 {
        let options = DirectionOptions {
            rings,
            ..Default::default()
        };
        let solver = DirectionSolver::in_region(&mesh, options, region.clone());
        let src = [SurfacePoint::Vertex(3)];
        let d = solver.distances(&src);
        let residual = solver.fixed_point_residual(&src, &d);
        assert!(residual <= 1e-12, "rings {rings}: residual {residual}");
        for (v, &inside) in region.iter().enumerate() {
            assert_eq!(
                d.get(v as u32).is_some(),
                inside,
                "rings {rings}: vertex {v}"
            );
        }
    }
    // A region of two vertices two edges apart: the only direction from one to the other is
    // the straight one, ending at the end of an edge whose other end is outside (no exact
    // start, which would give it too).
    let conn = mesh.connectivity();
    let (u, v) = (3 + 41 * 5, 5 + 41 * 5);
    assert!(!conn.neighbors(u).any(|w| w == v));
    let pair: Vec<bool> = (0..mesh.vertex_count() as u32)
        .map(|w| w == u || w == v)
        .collect();
    let options = DirectionOptions {
        rings: 2,
        exact_start: 0.0,
        ..Default::default()
    };
    let solver = DirectionSolver::in_region(&mesh, options, pair);
    let d = solver.distances(&[SurfacePoint::Vertex(u)]);
    let straight = mesh.position(u).distance(mesh.position(v));
    assert!((d.get(v).unwrap() - straight).abs() < 1e-12 * straight);
}

#[test]
fn sampled_directions_approach_the_continuous_limit_from_above() {
    // Fewer directions can only give larger minima: the fields are ordered pointwise, and
    // more samples come closer to the continuous limit.
    let mesh = shapes::icosphere(1.0, 4);
    let field = |samples| {
        let options = DirectionOptions {
            rings: 2,
            directions_per_edge: samples,
            ..Default::default()
        };
        DirectionSolver::new(&mesh, options).distances(&[SurfacePoint::Vertex(0)])
    };
    let (one, eight, limit) = (field(Some(1)), field(Some(8)), field(None));
    let gap = |a: &DistanceField, b: &DistanceField| -> f64 {
        a.as_slice()
            .iter()
            .zip(b.as_slice())
            .map(|(x, y)| x - y)
            .sum::<f64>()
    };
    for v in 0..mesh.vertex_count() {
        let (l, e, o) = (limit.as_slice()[v], eight.as_slice()[v], one.as_slice()[v]);
        assert!(l <= e + 1e-12 && e <= o + 1e-12, "vertex {v}: {l} {e} {o}");
    }
    assert!(gap(&eight, &limit) < 0.2 * gap(&one, &limit));
}

#[test]
fn relaxation_reaches_dijkstra_exactly() {
    let mesh = shapes::jittered_sphere(1.0, 4, 0.3, 9);
    let graph = EdgeGraph::new(&mesh);
    let sources = [
        SurfacePoint::Vertex(7),
        SurfacePoint::Face {
            face: 100,
            bary: [0.2, 0.3, 0.5],
        },
    ];
    let d = edge::dijkstra(&mesh, &graph, &sources);
    let (r, sweeps) = edge::relaxation(&mesh, &graph, &sources, 10_000);
    assert_eq!(d, r, "same fixed point, bit for bit");
    assert!(sweeps > 5 && sweeps < 10_000);
}

#[test]
fn point_to_point_searches_touch_a_fraction_of_the_mesh() {
    let mesh = shapes::perturbed_plane_grid(100, 100, 1.0, 1.0, 0.2, 3);
    let graph = EdgeGraph::new(&mesh);
    let (a, b) = (50 * 101 + 10, 50 * 101 + 30);
    let p = edge::shortest_path(&mesh, &graph, a, b).unwrap();
    assert!(
        p.touched_fraction < 0.1,
        "A* touched {}",
        p.touched_fraction
    );
    let full = edge::dijkstra(&mesh, &graph, &[SurfacePoint::Vertex(a)]);
    assert!((p.distance - full.get(b).unwrap()).abs() < 1e-12);
    let g = solve(
        &mesh,
        &Method::Directions(DirectionOptions::default()),
        &[SurfacePoint::Vertex(a)],
        &[SurfacePoint::Vertex(b)],
    )
    .unwrap();
    assert!(
        g.touched_fraction < 0.2,
        "directions region {}",
        g.touched_fraction
    );
    let straight = mesh.position(a).distance(mesh.position(b));
    let got = g.target_distances[0].unwrap();
    assert!(
        (got - straight).abs() < 0.003 * straight,
        "{got} vs {straight}"
    );
}

#[test]
fn traced_paths_cross_faces_end_at_the_source_and_are_nearly_geodesic() {
    let mesh = shapes::icosphere(1.0, 5);
    let truth = great_circle(&mesh, 0);
    let src = [SurfacePoint::Vertex(0)];
    let solver = directions(&mesh, 2);
    let d = solver.distances(&src);
    let mut errors = Vec::new();
    for k in 1..=20u32 {
        let v = k * 500;
        let path = solver.trace(&d, &src, SurfacePoint::Vertex(v)).unwrap();
        assert_eq!(
            path.points.last(),
            Some(&src[0]),
            "ends exactly at the source"
        );
        assert!(
            path.points
                .iter()
                .any(|p| matches!(p, SurfacePoint::Edge { .. })),
            "crosses faces"
        );
        for p in path.positions(&mesh) {
            assert!((p.norm() - 1.0).abs() < 2e-3, "on the surface");
        }
        errors.push((path.length(&mesh) - truth[v as usize]) / truth[v as usize]);
    }
    let mean = errors.iter().map(|e| e.abs()).sum::<f64>() / errors.len() as f64;
    assert!(mean < 0.005, "mean path error {mean}");
    assert!(errors.iter().all(|e| e.abs() < 0.02), "{errors:?}");
}

#[test]
fn paths_are_shorter_than_edge_paths_by_a_wide_margin() {
    let mesh = shapes::perturbed_plane_grid(80, 80, 1.0, 1.0, 0.3, 2);
    let (a, b) = (SurfacePoint::Vertex(0), SurfacePoint::Vertex(80 * 81 + 40));
    let edge = solve(&mesh, &Method::Edge, &[a], &[b]).unwrap();
    let dir = solve(
        &mesh,
        &Method::Directions(DirectionOptions::default()),
        &[a],
        &[b],
    )
    .unwrap();
    let refine = solve(&mesh, &Method::Refine { steiner: 3 }, &[a], &[b]).unwrap();
    let straight = a.position(&mesh).distance(b.position(&mesh));
    let len = |g: &trimetric::geodesic::Geodesics| g.paths[0].as_ref().unwrap().length(&mesh);
    assert!(len(&edge) > 1.03 * straight);
    assert!(len(&refine) < len(&edge) && len(&refine) > straight);
    assert!(
        (len(&dir) - straight).abs() < 0.003 * straight,
        "{} vs {straight}",
        len(&dir)
    );
}

#[test]
fn other_components_are_unreachable_not_far() {
    let a = shapes::icosphere(1.0, 2);
    let (mut p, mut f) = a.into_parts();
    let off = p.len() as u32;
    let b = shapes::icosphere(1.0, 2);
    p.extend(b.positions().iter().map(|&q| q + Vec3::new(5.0, 0.0, 0.0)));
    f.extend(b.faces().iter().map(|t| t.map(|i| i + off)));
    let mesh = TriMesh::new(p, f).unwrap();
    for method in [
        Method::Edge,
        Method::Directions(DirectionOptions::default()),
        Method::Refine { steiner: 2 },
    ] {
        let g = solve(
            &mesh,
            &method,
            &[SurfacePoint::Vertex(0)],
            &[SurfacePoint::Vertex(off + 3)],
        )
        .unwrap();
        assert_eq!(g.unreachable_vertices, off as usize, "{method:?}");
        assert_eq!(g.target_distances[0], None);
        assert!(g.paths[0].is_none());
    }
}

#[test]
fn face_scans_with_boundaries_get_paths_with_every_method() {
    let Some(dir) = crate::common::shared_data() else {
        return;
    };
    let mesh = trimetric::io::read(dir.join("faces/stfaces_neutral.ply")).unwrap();
    let (a, b) = (SurfacePoint::Vertex(1000), SurfacePoint::Vertex(5000));
    let mut lengths = Vec::new();
    for method in [
        Method::Edge,
        Method::Directions(DirectionOptions::default()),
        Method::Refine { steiner: 3 },
    ] {
        let g = solve(&mesh, &method, &[a], &[b]).unwrap();
        let path = g.paths[0]
            .as_ref()
            .unwrap_or_else(|| panic!("{method:?}: no path"));
        assert_eq!(path.points.last(), Some(&a));
        lengths.push(path.length(&mesh));
    }
    assert!(
        lengths[1] < lengths[0] && lengths[2] < lengths[0],
        "{lengths:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn direction_distances_are_at_least_euclidean_and_nearly_symmetric(a in 0u32..2562, b in 0u32..2562) {
        let mesh = shapes::icosphere(1.0, 4);
        let solver = directions(&mesh, 2);
        let from_a = solver.distances(&[SurfacePoint::Vertex(a)]);
        let from_b = solver.distances(&[SurfacePoint::Vertex(b)]);
        let (ab, ba) = (from_a.get(b).unwrap(), from_b.get(a).unwrap());
        let chord = mesh.position(a).distance(mesh.position(b));
        prop_assert!(ab >= chord * (1.0 - 1e-9));
        prop_assert!((ab - ba).abs() <= 0.02 * ab.max(mesh.mean_edge_length()));
    }

    #[test]
    fn distances_are_invariant_under_rigid_motion_and_scale(angle in 0.0f64..std::f64::consts::TAU, scale in 0.1f64..10.0, shift in -5.0f64..5.0) {
        let mesh = shapes::perturbed_plane_grid(20, 20, 1.0, 1.0, 0.3, 4);
        let (c, s) = (angle.cos(), angle.sin());
        let moved: Vec<Vec3> = mesh
            .positions()
            .iter()
            .map(|p| Vec3::new(c * p.x - s * p.z, p.y, s * p.x + c * p.z) * scale + Vec3::new(shift, -shift, 2.0 * shift))
            .collect();
        let other = TriMesh::new(moved, mesh.faces().to_vec()).unwrap();
        let d1 = directions(&mesh, 2).distances(&[SurfacePoint::Vertex(5)]);
        let d2 = directions(&other, 2).distances(&[SurfacePoint::Vertex(5)]);
        for v in 0..mesh.vertex_count() as u32 {
            let (x, y) = (d1.get(v).unwrap() * scale, d2.get(v).unwrap());
            prop_assert!((x - y).abs() <= 1e-9 * (1.0 + y));
        }
    }
}

#[test]
fn on_real_face_scans_directions_stay_within_a_percent_of_exact() {
    let Some(dir) = crate::common::shared_data() else {
        return;
    };
    for (file, source) in [
        ("faces/facefuns_f26.ply", 100u32),
        ("faces/stfaces_neutral.ply", 1000),
    ] {
        let mesh = trimetric::io::read(dir.join(file)).unwrap();
        let src = [SurfacePoint::Vertex(source)];
        let exact = trimetric::geodesic::exact::exact_distances(&mesh, &src).unwrap();
        let approx = directions(&mesh, 2).distances(&src);
        let truth: Vec<f64> = exact.as_slice().to_vec();
        let (mean, _) = relative_errors(&approx, &truth, 5.0 * mesh.mean_edge_length());
        assert!(mean < 0.01, "{file}: mean {mean}");
        let edge_field = edge::dijkstra(&mesh, &EdgeGraph::new(&mesh), &src);
        let (edge_mean, _) = relative_errors(&edge_field, &truth, 5.0 * mesh.mean_edge_length());
        assert!(
            mean < edge_mean / 5.0,
            "{file}: directions {mean} vs edge {edge_mean}"
        );
    }
}

/// Splitting every face into four does not change the surface, so exact distances at the
/// original vertices stay what they were: the new vertices are flat (angle sum 2π; inside the
/// mesh lines pass straight through them, on the rim they are straight boundary points), and
/// windows must cross them without being bent, lost or split. A jittered sphere (convex vertices and
/// saddles), a torus and a piece of the bundled face scan (rim, slivers).
#[test]
fn exact_distances_do_not_change_when_every_face_is_split_in_four() {
    let face = trimetric::io::read(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/facefuns_f26.ply"),
    )
    .unwrap();
    let tip = face.positions()[11366];
    let near_tip: Vec<u32> = (0..face.vertex_count() as u32)
        .filter(|&v| (face.position(v) - tip).norm() < 25.0)
        .collect();
    let (piece, _) = face.submesh(&near_tip).unwrap();
    for (name, mesh) in [
        ("jittered sphere", shapes::jittered_sphere(1.0, 3, 0.3, 7)),
        ("torus", shapes::torus(1.0, 0.3, 40, 16)),
        ("face piece", piece),
    ] {
        let finer = crate::common::midpoint_subdivision(&mesh);
        let field = |m: &TriMesh| {
            let mut solver = ExactSolver::new(m).unwrap();
            let field = solver.distances(&[SurfacePoint::Vertex(0)]);
            (field, solver.peak_windows())
        };
        let ((before, coarse_windows), (after, fine_windows)) = (field(&mesh), field(&finer));
        let mut worst = 0f64;
        for v in 0..mesh.vertex_count() as u32 {
            let (b, a) = (before.get(v).unwrap(), after.get(v).unwrap());
            worst = worst.max((a - b).abs() / b.max(1e-9));
        }
        eprintln!(
            "{name}: {} vertices, worst relative change {worst:.1e}, windows {coarse_windows} -> \
             {fine_windows}",
            mesh.vertex_count()
        );
        assert!(worst < 1e-11, "{name}: {worst}");
        // Twice the edge length carries about twice the windows (2.3–2.5× measured); without
        // joining the windows split by flat vertices it was 5.8–7.2×.
        assert!(
            fine_windows < 3 * coarse_windows,
            "{name}: windows {coarse_windows} -> {fine_windows}"
        );
    }
}

#[test]
fn straightened_paths_are_never_longer_and_reach_the_exact_length() {
    let mesh = shapes::icosphere(1.0, 4);
    let src = [SurfacePoint::Vertex(0)];
    let mut exact = ExactSolver::new(&mesh).unwrap();
    exact.distances(&src);
    for method in [
        Method::Directions(DirectionOptions::default()),
        Method::Heat(Default::default()),
    ] {
        for v in [300u32, 1200, 2000] {
            let t = [SurfacePoint::Vertex(v)];
            let raw = trimetric::geodesic::solve_unshortened(&mesh, &method, &src, &t).unwrap();
            let g = solve(&mesh, &method, &src, &t).unwrap();
            let (before, after) = (
                raw.paths[0].as_ref().unwrap().length(&mesh),
                g.paths[0].as_ref().unwrap().length(&mesh),
            );
            let truth = exact.distance_at(t[0]).unwrap();
            assert!(
                after <= before + 1e-12,
                "{method:?} {v}: {after} > {before}"
            );
            assert!(
                after >= truth * (1.0 - 1e-9),
                "{method:?} {v}: shorter than exact"
            );
            assert!(
                after <= truth * (1.0 + 2e-3),
                "{method:?} {v}: {after} vs exact {truth}"
            );
            assert_eq!(g.paths[0].as_ref().unwrap().points.last(), Some(&src[0]));
        }
    }
}
