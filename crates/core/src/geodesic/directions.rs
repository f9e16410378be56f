//! The paper's main contribution (§2.2): the potential with **large sets of admissible
//! directions**.
//!
//! At a vertex `s` the admissible directions `l` end on the edges of its ring cluster of order
//! `k` ([`crate::mesh::ClusterBuilder`]); the potential at an end point `p(t)` of edge `(a, b)`
//! is the linear interpolation of `d(a)` and `d(b)`:
//!
//! `d(s) = min over cluster edges (a, b), t ∈ [0, 1] of { (1 − t) d(a) + t d(b) + |l(t)| }`.
//!
//! This is a semi-Lagrangian (Hopf–Lax) update of the eikonal equation `|∇d| = 1`. The paper
//! samples `t` at a finite number of directions per edge; we also offer the limit of
//! infinitely many directions, computed in closed form (the function of `t` is convex, and its
//! minimiser solves `δ + (x − x_s)/√((x − x_s)² + h²) = 0` with `δ` the slope of `d` along the
//! edge), which is both faster and more accurate.
//!
//! **Directions are measured on the surface.** In the paper `|l|` is the 3-D chord from `s`
//! to `p(t)`. Beyond the faces around `s` the chord leaves the surface: across a crease, a
//! fold or a coarse, strongly curved patch it is shorter than any way along the surface, and
//! the potential fell below the exact distance (from vertex 0, k = 2, worst vertex: fandisk
//! −5.5%, facefuns_f26 −6.2%, demosthenes −6.8%). Here `|l|` is the length of the straight
//! line in the unfolding of the faces between `s` and `p(t)`: the surface's own distance,
//! equal to the chord inside one face and on flat patches. The light from `s` is carried face
//! by face across the cluster (the beam geometry of window propagation); what of each cluster
//! edge it reaches is that edge's *view* from `s`. Parts of edges it cannot reach straight
//! (behind a vertex, across a hole) are reached through the potential of the vertices they
//! hide behind. Every candidate is then a real surface path plus an interpolated potential;
//! the worst vertices above became −1.1%, −0.29% and −0.85%, and k = 3 is now the most
//! accurate order on real meshes too (`examples/geodesic_accuracy.rs`).
//!
//! The fixed point of the paper's iteration is computed by one label-correcting sweep in order
//! of increasing potential (Dijkstra-like, with re-insertion when a value improves, and
//! Dijkstra's shortcut only where it provably changes nothing), which touches each vertex a
//! few times instead of iterating over the whole mesh until convergence.
//! [`DirectionSolver::fixed_point_residual`] checks that the result is that fixed point.
//!
//! Paths are traced back from the target by the same minimisation at arbitrary surface
//! points, over the faces around the current point, so the path crosses faces (see
//! [`DirectionSolver::trace`]).

use rayon::prelude::*;

use crate::geodesic::beam::{apex_in_frame, Beam, SideLight, P2};
use crate::geodesic::edge::seed_vertices;
use crate::geodesic::queue::RadixQueue;
use crate::geodesic::{DistanceField, SurfacePath};
use crate::math::Vec3;
use crate::mesh::{ClusterBuilder, Connectivity, Part, RingCluster, TriMesh};
use crate::surface_point::SurfacePoint;

/// Options of the direction method. The defaults are the paper's recommended setting with
/// the continuous limit of the direction set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionOptions {
    /// Order of the ring cluster whose edges the directions end on (1..=3; default 2).
    pub rings: u8,
    /// Directions per cluster edge: `None` minimises over the whole edge in closed form
    /// (the limit of infinitely many directions, default); `Some(n)` samples `n + 1` equally
    /// spaced end points including both vertices, as in the paper.
    pub directions_per_edge: Option<u32>,
    /// Radius, in mean edge lengths, around the sources inside which the potential starts
    /// from the exact polyhedral distance ([`crate::geodesic::exact`]) instead of being
    /// propagated (default 6; 0 is the paper's start from the sources alone). Close to a
    /// point source the distance is a cone that linear interpolation resolves badly; starting
    /// exactly there removes the largest errors: measured on the 40k icosphere the max
    /// relative error drops from 2.2% to 0.41% and the mean from 0.17% to 0.10%. The exact
    /// run covers only the part of the mesh around the sources; where the exact method
    /// rejects that part (non-manifold edges), the paper's start is used.
    pub exact_start: f64,
}

impl Default for DirectionOptions {
    fn default() -> Self {
        DirectionOptions {
            rings: 2,
            directions_per_edge: None,
            exact_start: 6.0,
        }
    }
}

