//! Closest-point queries on a mesh surface: snap 3-D landmark coordinates to the surface, find
//! the nearest vertex, match mirrored points.
//!
//! [`SurfaceIndex`] holds two bounding volume hierarchies, one over the faces and one over
//! their vertices. Both are built by median splits on the longest axis of the item centres:
//! O(n log n), balanced, at most 31 levels deep for any `u32`-indexed mesh, so queries
//! traverse with a fixed-size stack and never allocate.

use crate::math::{Aabb, Vec3};
use crate::mesh::TriMesh;
use crate::surface_point::SurfacePoint;

/// Leaves hold at most this many items.
const LEAF_SIZE: usize = 4;

/// Traversal stack size. A median split gives its children `⌊n/2⌋` and `⌈n/2⌉` items, so a
/// node at depth `d` holds at most `⌈n / 2^d⌉` and, with `n ≤ 2^32`, every node at depth 30
/// is a leaf. Depth-first traversal keeps at most one pending sibling per level above the
/// current node plus the two children it pushes: at most 32 entries.
const STACK_SIZE: usize = 64;

/// Triangles whose squared double area is at most this fraction of the fourth power of their
/// longest side (a sliver whose smallest altitude is below 1e-5 of its length, or a point) are
/// treated as their three sides: there the barycentric formulas lose all precision, while the
/// sides are within that altitude of every point of the triangle.
const DEGENERATE: f64 = 1e-10;

/// Bounding volume hierarchies over the faces and vertices of a [`TriMesh`], for closest-point
/// and nearest-vertex queries, typically in O(log n).
///
/// The index keeps a copy of the face corners and vertex positions in its own order, so that a
/// query reads the triangles of a leaf from one place (72 bytes per face, 24 per vertex).
/// Queries take the mesh it was built from: the face ids and barycentric coordinates refer to
/// it (another mesh gives meaningless answers). Faces with a non-finite coordinate and
/// faces that repeat a vertex index (no area, no edges in the
/// [`Connectivity`](crate::mesh::Connectivity)) are left out; geometrically degenerate faces
/// with distinct corners are kept and handled as segments or points. Queries take `&self`,
/// allocate nothing and may run on many threads at once.
///
/// # Example
/// ```
/// use trimetric::{shapes, spatial::SurfaceIndex, SurfacePoint, Vec3};
/// let mesh = shapes::icosphere(1.0, 3);
/// let index = SurfaceIndex::new(&mesh);
/// let hit = index.closest_point(&mesh, Vec3::new(0.0, 0.0, 5.0)).unwrap();
/// assert!((hit.distance - 4.0).abs() < 1e-12);
/// // A vertex position snaps to that vertex.
/// let snapped = index.closest_point(&mesh, mesh.position(7)).unwrap();
/// assert_eq!(snapped.surface_point(&mesh, 1e-9), SurfacePoint::Vertex(7));
/// ```
#[derive(Clone, Debug)]
pub struct SurfaceIndex {
    faces: Bvh,
    /// The corners of each indexed face, in the order of `faces.items`: a query reads the
    /// triangles of a leaf from one place instead of chasing face and vertex indices.
    corners: Vec<[Vec3; 3]>,
    vertices: Bvh,
    /// The position of each indexed vertex, in the order of `vertices.items`.
    points: Vec<Vec3>,
}

/// The point of the surface nearest to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoint {
    /// The face the point lies on (one of them, when it is on an edge or a vertex).
    pub face: u32,
    /// Barycentric coordinates in the face, for its three corners: non-negative, summing to 1.
    pub bary: [f64; 3],
    /// The point, `bary`-weighted sum of the face corners.
    pub point: Vec3,
    /// Euclidean distance from the query point.
    pub distance: f64,
}

