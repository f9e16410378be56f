//! Line and token helpers shared by the text formats (OBJ, OFF, ascii PLY, ascii STL).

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

/// The line without a trailing `#` comment.
pub(crate) fn strip_comment(line: &[u8]) -> &[u8] {
    match line.iter().position(|&b| b == b'#') {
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
}
