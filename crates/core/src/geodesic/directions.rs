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
//! The fixed point of the paper's iteration is computed by a label-correcting sweep in order of
//! increasing potential (Dijkstra-like, with re-insertion when a value improves), which
//! touches each vertex a few times instead of iterating over the whole mesh until convergence.
//! [`DirectionSolver::fixed_point_residual`] checks that the result is that fixed point.
//!
//! Paths are traced back from the target by the same minimisation at arbitrary surface
//! points, over the faces around the current point, so the path crosses faces (see
//! [`DirectionSolver::trace`]).

use std::collections::BinaryHeap;

use rayon::prelude::*;

use crate::geodesic::edge::{seed_vertices, Entry};
use crate::geodesic::{DistanceField, SurfacePath};
use crate::math::Vec3;
use crate::mesh::{ClusterBuilder, RingCluster, TriMesh};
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
    /// relative error drops from 2.2% to 0.41% and the mean from 0.17% to 0.10%. Meshes the
    /// exact method rejects (non-manifold) use the paper's start.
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
    /// For each vertex, the edges of its ring cluster (CSR).
    stencil_offsets: Vec<u32>,
    stencil_edges: Vec<u32>,
    /// For each edge, the vertices whose cluster contains it (CSR).
    dependent_offsets: Vec<u32>,
    dependents: Vec<u32>,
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
/// (see [`MIN_CHORD_RATIO`]). `local` maps vertices to cluster positions; it is all
/// `u32::MAX` on entry and on return.
fn admissible_edges(mesh: &TriMesh, v: u32, cluster: &RingCluster, local: &mut [u32]) -> Vec<u32> {
    let conn = mesh.connectivity();
    for (i, &w) in cluster.vertices.iter().enumerate() {
        local[w as usize] = i as u32;
    }
    let path = cluster_path_lengths(mesh, cluster, local);
    let admissible = |w: u32| {
        let i = local[w as usize] as usize;
        mesh.position(v).distance(mesh.position(w)) >= MIN_CHORD_RATIO * path[i]
    };
    let edges = cluster
        .edges
        .iter()
        .copied()
        .filter(|&e| conn.edge_vertices(e).iter().all(|&w| admissible(w)))
        .collect();
    for &w in &cluster.vertices {
        local[w as usize] = u32::MAX;
    }
    edges
}

