//! Intrinsic Delaunay triangulation: the same surface, re-triangulated by edge flips that
//! follow the surface's own metric, until every edge is Delaunay.
//!
//! Raw scans are full of slivers and needles, where the cotangent weights of the mesh's own
//! triangles turn large and negative and the finite-element operators lose accuracy. Bobenko
//! and Springborn (2007) showed that flipping edges *intrinsically* (the new edge is the
//! straight line across the two triangles unfolded into the plane, so its length follows from
//! the old edge lengths) reaches a Delaunay triangulation of the same piecewise-flat metric,
//! whose cotangent Laplacian has non-negative weights (Sharp, Soliman and Crane, *Navigating
//! intrinsic triangulations*, 2019). The vertices stay the mesh's own, so functions on
//! vertices keep their meaning; only the triangles (and their number of sides at a vertex)
//! change.
//!
//! Before flipping, every edge is lengthened by the same small amount so that each triangle
//! satisfies the triangle inequality by at least 10⁻⁶ of the mean edge length (the
//! "mollification" of Sharp and Crane, *A Laplacian for nonmanifold triangle meshes*, 2020):
//! exactly flat triangles (three collinear corners) then have a well-defined shape.
//!
//! Only edges with two consistently oriented faces are flipped; boundary edges, edges of
//! inconsistently oriented faces and edges shared by more than two faces stay. Faces that
//! repeat a vertex are left out.
//!
//! A boundary edge whose opposite angle is obtuse keeps a negative cotangent weight, and on
//! scans with ragged rims those break the heat method's far field (the raw range map's rim:
//! 420 such edges, and a region 40% short behind them). [`IntrinsicTriangulation::tufted_delaunay`]
//! flips them too, on the *tufted cover* of Sharp and Crane (2020): every face twice, a front
//! and a back, the backs glued to each other like the fronts and each boundary edge glued to
//! the back of its own face, so that the cover is closed along the boundary. A flipped
//! boundary edge becomes an edge from the opposite corner round the boundary to itself, and
//! the faces beside it repeat that corner; their cotangent formulas still hold, and a loop
//! carries no flux.

use crate::math::Vec3;
use crate::mesh::{TriMesh, INVALID};
use crate::validate::has_repeated_index;

/// Triangles satisfy the triangle inequality by at least this fraction of the mean edge
/// length after mollification.
const MOLLIFY_FRACTION: f64 = 1e-6;

/// An edge is flipped when the cotangents of the two angles opposite it sum to less than
/// this (zero is the Delaunay condition; the margin keeps rounding from flipping back and
/// forth between two equally good diagonals).
const FLIP_BELOW: f64 = -1e-12;

/// The twin of a side on the mesh's boundary (where the tufted cover glues the back).
const BOUNDARY: u32 = INVALID - 1;

/// Whether a twin entry names a side (not [`INVALID`] or [`BOUNDARY`]).
fn has_twin(twin: u32) -> bool {
    twin < BOUNDARY
}

