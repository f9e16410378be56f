//! Analytic test surfaces. (To be implemented.)
use crate::mesh::TriMesh;

/// Icosphere.
pub fn icosphere(_radius: f64, _subdivisions: u32) -> TriMesh {
    todo!()
}
