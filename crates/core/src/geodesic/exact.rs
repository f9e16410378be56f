//! Exact polyhedral geodesic distances by window propagation.
//!
//! The mesh is taken as what it is, a piecewise flat surface, and the length of the shortest
//! path on it is computed without approximation (up to rounding). This is the accuracy
//! anchor the approximate methods are measured against.
//!
//! # Algorithm
//! The continuous Dijkstra of Mitchell, Mount and Papadimitriou (1987) with the practical
//! scheme of Surazhsky, Surazhsky, Kirsanov, Gortler and Hoppe, *Fast exact and approximate
//! geodesics on meshes* (SIGGRAPH 2005):
//! - A *window* is an interval of an edge whose points are reached by straight lines, in the
//!   unfolding of the faces crossed, from one *pseudo-source* (a source, or a vertex where
//!   shortest paths bend) at known distance `σ`; the distance at a point `p` of the window is
//!   `σ + |src − p|`.
//! - Sources emit windows onto the sides of the faces they touch. A window is *propagated*
//!   across the face in front of it: the light through its interval falls onto up to two
//!   child windows on the face's other sides.
//! - Each edge keeps the lower envelope of its windows (from both sides): a new window is cut
//!   where its distance function crosses the existing ones (a quadratic equation) and only
//!   the pieces where it is strictly shorter survive; the existing windows are trimmed to
//!   the rest. This is what keeps the number of windows small.
//! - A window reaching an end of its edge sets that vertex's distance. Saddle vertices (angle
//!   sum ≥ 2π), boundary vertices with angle sum ≥ π and vertices joining several fans become
//!   pseudo-sources, emitting windows into every face around them: only there can shortest
//!   paths turn (around a hole's corner, over a saddle).
//! - Light passing on both sides of a flat vertex (angle sum 2π: it does not bend paths)
//!   arrives on the edges beyond as two windows from the same source; they are joined into
//!   one while both wait to cross. Without that, every line from a source through a flat
//!   vertex split the windows behind it for good: a 10k icosphere with every face split in
//!   four (same surface, 30k flat vertices) held 4.03 million windows instead of 1.03
//!   million (1.77 → 0.66 s); scans have no flat vertices, CAD models and subdivided or
//!   remeshed surfaces have many.
//! - Windows are processed in order of their smallest distance, so a point-to-point query
//!   can stop as soon as the smallest queued distance passes the targets' distances. The
//!   queue holds half-edges: all windows waiting to cross the same face go together, read
//!   and written in place in their edge's list (1.3–1.5× faster than one queue entry per
//!   window, the same result).
//!
//! The windows left on the edges after a run answer [`ExactSolver::distance_at`] for any
//! surface point exactly (the shortest path's last straight piece starts at a source, a
//! vertex, or a window point on a side of the face) and [`ExactSolver::path`] walks back from
//! window to window.
//!
//! # Complexity
//! Worst case O(n² log n) time and O(n²) windows for n vertices (MMP). The final windows
//! are the pieces of the exact distance function along the edges, and on real meshes there
//! are many: every convex vertex (and every saddle's shadow) starts a seam of the distance
//! field that runs on to the far side, so the count grows like n^1.5 — about 15 windows per
//! edge on a 10k-vertex icosphere, 33 at 40k (4.0 million), 28 on the 134k-vertex igea
//! scan (11 million). Hardly any work is wasted: at 40k, 4.03 million windows are inserted,
//! 3.99 million survive and each crosses its face once. The pruning rules of the improved
//! Chen–Han and vertex-oriented methods (Xin & Wang 2009; Qin et al. 2016) have nothing left to
//! remove here: measured at 40k, "one angle, one split" (a window that is not the best way to
//! the apex of the face it enters lights only its own side of the best path) would drop 1 260
//! of the 4.03 million children, the apex filter (the apex's distance plus the straight line
//! beats the window at its end) none. The queue is a radix heap (O(1)
//! push); buffers are reused between runs of the same [`ExactSolver`].
//!
//! Memory: [`ExactSolver::distances`] keeps every window (48 bytes each) for the queries;
//! [`ExactSolver::vertex_distances`] releases an edge's windows once the front is more
//! than an edge length past it, so it holds only the windows near the front: at most 94
//! thousand at once at 40k (293 → 49 MB for the whole process) and 141 thousand on igea
//! (834 → 113 MB), in the same time.
//!
//! # Numerical tolerances
//! All arithmetic is `f64`. Two windows within a relative 1e-14 at a point tie, and the
//! window already on the edge keeps the point (no fragmentation by rounding, while a window
//! that is really worse never wins). A window an end vertex of its edge beats everywhere by
//! a relative 1e-12 is dropped. Windows and window pieces shorter than 1e-10 of their edge
//! are dropped. A window ending within 1e-5 of its edge's length from a vertex (an end of
//! its edge, or the apex of the face it enters) offers that vertex the path through its
//! nearest point: a real path, so never too short, and it closes the hairline gaps between
//! windows whose sources differ by rounding. Vertices whose angle sum exceeds flat (2π, or π
//! on a boundary) by more than 1e-9 are pseudo-sources; a thinner shadow changes distances
//! by less than rounding. Sources within 1e-12 (barycentric) of an edge or vertex are
//! snapped onto it. Distances agree with Kirsanov's MMP implementation to about 1e-14
//! relative (see `scripts/exact_vs_pygeodesic.py`).
//!
//! # Example
//! ```
//! use trimetric::{geodesic::exact::ExactSolver, shapes, SurfacePoint};
//! let mesh = shapes::plane_grid(10, 10, 1.0, 1.0);
//! let mut solver = ExactSolver::new(&mesh)?;
//! // From corner (−0.5, −0.5) to corner (0.5, 0.5): straight across the plane.
//! let field = solver.distances(&[SurfacePoint::Vertex(0)]);
//! assert!((field.get(120).unwrap() - 2f64.sqrt()).abs() < 1e-12);
//! # Ok::<(), trimetric::Error>(())
//! ```

