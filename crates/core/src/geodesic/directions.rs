//! The paper's main contribution (§2.2): the potential with **large sets of admissible
//! directions**.
//!
//! At a vertex `s` the admissible directions `l` end on the edges of its ring cluster of order
//! `k` ([`crate::mesh::ClusterBuilder`]); the potential at an end point `s + l` on edge `(a, b)`
//! is the linear interpolation of `d(a)` and `d(b)`:
//!
//! `d(s) = min over cluster edges (a, b), t ∈ [0, 1] of { (1 − t) d(a) + t d(b) + |s − p(t)| }`.
//!
//! This is a semi-Lagrangian (Hopf–Lax) update of the eikonal equation `|∇d| = 1`. The paper
//! samples `t` at a finite number of directions per edge; we also offer the limit of
//! infinitely many directions, computed in closed form (the function of `t` is convex, and its
//! minimiser solves `δ + (x − x_s)/√((x − x_s)² + h²) = 0` with `δ` the slope of `d` along the
//! edge), which is both faster and more accurate.
//!
//! **Admissible directions.** A direction is admissible only if its chord is not much shorter
//! than the way to its end along the surface ([`MIN_CHORD_RATIO`]). Real scans have folds
//! (crumpled rims, slivers, thin features) where vertices two rings apart are close in space
//! but far along the surface; there the paper's chords cut through space and the potential
//! drops far below the geodesic distance. Measured on `facefuns_f26` from a rim vertex against
//! a converged Steiner-point solution: mean signed error −3.5% and −40% at worst without the
//! rule, −0.06% mean with it (k = 2); on smooth spheres and planes nothing changes.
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
    /// For each vertex, the edges of its ring cluster (CSR).
    stencil_offsets: Vec<u32>,
    stencil_edges: Vec<u32>,
    /// For each edge, the vertices whose cluster contains it (CSR).
    dependent_offsets: Vec<u32>,
    dependents: Vec<u32>,
    /// The distance from each entry of `dependents` to its edge, rounded down: with the
    /// smaller end value it bounds the edge's candidate from below.
    gaps: Vec<f32>,
    /// Edges incident to each vertex (CSR), to find what a settled vertex changes.
    incident_offsets: Vec<u32>,
    incident: Vec<u32>,
}

/// A direction may not be much shorter than the way along the surface: an end vertex `w`
/// whose chord `|v − w|` is below this fraction of the edge-path distance inside the cluster
/// lies across a fold (crumpled scan rims, slivers, thin features), and the chord would cut
/// through space. On a smooth triangulation the ratio stays above about 0.85.
pub const MIN_CHORD_RATIO: f64 = 0.7;

/// The cluster edges whose end points are reachable by admissible directions from `v`
/// (see [`MIN_CHORD_RATIO`]), without the spokes `(v, w)`: along a spoke the potential is
/// linear in `t`, so it offers only `d(v)` or `d(w) + |v − w|`, and the rim edge `(w, w')` of
/// a face `(v, w, w')` offers the latter too (neighbours are always admissible: their chord
/// is their path). `local` maps vertices to cluster positions; it is all `u32::MAX` on entry
/// and on return.
fn admissible_edges(
    mesh: &TriMesh,
    lengths: &[EdgeLength],
    v: u32,
    cluster: &RingCluster,
    local: &mut [u32],
) -> Vec<u32> {
    let conn = mesh.connectivity();
    for (i, &w) in cluster.vertices.iter().enumerate() {
        local[w as usize] = i as u32;
    }
    let path = cluster_path_lengths(conn, lengths, cluster, local);
    let centre = mesh.position(v);
    let admissible: Vec<bool> = cluster
        .vertices
        .iter()
        .zip(&path)
        .map(|(&w, &p)| centre.distance(mesh.position(w)) >= MIN_CHORD_RATIO * p)
        .collect();
    let edges = cluster
        .edges
        .iter()
        .copied()
        .filter(|&e| {
            let ends = conn.edge_vertices(e);
            !ends.contains(&v) && ends.iter().all(|&w| admissible[local[w as usize] as usize])
        })
        .collect();
    for &w in &cluster.vertices {
        local[w as usize] = u32::MAX;
    }
    edges
}

