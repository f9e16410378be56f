//! STL. (To be implemented.)
use crate::error::Result;
use crate::io::{Encoding, Parsed};
use crate::mesh::TriMesh;

pub(crate) fn parse(_bytes: &[u8]) -> Result<Parsed> {
    todo!()
}

pub(crate) fn is_binary(_bytes: &[u8]) -> bool {
    todo!()
}

pub(crate) fn write(
    _out: &mut impl std::io::Write,
    _mesh: &TriMesh,
    _encoding: Encoding,
) -> std::io::Result<()> {
    todo!()
}