impl ClosestPoint {
    /// The point as a [`SurfacePoint`], simplified to an edge or vertex point when barycentric
    /// coordinates are at most `tol` (see [`SurfacePoint::simplified`]).
    ///
    /// # Example
    /// ```
    /// use trimetric::{shapes, spatial::SurfaceIndex, SurfacePoint, Vec3};
    /// let mesh = shapes::plane_grid(1, 1, 2.0, 2.0);
    /// let index = SurfaceIndex::new(&mesh);
    /// // Above the middle of the diagonal of the single cell.
    /// let hit = index.closest_point(&mesh, Vec3::new(0.0, 0.0, 1.0)).unwrap();
    /// let SurfacePoint::Edge { t, .. } = hit.surface_point(&mesh, 1e-12) else { panic!() };
    /// assert!((t - 0.5).abs() < 1e-15);
    /// ```
    pub fn surface_point(&self, mesh: &TriMesh, tol: f64) -> SurfacePoint {
        SurfacePoint::Face {
            face: self.face,
            bary: self.bary,
        }
        .simplified(mesh, tol)
    }
}

impl SurfaceIndex {
    /// Builds the index in O(n log n) for `n` faces.
    pub fn new(mesh: &TriMesh) -> SurfaceIndex {
        let faces: Vec<(u32, Aabb)> = (0..mesh.face_count() as u32)
            .filter_map(|f| {
                let [a, b, c] = mesh.faces()[f as usize];
                let corners = mesh.triangle(f);
                let usable = a != b && b != c && c != a && corners.iter().all(|p| p.is_finite());
                usable.then(|| {
                    (
                        f,
                        Aabb::from_point(corners[0])
                            .grow(corners[1])
                            .grow(corners[2]),
                    )
                })
            })
            .collect();
        let mut used = vec![false; mesh.vertex_count()];
        for &(f, _) in &faces {
            for v in mesh.faces()[f as usize] {
                used[v as usize] = true;
            }
        }
        let vertices: Vec<(u32, Aabb)> = (0..mesh.vertex_count() as u32)
            .filter(|&v| used[v as usize])
            .map(|v| (v, Aabb::from_point(mesh.position(v))))
            .collect();
        let (faces, vertices) = (Bvh::new(faces), Bvh::new(vertices));
        SurfaceIndex {
            corners: faces.items.iter().map(|&f| mesh.triangle(f)).collect(),
            points: vertices.items.iter().map(|&v| mesh.position(v)).collect(),
            faces,
            vertices,
        }
    }

    /// The point of the surface nearest to `p`; `None` when no face is indexed or `p` is not
    /// finite. Ties go to whichever face the traversal reaches first.
    ///
    /// # Example
    /// ```
    /// use trimetric::{shapes, spatial::SurfaceIndex, Vec3};
    /// let mesh = shapes::plane_grid(10, 10, 2.0, 2.0);
    /// let index = SurfaceIndex::new(&mesh);
    /// let hit = index.closest_point(&mesh, Vec3::new(0.33, -0.21, 0.5)).unwrap();
    /// assert!((hit.point - Vec3::new(0.33, -0.21, 0.0)).norm() < 1e-15);
    /// assert_eq!(hit.distance, 0.5);
    /// ```
    pub fn closest_point(&self, mesh: &TriMesh, p: Vec3) -> Option<ClosestPoint> {
        self.closest_point_below(mesh, p, f64::INFINITY)
    }

    /// [`closest_point`](Self::closest_point) where the surface comes within `max_distance`
    /// of `p`, else `None`: the same point, found without searching the parts of the mesh
    /// beyond (much faster for points far off the surface, as mirror images often are).
    ///
    /// # Example
    /// ```
    /// use trimetric::{shapes, spatial::SurfaceIndex, Vec3};
    /// let mesh = shapes::icosphere(1.0, 3);
    /// let index = SurfaceIndex::new(&mesh);
    /// let p = Vec3::new(0.0, 0.0, 5.0);
    /// assert!(index.closest_point_within(&mesh, p, 3.0).is_none());
    /// let hit = index.closest_point_within(&mesh, p, 4.5).unwrap();
    /// assert_eq!(Some(hit), index.closest_point(&mesh, p));
    /// ```
    pub fn closest_point_within(
        &self,
        mesh: &TriMesh,
        p: Vec3,
        max_distance: f64,
    ) -> Option<ClosestPoint> {
        // The squared bound with a margin, so that rounding never drops a point at the limit;
        // the exact test is on the distance itself.
        let bound = max_distance * (1.0 + 1e-9);
        self.closest_point_below(mesh, p, bound * bound)
            .filter(|hit| hit.distance <= max_distance)
    }

