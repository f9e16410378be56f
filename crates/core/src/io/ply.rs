//! Stanford PLY: ascii, binary little endian and binary big endian.
//!
//! Reads every scalar type (`char`..`double` and the `int8`..`float64` spellings), face lists
//! with any count and index types, polygons (fan-triangulated), the `tristrips` element
//! (`-1` restarts a strip; odd triangles are flipped so the strip keeps one orientation), and
//! skips elements it does not know. Vertex properties other than `x y z` are kept: `red green
//! blue` as colours, every other scalar as a [`ScalarProperty`](crate::io::ScalarProperty).
//! Writes `double` coordinates and scalars, `uchar` colours and `uchar`/`int` face lists,
//! which MeshLab and ParaView both read.

use std::io::Write;

use crate::error::{Location, ParseError, Result};
use crate::io::text::{self, Fan, Lines};
use crate::io::{Encoding, Parsed, ScalarProperty, VertexAttributes};
use crate::math::Vec3;
use crate::mesh::TriMesh;

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &[u8]) -> Option<Scalar> {
        Some(match name {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }
}

#[derive(Clone, Debug)]
enum PropertyKind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: PropertyKind,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    properties: Vec<Property>,
}

impl Element {
    /// Record size in bytes when every property is a scalar.
    fn fixed_size(&self) -> Option<usize> {
        self.properties
            .iter()
            .map(|p| match p.kind {
                PropertyKind::Scalar(s) => Some(s.size()),
                PropertyKind::List { .. } => None,
            })
            .sum()
    }

    /// The smallest possible record, to bound allocations by the data actually present.
    fn min_size(&self) -> usize {
        self.properties
            .iter()
            .map(|p| match p.kind {
                PropertyKind::Scalar(s) => s.size(),
                PropertyKind::List { count, .. } => count.size(),
            })
            .sum::<usize>()
            .max(1)
    }

