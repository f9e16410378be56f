//! Object File Format (Geomview OFF and its variants COFF, NOFF, STOFF, 4OFF, ...), ascii.
//!
//! Per-vertex extras (normals, colours, texture coordinates) and face colours are skipped;
//! polygons are fan-triangulated; indices are 0-based.
use crate::error::{ParseError, Result};
use crate::io::text::{count_of, line_error, number, parse_int, point, show, tokens, Fan, Lines};
use crate::io::Parsed;
use crate::mesh::TriMesh;

/// The prefix of a header keyword `[ST][C][N][4][n]OFF` (for example `C` for `COFF`), or
/// `None` if `tok` is not one.
fn keyword_prefix(tok: &[u8]) -> Option<&[u8]> {
    let mut prefix = tok.strip_suffix(b"OFF")?;
    // The optional parts in reverse order, so that each may appear once, in order.
    for part in [&b"n"[..], b"4", b"N", b"C", b"ST"] {
        prefix = prefix.strip_suffix(part).unwrap_or(prefix);
    }
    prefix.is_empty().then(|| &tok[..tok.len() - 3])
}

/// Whether `tok` is an OFF header keyword (`OFF`, `COFF`, `NOFF`, `CNOFF`, `STOFF`, `4OFF`,
/// ...): used to recognise OFF files by content.
pub(crate) fn is_header_keyword(tok: &[u8]) -> bool {
    keyword_prefix(tok).is_some()
}

/// Parses an ascii OFF file. The header counts are only compared with, never allocated
/// for: a file claiming more vertices than it holds fails when its lines run out.
pub(crate) fn parse(bytes: &[u8]) -> Result<Parsed> {
    let mut lines = Lines::new(bytes, 1);
    let (n, line) = lines
        .next_content()
        .ok_or_else(|| ParseError::whole("file is empty: expected an OFF header"))?;
    let first = tokens(line).next().unwrap_or_default();
    let mut homogeneous = false;
    let (vertex_count, face_count) = match keyword_prefix(first) {
        Some(prefix) => {
            if prefix.contains(&b'n') {
                return Err(line_error(
                    n,
                    "nOFF (vertex dimension in the header) is not supported",
                ));
            }
            homogeneous = prefix.contains(&b'4');
            match tokens(line).nth(1) {
                Some(b"BINARY") => {
                    return Err(line_error(n, "binary OFF is not supported: use ascii OFF"))
                }
                Some(_) => counts(tokens(line).skip(1), n)?,
                None => {
                    let (n, line) = lines.next_content().ok_or_else(|| {
                        line_error(n, "file ended before the vertex and face counts")
                    })?;
                    counts(tokens(line), n)?
                }
            }
        }
        None if parse_int::<u64>(first).is_some() => counts(tokens(line), n)?,
        None => {
            return Err(line_error(
                n,
                format!(
                    "expected 'OFF' or the vertex and face counts, found '{}'",
                    show(first)
                ),
            ))
        }
    };

    let mut positions = Vec::new();
    for i in 0..vertex_count {
        let (n, line) = lines.next_content().ok_or_else(|| {
            line_error(
                lines.line(),
                format!("file ended after {i} of {vertex_count} vertices"),
            )
        })?;
        let mut toks = tokens(line);
        let p = point(&mut toks, n, "vertex")?;
        if homogeneous {
            let w = toks
                .next()
                .ok_or_else(|| line_error(n, "4OFF vertex has no w coordinate"))?;
            positions.push(p / number(w, n, "w coordinate")?);
        } else {
            positions.push(p);
        }
    }

    let mut faces = Vec::new();
    for i in 0..face_count {
        let (n, line) = lines.next_content().ok_or_else(|| {
            line_error(
                lines.line(),
                format!("file ended after {i} of {face_count} faces"),
            )
        })?;
        face(tokens(line), n, vertex_count, &mut faces)?;
    }
    Ok(Parsed {
        positions,
        faces,
        attributes: Default::default(),
    })
}

