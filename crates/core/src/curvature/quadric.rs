//! Quadric fitting, as libigl's `principal_curvature` (Panozzo, Puppo & Rocca, *Efficient
//! multi-scale curvature and crease estimation*, GraVisMa 2010).
//!
//! In the frame of the vertex normal, the height `h` of every neighbour over the tangent
//! plane is fitted by least squares with `h = a u² + b uv + c v² + d u + e v` (optionally
//! `+ f`), unweighted; the curvature is that of the fitted surface at the origin, with its
//! slope `(d, e)` taken into account through the exact fundamental forms
//! ([`MongeDerivatives`]). The linear terms absorb an error of the vertex normal; the fitted
//! surface's normal is reported.

use super::lsq::Lsq;
use super::monge::MongeDerivatives;
use super::{
    local_scale, per_cluster, vertex_normals, CurvatureField, Frame, Neighbourhood, VertexCurvature,
};
use crate::error::Result;
use crate::math::Vec3;
use crate::mesh::{RingCluster, TriMesh};

/// Options of quadric fitting.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct QuadricOptions {
    /// The vertices fitted. Default `Rings(2)`, about 18 points for 5 unknowns: a real
    /// least-squares fit (the 1-ring, 5–7 points, nearly interpolates and follows every bit
    /// of noise). Larger neighbourhoods are steadier under noise but biased on clean meshes
    /// by the higher-order terms a quadric cannot follow: median relative error on clean
    /// ~10k-vertex analytic surfaces 0.03% at 1 ring, 0.13% at 2, 0.27% at 3, 0.7% at 5
    /// (libigl's default).
    pub neighbourhood: Neighbourhood,
    /// Also fit a constant term, so the surface need not pass through the vertex (smooths
    /// noise at the vertex itself). Default `false`, as libigl.
    pub constant: bool,
}

impl Default for QuadricOptions {
    fn default() -> Self {
        QuadricOptions {
            neighbourhood: Neighbourhood::Rings(2),
            constant: false,
        }
    }
}

impl QuadricOptions {
    /// `self`, or an error for an invalid neighbourhood.
    pub(crate) fn checked(self) -> Result<Self> {
        self.neighbourhood.checked()?;
        Ok(self)
    }
}

/// Quadric-fitting curvature of every vertex (see the [module docs](self)).
pub(crate) fn estimate(mesh: &TriMesh, opts: &QuadricOptions) -> CurvatureField {
    let normals = vertex_normals(mesh);
    per_cluster(mesh, &opts.neighbourhood, |v, cluster, _| {
        fit(mesh, normals[v as usize], cluster, opts.constant)
    })
}

/// The fitted quadric's curvature at the centre of `cluster`; `None` when the vertex has no
/// normal or the neighbours do not determine the quadric.
fn fit(
    mesh: &TriMesh,
    normal: Vec3,
    cluster: &RingCluster,
    constant: bool,
) -> Option<VertexCurvature> {
    let frame = Frame::from_normal(normal.normalized()?);
    let origin = mesh.position(cluster.vertices[0]);
    let scale = local_scale(mesh, origin, &cluster.vertices)?;
    let mut lsq = Lsq::<6>::new(if constant { 6 } else { 5 });
    // The centre gives an all-zero row unless the constant is fitted.
    for &w in &cluster.vertices {
        let [u, v, h] = frame.local((mesh.position(w) - origin) / scale);
        lsq.add(&[u * u, u * v, v * v, u, v, 1.0], h, 1.0);
    }
    let c = lsq.solve()?;
    // Coordinates were divided by `scale`: second derivatives scale by 1 / scale.
    MongeDerivatives {
        hu: c[3],
        hv: c[4],
        huu: 2.0 * c[0] / scale,
        huv: c[1] / scale,
        hvv: 2.0 * c[2] / scale,
    }
    .curvature(&frame)
}
