//! Validation. (To be implemented.)
use crate::mesh::TriMesh;

/// Report.
pub struct Report {
    pub problems: Vec<()>,
    pub euler_characteristic: i64,
}

/// Validate.
pub fn validate(_mesh: &TriMesh) -> Report {
    todo!()
}