/// The vertex and face counts at the start of `toks`; the edge count is optional and ignored.
fn counts<'a>(mut toks: impl Iterator<Item = &'a [u8]>, line: u64) -> Result<(u64, u64)> {
    let mut count = |what: &str| {
        let tok = toks
            .next()
            .ok_or_else(|| line_error(line, format!("the {what} count is missing")))?;
        parse_int::<u64>(tok).ok_or_else(|| {
            line_error(
                line,
                format!("{what} count '{}' is not a whole number", show(tok)),
            )
        })
    };
    Ok((count("vertex")?, count("face")?))
}

/// A face `k i1 .. ik [colour]`, fan-triangulated into `faces`.
fn face<'a>(
    mut toks: impl Iterator<Item = &'a [u8]>,
    line: u64,
    vertex_count: u64,
    faces: &mut Vec<[u32; 3]>,
) -> Result<()> {
    let k_tok = toks.next().unwrap_or_default();
    let k = parse_int::<u64>(k_tok).ok_or_else(|| {
        line_error(
            line,
            format!("face vertex count '{}' is not a whole number", show(k_tok)),
        )
    })?;
    if k < 3 {
        return Err(line_error(
            line,
            format!("face needs at least 3 vertices, found {k}"),
        ));
    }
    let mut fan = Fan::default();
    for listed in 0..k {
        let tok = toks.next().ok_or_else(|| {
            line_error(
                line,
                format!("face has {k} vertices but lists only {listed} indices"),
            )
        })?;
        let index = parse_int::<i64>(tok).ok_or_else(|| {
            line_error(
                line,
                format!("vertex index '{}' is not a whole number", show(tok)),
            )
        })?;
        let v = u64::try_from(index)
            .ok()
            .filter(|&i| i < vertex_count)
            .and_then(|i| u32::try_from(i).ok());
        let v = v.ok_or_else(|| {
            line_error(
                line,
                format!(
                    "vertex index {index} is out of range: the file has {}, numbered from 0",
                    count_of(vertex_count, "vertex", "vertices")
                ),
            )
        })?;
        fan.push(v, faces);
    }
    Ok(())
}

