//! Shortening a surface path into a locally shortest geodesic with the same end points.
//!
//! Any path on the surface (an edge path from Dijkstra, a zig-zagging path traced down a heat
//! method field, …) is straightened in the spirit of Sharp & Crane 2020, "You can find
//! geodesic paths in triangle meshes by just flipping edges": instead of flipping edges
//! until every vertex the path wraps around has at least π of angle on that side, each
//! round straightens the path exactly inside the faces it crosses:
//!
//! 1. The path becomes a *sleeve*: the sequence of faces it crosses, consecutive faces joined
//!    by an edge (a *portal*). Where the path passes through a vertex, the sleeve goes around
//!    the vertex through the faces of the smaller wedge between the incoming and outgoing
//!    directions, so the straightened path may cut the corner.
//! 2. The sleeve is unfolded into the plane face by face (each face keeps its edge lengths).
//! 3. The shortest path through the unfolded sleeve is found with the funnel algorithm
//!    (Lee & Preparata 1984; Mononen's "simple stupid funnel"). Where it bends it passes
//!    through a vertex ([`SurfacePoint::Vertex`]); elsewhere it crosses portals
//!    ([`SurfacePoint::Edge`]).
//! 4. A bend at a vertex has at least π of sleeve angle on its outer side. If the other side
//!    of that vertex has less than π (a spherical vertex), the next round's sleeve goes
//!    around that side instead (step 1 picks the smaller wedge), which shortens the path
//!    further. Rounds stop when the length no longer decreases, or after [`MAX_ROUNDS`].
//!
//! Bends that remain are at saddle vertices (more than π on both sides) and at boundary
//! vertices, where the other side is outside the surface: both are legitimate for a locally
//! shortest path.
//!
//! The result is never longer than the input and keeps its exact first and last points.
//! When a round cannot be carried out — a non-manifold vertex on the path, a degenerate
//! face that cannot be unfolded, consecutive points that share no face — the rounds stop
//! and the shortest path found so far is returned (the input itself if the first round
//! fails).

use crate::geodesic::SurfacePath;
use crate::math::Vec3;
use crate::mesh::{Connectivity, TriMesh};
use crate::surface_point::SurfacePoint;

/// Portal crossings closer than this fraction of the edge to a vertex become that vertex:
/// rounding puts the crossings next to a corner of the funnel path a hair off the corner,
/// and a point 1e-16 from a vertex would make the next round's wedge directions meaningless.
const SNAP: f64 = 1e-10;

/// Upper bound on straightening rounds; each round re-routes the sleeve around the spherical
/// vertices the previous round's path bent at.
pub const MAX_ROUNDS: usize = 1000;

/// The locally shortest path homotopic to `path` (in the sense above) with the same end
/// points, as surface points whose consecutive entries share a face.
///
/// Never longer than `path`; `path` itself is returned when it cannot be shortened (see the
/// module documentation for the cases where straightening gives up).
///
/// # Example
/// ```
/// use trimetric::geodesic::{edge, shorten::shorten};
/// let mesh = trimetric::shapes::perturbed_plane_grid(10, 10, 1.0, 1.0, 0.3, 7);
/// let graph = edge::EdgeGraph::new(&mesh);
/// let path = edge::shortest_path(&mesh, &graph, 0, 120).unwrap().to_surface_path();
/// let straight = shorten(&mesh, &path);
/// let chord = mesh.position(0).distance(mesh.position(120));
/// assert!((straight.length(&mesh) - chord).abs() < 1e-9 * chord);
/// ```
pub fn shorten(mesh: &TriMesh, path: &SurfacePath) -> SurfacePath {
    let mut best = path.clone();
    let mut best_length = path.length(mesh);
    for _ in 0..MAX_ROUNDS {
        let Some(next) = straighten(mesh, &best.points) else {
            break;
        };
        let length = next.length(mesh);
        if length.is_nan() || length >= best_length {
            break;
        }
        best = next;
        best_length = length;
    }
    best
}

