//! Line and token helpers shared by the text formats (OBJ, OFF, ascii PLY, ascii STL).

use crate::error::{Error, Location, ParseError, Result};
use crate::math::Vec3;

/// Iterates over the lines of a byte buffer with their 1-based numbers; line ends (`\n`,
/// `\r\n` or a lone `\r`) are stripped.
pub(crate) struct Lines<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: u64,
}

impl<'a> Lines<'a> {
    /// Lines of `bytes`, numbered from `first_line`.
    pub(crate) fn new(bytes: &'a [u8], first_line: u64) -> Self {
        Lines {
            bytes,
            pos: 0,
            line: first_line.saturating_sub(1),
        }
    }

    /// Byte offset of the next line in the buffer given to [`Lines::new`].
    pub(crate) fn offset(&self) -> usize {
        self.pos
    }

    /// Number of the last line returned (0 before the first).
    pub(crate) fn line(&self) -> u64 {
        self.line
    }

    /// The next line that is neither blank nor only a `#` comment, with the comment removed.
    pub(crate) fn next_content(&mut self) -> Option<(u64, &'a [u8])> {
        self.find_map(|(n, line)| {
            let line = strip_comment(line);
            tokens(line).next().is_some().then_some((n, line))
        })
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = (u64, &'a [u8]);

    fn next(&mut self) -> Option<Self::Item> {
        if self.pos >= self.bytes.len() {
            return None;
        }
        let rest = &self.bytes[self.pos..];
        let end = rest
            .iter()
            .position(|&b| b == b'\n' || b == b'\r')
            .unwrap_or(rest.len());
        let mut step = end;
        if end < rest.len() {
            step += if rest[end] == b'\r' && rest.get(end + 1) == Some(&b'\n') {
                2
            } else {
                1
            };
        }
        self.pos += step;
        self.line += 1;
        Some((self.line, &rest[..end]))
    }
}

/// Whitespace-separated tokens of a line.
pub(crate) fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
}

/// The line without a trailing `#` comment. A `#` right after a `.` is not a comment: it is
/// part of an MSVC special value such as `1.#IND` (see [`parse_f64`]).
pub(crate) fn strip_comment(line: &[u8]) -> &[u8] {
    let starts_comment = |i: usize| line[i] == b'#' && (i == 0 || line[i - 1] != b'.');
    match (0..line.len()).find(|&i| starts_comment(i)) {
        Some(i) => &line[..i],
        None => line,
    }
}

/// The first token of the buffer, skipping blank lines and `#` comments.
pub(crate) fn first_token(bytes: &[u8]) -> Option<&[u8]> {
    Lines::new(bytes, 1)
        .take(64)
        .find_map(|(_, line)| tokens(strip_comment(line)).next())
}

/// Parses a floating-point number. Accepts what Rust accepts (including `nan`, `inf`,
/// `-inf`, `infinity`, case-insensitively) and the MSVC spellings `1.#IND`, `1.#INF`,
/// `1.#QNAN` that some exporters write: those become NaN or ±infinity, so that validation
/// reports them instead of the load failing.
pub(crate) fn parse_f64(tok: &[u8]) -> Option<f64> {
    let s = std::str::from_utf8(tok).ok()?;
    if let Ok(x) = s.parse::<f64>() {
        return Some(x);
    }
    let (negative, body) = match s.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, s.strip_prefix('+').unwrap_or(s)),
    };
    let upper = body.to_ascii_uppercase();
    let special = upper.split_once(".#").map(|(_, kind)| kind.to_string())?;
    let value = if special.starts_with("INF") {
        f64::INFINITY
    } else if special.starts_with("IND")
        || special.starts_with("QNAN")
        || special.starts_with("SNAN")
    {
        f64::NAN
    } else {
        return None;
    };
    Some(if negative { -value } else { value })
}

/// Parses a decimal integer.
pub(crate) fn parse_int<T: std::str::FromStr>(tok: &[u8]) -> Option<T> {
    std::str::from_utf8(tok).ok()?.parse().ok()
}

/// A token as text for an error message (lossy, shortened).
pub(crate) fn show(tok: &[u8]) -> String {
    let s: String = String::from_utf8_lossy(tok).escape_debug().collect();
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s
    }
}

/// A parse error at a 1-based line.
pub(crate) fn line_error(line: u64, message: impl Into<String>) -> Error {
    Error::Parse(ParseError::at(Location::Line(line), message))
}

/// Parses a number, or a line error naming the token and what it should have been.
pub(crate) fn number(tok: &[u8], line: u64, what: &str) -> Result<f64> {
    parse_f64(tok)
        .ok_or_else(|| line_error(line, format!("{what} '{}' is not a number", show(tok))))
}

/// Reads `x y z` from the next three tokens; `what` names the record in errors.
pub(crate) fn point<'a>(
    toks: &mut impl Iterator<Item = &'a [u8]>,
    line: u64,
    what: &str,
) -> Result<Vec3> {
    let mut xyz = [0.0; 3];
    for (i, c) in xyz.iter_mut().enumerate() {
        let tok = toks
            .next()
            .ok_or_else(|| line_error(line, format!("{what} has only {i} of 3 coordinates")))?;
        *c = number(tok, line, "coordinate")?;
    }
    Ok(xyz.into())
}