mod propagate;
mod query;
mod surface;
mod window;

#[cfg(test)]
mod tests;

use crate::error::Result;
use crate::geodesic::edge::EdgeGraph;
use crate::geodesic::region::Region;
use crate::geodesic::{DistanceField, SurfacePath};
use crate::mesh::{Part, TriMesh};
use crate::surface_point::SurfacePoint;

use propagate::{Run, Scope};
use surface::Surface;

/// Exact geodesic distances and shortest paths on one mesh.
///
/// Building the solver checks the mesh and unfolds its faces once; every run reuses the
/// buffers of the previous one. Boundaries, holes, several components and sliver triangles
/// are fine; non-manifold edges and inconsistent orientation are not (see [`Self::new`]).
/// Queries ([`Self::distance_at`], [`Self::path`]) answer from the last run.
///
/// # Example
/// ```
/// use trimetric::{geodesic::exact::ExactSolver, shapes, SurfacePoint};
/// let mesh = shapes::icosphere(1.0, 3);
/// let mut solver = ExactSolver::new(&mesh)?;
/// let field = solver.distances(&[SurfacePoint::Vertex(0)]);
/// // Vertex 0 and its antipode 3 are half a great circle apart, up to the chord error.
/// let d = field.get(3).unwrap();
/// assert!((d - std::f64::consts::PI).abs() < 0.02);
/// let path = solver.path(SurfacePoint::Vertex(3)).unwrap();
/// assert!((path.length(&mesh) - d).abs() < 1e-9);
/// assert_eq!(path.points.last(), Some(&SurfacePoint::Vertex(0)));
/// # Ok::<(), trimetric::Error>(())
/// ```
pub struct ExactSolver<'a> {
    surface: Surface<'a>,
    run: Run,
    /// The edge graph, built by the first point-to-point run (for its length bound).
    graph: std::sync::OnceLock<EdgeGraph>,
}

impl<'a> ExactSolver<'a> {
    /// Prepares exact geodesics on `mesh`.
    ///
    /// # Errors
    /// [`Error::Topology`](crate::Error::Topology) when an edge is shared by more than two
    /// faces or by two faces of opposite orientation (run [`repair`](crate::repair) first),
    /// [`Error::InvalidInput`](crate::Error::InvalidInput) for a used vertex with a
    /// non-finite coordinate. Faces that repeat a vertex are ignored.
    pub fn new(mesh: &'a TriMesh) -> Result<Self> {
        let surface = Surface::new(mesh)?;
        let run = Run::new(&surface);
        Ok(ExactSolver {
            surface,
            run,
            graph: std::sync::OnceLock::new(),
        })
    }

    /// The exact distance from the nearest of `sources` at every vertex; vertices no source
    /// reaches (other components) are unreachable.
    ///
    /// # Panics
    /// If a source names a vertex, edge or face the mesh does not have.
    pub fn distances(&mut self, sources: &[SurfacePoint]) -> DistanceField {
        self.run
            .solve(&self.surface, sources, &[], Scope::Everywhere);
        DistanceField::new(self.run.distance.clone())
    }