/// One round: the shortest path through the sleeve of `points`, or `None` when the sleeve
/// cannot be built or unfolded.
fn straighten(mesh: &TriMesh, points: &[SurfacePoint]) -> Option<SurfacePath> {
    let points = without_repeats(points);
    let (&first, &last) = (points.first()?, points.last()?);
    if points.len() < 2 {
        return None;
    }
    let sleeve = Sleeve::new(mesh, sleeve_faces(mesh, &points)?)?;
    let gates = sleeve.gates(mesh, first, last)?;
    let corners = funnel(&gates);
    Some(SurfacePath {
        points: sleeve.trace(mesh, &gates, &corners, first, last),
    })
}

/// `points` without consecutive repeats. Only identical points count as repeats: distinct
/// vertices may share a position on a degenerate mesh, and merging them would leave
/// neighbours that share no face.
fn without_repeats(points: &[SurfacePoint]) -> Vec<SurfacePoint> {
    let mut out = points.to_vec();
    out.dedup();
    out
}

// ---------------------------------------------------------------------------------------
// Step 1: the sleeve of faces.
// ---------------------------------------------------------------------------------------

/// True when `p` lies on face `f` (inside it or on its border).
fn on_face(mesh: &TriMesh, p: SurfacePoint, f: u32) -> bool {
    p.bary_in_face(mesh, f).is_some()
}

/// The one or two faces of edge `e`.
fn edge_faces(conn: &Connectivity, e: u32) -> Vec<u32> {
    let h = conn.edge_halfedge(e);
    std::iter::once(conn.face(h))
        .chain(conn.twin(h).map(|t| conn.face(t)))
        .collect()
}

/// The faces `p` lies on.
fn faces_of(conn: &Connectivity, p: SurfacePoint) -> Vec<u32> {
    match p {
        SurfacePoint::Vertex(v) => conn.outgoing(v).iter().map(|&h| conn.face(h)).collect(),
        SurfacePoint::Edge { edge, .. } => edge_faces(conn, edge),
        SurfacePoint::Face { face, .. } => vec![face],
    }
}

/// The faces the path crosses, in order, with repeats of a face merged. Consecutive faces
/// are expected to share an edge (checked when the portals are found).
fn sleeve_faces(mesh: &TriMesh, points: &[SurfacePoint]) -> Option<Vec<u32>> {
    let mut faces: Vec<u32> = Vec::new();
    for w in points.windows(3) {
        for f in faces_at(mesh, w[0], w[1], w[2])? {
            if faces.last() != Some(&f) {
                faces.push(f);
            }
        }
    }
    if faces.is_empty() {
        let (p, q) = (points[0], points[1]);
        faces.push(
            faces_of(mesh.connectivity(), p)
                .into_iter()
                .find(|&f| on_face(mesh, q, f))?,
        );
    }
    let ends_on_sleeve = on_face(mesh, points[0], faces[0])
        && on_face(mesh, points[points.len() - 1], faces[faces.len() - 1]);
    ends_on_sleeve.then_some(faces)
}

/// The faces the sleeve passes through at path point `x`, coming from `p` and going to `q`.
fn faces_at(mesh: &TriMesh, p: SurfacePoint, x: SurfacePoint, q: SurfacePoint) -> Option<Vec<u32>> {
    match x {
        SurfacePoint::Face { face, .. } => Some(vec![face]),
        SurfacePoint::Edge { edge, .. } => {
            let sides = edge_faces(mesh.connectivity(), edge);
            let side_of = |y| sides.iter().copied().find(|&f| on_face(mesh, y, f));
            let both = sides
                .iter()
                .copied()
                .find(|&f| on_face(mesh, p, f) && on_face(mesh, q, f));
            match both {
                Some(f) => Some(vec![f]),
                None => Some(vec![side_of(p)?, side_of(q)?]),
            }
        }
        SurfacePoint::Vertex(v) => Fan::new(mesh, v)?.smaller_wedge(mesh, p, q),
    }
}

