//! Property tests: connectivity invariants on random face lists and generated shapes, and
//! parsers that never panic on arbitrary or mutated input.

use proptest::prelude::*;
use trimetric::io::{self, Encoding, Format, VertexAttributes};
use trimetric::{shapes, TriMesh, Vec3};

fn random_mesh() -> impl Strategy<Value = TriMesh> {
    (3u32..12).prop_flat_map(|n| {
        proptest::collection::vec([0..n, 0..n, 0..n], 1..30).prop_map(move |faces| {
            let p = (0..n)
                .map(|i| Vec3::new(i as f64, (i * i) as f64, (i % 3) as f64))
                .collect();
            TriMesh::new(p, faces).unwrap()
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn connectivity_invariants_hold_on_any_face_list(m in random_mesh()) {
        let c = m.connectivity();
        let mut listed = vec![0u32; c.halfedge_count()];
        for v in 0..m.vertex_count() as u32 {
            for &h in c.outgoing(v) {
                prop_assert_eq!(c.origin(h), v);
                listed[h as usize] += 1;
            }
        }
        for h in 0..c.halfedge_count() as u32 {
            let usable = c.edge(h).is_some();
            prop_assert_eq!(listed[h as usize], usable as u32, "each usable half-edge listed once");
            if let Some(t) = c.twin(h) {
                prop_assert_eq!(c.twin(t), Some(h));
                prop_assert_eq!(c.origin(t), c.target(h));
                prop_assert_eq!(c.target(t), c.origin(h));
                prop_assert_eq!(c.edge(t), c.edge(h));
            }
        }
        // Edges are exactly the distinct vertex pairs of usable faces.
        let mut pairs = std::collections::HashSet::new();
        for f in m.faces().iter().filter(|f| f[0] != f[1] && f[1] != f[2] && f[0] != f[2]) {
            for i in 0..3 {
                let (a, b) = (f[i], f[(i + 1) % 3]);
                pairs.insert((a.min(b), a.max(b)));
            }
        }
        prop_assert_eq!(pairs.len(), c.edge_count());
        // Loops cover each boundary edge once; on oriented manifold meshes they are closed
        // walks.
        let loops = c.boundary_loops();
        let boundary = (0..c.edge_count() as u32).filter(|&e| c.is_boundary_edge(e)).count();
        prop_assert_eq!(loops.iter().map(Vec::len).sum::<usize>(), boundary);
        let oriented = (0..c.edge_count() as u32).all(|e| c.is_consistently_oriented_edge(e));
        for l in loops.iter().filter(|_| oriented) {
            for i in 0..l.len() {
                prop_assert_eq!(c.target(l[i]), c.origin(l[(i + 1) % l.len()]));
            }
        }
        // Neighbour rings are made of adjacent vertices.
        for v in 0..m.vertex_count() as u32 {
            for w in c.neighbors(v) {
                prop_assert!(pairs.contains(&(v.min(w), v.max(w))));
            }
        }
    }

    #[test]
    fn generated_shapes_have_the_right_euler_characteristic(s in 0u32..4, a in 3usize..20, b in 3usize..20) {
        prop_assert_eq!(shapes::icosphere(1.0, s).connectivity().euler_characteristic(), 2);
        prop_assert_eq!(shapes::torus(1.0, 0.3, a, b).connectivity().euler_characteristic(), 0);
        let cyl = shapes::cylinder(1.0, 1.0, a, b);
        prop_assert_eq!(cyl.connectivity().euler_characteristic(), 0);
        prop_assert_eq!(cyl.connectivity().boundary_loops().len(), 2);
        prop_assert_eq!(shapes::plane_grid(a, b, 1.0, 1.0).connectivity().euler_characteristic(), 1);
    }

    #[test]
    fn parsers_never_panic_on_arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        for format in [Format::Ply, Format::Obj, Format::Stl, Format::Off] {
            let _ = io::parse(&bytes, format);
        }
    }

    #[test]
    fn parsers_never_panic_on_mutated_valid_files(pos in any::<prop::sample::Index>(), byte in any::<u8>(), cut in any::<prop::sample::Index>()) {
        let mesh = shapes::icosphere(1.0, 1);
        for (format, encoding) in [
            (Format::Ply, Encoding::Binary),
            (Format::Ply, Encoding::Ascii),
            (Format::Obj, Encoding::Ascii),
            (Format::Stl, Encoding::Binary),
            (Format::Stl, Encoding::Ascii),
            (Format::Off, Encoding::Ascii),
        ] {
            let mut bytes = io::to_bytes(&mesh, &VertexAttributes::none(), format, encoding).unwrap();
            let i = pos.index(bytes.len());
            bytes[i] = byte;
            let _ = io::parse(&bytes, format);
            let _ = io::parse(&bytes[..cut.index(bytes.len())], format);
        }
    }
}