    /// The point of the surface nearest to `p` on the side of `toward`: among the faces'
    /// points closest to `p`, those `x` with `(x − p)·(toward − p) > 0`. For a point in a hole
    /// of the surface (the stomion of an open mouth) it picks the rim facing `toward` (the
    /// upper lip for a point above), where [`closest_point`](Self::closest_point) takes
    /// whichever rim is nearer. `None` when no face's closest point lies on that side.
    ///
    /// # Example
    /// ```
    /// use trimetric::{shapes, spatial::SurfaceIndex, Vec3};
    /// let mesh = shapes::icosphere(1.0, 3);
    /// let index = SurfaceIndex::new(&mesh);
    /// // From the centre, towards +z: a point near the north pole.
    /// let hit = index.closest_point_toward(&mesh, Vec3::ZERO, Vec3::new(0.0, 0.0, 5.0)).unwrap();
    /// assert!(hit.point.z > 0.0);
    /// let hit = index.closest_point_toward(&mesh, Vec3::ZERO, Vec3::new(0.0, 0.0, -5.0)).unwrap();
    /// assert!(hit.point.z < 0.0);
    /// ```
    pub fn closest_point_toward(
        &self,
        mesh: &TriMesh,
        p: Vec3,
        toward: Vec3,
    ) -> Option<ClosestPoint> {
        let direction = toward - p;
        self.closest_point_where(mesh, p, f64::INFINITY, |x| (x - p).dot(direction) > 0.0)
    }

    /// The closest point among faces closer than `sqrt(bound_squared)`.
    fn closest_point_below(
        &self,
        mesh: &TriMesh,
        p: Vec3,
        bound_squared: f64,
    ) -> Option<ClosestPoint> {
        self.closest_point_where(mesh, p, bound_squared, |_| true)
    }

    /// The closest point among the faces' closest points that are closer than
    /// `sqrt(bound_squared)` and `keep`.
    fn closest_point_where(
        &self,
        mesh: &TriMesh,
        p: Vec3,
        bound_squared: f64,
        keep: impl Fn(Vec3) -> bool,
    ) -> Option<ClosestPoint> {
        if !p.is_finite() {
            return None;
        }
        debug_assert!(
            self.corners.len() <= mesh.face_count(),
            "the index is of another mesh"
        );
        self.faces
            .nearest(p, bound_squared, |slot| {
                let corners = self.corners[slot];
                let bary = closest_on_triangle(p, corners);
                let point = corners[0] * bary[0] + corners[1] * bary[1] + corners[2] * bary[2];
                // A point left out counts as infinitely far: never nearer than its box.
                let d2 = if keep(point) {
                    (point - p).norm_squared()
                } else {
                    f64::INFINITY
                };
                (d2, (bary, point))
            })
            .filter(|(d2, _, _)| d2.is_finite())
            .map(|(d2, slot, (bary, point))| ClosestPoint {
                face: self.faces.items[slot],
                bary,
                point,
                distance: d2.sqrt(),
            })
    }

    /// The vertex nearest to `p` among the corners of the indexed faces; `None` when there is
    /// none or `p` is not finite.
    ///
    /// This is a separate search over the vertices: the nearest corner of the closest face is
    /// not always the nearest vertex (a long face can pass close by while all its corners are
    /// far away).
    ///
    /// # Example
    /// ```
    /// use trimetric::{shapes, spatial::SurfaceIndex, Vec3};
    /// let mesh = shapes::uv_sphere(1.0, 8, 16);
    /// let index = SurfaceIndex::new(&mesh);
    /// assert_eq!(index.nearest_vertex(&mesh, Vec3::new(0.1, 0.0, 3.0)), Some(0));
    /// ```
    pub fn nearest_vertex(&self, mesh: &TriMesh, p: Vec3) -> Option<u32> {
        if !p.is_finite() {
            return None;
        }
        debug_assert!(
            self.points.len() <= mesh.vertex_count(),
            "the index is of another mesh"
        );
        self.vertices
            .nearest(p, f64::INFINITY, |slot| {
                ((self.points[slot] - p).norm_squared(), ())
            })
            .map(|(_, slot, ())| self.vertices.items[slot])
    }
}