/// The direction method with its stencils (cluster edges of every vertex) precomputed.
#[derive(Clone, Debug)]
pub struct DirectionSolver<'a> {
    mesh: &'a TriMesh,
    /// Vertices the solver works on (`None`: all).
    region: Option<Vec<bool>>,
    options: DirectionOptions,
    edge_ends: Vec<[u32; 2]>,
    edge_lengths: Vec<EdgeLength>,
    longest_edge: f64,
    /// The mesh's mean edge length, the unit of [`DirectionOptions::exact_start`].
    mean_edge: f64,
    /// For each edge, the vertices that see it in their clusters (CSR), one entry per
    /// [`View`] (a vertex may see an edge along two ways round a vertex).
    dependent_offsets: Vec<u32>,
    dependents: Vec<u32>,
    /// What each entry of `dependents` sees of its edge.
    views: Vec<View>,
    /// The distance from each entry of `dependents` to the part of the edge it sees, rounded
    /// down: with the smaller end value it bounds the entry's candidate from below.
    gaps: Vec<f32>,
    /// Edges incident to each vertex (CSR), to find what a settled vertex changes.
    incident_offsets: Vec<u32>,
    incident: Vec<u32>,
}

/// What the centre `s` of a cluster sees of one cluster edge: the part `[lo, hi]` of the edge
/// reached by straight lines in the unfolding of the faces between them, with `s` unfolded to
/// `foot` along the edge's line (from its first vertex) and `height` off it. All in units of
/// the edge's length. The ends of the part are `f32` (24 bytes a view): they only decide
/// which points count as seen, to a relative 2⁻²⁴, while the length of every direction comes
/// from `foot` and `height` in full precision (so on flat patches it is the chord exactly).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct View {
    foot: f64,
    height: f64,
    lo: f32,
    hi: f32,
}

impl View {
    /// The whole edge `ab` seen straight from `s` (in 3-D, as inside one face).
    fn straight(s: Vec3, a: Vec3, b: Vec3, length: EdgeLength) -> View {
        let (q, e) = (s - a, b - a);
        let scale = length.inverse * length.inverse;
        View {
            foot: q.dot(e) * scale,
            height: q.cross(e).norm() * scale,
            lo: 0.0,
            hi: 1.0,
        }
    }

    /// The part of the edge seen, `[lo, hi]`.
    fn seen(&self) -> [f64; 2] {
        [self.lo.into(), self.hi.into()]
    }

    /// The length of the direction to the point `t` of the edge.
    #[inline]
    fn reach(&self, t: f64, length: f64) -> f64 {
        let dx = t - self.foot;
        length * (dx * dx + self.height * self.height).sqrt()
    }

    /// The distance from the centre to the part of the edge it sees, rounded down to `f32`.
    fn gap(&self, length: f64) -> f32 {
        let [lo, hi] = self.seen();
        let gap = self.reach(self.foot.clamp(lo, hi), length);
        // Rounding to nearest moves by at most 2⁻²⁴ relative; shrinking first keeps it below.
        (gap * (1.0 - 1e-6)) as f32
    }
}

/// A cluster of more than this many views per face is cut short (a guard: light crosses
/// each face a few times at most, unless it winds round a needle-sharp vertex).
const MAX_VIEWS_PER_FACE: usize = 32;

/// What the unfolding of faces needs of the mesh.
struct Unfolding<'m> {
    mesh: &'m TriMesh,
    lengths: &'m [EdgeLength],
    /// The third corner of each half-edge's face in the half-edge's frame.
    apex: Vec<P2>,
}

impl<'m> Unfolding<'m> {
    fn new(mesh: &'m TriMesh, lengths: &'m [EdgeLength]) -> Self {
        let conn = mesh.connectivity();
        let apex = (0..conn.halfedge_count() as u32)
            .into_par_iter()
            .map(|h| apex_in_frame(mesh, conn, h))
            .collect();
        Unfolding {
            mesh,
            lengths,
            apex,
        }
    }