/// Writes `OFF`, the counts, `x y z` lines (shortest round-trip floats) and `3 a b c` lines.
pub(crate) fn write(out: &mut impl std::io::Write, mesh: &TriMesh) -> std::io::Result<()> {
    writeln!(out, "OFF\n{} {} 0", mesh.vertex_count(), mesh.face_count())?;
    for p in mesh.positions() {
        writeln!(out, "{} {} {}", p.x, p.y, p.z)?;
    }
    for [a, b, c] in mesh.faces() {
        writeln!(out, "3 {a} {b} {c}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::{Error, Location};
    use crate::io::text::testing::{
        assert_sane, parse_error_text, shared_files, tetrahedron, token_soup,
    };
    use crate::math::Vec3;

    fn err(text: &str) -> String {
        parse_error_text(parse(text.as_bytes()))
    }

    #[test]
    fn keywords() {
        for k in [
            "OFF", "COFF", "NOFF", "CNOFF", "STOFF", "STCNOFF", "4OFF", "nOFF", "C4OFF",
        ] {
            assert!(is_header_keyword(k.as_bytes()), "{k}");
        }
        for k in ["off", "OF", "CCOFF", "NCOFF", "XOFF", "OFFX", "3", ""] {
            assert!(!is_header_keyword(k.as_bytes()), "{k}");
        }
    }

    #[test]
    fn reads_headers_comments_extras_and_polygons() {
        let square = "4 1 0\n0 0 0\n1 0 0 255 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 1 0 0\n";
        let expected = vec![[0, 1, 2], [0, 2, 3]];
        for text in [
            format!("OFF\n{square}"),
            format!("# c\n\nCOFF # k\n# c\n{square}"),
            format!("OFF {square}"),
            square.replace("4 1 0\n", "4 1\n"),
            format!("NOFF\r\n{}", square.replace('\n', "\r\n")),
        ] {
            let p = parse(text.as_bytes()).unwrap_or_else(|e| panic!("{text:?}: {e}"));
            assert_eq!(p.positions.len(), 4, "{text:?}");
            assert_eq!(p.positions[1], Vec3::new(1.0, 0.0, 0.0));
            assert_eq!(p.faces, expected, "{text:?}");
        }
    }

    #[test]
    fn homogeneous_coordinates_are_divided_by_w() {
        let p = parse(b"4OFF\n3 1 0\n2 4 6 2\n0 0 0 1\n1 0 0 1\n3 0 1 2\n").unwrap();
        assert_eq!(p.positions[0], Vec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn errors_name_the_line_and_token() {
        assert_eq!(
            parse(b"").unwrap_err().to_string(),
            "file is empty: expected an OFF header"
        );
        assert_eq!(
            err("OFF\n"),
            "line 1: file ended before the vertex and face counts"
        );
        assert_eq!(err("OFF\n3\n"), "line 2: the face count is missing");
        assert_eq!(
            err("OFF\n3 x 0\n"),
            "line 2: face count 'x' is not a whole number"
        );
        assert_eq!(
            err("ply\n"),
            "line 1: expected 'OFF' or the vertex and face counts, found 'ply'"
        );
        assert_eq!(
            err("OFF BINARY\n"),
            "line 1: binary OFF is not supported: use ascii OFF"
        );
        assert!(err("nOFF\n3\n").starts_with("line 1: nOFF"));
        assert_eq!(
            err("OFF\n3 1 0\n0 0 0\n1 0\n"),
            "line 4: vertex has only 2 of 3 coordinates"
        );
        assert_eq!(
            err("OFF\n3 1 0\n0 0 0\n1 0 #\n"),
            "line 4: vertex has only 2 of 3 coordinates"
        );
        assert_eq!(
            err("OFF\n2 1 0\n0 0 0\n1 e 0\n"),
            "line 4: coordinate 'e' is not a number"
        );
        assert_eq!(
            err("OFF\n3 1 0\n0 0 0\n"),
            "line 3: file ended after 1 of 3 vertices"
        );
        let head = "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n";
        assert_eq!(
            err(&format!("{head}3 0 1 2\n")),
            "line 6: file ended after 1 of 2 faces"
        );
        assert_eq!(
            err(&format!("{head}3 0 1 3\n")),
            "line 6: vertex index 3 is out of range: the file has 3 vertices, numbered from 0"
        );
        assert_eq!(
            err(&format!("{head}3 0 -1 2\n")),
            "line 6: vertex index -1 is out of range: the file has 3 vertices, numbered from 0"
        );
        assert_eq!(
            err(&format!("{head}2 0 1\n")),
            "line 6: face needs at least 3 vertices, found 2"
        );
        assert_eq!(
            err(&format!("{head}4 0 1 2\n")),
            "line 6: face has 4 vertices but lists only 3 indices"
        );
        assert_eq!(
            err(&format!("{head}3 0 1.5 2\n")),
            "line 6: vertex index '1.5' is not a whole number"
        );
        assert_eq!(
            err(&format!("{head}t 0 1 2\n")),
            "line 6: face vertex count 't' is not a whole number"
        );
    }

    proptest::proptest! {
        #[test]
        fn never_panics(text in token_soup(&[
            "OFF", "COFF", "4OFF", "BINARY", " ", "\n", "#", "0", "1", "2", "3", "4", "-1",
            "0.5", "1.#INF", "99999999999", "x",
        ])) {
            assert_sane(parse(text.as_bytes()));
        }
    }

    #[test]
    fn round_trip_keeps_positions_and_faces() {
        let mesh = tetrahedron();
        let mut out = Vec::new();
        write(&mut out, &mesh).unwrap();
        assert!(out.starts_with(b"OFF\n4 4 0\n"));
        let p = parse(&out).unwrap();
        assert_eq!(p.positions, mesh.positions());
        assert_eq!(p.faces, mesh.faces());
    }

    #[test]
    fn bad_files_fail_clearly_without_allocating_for_the_header() {
        let Some(files) = shared_files("bad", "off") else {
            return;
        };
        let read = |name: &str| {
            let path = files.iter().find(|p| p.ends_with(name)).unwrap();
            parse(&std::fs::read(path).unwrap()).unwrap_err()
        };
        let Error::Parse(e) = read("assimp_OutOfMemory.off") else {
            panic!()
        };
        assert_eq!(e.location, Some(Location::Line(16)));
        // The six face lines read as vertices (an OFF vertex line may carry extra values).
        assert_eq!(e.message, "file ended after 14 of 353535235358 vertices");
        let Error::Parse(e) = read("assimp_empty.off") else {
            panic!()
        };
        assert!(e.message.contains("empty"), "{e}");
    }
}