/// `n` and the noun in the right number: `1 vertex`, `2 vertices`.
pub(crate) fn count_of(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Splits a polygon, given one corner at a time, into the fan (a,b,c), (a,c,d), ...; holds
/// no buffer, so polygons of any size cost no allocation.
#[derive(Default)]
pub(crate) struct Fan {
    first: u32,
    prev: u32,
    corners: usize,
}

impl Fan {
    /// Adds the next corner, pushing the triangle it completes.
    pub(crate) fn push(&mut self, v: u32, faces: &mut Vec<[u32; 3]>) {
        match self.corners {
            0 => self.first = v,
            1 => {}
            _ => faces.push([self.first, self.prev, v]),
        }
        self.prev = v;
        self.corners += 1;
    }

    /// Number of corners added so far.
    pub(crate) fn corners(&self) -> usize {
        self.corners
    }
}

/// Helpers for the format tests.
#[cfg(test)]
pub(crate) mod testing {
    use std::path::PathBuf;

    use proptest::prelude::*;

    use crate::error::{Error, Result};
    use crate::io::Parsed;
    use crate::math::Vec3;
    use crate::mesh::TriMesh;

    /// Texts glued together from `alphabet`: fuzz input that reaches deep into a parser.
    pub(crate) fn token_soup(alphabet: &'static [&'static str]) -> impl Strategy<Value = String> {
        prop::collection::vec(prop::sample::select(alphabet), 0..80).prop_map(|t| t.concat())
    }

    /// The message of the parse error `result` must be.
    pub(crate) fn parse_error_text(result: Result<Parsed>) -> String {
        match result {
            Err(e @ Error::Parse(_)) => e.to_string(),
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    /// A parser's result is a parse error or data whose faces index existing vertices.
    pub(crate) fn assert_sane(result: Result<Parsed>) {
        match result {
            Ok(p) => {
                let n = p.positions.len();
                assert!(p.faces.iter().flatten().all(|&i| (i as usize) < n), "{p:?}");
            }
            Err(e) => assert!(matches!(e, Error::Parse(_)), "{e:?}"),
        }
    }

    /// Files ending in `.ext` in `shared/data/<dir>` beside the workspace, sorted; `None`
    /// (with a note on stderr) when that directory is absent, so such tests skip.
    pub(crate) fn shared_files(dir: &str, ext: &str) -> Option<Vec<PathBuf>> {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            eprintln!("skipped: {} not found", root.join(dir).display());
            return None;
        };
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == ext))
            .collect();
        files.sort();
        Some(files)
    }

    /// A tetrahedron with coordinates awkward for text (1/3, 1e-7, 2.5e10, -0.0, ...) whose
    /// vertex order is the order of first use by the faces (as welding readers produce it).
    pub(crate) fn tetrahedron() -> TriMesh {
        let positions = vec![
            Vec3::new(0.1, -0.0, 1e-7),
            Vec3::new(1.0 / 3.0, 0.0, 0.0),
            Vec3::new(0.0, 2.5e10, -0.2),
            Vec3::new(-1.0, 1.0, 1.0 / 7.0),
        ];
        TriMesh::new(positions, vec![[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]]).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_handle_all_line_ends() {
        let v: Vec<_> = Lines::new(b"a\nb\r\nc\rd", 1).collect();
        assert_eq!(v, vec![(1, &b"a"[..]), (2, b"b"), (3, b"c"), (4, b"d")]);
    }

    #[test]
    fn floats_include_msvc_specials() {
        assert_eq!(parse_f64(b"1.5"), Some(1.5));
        assert!(parse_f64(b"nan").unwrap().is_nan());
        assert!(parse_f64(b"-nan").unwrap().is_nan());
        assert_eq!(parse_f64(b"-inf"), Some(f64::NEG_INFINITY));
        assert!(parse_f64(b"1.#IND").unwrap().is_nan());
        assert_eq!(parse_f64(b"-1.#INF"), Some(f64::NEG_INFINITY));
        assert_eq!(parse_f64(b"1.2.3"), None);
        assert_eq!(parse_f64(b"abc"), None);
    }

    #[test]
    fn comments_spare_msvc_specials() {
        assert_eq!(strip_comment(b"v 1 2 3 # note"), b"v 1 2 3 ");
        assert_eq!(strip_comment(b"#all"), b"");
        assert_eq!(strip_comment(b"v 1.#IND 2#x"), b"v 1.#IND 2");
    }

    #[test]
    fn content_lines_skip_blanks_and_comments() {
        let mut lines = Lines::new(b"# c\n\n  \nOFF # k\n3", 1);
        assert_eq!(lines.next_content(), Some((4, &b"OFF "[..])));
        assert_eq!(lines.next_content(), Some((5, &b"3"[..])));
        assert_eq!(lines.next_content(), None);
        assert_eq!(lines.line(), 5);
    }

    #[test]
    fn fan_splits_polygons() {
        let mut faces = Vec::new();
        let mut fan = Fan::default();
        for v in [4, 5, 6, 7, 8] {
            fan.push(v, &mut faces);
        }
        assert_eq!(fan.corners(), 5);
        assert_eq!(faces, vec![[4, 5, 6], [4, 6, 7], [4, 7, 8]]);
    }

    #[test]
    fn counts_use_the_right_number() {
        assert_eq!(count_of(1, "vertex", "vertices"), "1 vertex");
        assert_eq!(count_of(0, "vertex", "vertices"), "0 vertices");
    }
}