    /// The views of `v` over its cluster (the one `builder` built last, of `faces` faces),
    /// without the spokes `(v, w)`: along a spoke the potential is linear in `t`, so it offers
    /// only `d(v)` or `d(w) + |v − w|`, and the rim edge `(w, w')` of a face `(v, w, w')`
    /// offers the latter too. The light from `v` through the rim edge of each face at `v` is
    /// carried across the cluster's faces (not back into the faces at `v`, and not across
    /// boundary, non-manifold or inconsistently oriented edges); every edge it falls on is
    /// seen.
    fn cluster_views(
        &self,
        v: u32,
        builder: &ClusterBuilder,
        faces: usize,
        out: &mut Vec<(u32, View)>,
        stack: &mut Vec<(u32, SideLight)>,
    ) {
        let conn = self.mesh.connectivity();
        let length = |h: u32| conn.edge(h).map(|e| self.lengths[e as usize].value);
        out.clear();
        stack.clear();
        for &h in conn.outgoing(v) {
            let rim = conn.next(h);
            if let Some(len) = length(rim) {
                let src = self.apex[rim as usize];
                stack.push((
                    rim,
                    SideLight {
                        src,
                        lo: 0.0,
                        hi: len,
                    },
                ));
            }
        }
        while let Some((g, light)) = stack.pop() {
            let (Some(e), Some(len)) = (conn.edge(g), length(g)) else {
                continue;
            };
            if len == 0.0 {
                continue;
            }
            out.push((e, view_on_edge(conn, g, e, len, &light)));
            if out.len() > MAX_VIEWS_PER_FACE * faces {
                break;
            }
            let Some(t) = conn.twin(g) else {
                continue;
            };
            let face = conn.face(t);
            let corners = [t, conn.next(t), conn.prev(t)].map(|k| conn.origin(k));
            if !builder.has_face(face) || corners.contains(&v) {
                continue;
            }
            let beam = Beam {
                src: [len - light.src[0], -light.src[1]],
                lo: len - light.hi,
                hi: len - light.lo,
                sigma: 0.0,
            };
            let c = self.apex[t as usize];
            if beam.src[1] >= 0.0 || c[1] <= 0.0 {
                continue; // the centre on the edge's line, or a flat face: no light enters
            }
            let sides = [conn.prev(t), conn.next(t)];
            let (Some(before), Some(after)) = (length(sides[0]), length(sides[1])) else {
                continue;
            };
            let lights = beam.sides(len, c, beam.through(c), [before, after]);
            for (side, light) in sides.into_iter().zip(lights) {
                if let Some(light) = light {
                    stack.push((side, light));
                }
            }
        }
    }
}

/// The light on half-edge `g` (of edge `e`, length `len`; source in `g`'s frame) as a view
/// of `e` in the frame of the edge's first vertex.
fn view_on_edge(conn: &Connectivity, g: u32, e: u32, len: f64, light: &SideLight) -> View {
    let forward = conn.origin(g) == conn.edge_vertices(e)[0];
    let (foot, lo, hi) = if forward {
        (light.src[0], light.lo, light.hi)
    } else {
        (len - light.src[0], len - light.hi, len - light.lo)
    };
    let fraction = |x: f64| x / len;
    View {
        foot: fraction(foot),
        height: fraction(light.src[1].abs()),
        lo: fraction(lo).clamp(0.0, 1.0) as f32,
        hi: fraction(hi).clamp(0.0, 1.0) as f32,
    }
}

/// The views of every vertex grouped by edge: the offsets of each edge's entries, and for
/// each entry its vertex, its view and its gap. One pass into the final arrays: on a machine
/// where first touching memory is slow, every intermediate copy of millions of views shows.
fn group_by_edge(
    per_vertex: &[Vec<(u32, View)>],
    lengths: &[EdgeLength],
) -> (Vec<u32>, Vec<u32>, Vec<View>, Vec<f32>) {
    let mut offsets = vec![0u32; lengths.len() + 1];
    for &(e, _) in per_vertex.iter().flatten() {
        offsets[e as usize + 1] += 1;
    }
    for e in 0..lengths.len() {
        offsets[e + 1] += offsets[e];
    }
    let total = offsets[lengths.len()] as usize;
    let mut fill = offsets.clone();
    let (mut vertices, mut views, mut gaps) = (
        vec![0; total],
        vec![View::default(); total],
        vec![0.0; total],
    );
    for (v, list) in per_vertex.iter().enumerate() {
        for &(e, view) in list {
            let slot = &mut fill[e as usize];
            let k = *slot as usize;
            *slot += 1;
            vertices[k] = v as u32;
            views[k] = view;
            gaps[k] = view.gap(lengths[e as usize].value);
        }
    }
    (offsets, vertices, views, gaps)
}

/// The inverse of a CSR relation from `0..rows` to `0..columns`.
fn invert(offsets: &[u32], entries: &[u32], columns: usize) -> (Vec<u32>, Vec<u32>) {
    let mut counts = vec![0u32; columns + 1];
    for &c in entries {
        counts[c as usize + 1] += 1;
    }
    for c in 0..columns {
        counts[c + 1] += counts[c];
    }
    let mut fill = counts.clone();
    let mut out = vec![0u32; entries.len()];
    for row in 0..offsets.len() - 1 {
        for &c in &entries[offsets[row] as usize..offsets[row + 1] as usize] {
            out[fill[c as usize] as usize] = row as u32;
            fill[c as usize] += 1;
        }
    }
    (counts, out)
}

fn range(offsets: &[u32], i: u32) -> std::ops::Range<usize> {
    offsets[i as usize] as usize..offsets[i as usize + 1] as usize
}