    fn property(&self, name: &str) -> Option<usize> {
        self.properties.iter().position(|p| p.name == name)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum DataFormat {
    Ascii,
    BinaryLittle,
    BinaryBig,
}

struct Header {
    format: DataFormat,
    elements: Vec<Element>,
    /// Byte offset where the element data starts.
    data_start: usize,
    /// Line number of the first data line (ascii).
    data_line: u64,
}

fn header_error(line: u64, message: impl Into<String>) -> crate::Error {
    ParseError::at(Location::Line(line), message).into()
}

fn parse_header(bytes: &[u8]) -> Result<Header> {
    if !bytes.starts_with(b"ply") {
        return Err(ParseError::whole("not a PLY file: it does not start with 'ply'").into());
    }
    let mut lines = Lines::new(bytes, 1);
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    lines.next();
    for (n, line) in lines.by_ref() {
        let mut tok = text::tokens(line);
        let Some(keyword) = tok.next() else { continue };
        match keyword {
            b"format" => {
                format = Some(match (tok.next(), tok.next()) {
                    (Some(b"ascii"), Some(b"1.0")) => DataFormat::Ascii,
                    (Some(b"binary_little_endian"), Some(b"1.0")) => DataFormat::BinaryLittle,
                    (Some(b"binary_big_endian"), Some(b"1.0")) => DataFormat::BinaryBig,
                    _ => {
                        return Err(header_error(
                            n,
                            format!("unsupported format line '{}'", text::show(line)),
                        ))
                    }
                });
            }
            b"comment" | b"obj_info" => {}
            b"element" => {
                let (Some(name), Some(count)) = (tok.next(), tok.next()) else {
                    return Err(header_error(n, "'element' needs a name and a count"));
                };
                let count = text::parse_int::<u64>(count).ok_or_else(|| {
                    header_error(
                        n,
                        format!("element count '{}' is not a number", text::show(count)),
                    )
                })?;
                let name = String::from_utf8_lossy(name).into_owned();
                elements.push(Element {
                    name,
                    count,
                    properties: Vec::new(),
                });
            }
            b"property" => {
                let element = elements
                    .last_mut()
                    .ok_or_else(|| header_error(n, "'property' before any 'element'"))?;
                element.properties.push(parse_property(n, &mut tok)?);
            }
            b"end_header" => {
                let format = format.ok_or_else(|| header_error(n, "no 'format' line"))?;
                return Ok(Header {
                    format,
                    elements,
                    data_start: lines.offset(),
                    data_line: n + 1,
                });
            }
            _ => {
                return Err(header_error(
                    n,
                    format!("unexpected header line '{}'", text::show(line)),
                ))
            }
        }
    }
    Err(ParseError::at(
        Location::Line(lines.line()),
        "the header ends without 'end_header'",
    )
    .into())
}

fn parse_property<'a>(n: u64, tok: &mut impl Iterator<Item = &'a [u8]>) -> Result<Property> {
    let scalar = |t: Option<&[u8]>| {
        let t = t.ok_or_else(|| header_error(n, "'property' needs a type and a name"))?;
        Scalar::parse(t)
            .ok_or_else(|| header_error(n, format!("unknown property type '{}'", text::show(t))))
    };
    let first = tok.next();
    let kind = if first == Some(b"list") {
        let count = scalar(tok.next())?;
        let item = scalar(tok.next())?;
        if !count.is_integer() {
            return Err(header_error(
                n,
                "a list's count type must be an integer type",
            ));
        }
        PropertyKind::List { count, item }
    } else {
        PropertyKind::Scalar(scalar(first)?)
    };
    let name = tok
        .next()
        .ok_or_else(|| header_error(n, "'property' needs a name"))?;
    Ok(Property {
        name: String::from_utf8_lossy(name).into_owned(),
        kind,
    })
}

/// A source of property values: binary bytes or ascii tokens.
trait Values {
    /// Next value of type `ty`; `what` describes the record for error messages.
    fn value(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64>;
    /// Skips `n` values of type `ty`.
    fn skip(&mut self, ty: Scalar, n: u64, what: &dyn Fn() -> String) -> Result<()>;
    /// Upper bound on the number of records that the remaining data can hold.
    fn max_records(&self, element: &Element) -> usize;

    /// Skips all records of an element this reader does not use.
    fn skip_records(&mut self, element: &Element) -> Result<()> {
        skip_each_record(self, element)
    }
}

/// Skips an element's records one value at a time.
fn skip_each_record(src: &mut (impl Values + ?Sized), element: &Element) -> Result<()> {
    for i in 0..element.count {
        let what = || record_name(element, i);
        for prop in &element.properties {
            match prop.kind {
                PropertyKind::Scalar(ty) => src.skip(ty, 1, &what)?,
                PropertyKind::List { count, item } => {
                    let n = list_len(src, count, &what)?;
                    src.skip(item, n, &what)?;
                }
            }
        }
    }
    Ok(())
}

struct Binary<'a> {
    bytes: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl Binary<'_> {
    fn take(&mut self, n: usize, what: &dyn Fn() -> String) -> Result<&[u8]> {
        if self.bytes.len() - self.pos < n {
            return Err(ParseError::at(
                Location::Byte {
                    offset: self.bytes.len() as u64,
                    element: Some(what()),
                },
                "the file ends in the middle of the data (truncated file?)",
            )
            .into());
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
}

macro_rules! decode {
    ($t:ty, $bytes:expr, $big:expr) => {{
        let a = $bytes.try_into().unwrap();
        (if $big {
            <$t>::from_be_bytes(a)
        } else {
            <$t>::from_le_bytes(a)
        }) as f64
    }};
}

impl Values for Binary<'_> {
    fn value(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64> {
        let big = self.big_endian;
        let b = self.take(ty.size(), what)?;
        Ok(match ty {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => decode!(i16, b, big),
            Scalar::U16 => decode!(u16, b, big),
            Scalar::I32 => decode!(i32, b, big),
            Scalar::U32 => decode!(u32, b, big),
            Scalar::F32 => decode!(f32, b, big),
            Scalar::F64 => decode!(f64, b, big),
        })
    }

    fn skip(&mut self, ty: Scalar, n: u64, what: &dyn Fn() -> String) -> Result<()> {
        let len = usize::try_from(n.saturating_mul(ty.size() as u64)).unwrap_or(usize::MAX);
        self.take(len, what).map(|_| ())
    }

    fn max_records(&self, element: &Element) -> usize {
        (self.bytes.len() - self.pos) / element.min_size()
    }

    fn skip_records(&mut self, element: &Element) -> Result<()> {
        let what = || format!("{} data", element.name);
        match element.fixed_size() {
            Some(size) => self.skip(Scalar::U8, element.count.saturating_mul(size as u64), &what),
            None => skip_each_record(self, element),
        }
    }
}

struct Ascii<'a> {
    lines: Lines<'a>,
    line: &'a [u8],
    pos: usize,
    remaining_bytes: usize,
}

impl<'a> Ascii<'a> {
    fn next_token(&mut self, what: &dyn Fn() -> String) -> Result<&'a [u8]> {
        loop {
            let rest = &self.line[self.pos..];
            if let Some(start) = rest.iter().position(|b| !b.is_ascii_whitespace()) {
                let len = rest[start..]
                    .iter()
                    .position(|b| b.is_ascii_whitespace())
                    .unwrap_or(rest.len() - start);
                self.pos += start + len;
                return Ok(&rest[start..start + len]);
            }
            let Some((_, line)) = self.lines.next() else {
                return Err(ParseError::at(
                    Location::Line(self.lines.line()),
                    format!(
                        "the file ends in the middle of {} (truncated file?)",
                        what()
                    ),
                )
                .into());
            };
            self.remaining_bytes = self.remaining_bytes.saturating_sub(line.len() + 1);
            self.line = line;
            self.pos = 0;
        }
    }
}

impl Values for Ascii<'_> {
    fn value(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64> {
        let t = self.next_token(what)?;
        let x = if ty.is_integer() {
            text::parse_int::<i64>(t).map(|i| i as f64)
        } else {
            text::parse_f64(t)
        };
        x.ok_or_else(|| {
            ParseError::at(
                Location::Line(self.lines.line()),
                format!(
                    "{}: '{}' is not a valid {:?} value",
                    what(),
                    text::show(t),
                    ty
                ),
            )
            .into()
        })
    }

    fn skip(&mut self, ty: Scalar, n: u64, what: &dyn Fn() -> String) -> Result<()> {
        for _ in 0..n {
            self.value(ty, what)?;
        }
        Ok(())
    }

    fn max_records(&self, element: &Element) -> usize {
        // Every value takes at least two bytes ("0 ").
        self.remaining_bytes / (2 * element.properties.len().max(1))
    }
}

/// Reads a list's length, rejecting negative or absurd counts.
fn list_len(
    src: &mut (impl Values + ?Sized),
    count: Scalar,
    what: &dyn Fn() -> String,
) -> Result<u64> {
    let n = src.value(count, what)?;
    if n < 0.0 {
        return Err(ParseError::whole(format!("{}: negative list length {n}", what())).into());
    }
    Ok(n as u64)
}

/// Reads an index-list value as a vertex index (`-1` allowed only where `allow_restart`).
fn index_value(x: f64, what: &dyn Fn() -> String) -> Result<i64> {
    if x.fract() != 0.0 || !x.is_finite() {
        return Err(ParseError::whole(format!("{}: index {x} is not an integer", what())).into());
    }
    Ok(x as i64)
}

fn parse_body(header: &Header, src: &mut impl Values) -> Result<Parsed> {
    let mut parsed = Parsed::default();
    let mut strip: Vec<u32> = Vec::new();
    for element in &header.elements {
        let reserve = (element.count.min(src.max_records(element) as u64)) as usize;
        match element.name.as_str() {
            "vertex" => read_vertices(element, src, reserve, &mut parsed)?,
            "face" | "tristrips" => {
                let strips = element.name == "tristrips";
                read_faces(element, src, reserve, strips, &mut strip, &mut parsed)?;
            }
            _ => skip_element(element, src)?,
        }
    }
    Ok(parsed)
}

fn record_name(element: &Element, i: u64) -> String {
    format!("{} {} of {}", element.name, i, element.count)
}

fn read_vertices(
    element: &Element,
    src: &mut impl Values,
    reserve: usize,
    parsed: &mut Parsed,
) -> Result<()> {
    let xyz = ["x", "y", "z"].map(|c| element.property(c));
    let [Some(x), Some(y), Some(z)] = xyz else {
        return Err(ParseError::at(
            Location::Header,
            "the vertex element needs the properties x, y and z",
        )
        .into());
    };
    let rgb = ["red", "green", "blue"].map(|c| element.property(c));
    let colored = rgb.iter().all(Option::is_some);
    // Every other scalar property becomes a named per-vertex field.
    let extra: Vec<usize> = (0..element.properties.len())
        .filter(|&p| {
            matches!(element.properties[p].kind, PropertyKind::Scalar(_))
                && ![Some(x), Some(y), Some(z)].contains(&Some(p))
                && !(colored && rgb.contains(&Some(p)))
        })
        .collect();
    let mut scalars: Vec<ScalarProperty> = extra
        .iter()
        .map(|&p| ScalarProperty {
            name: element.properties[p].name.clone(),
            values: Vec::with_capacity(reserve),
        })
        .collect();
    let mut colors = colored.then(|| Vec::with_capacity(reserve));
    parsed.positions.reserve(reserve);
    let mut values = vec![0.0; element.properties.len()];
    for i in 0..element.count {
        let what = || record_name(element, i);
        for (p, prop) in element.properties.iter().enumerate() {
            match prop.kind {
                PropertyKind::Scalar(ty) => values[p] = src.value(ty, &what)?,
                PropertyKind::List { count, item } => {
                    let n = list_len(src, count, &what)?;
                    src.skip(item, n, &what)?;
                }
            }
        }
        parsed
            .positions
            .push(Vec3::new(values[x], values[y], values[z]));
        for (s, &p) in scalars.iter_mut().zip(&extra) {
            s.values.push(values[p]);
        }
        if let Some(c) = colors.as_mut() {
            c.push(rgb.map(|p| {
                let p = p.unwrap();
                color_byte(values[p], &element.properties[p].kind)
            }));
        }
    }
    parsed.attributes = VertexAttributes { scalars, colors };
    Ok(())
}

/// A colour channel as a byte: integer types are taken as 0..255, floats as 0..1.
fn color_byte(v: f64, kind: &PropertyKind) -> u8 {
    let scaled = match kind {
        PropertyKind::Scalar(ty) if !ty.is_integer() => v * 255.0,
        _ => v,
    };
    scaled.round().clamp(0.0, 255.0) as u8
}

fn read_faces(
    element: &Element,
    src: &mut impl Values,
    reserve: usize,
    strips: bool,
    strip: &mut Vec<u32>,
    parsed: &mut Parsed,
) -> Result<()> {
    let list = ["vertex_indices", "vertex_index"]
        .iter()
        .find_map(|n| element.property(n))
        .or_else(|| {
            element
                .properties
                .iter()
                .position(|p| matches!(p.kind, PropertyKind::List { .. }))
        })
        .ok_or_else(|| {
            ParseError::at(
                Location::Header,
                format!("the {} element has no vertex_indices list", element.name),
            )
        })?;
    let vertex_count = parsed.positions.len() as i64;
    let have_vertices = vertex_count > 0;
    parsed.faces.reserve(if strips { 0 } else { reserve });
    for i in 0..element.count {
        let what = || record_name(element, i);
        for (p, prop) in element.properties.iter().enumerate() {
            match prop.kind {
                PropertyKind::Scalar(ty) => {
                    src.value(ty, &what)?;
                }
                PropertyKind::List { count, item } if p == list => {
                    let n = list_len(src, count, &what)?;
                    strip.clear();
                    let mut fan = Fan::default();
                    for _ in 0..n {
                        let idx = index_value(src.value(item, &what)?, &what)?;
                        let restart = strips && idx == -1;
                        if !restart && (idx < 0 || (have_vertices && idx >= vertex_count)) {
                            return Err(ParseError::whole(format!(
                                "{}: vertex index {idx} is out of range (the file has {} \
                                 vertices)",
                                what(),
                                vertex_count
                            ))
                            .into());
                        }
                        if strips {
                            strip.push(if restart { u32::MAX } else { idx as u32 });
                        } else {
                            fan.push(idx as u32, &mut parsed.faces);
                        }
                    }
                    if strips {
                        decode_strips(strip, &mut parsed.faces);
                    } else if fan.corners() < 3 {
                        return Err(ParseError::whole(format!(
                            "{}: a face needs at least 3 vertices, this one has {}",
                            what(),
                            fan.corners()
                        ))
                        .into());
                    }
                }
                PropertyKind::List { count, item } => {
                    let n = list_len(src, count, &what)?;
                    src.skip(item, n, &what)?;
                }
            }
        }
    }
    Ok(())
}

/// Decodes triangle strips separated by `u32::MAX` (the file's `-1`). Triangle `k` of a strip
/// is `(s_k, s_k+1, s_k+2)` with the first two swapped for odd `k`; triangles that repeat a
/// vertex only join strips and are dropped.
fn decode_strips(strip: &[u32], faces: &mut Vec<[u32; 3]>) {
    for run in strip.split(|&i| i == u32::MAX) {
        for (k, w) in run.windows(3).enumerate() {
            let t = if k % 2 == 0 {
                [w[0], w[1], w[2]]
            } else {
                [w[1], w[0], w[2]]
            };
            if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                faces.push(t);
            }
        }
    }
}

