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

mod cotan;
mod field;
mod frame;
mod jet;
mod lsq;
mod monge;
mod quadric;
mod rusinkiewicz;
mod taubin;
mod voronoi;

pub use field::{default_flat_threshold, Class, CurvatureField, Flags, VertexCurvature};
pub use frame::{symmetric_eigen, Frame};
pub use jet::{JetFrame, JetOptions};
pub use lsq::Lsq;
pub use quadric::QuadricOptions;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::geometry::NormalWeighting;
use crate::math::Vec3;
use crate::mesh::{ClusterBuilder, RingCluster, TriMesh};

/// A curvature estimator and its options.
///
/// The baselines, for comparison and for users who expect them (see each options type for
/// the defaults):
///
/// | variant | idea | directions | paper |
/// |---|---|---|---|
/// | [`Quadric`](Method::Quadric) | least-squares height quadric over a neighbourhood | yes | as libigl `principal_curvature` (Panozzo, Puppo & Rocca 2010) |
/// | [`Jet`](Method::Jet) | osculating jet of degree 2..4 | yes | Cazals & Pouget 2005 |
/// | [`Rusinkiewicz`](Method::Rusinkiewicz) | per-face tensor from normal differences | yes | Rusinkiewicz 2004 |
/// | [`Taubin`](Method::Taubin) | integral of directional curvatures over the 1-ring | yes | Taubin 1995 |
/// | [`Cotan`](Method::Cotan) | cotangent mean curvature and angle-defect Gaussian curvature | no | Meyer et al. 2003 |
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum Method {
    /// Quadric fitting in the vertex-normal frame ([`QuadricOptions`]).
    Quadric(QuadricOptions),
    /// Osculating jet fitting ([`JetOptions`]).
    Jet(JetOptions),
    /// Rusinkiewicz's per-face second fundamental forms averaged onto the vertices.
    Rusinkiewicz,
    /// Taubin's curvature tensor from the 1-ring.
    Taubin,
    /// Mean curvature from the cotangent Laplacian, Gaussian curvature from the angle
    /// defect, `k1,2 = H ± √max(H² − K, 0)`; no directions, boundary vertices missing.
    Cotan,
}

impl Method {
    /// The method's name on the command line and in reports.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Quadric(_) => "quadric",
            Method::Jet(_) => "jet",
            Method::Rusinkiewicz => "rusinkiewicz",
            Method::Taubin => "taubin",
            Method::Cotan => "cotan",
        }
    }
}

/// Principal curvatures of every vertex of `mesh` by `method`.
///
/// Never panics and never returns NaN: vertices without an estimate (unused, isolated,
/// degenerate neighbourhoods, too few points, non-finite input) are `None` and flagged
/// [`Flags::MISSING`]. Errors only on invalid options (a radius that is not positive and
/// finite, a jet degree outside 2..=4).
///
/// ```
/// use trimetric::curvature::{estimate, Method, QuadricOptions};
/// let mesh = trimetric::shapes::icosphere(2.0, 4);
/// let field = estimate(&mesh, &Method::Quadric(QuadricOptions::default())).unwrap();
/// assert_eq!(field.missing_count(), 0);
/// let c = field.values[0].unwrap();
/// assert!((c.k1 - 0.5).abs() < 0.01 && (c.k2 - 0.5).abs() < 0.01);
/// ```
pub fn estimate(mesh: &TriMesh, method: &Method) -> Result<CurvatureField> {
    Ok(match method {
        Method::Quadric(opts) => quadric::estimate(mesh, &opts.checked()?),
        Method::Jet(opts) => jet::estimate(mesh, &opts.checked()?),
        Method::Rusinkiewicz => rusinkiewicz::estimate(mesh),
        Method::Taubin => taubin::estimate(mesh),
        Method::Cotan => cotan::estimate(mesh),
    })
}

/// The vertex normals every baseline starts from: angle-weighted (Thürmer & Wüthrich 1998),
/// independent of how the neighbourhood is triangulated; zero where a vertex has no
/// non-degenerate face.
fn vertex_normals(mesh: &TriMesh) -> Vec<Vec3> {
    mesh.vertex_normals(NormalWeighting::Angle)
}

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
    /// `self`, or an error if a radius is not positive and finite.
    pub(crate) fn checked(self) -> Result<Self> {
        match self {
            Neighbourhood::Radius(r) if !(r > 0.0 && r.is_finite()) => Err(Error::InvalidInput(
                format!("neighbourhood radius {r}: must be positive and finite"),
            )),
            _ => Ok(self),
        }
    }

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

/// Per-thread scratch of the neighbourhood-based estimators: a cluster builder and the
/// cluster it fills.
pub(crate) struct ClusterScratch {
    builder: ClusterBuilder,
    cluster: RingCluster,
}

impl ClusterScratch {
    /// Scratch sized for `mesh`.
    pub(crate) fn new(mesh: &TriMesh) -> Self {
        ClusterScratch {
            builder: ClusterBuilder::new(mesh.connectivity()),
            cluster: RingCluster::default(),
        }
    }

    /// The neighbourhood `hood` of `v`, valid until the next call.
    pub(crate) fn gather(&mut self, mesh: &TriMesh, hood: &Neighbourhood, v: u32) -> &RingCluster {
        hood.gather(mesh, &mut self.builder, v, &mut self.cluster);
        &self.cluster
    }
}

/// The largest distance from `origin` to a vertex of `vertices`: the length the fitting
/// estimators divide coordinates by, so that their normal equations stay well conditioned.
/// `None` when it is zero or not finite.
pub(crate) fn local_scale(mesh: &TriMesh, origin: Vec3, vertices: &[u32]) -> Option<f64> {
    let scale = vertices
        .iter()
        .map(|&w| (mesh.position(w) - origin).norm())
        .fold(0.0, f64::max);
    (scale > 0.0 && scale.is_finite()).then_some(scale)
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
/// from `scratch`, and assembles the field. Estimates with a non-finite number become
/// missing, so no NaN leaks whatever the input.
pub(crate) fn per_vertex<S, I, F>(mesh: &TriMesh, scratch: I, estimate_vertex: F) -> CurvatureField
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, u32) -> (Option<VertexCurvature>, Flags) + Sync + Send,
{
    let (values, flags): (Vec<_>, Vec<_>) = (0..mesh.vertex_count() as u32)
        .into_par_iter()
        .map_init(scratch, |s, v| {
            let (value, flags) = estimate_vertex(s, v);
            (value.filter(VertexCurvature::is_finite), flags)
        })
        .unzip();
    CurvatureField::from_parts(values, flags)
}