/// Exact distances from `sources` at `targets`, computed on the part of `mesh` on the
/// vertices `part` (which must hold the sources' faces); targets outside the part or not
/// reached inside it get none, and so do all when the exact method rejects the part.
fn exact_on_part(
    mesh: &TriMesh,
    part: &[u32],
    sources: &[SurfacePoint],
    targets: &[u32],
) -> Vec<(u32, f64)> {
    let Ok(part) = Part::new(mesh, part) else {
        return Vec::new();
    };
    let Some(local_sources) = sources
        .iter()
        .map(|&s| part.point_in_part(mesh, s))
        .collect::<Option<Vec<SurfacePoint>>>()
    else {
        return Vec::new();
    };
    let local_targets: Vec<SurfacePoint> = targets
        .iter()
        .filter_map(|&v| part.vertex_in_part(v).map(SurfacePoint::Vertex))
        .collect();
    let Ok(mut exact) = crate::geodesic::exact::ExactSolver::new(part.mesh()) else {
        return Vec::new();
    };
    let (field, _) = exact.distances_until(&local_sources, &local_targets);
    targets
        .iter()
        .filter_map(|&v| {
            part.vertex_in_part(v)
                .and_then(|k| field.get(k))
                .map(|d| (v, d))
        })
        .collect()
}

/// An edge's length and its inverse, kept per edge for the minimisation.
#[derive(Clone, Copy, Debug)]
struct EdgeLength {
    value: f64,
    inverse: f64,
}

impl EdgeLength {
    fn of(value: f64) -> Self {
        EdgeLength {
            value,
            inverse: 1.0 / value,
        }
    }
}

/// The length of every edge of `mesh`.
fn edge_lengths(mesh: &TriMesh) -> Vec<EdgeLength> {
    (0..mesh.connectivity().edge_count() as u32)
        .map(|e| EdgeLength::of(mesh.edge_length(e)))
        .collect()
}

/// Minimises `(1 − t) da + t db + |s − (a + t (b − a))|` over `t ∈ [0, 1]`; returns the value
/// and `t`. Infinite end values restrict the choice to the other end.
pub(crate) fn edge_minimum(
    s: Vec3,
    a: Vec3,
    b: Vec3,
    da: f64,
    db: f64,
    samples: Option<u32>,
) -> Option<(f64, f64)> {
    let length = EdgeLength::of(a.distance(b));
    if length.value == 0.0 {
        return [da, db]
            .into_iter()
            .filter(|d| d.is_finite())
            .reduce(f64::min)
            .map(|d| (d + s.distance(a), 0.0));
    }
    minimum_in_view(View::straight(s, a, b, length), length, [da, db], samples)
}

/// Minimises `(1 − t) da + t db + |l(t)|` over the part `t ∈ [lo, hi]` of an edge (of
/// positive length) that `view` sees, with `|l(t)|` the length of the direction to `t`;
/// returns the value and `t`. An infinite end value allows only the other end, if seen.
#[inline]
fn minimum_in_view(
    view: View,
    length: EdgeLength,
    [da, db]: [f64; 2],
    samples: Option<u32>,
) -> Option<(f64, f64)> {
    let at = |t: f64| value_at(view, length, [da, db], t);
    let [lo, hi] = view.seen();
    match (da.is_finite(), db.is_finite()) {
        (false, false) => return None,
        (true, false) => return (lo == 0.0).then(|| (da + view.reach(0.0, length.value), 0.0)),
        (false, true) => return (hi == 1.0).then(|| (db + view.reach(1.0, length.value), 1.0)),
        _ => {}
    }
    if let Some(n) = samples {
        let n = n.max(1);
        return (0..=n)
            .map(|i| f64::from(i) / f64::from(n))
            .filter(|&t| t >= lo && t <= hi)
            .map(at)
            .min_by(|x, y| x.0.total_cmp(&y.0));
    }
    Some(continuous_minimum(view, length, [da, db]))
}

/// The interpolated potential at `t` plus the length of the direction there, and `t`.
#[inline(always)]
fn value_at(view: View, length: EdgeLength, [da, db]: [f64; 2], t: f64) -> (f64, f64) {
    (da + t * (db - da) + view.reach(t, length.value), t)
}

/// [`minimum_in_view`] over all directions (finite ends). With `x` the position along the
/// edge, `x_s` and `h` the foot and height of the unfolded centre, and `δ` the slope of the
/// potential, the minimiser is `x = x_s − δ h / √(1 − δ²)` when `|δ| < 1`, where the value is
/// `d(a) + δ x_s + h √(1 − δ²)`; otherwise, or when `x` leaves the part seen, it is an end of
/// that part (the function is convex).
#[inline]
fn continuous_minimum(view: View, length: EdgeLength, [da, db]: [f64; 2]) -> (f64, f64) {
    let at = |t: f64| value_at(view, length, [da, db], t);
    let slope = (db - da) * length.inverse;
    let [lo, hi] = view.seen();
    if slope >= 1.0 {
        return at(lo);
    }
    if slope <= -1.0 {
        return at(hi);
    }
    let (xs, h) = (view.foot * length.value, view.height * length.value);
    let c = (1.0 - slope * slope).sqrt();
    // x < lo or x > hi, multiplied through by c > 0.
    let offset = slope * h;
    if offset > (xs - lo * length.value) * c {
        return at(lo);
    }
    if offset < (xs - hi * length.value) * c {
        return at(hi);
    }
    let x = xs - offset / c;
    (da + slope * xs + h * c, x * length.inverse)
}

