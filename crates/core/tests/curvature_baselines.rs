//! The baseline curvature estimators against analytic truth: accuracy on clean meshes of
//! about 10k vertices, orientation, and robustness on broken meshes.
//!
//! Error measure (issue 4): for k1 and k2 separately, the RMS of `|k − k_true|` over the
//! interior vertices divided by the RMS of `|k_true|`, then averaged. Where the truth of one
//! of them is identically zero (the cylinder's k2), the RMS of both truths is the divisor.

use trimetric::curvature::{
    estimate, CurvatureField, Flags, JetFrame, JetOptions, Method, Neighbourhood, QuadricOptions,
};
use trimetric::{shapes, TriMesh, Vec3};

/// Analytic principal curvatures `(k1, k2)` at a vertex position, our sign convention.
type Truth = dyn Fn(Vec3) -> (f64, f64);

fn baselines() -> [Method; 5] {
    [
        Method::Quadric(QuadricOptions::default()),
        Method::Jet(JetOptions::default()),
        Method::Rusinkiewicz,
        Method::Taubin,
        Method::Cotan,
    ]
}

/// A test surface: mesh, truth, and which vertices count as interior.
struct Surface {
    name: &'static str,
    mesh: TriMesh,
    truth: Box<Truth>,
    interior: Box<dyn Fn(Vec3) -> bool>,
}

/// Principal curvatures of the graph of `z = f(x, y)` with +z normals, in our convention
/// (positive bending away from +z), from the derivatives of `f`.
fn monge_truth(fx: f64, fy: f64, fxx: f64, fxy: f64, fyy: f64) -> (f64, f64) {
    let w = (1.0 + fx * fx + fy * fy).sqrt();
    let (e, f, g) = (1.0 + fx * fx, fx * fy, 1.0 + fy * fy);
    let (l, m, n) = (-fxx / w, -fxy / w, -fyy / w);
    let det = e * g - f * f;
    let gauss = (l * n - m * m) / det;
    let mean = (e * n - 2.0 * f * m + g * l) / (2.0 * det);
    principal(mean, gauss)
}

fn principal(mean: f64, gauss: f64) -> (f64, f64) {
    let spread = (mean * mean - gauss).max(0.0).sqrt();
    (mean + spread, mean - spread)
}

fn surfaces() -> Vec<Surface> {
    let (a, b) = (1.0, 0.5);
    let (major, minor) = (2.0, 0.5);
    let (ea, eb, ec) = (3.0, 2.0, 1.0);
    let inner_square = |p: Vec3| p.x.abs() <= 0.8 && p.y.abs() <= 0.8;
    vec![
        Surface {
            name: "sphere",
            mesh: shapes::icosphere(2.0, 5),
            truth: Box::new(|_| (0.5, 0.5)),
            interior: Box::new(|_| true),
        },
        Surface {
            name: "cylinder",
            mesh: shapes::cylinder(1.0, 4.0, 128, 80),
            truth: Box::new(|_| (1.0, 0.0)),
            interior: Box::new(|p| p.z.abs() <= 1.5),
        },
        Surface {
            name: "torus",
            mesh: shapes::torus(major, minor, 200, 50),
            truth: Box::new(move |p| {
                let c = (p.x.hypot(p.y) - major) / minor; // cos v
                (1.0 / minor, c / (major + minor * c))
            }),
            interior: Box::new(|_| true),
        },
        Surface {
            name: "ellipsoid",
            mesh: shapes::ellipsoid(ea, eb, ec, 5),
            truth: Box::new(move |p| {
                let q = (p.x / (ea * ea)).powi(2)
                    + (p.y / (eb * eb)).powi(2)
                    + (p.z / (ec * ec)).powi(2);
                let abc2 = (ea * eb * ec).powi(2);
                let gauss = 1.0 / (abc2 * q * q);
                let mean =
                    (ea * ea + eb * eb + ec * ec - p.norm_squared()) / (2.0 * abc2 * q.powf(1.5));
                principal(mean, gauss)
            }),
            interior: Box::new(|_| true),
        },
        Surface {
            name: "saddle",
            mesh: shapes::saddle(1.0, 100),
            truth: Box::new(|p| monge_truth(2.0 * p.x, -2.0 * p.y, 2.0, 0.0, -2.0)),
            interior: Box::new(inner_square),
        },
        Surface {
            name: "paraboloid",
            mesh: shapes::paraboloid(1.0, 100, a, b),
            truth: Box::new(move |p| {
                monge_truth(2.0 * a * p.x, 2.0 * b * p.y, 2.0 * a, 0.0, 2.0 * b)
            }),
            interior: Box::new(inner_square),
        },
    ]
}