/// A triangulation of a mesh's vertices with the mesh's metric (edge lengths), made
/// Delaunay by intrinsic edge flips.
///
/// # Example
/// ```
/// use trimetric::{intrinsic::IntrinsicTriangulation, TriMesh, Vec3};
/// let p = |x, y| Vec3::new(x, y, 0.0);
/// // A flat rhombus split along its long diagonal 0–2: the angles opposite it, at the
/// // blunt corners 1 and 3, sum to far more than 180°, so the edge is flipped to 1–3.
/// let rhombus = TriMesh::new(
///     vec![p(0.0, 0.0), p(1.0, -0.05), p(2.0, 0.0), p(1.0, 0.05)],
///     vec![[0, 1, 2], [0, 2, 3]],
/// )?;
/// let t = IntrinsicTriangulation::delaunay(&rhombus);
/// assert_eq!(t.flip_count(), 1);
/// assert!(t.is_delaunay());
/// let sides = t.faces().iter().zip(0..).flat_map(|(_, f)| t.side_lengths(f));
/// assert!(sides.fold(0.0, f64::max) < 1.01); // the 2-long diagonal is gone
/// # Ok::<(), trimetric::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct IntrinsicTriangulation {
    faces: Vec<[u32; 3]>,
    /// `lengths[3 f + i]`: the side of face `f` from its corner `i` to corner `i + 1`.
    lengths: Vec<f64>,
    /// The opposite side in the neighbouring face; [`BOUNDARY`] on the mesh's boundary,
    /// [`INVALID`] where there is no face to flip with for another reason (see
    /// [`has_twin`]).
    /// flip with.
    twin: Vec<u32>,
    flips: usize,
    /// Per face: changed by a flip.
    flipped: Vec<bool>,
    /// The tufted cover's front faces (the first half of `faces`), or 0 for a plain one.
    fronts: usize,
}

impl IntrinsicTriangulation {
    /// The intrinsic Delaunay triangulation of `mesh` (mollified as in the [module
    /// docs](self)).
    pub fn delaunay(mesh: &TriMesh) -> Self {
        let mut triangulation = Self::of_mesh(mesh);
        triangulation.mollify(MOLLIFY_FRACTION * mesh.mean_edge_length());
        triangulation.flip_to_delaunay();
        triangulation
    }

    /// The intrinsic Delaunay triangulation of the tufted cover of `mesh` (see the [module
    /// docs](self)): every face of the surface appears twice, so operators assembled on it
    /// are twice the surface's (which cancels in ratios such as the heat method's), and its
    /// boundary edges are Delaunay too, so its cotangent weights are all non-negative where
    /// the mesh is manifold.
    ///
    /// ```
    /// use trimetric::{intrinsic::IntrinsicTriangulation, TriMesh, Vec3};
    /// let p = |x, y| Vec3::new(x, y, 0.0);
    /// // One flat triangle with an obtuse corner opposite its long side (a boundary edge).
    /// let sliver = TriMesh::new(vec![p(0.0, 0.0), p(2.0, 0.0), p(1.0, 0.1)], vec![[0, 1, 2]])?;
    /// assert_eq!(IntrinsicTriangulation::delaunay(&sliver).flip_count(), 0);
    /// let cover = IntrinsicTriangulation::tufted_delaunay(&sliver);
    /// assert_eq!(cover.faces().len(), 2);
    /// assert_eq!(cover.flip_count(), 1);
    /// assert!(cover.is_delaunay());
    /// # Ok::<(), trimetric::Error>(())
    /// ```
    pub fn tufted_delaunay(mesh: &TriMesh) -> Self {
        // The interior first, on one sheet: the back is then the mirror of the front, and the
        // second round of flips only reaches the faces the boundary's flips change.
        let mut triangulation = Self::delaunay(mesh);
        triangulation.add_back_faces();
        triangulation.flip_to_delaunay();
        triangulation
    }

    /// The faces that cover the surface once, with their weights: every face of a plain
    /// triangulation with weight 1; on a tufted cover, a front whose back is still its mirror
    /// image (neither was flipped) with weight 1 and without its back, and the faces of the
    /// parts where flips separated the two sheets with weight ½ each. Operators summed over
    /// these faces with these weights are the surface's (not twice them), at little more than
    /// the cost of the mesh's own faces.
    pub fn surface_faces(&self) -> Vec<(usize, f64)> {
        if self.fronts == 0 {
            return (0..self.faces.len()).map(|f| (f, 1.0)).collect();
        }
        let separated = |f: usize| self.flipped[f] || self.flipped[f + self.fronts];
        let fronts = (0..self.fronts).map(|f| (f, if separated(f) { 0.5 } else { 1.0 }));
        let backs = (0..self.fronts)
            .filter(|&f| separated(f))
            .map(|f| (f + self.fronts, 0.5));
        fronts.chain(backs).collect()
    }

