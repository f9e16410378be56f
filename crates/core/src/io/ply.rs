//! Wavefront PLY. (To be implemented.)
use crate::error::Result;
use crate::io::{Encoding, Parsed, VertexAttributes};
use crate::mesh::TriMesh;

pub(crate) fn parse(_bytes: &[u8]) -> Result<Parsed> {
    todo!()
}

pub(crate) fn write(
    _out: &mut impl std::io::Write,
    _mesh: &TriMesh,
    _attributes: &VertexAttributes,
    _encoding: Encoding,
) -> std::io::Result<()> {
    todo!()
}