    /// The same field as [`Self::distances`] in the same time, for far less memory: the
    /// windows of each edge are released as soon as the front has passed it, so memory
    /// follows the length of the front instead of the area of the surface (on a 40k-vertex
    /// sphere one window in 40 is held at once). Nothing is left for [`Self::distance_at`]
    /// and [`Self::path`] (they panic until the next run that keeps its windows).
    ///
    /// # Panics
    /// As [`Self::distances`].
    ///
    /// # Example
    /// ```
    /// use trimetric::{geodesic::exact::ExactSolver, shapes, SurfacePoint};
    /// let mesh = shapes::icosphere(1.0, 4);
    /// let mut solver = ExactSolver::new(&mesh)?;
    /// let kept = solver.distances(&[SurfacePoint::Vertex(0)]);
    /// let all_windows = solver.peak_windows();
    /// let lean = solver.vertex_distances(&[SurfacePoint::Vertex(0)]);
    /// assert!(solver.peak_windows() < all_windows / 2);
    /// for v in 0..mesh.vertex_count() as u32 {
    ///     assert!((lean.get(v).unwrap() - kept.get(v).unwrap()).abs() < 1e-12);
    /// }
    /// # Ok::<(), trimetric::Error>(())
    /// ```
    pub fn vertex_distances(&mut self, sources: &[SurfacePoint]) -> DistanceField {
        self.run
            .solve(&self.surface, sources, &[], Scope::VertexDistances);
        DistanceField::new(self.run.distance.clone())
    }

    /// The largest number of windows (48 bytes each) held at once during the last run: the
    /// memory it needed beyond the mesh.
    pub fn peak_windows(&self) -> usize {
        self.run.peak_windows
    }

    /// The exact distances at `targets` with as little work as possible: the run stops as
    /// soon as they are final, and windows go only where a shortest path to a target can
    /// run, the points `p` with `|p − s| + |p − t| ≤ U` (nearest source `s` and target `t`,
    /// `U` the longest edge-path distance from a source to a target, an upper bound of the
    /// geodesics). The field holds the vertices whose distance is exact: final, with
    /// `d(v) + |v − t| ≤ U`; the others are reported unreachable. Also returns the
    /// fraction of vertices the run reached, a measure of the work saved. Afterwards
    /// [`Self::distance_at`] and [`Self::path`] are exact at the targets and at every point
    /// `p` with `d(p) + |p − t| ≤ U` (which holds along the paths to the targets).
    ///
    /// # Example
    /// ```
    /// use trimetric::{geodesic::exact::ExactSolver, shapes, SurfacePoint};
    /// let mesh = shapes::plane_grid(40, 40, 1.0, 1.0);
    /// let mut solver = ExactSolver::new(&mesh)?;
    /// let (field, touched) =
    ///     solver.distances_until(&[SurfacePoint::Vertex(820)], &[SurfacePoint::Vertex(822)]);
    /// assert!((field.get(822).unwrap() - 0.05).abs() < 1e-12);
    /// assert!(touched < 0.1);
    /// # Ok::<(), trimetric::Error>(())
    /// ```
    pub fn distances_until(
        &mut self,
        sources: &[SurfacePoint],
        targets: &[SurfacePoint],
    ) -> (DistanceField, f64) {
        let region = self.region_between(sources, targets);
        let (field, touched) = self.distances_within(sources, targets, region);
        let vertices = self.surface.mesh.vertex_count().max(1);
        (field, touched as f64 / vertices as f64)
    }

    /// [`Self::distances_until`] with the region given; returns the number of vertices
    /// reached.
    fn distances_within(
        &mut self,
        sources: &[SurfacePoint],
        targets: &[SurfacePoint],
        region: Region,
    ) -> (DistanceField, usize) {
        let final_up_to = self
            .run
            .solve(&self.surface, sources, targets, Scope::Within(region));
        let distances = self.run.proven_distances(&self.surface, final_up_to);
        (
            DistanceField::new(distances),
            self.run.touched_vertex_count(),
        )
    }

    /// Where shortest paths from `sources` to `targets` can run, bounded by the longest
    /// edge path from a source to a target.
    fn region_between(&self, sources: &[SurfacePoint], targets: &[SurfacePoint]) -> Region {
        let mesh = self.surface.mesh;
        let graph = self.graph.get_or_init(|| EdgeGraph::new(mesh));
        Region::between(mesh, graph, sources, targets)
    }