/// The relative RMS error of the module docs; panics if an interior vertex is missing.
fn relative_error(s: &Surface, field: &CurvatureField) -> f64 {
    let mut sums = [0.0; 4]; // error², truth² for k1 and k2
    for (v, p) in s.mesh.positions().iter().enumerate() {
        if !(s.interior)(*p) {
            continue;
        }
        let c = field.values[v].unwrap_or_else(|| panic!("{}: vertex {v} missing", s.name));
        let (t1, t2) = (s.truth)(*p);
        sums[0] += (c.k1 - t1).powi(2);
        sums[1] += t1 * t1;
        sums[2] += (c.k2 - t2).powi(2);
        sums[3] += t2 * t2;
    }
    let both = 0.5 * (sums[1] + sums[3]);
    let divisor = |t: f64| if t > 1e-9 * both { t } else { both };
    0.5 * ((sums[0] / divisor(sums[1])).sqrt() + (sums[2] / divisor(sums[3])).sqrt())
}

/// Upper bounds of the relative error per method (rows as [`baselines`]) and surface
/// (columns as [`surfaces`]): the measured errors with a margin, tight enough to catch a
/// wrong sign, a missing slope correction or a wrong weighting.
///
/// Taubin's tensor is poor wherever the 1-ring's edge directions are not spread evenly
/// (its `4 M − tr M` step amplifies the unevenness fourfold): about 7% per vertex on an
/// icosphere, 80% on a grid torus of anisotropic cells. Its mean curvature is good.
const BOUNDS: [[f64; 6]; 5] = [
    // sphere, cylinder, torus, ellipsoid, saddle, paraboloid
    [0.0025, 0.0025, 0.017, 0.005, 0.001, 0.001], // quadric, 2 rings
    [0.003, 0.003, 0.023, 0.006, 0.002, 0.001],   // jet, degree 2, 2 rings, PCA frame
    [0.01, 0.001, 0.003, 0.01, 0.0012, 0.001],    // rusinkiewicz
    [0.2, 0.35, 0.9, 0.4, 0.35, 0.6],             // taubin
    [0.001, 0.001, 0.001, 0.0045, 0.0006, 0.001], // cotan
];

