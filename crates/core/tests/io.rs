//! Format round trips and the PLY reader's coverage of types, strips, skipped elements and
//! errors.

use trimetric::io::{self, Encoding, Format, ScalarProperty, VertexAttributes};
use trimetric::{shapes, Error, TriMesh};

fn attributes(n: usize) -> VertexAttributes {
    VertexAttributes {
        scalars: vec![
            ScalarProperty {
                name: "k1".into(),
                values: (0..n).map(|i| i as f64 * 0.25).collect(),
            },
            ScalarProperty {
                name: "distance".into(),
                values: (0..n).map(|i| (i as f64).sqrt()).collect(),
            },
        ],
        colors: Some(
            (0..n)
                .map(|i| [i as u8, (2 * i) as u8, 255 - i as u8])
                .collect(),
        ),
    }
}

fn assert_same_mesh(a: &TriMesh, b: &TriMesh, tol: f64) {
    assert_eq!(a.vertex_count(), b.vertex_count());
    assert_eq!(a.faces(), b.faces());
    for (p, q) in a.positions().iter().zip(b.positions()) {
        assert!(p.distance(*q) <= tol, "{p:?} vs {q:?}");
    }
}

fn round_trip(
    mesh: &TriMesh,
    attrs: &VertexAttributes,
    format: Format,
    encoding: Encoding,
) -> (TriMesh, VertexAttributes) {
    let bytes = io::to_bytes(mesh, attrs, format, encoding).unwrap();
    io::parse(&bytes, format).unwrap()
}

#[test]
fn ply_round_trips_exactly_with_scalars_and_colours() {
    let mesh = shapes::torus(1.0, 0.3, 24, 12);
    let attrs = attributes(mesh.vertex_count());
    for encoding in [Encoding::Binary, Encoding::Ascii] {
        let (back, back_attrs) = round_trip(&mesh, &attrs, Format::Ply, encoding);
        assert_same_mesh(&mesh, &back, 0.0);
        assert_eq!(back_attrs, attrs, "{encoding:?}");
    }
}

#[test]
fn obj_round_trips_exactly() {
    let mesh = shapes::icosphere(2.0, 2);
    let (back, _) = round_trip(
        &mesh,
        &VertexAttributes::none(),
        Format::Obj,
        Encoding::Ascii,
    );
    assert_same_mesh(&mesh, &back, 0.0);
}

#[test]
fn off_round_trips_exactly() {
    let mesh = shapes::icosphere(1.0, 2);
    let (back, _) = round_trip(
        &mesh,
        &VertexAttributes::none(),
        Format::Off,
        Encoding::Ascii,
    );
    assert_same_mesh(&mesh, &back, 0.0);
}

#[test]
fn stl_round_trips_with_welded_vertices() {
    let mesh = shapes::icosphere(1.0, 2);
    for encoding in [Encoding::Binary, Encoding::Ascii] {
        let (back, _) = round_trip(&mesh, &VertexAttributes::none(), Format::Stl, encoding);
        assert_eq!(
            back.vertex_count(),
            mesh.vertex_count(),
            "{encoding:?}: welded"
        );
        assert_eq!(back.face_count(), mesh.face_count());
        // STL stores f32 coordinates.
        for f in 0..mesh.face_count() as u32 {
            for (p, q) in mesh.triangle(f).iter().zip(back.triangle(f)) {
                assert!(p.distance(q) < 1e-6);
            }
        }
        assert_eq!(back.connectivity().euler_characteristic(), 2);
    }
}

/// A PLY with every scalar type in the vertex element, a list with unusual count/index
/// types, and an unknown element in between, in the given format.
fn all_types_ply(format: &str) -> Vec<u8> {
    let header = format!(
        "ply\nformat {format} 1.0\ncomment all types\n\
         element vertex 3\nproperty char a\nproperty uchar b\nproperty short c\n\
         property ushort d\nproperty int e\nproperty uint f\nproperty float x\n\
         property double y\nproperty float32 z\n\
         element junk 2\nproperty list uint8 float32 stuff\nproperty int16 w\n\
         element face 1\nproperty uchar flags\nproperty list ushort uint vertex_indices\n\
         end_header\n"
    );
    let mut out = header.into_bytes();
    let vertices = [
        [-1.0, 1.0, -2.0, 2.0, -3.0, 3.0, 0.5, 0.25, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
    ];
    let big = format.contains("big");
    macro_rules! put {
        ($t:ty, $v:expr) => {{
            let v = $v as $t;
            out.extend(if big {
                v.to_be_bytes().to_vec()
            } else {
                v.to_le_bytes().to_vec()
            });
        }};
    }
    if format == "ascii" {
        for v in vertices {
            let s: Vec<String> = v.iter().map(|x| x.to_string()).collect();
            out.extend(format!("{}\n", s.join(" ")).bytes());
        }
        out.extend(b"2 1.5 2.5 7\n0 -3\n5 3 0 1 2\n");
    } else {
        for v in vertices {
            put!(i8, v[0]);
            put!(u8, v[1]);
            put!(i16, v[2]);
            put!(u16, v[3]);
            put!(i32, v[4]);
            put!(u32, v[5]);
            put!(f32, v[6]);
            put!(f64, v[7]);
            put!(f32, v[8]);
        }
        put!(u8, 2);
        put!(f32, 1.5);
        put!(f32, 2.5);
        put!(i16, 7);
        put!(u8, 0);
        put!(i16, -3);
        put!(u8, 5);
        put!(u16, 3);
        for i in [0u32, 1, 2] {
            put!(u32, i);
        }
    }
    out
}

#[test]
fn ply_reads_every_scalar_type_in_all_three_encodings() {
    for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
        let (mesh, attrs) = io::parse(&all_types_ply(format), Format::Ply).unwrap();
        assert_eq!(mesh.faces(), &[[0, 1, 2]], "{format}");
        assert_eq!(mesh.position(0).to_array(), [0.5, 0.25, 0.0], "{format}");
        let names: Vec<&str> = attrs.scalars.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["a", "b", "c", "d", "e", "f"], "{format}");
        let first: Vec<f64> = attrs.scalars.iter().map(|s| s.values[0]).collect();
        assert_eq!(first, [-1.0, 1.0, -2.0, 2.0, -3.0, 3.0], "{format}");
    }
}

