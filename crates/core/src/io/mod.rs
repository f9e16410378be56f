//! Reading and writing meshes: PLY, OBJ, STL, OFF, and CSV for per-vertex values.
//!
//! One file per format, reader and writer side by side. Readers take the whole file as bytes
//! (so memory is bounded by the file size: a header that claims billions of elements fails
//! when the data runs out, without allocating for the claim) and report errors with the line
//! (text) or byte offset and element (binary). Writers go through [`atomic`]: a temporary
//! file next to the target, renamed over it only when complete, and never over an input.

pub mod atomic;
pub mod csv;
mod obj;
mod off;
mod ply;
mod stl;
mod text;

use std::path::Path;

use crate::error::{Error, ParseError, Result};
use crate::math::Vec3;
use crate::mesh::TriMesh;

/// A named per-vertex scalar field (for example `k1`, `k2`, `distance`).
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarProperty {
    /// Property name as written to the file.
    pub name: String,
    /// One value per vertex.
    pub values: Vec<f64>,
}

/// Per-vertex data carried alongside a mesh in files.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexAttributes {
    /// Scalar fields; PLY stores them as vertex properties.
    pub scalars: Vec<ScalarProperty>,
    /// RGB colours (PLY `red green blue` as `uchar`, which MeshLab and ParaView display).
    pub colors: Option<Vec<[u8; 3]>>,
}

impl VertexAttributes {
    /// No attributes.
    pub fn none() -> Self {
        Self::default()
    }

    /// The scalar field called `name`, if present.
    pub fn scalar(&self, name: &str) -> Option<&[f64]> {
        self.scalars
            .iter()
            .find(|s| s.name == name)
            .map(|s| s.values.as_slice())
    }

    /// The attributes of the listed vertices, in that order (for example after a repair
    /// renumbered the vertices).
    pub fn select(&self, vertices: &[u32]) -> Self {
        let pick = |values: &[f64]| vertices.iter().map(|&v| values[v as usize]).collect();
        VertexAttributes {
            scalars: self
                .scalars
                .iter()
                .map(|s| ScalarProperty {
                    name: s.name.clone(),
                    values: pick(&s.values),
                })
                .collect(),
            colors: self
                .colors
                .as_ref()
                .map(|c| vertices.iter().map(|&v| c[v as usize]).collect()),
        }
    }

    /// Checks that every field has one entry per vertex.
    pub fn check_len(&self, vertex_count: usize) -> Result<()> {
        for s in &self.scalars {
            if s.values.len() != vertex_count {
                return Err(Error::InvalidInput(format!(
                    "vertex property '{}' has {} values for {} vertices",
                    s.name,
                    s.values.len(),
                    vertex_count
                )));
            }
        }
        match &self.colors {
            Some(c) if c.len() != vertex_count => Err(Error::InvalidInput(format!(
                "{} vertex colours for {} vertices",
                c.len(),
                vertex_count
            ))),
            _ => Ok(()),
        }
    }
}

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Stanford PLY (ascii, binary little or big endian).
    Ply,
    /// Wavefront OBJ.
    Obj,
    /// STL (ascii or binary).
    Stl,
    /// Object File Format.
    Off,
}

impl Format {
    /// The format named by a file extension (case-insensitive), if any.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "ply" => Some(Format::Ply),
            "obj" => Some(Format::Obj),
            "stl" => Some(Format::Stl),
            "off" => Some(Format::Off),
            _ => None,
        }
    }

    /// The format a file's first bytes announce, if they are recognisable.
    pub fn sniff(bytes: &[u8]) -> Option<Format> {
        let head = &bytes[..bytes.len().min(5)];
        if head.starts_with(b"ply") {
            Some(Format::Ply)
        } else if stl::is_binary(bytes) || head.starts_with(b"solid") {
            Some(Format::Stl)
        } else if text::first_token(bytes).is_some_and(off::is_header_keyword) {
            Some(Format::Off)
        } else {
            None
        }
    }
}