#[test]
fn clean_surfaces_within_known_accuracy() {
    let surfaces = surfaces();
    let mut failures = Vec::new();
    eprintln!(
        "{:14}{}",
        "",
        surfaces
            .iter()
            .map(|s| format!("{:>11}", s.name))
            .collect::<String>()
    );
    for (method, bounds) in baselines().iter().zip(BOUNDS) {
        let mut line = format!("{:14}", method.name());
        for (s, bound) in surfaces.iter().zip(bounds) {
            let field = estimate(&s.mesh, method).unwrap();
            let error = relative_error(s, &field);
            line += &format!("{:>10.3}%", 100.0 * error);
            if error.is_nan() || error > bound {
                failures.push(format!(
                    "{} on {}: {error} > {bound}",
                    method.name(),
                    s.name
                ));
            }
        }
        eprintln!("{line}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Angle in degrees between the lines of two unit vectors.
fn line_angle(a: Vec3, b: Vec3) -> f64 {
    a.dot(b).abs().min(1.0).acos().to_degrees()
}

/// The median and the largest angle between the k1 direction of `field` and `truth` over
/// the vertices where `keep` holds.
fn direction_errors(
    mesh: &TriMesh,
    field: &CurvatureField,
    keep: impl Fn(Vec3) -> bool,
    truth: impl Fn(Vec3) -> Vec3,
) -> (f64, f64) {
    let mut angles: Vec<f64> = (0..mesh.vertex_count())
        .filter(|&v| keep(mesh.positions()[v]))
        .map(|v| {
            let d1 = field.values[v].unwrap().directions.unwrap()[0];
            line_angle(d1, truth(mesh.positions()[v]))
        })
        .collect();
    angles.sort_by(f64::total_cmp);
    (angles[angles.len() / 2], *angles.last().unwrap())
}

#[test]
fn principal_directions_follow_the_cylinder_and_the_torus() {
    let cylinder = shapes::cylinder(1.0, 4.0, 128, 80);
    let torus = shapes::torus(2.0, 0.5, 200, 50);
    let around_axis = |p: Vec3| Vec3::new(-p.y, p.x, 0.0).normalized().unwrap();
    let around_tube = |p: Vec3| {
        let radial = Vec3::new(p.x, p.y, 0.0).normalized().unwrap();
        let (c, s) = (p.x.hypot(p.y) - 2.0, p.z); // r cos v, r sin v
        (Vec3::new(0.0, 0.0, c) - radial * s).normalized().unwrap()
    };
    // (method, median and largest angle on the cylinder, on the torus), in degrees.
    for (method, bounds) in [
        (baselines()[0], [0.02, 0.02, 0.2, 0.25]),
        (baselines()[1], [0.02, 0.02, 0.15, 0.2]),
        (baselines()[2], [0.01, 0.01, 0.05, 0.06]),
        // Taubin's directions lean towards the grids' diagonals.
        (baselines()[3], [15.0, 15.0, 15.0, 20.0]),
    ] {
        let field = estimate(&cylinder, &method).unwrap();
        let (median, max) = direction_errors(&cylinder, &field, |p| p.z.abs() <= 1.5, around_axis);
        eprintln!(
            "{} cylinder: median {median:.3}°, max {max:.3}°",
            method.name()
        );
        assert!(median <= bounds[0] && max <= bounds[1], "{}", method.name());
        let field = estimate(&torus, &method).unwrap();
        let (median, max) = direction_errors(&torus, &field, |_| true, around_tube);
        eprintln!(
            "{} torus: median {median:.3}°, max {max:.3}°",
            method.name()
        );
        assert!(median <= bounds[2] && max <= bounds[3], "{}", method.name());
    }
    let cotan = estimate(&cylinder, &Method::Cotan).unwrap();
    assert!(cotan
        .values
        .iter()
        .flatten()
        .all(|c| c.directions.is_none()));
}

/// The mesh with every face reversed.
fn flipped(mesh: &TriMesh) -> TriMesh {
    let faces = mesh.faces().iter().map(|&[a, b, c]| [a, c, b]).collect();
    TriMesh::new(mesh.positions().to_vec(), faces).unwrap()
}

#[test]
fn reversing_the_faces_flips_the_signs() {
    let sphere = shapes::icosphere(1.0, 4);
    let torus = shapes::torus(2.0, 0.5, 96, 24);
    for method in baselines() {
        let name = method.name();
        let outward = estimate(&sphere, &method).unwrap();
        let inward = estimate(&flipped(&sphere), &method).unwrap();
        for (v, p) in sphere.positions().iter().enumerate() {
            let (o, i) = (outward.values[v].unwrap(), inward.values[v].unwrap());
            assert!(
                o.k2 > 0.7 && o.k1 < 1.3 && o.normal.dot(*p) > 0.99,
                "{name} {o:?}"
            );
            assert!(
                i.k1 < -0.7 && i.k2 > -1.3 && i.normal.dot(*p) < -0.99,
                "{name} {i:?}"
            );
        }
        // Exactly antisymmetric on a surface of both signs: k1' = −k2, k2' = −k1.
        let outward = estimate(&torus, &method).unwrap();
        let inward = estimate(&flipped(&torus), &method).unwrap();
        let mut signs = [0; 2];
        for (o, i) in outward.values.iter().zip(&inward.values) {
            let (o, i) = (o.unwrap(), i.unwrap());
            assert!(
                (o.k1 + i.k2).abs() < 1e-9 && (o.k2 + i.k1).abs() < 1e-9,
                "{name}"
            );
            signs[usize::from(o.gauss() < 0.0)] += 1;
        }
        // Taubin's errors make most of this coarse torus a saddle.
        if method != Method::Taubin {
            assert!(signs[0] > 1000 && signs[1] > 1000, "{name}: {signs:?}");
        }
    }
}

/// A paraboloid patch with a hole, slivers, a face repeating a vertex, a zero-area face, a
/// non-manifold edge and vertex, an unused vertex and a NaN vertex.
fn broken_mesh() -> TriMesh {
    let grid = shapes::paraboloid(1.0, 20, 1.0, 0.5);
    let (mut points, faces) = grid.into_parts();
    let in_hole = |f: &[u32; 3]| {
        f.iter().all(|&v| {
            let p = points[v as usize];
            p.x.abs() < 0.25 && p.y.abs() < 0.25
        })
    };
    let mut faces: Vec<[u32; 3]> = faces.iter().filter(|f| !in_hole(f)).copied().collect();
    let n = points.len() as u32;
    let far = |x: f64| Vec3::new(5.0 + x, 0.0, 0.0);
    points.extend([
        far(0.0),                                // n: collinear face
        far(1.0),                                // n + 1
        far(2.0),                                // n + 2
        Vec3::new(0.5, 0.5, 7.0),                // n + 3: fin on a grid edge (non-manifold)
        Vec3::new(9.0, 9.0, 9.0),                // n + 4: unused
        Vec3::new(f64::NAN, 0.0, 0.0),           // n + 5: NaN
        Vec3::new(-1.0, -1.0, 1.0),              // n + 6: bowtie at corner vertex 0
        Vec3::new(-1.0, -1.5, 1.0),              // n + 7
        points[30] + Vec3::new(1e-12, 0.0, 0.0), // n + 8: sliver on vertex 30
    ]);
    faces.extend([
        [n, n + 1, n + 2],
        [n, n, n + 1],
        [22, 23, n + 3],
        [n + 5, n, n + 1],
        [0, n + 6, n + 7],
        [30, n + 8, 31],
    ]);
    TriMesh::new(points, faces).unwrap()
}

#[test]
fn broken_meshes_give_flags_not_nan_or_panics() {
    let mesh = broken_mesh();
    let conn = mesh.connectivity();
    let options = [
        Method::Quadric(QuadricOptions {
            neighbourhood: Neighbourhood::Radius(0.3),
            constant: true,
        }),
        Method::Jet(JetOptions {
            neighbourhood: Neighbourhood::Rings(3),
            degree: 4,
            frame: JetFrame::VertexNormal,
        }),
    ];
    let unused = mesh.vertex_count() - 5;
    for method in baselines().into_iter().chain(options) {
        let name = method.name();
        let field = estimate(&mesh, &method).unwrap();
        assert_eq!(field.len(), mesh.vertex_count());
        for (v, (value, flags)) in field.values.iter().zip(&field.flags).enumerate() {
            assert_eq!(
                value.is_none(),
                flags.contains(Flags::MISSING),
                "{name} {v}"
            );
            if let Some(c) = value {
                let numbers = [c.k1, c.k2, c.normal.x, c.normal.y, c.normal.z];
                assert!(
                    numbers.iter().all(|x| x.is_finite()) && c.k1 >= c.k2,
                    "{name} {v}"
                );
            }
            if conn.is_boundary_vertex(v as u32) {
                assert!(flags.contains(Flags::BOUNDARY), "{name} {v}");
            }
        }
        assert!(field.values[unused].is_none(), "{name}");
        // Interior vertices far from the damage keep good estimates.
        let centre_ring = field.values[10 * 21 + 3].expect(name);
        assert!(centre_ring.k1 < 0.0, "{name} {centre_ring:?}");
        // At most the 80 + 16 boundary vertices (cotan), the 9 unused ones of the hole, the
        // 9 added ones and a few at the damage.
        assert!(
            field.missing_count() <= 120,
            "{name}: {}",
            field.missing_count()
        );
    }
}

#[test]
fn invalid_options_are_errors() {
    let mesh = shapes::icosphere(1.0, 1);
    let bad_radius = QuadricOptions {
        neighbourhood: Neighbourhood::Radius(-1.0),
        ..QuadricOptions::default()
    };
    assert!(estimate(&mesh, &Method::Quadric(bad_radius)).is_err());
    for degree in [0, 1, 5] {
        let jet = JetOptions {
            degree,
            ..JetOptions::default()
        };
        assert!(estimate(&mesh, &Method::Jet(jet)).is_err());
    }
    let names: Vec<&str> = baselines().iter().map(Method::name).collect();
    assert_eq!(names, ["quadric", "jet", "rusinkiewicz", "taubin", "cotan"]);
}

#[test]
fn jet_degrees_and_frames() {
    let mesh = shapes::torus(2.0, 0.5, 200, 50);
    let truth = surfaces().swap_remove(2);
    for (degree, frame, hood, bound) in [
        (2, JetFrame::VertexNormal, Neighbourhood::Rings(2), 0.02),
        (3, JetFrame::Pca, Neighbourhood::Rings(2), 0.02),
        (4, JetFrame::Pca, Neighbourhood::Rings(3), 0.02),
    ] {
        let jet = JetOptions {
            neighbourhood: hood,
            degree,
            frame,
        };
        let field = estimate(&mesh, &Method::Jet(jet)).unwrap();
        let error = relative_error(&truth, &field);
        eprintln!(
            "jet degree {degree} {frame:?} {hood:?}: {:.3}%",
            100.0 * error
        );
        assert!(error < bound);
        assert!(field.flags.iter().all(|f| !f.contains(Flags::FEW_POINTS)));
    }
    // Degree 4 over two rings of a regular mesh: 19 points suffice, over one ring (7) not.
    let one_ring = JetOptions {
        neighbourhood: Neighbourhood::Rings(1),
        degree: 4,
        frame: JetFrame::Pca,
    };
    let field = estimate(&mesh, &Method::Jet(one_ring)).unwrap();
    assert!(field.flags.iter().all(|f| f.contains(Flags::FEW_POINTS)));
    assert_eq!(field.missing_count(), 0);
}
