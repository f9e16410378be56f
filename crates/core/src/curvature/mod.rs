//! Principal curvatures per vertex.
//!
//! One entry point, [`estimate`], with a [`Method`] and its options. Every method returns a
//! [`CurvatureField`]: for each vertex `k1 ≥ k2`, the principal directions where the method
//! gives them, and [`Flags`] (boundary, truncated neighbourhood, few points, missing).
//!
//! Sign convention: positive curvature bends away from the outward normal (a sphere with
//! outward normals has `k > 0`); the orientation is taken from the mesh.
//!
//! Neighbourhoods are either ring clusters ([`Neighbourhood::Rings`], as in the paper) or
//! balls of a fixed radius in the mesh's units ([`Neighbourhood::Radius`]), which keep their
//! size on irregular or dense meshes.

mod compare;
mod field;
mod frame;
mod lsq;

pub use compare::{compare, CurvatureError, DIRECTION_MIN_ANISOTROPY};
pub use field::{default_flat_threshold, Class, CurvatureField, Flags, VertexCurvature};
pub use frame::{symmetric_eigen, Frame};
pub use lsq::Lsq;

use rayon::prelude::*;

use crate::mesh::{ClusterBuilder, RingCluster, TriMesh};

/// Which vertices around a centre a method looks at.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Neighbourhood {
    /// The ring cluster of this order (1 = the star of the vertex).
    Rings(u8),
    /// The ball cluster of this radius, in mesh units (see [`ClusterBuilder::build_ball`]).
    Radius(f64),
}

impl Neighbourhood {
    /// Fills `out` with the neighbourhood of `v`.
    pub fn gather(
        &self,
        mesh: &TriMesh,
        builder: &mut ClusterBuilder,
        v: u32,
        out: &mut RingCluster,
    ) {
        let conn = mesh.connectivity();
        match *self {
            Neighbourhood::Rings(k) => builder.build(conn, v, k.max(1), out),
            Neighbourhood::Radius(r) => builder.build_ball(conn, mesh.positions(), v, r, out),
        }
    }
}

/// Boundary flags of vertex `v` whose neighbourhood is `cluster`.
pub(crate) fn boundary_flags(mesh: &TriMesh, v: u32, cluster: &RingCluster) -> Flags {
    let conn = mesh.connectivity();
    let mut flags = Flags::empty();
    if conn.is_boundary_vertex(v) {
        flags.insert(Flags::BOUNDARY);
    }
    if cluster.edges.iter().any(|&e| conn.is_boundary_edge(e)) {
        flags.insert(Flags::TRUNCATED);
    }
    flags
}

/// Runs `estimate_vertex` for every vertex in parallel, each thread with its own scratch
/// from `scratch`, and assembles the field.
pub(crate) fn per_vertex<S, I, F>(mesh: &TriMesh, scratch: I, estimate_vertex: F) -> CurvatureField
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, u32) -> (Option<VertexCurvature>, Flags) + Sync + Send,
{
    let (values, flags): (Vec<_>, Vec<_>) = (0..mesh.vertex_count() as u32)
        .into_par_iter()
        .map_init(scratch, |s, v| estimate_vertex(s, v))
        .unzip();
    CurvatureField::from_parts(values, flags)
}