    /// Adds the back of every face: glued to each other like the fronts, and across each
    /// boundary edge to the front of the same face.
    fn add_back_faces(&mut self) {
        let fronts = self.faces.len() as u32;
        self.fronts = fronts as usize;
        // Back side j of a face runs along front side BACK_OF[j], the other way.
        const BACK_OF: [u32; 3] = [2, 1, 0];
        for f in 0..fronts as usize {
            let [a, b, c] = self.faces[f];
            self.faces.push([a, c, b]);
        }
        for f in 0..fronts {
            for j in 0..3 {
                let front = 3 * f + BACK_OF[j as usize];
                self.lengths.push(self.lengths[front as usize]);
                let twin = self.twin[front as usize];
                let back = 3 * (fronts + f) + j;
                let glued = if has_twin(twin) {
                    3 * (fronts + twin / 3) + BACK_OF[(twin % 3) as usize]
                } else if twin == BOUNDARY {
                    self.twin[front as usize] = back;
                    front
                } else {
                    INVALID
                };
                self.twin.push(glued);
            }
        }
    }

    /// The mesh's own triangles (those that do not repeat a vertex) and edge lengths.
    fn of_mesh(mesh: &TriMesh) -> Self {
        let conn = mesh.connectivity();
        let kept: Vec<u32> = (0..mesh.face_count() as u32)
            .filter(|&f| !has_repeated_index(mesh.faces()[f as usize]))
            .collect();
        let mut new_index = vec![INVALID; mesh.face_count()];
        for (k, &f) in kept.iter().enumerate() {
            new_index[f as usize] = k as u32;
        }
        let faces: Vec<[u32; 3]> = kept.iter().map(|&f| mesh.faces()[f as usize]).collect();
        let lengths = faces
            .iter()
            .flat_map(|&[a, b, c]| {
                let p = |v: u32| mesh.position(v);
                [
                    p(a).distance(p(b)),
                    p(b).distance(p(c)),
                    p(c).distance(p(a)),
                ]
            })
            .collect();
        let twin = kept
            .iter()
            .flat_map(|&f| {
                let new_index = &new_index;
                (0..3).map(move |i| {
                    conn.twin(3 * f + i).map_or_else(
                        || {
                            if conn.is_boundary_halfedge(3 * f + i) {
                                BOUNDARY
                            } else {
                                INVALID
                            }
                        },
                        |t| 3 * new_index[(t / 3) as usize] + t % 3,
                    )
                })
            })
            .collect();
        IntrinsicTriangulation {
            faces,
            lengths,
            twin,
            flips: 0,
            flipped: Vec::new(),
            fronts: 0,
        }
    }

    /// The triangles (vertex indices of the mesh, counter-clockwise as in the mesh).
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// Number of edge flips the triangulation took to become Delaunay.
    pub fn flip_count(&self) -> usize {
        self.flips
    }

    /// The side lengths of face `f`: from corner 0 to 1, 1 to 2, 2 to 0.
    pub fn side_lengths(&self, f: usize) -> [f64; 3] {
        [
            self.lengths[3 * f],
            self.lengths[3 * f + 1],
            self.lengths[3 * f + 2],
        ]
    }

    /// Face `f` laid out in the plane z = 0: corner 0 at the origin, corner 1 on the +x axis,
    /// corner 2 above it. Any formula on a triangle's corner positions applies to it.
    pub fn layout(&self, f: usize) -> [Vec3; 3] {
        let [l0, l1, l2] = self.side_lengths(f);
        let x = (l0 * l0 + l2 * l2 - l1 * l1) / (2.0 * l0);
        let y = (l2 * l2 - x * x).max(0.0).sqrt();
        [Vec3::ZERO, Vec3::new(l0, 0.0, 0.0), Vec3::new(x, y, 0.0)]
    }