fn skip_element(element: &Element, src: &mut impl Values) -> Result<()> {
    src.skip_records(element)
}

/// Parses a PLY file held in memory.
pub(crate) fn parse(bytes: &[u8]) -> Result<Parsed> {
    let header = parse_header(bytes)?;
    let data = &bytes[header.data_start..];
    match header.format {
        DataFormat::Ascii => {
            let mut src = Ascii {
                lines: Lines::new(data, header.data_line),
                line: &[],
                pos: 0,
                remaining_bytes: data.len(),
            };
            parse_body(&header, &mut src)
        }
        DataFormat::BinaryLittle | DataFormat::BinaryBig => {
            let mut src = Binary {
                bytes,
                pos: header.data_start,
                big_endian: header.format == DataFormat::BinaryBig,
            };
            parse_body(&header, &mut src)
        }
    }
}

/// Writes a mesh as PLY with its per-vertex attributes.
pub(crate) fn write(
    out: &mut impl Write,
    mesh: &TriMesh,
    attributes: &VertexAttributes,
    encoding: Encoding,
) -> std::io::Result<()> {
    let format = match encoding {
        Encoding::Ascii => "ascii",
        Encoding::Binary => "binary_little_endian",
    };
    writeln!(
        out,
        "ply\nformat {format} 1.0\ncomment written by trimetric"
    )?;
    writeln!(out, "element vertex {}", mesh.vertex_count())?;
    writeln!(
        out,
        "property double x\nproperty double y\nproperty double z"
    )?;
    for s in &attributes.scalars {
        writeln!(out, "property double {}", s.name)?;
    }
    if attributes.colors.is_some() {
        writeln!(
            out,
            "property uchar red\nproperty uchar green\nproperty uchar blue"
        )?;
    }
    writeln!(out, "element face {}", mesh.face_count())?;
    writeln!(out, "property list uchar int vertex_indices\nend_header")?;
    for (v, p) in mesh.positions().iter().enumerate() {
        let scalars = attributes.scalars.iter().map(|s| s.values[v]);
        let color = attributes.colors.as_ref().map(|c| c[v]);
        match encoding {
            Encoding::Ascii => {
                write!(out, "{} {} {}", p.x, p.y, p.z)?;
                for x in scalars {
                    write!(out, " {x}")?;
                }
                if let Some([r, g, b]) = color {
                    write!(out, " {r} {g} {b}")?;
                }
                writeln!(out)?;
            }
            Encoding::Binary => {
                for x in [p.x, p.y, p.z].into_iter().chain(scalars) {
                    out.write_all(&x.to_le_bytes())?;
                }
                if let Some(c) = color {
                    out.write_all(&c)?;
                }
            }
        }
    }
    for &[a, b, c] in mesh.faces() {
        match encoding {
            Encoding::Ascii => writeln!(out, "3 {a} {b} {c}")?,
            Encoding::Binary => {
                out.write_all(&[3])?;
                for i in [a, b, c] {
                    out.write_all(&(i as i32).to_le_bytes())?;
                }
            }
        }
    }
    Ok(())
}
