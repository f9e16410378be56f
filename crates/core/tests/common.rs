//! Helpers shared by the integration tests.

use std::path::PathBuf;

use trimetric::{TriMesh, Vec3};

/// `../shared/data` next to the repository (or `$TRIMETRIC_SHARED_DATA`), if present.
pub fn shared_data() -> Option<PathBuf> {
    shared_dir("TRIMETRIC_SHARED_DATA", "data")
}

/// `../shared/reference` next to the repository (or `$TRIMETRIC_SHARED_REFERENCE`), if
/// present.
pub fn shared_reference() -> Option<PathBuf> {
    shared_dir("TRIMETRIC_SHARED_REFERENCE", "reference")
}

/// `../shared/<name>` (or the directory in `$<var>`), with a note when it is absent.
fn shared_dir(var: &str, name: &str) -> Option<PathBuf> {
    let dir = std::env::var_os(var).map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared")
            .join(name)
    });
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: shared {name} not found at {}", dir.display());
        None
    }
}

/// A mesh from plain arrays.
pub fn mesh(points: &[[f64; 3]], faces: &[[u32; 3]]) -> TriMesh {
    TriMesh::new(
        points.iter().map(|&p| Vec3::from(p)).collect(),
        faces.to_vec(),
    )
    .unwrap()
}

/// A regular `n × n` grid of unit squares in z = 0, each split along the same diagonal, so
/// that interior vertices have valence 6 (a hexagonal lattice).
pub fn hex_grid(n: u32) -> TriMesh {
    let mut points = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            points.push([i as f64, j as f64, 0.0]);
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut faces = Vec::new();
    for j in 0..n {
        for i in 0..n {
            faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    mesh(&points, &faces)
}

/// A regular tetrahedron-like closed mesh with outward faces.
pub fn tetrahedron() -> TriMesh {
    mesh(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        &[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    )
}

/// Each triangle split into four at its edge midpoints. The surface is the same set of flat
/// pieces, so every distance on it is unchanged; the original vertices keep their indices.
pub fn midpoint_subdivision(mesh: &TriMesh) -> TriMesh {
    let mut points = mesh.positions().to_vec();
    let mut midpoints = std::collections::HashMap::new();
    let mut midpoint = |a: u32, b: u32| {
        *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
            let m = (mesh.position(a) + mesh.position(b)) * 0.5;
            points.push(m);
            points.len() as u32 - 1
        })
    };
    let mut faces = Vec::with_capacity(4 * mesh.faces().len());
    for &[a, b, c] in mesh.faces() {
        let (ab, bc, ca) = (midpoint(a, b), midpoint(b, c), midpoint(c, a));
        faces.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    TriMesh::new(points, faces).unwrap()
}
