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
pub mod export;
mod field;
mod frame;
mod lsq;
mod sections;

pub use compare::{compare, CurvatureError, DIRECTION_MIN_ANISOTROPY};
pub use field::{default_flat_threshold, Class, CurvatureField, Flags, VertexCurvature};
pub use frame::{symmetric_eigen, Frame};
pub use lsq::Lsq;
pub use sections::{
    adaptive_radii, estimate_noise, SectionsFitOptions, SectionsOptions, MAX_DEGREE,
};

use rayon::prelude::*;

use crate::error::Result;
use crate::mesh::{ClusterBuilder, RingCluster, TriMesh};

/// A curvature estimator and its options.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum Method {
    /// The paper's normal sections: max/min of the section curvatures.
    Sections(SectionsOptions),
    /// Normal sections with Euler's formula fitted to all sections (our successor).
    SectionsFit(SectionsFitOptions),
}

impl Method {
    /// The name used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Sections(_) => "sections",
            Method::SectionsFit(_) => "sections-fit",
        }
    }
}

/// Principal curvatures of every vertex of `mesh` by `method`.
///
/// Vertices where no estimate is possible get `None` and [`Flags::MISSING`]; the call fails
/// only on options that make no sense (e.g. a non-positive radius).
///
/// ```
/// use trimetric::curvature::{estimate, Method, SectionsFitOptions};
/// let mesh = trimetric::shapes::icosphere(2.0, 4);
/// let field = estimate(&mesh, &Method::SectionsFit(SectionsFitOptions::default())).unwrap();
/// let c = field.values[0].unwrap();
/// assert!((c.k1 - 0.5).abs() < 0.01 && (c.k2 - 0.5).abs() < 0.01);
/// ```
pub fn estimate(mesh: &TriMesh, method: &Method) -> Result<CurvatureField> {
    match method {
        Method::Sections(o) => {
            check_neighbourhood(&o.neighbourhood)?;
            Ok(sections::estimate_sections(mesh, o))
        }
        Method::SectionsFit(o) => {
            if let Some(n) = &o.neighbourhood {
                check_neighbourhood(n)?;
            }
            Ok(sections::estimate_sections_fit(mesh, o))
        }
    }
}

/// Rejects neighbourhoods that cannot hold a fit.
fn check_neighbourhood(n: &Neighbourhood) -> Result<()> {
    match *n {
        Neighbourhood::Rings(k) if !(1..=10).contains(&k) => Err(crate::Error::InvalidInput(
            format!("ring order must be 1..=10, got {k}"),
        )),
        Neighbourhood::Radius(r) if !(r > 0.0 && r.is_finite()) => Err(crate::Error::InvalidInput(
            format!("radius must be positive and finite, got {r}"),
        )),
        _ => Ok(()),
    }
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
    S: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, u32) -> (Option<VertexCurvature>, Flags) + Sync + Send,
{
    let (values, flags) = map_vertices(mesh.vertex_count(), scratch, estimate_vertex)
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