impl<'a> DirectionSolver<'a> {
    /// Precomputes the cluster edges of every vertex (in parallel).
    pub fn new(mesh: &'a TriMesh, options: DirectionOptions) -> Self {
        Self::build(mesh, options, None)
    }

    /// A solver that only works on the vertices where `active` is true (others stay
    /// unreachable): the paper's restriction of the region to where a path can run. Only
    /// those vertices' stencils are built.
    pub fn in_region(mesh: &'a TriMesh, options: DirectionOptions, active: Vec<bool>) -> Self {
        Self::build(mesh, options, Some(active))
    }

    fn build(mesh: &'a TriMesh, options: DirectionOptions, region: Option<Vec<bool>>) -> Self {
        let conn = mesh.connectivity();
        let rings = options.rings.clamp(1, 3);
        let active = |v: u32| region.as_ref().is_none_or(|a| a[v as usize]);
        let edge_ends: Vec<[u32; 2]> = (0..conn.edge_count() as u32)
            .map(|e| conn.edge_vertices(e))
            .collect();
        let edge_lengths = edge_lengths(mesh);
        let unfolding = Unfolding::new(mesh, &edge_lengths);
        let per_vertex: Vec<Vec<(u32, View)>> = (0..mesh.vertex_count() as u32)
            .into_par_iter()
            // Each job starts a builder with mesh-sized stamps: few, long jobs.
            .with_min_len(1024)
            .map_init(
                || {
                    let cluster = RingCluster::default();
                    (ClusterBuilder::new(conn), cluster, Vec::new(), Vec::new())
                },
                |(builder, cluster, views, stack), v| {
                    if !active(v) {
                        return Vec::new();
                    }
                    builder.build(conn, v, rings, cluster);
                    unfolding.cluster_views(v, builder, cluster.faces.len(), views, stack);
                    views.clone()
                },
            )
            .collect();
        let (dependent_offsets, dependents, views, gaps) =
            group_by_edge(&per_vertex, &edge_lengths);
        drop(per_vertex);
        let longest_edge = edge_lengths.iter().map(|l| l.value).fold(0.0, f64::max);
        let (incident_offsets, incident) = {
            let flat: Vec<u32> = edge_ends.iter().flatten().copied().collect();
            let pairs: Vec<u32> = (0..=flat.len() as u32).step_by(2).collect();
            // Rows are edges with two entries each; invert to vertex -> edges.
            invert(&pairs, &flat, mesh.vertex_count())
        };
        DirectionSolver {
            mesh,
            region,
            options: DirectionOptions { rings, ..options },
            edge_ends,
            edge_lengths,
            longest_edge,
            mean_edge: mesh.mean_edge_length(),
            dependent_offsets,
            dependents,
            views,
            gaps,
            incident_offsets,
            incident,
        }
    }

    /// The options in use.
    pub fn options(&self) -> DirectionOptions {
        self.options
    }

    /// Best value for the vertex of entry `k` of `dependents` from its view of edge `e`,
    /// whose ends have the potentials `ends`.
    fn update(&self, k: usize, e: u32, ends: [f64; 2]) -> Option<f64> {
        minimum_in_view(
            self.views[k],
            self.edge_lengths[e as usize],
            ends,
            self.options.directions_per_edge,
        )
        .map(|(value, _)| value)
    }

    /// The potential from the sources at every vertex.
    ///
    /// ```
    /// use trimetric::geodesic::directions::{DirectionOptions, DirectionSolver};
    /// use trimetric::{shapes, SurfacePoint};
    /// let mesh = shapes::perturbed_plane_grid(30, 30, 1.0, 1.0, 0.3, 7);
    /// let solver = DirectionSolver::new(&mesh, DirectionOptions::default());
    /// let d = solver.distances(&[SurfacePoint::Vertex(0)]);
    /// let far = (mesh.vertex_count() - 1) as u32;
    /// let straight = mesh.position(0).distance(mesh.position(far));
    /// assert!((d.get(far).unwrap() - straight).abs() < 0.01 * straight);
    /// ```
    pub fn distances(&self, sources: &[SurfacePoint]) -> DistanceField {
        self.solve(sources)
    }