/// The angle between two vectors, in [0, π].
fn angle(a: Vec3, b: Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The faces around a manifold vertex in counter-clockwise order, with the angle at which
/// each starts: face `k` spans angles `start[k]..start[k + 1]` around the vertex.
struct Fan {
    center: Vec3,
    halfedges: Vec<u32>,
    start: Vec<f64>,
    closed: bool,
}

impl Fan {
    /// The fan of `v`; `None` for an unused or non-manifold vertex.
    fn new(mesh: &TriMesh, v: u32) -> Option<Fan> {
        let conn = mesh.connectivity();
        if conn.fan_count(v) != 1 {
            return None;
        }
        let halfedges = conn.outgoing(v).to_vec();
        let center = mesh.position(v);
        let mut start = vec![0.0];
        for &h in &halfedges {
            let first = mesh.position(conn.target(h)) - center;
            let last = mesh.position(conn.origin(conn.prev(h))) - center;
            start.push(start[start.len() - 1] + angle(first, last));
        }
        let closed = conn.rotate_ccw(halfedges[halfedges.len() - 1]) == Some(halfedges[0]);
        Some(Fan {
            center,
            halfedges,
            start,
            closed,
        })
    }

    /// Total angle around the vertex.
    fn total(&self) -> f64 {
        self.start[self.halfedges.len()]
    }

    /// The angle of the direction towards `p`, in `[0, total)` for a closed fan.
    fn direction(&self, mesh: &TriMesh, p: SurfacePoint) -> Option<f64> {
        let conn = mesh.connectivity();
        let (k, &h) = self
            .halfedges
            .iter()
            .enumerate()
            .find(|&(_, &h)| on_face(mesh, p, conn.face(h)))?;
        let first = mesh.position(conn.target(h)) - self.center;
        let theta = self.start[k] + angle(first, p.position(mesh) - self.center);
        Some(if self.closed && theta >= self.total() {
            theta - self.total()
        } else {
            theta
        })
    }

    /// The faces of the smaller of the two wedges from the direction of `p` to that of `q`
    /// (the only one for a boundary vertex), in order from `p`'s side.
    fn smaller_wedge(&self, mesh: &TriMesh, p: SurfacePoint, q: SurfacePoint) -> Option<Vec<u32>> {
        let (from, to) = (self.direction(mesh, p)?, self.direction(mesh, q)?);
        let forward = self.ccw_wedge(mesh, from, to);
        let backward = self.ccw_wedge(mesh, to, from).map(|(sweep, mut faces)| {
            faces.reverse();
            (sweep, faces)
        });
        [forward, backward]
            .into_iter()
            .flatten()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, faces)| faces)
    }

    /// The angle swept counter-clockwise from `from` to `to` and the faces it passes,
    /// `None` when the sweep would cross the boundary gap of an open fan.
    fn ccw_wedge(&self, mesh: &TriMesh, from: f64, to: f64) -> Option<(f64, Vec<u32>)> {
        let n = self.halfedges.len();
        let mut sweep = to - from;
        if sweep < 0.0 {
            if !self.closed {
                return None;
            }
            sweep += self.total();
        }
        let face = |k: usize| mesh.connectivity().face(self.halfedges[k]);
        let mut k = (0..n).rev().find(|&k| self.start[k] <= from).unwrap_or(0);
        let mut faces = vec![face(k)];
        let (end, mut offset) = (from + sweep, 0.0);
        while offset + self.start[k + 1] < end && faces.len() <= n {
            k += 1;
            if k == n {
                if !self.closed {
                    break;
                }
                k = 0;
                offset += self.total();
            }
            faces.push(face(k));
        }
        Some((sweep, faces))
    }
}

// ---------------------------------------------------------------------------------------
// Step 2: unfolding.
// ---------------------------------------------------------------------------------------

/// A point of the unfolded plane.
type P2 = [f64; 2];

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Twice the signed area of triangle `o, a, b`: positive when `b` is left of `o → a`.
fn orient(o: P2, a: P2, b: P2) -> f64 {
    cross(sub(a, o), sub(b, o))
}

