//! Prints the error of each geodesic method against analytic distances on test surfaces.
//!
//! Run: `cargo run --release -p trimetric --example geodesic_accuracy`

use std::time::Instant;

use trimetric::geodesic::directions::{DirectionOptions, DirectionSolver};
use trimetric::geodesic::edge::{self, EdgeGraph};
use trimetric::geodesic::DistanceField;
use trimetric::{shapes, SurfacePoint, TriMesh};

/// Mean and max relative error, and the most negative signed relative error (how far the
/// field falls below the truth), over vertices farther than `min_distance` from the source.
fn errors(field: &DistanceField, truth: &[f64], min_distance: f64) -> (f64, f64, f64) {
    let mut sum = 0.0;
    let mut max: f64 = 0.0;
    let mut below: f64 = 0.0;
    let mut n = 0;
    for (v, &t) in truth.iter().enumerate() {
        if t < min_distance {
            continue;
        }
        let Some(d) = field.get(v as u32) else {
            continue;
        };
        let signed = (d - t) / t;
        sum += signed.abs();
        max = max.max(signed.abs());
        below = below.min(signed);
        n += 1;
    }
    (sum / n as f64, max, below)
}

fn report(name: &str, mesh: &TriMesh, source: u32, truth: &[f64]) {
    let h = mesh.mean_edge_length();
    let src = [SurfacePoint::Vertex(source)];
    let t = Instant::now();
    let graph = EdgeGraph::new(mesh);
    let d = edge::dijkstra(mesh, &graph, &src);
    let te = t.elapsed().as_secs_f64();
    let (m, x, _) = errors(&d, truth, 3.0 * h);
    println!(
        "{name:<28} {:>7} v  edge        mean {:.4}% max {:.4}%  {te:.3}s",
        mesh.vertex_count(),
        100.0 * m,
        100.0 * x
    );
    for rings in 1..=3u8 {
        let t = Instant::now();
        let solver = DirectionSolver::new(
            mesh,
            DirectionOptions {
                rings,
                directions_per_edge: None,
                ..Default::default()
            },
        );
        let tb = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let d = solver.distances(&src);
        let ts = t.elapsed().as_secs_f64();
        let (m, x, below) = errors(&d, truth, 3.0 * h);
        // Trace paths to 20 spread-out targets and compare their length with the truth.
        let mut worst: f64 = 0.0;
        let mut mean = 0.0;
        let mut count = 0;
        for k in 1..=20 {
            let v = (k * mesh.vertex_count() / 21) as u32;
            if truth[v as usize] < 3.0 * h {
                continue;
            }
            if let Some(p) = solver.trace(&d, &src, SurfacePoint::Vertex(v)) {
                let e = (p.length(mesh) - truth[v as usize]) / truth[v as usize];
                worst = worst.max(e.abs());
                mean += e.abs();
                count += 1;
            }
        }
        println!("{name:<28} {:>7} v  directions k={rings} mean {:.4}% max {:.4}% lowest {:+.3}%  build {tb:.3}s solve {ts:.3}s residual {:.1e}  paths {count}: mean {:.3}% max {:.3}%", mesh.vertex_count(), 100.0 * m, 100.0 * x, 100.0 * below, solver.fixed_point_residual(&src, &d), 100.0 * mean / count.max(1) as f64, 100.0 * worst);
    }
}

/// Edge and direction errors against the exact solution on a real scan (no analytic truth).
fn report_scan(path: &str, source: u32) {
    let Ok(mesh) = trimetric::io::read(path) else {
        println!("{path}: not found, skipped");
        return;
    };
    let t = Instant::now();
    let exact = trimetric::geodesic::exact::exact_distances(&mesh, &[SurfacePoint::Vertex(source)])
        .unwrap();
    println!("{path}: exact field {:.3}s", t.elapsed().as_secs_f64());
    report(
        path.rsplit('/').next().unwrap(),
        &mesh,
        source,
        exact.as_slice(),
    );
}

/// Great-circle distance from vertex 0 on a unit sphere.
fn great_circle(mesh: &TriMesh) -> Vec<f64> {
    let p0 = mesh.position(0);
    mesh.positions()
        .iter()
        .map(|p| p.dot(p0).clamp(-1.0, 1.0).acos())
        .collect()
}

fn main() {
    report_scan("../shared/data/faces/facefuns_f26.ply", 100);
    report_scan("../shared/data/faces/stfaces_neutral.ply", 1000);
    for general in [
        "fandisk.obj",
        "spot_low_resolution.obj",
        "bunny-manifold.obj",
    ] {
        report_scan(&format!("../shared/data/general/{general}"), 0);
    }
    report_scan("../shared/data/faces/demosthenes-low-res.obj", 0);
    for s in [5, 6] {
        let mesh = shapes::icosphere(1.0, s);
        report(&format!("icosphere {s}"), &mesh, 0, &great_circle(&mesh));
        let mesh = shapes::jittered_sphere(1.0, s, 0.3, 1);
        report(
            &format!("jittered sphere {s}"),
            &mesh,
            0,
            &great_circle(&mesh),
        );
    }
    for n in [100, 200] {
        let mesh = shapes::perturbed_plane_grid(n, n, 1.0, 1.0, 0.3, 3);
        let p0 = mesh.position(0);
        let truth: Vec<f64> = mesh.positions().iter().map(|p| p.distance(p0)).collect();
        report(&format!("perturbed plane {n}"), &mesh, 0, &truth);
    }
}