    fn solve(&self, sources: &[SurfacePoint]) -> DistanceField {
        let n = self.mesh.vertex_count();
        let mut dist = vec![f64::INFINITY; n];
        let mut queue = RadixQueue::default();
        for (v, d) in seed_vertices(self.mesh, sources) {
            if d < dist[v as usize] {
                dist[v as usize] = d;
                queue.push(d, (v, d));
            }
        }
        let start = self.exact_start(sources);
        for &(v, d) in &start {
            dist[v as usize] = d;
            queue.push(d, (v, d));
        }
        let mut active: Vec<bool> = match &self.region {
            Some(region) => region.clone(),
            None => vec![true; n],
        };
        for &(v, _) in &start {
            active[v as usize] = false;
        }
        self.propagate(&mut dist, &mut queue, &active);
        DistanceField::new(dist)
    }

    /// Exact distances at the vertices within [`DirectionOptions::exact_start`] mean edge
    /// lengths `R` (in space) of a source (empty when disabled or when the exact method
    /// rejects the mesh around the sources). A path of length `≤ L` stays within `L` of its
    /// source, on faces whose corners are within `L` plus the longest edge, so the exact run
    /// needs only that part of the mesh: first `L = 2R`, doubled until every one of those
    /// vertices is found within `L` (across a fold or a slit the way can be much longer than
    /// the chord; a vertex on another piece of the mesh takes the whole mesh).
    fn exact_start(&self, sources: &[SurfacePoint]) -> Vec<(u32, f64)> {
        let radius = self.options.exact_start * self.mean_edge;
        let near = self.near_sources(sources, radius);
        if near.is_empty() {
            return Vec::new();
        }
        let span = self.mesh.bounding_box().map_or(0.0, |b| b.diagonal());
        let mut length = 2.0 * radius;
        loop {
            let reach = length + self.longest_edge;
            let part = self.vertices_within(sources, reach);
            let found = exact_on_part(self.mesh, &part, sources, &near);
            let proven = found.len() == near.len() && found.iter().all(|&(_, d)| d <= length);
            if proven || reach > span {
                return found;
            }
            length *= 2.0;
        }
    }

    /// Active vertices closer than `radius` (in space) to a source.
    fn near_sources(&self, sources: &[SurfacePoint], radius: f64) -> Vec<u32> {
        if radius <= 0.0 {
            return Vec::new();
        }
        let mut near = self.vertices_within(sources, radius);
        near.retain(|&v| self.is_in_region(v));
        near
    }

    /// Vertices that belong to a face and lie closer than `radius` (in space) to a source.
    fn vertices_within(&self, sources: &[SurfacePoint], radius: f64) -> Vec<u32> {
        let conn = self.mesh.connectivity();
        let points: Vec<Vec3> = sources.iter().map(|s| s.position(self.mesh)).collect();
        (0..self.mesh.vertex_count() as u32)
            .filter(|&v| !conn.is_unused_vertex(v))
            .filter(|&v| {
                points
                    .iter()
                    .any(|p| p.distance(self.mesh.position(v)) < radius)
            })
            .collect()
    }

    /// Pops vertices in order of potential and updates the vertices whose clusters contain an
    /// edge at the popped vertex, re-inserting a vertex whenever its value drops, until the
    /// queue is empty; the result is the fixed point of the paper's iteration.
    ///
    /// An edge is minimised over only once both of its ends have been popped; until then its
    /// dependents wait, and the popped end `u` only offers the other end `w` its value along
    /// the edge, `d(u) + |w − u|` (Dijkstra's step: the end of the spoke, which the rim edges
    /// of `w`'s cluster at `u` also offer, so it is one of the paper's candidates; it gives
    /// every vertex next to the front a key). An edge whose other end lies outside the region
    /// is never completed: its minimum is its end `u`, offered to its dependents that see `u`
    /// at once as `d(u) + |l|`. An edge's candidate for `v` is at least its smaller end value
    /// plus the length of the shortest direction to it (the stored gap), so where that bound is
    /// not below `d(v)`
    /// the edge is skipped: it cannot lower `v` now, nor later, since values only drop (this is
    /// Dijkstra's shortcut where it is safe). So every cluster edge is minimised for every
    /// dependent at the last pop of its later end, with both values final, or is proven unable
    /// to lower it, and no further sweep over the mesh is needed to reach the fixed point.
    /// Measured on the 40k icosphere (k = 2), this, the gaps, leaving out the spokes
    /// ([`Unfolding::cluster_views`]) and the local exact start took the solve from 197 to
    /// about 45 ms against minimising every edge at both pops and checking the fixed point
    /// afterwards, with the same values to the last bit.
    fn propagate(&self, dist: &mut [f64], queue: &mut RadixQueue<(u32, f64)>, active: &[bool]) {
        let mut popped = vec![false; dist.len()];
        while let Some((_, (u, key))) = queue.pop() {
            if key > dist[u as usize] {
                continue;
            }
            popped[u as usize] = true;
            for &e in &self.incident[range(&self.incident_offsets, u)] {
                let [a, b] = self.edge_ends[e as usize];
                let w = if a == u { b } else { a };
                let both = popped[w as usize];
                if !both && self.is_in_region(w) {
                    if active[w as usize] {
                        let candidate = key + self.edge_lengths[e as usize].value;
                        if candidate < dist[w as usize] {
                            dist[w as usize] = candidate;
                            queue.push(candidate, (w, candidate));
                        }
                    }
                    continue;
                }
                let ends = if !both {
                    // Only the popped end is known: the edge offers its dependents that end.
                    [a, b].map(|x| if x == u { key } else { f64::INFINITY })
                } else {
                    [dist[a as usize], dist[b as usize]]
                };
                let nearest = ends[0].min(ends[1]);
                for k in range(&self.dependent_offsets, e) {
                    let v = self.dependents[k];
                    let current = dist[v as usize];
                    if nearest + f64::from(self.gaps[k]) >= current || !active[v as usize] {
                        continue;
                    }
                    let Some(candidate) = self.update(k, e, ends) else {
                        continue;
                    };
                    if candidate < current && current - candidate > 1e-14 * candidate {
                        dist[v as usize] = candidate;
                        queue.push(candidate, (v, candidate));
                    }
                }
            }
        }
    }