#[test]
fn ply_triangle_strips_alternate_winding_and_restart() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n\
property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n\
0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n\
8 0 1 2 3 -1 2 3 4\n";
    let (mesh, _) = io::parse(text, Format::Ply).unwrap();
    assert_eq!(mesh.faces(), &[[0, 1, 2], [2, 1, 3], [2, 3, 4]]);
}

#[test]
fn ply_polygons_are_fan_triangulated() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n\
property double z\nelement face 1\nproperty list uchar int vertex_index\nend_header\n\
0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
    let (mesh, _) = io::parse(text, Format::Ply).unwrap();
    assert_eq!(mesh.faces(), &[[0, 1, 2], [0, 2, 3]]);
}

fn parse_error(bytes: &[u8], format: Format) -> String {
    match io::parse(bytes, format) {
        Err(e @ Error::Parse(_)) => e.to_string(),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn truncated_binary_ply_says_where_it_ended() {
    let mesh = shapes::icosphere(1.0, 2);
    let bytes = io::to_bytes(
        &mesh,
        &VertexAttributes::none(),
        Format::Ply,
        Encoding::Binary,
    )
    .unwrap();
    let cut = bytes.len() - 100;
    let msg = parse_error(&bytes[..cut], Format::Ply);
    assert!(msg.contains(&format!("byte {cut}")), "{msg}");
    assert!(msg.contains("face") && msg.contains("of 320"), "{msg}");
}

#[test]
fn ply_header_errors_name_the_line() {
    let msg = parse_error(
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
        Format::Ply,
    );
    assert!(msg.contains("end_header"), "{msg}");
    let msg = parse_error(
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
        Format::Ply,
    );
    assert!(msg.starts_with("line 4:") && msg.contains("quad"), "{msg}");
    let msg = parse_error(b"ply\nformat ascii 2.0\nend_header\n", Format::Ply);
    assert!(msg.starts_with("line 2:"), "{msg}");
}

#[test]
fn ply_face_index_out_of_range_names_the_face() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n";
    let msg = parse_error(text, Format::Ply);
    assert!(msg.contains("face 1 of 2") && msg.contains('7'), "{msg}");
}

#[test]
fn ply_ascii_bad_number_names_the_line() {
    let text = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n\
property float z\nend_header\n0 0 0\n1 zero 0\n";
    let msg = parse_error(text, Format::Ply);
    assert!(msg.starts_with("line 9:") && msg.contains("zero"), "{msg}");
}

#[test]
fn huge_element_counts_fail_without_allocating_for_them() {
    let text = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\n\
property float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
    let msg = parse_error(text, Format::Ply);
    assert!(msg.contains("vertex 0 of 4000000000000"), "{msg}");
}

#[test]
fn csv_has_a_header_and_one_row_per_vertex() {
    let d = ScalarProperty {
        name: "distance".into(),
        values: vec![0.0, f64::NAN, 2.5],
    };
    assert_eq!(
        io::csv::to_string(&[d]).unwrap(),
        "vertex,distance\n0,0\n1,\n2,2.5\n"
    );
}

#[test]
fn atomic_write_replaces_and_refuses_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.ply");
    let mesh = shapes::icosphere(1.0, 1);
    io::write(&path, &mesh, &VertexAttributes::none(), Encoding::Binary).unwrap();
    assert_eq!(io::read(&path).unwrap().face_count(), 80);
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(leftovers.len(), 1, "no temporary file left behind");
    let alias = dir.path().join(".").join("m.ply");
    assert!(io::atomic::refuse_overwrite(&alias, &[&path]).is_err());
    assert!(io::atomic::refuse_overwrite(&dir.path().join("n.ply"), &[&path]).is_ok());
}

#[test]
fn unknown_extension_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mesh.xyz");
    std::fs::write(&path, b"hello").unwrap();
    let msg = io::read(&path).unwrap_err().to_string();
    assert!(
        msg.contains("mesh.xyz") && msg.contains("unknown mesh format"),
        "{msg}"
    );
}
