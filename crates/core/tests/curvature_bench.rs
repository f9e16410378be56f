//! The analytic curvature test bench: truth against closed forms, projection, irregular meshes,
//! noise.

use trimetric::shapes::{add_normal_noise, AnalyticSurface, Layout, NoiseLevel, TestMesh, Truth};
use trimetric::validate::validate;
use trimetric::Vec3;

use AnalyticSurface::*;

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() < 1e-10 * (1.0 + b.abs()),
        "{what}: {a} vs {b}"
    );
}

/// `|cos|` of the angle between two unit vectors: 1 when parallel or antiparallel.
fn parallel(a: Vec3, b: Vec3) -> f64 {
    a.dot(b).abs()
}

fn check_principal(t: Truth, k1: f64, k2: f64, what: &str) {
    close(t.k1, k1, &format!("{what} k1"));
    close(t.k2, k2, &format!("{what} k2"));
    close(t.d1.norm(), 1.0, what);
    close(t.d2.dot(t.d1), 0.0, what);
    close(t.d1.dot(t.normal), 0.0, what);
    close(t.normal.cross(t.d1).dot(t.d2), 1.0, what);
}

/// A deterministic cloud of points in [-1, 1]³ (Weyl sequence).
fn cloud(n: usize) -> impl Iterator<Item = Vec3> {
    let alpha = [0.754_877_666, 0.569_840_291, 0.438_744_643];
    (1..=n).map(move |i| {
        let c = |k: usize| 2.0 * (i as f64 * alpha[k]).fract() - 1.0;
        Vec3::new(c(0), c(1), c(2))
    })
}

#[test]
fn sphere_and_cylinder_truth() {
    let sphere = Sphere { radius: 2.0 };
    for p in cloud(50) {
        let q = sphere.project(p + Vec3::new(0.1, 0.0, 0.0));
        let t = sphere.truth(q);
        check_principal(t, 0.5, 0.5, "sphere");
        assert!((t.normal - q / 2.0).norm() < 1e-12);
    }
    let cylinder = Cylinder {
        radius: 0.8,
        height: 3.0,
    };
    for phi in [0.0, 1.0, 2.5, 4.0] {
        let p = Vec3::new(0.8 * f64::cos(phi), 0.8 * f64::sin(phi), 0.7);
        let t = cylinder.truth(p);
        check_principal(t, 1.25, 0.0, "cylinder");
        close(
            parallel(t.d2, Vec3::new(0.0, 0.0, 1.0)),
            1.0,
            "cylinder axis",
        );
        close(
            parallel(t.d1, Vec3::new(-phi.sin(), phi.cos(), 0.0)),
            1.0,
            "around",
        );
    }
}