    /// Whether `v` belongs to the solver's region (every vertex without one).
    fn is_in_region(&self, v: u32) -> bool {
        self.region.as_ref().is_none_or(|a| a[v as usize])
    }

    /// The paper's update at every vertex: the minimum of its value and what every edge of its
    /// cluster offers.
    fn stencil_minima(&self, dist: &[f64]) -> Vec<f64> {
        let mut best = dist.to_vec();
        for e in 0..self.edge_ends.len() as u32 {
            let ends = self.edge_ends[e as usize].map(|x| dist[x as usize]);
            for k in range(&self.dependent_offsets, e) {
                let v = self.dependents[k] as usize;
                if let Some(c) = self.update(k, e, ends) {
                    best[v] = best[v].min(c);
                }
            }
        }
        best
    }

    /// Largest decrease one more sweep of the paper's iteration would make at any vertex
    /// outside the exact start region of `sources` (0 at the fixed point, up to rounding).
    pub fn fixed_point_residual(&self, sources: &[SurfacePoint], field: &DistanceField) -> f64 {
        let dist = field.as_slice();
        let mut start = vec![false; self.mesh.vertex_count()];
        for (v, _) in self.exact_start(sources) {
            start[v as usize] = true;
        }
        let best = self.stencil_minima(dist);
        (0..self.mesh.vertex_count())
            .filter(|&v| dist[v].is_finite() && !start[v])
            .map(|v| dist[v] - best[v])
            .fold(0.0, f64::max)
    }

