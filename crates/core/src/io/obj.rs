//! Wavefront OBJ. (To be implemented.)
use crate::error::Result;
use crate::io::{Parsed, VertexAttributes};
use crate::mesh::TriMesh;

pub(crate) fn parse(_bytes: &[u8]) -> Result<Parsed> {
    todo!()
}

pub(crate) fn write(
    _out: &mut impl std::io::Write,
    _mesh: &TriMesh,
    _attributes: &VertexAttributes,
) -> std::io::Result<()> {
    todo!()
}