/// Text or binary encoding for formats that have both.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Human-readable text.
    Ascii,
    /// Compact binary (PLY: little endian).
    #[default]
    Binary,
}

/// Mesh data as it comes out of a parser, before [`TriMesh::new`] checks it.
#[derive(Debug, Default)]
pub(crate) struct Parsed {
    pub positions: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
    pub attributes: VertexAttributes,
}

/// Reads a mesh file; the format comes from the extension, or from the content when the
/// extension is unknown.
///
/// ```no_run
/// let mesh = trimetric::io::read("face.ply")?;
/// println!("{} vertices", mesh.vertex_count());
/// # Ok::<(), trimetric::Error>(())
/// ```
pub fn read(path: impl AsRef<Path>) -> Result<TriMesh> {
    read_with_attributes(path).map(|(mesh, _)| mesh)
}

/// Reads a mesh file with its per-vertex attributes (scalar properties, colours).
pub fn read_with_attributes(path: impl AsRef<Path>) -> Result<(TriMesh, VertexAttributes)> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let format = Format::from_path(path)
        .or_else(|| Format::sniff(&bytes))
        .ok_or_else(|| {
            Error::Parse(ParseError {
                path: Some(path.to_path_buf()),
                location: None,
                message: "unknown mesh format: expected a .ply, .obj, .stl or .off file".into(),
            })
        })?;
    parse(&bytes, format).map_err(|e| match e {
        Error::Parse(mut p) => {
            p.path = Some(path.to_path_buf());
            Error::Parse(p)
        }
        Error::InvalidInput(m) => Error::Parse(ParseError {
            path: Some(path.to_path_buf()),
            location: None,
            message: m,
        }),
        other => other,
    })
}

/// Parses mesh data held in memory.
pub fn parse(bytes: &[u8], format: Format) -> Result<(TriMesh, VertexAttributes)> {
    let parsed = match format {
        Format::Ply => ply::parse(bytes),
        Format::Obj => obj::parse(bytes),
        Format::Stl => stl::parse(bytes),
        Format::Off => off::parse(bytes),
    }?;
    let mesh = TriMesh::new(parsed.positions, parsed.faces)?;
    parsed.attributes.check_len(mesh.vertex_count())?;
    Ok((mesh, parsed.attributes))
}

/// Serialises a mesh with attributes into bytes. Formats without per-vertex data (STL, OFF)
/// ignore the attributes; OBJ keeps colours as `v x y z r g b`.
pub fn to_bytes(
    mesh: &TriMesh,
    attributes: &VertexAttributes,
    format: Format,
    encoding: Encoding,
) -> Result<Vec<u8>> {
    attributes.check_len(mesh.vertex_count())?;
    let mut out = Vec::new();
    match format {
        Format::Ply => ply::write(&mut out, mesh, attributes, encoding),
        Format::Obj => obj::write(&mut out, mesh, attributes),
        Format::Stl => stl::write(&mut out, mesh, encoding),
        Format::Off => off::write(&mut out, mesh),
    }
    .expect("writing to memory cannot fail");
    Ok(out)
}

/// Writes a mesh atomically; the format comes from the extension of `path`.
///
/// ```no_run
/// use trimetric::io::{self, Encoding, VertexAttributes};
/// let mesh = trimetric::shapes::icosphere(1.0, 3);
/// io::write("sphere.ply", &mesh, &VertexAttributes::none(), Encoding::Binary)?;
/// # Ok::<(), trimetric::Error>(())
/// ```
pub fn write(
    path: impl AsRef<Path>,
    mesh: &TriMesh,
    attributes: &VertexAttributes,
    encoding: Encoding,
) -> Result<()> {
    let path = path.as_ref();
    let format = Format::from_path(path).ok_or_else(|| {
        Error::InvalidInput(format!(
            "{}: unknown output format: use a .ply, .obj, .stl or .off extension",
            path.display()
        ))
    })?;
    let bytes = to_bytes(mesh, attributes, format, encoding)?;
    atomic::write(path, &bytes)
}