    /// Traces the path from `target` down the potential to the nearest source: at each point
    /// the same minimisation as the potential, over the edges of the faces around the point,
    /// so every step stays inside one face. Ends exactly at a source. `None` when the target
    /// is unreachable.
    pub fn trace(
        &self,
        field: &DistanceField,
        sources: &[SurfacePoint],
        target: SurfacePoint,
    ) -> Option<SurfacePath> {
        super::trace::trace_path(
            self.mesh,
            field,
            sources,
            target,
            self.options.directions_per_edge,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// A plane grid folded along x = 0 into a right angle (a CAD edge, as on fandisk): the
    /// chords of the paper's directions cut across it.
    fn folded_grid() -> TriMesh {
        let grid = shapes::plane_grid(16, 16, 2.0, 2.0);
        let (positions, faces) = grid.into_parts();
        let folded = positions
            .into_iter()
            .map(|p| Vec3::new(p.x, p.y, p.x.abs()))
            .collect();
        TriMesh::new(folded, faces).unwrap()
    }

    /// The views of every vertex, with the ends of their edges.
    fn all_views(mesh: &TriMesh, rings: u8) -> Vec<(u32, [u32; 2], View)> {
        let conn = mesh.connectivity();
        let lengths = edge_lengths(mesh);
        let unfolding = Unfolding::new(mesh, &lengths);
        let mut builder = ClusterBuilder::new(conn);
        let mut cluster = RingCluster::default();
        let (mut views, mut stack) = (Vec::new(), Vec::new());
        let mut all = Vec::new();
        for v in 0..mesh.vertex_count() as u32 {
            builder.build(conn, v, rings, &mut cluster);
            let faces = cluster.faces.len();
            unfolding.cluster_views(v, &builder, faces, &mut views, &mut stack);
            all.extend(
                views
                    .iter()
                    .map(|&(e, view)| (v, conn.edge_vertices(e), view)),
            );
        }
        all
    }

    #[test]
    fn directions_are_never_shorter_than_chords_and_equal_them_on_a_plane() {
        for (mesh, flat) in [
            (shapes::perturbed_plane_grid(12, 12, 1.0, 1.0, 0.3, 2), true),
            (shapes::jittered_sphere(1.0, 2, 0.3, 5), false),
            (folded_grid(), false),
        ] {
            let mut longer = 0;
            for rings in 1..=3 {
                for (v, [a, b], view) in all_views(&mesh, rings) {
                    let (pa, pb) = (mesh.position(a), mesh.position(b));
                    let length = pa.distance(pb);
                    let [lo, hi] = view.seen();
                    for t in [lo, 0.5 * (lo + hi), hi] {
                        let chord = mesh.position(v).distance(pa.lerp(pb, t));
                        let reach = view.reach(t, length);
                        assert!(reach >= chord * (1.0 - 1e-6), "{v}: {reach} < {chord}");
                        if flat {
                            assert!(
                                (reach - chord).abs() <= 1e-6 * chord,
                                "{v}: {reach} vs {chord}"
                            );
                        }
                        longer += usize::from(reach > (1.0 + 1e-4) * chord);
                    }
                }
            }
            assert_eq!(
                longer > 0,
                !flat,
                "{longer} directions longer than their chords"
            );
        }
    }

    #[test]
    fn a_convex_flat_cluster_sees_every_edge_whole() {
        let mesh = shapes::plane_grid(8, 8, 1.0, 1.0);
        let conn = mesh.connectivity();
        let centre = 4 * 9 + 4;
        let views = all_views(&mesh, 2);
        let mut builder = ClusterBuilder::new(conn);
        let mut cluster = RingCluster::default();
        builder.build(conn, centre, 2, &mut cluster);
        for &e in &cluster.edges {
            let ends = conn.edge_vertices(e);
            let [a, b, c] = [ends[0], ends[1], centre].map(|x| mesh.position(x));
            if ends.contains(&centre) || (b - a).cross(c - a).norm() < 1e-12 {
                continue; // a spoke, or an edge seen edge-on along the line through the centre
            }
            let mut parts: Vec<(f64, f64)> = views
                .iter()
                .filter(|&&(v, ab, _)| v == centre && ab == ends)
                .map(|(_, _, view)| view.seen().into())
                .collect();
            parts.sort_by(|x, y| x.0.total_cmp(&y.0));
            let mut covered = 0.0;
            for (lo, hi) in parts {
                assert!(lo <= covered + 1e-6, "edge {e}: gap at {covered}");
                covered = f64::max(covered, hi);
            }
            assert!(covered >= 1.0 - 1e-6, "edge {e} seen up to {covered}");
        }
    }

    #[test]
    fn across_a_sharp_fold_the_potential_keeps_to_the_surface() {
        // With the paper's chords the potential fell below the exact distance here by 8.4%
        // (k = 2) and 10.9% (k = 3), measured before the directions were unfolded.
        let mesh = folded_grid();
        let source = [SurfacePoint::Vertex(8 * 17 + 2)];
        let exact = crate::geodesic::exact::ExactSolver::new(&mesh)
            .unwrap()
            .distances(&source);
        for rings in 1..=3 {
            let options = DirectionOptions {
                rings,
                exact_start: 0.0,
                ..Default::default()
            };
            let field = DirectionSolver::new(&mesh, options).distances(&source);
            let lowest = (0..mesh.vertex_count() as u32)
                .filter(|&v| exact.get(v).unwrap() > 0.0)
                .map(|v| field.get(v).unwrap() / exact.get(v).unwrap() - 1.0)
                .fold(f64::INFINITY, f64::min);
            assert!(lowest > -0.005, "rings {rings}: {lowest}");
        }
    }

    #[test]
    fn the_exact_start_on_the_part_around_the_sources_equals_the_whole_mesh_run() {
        let mesh = shapes::jittered_sphere(1.0, 4, 0.3, 9);
        let solver = DirectionSolver::new(&mesh, DirectionOptions::default());
        let edge = mesh.connectivity().edge_count() as u32 / 3;
        for sources in [
            vec![SurfacePoint::Vertex(5)],
            vec![SurfacePoint::Edge { edge, t: 0.3 }],
            vec![
                SurfacePoint::Face {
                    face: 100,
                    bary: [0.2, 0.5, 0.3],
                },
                SurfacePoint::Vertex(2000),
            ],
        ] {
            let start = solver.exact_start(&sources);
            let whole = crate::geodesic::exact::ExactSolver::new(&mesh)
                .unwrap()
                .distances(&sources);
            let radius = DirectionOptions::default().exact_start * mesh.mean_edge_length();
            assert_eq!(start.len(), solver.near_sources(&sources, radius).len());
            assert!(start.len() > 20 * sources.len(), "{}", start.len());
            for (v, d) in start {
                let exact = whole.get(v).unwrap();
                assert!(
                    (d - exact).abs() <= 1e-12 * exact,
                    "vertex {v}: {d} vs {exact}"
                );
            }
        }
    }
}