/// A bounding volume hierarchy over items identified by `u32`, nodes in depth-first order.
#[derive(Clone, Debug)]
struct Bvh {
    nodes: Vec<Node>,
    /// Item ids, grouped by leaf.
    items: Vec<u32>,
}

/// A leaf (`count > 0`) owns `items[start..start + count]`; an inner node (`count == 0`) has
/// its children at the next index and at `start`.
#[derive(Clone, Debug)]
struct Node {
    bounds: Aabb,
    start: u32,
    count: u32,
}

impl Bvh {
    /// Builds the hierarchy over `(id, bounding box)` entries.
    fn new(mut entries: Vec<(u32, Aabb)>) -> Bvh {
        let mut nodes = Vec::with_capacity(entries.len());
        if !entries.is_empty() {
            build(&mut entries, 0, 0, &mut nodes);
        }
        Bvh {
            nodes,
            items: entries.into_iter().map(|(id, _)| id).collect(),
        }
    }

    /// The item minimising `distance_squared`, which must return the squared distance from
    /// the query point `p` to the item in the given slot of `items` (never less than to its
    /// box) and a payload, among the items closer than `bound` (squared); boxes beyond it are
    /// never opened. Returns the distance, the slot and the payload.
    fn nearest<T>(
        &self,
        p: Vec3,
        bound: f64,
        mut distance_squared: impl FnMut(usize) -> (f64, T),
    ) -> Option<(f64, usize, T)> {
        let root = self.nodes.first()?;
        let mut best: Option<(f64, usize, T)> = None;
        let mut best_d2 = bound;
        let mut stack = [(0u32, 0.0f64); STACK_SIZE];
        stack[0] = (0, root.bounds.distance_squared(p));
        let mut len = 1;
        while len > 0 {
            len -= 1;
            let (n, box_d2) = stack[len];
            if box_d2 >= best_d2 {
                continue;
            }
            let node = &self.nodes[n as usize];
            if node.count > 0 {
                let start = node.start as usize;
                for slot in start..start + node.count as usize {
                    let (d2, payload) = distance_squared(slot);
                    if d2 < best_d2 {
                        best_d2 = d2;
                        best = Some((d2, slot, payload));
                    }
                }
            } else {
                let child = |c: u32| (c, self.nodes[c as usize].bounds.distance_squared(p));
                let (left, right) = (child(n + 1), child(node.start));
                let (near, far) = if left.1 <= right.1 {
                    (left, right)
                } else {
                    (right, left)
                };
                // The nearer child goes on top, to be searched first.
                for child in [far, near] {
                    if child.1 < best_d2 {
                        stack[len] = child;
                        len += 1;
                    }
                }
            }
        }
        best
    }
}

/// Appends the subtree over `entries` (which start at `items[start]`) to `nodes`, reordering
/// `entries` so that every leaf's items are contiguous.
fn build(entries: &mut [(u32, Aabb)], start: usize, depth: usize, nodes: &mut Vec<Node>) {
    debug_assert!(depth <= 30, "median splits bound the depth");
    let bounds = entries[1..].iter().fold(entries[0].1, |b, e| b.union(e.1));
    let index = nodes.len();
    nodes.push(Node {
        bounds,
        start: start as u32,
        count: entries.len() as u32,
    });
    if entries.len() <= LEAF_SIZE {
        return;
    }
    let centre = |e: &(u32, Aabb)| e.1.center();
    let first = Aabb::from_point(centre(&entries[0]));
    let spread = entries[1..].iter().fold(first, |b, e| b.grow(centre(e)));
    let extent = spread.max - spread.min;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = entries.len() / 2;
    entries.select_nth_unstable_by(mid, |a, b| centre(a)[axis].total_cmp(&centre(b)[axis]));
    let (left, right) = entries.split_at_mut(mid);
    build(left, start, depth + 1, nodes);
    nodes[index].start = nodes.len() as u32;
    nodes[index].count = 0;
    build(right, start + mid, depth + 1, nodes);
}