/// The point at distances `from_a` and `from_b` from `a` and `b`, to the left of `a → b`;
/// `None` when `a = b` or the result is not finite.
fn apex(a: P2, b: P2, from_a: f64, from_b: f64) -> Option<P2> {
    let d = sub(b, a);
    let len = d[0].hypot(d[1]);
    if len.is_nan() || len <= 0.0 {
        return None;
    }
    let u = [d[0] / len, d[1] / len];
    let x = (from_a * from_a - from_b * from_b + len * len) / (2.0 * len);
    let y = (from_a * from_a - x * x).max(0.0).sqrt();
    let p = [a[0] + u[0] * x - u[1] * y, a[1] + u[1] * x + u[0] * y];
    (p[0].is_finite() && p[1].is_finite()).then_some(p)
}

/// The faces of a path unfolded into the plane.
struct Sleeve {
    faces: Vec<u32>,
    /// `portals[j]`: the half-edge of `faces[j]` whose twin is in `faces[j + 1]`.
    portals: Vec<u32>,
    /// Unfolded corner positions of each face, in the face's corner order.
    corners: Vec<[P2; 3]>,
}

/// A portal seen along the path: its left and right end points in the unfolded plane.
#[derive(Clone, Copy)]
struct Gate {
    left: P2,
    right: P2,
}

impl Sleeve {
    /// Finds the portals between consecutive `faces` and unfolds them, keeping the faces
    /// counter-clockwise.
    fn new(mesh: &TriMesh, faces: Vec<u32>) -> Option<Sleeve> {
        let conn = mesh.connectivity();
        let portals = faces
            .windows(2)
            .map(|w| {
                (3 * w[0]..3 * w[0] + 3).find(|&h| conn.twin(h).map(|t| conn.face(t)) == Some(w[1]))
            })
            .collect::<Option<Vec<u32>>>()?;
        let [a, b, c] = mesh.triangle(faces[0]);
        let (p0, p1) = ([0.0, 0.0], [a.distance(b), 0.0]);
        let mut corners = vec![[p0, p1, apex(p0, p1, a.distance(c), b.distance(c))?]];
        for (j, &h) in portals.iter().enumerate() {
            let t = conn.twin(h)?;
            let (i, k) = ((h % 3) as usize, (t % 3) as usize);
            let (origin, target) = (corners[j][(i + 1) % 3], corners[j][i]);
            let tri = mesh.triangle(faces[j + 1]);
            let far = tri[(k + 2) % 3];
            let mut next = [[0.0; 2]; 3];
            next[k] = origin;
            next[(k + 1) % 3] = target;
            next[(k + 2) % 3] = apex(
                origin,
                target,
                far.distance(tri[k]),
                far.distance(tri[(k + 1) % 3]),
            )?;
            corners.push(next);
        }
        Some(Sleeve {
            faces,
            portals,
            corners,
        })
    }

    /// The unfolded position of `p` on sleeve face `j`.
    fn place(&self, mesh: &TriMesh, j: usize, p: SurfacePoint) -> Option<P2> {
        let bary = p.bary_in_face(mesh, self.faces[j])?;
        let c = self.corners[j];
        Some([0, 1].map(|x| (0..3).map(|i| bary[i] * c[i][x]).sum()))
    }

    /// The start as a point gate, every portal, and the end as a point gate.
    fn gates(&self, mesh: &TriMesh, first: SurfacePoint, last: SurfacePoint) -> Option<Vec<Gate>> {
        let point = |p: P2| Gate { left: p, right: p };
        let start = point(self.place(mesh, 0, first)?);
        let end = point(self.place(mesh, self.faces.len() - 1, last)?);
        let portals = self.portals.iter().enumerate().map(|(j, &h)| {
            let i = (h % 3) as usize;
            Gate {
                left: self.corners[j][(i + 1) % 3],
                right: self.corners[j][i],
            }
        });
        Some(std::iter::once(start).chain(portals).chain([end]).collect())
    }

