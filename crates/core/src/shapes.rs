//! Analytic test surfaces. (To be implemented.)
use crate::mesh::TriMesh;

/// Icosphere.
pub fn icosphere(_radius: f64, _subdivisions: u32) -> TriMesh {
    todo!()
}
/// Plane.
pub fn plane_grid(_nx: usize, _ny: usize, _w: f64, _h: f64) -> TriMesh {
    todo!()
}
/// Cylinder.
pub fn cylinder(_r: f64, _h: f64, _s: usize, _rows: usize) -> TriMesh {
    todo!()
}
/// Torus.
pub fn torus(_r: f64, _h: f64, _s: usize, _rows: usize) -> TriMesh {
    todo!()
}