/// Barycentric coordinates of the point of triangle `[a, b, c]` nearest to `p`: non-negative,
/// summing to 1, never NaN for finite input.
///
/// Voronoi-region method of Ericson, *Real-Time Collision Detection*, §5.1.5; degenerate
/// triangles (see [`DEGENERATE`]) are handled as their three sides.
fn closest_on_triangle(p: Vec3, [a, b, c]: [Vec3; 3]) -> [f64; 3] {
    let (ab, ac, bc) = (b - a, c - a, c - b);
    let longest = ab
        .norm_squared()
        .max(ac.norm_squared())
        .max(bc.norm_squared());
    if ab.cross(ac).norm_squared() <= DEGENERATE * longest * longest {
        return closest_on_sides(p, [a, b, c]);
    }
    let ap = p - a;
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return [0.0, 1.0, 0.0];
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = clamp01(d1 / (d1 - d3));
        return [1.0 - v, v, 0.0];
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return [0.0, 0.0, 1.0];
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = clamp01(d2 / (d2 - d6));
        return [1.0 - w, 0.0, w];
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = clamp01((d4 - d3) / ((d4 - d3) + (d5 - d6)));
        return [0.0, 1.0 - w, w];
    }
    // Inside the face. Rounding can leave one region value slightly negative.
    let (u, v, w) = (va.max(0.0), vb.max(0.0), vc.max(0.0));
    let sum = u + v + w;
    if sum > 0.0 {
        [u / sum, v / sum, w / sum]
    } else {
        closest_on_sides(p, [a, b, c])
    }
}

/// Barycentric coordinates of the point nearest to `p` on the three sides of `[a, b, c]`.
fn closest_on_sides(p: Vec3, corners: [Vec3; 3]) -> [f64; 3] {
    let mut best = ([1.0, 0.0, 0.0], f64::INFINITY);
    for i in 0..3 {
        let j = (i + 1) % 3;
        let (from, side) = (corners[i], corners[j] - corners[i]);
        let length2 = side.norm_squared();
        let t = if length2 > 0.0 {
            clamp01((p - from).dot(side) / length2)
        } else {
            0.0
        };
        let d2 = (from + side * t - p).norm_squared();
        if d2 < best.1 {
            let mut bary = [0.0; 3];
            bary[i] = 1.0 - t;
            bary[j] = t;
            best = (bary, d2);
        }
    }
    best.0
}