/// Edge-path distance from the centre to every cluster vertex along the cluster's own edges
/// (Bellman–Ford sweeps over the few dozen edges until nothing changes; the sweeps follow
/// the ring order, so two or three suffice).
fn cluster_path_lengths(mesh: &TriMesh, cluster: &RingCluster, local: &[u32]) -> Vec<f64> {
    let conn = mesh.connectivity();
    let mut dist = vec![f64::INFINITY; cluster.vertices.len()];
    dist[0] = 0.0;
    for _ in 0..cluster.vertices.len() {
        let mut changed = false;
        for &e in &cluster.edges {
            let [a, b] = conn.edge_vertices(e);
            let (i, j) = (local[a as usize] as usize, local[b as usize] as usize);
            let l = mesh.position(a).distance(mesh.position(b));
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
    let e = b - a;
    let len = e.norm();
    if len == 0.0 {
        return Some((da.min(db) + s.distance(a), 0.0));
    }
    let q = s - a;
    let xs = q.dot(e) / len;
    let h = q.cross(e).norm() / len;
    let slope = (db - da) / len;
    let x = if slope.abs() < 1.0 {
        (xs - slope * h / (1.0 - slope * slope).sqrt()).clamp(0.0, len)
    } else if slope > 0.0 {
        0.0
    } else {
        len
    };
    let along = x - xs;
    Some((da + slope * x + (along * along + h * h).sqrt(), x / len))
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
        let clusters: Vec<Vec<u32>> = (0..mesh.vertex_count() as u32)
            .into_par_iter()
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
                    admissible_edges(mesh, v, cluster, local)
                },
            )
            .collect();
        let (stencil_offsets, stencil_edges) = csr(clusters.into_iter());
        let (dependent_offsets, dependents) =
            invert(&stencil_offsets, &stencil_edges, conn.edge_count());
        let edge_ends: Vec<[u32; 2]> = (0..conn.edge_count() as u32)
            .map(|e| conn.edge_vertices(e))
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
            stencil_offsets,
            stencil_edges,
            dependent_offsets,
            dependents,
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
        edge_minimum(
            p(v),
            p(a),
            p(b),
            dist[a as usize],
            dist[b as usize],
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
        let mut heap = BinaryHeap::new();
        for (v, d) in seed_vertices(self.mesh, sources) {
            if d < dist[v as usize] {
                dist[v as usize] = d;
                heap.push(Entry { key: d, vertex: v });
            }
        }
        let start = self.exact_start(sources);
        for &(v, d) in &start {
            dist[v as usize] = d;
            heap.push(Entry { key: d, vertex: v });
        }
        let mut fixed = vec![false; n];
        for &(v, _) in &start {
            fixed[v as usize] = true;
        }
        let active =
            |v: u32| !fixed[v as usize] && self.region.as_ref().is_none_or(|a| a[v as usize]);
        // Label-setting pass: vertices settled before the current one are not revisited.
        self.propagate(&mut dist, &mut heap, &active, true);
        // Correcting pass: wherever one more sweep of the iteration would still lower a value,
        // propagate without the shortcut until nothing changes (the exact fixed point).
        let improved: Vec<(u32, f64)> = (0..n as u32)
            .into_par_iter()
            .filter(|&v| active(v))
            .filter_map(|v| {
                let best = self.stencil_minimum(&dist, v);
                (best < dist[v as usize]).then_some((v, best))
            })
            .collect();
        for (v, best) in improved {
            dist[v as usize] = best;
            heap.push(Entry {
                key: best,
                vertex: v,
            });
        }
        self.propagate(&mut dist, &mut heap, &active, false);
        DistanceField::new(dist)
    }

    /// Exact distances at the vertices within [`DirectionOptions::exact_start`] mean edge
    /// lengths of a source (empty when disabled or when the exact method rejects the mesh).
    fn exact_start(&self, sources: &[SurfacePoint]) -> Vec<(u32, f64)> {
        let radius = self.options.exact_start * self.mesh.mean_edge_length();
        let near = self.near_sources(sources, radius);
        if near.is_empty() {
            return Vec::new();
        }
        let Ok(mut exact) = crate::geodesic::exact::ExactSolver::new(self.mesh) else {
            return Vec::new();
        };
        let targets: Vec<SurfacePoint> = near.iter().map(|&v| SurfacePoint::Vertex(v)).collect();
        let (field, _) = exact.distances_until(sources, &targets);
        near.into_iter()
            .filter_map(|v| field.get(v).map(|d| (v, d)))
            .collect()
    }

    /// Active vertices closer than `radius` (in space) to a source.
    fn near_sources(&self, sources: &[SurfacePoint], radius: f64) -> Vec<u32> {
        if radius <= 0.0 {
            return Vec::new();
        }
        let points: Vec<Vec3> = sources.iter().map(|s| s.position(self.mesh)).collect();
        (0..self.mesh.vertex_count() as u32)
            .filter(|&v| self.region.as_ref().is_none_or(|a| a[v as usize]))
            .filter(|&v| {
                points
                    .iter()
                    .any(|p| p.distance(self.mesh.position(v)) < radius)
            })
            .collect()
    }

    /// Pops vertices in order of potential and updates the vertices whose clusters contain an
    /// edge at the popped vertex. With `settle`, vertices whose value is already below the
    /// popped one are skipped (Dijkstra's rule), which is fast but may stop slightly above the
    /// fixed point; without it, this is exact label correcting.
    fn propagate(
        &self,
        dist: &mut [f64],
        heap: &mut BinaryHeap<Entry>,
        active: &impl Fn(u32) -> bool,
        settle: bool,
    ) {
        while let Some(Entry { key, vertex: u }) = heap.pop() {
            if key > dist[u as usize] {
                continue;
            }
            for &e in &self.incident[range(&self.incident_offsets, u)] {
                for &v in &self.dependents[range(&self.dependent_offsets, e)] {
                    let current = dist[v as usize];
                    if (settle && current <= key) || !active(v) {
                        continue;
                    }
                    let Some(candidate) = self.update(dist, v, e) else {
                        continue;
                    };
                    if candidate < current && current - candidate > 1e-14 * candidate {
                        dist[v as usize] = candidate;
                        heap.push(Entry {
                            key: candidate,
                            vertex: v,
                        });
                    }
                }
            }
        }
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
        let radius = self.options.exact_start * self.mesh.mean_edge_length();
        let mut start = vec![false; self.mesh.vertex_count()];
        for v in self.near_sources(sources, radius) {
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
