//! Stanford PLY: ascii, binary little endian and binary big endian.
//!
//! Reads every scalar type (`char`..`double` and the `int8`..`float64` spellings), face lists
//! with any count and index types, polygons (fan-triangulated), the `tristrips` element
//! (`-1` restarts a strip; odd triangles are flipped so the strip keeps one orientation), and
//! skips elements it does not know. Vertex properties other than `x y z` are kept: `red green
//! blue` as colours, every other scalar as a [`ScalarProperty`](crate::io::ScalarProperty).
//! Writes `double` coordinates and scalars, `uchar` colours and `uchar`/`int` face lists,
//! which MeshLab and ParaView both read.
//!
//! Binary files take a fast path where they can: all-scalar vertex records are decoded at
//! fixed offsets, and face records with one integer list straight from the bytes. Everything
//! else, and every face record that is truncated or invalid, goes value by value through
//! `Values`, which alone reports errors, so both paths give the same results and messages.

use std::io::Write;

use rayon::prelude::*;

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

impl PropertyKind {
    fn is_float(&self) -> bool {
        matches!(self, PropertyKind::Scalar(ty) if !ty.is_integer())
    }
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
        scalars_size(&self.properties)
    }

    /// Offset inside a record and type of each property, when every property is a scalar.
    fn fields(&self) -> Option<Vec<(usize, Scalar)>> {
        let mut offset = 0;
        self.properties
            .iter()
            .map(|p| match p.kind {
                PropertyKind::Scalar(ty) => {
                    offset += ty.size();
                    Some((offset - ty.size(), ty))
                }
                PropertyKind::List { .. } => None,
            })
            .collect()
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

/// Total size of `properties` when they are all scalars.
fn scalars_size(properties: &[Property]) -> Option<usize> {
    properties
        .iter()
        .map(|p| match p.kind {
            PropertyKind::Scalar(s) => Some(s.size()),
            PropertyKind::List { .. } => None,
        })
        .sum()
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

    /// Fast path: all of `element`'s records as raw bytes, when they have a fixed size and
    /// the source is binary; `None` leaves them to [`Values::value`].
    fn fixed_records(&mut self, _element: &Element) -> Result<Option<Records<'_>>> {
        Ok(None)
    }

    /// Fast path: reads `element`'s face records while they are whole and valid, returning
    /// how many it read; the generic path reads the rest (and reports any error).
    fn fast_faces(&mut self, _element: &Element, _list: usize, _faces: &mut FaceBuilder) -> u64 {
        0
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

/// A number of type `$t` from the first bytes of `$b`, in the file's byte order.
macro_rules! number {
    ($t:ty, $b:expr, $big_endian:expr) => {{
        let a = *$b.first_chunk().unwrap();
        if $big_endian {
            <$t>::from_be_bytes(a)
        } else {
            <$t>::from_le_bytes(a)
        }
    }};
}

/// Decodes a binary value of type `ty` from the start of `b` (which must be long enough).
#[inline(always)]
fn decode(ty: Scalar, b: &[u8], big_endian: bool) -> f64 {
    match decode_int(ty, b, big_endian) {
        Some(i) => i as f64,
        None if ty == Scalar::F32 => number!(f32, b, big_endian) as f64,
        None => number!(f64, b, big_endian),
    }
}

/// Decodes a binary integer of type `ty` from the start of `b`; `None` for float types.
#[inline(always)]
fn decode_int(ty: Scalar, b: &[u8], big_endian: bool) -> Option<i64> {
    Some(match ty {
        Scalar::I8 => i8::read(b, big_endian),
        Scalar::U8 => u8::read(b, big_endian),
        Scalar::I16 => i16::read(b, big_endian),
        Scalar::U16 => u16::read(b, big_endian),
        Scalar::I32 => i32::read(b, big_endian),
        Scalar::U32 => u32::read(b, big_endian),
        Scalar::F32 | Scalar::F64 => return None,
    })
}

/// A PLY integer type as a Rust type, so that the fast face loop decodes indices without a
/// type match per value.
trait Int {
    const SIZE: usize;
    /// The value at the start of `b`.
    fn read(b: &[u8], big_endian: bool) -> i64;
}

macro_rules! int {
    ($($t:ty),*) => {$(
        impl Int for $t {
            const SIZE: usize = std::mem::size_of::<$t>();
            #[inline(always)]
            fn read(b: &[u8], big_endian: bool) -> i64 {
                number!($t, b, big_endian) as i64
            }
        }
    )*};
}
int!(i8, u8, i16, u16, i32, u32);

/// The error for binary data that ends (at `offset`, the file's end) inside `what`.
fn truncated(offset: usize, what: String) -> crate::Error {
    ParseError::at(
        Location::Byte {
            offset: offset as u64,
            element: Some(what),
        },
        "the file ends in the middle of the data (truncated file?)",
    )
    .into()
}

struct Binary<'a> {
    bytes: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl<'a> Binary<'a> {
    /// The data of a binary file: `bytes` is the whole file, `header` its parsed header.
    fn new(bytes: &'a [u8], header: &Header) -> Self {
        Binary {
            bytes,
            pos: header.data_start,
            big_endian: header.format == DataFormat::BinaryBig,
        }
    }

    fn take(&mut self, n: usize, what: &dyn Fn() -> String) -> Result<&'a [u8]> {
        if self.bytes.len() - self.pos < n {
            return Err(truncated(self.bytes.len(), what()));
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    /// Reads face records by the fast path, with indices of type `I`, while they are whole
    /// and valid; returns how many it read.
    fn fast_faces_of<I: Int>(
        &mut self,
        layout: &FaceLayout,
        count: u64,
        faces: &mut FaceBuilder,
    ) -> u64 {
        for i in 0..count {
            let mark = faces.faces.len();
            let Some(size) = self.fast_face::<I>(layout, faces) else {
                faces.faces.truncate(mark);
                return i;
            };
            self.pos += size;
        }
        count
    }

    /// Reads one face record by the fast path, returning its size in bytes; `None` where
    /// it is truncated or invalid (some of its triangles may have been pushed).
    #[inline(always)]
    fn fast_face<I: Int>(&self, layout: &FaceLayout, faces: &mut FaceBuilder) -> Option<usize> {
        let rest = &self.bytes[self.pos..];
        let start = layout.before + layout.count.size();
        let count = decode_int(
            layout.count,
            rest.get(layout.before..start)?,
            self.big_endian,
        )?;
        let n = usize::try_from(count).ok()?;
        let end = n.checked_mul(I::SIZE)?.checked_add(start)?;
        let items = rest.get(start..end)?;
        if rest.len() - end < layout.after {
            return None;
        }
        let index = |k: usize| I::read(&items[k * I::SIZE..], self.big_endian);
        let valid = if n == 3 && !faces.strips {
            faces.triangle([index(0), index(1), index(2)])
        } else {
            faces.begin();
            (0..n).all(|k| faces.corner(index(k))) && faces.finish()
        };
        valid.then_some(end + layout.after)
    }
}

impl Values for Binary<'_> {
    fn value(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64> {
        Ok(decode(ty, self.take(ty.size(), what)?, self.big_endian))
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

    /// Checks the length once: a truncated file fails at the first record that does not fit
    /// whole, as the generic path would.
    fn fixed_records(&mut self, element: &Element) -> Result<Option<Records<'_>>> {
        let (Some(size), Some(fields)) = (element.fixed_size(), element.fields()) else {
            return Ok(None);
        };
        let remaining = self.bytes.len() - self.pos;
        let whole = remaining.checked_div(size).unwrap_or(usize::MAX) as u64;
        if whole < element.count {
            return Err(truncated(self.bytes.len(), record_name(element, whole)));
        }
        let len = element.count as usize * size;
        let bytes = &self.bytes[self.pos..self.pos + len];
        self.pos += len;
        Ok(Some(Records {
            bytes,
            size,
            fields,
            big_endian: self.big_endian,
        }))
    }

    fn fast_faces(&mut self, element: &Element, list: usize, faces: &mut FaceBuilder) -> u64 {
        let Some(layout) = FaceLayout::of(element, list) else {
            return 0;
        };
        let count = element.count;
        match layout.item {
            Scalar::I8 => self.fast_faces_of::<i8>(&layout, count, faces),
            Scalar::U8 => self.fast_faces_of::<u8>(&layout, count, faces),
            Scalar::I16 => self.fast_faces_of::<i16>(&layout, count, faces),
            Scalar::U16 => self.fast_faces_of::<u16>(&layout, count, faces),
            Scalar::I32 => self.fast_faces_of::<i32>(&layout, count, faces),
            Scalar::U32 => self.fast_faces_of::<u32>(&layout, count, faces),
            Scalar::F32 | Scalar::F64 => 0,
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

/// An element's fixed-size binary records, decoded at fixed offsets by the fast path.
struct Records<'a> {
    bytes: &'a [u8],
    size: usize,
    /// Offset inside a record and type of each property.
    fields: Vec<(usize, Scalar)>,
    big_endian: bool,
}

impl Records<'_> {
    /// Property `p` of `record`.
    #[inline(always)]
    fn value(&self, record: &[u8], p: usize) -> f64 {
        let (offset, ty) = self.fields[p];
        decode(ty, &record[offset..], self.big_endian)
    }

    /// Appends `f` of every record to `out`, in parallel for large elements (this is the
    /// reader's hot loop; small ones stay on the calling thread).
    fn decode_into<T: Send>(&self, out: &mut Vec<T>, f: impl Fn(&[u8]) -> T + Sync + Send) {
        let records = self.bytes.par_chunks_exact(self.size);
        out.par_extend(records.with_min_len(1 << 14).map(f));
    }
}

/// Where a face record's vertex list sits, for the fast path: after `before` bytes of
/// scalars and followed by `after` bytes of them.
struct FaceLayout {
    before: usize,
    count: Scalar,
    item: Scalar,
    after: usize,
}

impl FaceLayout {
    /// The layout when property `list` is the element's only list.
    fn of(element: &Element, list: usize) -> Option<FaceLayout> {
        let (head, tail) = element.properties.split_at(list);
        let PropertyKind::List { count, item } = tail[0].kind else {
            return None;
        };
        Some(FaceLayout {
            before: scalars_size(head)?,
            count,
            item,
            after: scalars_size(&tail[1..])?,
        })
    }
}

/// Reads a list's length, rejecting negative counts.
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

/// Reads an index-list value as a vertex index.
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

/// Which vertex properties become positions, colours and scalar fields.
struct VertexFields {
    xyz: [usize; 3],
    /// `red green blue`, each with whether it is a float type (0..1, not 0..255).
    rgb: Option<[(usize, bool); 3]>,
    /// Every other scalar property.
    extra: Vec<usize>,
}

impl VertexFields {
    fn of(element: &Element) -> Result<VertexFields> {
        let [Some(x), Some(y), Some(z)] = ["x", "y", "z"].map(|c| element.property(c)) else {
            return Err(ParseError::at(
                Location::Header,
                "the vertex element needs the properties x, y and z",
            )
            .into());
        };
        let rgb = match ["red", "green", "blue"].map(|c| element.property(c)) {
            [Some(r), Some(g), Some(b)] => {
                Some([r, g, b].map(|p| (p, element.properties[p].kind.is_float())))
            }
            _ => None,
        };
        let extra = (0..element.properties.len())
            .filter(|&p| {
                matches!(element.properties[p].kind, PropertyKind::Scalar(_))
                    && ![x, y, z].contains(&p)
                    && !rgb.is_some_and(|c| c.iter().any(|&(q, _)| q == p))
            })
            .collect();
        Ok(VertexFields {
            xyz: [x, y, z],
            rgb,
            extra,
        })
    }

    /// Empty attributes with room for `reserve` vertices.
    fn attributes(&self, element: &Element, reserve: usize) -> VertexAttributes {
        let scalars = (self.extra.iter())
            .map(|&p| ScalarProperty {
                name: element.properties[p].name.clone(),
                values: Vec::with_capacity(reserve),
            })
            .collect();
        let colors = self.rgb.map(|_| Vec::with_capacity(reserve));
        VertexAttributes { scalars, colors }
    }

    /// Appends one vertex whose property `p` has the value `value(p)`.
    fn push(
        &self,
        value: impl Fn(usize) -> f64,
        positions: &mut Vec<Vec3>,
        attributes: &mut VertexAttributes,
    ) {
        positions.push(self.position(&value));
        for (s, &p) in attributes.scalars.iter_mut().zip(&self.extra) {
            s.values.push(value(p));
        }
        if let Some(c) = attributes.colors.as_mut() {
            c.push(self.color(&value));
        }
    }

    /// Appends all the vertices of `records` (the fast path), one column at a time.
    fn decode(
        &self,
        records: &Records,
        positions: &mut Vec<Vec3>,
        attributes: &mut VertexAttributes,
    ) {
        records.decode_into(positions, |r| self.position(|p| records.value(r, p)));
        for (s, &p) in attributes.scalars.iter_mut().zip(&self.extra) {
            records.decode_into(&mut s.values, |r| records.value(r, p));
        }
        if let Some(c) = attributes.colors.as_mut() {
            records.decode_into(c, |r| self.color(|p| records.value(r, p)));
        }
    }

    fn position(&self, value: impl Fn(usize) -> f64) -> Vec3 {
        let [x, y, z] = self.xyz;
        Vec3::new(value(x), value(y), value(z))
    }

    /// The colour from the `rgb` properties (present when this is called).
    fn color(&self, value: impl Fn(usize) -> f64) -> [u8; 3] {
        self.rgb
            .expect("only called for coloured vertices")
            .map(|(p, float)| color_byte(value(p), float))
    }
}

/// A colour channel as a byte: integer types are taken as 0..255, floats as 0..1.
fn color_byte(v: f64, float: bool) -> u8 {
    let scaled = if float { v * 255.0 } else { v };
    scaled.round().clamp(0.0, 255.0) as u8
}

fn read_vertices(
    element: &Element,
    src: &mut impl Values,
    reserve: usize,
    parsed: &mut Parsed,
) -> Result<()> {
    let fields = VertexFields::of(element)?;
    let mut attributes = fields.attributes(element, reserve);
    parsed.positions.reserve(reserve);
    if let Some(records) = src.fixed_records(element)? {
        fields.decode(&records, &mut parsed.positions, &mut attributes);
    } else {
        let mut values = vec![0.0; element.properties.len()];
        for i in 0..element.count {
            read_record(element, i, src, &mut values)?;
            fields.push(|p| values[p], &mut parsed.positions, &mut attributes);
        }
    }
    parsed.attributes = attributes;
    Ok(())
}

/// Reads record `i` by the generic path: scalars into `values`, lists skipped.
fn read_record(element: &Element, i: u64, src: &mut impl Values, values: &mut [f64]) -> Result<()> {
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
    Ok(())
}

/// Turns face records' vertex lists into triangles (fans for faces, strips for
/// `tristrips`); the generic and the fast path share it, so they accept the same records.
struct FaceBuilder<'a> {
    strips: bool,
    /// Vertices read before the faces; indices are range-checked only when there are some.
    vertex_count: i64,
    fan: Fan,
    strip: &'a mut Vec<u32>,
    faces: &'a mut Vec<[u32; 3]>,
}

impl FaceBuilder<'_> {
    /// Starts a record's list.
    fn begin(&mut self) {
        self.strip.clear();
        self.fan = Fan::default();
    }

    /// Whether `idx` may be a corner.
    fn is_vertex(&self, idx: i64) -> bool {
        idx >= 0 && (self.vertex_count == 0 || idx < self.vertex_count)
    }

    /// Adds a corner; `false` when `idx` is no vertex (a strip's `-1` restarts it).
    fn corner(&mut self, idx: i64) -> bool {
        let restart = self.strips && idx == -1;
        if !restart && !self.is_vertex(idx) {
            return false;
        }
        if self.strips {
            self.strip.push(if restart { u32::MAX } else { idx as u32 });
        } else {
            self.fan.push(idx as u32, self.faces);
        }
        true
    }

    /// Adds a 3-corner face at once, as `begin`, `corner` and `finish` would (the fast
    /// path's common case); `false` when a corner is no vertex.
    fn triangle(&mut self, [a, b, c]: [i64; 3]) -> bool {
        let valid = self.is_vertex(a) && self.is_vertex(b) && self.is_vertex(c);
        if valid {
            self.faces.push([a as u32, b as u32, c as u32]);
        }
        valid
    }

    /// Ends a record's list; `false` when a face (not a strip) has fewer than 3 corners.
    fn finish(&mut self) -> bool {
        if self.strips {
            decode_strips(self.strip, self.faces);
        }
        self.strips || self.fan.corners() >= 3
    }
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
    parsed.faces.reserve(if strips { 0 } else { reserve });
    let mut faces = FaceBuilder {
        strips,
        vertex_count: parsed.positions.len() as i64,
        fan: Fan::default(),
        strip,
        faces: &mut parsed.faces,
    };
    let fast = src.fast_faces(element, list, &mut faces);
    for i in fast..element.count {
        read_face(element, list, i, src, &mut faces)?;
    }
    Ok(())
}

/// Reads face record `i` by the generic path.
fn read_face(
    element: &Element,
    list: usize,
    i: u64,
    src: &mut impl Values,
    faces: &mut FaceBuilder,
) -> Result<()> {
    let what = || record_name(element, i);
    for (p, prop) in element.properties.iter().enumerate() {
        match prop.kind {
            PropertyKind::Scalar(ty) => {
                src.value(ty, &what)?;
            }
            PropertyKind::List { count, item } if p == list => {
                read_vertex_list(src, count, item, &what, faces)?;
            }
            PropertyKind::List { count, item } => {
                let n = list_len(src, count, &what)?;
                src.skip(item, n, &what)?;
            }
        }
    }
    Ok(())
}

/// Reads a face record's vertex list by the generic path.
fn read_vertex_list(
    src: &mut impl Values,
    count: Scalar,
    item: Scalar,
    what: &dyn Fn() -> String,
    faces: &mut FaceBuilder,
) -> Result<()> {
    let n = list_len(src, count, what)?;
    faces.begin();
    for _ in 0..n {
        let idx = index_value(src.value(item, what)?, what)?;
        if !faces.corner(idx) {
            return Err(ParseError::whole(format!(
                "{}: vertex index {idx} is out of range (the file has {} vertices)",
                what(),
                faces.vertex_count
            ))
            .into());
        }
    }
    if !faces.finish() {
        return Err(ParseError::whole(format!(
            "{}: a face needs at least 3 vertices, this one has {}",
            what(),
            faces.fan.corners()
        ))
        .into());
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
            parse_body(&header, &mut Binary::new(bytes, &header))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::text::testing::shared_files;

    /// A binary source with the fast paths turned off: the reference they must match.
    struct Generic<'a>(Binary<'a>);

    impl Values for Generic<'_> {
        fn value(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64> {
            self.0.value(ty, what)
        }

        fn skip(&mut self, ty: Scalar, n: u64, what: &dyn Fn() -> String) -> Result<()> {
            self.0.skip(ty, n, what)
        }

        fn max_records(&self, element: &Element) -> usize {
            self.0.max_records(element)
        }

        fn skip_records(&mut self, element: &Element) -> Result<()> {
            self.0.skip_records(element)
        }
    }

    /// [`parse`] with binary data read by the generic path only.
    fn parse_generic(bytes: &[u8]) -> Result<Parsed> {
        let header = parse_header(bytes)?;
        match header.format {
            DataFormat::Ascii => parse(bytes),
            _ => parse_body(&header, &mut Generic(Binary::new(bytes, &header))),
        }
    }

    /// Everything a parse gives, comparable: errors as text, floats as bits (NaN-safe).
    #[derive(PartialEq)]
    struct Outcome {
        positions: Vec<[u64; 3]>,
        faces: Vec<[u32; 3]>,
        scalars: Vec<(String, Vec<u64>)>,
        colors: Option<Vec<[u8; 3]>>,
    }

    fn outcome(result: Result<Parsed>) -> Result<Outcome, String> {
        let p = result.map_err(|e| e.to_string())?;
        Ok(Outcome {
            positions: p
                .positions
                .iter()
                .map(|v| v.to_array().map(f64::to_bits))
                .collect(),
            faces: p.faces,
            scalars: (p.attributes.scalars.into_iter())
                .map(|s| (s.name, s.values.iter().map(|x| x.to_bits()).collect()))
                .collect(),
            colors: p.attributes.colors,
        })
    }

    /// Parses `bytes` by both paths and checks they agree; returns the error text, if any.
    fn assert_paths_agree(bytes: &[u8], context: &str) -> Option<String> {
        let fast = outcome(parse(bytes));
        let generic = outcome(parse_generic(bytes));
        match (&fast, &generic) {
            (Err(a), Err(b)) => assert_eq!(a, b, "{context}"),
            _ => assert!(
                fast == generic,
                "{context}: {:?} vs {:?}",
                fast.err(),
                generic.err()
            ),
        }
        fast.err()
    }

    /// Appends `v` as a binary value of type `ty`.
    fn put(out: &mut Vec<u8>, ty: Scalar, v: f64, big: bool) {
        macro_rules! bytes {
            ($t:ty) => {{
                let v = v as $t;
                out.extend(if big {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                })
            }};
        }
        match ty {
            Scalar::I8 => bytes!(i8),
            Scalar::U8 => bytes!(u8),
            Scalar::I16 => bytes!(i16),
            Scalar::U16 => bytes!(u16),
            Scalar::I32 => bytes!(i32),
            Scalar::U32 => bytes!(u32),
            Scalar::F32 => bytes!(f32),
            Scalar::F64 => bytes!(f64),
        }
    }

    fn type_name(ty: Scalar) -> &'static str {
        match ty {
            Scalar::I8 => "char",
            Scalar::U8 => "uchar",
            Scalar::I16 => "short",
            Scalar::U16 => "ushort",
            Scalar::I32 => "int",
            Scalar::U32 => "uint",
            Scalar::F32 => "float",
            Scalar::F64 => "double",
        }
    }

    /// A small binary PLY in the shape of MeshLab's: 5 vertices with colour, alpha and
    /// extra scalars, then `lists` as the records of `element` (`face` or `tristrips`), each
    /// list (of `count`/`item` types) between an `int flags` and a `float quality`.
    fn sample(big: bool, element: &str, count: Scalar, item: Scalar, lists: &[&[i64]]) -> Vec<u8> {
        let format = if big { "big" } else { "little" };
        let mut out = format!(
            "ply\nformat binary_{format}_endian 1.0\nelement vertex 5\nproperty float x\n\
             property double y\nproperty float z\nproperty uchar red\nproperty uchar green\n\
             property uchar blue\nproperty uchar alpha\nproperty float quality\n\
             property short flags\nelement {element} {}\nproperty int flags\n\
             property list {} {} vertex_indices\nproperty float quality\nend_header\n",
            lists.len(),
            type_name(count),
            type_name(item),
        )
        .into_bytes();
        for v in 0..5 {
            let f = v as f64;
            put(&mut out, Scalar::F32, f * 0.5, big);
            put(&mut out, Scalar::F64, 1.0 / (f + 3.0), big);
            put(&mut out, Scalar::F32, -f, big);
            for c in [10.0 * f, 255.0 - f, 7.0, 255.0] {
                put(&mut out, Scalar::U8, c, big);
            }
            put(&mut out, Scalar::F32, f * f, big);
            put(&mut out, Scalar::I16, -3.0 * f, big);
        }
        for (r, list) in lists.iter().enumerate() {
            put(&mut out, Scalar::I32, r as f64, big);
            put(&mut out, count, list.len() as f64, big);
            for &i in *list {
                put(&mut out, item, i as f64, big);
            }
            put(&mut out, Scalar::F32, 0.25, big);
        }
        out
    }

    /// Samples covering both byte orders, triangles, a polygon, strips with restarts, and
    /// every integer index type.
    fn samples() -> Vec<Vec<u8>> {
        let faces: &[&[i64]] = &[&[0, 1, 2], &[0, 2, 3, 4], &[4, 3, 1]];
        let strips: &[&[i64]] = &[&[0, 1, 2, 3, -1, 4, 3, 2], &[1, 2, 3]];
        let (i32_, u8_, u16_) = (Scalar::I32, Scalar::U8, Scalar::U16);
        let mut all = vec![
            sample(false, "face", u8_, i32_, faces),
            sample(true, "face", u8_, i32_, faces),
            sample(false, "tristrips", Scalar::I32, i32_, strips),
            sample(true, "tristrips", u16_, Scalar::I16, strips),
        ];
        for item in [Scalar::I8, u8_, Scalar::I16, u16_, Scalar::U32, Scalar::F32] {
            all.push(sample(item == u16_, "face", Scalar::U16, item, faces));
        }
        all
    }

    #[test]
    fn fast_paths_read_the_common_layouts() {
        let bytes = sample(
            false,
            "face",
            Scalar::U8,
            Scalar::I32,
            &[&[0, 1, 2], &[1, 2, 3]],
        );
        let header = parse_header(&bytes).unwrap();
        let mut src = Binary::new(&bytes, &header);
        let records = src.fixed_records(&header.elements[0]).unwrap().unwrap();
        assert_eq!(records.bytes.len(), 5 * 26);
        let (mut strip, mut triangles) = (Vec::new(), Vec::new());
        let mut faces = FaceBuilder {
            strips: false,
            vertex_count: 5,
            fan: Fan::default(),
            strip: &mut strip,
            faces: &mut triangles,
        };
        assert_eq!(src.fast_faces(&header.elements[1], 1, &mut faces), 2);
        assert_eq!(src.pos, bytes.len());
        assert_eq!(triangles, [[0, 1, 2], [1, 2, 3]]);
    }

    #[test]
    fn fast_and_generic_paths_agree_on_samples() {
        for bytes in samples() {
            assert_eq!(assert_paths_agree(&bytes, "whole sample"), None);
        }
    }

    #[test]
    fn fast_and_generic_paths_agree_when_cut_anywhere() {
        for (s, bytes) in samples().iter().enumerate() {
            for cut in 0..bytes.len() {
                assert_paths_agree(&bytes[..cut], &format!("sample {s} cut at {cut}"));
            }
        }
    }

    #[test]
    fn fast_and_generic_paths_agree_on_any_corrupted_byte() {
        for (s, bytes) in samples().iter().enumerate() {
            let data = parse_header(bytes).unwrap().data_start;
            for at in data..bytes.len() {
                for value in [0x00, 0x01, 0x03, 0x05, 0x7f, 0x80, 0xfe, 0xff] {
                    let mut bad = bytes.clone();
                    bad[at] = value;
                    assert_paths_agree(&bad, &format!("sample {s} byte {at} = {value}"));
                }
            }
        }
    }

    #[test]
    fn truncated_vertices_name_the_first_record_that_does_not_fit() {
        let bytes = sample(true, "face", Scalar::U8, Scalar::I32, &[&[0, 1, 2]]);
        let data = parse_header(&bytes).unwrap().data_start;
        for (cut, record) in [(0, 0), (25, 0), (26, 1), (26 * 4 + 25, 4)] {
            let end = data + cut;
            let msg = assert_paths_agree(&bytes[..end], "vertex cut").unwrap();
            assert_eq!(
                msg,
                format!(
                    "byte {end} (vertex {record} of 5): the file ends in the middle of the \
                     data (truncated file?)"
                )
            );
        }
    }

    /// Where to cut a file of `len` bytes whose data starts at `data`: densely at both ends,
    /// evenly in between.
    fn cut_points(data: usize, len: usize) -> Vec<usize> {
        let ends = (0..8).flat_map(|k| [data + k, len.saturating_sub(k)]);
        let between = (1..8).map(|k| data + (len - data) * k / 8);
        let mut cuts: Vec<usize> = ends
            .chain(between)
            .filter(|c| (data..=len).contains(c))
            .collect();
        cuts.sort();
        cuts.dedup();
        cuts
    }

    fn shared_ply_files() -> Option<Vec<std::path::PathBuf>> {
        let mut files = shared_files("faces", "ply")?;
        files.extend(shared_files("bad", "ply")?);
        Some(files)
    }

    #[test]
    fn fast_and_generic_paths_agree_on_shared_files() {
        let Some(files) = shared_ply_files() else {
            return;
        };
        for path in files {
            let bytes = std::fs::read(&path).unwrap();
            assert_paths_agree(&bytes, &path.display().to_string());
        }
    }

    #[test]
    fn fast_and_generic_paths_agree_on_truncated_shared_files() {
        let Some(files) = shared_ply_files() else {
            return;
        };
        for path in files {
            let bytes = std::fs::read(&path).unwrap();
            let Ok(header) = parse_header(&bytes) else {
                continue;
            };
            if header.format == DataFormat::Ascii {
                continue;
            }
            for cut in cut_points(header.data_start, bytes.len()) {
                let context = format!("{} cut at {cut}", path.display());
                assert_paths_agree(&bytes[..cut], &context);
            }
        }
    }
}
