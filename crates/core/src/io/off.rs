//! OFF. (To be implemented.)
use crate::error::Result;
use crate::io::Parsed;
use crate::mesh::TriMesh;

pub(crate) fn parse(_bytes: &[u8]) -> Result<Parsed> {
    todo!()
}

pub(crate) fn is_header_keyword(_tok: &[u8]) -> bool {
    todo!()
}

pub(crate) fn write(_out: &mut impl std::io::Write, _mesh: &TriMesh) -> std::io::Result<()> {
    todo!()
}
