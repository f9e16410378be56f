//! The paper's normal sections and the sections-fit successor against analytic truth
//! (issue 4): the paper's method as written reproduces its measured behaviour (a chord bias
//! of a few percent, instability under noise), the successor stays accurate from clean meshes
//! to scan-like noise. Error = the relative RMS ([`compare`]). The bounds sit between
//! what we measure (in the comments, from `examples/curvature_accuracy.rs`) and the best peer
//! (pymeshlab's scale-dependent quadric fit at its best scale: 0.14% clean, 2.1% at σ = 1% of
//! the edge, 9.3% at 0.05% and 17.9% at 0.1% of the bounding-box diagonal, medians at 10k).

use trimetric::curvature::{
    compare, default_flat_threshold, estimate, estimate_noise, CurvatureError, Flags, Method,
    SectionsFitOptions, SectionsOptions, VertexCurvature,
};
use trimetric::shapes::{add_normal_noise, AnalyticSurface, Layout, NoiseLevel};
use trimetric::{TriMesh, Vec3};

fn paper() -> Method {
    Method::Sections(SectionsOptions::default())
}

fn successor() -> Method {
    Method::SectionsFit(SectionsFitOptions::default())
}

/// Error of `method` on `surface` meshed with about `vertices` vertices, with noise `level`.
fn error(
    surface: &str,
    vertices: usize,
    layout: Layout,
    level: NoiseLevel,
    method: &Method,
) -> CurvatureError {
    let surface = AnalyticSurface::standard(surface).expect("a standard surface");
    let test = surface.mesh(vertices, layout);
    let noisy = add_normal_noise(&test.mesh, level.sigma(&test.mesh), 7);
    let field = estimate(&noisy, method).expect("valid options");
    assert!(field
        .values
        .iter()
        .flatten()
        .all(|c| c.k1.is_finite() && c.k2.is_finite() && c.k1 >= c.k2));
    let flat = default_flat_threshold(noisy.bounding_box().unwrap().diagonal());
    compare(&field, &test.truth, &test.interior, flat)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

const SURFACES: [&str; 6] = [
    "sphere",
    "cylinder",
    "torus",
    "ellipsoid",
    "saddle",
    "paraboloid",
];
const CLEAN: NoiseLevel = NoiseLevel::EdgeFraction(0.0);

/// Median and worst relative error over the suite (regular meshes of 10k vertices).
fn suite(level: NoiseLevel, method: &Method) -> (f64, f64) {
    let errors: Vec<f64> = SURFACES
        .iter()
        .map(|s| error(s, 10_000, Layout::Regular, level, method).rel_rms)
        .collect();
    (
        median(errors.clone()),
        errors.iter().copied().fold(0.0, f64::max),
    )
}

#[test]
fn the_paper_method_carries_a_chord_bias_on_clean_meshes() {
    // Measured: 2.37 0.68 5.11 1.59 0.76 2.45 % (median 1.6-2.4%).
    let (median, worst) = suite(CLEAN, &paper());
    assert!((0.01..0.04).contains(&median), "median {median}");
    assert!(worst < 0.08, "worst {worst}");
}

#[test]
fn the_paper_method_is_unstable_under_scan_noise() {
    // Measured median 51% at σ = 0.05% of the bounding box; sign classes break down.
    let (median, _) = suite(NoiseLevel::BboxFraction(0.0005), &paper());
    assert!(median > 0.25, "median {median}");
}

#[test]
fn the_successor_is_within_half_a_percent_on_clean_meshes() {
    // Measured: median 0.053%, worst 0.47% (the torus); with one chord-corrected pass
    // instead of two the median was 0.18%.
    let (median, worst) = suite(CLEAN, &successor());
    assert!(median < 0.001, "median {median}");
    assert!(worst < 0.006, "worst {worst}");
    let irregular = error(
        "torus",
        10_000,
        Layout::Irregular { seed: 1 },
        CLEAN,
        &successor(),
    );
    assert!(irregular.rel_rms < 0.01, "{irregular:?}");
}

#[test]
fn the_successor_beats_the_best_peer_under_noise() {
    // Measured medians 1.29% / 2.69% / 3.86%; best peer 2.1% / 9.3% / 17.9%.
    for (level, bound) in [
        (NoiseLevel::EdgeFraction(0.01), 0.021),
        (NoiseLevel::BboxFraction(0.0005), 0.06),
        (NoiseLevel::BboxFraction(0.001), 0.09),
    ] {
        let (median, _) = suite(level, &successor());
        assert!(median < bound, "{level:?}: median {median}");
    }
}

#[test]
fn the_successor_stays_below_ten_percent_on_dense_noisy_meshes() {
    // σ = 0.05% of the bbox on 40k vertices (σ ≈ 9% of the edge); peers stay above 20%.
    // Measured: sphere 2.6%, ellipsoid 3.2%, torus (the worst surface) 9.3%.
    for (surface, bound) in [("sphere", 0.06), ("ellipsoid", 0.06), ("torus", 0.1)] {
        let e = error(
            surface,
            40_000,
            Layout::Regular,
            NoiseLevel::BboxFraction(0.0005),
            &successor(),
        );
        assert!(e.rel_rms < bound, "{surface}: {e:?}");
    }
}

#[test]
fn the_successor_stays_below_ten_percent_at_160k_vertices() {
    // The same noise on 160k vertices (σ ≈ 18% of the edge): the suite's median is 8.71%,
    // the sphere 4.37% (one case here: each takes about a minute).
    let e = error(
        "sphere",
        160_000,
        Layout::Regular,
        NoiseLevel::BboxFraction(0.0005),
        &successor(),
    );
    assert!(e.rel_rms < 0.06, "{e:?}");
}

#[test]
fn the_successor_classifies_saddles_and_bowls() {
    for surface in ["saddle", "paraboloid"] {
        for layout in [Layout::Regular, Layout::Irregular { seed: 3 }] {
            let e = error(
                surface,
                10_000,
                layout,
                NoiseLevel::EdgeFraction(0.005),
                &successor(),
            );
            assert!(e.sign_accuracy >= 0.99, "{surface} {layout:?}: {e:?}");
        }
    }
}

#[test]
fn the_successor_finds_principal_directions() {
    for surface in ["cylinder", "torus", "ellipsoid"] {
        let e = error(
            surface,
            10_000,
            Layout::Irregular { seed: 2 },
            NoiseLevel::EdgeFraction(0.01),
            &successor(),
        );
        let deg = e.direction_median_deg.expect("anisotropic vertices");
        assert!(deg < 5.0, "{surface}: {deg}°");
    }
}

#[test]
fn the_noise_estimate_tracks_the_true_noise() {
    let test = AnalyticSurface::standard("ellipsoid")
        .unwrap()
        .mesh(10_000, Layout::Regular);
    let h = test.mesh.mean_edge_length();
    assert!(estimate_noise(&test.mesh) < 0.002 * h);
    for fraction in [0.01, 0.05] {
        let noisy = add_normal_noise(&test.mesh, fraction * h, 11);
        let ratio = estimate_noise(&noisy) / (fraction * h);
        assert!(
            (0.8..1.4).contains(&ratio),
            "σ = {fraction} h: ratio {ratio}"
        );
    }
}

/// Asserts that `method` gives on `other` the curvatures `expect` derives from those on
/// `mesh`: median relative difference below `rel`; single vertices may differ by up to 5%
/// where a vertex lies exactly on a cutting plane and is assigned to the other side.
fn assert_same_field(
    method: &Method,
    mesh: &TriMesh,
    other: &TriMesh,
    expect: impl Fn(VertexCurvature) -> (f64, f64),
    rel: f64,
) {
    let a = estimate(mesh, method).unwrap();
    let b = estimate(other, method).unwrap();
    let diffs: Vec<f64> = a
        .values
        .iter()
        .zip(&b.values)
        .map(|(x, y)| {
            let (x, y) = (x.unwrap(), y.unwrap());
            let (k1, k2) = expect(x);
            ((k1 - y.k1).abs() + (k2 - y.k2).abs()) / x.curvedness()
        })
        .collect();
    let worst = diffs.iter().copied().fold(0.0, f64::max);
    let typical = median(diffs);
    assert!(
        typical < rel && worst < 5e-2,
        "{}: median {typical}, worst {worst}",
        method.name()
    );
}

#[test]
fn reversed_faces_flip_the_signs() {
    let test = AnalyticSurface::standard("torus")
        .unwrap()
        .mesh(3000, Layout::Regular);
    let flipped = TriMesh::new(
        test.mesh.positions().to_vec(),
        test.mesh
            .faces()
            .iter()
            .map(|&[a, b, c]| [a, c, b])
            .collect(),
    )
    .unwrap();
    // Reversed faces: the normal flips, so k1 becomes −k2 and k2 becomes −k1.
    let negated = |c: VertexCurvature| (-c.k2, -c.k1);
    for (method, rel) in [(paper(), 1e-9), (successor(), 1e-9)] {
        assert_same_field(&method, &test.mesh, &flipped, negated, rel);
    }
}

#[test]
fn a_rigid_motion_changes_nothing() {
    let test = AnalyticSurface::standard("ellipsoid")
        .unwrap()
        .mesh(3000, Layout::Regular);
    let (c, s) = (0.6_f64, 0.8_f64);
    let moved = TriMesh::new(
        test.mesh
            .positions()
            .iter()
            .map(|p| Vec3::new(c * p.x - s * p.y + 10.0, s * p.x + c * p.y - 3.0, p.z + 7.0))
            .collect(),
        test.mesh.faces().to_vec(),
    )
    .unwrap();
    for (method, rel) in [(paper(), 1e-9), (successor(), 1e-5)] {
        assert_same_field(&method, &test.mesh, &moved, |c| (c.k1, c.k2), rel);
    }
}

#[test]
fn holes_and_borders_are_flagged_never_nan() {
    // A paraboloid patch (open border) with a hole punched in its middle.
    let test = AnalyticSurface::standard("paraboloid")
        .unwrap()
        .mesh(4000, Layout::Regular);
    let faces: Vec<[u32; 3]> = test
        .mesh
        .faces()
        .iter()
        .copied()
        .filter(|f| f.iter().all(|&v| test.mesh.position(v).norm() > 0.2))
        .collect();
    let mesh = TriMesh::new(test.mesh.positions().to_vec(), faces).unwrap();
    for method in [paper(), successor()] {
        let field = estimate(&mesh, &method).unwrap();
        let conn = mesh.connectivity();
        for v in 0..mesh.vertex_count() as u32 {
            let flags = field.flags[v as usize];
            if conn.is_unused_vertex(v) {
                assert!(field.values[v as usize].is_none() && flags.contains(Flags::MISSING));
                continue;
            }
            assert_eq!(
                conn.is_boundary_vertex(v),
                flags.contains(Flags::BOUNDARY),
                "v{v}"
            );
            if let Some(c) = field.values[v as usize] {
                assert!(c.k1.is_finite() && c.k2.is_finite());
            }
        }
        let truncated = field
            .flags
            .iter()
            .filter(|f| f.contains(Flags::TRUNCATED))
            .count();
        assert!(truncated > 0);
        let estimated = field.values.iter().flatten().count();
        assert!(estimated as f64 > 0.9 * mesh.vertex_count() as f64 - 200.0);
    }
}