/// `t` clamped to [0, 1], NaN to 0.
fn clamp01(t: f64) -> f64 {
    if t > 0.0 {
        t.min(1.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {

    use rayon::prelude::*;

    use super::*;
    use crate::shapes::{self, SplitMix64};

    fn random_point(rng: &mut SplitMix64, bbox: Aabb, margin: f64) -> Vec3 {
        let mut coordinate = |lo: f64, hi: f64| lerp(lo - margin, hi + margin, rng.next_f64());
        Vec3::new(
            coordinate(bbox.min.x, bbox.max.x),
            coordinate(bbox.min.y, bbox.max.y),
            coordinate(bbox.min.z, bbox.max.z),
        )
    }

    fn lerp(a: f64, b: f64, t: f64) -> f64 {
        a + (b - a) * t
    }

    fn brute_force_distance(mesh: &TriMesh, p: Vec3) -> f64 {
        (0..mesh.face_count() as u32)
            .map(|f| {
                let t = mesh.triangle(f);
                let q = closest_on_triangle(p, t);
                (t[0] * q[0] + t[1] * q[1] + t[2] * q[2]).distance(p)
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn brute_force_vertex_distance(mesh: &TriMesh, p: Vec3) -> f64 {
        mesh.positions()
            .iter()
            .map(|q| q.distance(p))
            .fold(f64::INFINITY, f64::min)
    }

    fn assert_consistent(mesh: &TriMesh, hit: &ClosestPoint, p: Vec3) {
        assert!(
            hit.bary.iter().all(|&x| (0.0..=1.0).contains(&x)),
            "{hit:?}"
        );
        assert!((hit.bary.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let on_face = SurfacePoint::Face {
            face: hit.face,
            bary: hit.bary,
        }
        .position(mesh);
        assert_eq!(on_face, hit.point);
        assert!((hit.point.distance(p) - hit.distance).abs() <= 1e-15 * hit.distance.max(1.0));
    }

    fn compare_with_brute_force(mesh: &TriMesh, queries: usize, margin: f64, seed: u64) {
        let index = SurfaceIndex::new(mesh);
        let bbox = mesh.bounding_box().unwrap();
        let mut rng = SplitMix64::new(seed);
        for _ in 0..queries {
            let p = random_point(&mut rng, bbox, margin);
            let hit = index.closest_point(mesh, p).unwrap();
            assert_consistent(mesh, &hit, p);
            let exact = brute_force_distance(mesh, p);
            assert!(
                (hit.distance - exact).abs() <= 1e-14 * exact.max(1.0),
                "{p:?}: {hit:?}"
            );
            // Bounded queries: the same hit where the surface is near enough, else none.
            for max in [0.5 * exact, exact, 1.5 * exact] {
                let bounded = index.closest_point_within(mesh, p, max);
                assert_eq!(
                    bounded,
                    (hit.distance <= max).then_some(hit),
                    "{p:?} within {max}"
                );
            }
            let v = index.nearest_vertex(mesh, p).unwrap();
            let vertex_distance = mesh.position(v).distance(p);
            assert_eq!(vertex_distance, brute_force_vertex_distance(mesh, p));
            assert!(vertex_distance >= hit.distance);
        }
    }

    #[test]
    fn matches_brute_force_on_icosphere() {
        compare_with_brute_force(&shapes::icosphere(1.0, 3), 2000, 0.5, 1);
    }

    #[test]
    fn matches_brute_force_on_perturbed_plane() {
        compare_with_brute_force(
            &shapes::perturbed_plane_grid(30, 20, 3.0, 2.0, 0.3, 2),
            2000,
            0.3,
            2,
        );
    }

    #[test]
    fn matches_brute_force_on_torus() {
        compare_with_brute_force(&shapes::torus(2.0, 0.7, 40, 20), 2000, 0.5, 3);
    }

    #[test]
    fn matches_brute_force_on_jittered_sphere_far_away() {
        compare_with_brute_force(&shapes::jittered_sphere(1.0, 3, 0.3, 4), 500, 1e3, 4);
    }

    #[test]
    fn points_on_the_surface_snap_exactly() {
        let mesh = shapes::jittered_sphere(1.0, 3, 0.3, 9);
        let conn = mesh.connectivity();
        let index = SurfaceIndex::new(&mesh);
        for v in 0..mesh.vertex_count() as u32 {
            let hit = index.closest_point(&mesh, mesh.position(v)).unwrap();
            assert_eq!(hit.distance, 0.0);
            assert_eq!(hit.surface_point(&mesh, 1e-9), SurfacePoint::Vertex(v));
        }
        for e in 0..conn.edge_count() as u32 {
            let [a, b] = conn.edge_vertices(e);
            let p = mesh.position(a).lerp(mesh.position(b), 0.3);
            let hit = index.closest_point(&mesh, p).unwrap();
            assert!(hit.distance < 1e-15);
            let SurfacePoint::Edge { edge, t } = hit.surface_point(&mesh, 1e-9) else {
                panic!("edge {e}: {hit:?}");
            };
            assert_eq!(edge, e);
            assert!((t - 0.3).abs() < 1e-12);
        }
        let mut rng = SplitMix64::new(10);
        for f in 0..mesh.face_count() as u32 {
            let (s, t) = (rng.next_f64(), rng.next_f64());
            let bary = [
                0.1 + 0.8 * s * (1.0 - t),
                0.1 + 0.8 * s * t,
                0.1 + 0.8 * (1.0 - s),
            ];
            let sum = bary.iter().sum::<f64>();
            let bary = bary.map(|x| x / sum);
            let p = SurfacePoint::Face { face: f, bary }.position(&mesh);
            let hit = index.closest_point(&mesh, p).unwrap();
            assert!(hit.distance < 1e-15);
            assert_eq!(hit.face, f);
            assert!(hit
                .bary
                .iter()
                .zip(bary)
                .all(|(x, y)| (x - y).abs() < 1e-12));
        }
    }

    #[test]
    fn nearest_vertex_is_not_a_corner_of_the_closest_face() {
        let v = |x, y, z| Vec3::new(x, y, z);
        let positions = vec![
            v(-10.0, 0.0, 0.0),
            v(10.0, 0.0, 0.0),
            v(0.0, 1.0, 0.0),
            v(0.0, 0.0, 1.2),
            v(1.0, 0.0, 1.2),
            v(0.0, 1.0, 1.2),
        ];
        let mesh = TriMesh::new(positions, vec![[0, 1, 2], [3, 4, 5]]).unwrap();
        let index = SurfaceIndex::new(&mesh);
        let p = v(0.0, 0.0, 0.5);
        assert_eq!(index.closest_point(&mesh, p).unwrap().face, 0);
        assert_eq!(index.nearest_vertex(&mesh, p), Some(3));
    }

    #[test]
    fn degenerate_triangles_are_segments_or_points() {
        let v = |x, y, z| Vec3::new(x, y, z);
        let positions = vec![
            // Collinear, the middle corner last.
            v(0.0, 0.0, 0.0),
            v(2.0, 0.0, 0.0),
            v(1.0, 0.0, 0.0),
            // Two coincident corners.
            v(0.0, 5.0, 0.0),
            v(0.0, 5.0, 0.0),
            v(1.0, 5.0, 0.0),
            // Three coincident corners.
            v(0.0, 0.0, 9.0),
            v(0.0, 0.0, 9.0),
            v(0.0, 0.0, 9.0),
            // A sliver below the threshold.
            v(0.0, -3.0, 0.0),
            v(1.0, -3.0, 0.0),
            v(0.5, -3.0, 1e-7),
        ];
        let faces = vec![[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11]];
        let mesh = TriMesh::new(positions, faces).unwrap();
        let index = SurfaceIndex::new(&mesh);
        let cases = [
            (v(1.5, 1.0, 0.0), 0, 1.0),
            (v(-1.0, 0.0, 0.0), 0, 1.0),
            (v(0.5, 5.0, 2.0), 1, 2.0),
            (v(-3.0, 5.0, 4.0), 1, 5.0),
            (v(0.0, 3.0, 9.0), 2, 3.0),
            (v(0.5, -3.0, -1.0), 3, 1.0),
        ];
        for (p, face, distance) in cases {
            let hit = index.closest_point(&mesh, p).unwrap();
            assert_consistent(&mesh, &hit, p);
            assert_eq!(hit.face, face, "{p:?}");
            assert!((hit.distance - distance).abs() < 1e-12, "{p:?}: {hit:?}");
        }
        // Directly: no NaN from any corner arrangement, including tiny and huge scales.
        let mut rng = SplitMix64::new(11);
        for scale in [1e-150, 1e-8, 1.0, 1e8, 1e150] {
            let a = v(rng.next_f64(), rng.next_f64(), rng.next_f64()) * scale;
            let b = v(rng.next_f64(), rng.next_f64(), rng.next_f64()) * scale;
            for corners in [
                [a, a, a],
                [a, a, b],
                [a, b, a],
                [b, a, a],
                [a, b, a.lerp(b, 0.25)],
            ] {
                let p = v(rng.next_f64(), rng.next_f64(), rng.next_f64()) * scale;
                let bary = closest_on_triangle(p, corners);
                assert!(bary.iter().all(|x| (0.0..=1.0).contains(x)), "{bary:?}");
                assert!((bary.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn closest_on_triangle_beats_dense_sampling() {
        // No sampled point of the triangle may be nearer than the returned one; slivers and
        // obtuse triangles included.
        let mut rng = SplitMix64::new(12);
        let mut random = |s: f64| Vec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * s;
        for case in 0..300 {
            let (a, b) = (random(1.0), random(1.0));
            let c = match case % 3 {
                0 => random(1.0),
                1 => a.lerp(b, 0.7) + random(1e-4),
                _ => a.lerp(b, 1.5) + random(1e-3),
            };
            let p = random(2.0) - Vec3::new(0.5, 0.5, 0.5);
            let bary = closest_on_triangle(p, [a, b, c]);
            let d = (a * bary[0] + b * bary[1] + c * bary[2]).distance(p);
            let n = 60;
            for i in 0..=n {
                for j in 0..=n - i {
                    let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                    let q = a * (1.0 - u - v) + b * u + c * v;
                    assert!(d <= q.distance(p) + 1e-12, "case {case}");
                }
            }
        }
    }

    #[test]
    fn empty_and_non_finite() {
        let empty = TriMesh::new(vec![], vec![]).unwrap();
        let index = SurfaceIndex::new(&empty);
        assert_eq!(index.closest_point(&empty, Vec3::ZERO), None);
        assert_eq!(index.nearest_vertex(&empty, Vec3::ZERO), None);
        let v = |x, y, z| Vec3::new(x, y, z);
        let positions = vec![
            v(0.0, 0.0, 0.0),
            v(1.0, 0.0, 0.0),
            v(0.0, 1.0, 0.0),
            v(f64::NAN, 0.0, 0.0),
            v(5.0, 5.0, 5.0),
        ];
        // Face 1 has a NaN corner, face 2 repeats a vertex; vertex 4 is on neither kept face.
        let mesh = TriMesh::new(positions, vec![[0, 1, 2], [1, 3, 2], [4, 4, 0]]).unwrap();
        let index = SurfaceIndex::new(&mesh);
        let hit = index.closest_point(&mesh, v(4.0, 3.9, 4.0)).unwrap();
        assert_eq!(hit.face, 0);
        assert_eq!(index.nearest_vertex(&mesh, v(4.0, 3.9, 4.0)), Some(1));
        assert_eq!(index.closest_point(&mesh, v(f64::NAN, 0.0, 0.0)), None);
        assert_eq!(
            index.nearest_vertex(&mesh, v(0.0, f64::INFINITY, 0.0)),
            None
        );
        let only_nan = TriMesh::new(vec![v(f64::NAN, 0.0, 0.0); 3], vec![[0, 1, 2]]).unwrap();
        assert_eq!(
            SurfaceIndex::new(&only_nan).closest_point(&only_nan, Vec3::ZERO),
            None
        );
    }

    #[test]
    fn concurrent_queries_agree() {
        fn assert_send_sync<T: Send + Sync>() {}
        assert_send_sync::<SurfaceIndex>();
        let mesh = shapes::torus(1.0, 0.3, 60, 30);
        let index = SurfaceIndex::new(&mesh);
        let mut rng = SplitMix64::new(13);
        let bbox = mesh.bounding_box().unwrap();
        let points: Vec<Vec3> = (0..5000)
            .map(|_| random_point(&mut rng, bbox, 0.2))
            .collect();
        let parallel: Vec<_> = points
            .par_iter()
            .map(|&p| index.closest_point(&mesh, p))
            .collect();
        let serial: Vec<_> = points
            .iter()
            .map(|&p| index.closest_point(&mesh, p))
            .collect();
        assert_eq!(parallel, serial);
    }
}