    /// True when no flippable edge violates the Delaunay condition (beyond rounding).
    pub fn is_delaunay(&self) -> bool {
        (0..self.twin.len() as u32).all(|h| !self.wants_flip(h))
    }

    /// Lengthens every edge by the least amount that gives every triangle a margin of
    /// `margin` in its triangle inequalities.
    fn mollify(&mut self, margin: f64) {
        let shortfall = (0..self.faces.len())
            .flat_map(|f| {
                let l = self.side_lengths(f);
                (0..3).map(move |i| margin - (l[(i + 1) % 3] + l[(i + 2) % 3] - l[i]))
            })
            .fold(0.0, f64::max);
        if shortfall > 0.0 {
            self.lengths.iter_mut().for_each(|l| *l += shortfall);
        }
    }

    /// Flips non-Delaunay edges until none is left.
    fn flip_to_delaunay(&mut self) {
        self.flipped = vec![false; self.faces.len()];
        let mut stack: Vec<u32> = (0..self.twin.len() as u32)
            .filter(|&h| has_twin(self.twin[h as usize]) && h < self.twin[h as usize])
            .collect();
        // Each flip removes a non-Delaunay edge for good in exact arithmetic; the cap only
        // guards against rounding cycling between two nearly equal diagonals.
        let limit = 10 * self.twin.len();
        while let Some(h) = stack.pop() {
            if self.flips >= limit {
                break;
            }
            if !self.wants_flip(h) {
                continue;
            }
            let (f, g) = (h / 3, self.twin[h as usize] / 3);
            if self.flip(h) {
                // The four outer sides of the new pair of faces (see `flip`).
                stack.extend([3 * f, 3 * f + 2, 3 * g, 3 * g + 1]);
            }
        }
    }

    /// Whether the edge of side `h` has a neighbour across and fails the Delaunay condition.
    fn wants_flip(&self, h: u32) -> bool {
        let t = self.twin[h as usize];
        has_twin(t) && self.opposite_cotangent(h) + self.opposite_cotangent(t) < FLIP_BELOW
    }

    /// Cotangent of the angle of side `h`'s face opposite that side.
    fn opposite_cotangent(&self, h: u32) -> f64 {
        let (a, b, c) = (
            self.lengths[h as usize],
            self.lengths[next(h) as usize],
            self.lengths[prev(h) as usize],
        );
        (b * b + c * c - a * a) / (4.0 * triangle_area(a, b, c))
    }

    /// Replaces the edge of side `h` by the other diagonal of its two triangles; false (and
    /// nothing changed) if that would leave a triangle without area.
    fn flip(&mut self, h: u32) -> bool {
        let t = self.twin[h as usize];
        let (f, g) = ((h / 3) as usize, (t / 3) as usize);
        // Face f = (a, b, c) with h from a to b; face g = (b, a, d) with t from b to a.
        let (a, b) = (corner(&self.faces, h), corner(&self.faces, next(h)));
        let (c, d) = (corner(&self.faces, prev(h)), corner(&self.faces, prev(t)));
        let l = |s: u32| self.lengths[s as usize];
        let (ab, bc, ca, ad, db) = (l(h), l(next(h)), l(prev(h)), l(next(t)), l(prev(t)));
        // Unfold: a at the origin, b on +x, c above, d below.
        let place = |side_a: f64, side_b: f64, below: bool| {
            let x = (ab * ab + side_a * side_a - side_b * side_b) / (2.0 * ab);
            let y = (side_a * side_a - x * x).max(0.0).sqrt();
            (x, if below { -y } else { y })
        };
        let (cx, cy) = place(ca, bc, false);
        let (dx, dy) = place(ad, db, true);
        let cd = (cx - dx).hypot(cy - dy);
        if triangle_area(ad, cd, ca) <= 0.0 || triangle_area(db, bc, cd) <= 0.0 {
            return false;
        }
        // New faces: f = (a, d, c), g = (d, b, c); sides [a→d, d→c, c→a] and [d→b, b→c, c→d].
        let (fs, gs) = (3 * f as u32, 3 * g as u32);
        let moved = [
            (next(t), fs, ad),
            (prev(h), fs + 2, ca),
            (prev(t), gs, db),
            (next(h), gs + 1, bc),
        ];
        let old_twins = moved.map(|(old, _, _)| self.twin[old as usize]);
        let renamed = |side: u32| moved.iter().find(|m| m.0 == side).map_or(side, |m| m.1);
        self.faces[f] = [a, d, c];
        self.faces[g] = [d, b, c];
        for (&(_, new, length), &old_twin) in moved.iter().zip(&old_twins) {
            self.lengths[new as usize] = length;
            let twin = if !has_twin(old_twin) || old_twin == h || old_twin == t {
                old_twin
            } else {
                renamed(old_twin)
            };
            self.twin[new as usize] = twin;
            if has_twin(twin) {
                self.twin[twin as usize] = new;
            }
        }
        self.lengths[(fs + 1) as usize] = cd;
        self.lengths[(gs + 2) as usize] = cd;
        self.twin[(fs + 1) as usize] = gs + 2;
        self.twin[(gs + 2) as usize] = fs + 1;
        self.flips += 1;
        self.flipped[f] = true;
        self.flipped[g] = true;
        true
    }
}