    /// The surface points of the funnel path: its corners, and a crossing at every portal
    /// between them.
    fn trace(
        &self,
        mesh: &TriMesh,
        gates: &[Gate],
        corners: &[Corner],
        first: SurfacePoint,
        last: SurfacePoint,
    ) -> Vec<SurfacePoint> {
        let conn = mesh.connectivity();
        let vertex = |c: &Corner| {
            let h = self.portals[c.gate - 1];
            SurfacePoint::Vertex(if c.left {
                conn.target(h)
            } else {
                conn.origin(h)
            })
        };
        let mut points = vec![first];
        for w in corners.windows(2) {
            let (a, b) = (w[0].position(gates), w[1].position(gates));
            let between = gates.iter().enumerate().take(w[1].gate).skip(w[0].gate + 1);
            for (g, &gate) in between {
                points.push(self.crossing(mesh, g, gate, a, b));
            }
            if w[1].gate + 1 < gates.len() {
                points.push(vertex(&w[1]));
            }
        }
        points.push(last);
        without_repeats(&points)
    }

    /// Where segment `a → b` crosses the portal of gate `g`, as a point on its edge.
    fn crossing(&self, mesh: &TriMesh, g: usize, gate: Gate, a: P2, b: P2) -> SurfacePoint {
        let d = sub(b, a);
        let off_line = |p: P2| cross(d, sub(p, a)).abs();
        let s = -cross(d, sub(gate.right, a)) / cross(d, sub(gate.left, gate.right));
        let s = if s.is_finite() {
            s.clamp(0.0, 1.0)
        } else if off_line(gate.right) <= off_line(gate.left) {
            0.0
        } else {
            1.0
        };
        // The portal runs from the origin of its half-edge (right, s = 0) to its target.
        let conn = mesh.connectivity();
        let h = self.portals[g - 1];
        let Some(edge) = conn.edge(h) else {
            return SurfacePoint::Vertex(conn.origin(h));
        };
        let [from, _] = conn.edge_vertices(edge);
        let t = if from == conn.origin(h) { s } else { 1.0 - s };
        SurfacePoint::Edge { edge, t }.simplified(mesh, SNAP)
    }
}

// ---------------------------------------------------------------------------------------
// Step 3: the funnel algorithm.
// ---------------------------------------------------------------------------------------

/// A corner of the funnel path: an end point of gate `gate`, on its left or right.
#[derive(Clone, Copy, Debug)]
struct Corner {
    gate: usize,
    left: bool,
}

impl Corner {
    fn position(&self, gates: &[Gate]) -> P2 {
        let gate = gates[self.gate];
        if self.left {
            gate.left
        } else {
            gate.right
        }
    }
}

