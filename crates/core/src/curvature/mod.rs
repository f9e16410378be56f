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
mod cotan;
pub mod export;
mod field;
mod frame;
mod jet;
mod lsq;
mod monge;
mod quadric;
mod rusinkiewicz;
mod sections;
mod taubin;
mod voronoi;

pub use compare::{compare, CurvatureError, DIRECTION_MIN_ANISOTROPY};
pub use field::{default_flat_threshold, Class, CurvatureField, Flags, VertexCurvature};
pub use frame::{symmetric_eigen, Frame};
pub use jet::{JetFrame, JetOptions};
pub use lsq::Lsq;
pub use quadric::QuadricOptions;
pub use sections::{
    adaptive_radii, estimate_noise, SectionsFitOptions, SectionsOptions, MAX_DEGREE,
};

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::geometry::NormalWeighting;
use crate::math::Vec3;
use crate::mesh::{ClusterBuilder, RingCluster, TriMesh};

/// A curvature estimator and its options.
///
/// The paper's method, our successor, and the baselines for comparison and for users who
/// expect them (see each options type for the defaults):
///
/// | variant | idea | directions | paper |
/// |---|---|---|---|
/// | [`Sections`](Method::Sections) | normal sections, max/min of the section curvatures | yes | Botkin et al. 2014 |
/// | [`SectionsFit`](Method::SectionsFit) | normal sections, Euler's formula fitted to all, noise-adapted radius | yes | ours |
/// | [`Quadric`](Method::Quadric) | least-squares height quadric over a neighbourhood | yes | as libigl `principal_curvature` (Panozzo, Puppo & Rocca 2010) |
/// | [`Jet`](Method::Jet) | osculating jet of degree 2..4 | yes | Cazals & Pouget 2005 |
/// | [`Rusinkiewicz`](Method::Rusinkiewicz) | per-face tensor from normal differences | yes | Rusinkiewicz 2004 |
/// | [`Taubin`](Method::Taubin) | integral of directional curvatures over the 1-ring | yes | Taubin 1995 |
/// | [`Cotan`](Method::Cotan) | cotangent mean curvature and angle-defect Gaussian curvature | no | Meyer et al. 2003 |
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum Method {
    /// The paper's normal sections: max/min of the section curvatures.
    Sections(SectionsOptions),
    /// Normal sections with Euler's formula fitted to all sections (our successor).
    SectionsFit(SectionsFitOptions),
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
            Method::Sections(_) => "sections",
            Method::SectionsFit(_) => "sections-fit",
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
/// [`Flags::MISSING`]. Errors only on invalid options (a ring order outside 1..=10, a radius
/// that is not positive and finite, a jet degree outside 2..=4).
///
/// ```
/// use trimetric::curvature::{estimate, Method, QuadricOptions, SectionsFitOptions};
/// let mesh = trimetric::shapes::icosphere(2.0, 4);
/// for method in [
///     Method::SectionsFit(SectionsFitOptions::default()),
///     Method::Quadric(QuadricOptions::default()),
/// ] {
///     let field = estimate(&mesh, &method).unwrap();
///     assert_eq!(field.missing_count(), 0);
///     let c = field.values[0].unwrap();
///     assert!((c.k1 - 0.5).abs() < 0.01 && (c.k2 - 0.5).abs() < 0.01);
/// }
/// ```
pub fn estimate(mesh: &TriMesh, method: &Method) -> Result<CurvatureField> {
    Ok(match method {
        Method::Sections(o) => {
            o.neighbourhood.checked()?;
            sections::estimate_sections(mesh, o)
        }
        Method::SectionsFit(o) => {
            if let Some(n) = o.neighbourhood {
                n.checked()?;
            }
            sections::estimate_sections_fit(mesh, o)
        }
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
    /// `self`, or an error if a ring order is outside 1..=10 or a radius is not positive
    /// and finite.
    pub(crate) fn checked(self) -> Result<Self> {
        match self {
            Neighbourhood::Rings(k) if !(1..=10).contains(&k) => Err(Error::InvalidInput(format!(
                "ring order {k}: must be 1..=10"
            ))),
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

/// Runs `estimate_cluster(v, neighbourhood of v, flags)` for every vertex in parallel, with the
/// boundary flags of [`boundary_flags`] preset: the driver of the neighbourhood-fitting
/// estimators.
pub(crate) fn per_cluster<F>(
    mesh: &TriMesh,
    hood: &Neighbourhood,
    estimate_cluster: F,
) -> CurvatureField
where
    F: Fn(u32, &RingCluster, &mut Flags) -> Option<VertexCurvature> + Sync + Send,
{
    per_vertex(
        mesh,
        || ClusterScratch::new(mesh),
        |scratch, v| {
            let cluster = scratch.gather(mesh, hood, v);
            let mut flags = boundary_flags(mesh, v, cluster);
            let value = estimate_cluster(v, cluster, &mut flags);
            (value, flags)
        },
    )
}

/// Runs `estimate_vertex` for every vertex in parallel, each thread with its own scratch
/// from `scratch`, and assembles the field. Estimates with a non-finite number become
/// missing, so no NaN leaks whatever the input.
pub(crate) fn per_vertex<S, I, F>(mesh: &TriMesh, scratch: I, estimate_vertex: F) -> CurvatureField
where
    S: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, u32) -> (Option<VertexCurvature>, Flags) + Sync + Send,
{
    let (values, flags) = map_vertices(mesh.vertex_count(), scratch, |s, v| {
        let (value, flags) = estimate_vertex(s, v);
        (value.filter(VertexCurvature::is_finite), flags)
    })
    .into_iter()
    .unzip();
    CurvatureField::from_parts(values, flags)
}

/// `f(scratch, v)` for `v in 0..n` in parallel, in order. Scratch values (often sized by the
/// mesh) are built at most once per thread and recycled through a pool, because rayon calls
/// an init closure once per split job, not once per thread.
pub(crate) fn map_vertices<S, T, I, F>(n: usize, scratch: I, f: F) -> Vec<T>
where
    S: Send,
    T: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, u32) -> T + Sync + Send,
{
    let pool = std::sync::Mutex::new(Vec::new());
    let take = || Pooled {
        value: pool
            .lock()
            .ok()
            .and_then(|mut p| p.pop())
            .or_else(|| Some(scratch())),
        pool: &pool,
    };
    (0..n as u32)
        .into_par_iter()
        .map_init(take, |s, v| match s.value.as_mut() {
            Some(value) => f(value, v),
            None => unreachable!("a pooled scratch is present until dropped"),
        })
        .collect()
}

/// A scratch value that returns to its pool when dropped.
struct Pooled<'a, S> {
    value: Option<S>,
    pool: &'a std::sync::Mutex<Vec<S>>,
}

impl<S> Drop for Pooled<'_, S> {
    fn drop(&mut self) {
        if let (Some(v), Ok(mut pool)) = (self.value.take(), self.pool.lock()) {
            pool.push(v);
        }
    }
}