/// Next side in the same face.
fn next(h: u32) -> u32 {
    3 * (h / 3) + (h + 1) % 3
}

/// Previous side in the same face.
fn prev(h: u32) -> u32 {
    3 * (h / 3) + (h + 2) % 3
}

/// The corner side `h` starts at.
fn corner(faces: &[[u32; 3]], h: u32) -> u32 {
    faces[(h / 3) as usize][(h % 3) as usize]
}

/// Area of a triangle from its side lengths (Kahan's stable form of Heron's formula); zero
/// when the lengths violate the triangle inequality.
fn triangle_area(a: f64, b: f64, c: f64) -> f64 {
    let mut s = [a, b, c];
    s.sort_by(|x, y| y.total_cmp(x));
    let [a, b, c] = s;
    let product = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    0.25 * product.max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::shapes;

    /// Total area of the triangulation (flips keep it: both diagonals split the same flat
    /// quadrilateral).
    fn area(t: &IntrinsicTriangulation) -> f64 {
        (0..t.faces().len())
            .map(|f| {
                let [a, b, c] = t.side_lengths(f);
                triangle_area(a, b, c)
            })
            .sum()
    }

    /// The smallest edge weight `Σ cot/2` over the faces `faces` with weights.
    fn least_weight(t: &IntrinsicTriangulation, faces: &[(usize, f64)]) -> f64 {
        let mut weights = std::collections::HashMap::new();
        for &(f, w) in faces {
            let [a, b, c] = t.layout(f);
            let cot = crate::laplacian::triangle_cotangents(&[a, b, c]);
            let corners = t.faces()[f];
            for k in 0..3 {
                let (u, v) = (corners[(k + 1) % 3], corners[(k + 2) % 3]);
                if u != v {
                    *weights.entry((u.min(v), u.max(v))).or_insert(0.0) += 0.5 * w * cot[k];
                }
            }
        }
        weights.into_values().fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_tufted_cover_makes_boundary_weights_non_negative_and_covers_the_surface_once() {
        // A jittered grid whose row next to the top rim is pushed almost onto it: the
        // triangles on the rim get corners near 180° opposite their boundary edges.
        let (positions, faces) =
            shapes::perturbed_plane_grid(30, 30, 1.0, 1.0, 0.2, 7).into_parts();
        let spacing = 1.0 / 30.0;
        let positions = positions
            .into_iter()
            .map(|p| {
                let below_rim = (0.5 - p.y - spacing).abs() < 0.3 * spacing;
                if below_rim {
                    Vec3::new(p.x, 0.5 - 0.1 * spacing, p.z)
                } else {
                    p
                }
            })
            .collect();
        let mesh = TriMesh::new(positions, faces).unwrap();
        let plain = IntrinsicTriangulation::delaunay(&mesh);
        let tufted = IntrinsicTriangulation::tufted_delaunay(&mesh);
        assert!(tufted.is_delaunay());
        assert!(
            least_weight(&plain, &plain.surface_faces()) < -0.1,
            "no obtuse rim corner"
        );
        let once = tufted.surface_faces();
        assert!(least_weight(&tufted, &once) > -1e-12);
        let covered: f64 = once
            .iter()
            .map(|&(f, w)| {
                let [a, b, c] = tufted.side_lengths(f);
                w * triangle_area(a, b, c)
            })
            .sum();
        assert!((covered - mesh.area()).abs() < 1e-9 * mesh.area());
        // Only the faces the rim's flips reach are split between the two sheets.
        let split = once.iter().filter(|&&(_, w)| w < 1.0).count();
        assert!(
            split > 0 && split < mesh.face_count() / 4,
            "{split} faces split"
        );
        assert_eq!(once.len(), mesh.face_count() + split / 2);
    }

    #[test]
    fn a_delaunay_mesh_needs_no_flip() {
        let sphere = shapes::icosphere(1.0, 3);
        let t = IntrinsicTriangulation::delaunay(&sphere);
        assert_eq!(t.flip_count(), 0);
        assert!((area(&t) - sphere.area()).abs() < 1e-12 * sphere.area());
    }

    /// A jittered plane grid with many bad diagonals: flipping makes it Delaunay, keeps the
    /// area and the twins consistent, and lays every face out with its own side lengths.
    #[test]
    fn flips_reach_delaunay_and_keep_the_metric() {
        let mesh = shapes::perturbed_plane_grid(30, 30, 1.0, 1.0, 0.35, 7);
        let t = IntrinsicTriangulation::delaunay(&mesh);
        assert!(t.flip_count() > 50, "{} flips", t.flip_count());
        assert!(t.is_delaunay());
        assert!((area(&t) - mesh.area()).abs() < 1e-9 * mesh.area());
        for h in 0..t.twin.len() as u32 {
            let o = t.twin[h as usize];
            if !has_twin(o) {
                continue;
            }
            assert_eq!(t.twin[o as usize], h);
            assert_eq!(corner(&t.faces, h), corner(&t.faces, next(o)));
            assert!((t.lengths[h as usize] - t.lengths[o as usize]).abs() < 1e-15);
        }
        for f in 0..t.faces().len() {
            let p = t.layout(f);
            let sides = t.side_lengths(f);
            for i in 0..3 {
                assert!((p[i].distance(p[(i + 1) % 3]) - sides[i]).abs() < 1e-9);
            }
        }
        // On a plane, intrinsic edges are straight: each has the length of its chord.
        for (f, face) in t.faces().iter().enumerate() {
            for i in 0..3 {
                let chord = mesh
                    .position(face[i])
                    .distance(mesh.position(face[(i + 1) % 3]));
                assert!((t.side_lengths(f)[i] - chord).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn collinear_corners_get_a_shape_and_repeated_ones_are_left_out() {
        let p = |x, y| Vec3::new(x, y, 0.0);
        let mesh = TriMesh::new(
            vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(1.0, 1.0)],
            vec![[0, 1, 3], [1, 2, 3], [0, 2, 1], [3, 3, 0]],
        )
        .unwrap();
        let t = IntrinsicTriangulation::delaunay(&mesh);
        assert_eq!(t.faces().len(), 3);
        for f in 0..3 {
            let [a, b, c] = t.side_lengths(f);
            assert!(triangle_area(a, b, c) > 0.0, "face {f}");
        }
    }
}