    /// The exact distance at any surface point from the windows of the last run (not an
    /// interpolation of vertex values), or `None` when no source reaches it.
    ///
    /// # Example
    /// ```
    /// use trimetric::{geodesic::exact::ExactSolver, shapes, SurfacePoint};
    /// let mesh = shapes::plane_grid(4, 4, 1.0, 1.0);
    /// let mut solver = ExactSolver::new(&mesh)?;
    /// solver.distances(&[SurfacePoint::Vertex(0)]);
    /// // The middle of the face between (−0.5, −0.5), (−0.25, −0.5) and (−0.25, −0.25).
    /// let p = SurfacePoint::Face { face: 0, bary: [1.0 / 3.0; 3] };
    /// let exact = (1f64 / 6.0).hypot(1.0 / 12.0);
    /// assert!((solver.distance_at(p).unwrap() - exact).abs() < 1e-12);
    /// # Ok::<(), trimetric::Error>(())
    /// ```
    ///
    /// # Panics
    /// After [`Self::vertex_distances`], which keeps no windows.
    pub fn distance_at(&self, p: SurfacePoint) -> Option<f64> {
        self.assert_windows_kept();
        self.run.distance_at(&self.surface, p)
    }

    /// The shortest path from `target` back to its nearest source of the last run: the
    /// target first, then an [`SurfacePoint::Edge`] point at every edge crossing and a
    /// [`SurfacePoint::Vertex`] where the path passes through a vertex (a saddle or a
    /// boundary corner), and the source last. Consecutive points share a face. `None` when
    /// no source reaches the target.
    ///
    /// # Panics
    /// After [`Self::vertex_distances`], which keeps no windows.
    pub fn path(&self, target: SurfacePoint) -> Option<SurfacePath> {
        self.assert_windows_kept();
        self.run.path(&self.surface, target)
    }

    fn assert_windows_kept(&self) {
        assert!(
            !self.run.released(),
            "the last run (vertex_distances) kept no windows: run distances first"
        );
    }
}

/// What [`point_to_point`] finds.
#[derive(Clone, Debug)]
pub struct PointToPoint {
    /// Exact distances at the vertices where they are proven (as
    /// [`ExactSolver::distances_until`]); the others are unreachable.
    pub field: DistanceField,
    /// The exact distance at each target (`None`: no source reaches it).
    pub distances: Vec<Option<f64>>,
    /// The shortest path from each target back to its nearest source (as
    /// [`ExactSolver::path`]).
    pub paths: Vec<Option<SurfacePath>>,
    /// The fraction of the mesh's vertices the run reached.
    pub touched_fraction: f64,
}

/// Exact distances and shortest paths from `sources` to `targets`, computed on the part of
/// the mesh where a shortest path can run: the faces within reach of the points `p` with
/// `|p − s| + |p − t| ≤ U` (see [`ExactSolver::distances_until`]). Setting up the exact
/// method costs time in proportion to the mesh it runs on, so on a large mesh this is much
/// faster than [`ExactSolver::new`] followed by [`ExactSolver::distances_until`], with the
/// same result (up to rounding): every shortest path to a target lies in the part. Where
/// the part would be most of the mesh, or a target cannot be reached, it runs on the whole
/// mesh.
///
/// # Errors
/// As [`ExactSolver::new`], for the part of the mesh it runs on.
///
/// # Example
/// ```
/// use trimetric::{geodesic::exact::point_to_point, shapes, SurfacePoint};
/// let mesh = shapes::plane_grid(60, 60, 1.0, 1.0);
/// let found = point_to_point(&mesh, &[SurfacePoint::Vertex(1830)], &[SurfacePoint::Vertex(1834)])?;
/// assert!((found.distances[0].unwrap() - 4.0 / 60.0).abs() < 1e-12);
/// assert!(found.touched_fraction < 0.05);
/// let path = found.paths[0].as_ref().unwrap();
/// assert_eq!(path.points.last(), Some(&SurfacePoint::Vertex(1830)));
/// # Ok::<(), trimetric::Error>(())
/// ```
pub fn point_to_point(
    mesh: &TriMesh,
    sources: &[SurfacePoint],
    targets: &[SurfacePoint],
) -> Result<PointToPoint> {
    let graph = EdgeGraph::new(mesh);
    let region = Region::between(mesh, &graph, sources, targets);
    let local = |part: &Part, points: &[SurfacePoint]| {
        points
            .iter()
            .map(|&p| part.point_in_part(mesh, p))
            .collect::<Option<Vec<_>>>()
    };
    let on_part = part_within(mesh, &region).and_then(|part| {
        let local_sources = local(&part, sources)?;
        let local_targets = local(&part, targets)?;
        Some((part, local_sources, local_targets))
    });
    let Some((part, local_sources, local_targets)) = on_part else {
        return point_to_point_on_whole_mesh(mesh, sources, targets, region);
    };
    let mut solver = ExactSolver::new(part.mesh())?;
    let (local_field, touched) = solver.distances_within(&local_sources, &local_targets, region);
    let mut field = vec![f64::INFINITY; mesh.vertex_count()];
    for (k, &v) in part.whole_vertices().iter().enumerate() {
        field[v as usize] = local_field.get(k as u32).unwrap_or(f64::INFINITY);
    }
    let paths = targets
        .iter()
        .zip(&local_targets)
        .map(|(&t, &local)| {
            let path = solver.path(local)?;
            Some(path_in_whole(mesh, &part, path, t, sources, &local_sources))
        })
        .collect();
    Ok(PointToPoint {
        field: DistanceField::new(field),
        distances: local_targets
            .iter()
            .map(|&t| solver.distance_at(t))
            .collect(),
        paths,
        touched_fraction: touched as f64 / mesh.vertex_count().max(1) as f64,
    })
}

