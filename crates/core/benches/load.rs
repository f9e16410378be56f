//! Loading a 1M-triangle binary PLY and building its connectivity (issue 2's speed target:
//! within 1 s). The peers (trimesh, libigl) are timed on the same file by
//! `scripts/bench_load_peers.py`.
//!
//! Run: `cargo bench -p trimetric --bench load`.

use std::path::PathBuf;
use std::sync::OnceLock;

use trimetric::io::{self, Encoding, VertexAttributes};
use trimetric::{shapes, validate};

fn main() {
    divan::main();
}

/// A torus with 1000 × 500 × 2 = 1M triangles, written once per run.
fn million_triangle_ply() -> &'static PathBuf {
    static FILE: OnceLock<PathBuf> = OnceLock::new();
    FILE.get_or_init(|| {
        let path = std::env::temp_dir().join("trimetric-bench-torus-1m.ply");
        let mesh = shapes::torus(1.0, 0.25, 1000, 500);
        io::write(&path, &mesh, &VertexAttributes::none(), Encoding::Binary).unwrap();
        path
    })
}

#[divan::bench(sample_count = 10)]
fn read_binary_ply_1m() -> trimetric::TriMesh {
    io::read(million_triangle_ply()).unwrap()
}

#[divan::bench(sample_count = 10)]
fn read_and_connectivity_1m() -> usize {
    let mesh = io::read(million_triangle_ply()).unwrap();
    mesh.connectivity().edge_count()
}

#[divan::bench(sample_count = 5)]
fn validate_1m(bencher: divan::Bencher) {
    let mesh = io::read(million_triangle_ply()).unwrap();
    bencher.bench_local(|| validate::validate(&mesh).problems.len());
}
