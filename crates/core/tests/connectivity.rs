//! Half-edge connectivity, rings, clusters, loops and components on hand-made meshes.

use trimetric::mesh::{ClusterBuilder, RingCluster};
use trimetric::shapes;

use crate::common::{hex_grid, mesh, tetrahedron};

#[test]
fn tetrahedron_is_closed_with_euler_characteristic_two() {
    let m = tetrahedron();
    let c = m.connectivity();
    assert_eq!(c.edge_count(), 6);
    assert_eq!(c.euler_characteristic(), 2);
    assert!(c.boundary_loops().is_empty());
    for h in 0..c.halfedge_count() as u32 {
        let t = c.twin(h).expect("closed mesh: every half-edge has a twin");
        assert_eq!(c.twin(t), Some(h));
        assert_eq!(c.origin(t), c.target(h));
        assert_eq!(c.edge(t), c.edge(h));
    }
    assert!(m.signed_volume() > 0.0);
}

#[test]
fn single_triangle_has_one_loop_of_three() {
    let m = mesh(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], &[[0, 1, 2]]);
    let c = m.connectivity();
    let loops = c.boundary_loops();
    assert_eq!(loops.len(), 1);
    assert_eq!(loops[0].len(), 3);
    assert_eq!(c.euler_characteristic(), 1);
    // The boundary half-edges of the loop chain tip to tail.
    for w in loops[0].windows(2) {
        assert_eq!(c.target(w[0]), c.origin(w[1]));
    }
}

#[test]
fn one_ring_is_counter_clockwise_and_closes_on_interior_vertices() {
    let m = shapes::icosphere(1.0, 2);
    let c = m.connectivity();
    for v in 0..m.vertex_count() as u32 {
        let ring: Vec<u32> = c.neighbors(v).collect();
        assert_eq!(
            ring.len(),
            c.vertex_face_count(v),
            "closed fan: one neighbour per face"
        );
        let p = m.position(v);
        for i in 0..ring.len() {
            let a = m.position(ring[i]) - p;
            let b = m.position(ring[(i + 1) % ring.len()]) - p;
            assert!(
                a.cross(b).dot(p) > 0.0,
                "ring of {v} not counter-clockwise at {i}"
            );
        }
    }
}

#[test]
fn boundary_vertex_ring_starts_and_ends_on_the_boundary() {
    let m = hex_grid(4);
    let c = m.connectivity();
    let corner = 0; // valence 2 or 3 corner of the grid
    let ring: Vec<u32> = c.neighbors(corner).collect();
    assert_eq!(ring.len(), c.vertex_face_count(corner) + 1);
    assert!(c.is_boundary_vertex(corner));
    assert!(c.is_boundary_halfedge(c.outgoing(corner)[0]));
}

#[test]
fn ring_clusters_of_a_hexagonal_lattice_have_the_lattice_counts() {
    let m = hex_grid(10);
    let c = m.connectivity();
    let center = 5 * 11 + 5;
    assert_eq!(c.valence(center), 6);
    let mut builder = ClusterBuilder::new(c);
    let mut cluster = RingCluster::default();
    for k in 1..=3u8 {
        builder.build(c, center, k, &mut cluster);
        let k = k as usize;
        let (v, f) = (1 + 3 * k * (k + 1), 6 * k * k);
        assert_eq!(cluster.vertices.len(), v, "vertices of order {k}");
        assert_eq!(cluster.faces.len(), f, "faces of order {k}");
        assert_eq!(
            cluster.edges.len(),
            v + f - 1,
            "edges of order {k} (a disk: V - E + F = 1)"
        );
        assert_eq!(
            cluster.rings.iter().filter(|&&r| r as usize == k).count(),
            6 * k
        );
        // Every cluster edge joins two cluster vertices.
        for &e in &cluster.edges {
            for w in c.edge_vertices(e) {
                assert!(cluster.vertices.contains(&w));
            }
        }
    }
}

#[test]
fn bow_tie_vertex_has_two_fans_and_touching_loops_form_one_curve() {
    let m = mesh(
        &[
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
        ],
        &[[0, 1, 2], [0, 3, 4]],
    );
    let c = m.connectivity();
    assert_eq!(c.fan_count(0), 2);
    assert!(!c.is_manifold_vertex(0));
    let loops = c.boundary_loops();
    assert_eq!(loops.len(), 1);
    assert_eq!(loops[0].len(), 6);
    for i in 0..6 {
        assert_eq!(c.target(loops[0][i]), c.origin(loops[0][(i + 1) % 6]));
    }
}

#[test]
fn non_manifold_and_inconsistent_edges_get_no_twins() {
    // Three faces on edge 0-1.
    let fin = mesh(
        &[
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        &[[0, 1, 2], [1, 0, 3], [1, 0, 4]],
    );
    let c = fin.connectivity();
    let e = c.edge(0).unwrap();
    assert_eq!(c.edge_face_count(e), 3);
    assert!(c.twin(0).is_none());
    // Two faces traversing edge 0-1 in the same direction.
    let flipped = mesh(
        &[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]],
        &[[0, 1, 2], [0, 1, 3]],
    );
    let c = flipped.connectivity();
    let e = c.edge(0).unwrap();
    assert_eq!(c.edge_face_count(e), 2);
    assert!(!c.is_consistently_oriented_edge(e));
}

#[test]
fn faces_with_repeated_indices_are_left_out() {
    let m = mesh(
        &[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2], [0, 1, 1]],
    );
    let c = m.connectivity();
    assert_eq!(c.edge_count(), 3);
    assert!(c.edge(3).is_none());
    assert_eq!(c.usable_face_count(), 1);
    assert_eq!(c.components().count(), 1);
}

#[test]
fn components_are_numbered_largest_first() {
    let a = hex_grid(3);
    let (mut p, mut f) = a.into_parts();
    let base = p.len() as u32;
    p.extend([[5.0, 5.0, 0.0], [6.0, 5.0, 0.0], [5.0, 6.0, 0.0]].map(trimetric::Vec3::from));
    f.insert(0, [base, base + 1, base + 2]);
    let m = trimetric::TriMesh::new(p, f).unwrap();
    let comps = m.connectivity().components();
    assert_eq!(comps.count(), 2);
    assert_eq!(comps.face_counts, vec![18, 1]);
    assert_eq!(comps.face_component[0], 1);
}
