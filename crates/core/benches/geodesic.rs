//! Geodesic distances on a 40k-vertex icosphere (subdivision 6, 40 962 vertices): the edge
//! Dijkstra full field, the direction method's stencil precomputation and full-field solve at
//! ring orders 1, 2, 3, and one point-to-point query (120° apart) through [`geodesic::solve`]
//! (which restricts itself to the region that can hold the path). The peers (pygeodesic,
//! potpourri3d, libigl, scipy) are timed on the same surfaces, with their errors, by
//! `scripts/geodesic_peers.py`.
//!
//! The mesh's connectivity is built once, outside the timings.
//!
//! Run: `cargo bench -p trimetric --bench geodesic`.

use std::f64::consts::PI;
use std::sync::OnceLock;

use trimetric::geodesic::directions::{DirectionOptions, DirectionSolver};
use trimetric::geodesic::edge::{self, EdgeGraph};
use trimetric::geodesic::{self, Method};
use trimetric::{shapes, SurfacePoint, TriMesh};

fn main() {
    divan::main();
}

const SOURCE: SurfacePoint = SurfacePoint::Vertex(0);

/// The unit icosphere with 40 962 vertices, built once per run with its connectivity.
fn sphere() -> &'static TriMesh {
    static MESH: OnceLock<TriMesh> = OnceLock::new();
    MESH.get_or_init(|| {
        let mesh = shapes::icosphere(1.0, 6);
        mesh.connectivity();
        mesh
    })
}

/// The vertex closest to 120° from the source: far, but not the antipode, to which every
/// meridian is a shortest path (so no search region could be smaller than the sphere). The
/// same target as `scripts/geodesic_peers.py`.
fn far_vertex(mesh: &TriMesh) -> SurfacePoint {
    let p = SOURCE.position(mesh);
    let off = |v: u32| (p.dot(mesh.position(v)) - (2.0 * PI / 3.0).cos()).abs();
    let far = (0..mesh.vertex_count() as u32)
        .min_by(|&a, &b| off(a).total_cmp(&off(b)))
        .unwrap();
    SurfacePoint::Vertex(far)
}

fn options(rings: u8) -> DirectionOptions {
    DirectionOptions {
        rings,
        directions_per_edge: None,
        ..Default::default()
    }
}

#[divan::bench(sample_count = 10)]
fn edge_dijkstra_field(bencher: divan::Bencher) {
    let mesh = sphere();
    let graph = EdgeGraph::new(mesh);
    bencher.bench_local(|| edge::dijkstra(mesh, &graph, &[SOURCE]));
}

#[divan::bench(args = [1, 2, 3], sample_count = 10)]
fn directions_new(rings: u8) -> usize {
    let solver = DirectionSolver::new(sphere(), options(rings));
    usize::from(solver.options().rings)
}

#[divan::bench(args = [1, 2, 3], sample_count = 10)]
fn directions_field(bencher: divan::Bencher, rings: u8) {
    let solver = DirectionSolver::new(sphere(), options(rings));
    bencher.bench_local(|| solver.distances(&[SOURCE]));
}

#[divan::bench(sample_count = 10)]
fn directions_point_to_point(bencher: divan::Bencher) {
    let mesh = sphere();
    let target = far_vertex(mesh);
    let method = Method::Directions(DirectionOptions::default());
    bencher.bench_local(|| geodesic::solve(mesh, &method, &[SOURCE], &[target]).unwrap());
}