/// Edge-path distance from the centre to every cluster vertex along the cluster's own edges
/// (Bellman–Ford sweeps over the few dozen edges until nothing changes; the sweeps follow
/// the ring order, so two or three suffice).
fn cluster_path_lengths(
    conn: &Connectivity,
    lengths: &[EdgeLength],
    cluster: &RingCluster,
    local: &[u32],
) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; cluster.vertices.len()];
    dist[0] = 0.0;
    for _ in 0..cluster.vertices.len() {
        let mut changed = false;
        for &e in &cluster.edges {
            let [a, b] = conn.edge_vertices(e);
            let (i, j) = (local[a as usize] as usize, local[b as usize] as usize);
            let l = lengths[e as usize].value;
            if dist[i] + l < dist[j] {
                dist[j] = dist[i] + l;
                changed = true;
            } else if dist[j] + l < dist[i] {
                dist[i] = dist[j] + l;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    dist
}

/// A CSR table from lists.
fn csr(lists: impl Iterator<Item = Vec<u32>>) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32];
    let mut entries = Vec::new();
    for l in lists {
        entries.extend_from_slice(&l);
        offsets.push(entries.len() as u32);
    }
    (offsets, entries)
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

/// The distance from `s` to the segment `ab`, rounded down to `f32`.
fn gap_below(s: Vec3, a: Vec3, b: Vec3) -> f32 {
    let e = b - a;
    let length_squared = e.dot(e);
    let t = if length_squared > 0.0 {
        ((s - a).dot(e) / length_squared).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let gap = s.distance(a.lerp(b, t));
    // Rounding to nearest moves by at most 2⁻²⁴ relative; shrinking first keeps it below.
    (gap * (1.0 - 1e-6)) as f32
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
    minimum_on_edge(s, [a, b], EdgeLength::of(a.distance(b)), [da, db], samples)
}

/// [`edge_minimum`] with the edge's length known.
#[inline]
fn minimum_on_edge(
    s: Vec3,
    [a, b]: [Vec3; 2],
    length: EdgeLength,
    [da, db]: [f64; 2],
    samples: Option<u32>,
) -> Option<(f64, f64)> {
    match (da.is_finite(), db.is_finite()) {
        (false, false) => return None,
        (true, false) => return Some((da + s.distance(a), 0.0)),
        (false, true) => return Some((db + s.distance(b), 1.0)),
        _ => {}
    }
    let value = |t: f64| da + t * (db - da) + s.distance(a.lerp(b, t));
    if let Some(n) = samples {
        let n = n.max(1);
        return (0..=n)
            .map(|i| i as f64 / n as f64)
            .map(|t| (value(t), t))
            .min_by(|x, y| x.0.total_cmp(&y.0));
    }
    if length.value == 0.0 {
        return Some((da.min(db) + s.distance(a), 0.0));
    }
    Some(continuous_edge_minimum(s, [a, b], length, [da, db]))
}

/// [`edge_minimum`] over the whole edge (finite ends, positive length). With `x` the
/// position along the edge, `x_s` and `h` the foot and height of `s`, and `δ` the slope of
/// the potential, the minimiser is `x = x_s − δ h / √(1 − δ²)` when `|δ| < 1`, where the value
/// is `d(a) + δ x_s + h √(1 − δ²)`; otherwise, or when `x` leaves the edge, it is an end.
#[inline]
fn continuous_edge_minimum(
    s: Vec3,
    [a, b]: [Vec3; 2],
    length: EdgeLength,
    [da, db]: [f64; 2],
) -> (f64, f64) {
    let EdgeLength {
        value: len,
        inverse,
    } = length;
    let (q, e) = (s - a, b - a);
    let xs = q.dot(e) * inverse;
    let slope = (db - da) * inverse;
    if slope.abs() < 1.0 {
        let h = q.cross(e).norm() * inverse;
        let c = (1.0 - slope * slope).sqrt();
        // x < 0 or x > len, multiplied through by c > 0.
        let offset = slope * h;
        if offset > xs * c {
            return (da + q.norm(), 0.0);
        }
        if offset < (xs - len) * c {
            return (db + s.distance(b), 1.0);
        }
        let x = xs - offset / c;
        return (da + slope * xs + h * c, x * inverse);
    }
    if slope > 0.0 {
        (da + q.norm(), 0.0)
    } else {
        (db + s.distance(b), 1.0)
    }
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
        let clusters: Vec<Vec<u32>> = (0..mesh.vertex_count() as u32)
            .into_par_iter()
            // Each job starts a builder with mesh-sized stamps: few, long jobs.
            .with_min_len(1024)
            .map_init(
                || {
                    let local = vec![u32::MAX; mesh.vertex_count()];
                    (ClusterBuilder::new(conn), RingCluster::default(), local)
                },
                |(builder, cluster, local), v| {
                    if !active(v) {
                        return Vec::new();
                    }
                    builder.build(conn, v, rings, cluster);
                    admissible_edges(mesh, &edge_lengths, v, cluster, local)
                },
            )
            .collect();
        let (stencil_offsets, stencil_edges) = csr(clusters.into_iter());
        let (dependent_offsets, dependents) =
            invert(&stencil_offsets, &stencil_edges, conn.edge_count());
        let longest_edge = edge_lengths.iter().map(|l| l.value).fold(0.0, f64::max);
        let gaps = (0..conn.edge_count() as u32)
            .into_par_iter()
            .flat_map_iter(|e| {
                let [a, b] = edge_ends[e as usize].map(|i| mesh.position(i));
                dependents[range(&dependent_offsets, e)]
                    .iter()
                    .map(move |&v| gap_below(mesh.position(v), a, b))
            })
            .collect();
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
            stencil_offsets,
            stencil_edges,
            dependent_offsets,
            dependents,
            gaps,
            incident_offsets,
            incident,
        }
    }

    /// The options in use.
    pub fn options(&self) -> DirectionOptions {
        self.options
    }

    /// Best value for vertex `v` from cluster edge `e`.
    fn update(&self, dist: &[f64], v: u32, e: u32) -> Option<f64> {
        let [a, b] = self.edge_ends[e as usize];
        let p = |i: u32| self.mesh.position(i);
        minimum_on_edge(
            p(v),
            [p(a), p(b)],
            self.edge_lengths[e as usize],
            [dist[a as usize], dist[b as usize]],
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
    /// is never completed: its minimum is its end `u`, offered to its dependents at once as
    /// `d(u) + |v − u|`. An edge's candidate for `v` is at least its smaller end value plus the
    /// distance from `v` to the edge (the stored gap), so where that bound is not below `d(v)`
    /// the edge is skipped: it cannot lower `v` now, nor later, since values only drop (this is
    /// Dijkstra's shortcut where it is safe). So every cluster edge is minimised for every
    /// dependent at the last pop of its later end, with both values final, or is proven unable
    /// to lower it, and no further sweep over the mesh is needed to reach the fixed point.
    /// Measured on the 40k icosphere (k = 2), this, the gaps, leaving out the spokes
    /// ([`admissible_edges`]) and the local exact start take the solve from 197 to about
    /// 45 ms against minimising every edge at both pops and checking the fixed point
    /// afterwards; the values are the same to the last bit.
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
                let entries = range(&self.dependent_offsets, e);
                for (&v, &gap) in self.dependents[entries.clone()]
                    .iter()
                    .zip(&self.gaps[entries])
                {
                    let current = dist[v as usize];
                    let nearest = if both { key.min(dist[w as usize]) } else { key };
                    if nearest + f64::from(gap) >= current || !active[v as usize] {
                        continue;
                    }
                    let candidate = if both {
                        let Some(c) = self.update(dist, v, e) else {
                            continue;
                        };
                        c
                    } else {
                        key + self.mesh.position(v).distance(self.mesh.position(u))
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

    /// The paper's update at `v`: the minimum over all edges of its cluster.
    fn stencil_minimum(&self, dist: &[f64], v: u32) -> f64 {
        self.stencil_edges[range(&self.stencil_offsets, v)]
            .iter()
            .filter_map(|&e| self.update(dist, v, e))
            .fold(dist[v as usize], f64::min)
    }

    /// Largest decrease one more sweep of the paper's iteration would make at any vertex
    /// outside the exact start region of `sources` (0 at the fixed point, up to rounding).
    pub fn fixed_point_residual(&self, sources: &[SurfacePoint], field: &DistanceField) -> f64 {
        let dist = field.as_slice();
        let mut start = vec![false; self.mesh.vertex_count()];
        for (v, _) in self.exact_start(sources) {
            start[v as usize] = true;
        }
        (0..self.mesh.vertex_count() as u32)
            .into_par_iter()
            .map(|v| {
                let best = self.stencil_minimum(dist, v);
                if dist[v as usize].is_finite() && !start[v as usize] {
                    dist[v as usize] - best
                } else {
                    0.0
                }
            })
            .reduce(|| 0.0, f64::max)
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

    /// A plane grid folded into a sharp V along x = 0 (opening angle 23°): vertices across
    /// the crease are close in space but far along the surface, so some directions are not
    /// admissible.
    fn folded_grid() -> TriMesh {
        let grid = shapes::plane_grid(16, 16, 2.0, 2.0);
        let (positions, faces) = grid.into_parts();
        let folded = positions
            .into_iter()
            .map(|p| Vec3::new(p.x - 1.0, p.y, 5.0 * (p.x - 1.0).abs()))
            .collect();
        TriMesh::new(folded, faces).unwrap()
    }

    #[test]
    fn leaving_out_the_spokes_keeps_the_papers_update() {
        let mut rng = 0x9e37_79b9_7f4a_7c15_u64;
        let mut random = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut folds = 0;
        for mesh in [shapes::jittered_sphere(1.0, 3, 0.3, 5), folded_grid()] {
            let conn = mesh.connectivity();
            let dist: Vec<f64> = (0..mesh.vertex_count()).map(|_| 2.0 * random()).collect();
            let mut builder = ClusterBuilder::new(conn);
            let mut cluster = RingCluster::default();
            let mut local = vec![u32::MAX; mesh.vertex_count()];
            let lengths = edge_lengths(&mesh);
            for rings in 1..=3 {
                for v in 0..mesh.vertex_count() as u32 {
                    builder.build(conn, v, rings, &mut cluster);

                    let kept = admissible_edges(&mesh, &lengths, v, &cluster, &mut local);
                    let spokes = cluster
                        .edges
                        .iter()
                        .copied()
                        .filter(|&e| conn.edge_vertices(e).contains(&v));
                    let all: Vec<u32> = kept.iter().copied().chain(spokes).collect();
                    let in_cluster = cluster.edges.len();
                    folds += usize::from(all.len() < in_cluster);
                    let minimum = |edges: &[u32]| {
                        edges
                            .iter()
                            .filter_map(|&e| {
                                let [a, b] = conn.edge_vertices(e);
                                let p = |i: u32| mesh.position(i);
                                let (da, db) = (dist[a as usize], dist[b as usize]);
                                edge_minimum(p(v), p(a), p(b), da, db, None)
                            })
                            .fold(dist[v as usize], |m, (value, _)| m.min(value))
                    };
                    let (full, lean) = (minimum(&all), minimum(&kept));
                    assert!(
                        lean >= full && lean - full <= 1e-14 * full,
                        "vertex {v}, rings {rings}: {lean} vs {full}"
                    );
                }
            }
        }
        assert!(folds > 0, "the fold leaves every direction admissible");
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