/// [`point_to_point`] where no part is worth cutting out.
fn point_to_point_on_whole_mesh(
    mesh: &TriMesh,
    sources: &[SurfacePoint],
    targets: &[SurfacePoint],
    region: Region,
) -> Result<PointToPoint> {
    let mut solver = ExactSolver::new(mesh)?;
    let (field, touched) = solver.distances_within(sources, targets, region);
    Ok(PointToPoint {
        field,
        distances: targets.iter().map(|&t| solver.distance_at(t)).collect(),
        paths: targets.iter().map(|&t| solver.path(t)).collect(),
        touched_fraction: touched as f64 / mesh.vertex_count().max(1) as f64,
    })
}

/// A path found on `part` in the whole mesh's numbering, its ends as the caller gave them
/// (`target`, and the source among `sources` whose part point it ends at).
fn path_in_whole(
    mesh: &TriMesh,
    part: &Part,
    path: SurfacePath,
    target: SurfacePoint,
    sources: &[SurfacePoint],
    local_sources: &[SurfacePoint],
) -> SurfacePath {
    let mut points: Vec<SurfacePoint> = path
        .points
        .iter()
        .map(|&p| part.point_in_whole(mesh, p))
        .collect();
    if let Some(first) = points.first_mut() {
        *first = target;
    }
    let source = path
        .points
        .last()
        .and_then(|end| local_sources.iter().position(|s| s == end));
    if let (Some(i), Some(last)) = (source, points.last_mut()) {
        *last = sources[i];
    }
    SurfacePath { points }
}

/// The part of `mesh` holding every face that comes within `region`, or `None` when that is
/// most of the mesh (running on the whole mesh is then cheaper than copying it).
fn part_within(mesh: &TriMesh, region: &Region) -> Option<Part> {
    let conn = mesh.connectivity();
    let longest = mesh.longest_edge_length();
    // A face that meets the region has its corners within one edge length of a point of it.
    let near: Vec<u32> = (0..mesh.vertex_count() as u32)
        .filter(|&v| !conn.is_unused_vertex(v) && region.within(mesh.position(v), 2.0 * longest))
        .collect();
    if 2 * near.len() > mesh.vertex_count() {
        return None;
    }
    Part::new(mesh, &near).ok()
}

/// The exact distance field from `sources` on `mesh` in one call (see [`ExactSolver`]).
///
/// # Errors
/// As [`ExactSolver::new`].
///
/// # Example
/// ```
/// use trimetric::{geodesic::exact::exact_distances, shapes, SurfacePoint};
/// let mesh = shapes::cylinder(1.0, 2.0, 64, 8);
/// let field = exact_distances(&mesh, &[SurfacePoint::Vertex(0)])?;
/// assert_eq!(field.unreachable_count(), 0);
/// # Ok::<(), trimetric::Error>(())
/// ```
pub fn exact_distances(mesh: &TriMesh, sources: &[SurfacePoint]) -> Result<DistanceField> {
    Ok(ExactSolver::new(mesh)?.vertex_distances(sources))
}