/// The shortest path through `gates` (first and last are points) by the funnel algorithm:
/// the funnel's apex, left and right boundaries are tightened gate by gate; when one side
/// crosses over the other, the crossed end point becomes a corner of the path and the new
/// apex.
fn funnel(gates: &[Gate]) -> Vec<Corner> {
    let mut apex = Corner {
        gate: 0,
        left: true,
    };
    let (mut left, mut right) = (
        apex,
        Corner {
            left: false,
            ..apex
        },
    );
    let mut corners = vec![apex];
    let mut i = 1;
    while i < gates.len() {
        let a = apex.position(gates);
        let (l, r) = (gates[i].left, gates[i].right);
        let (pl, pr) = (left.position(gates), right.position(gates));
        let mut restart = None;
        if orient(a, pr, r) >= 0.0 {
            if pr == a || orient(a, pl, r) < 0.0 {
                right = Corner {
                    gate: i,
                    left: false,
                };
            } else {
                restart = Some(left);
            }
        }
        if restart.is_none() && orient(a, pl, l) <= 0.0 {
            if pl == a || orient(a, pr, l) > 0.0 {
                left = Corner {
                    gate: i,
                    left: true,
                };
            } else {
                restart = Some(right);
            }
        }
        match restart {
            Some(corner) => {
                // A side that never left the apex is no new corner; the funnel just restarts.
                if corner.position(gates) != a {
                    corners.push(corner);
                }
                apex = corner;
                (left, right) = (corner, corner);
                i = corner.gate + 1;
            }
            None => i += 1,
        }
    }
    corners.push(Corner {
        gate: gates.len() - 1,
        left: true,
    });
    corners
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geodesic::edge::{shortest_path, EdgeGraph};
    use crate::geodesic::exact::ExactSolver;
    use crate::geodesic::heat::{HeatOptions, HeatSolver};
    use crate::geodesic::trace::trace_path;
    use crate::shapes;

    /// The edge path between two vertices, shortened; checks the invariants every result
    /// must satisfy and returns (input length, shortened path).
    fn shorten_edge_path(mesh: &TriMesh, a: u32, b: u32) -> (f64, SurfacePath) {
        let input = shortest_path(mesh, &EdgeGraph::new(mesh), a, b)
            .unwrap()
            .to_surface_path();
        let output = shorten(mesh, &input);
        assert_valid(mesh, &input, &output);
        (input.length(mesh), output)
    }

    /// Same end points, no longer than the input, consecutive points on a common face.
    fn assert_valid(mesh: &TriMesh, input: &SurfacePath, output: &SurfacePath) {
        assert_eq!(output.points.first(), input.points.first());
        assert_eq!(output.points.last(), input.points.last());
        assert!(output.length(mesh) <= input.length(mesh));
        let conn = mesh.connectivity();
        for w in output.points.windows(2) {
            let shared = faces_of(conn, w[0])
                .into_iter()
                .any(|f| on_face(mesh, w[1], f));
            assert!(shared, "{:?} and {:?} share no face", w[0], w[1]);
        }
    }

    /// Every interior vertex the path passes has at least π on both sides (up to `1e-9`):
    /// the path is locally shortest.
    fn assert_locally_shortest(mesh: &TriMesh, path: &SurfacePath) {
        for w in path.points.windows(3) {
            let SurfacePoint::Vertex(v) = w[1] else {
                continue;
            };
            if mesh.connectivity().is_boundary_vertex(v) {
                continue;
            }
            let fan = Fan::new(mesh, v).unwrap();
            let (a, b) = (fan.direction(mesh, w[0]), fan.direction(mesh, w[2]));
            let sweep = (b.unwrap() - a.unwrap()).rem_euclid(fan.total());
            let smaller = sweep.min(fan.total() - sweep);
            assert!(
                smaller >= std::f64::consts::PI - 1e-9,
                "vertex {v}: {smaller}"
            );
        }
    }

    /// The vertex nearest to `(x, y, 0)`.
    fn vertex_at(mesh: &TriMesh, x: f64, y: f64) -> u32 {
        let p = Vec3::new(x, y, 0.0);
        (0..mesh.vertex_count() as u32)
            .min_by(|&a, &b| {
                mesh.position(a)
                    .distance(p)
                    .total_cmp(&mesh.position(b).distance(p))
            })
            .unwrap()
    }

    #[test]
    fn shorten_straightens_edge_paths_on_a_perturbed_plane() {
        let mesh = shapes::perturbed_plane_grid(30, 30, 1.0, 1.0, 0.3, 11);
        for (a, b) in [(0, 960), (31, 700), (45, 610), (300, 333)] {
            let (before, path) = shorten_edge_path(&mesh, a, b);
            let chord = mesh.position(a).distance(mesh.position(b));
            let error = (path.length(&mesh) - chord).abs() / chord;
            println!("plane {a}->{b}: edge {before:.6} shortened rel. error {error:.2e}");
            assert!(error < 1e-9, "{a} -> {b}: relative error {error}");
        }
    }

    #[test]
    fn shorten_wraps_around_the_corner_of_an_l_shape() {
        let grid = shapes::plane_grid(20, 20, 2.0, 2.0);
        let keep = |f: &[u32; 3]| {
            let c = f
                .iter()
                .map(|&v| grid.position(v))
                .fold(Vec3::ZERO, |s, p| s + p)
                / 3.0;
            !(c.x > 0.0 && c.y > 0.0)
        };
        let faces = grid.faces().iter().copied().filter(keep).collect();
        let mesh = TriMesh::new(grid.positions().to_vec(), faces).unwrap();
        let (a, b, corner) = (
            vertex_at(&mesh, 0.9, -0.5),
            vertex_at(&mesh, -0.5, 0.9),
            vertex_at(&mesh, 0.0, 0.0),
        );
        let (_, path) = shorten_edge_path(&mesh, a, b);
        let analytic = 2.0 * 0.9f64.hypot(0.5);
        let error = (path.length(&mesh) - analytic).abs();
        println!(
            "L-shape: shortened {} analytic {analytic} error {error:.2e}",
            path.length(&mesh)
        );
        assert!(error < 1e-12);
        assert!(path.points.contains(&SurfacePoint::Vertex(corner)));
    }

    #[test]
    fn shorten_edge_paths_on_an_icosphere_match_exact_geodesics() {
        let mesh = shapes::icosphere(1.0, 5);
        let mut solver = ExactSolver::new(&mesh).unwrap();
        for (a, b) in [(0, 5000), (17, 9000), (123, 4567), (2000, 2100), (7, 10000)] {
            let exact = solver.distances(&[SurfacePoint::Vertex(a)]).get(b).unwrap();
            let (before, path) = shorten_edge_path(&mesh, a, b);
            let length = path.length(&mesh);
            let error = (length - exact) / exact;
            println!(
                "icosphere {a}->{b}: edge {before:.6} shortened {length:.9} exact {exact:.9} \
                 rel. error {error:.2e}, {} points",
                path.points.len()
            );
            assert!(
                error > -1e-9 && error < 1e-3,
                "{a} -> {b}: relative error {error}"
            );
        }
    }

    #[test]
    fn shorten_on_a_torus_is_a_geodesic_no_shorter_than_exact() {
        // Saddle vertices on the inner side: bends there are legitimate.
        let mesh = shapes::torus(2.0, 0.7, 96, 48);
        let mut solver = ExactSolver::new(&mesh).unwrap();
        for (a, b) in [(0, 2000), (10, 3000), (100, 4567)] {
            let exact = solver.distances(&[SurfacePoint::Vertex(a)]).get(b).unwrap();
            let (before, path) = shorten_edge_path(&mesh, a, b);
            let error = (path.length(&mesh) - exact) / exact;
            println!("torus {a}->{b}: edge {before:.6} exact {exact:.6} rel. error {error:.2e}");
            assert_locally_shortest(&mesh, &path);
            assert!(error > -1e-9);
        }
    }

    #[test]
    fn shorten_straightens_a_heat_method_trace_on_an_icosphere() {
        let mesh = shapes::icosphere(1.0, 4);
        let (source, target) = (SurfacePoint::Vertex(0), SurfacePoint::Vertex(1500));
        let heat = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
        let field = heat.distances(&[source]);
        let traced = trace_path(&mesh, &field, &[source], target, None).unwrap();
        let output = shorten(&mesh, &traced);
        assert_valid(&mesh, &traced, &output);
        let mut solver = ExactSolver::new(&mesh).unwrap();
        let exact = solver.distances(&[source]).get(1500).unwrap();
        let (before, after) = (traced.length(&mesh), output.length(&mesh));
        let error = (after - exact) / exact;
        println!("heat trace: traced {before:.9} shortened {after:.9} exact {exact:.9} rel. error {error:.2e}");
        assert!(error > -1e-9 && error < 1e-3);
    }

    #[test]
    fn shorten_keeps_short_and_degenerate_paths() {
        let mesh = shapes::icosphere(1.0, 2);
        let single = SurfacePath {
            points: vec![SurfacePoint::Vertex(3)],
        };
        assert_eq!(shorten(&mesh, &single), single);
        let (_, path) = shorten_edge_path(&mesh, 5, 5);
        assert_eq!(path.points, vec![SurfacePoint::Vertex(5)]);
        let (before, path) = shorten_edge_path(&mesh, 0, 1);
        assert!(path.length(&mesh) <= before);
        // Interior vertex 12 moved onto vertex 6 makes zero-length edges and flat faces.
        let (mut positions, faces) = shapes::plane_grid(5, 5, 1.0, 1.0).into_parts();
        positions[12] = positions[6];
        let flat = TriMesh::new(positions, faces).unwrap();
        for (a, b) in [(0, 35), (6, 12), (1, 30)] {
            shorten_edge_path(&flat, a, b);
        }
    }
}