#[test]
fn torus_truth_matches_the_parametrisation() {
    let (major, minor) = (1.5, 0.4);
    let torus = Torus { major, minor };
    let equator = |v: f64| Vec3::new(major + minor * v.cos(), 0.0, minor * v.sin());
    let outer = torus.truth(equator(0.0));
    check_principal(outer, 1.0 / minor, 1.0 / (major + minor), "outer equator");
    close(
        parallel(outer.d2, Vec3::new(0.0, 1.0, 0.0)),
        1.0,
        "outer d2",
    );
    let inner = torus.truth(equator(std::f64::consts::PI));
    check_principal(inner, 1.0 / minor, -1.0 / (major - minor), "inner equator");
    for (i, v) in (0..24).map(|j| (j, 0.27 * j as f64)) {
        let u = 0.4 * i as f64;
        let rho = major + minor * v.cos();
        let p = Vec3::new(rho * u.cos(), rho * u.sin(), minor * v.sin());
        let t = torus.truth(p);
        let around_axis = v.cos() / rho;
        check_principal(t, 1.0 / minor, around_axis, "torus");
        let outward = Vec3::new(v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
        assert!((t.normal - outward).norm() < 1e-12);
    }
}

#[test]
fn height_fields_in_our_sign_convention() {
    let paraboloid = Paraboloid {
        half_width: 1.0,
        a: 0.6,
        b: 0.4,
    };
    let t = paraboloid.truth(Vec3::ZERO);
    check_principal(t, -0.8, -1.2, "paraboloid origin");
    close(
        parallel(t.d1, Vec3::new(0.0, 1.0, 0.0)),
        1.0,
        "paraboloid d1",
    );
    let saddle = Saddle {
        half_width: 1.0,
        a: 0.5,
        b: -0.5,
    };
    let t = saddle.truth(Vec3::ZERO);
    check_principal(t, 1.0, -1.0, "saddle origin");
    close(parallel(t.d1, Vec3::new(0.0, 1.0, 0.0)), 1.0, "saddle d1");
    // Away from the origin: the Monge-patch formulas, mean curvature negated (our sign).
    for (surface, a, b) in [(paraboloid, 0.6, 0.4), (saddle, 0.5, -0.5)] {
        for p in cloud(30) {
            let (fx, fy, fxx, fyy) = (2.0 * a * p.x, 2.0 * b * p.y, 2.0 * a, 2.0 * b);
            let w2 = 1.0 + fx * fx + fy * fy;
            let gauss = fxx * fyy / (w2 * w2);
            let mean = -((1.0 + fy * fy) * fxx + (1.0 + fx * fx) * fyy) / (2.0 * w2.powf(1.5));
            let t = surface.truth(Vec3::new(p.x, p.y, a * p.x * p.x + b * p.y * p.y));
            close(t.k1 * t.k2, gauss, "Monge K");
            close(0.5 * (t.k1 + t.k2), mean, "Monge H");
            assert!(t.k1 >= t.k2);
        }
    }
}

#[test]
fn ellipsoid_truth_at_axis_points_and_gauss_everywhere() {
    let (a, b, c) = (1.5, 1.0, 0.75);
    let e = Ellipsoid { a, b, c };
    let sorted = |x: f64, y: f64| (x.max(y), x.min(y));
    let (k1, k2) = sorted(a / (b * b), a / (c * c));
    check_principal(e.truth(Vec3::new(a, 0.0, 0.0)), k1, k2, "(a, 0, 0)");
    let (k1, k2) = sorted(b / (a * a), b / (c * c));
    check_principal(e.truth(Vec3::new(0.0, -b, 0.0)), k1, k2, "(0, -b, 0)");
    let (k1, k2) = sorted(c / (a * a), c / (b * b));
    check_principal(e.truth(Vec3::new(0.0, 0.0, c)), k1, k2, "(0, 0, c)");
    for p in cloud(40) {
        let q = e.project(p);
        let s = (q.x / (a * a)).powi(2) + (q.y / (b * b)).powi(2) + (q.z / (c * c)).powi(2);
        let gauss = 1.0 / ((a * b * c).powi(2) * s * s);
        let t = e.truth(q);
        close(t.k1 * t.k2, gauss, "ellipsoid K");
        assert!(t.k2 > 0.0);
    }
}

#[test]
fn projection_finds_the_closest_point() {
    for surface in AnalyticSurface::SUITE {
        for p in cloud(60) {
            // Points within a tenth of the smallest curvature radius of the surface.
            let start = surface.project(p * 0.9);
            let n = surface.normal(start);
            let offset = 0.05 * (p.x + p.y);
            let q = surface.project(start + n * offset);
            let f = surface.implicit(q);
            assert!(
                f.value.abs() / f.gradient.norm() < 1e-12,
                "{}",
                surface.name()
            );
            let d = start + n * offset - q;
            let tangential = d - surface.normal(q) * d.dot(surface.normal(q));
            assert!(tangential.norm() < 1e-11, "{} {p:?}", surface.name());
            assert!(
                (q - start).norm() < 1e-9,
                "{}: {q:?} vs {start:?}",
                surface.name()
            );
        }
    }
    let sphere = Sphere { radius: 1.5 };
    let p = Vec3::new(0.3, -2.0, 0.7);
    assert!((sphere.project(p) - p * (1.5 / p.norm())).norm() < 1e-14);
}

fn valences(test: &TestMesh) -> (usize, usize) {
    let conn = test.mesh.connectivity();
    (0..test.mesh.vertex_count() as u32)
        .filter(|&v| !conn.is_boundary_vertex(v))
        .map(|v| conn.valence(v))
        .fold((usize::MAX, 0), |(lo, hi), k| (lo.min(k), hi.max(k)))
}

fn assert_valid_on_surface(surface: AnalyticSurface, test: &TestMesh) {
    let name = surface.name();
    let report = validate(&test.mesh);
    assert!(report.is_clean(), "{name}: {:?}", report.problems);
    let closed = surface.boundary_distance(Vec3::ZERO).is_none();
    assert_eq!(report.closed, closed, "{name}");
    assert_eq!(report.components, 1, "{name}");
    for f in 0..test.mesh.face_count() as u32 {
        let [a, b, c] = test.mesh.triangle(f);
        let n = test.mesh.face_normal(f).unwrap();
        assert!(
            n.dot(surface.normal((a + b + c) / 3.0)) > 0.5,
            "{name}: face {f} flipped"
        );
    }
    for (v, &p) in test.mesh.positions().iter().enumerate() {
        let f = surface.implicit(p);
        assert!(
            f.value.abs() / f.gradient.norm() < 1e-12,
            "{name}: vertex {v}"
        );
        assert_eq!(test.truth[v], surface.truth(p));
    }
    let interior = test.interior.iter().filter(|&&i| i).count();
    if closed {
        assert_eq!(interior, test.mesh.vertex_count(), "{name}");
    } else {
        let conn = test.mesh.connectivity();
        assert!((0..test.mesh.vertex_count() as u32)
            .filter(|&v| conn.is_boundary_vertex(v))
            .all(|v| !test.interior[v as usize]));
        assert!(
            interior > test.mesh.vertex_count() / 2,
            "{name}: {interior}"
        );
    }
}

#[test]
fn regular_and_irregular_meshes_are_valid_and_sized() {
    for surface in AnalyticSurface::SUITE {
        let name = surface.name();
        let regular = surface.mesh(10_000, Layout::Regular);
        let n = regular.mesh.vertex_count();
        assert!((9_000..=11_000).contains(&n), "{name}: {n} vertices");
        assert_valid_on_surface(surface, &regular);
        let irregular = surface.mesh(10_000, Layout::Irregular { seed: 3 });
        assert_eq!(irregular.mesh.vertex_count(), n);
        assert_valid_on_surface(surface, &irregular);
        let (lo, hi) = valences(&irregular);
        assert!(lo <= 4 && hi >= 8, "{name}: valences {lo}..{hi}");
        let edges = |t: &TestMesh| {
            let m = &t.mesh;
            let lengths: Vec<f64> = (0..m.connectivity().edge_count() as u32)
                .map(|e| m.edge_length(e))
                .collect();
            let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
            (lengths.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lengths.len() as f64).sqrt()
                / mean
        };
        assert!(edges(&irregular) > edges(&regular), "{name}: edge spread");
    }
}

#[test]
fn small_targets_give_the_smallest_meshes() {
    for surface in AnalyticSurface::SUITE {
        for target in [0, 1, 30] {
            let test = surface.mesh(target, Layout::Irregular { seed: 1 });
            assert!(validate(&test.mesh).is_clean(), "{}", surface.name());
        }
    }
}

#[test]
fn irregular_meshes_are_reproducible_by_seed() {
    let torus = AnalyticSurface::standard("torus").unwrap();
    let a = torus.mesh(3000, Layout::Irregular { seed: 5 });
    let b = torus.mesh(3000, Layout::Irregular { seed: 5 });
    let c = torus.mesh(3000, Layout::Irregular { seed: 6 });
    assert_eq!(a.mesh.positions(), b.mesh.positions());
    assert_eq!(a.mesh.faces(), b.mesh.faces());
    assert_ne!(a.mesh.positions(), c.mesh.positions());
    let regular = torus.mesh(3000, Layout::Regular);
    assert_ne!(a.mesh.faces(), regular.mesh.faces());
}

#[test]
#[should_panic(expected = "torus major − minor radius must be positive")]
fn invalid_parameters_panic() {
    Torus {
        major: 0.5,
        minor: 1.0,
    }
    .mesh(100, Layout::Regular);
}

#[test]
fn noise_has_the_requested_sigma_and_is_reproducible() {
    let test = AnalyticSurface::standard("ellipsoid")
        .unwrap()
        .mesh(10_000, Layout::Irregular { seed: 2 });
    let clean = &test.mesh;
    let sigma = NoiseLevel::EdgeFraction(0.01).sigma(clean);
    close(sigma, 0.01 * clean.mean_edge_length(), "edge sigma");
    let bbox = NoiseLevel::BboxFraction(0.001).sigma(clean);
    close(
        bbox,
        0.001 * clean.bounding_box().unwrap().diagonal(),
        "bbox sigma",
    );
    let noisy = add_normal_noise(clean, sigma, 11);
    let normals = clean.vertex_normals(trimetric::geometry::NormalWeighting::Area);
    let offsets: Vec<f64> = (0..clean.vertex_count())
        .map(|v| {
            let d = noisy.positions()[v] - clean.positions()[v];
            assert!((d - normals[v] * d.dot(normals[v])).norm() < 1e-15);
            d.dot(normals[v])
        })
        .collect();
    let n = offsets.len() as f64;
    let mean = offsets.iter().sum::<f64>() / n;
    let std = (offsets.iter().map(|o| (o - mean).powi(2)).sum::<f64>() / n).sqrt();
    assert!(
        (std / sigma - 1.0).abs() < 0.03,
        "std {std} vs sigma {sigma}"
    );
    assert!(mean.abs() < 4.0 * sigma / n.sqrt());
    let again = add_normal_noise(clean, sigma, 11);
    assert_eq!(again.positions(), noisy.positions());
    assert_ne!(
        add_normal_noise(clean, sigma, 12).positions(),
        noisy.positions()
    );
    assert_eq!(
        add_normal_noise(clean, 0.0, 11).positions(),
        clean.positions()
    );
}
