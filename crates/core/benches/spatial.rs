//! Closest-point and nearest-vertex queries (landmark snapping): 100k queries within two
//! edge lengths of a 100k-face torus. Run: `cargo bench -p trimetric --bench spatial`.

use trimetric::spatial::SurfaceIndex;
use trimetric::{shapes, TriMesh, Vec3};

fn main() {
    divan::main();
}

fn setup() -> (TriMesh, Vec<Vec3>) {
    let mesh = shapes::torus(2.0, 0.5, 250, 200);
    let h = mesh.mean_edge_length();
    // A fixed scatter: vertex positions nudged along a repeating offset pattern.
    let points = (0..100_000u32)
        .map(|i| {
            let v = (i.wrapping_mul(2_654_435_761) % mesh.vertex_count() as u32) as u32;
            let k = f64::from(i % 7) / 7.0 - 0.5;
            mesh.position(v) + Vec3::new(k, -0.7 * k, 0.4 * k) * (2.0 * h)
        })
        .collect();
    (mesh, points)
}

#[divan::bench(sample_count = 5)]
fn build_100k_faces(bencher: divan::Bencher) {
    let (mesh, _) = setup();
    bencher.bench_local(|| SurfaceIndex::new(&mesh));
}

#[divan::bench(sample_count = 5)]
fn closest_point_100k(bencher: divan::Bencher) {
    let (mesh, points) = setup();
    let index = SurfaceIndex::new(&mesh);
    bencher.bench_local(|| {
        points
            .iter()
            .map(|&p| index.closest_point(&mesh, p).unwrap().distance)
            .sum::<f64>()
    });
}

#[divan::bench(sample_count = 5)]
fn nearest_vertex_100k(bencher: divan::Bencher) {
    let (mesh, points) = setup();
    let index = SurfaceIndex::new(&mesh);
    bencher.bench_local(|| {
        points
            .iter()
            .map(|&p| index.nearest_vertex(&mesh, p).unwrap())
            .max()
    });
}
