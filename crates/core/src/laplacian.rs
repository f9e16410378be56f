//! Discrete differential operators of a triangle mesh: the cotangent Laplacian, the lumped
//! mass matrix, and per-face gradient / per-vertex divergence.
//!
//! These are the linear (piecewise-linear "hat function") finite-element operators of
//! Pinkall & Polthier (1993) and Meyer, Desbrun, Schröder, Barr, *Discrete
//! differential-geometry operators for triangulated 2-manifolds* (2003), in the form used by
//! the heat method of Crane, Weischedel, Wardetzky, *Geodesics in heat* (ACM TOG 2013).
//!
//! # Sign convention
//! [`cotan_laplacian`] returns the **positive semi-definite stiffness matrix** `L`
//! (`uᵀ L u = ∫ |∇u|² ≥ 0`):
//!
//! ```text
//! L_ij = −(cot α_ij + cot β_ij) / 2      for an edge ij (α, β the angles opposite it),
//! L_ii = −Σ_{j ≠ i} L_ij                  (every row sums to zero),
//! ```
//!
//! i.e. `L = −Δ` in weak form. (libigl's `cotmatrix` is `−L`, negative semi-definite.)
//! [`lumped_mass`] is the diagonal of the barycentric mass matrix `M`: a third of the area of
//! every face at a vertex, so `Σ M_ii` is the surface area. The pointwise Laplacian of a
//! per-vertex function `u` is `Δu ≈ −M⁻¹ L u` (units 1/length² times `u`).
//!
//! # Degenerate and obtuse faces
//! Obtuse faces need no special care: their negative cotangents keep every face's 3×3
//! stiffness block positive semi-definite. Near-degenerate faces (slivers, needles, caps, as
//! found in face scans) do: `cot θ = (u·v) / |u × v|` blows up as the face's doubled area
//! `|u × v|` goes to 0. Without an intrinsic Delaunay retriangulation, we regularise the
//! **denominator of the whole face** instead of clamping the three cotangents separately:
//!
//! ```text
//! cot θ_i = (u_i · v_i) / max(|N|, ε (l₀² + l₁² + l₂²)),    N = (p₁ − p₀) × (p₂ − p₀),
//! ```
//!
//! with `ε =` [`DEGENERACY_RATIO`]. A face's stiffness block is its edge vectors' Gram matrix
//! divided by that common denominator, so it stays positive semi-definite with zero row sums
//! (clamping each cotangent separately could make it indefinite), and `|cot θ| ≤ 1 / (2ε)`.
//! Since `|N| = a b sin θ_min` (`a, b` the two longer sides, `b ≥ a/2`), the regularisation
//! acts on every face whose smallest angle is below `asin 2ε ≈ 0.11°` and on no face whose
//! smallest angle exceeds `asin 6ε ≈ 0.34°` (an equilateral face has `|N| / Σ l² ≈ 0.29`);
//! such a face behaves like one of doubled area `max(|N|, ε Σ l²)`. [`GradientOperator`] uses the same effective area, so
//! `L u = −div(grad u)` holds on every mesh, slivers included.

use faer::sparse::{SparseColMat, Triplet};
use rayon::prelude::*;

use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::validate::has_repeated_index;

/// `ε` of the face regularisation (see the [module docs](self)): a face's doubled area counts
/// as at least `ε` times the sum of its squared edge lengths, so no cotangent exceeds
/// `1 / (2ε) = 500` in magnitude.
pub const DEGENERACY_RATIO: f64 = 1e-3;

/// The corner positions of face `f`, or `None` for a face that repeats a vertex (such faces
/// have no area and take no part in any operator).
pub(crate) fn usable_triangle(mesh: &TriMesh, f: usize) -> Option<[Vec3; 3]> {
    let corners = mesh.faces()[f];
    (!has_repeated_index(corners)).then(|| mesh.triangle(f as u32))
}

/// `max(|N|, ε Σ l²)`: the regularised doubled area of a triangle, the common denominator
/// of its cotangents and hat-function gradients (see the [module docs](self)).
fn regularised_double_area(p: &[Vec3; 3]) -> f64 {
    let double_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    let sum_squared_lengths: f64 = (0..3).map(|i| (p[(i + 1) % 3] - p[i]).norm_squared()).sum();
    double_area.max(DEGENERACY_RATIO * sum_squared_lengths)
}

/// Regularised cotangents of the three corner angles of every face, `[cot θ₀, cot θ₁, cot θ₂]`
/// for corners in face order (length `face_count`; zeros for faces that repeat a vertex).
///
/// These are the weights of [`cotan_laplacian`], exposed so that other cotangent-based code
/// (mean-curvature normals, mixed Voronoi areas of Meyer et al. 2003) uses the same,
/// equally robust numbers. Dimensionless; non-finite if a corner position is.
///
/// # Example
/// ```
/// use trimetric::{TriMesh, Vec3};
/// let right = TriMesh::new(
///     vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
///     vec![[0, 1, 2]],
/// ).unwrap();
/// let [c0, c1, c2] = trimetric::laplacian::corner_cotangents(&right)[0];
/// assert!(c0.abs() < 1e-15); // 90° at vertex 0
/// assert!((c1 - 1.0).abs() < 1e-15 && (c2 - 1.0).abs() < 1e-15); // 45° each
/// ```
pub fn corner_cotangents(mesh: &TriMesh) -> Vec<[f64; 3]> {
    (0..mesh.face_count())
        .into_par_iter()
        .map(|f| usable_triangle(mesh, f).map_or([0.0; 3], |p| triangle_cotangents(&p)))
        .collect()
}

/// Regularised cotangents of the corner angles of one triangle given by its corner positions
/// (see [`corner_cotangents`]).
pub fn triangle_cotangents(p: &[Vec3; 3]) -> [f64; 3] {
    let denominator = regularised_double_area(p);
    std::array::from_fn(|i| {
        let u = p[(i + 1) % 3] - p[i];
        let v = p[(i + 2) % 3] - p[i];
        u.dot(v) / denominator
    })
}

/// The entries of [`cotan_laplacian`] face by face: nine triplets `(row, col, value)` per face
/// that does not repeat a vertex (its 3×3 stiffness block, in a fixed order), to be summed.
///
/// `cotangents` are [`corner_cotangents`] of the same mesh. Exposed so that solvers can build
/// matrices such as `M + t L` with the sparsity pattern of `L` (duplicates are summed by
/// faer's triplet constructors).
pub fn laplacian_triplets(
    mesh: &TriMesh,
    cotangents: &[[f64; 3]],
) -> Vec<Triplet<usize, usize, f64>> {
    let faces = mesh.faces().iter().zip(cotangents);
    stiffness_triplets(faces.filter(|(corners, _)| !has_repeated_index(**corners)))
}

/// The stiffness blocks of the given faces and their corner cotangents, as triplets. A face
/// may repeat a vertex here (an intrinsic triangulation can have an edge from a vertex to
/// itself): its entries still sum to the right energy.
pub fn stiffness_triplets<'a>(
    faces: impl Iterator<Item = (&'a [u32; 3], &'a [f64; 3])>,
) -> Vec<Triplet<usize, usize, f64>> {
    let mut triplets = Vec::new();
    for (corners, cot) in faces {
        for (i, &row) in corners.iter().enumerate() {
            for (j, &col) in corners.iter().enumerate() {
                // Edge (i, j) is opposite the third corner k; the diagonal collects the two
                // edges at i.
                let value = if i == j {
                    (cot[(i + 1) % 3] + cot[(i + 2) % 3]) / 2.0
                } else {
                    -cot[3 - i - j] / 2.0
                };
                triplets.push(Triplet::new(row as usize, col as usize, value));
            }
        }
    }
    triplets
}

/// The cotangent Laplacian as a positive semi-definite stiffness matrix, `vertex_count ×
/// vertex_count`, symmetric with zero row sums: `L_ij = −(cot α + cot β)/2` (see the
/// [module docs](self) for the sign and for degenerate faces). Units: dimensionless, since
/// `uᵀ L u = ∫|∇u|²` is scale invariant in 2-D.
///
/// Vertices no face uses get empty rows.
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::icosphere(1.0, 2);
/// let l = trimetric::laplacian::cotan_laplacian(&mesh);
/// // Constants are in the kernel: every row sums to zero.
/// let ones = faer::Col::<f64>::ones(mesh.vertex_count());
/// let lu = &l * &ones;
/// assert!(lu.iter().all(|x| x.abs() < 1e-12));
/// ```
pub fn cotan_laplacian(mesh: &TriMesh) -> SparseColMat<usize, f64> {
    let n = mesh.vertex_count();
    let triplets = laplacian_triplets(mesh, &corner_cotangents(mesh));
    SparseColMat::try_new_from_triplets(n, n, &triplets)
        .expect("triplet indices are vertex ids below vertex_count")
}

/// Diagonal of the lumped (barycentric) mass matrix: per vertex, a third of the area of each
/// face at it (length `vertex_count`, units length²). Sums to the surface area; zero for
/// vertices no face uses. Faces keep their true area here (a sliver has almost no mass).
///
/// # Example
/// ```
/// let mesh = trimetric::shapes::jittered_sphere(1.0, 3, 0.3, 1);
/// let mass = trimetric::laplacian::lumped_mass(&mesh);
/// assert!((mass.iter().sum::<f64>() - mesh.area()).abs() < 1e-12);
/// ```
pub fn lumped_mass(mesh: &TriMesh) -> Vec<f64> {
    lumped_mass_of(mesh.vertex_count(), mesh.faces(), &mesh.face_areas())
}

/// [`lumped_mass`] of any triangles on `vertex_count` vertices with the given areas.
pub fn lumped_mass_of(vertex_count: usize, faces: &[[u32; 3]], areas: &[f64]) -> Vec<f64> {
    let mut mass = vec![0.0; vertex_count];
    for (corners, &area) in faces.iter().zip(areas) {
        for &v in corners {
            mass[v as usize] += area / 3.0;
        }
    }
    mass
}

/// Gradient of piecewise-linear functions on faces and its adjoint, the integrated
/// divergence of per-face vector fields on vertices.
///
/// Stores per face the gradients of the three hat functions,
/// `∇φ_i = n̂ × e_i / max(|N|, ε Σ l²)` (`e_i` the edge opposite corner `i`, counter-clockwise;
/// `n̂` the unit face normal), and the effective area `A = max(|N|, ε Σ l²) / 2` (the true area
/// except on the degenerate faces of the [module docs](self)). Faces that repeat a vertex or
/// have exactly zero area get zero hat gradients. With these,
/// `L = Σ_faces A ∇φ_i · ∇φ_j` is exactly [`cotan_laplacian`], and
/// `divergence(gradient(u)) = −L u`.
///
/// # Example
/// ```
/// use trimetric::{laplacian::GradientOperator, Vec3};
/// let mesh = trimetric::shapes::perturbed_plane_grid(8, 8, 1.0, 1.0, 0.3, 5);
/// let op = GradientOperator::new(&mesh);
/// // The gradient of u = 2x − y is (2, −1, 0) on every face.
/// let u: Vec<f64> = mesh.positions().iter().map(|p| 2.0 * p.x - p.y).collect();
/// let mut grad = vec![Vec3::ZERO; mesh.face_count()];
/// op.gradient(&u, &mut grad);
/// assert!(grad.iter().all(|g| (*g - Vec3::new(2.0, -1.0, 0.0)).norm() < 1e-12));
/// ```
#[derive(Clone, Debug)]
pub struct GradientOperator {
    faces: Vec<[u32; 3]>,
    /// `∇φ_i` per face and corner, units 1/length.
    hat_gradients: Vec<[Vec3; 3]>,
    /// Effective face area `A`, units length².
    areas: Vec<f64>,
    /// Per-vertex ranges into `vertex_corners` (CSR, length `vertex_count + 1`).
    vertex_offsets: Vec<u32>,
    /// Corners `3 f + i` at each vertex (corner `i` of face `f`).
    vertex_corners: Vec<u32>,
}

impl GradientOperator {
    /// Precomputes hat-function gradients and the vertex-to-corner adjacency.
    pub fn new(mesh: &TriMesh) -> Self {
        Self::from_triangles(mesh.vertex_count(), mesh.faces().to_vec(), |f| {
            usable_triangle(mesh, f)
        })
    }

    /// The operator of any triangles on `vertex_count` vertices, face `f` having the corner
    /// positions `shape(f)` (`None`: no geometry, zero gradients). The positions need only be
    /// right up to a rigid motion per face: an intrinsic triangulation's faces laid out in the
    /// plane will do, since gradients and divergence only meet within a face.
    pub fn from_triangles(
        vertex_count: usize,
        faces: Vec<[u32; 3]>,
        shape: impl Fn(usize) -> Option<[Vec3; 3]> + Sync,
    ) -> Self {
        Self::from_weighted_triangles(vertex_count, faces, shape, |_| 1.0)
    }

    /// [`Self::from_triangles`] with face `f`'s area counted `weight(f)` times in the
    /// divergence (as [`crate::intrinsic::IntrinsicTriangulation::surface_faces`] asks).
    pub fn from_weighted_triangles(
        vertex_count: usize,
        faces: Vec<[u32; 3]>,
        shape: impl Fn(usize) -> Option<[Vec3; 3]> + Sync,
        weight: impl Fn(usize) -> f64 + Sync,
    ) -> Self {
        let (hat_gradients, areas) = (0..faces.len())
            .into_par_iter()
            .map(|f| {
                let (hat, area) = shape(f).map_or(([Vec3::ZERO; 3], 0.0), |p| hat_gradients(&p));
                (hat, weight(f) * area)
            })
            .unzip();
        let mut vertex_offsets = vec![0u32; vertex_count + 1];
        for &v in faces.iter().flatten() {
            vertex_offsets[v as usize + 1] += 1;
        }
        for v in 0..vertex_count {
            vertex_offsets[v + 1] += vertex_offsets[v];
        }
        let mut filled = vertex_offsets.clone();
        let mut vertex_corners = vec![0u32; 3 * faces.len()];
        for (c, &v) in faces.iter().flatten().enumerate() {
            vertex_corners[filled[v as usize] as usize] = c as u32;
            filled[v as usize] += 1;
        }
        GradientOperator {
            faces,
            hat_gradients,
            areas,
            vertex_offsets,
            vertex_corners,
        }
    }

    /// The triangles the operator was built for.
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// Number of vertices the operator maps from (and divergence maps to).
    pub fn vertex_count(&self) -> usize {
        self.vertex_offsets.len() - 1
    }

    /// Number of faces the operator maps to.
    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    /// The gradient of the piecewise-linear function with vertex values `u` on every face:
    /// `out[f] = Σ_i u[corner i] ∇φ_i`, a vector in the face's plane (units of `u` per length).
    ///
    /// # Panics
    /// If `u.len() != vertex_count()` or `out.len() != face_count()`.
    pub fn gradient(&self, u: &[f64], out: &mut [Vec3]) {
        assert_eq!(u.len(), self.vertex_count(), "one value per vertex");
        assert_eq!(out.len(), self.face_count(), "one vector per face");
        out.par_iter_mut()
            .zip(self.faces.par_iter().zip(&self.hat_gradients))
            .for_each(|(g, (corners, hat))| {
                *g = hat[0] * u[corners[0] as usize]
                    + hat[1] * u[corners[1] as usize]
                    + hat[2] * u[corners[2] as usize];
            });
    }

    /// The integrated divergence of the per-face vector field `x` at every vertex:
    /// `out[v] = −Σ_{faces f at v} A_f ∇φ_v · x_f`, which on non-degenerate faces is Crane et
    /// al.'s `½ Σ (cot θ₁ (e₁ · x) + cot θ₂ (e₂ · x))` over the edges `e₁, e₂` leaving `v`.
    /// Units of `x` times length; sums to zero over each component. The negative adjoint of
    /// [`Self::gradient`] with face weights `A`, so `divergence(gradient(u)) = −L u`.
    ///
    /// # Panics
    /// If `x.len() != face_count()` or `out.len() != vertex_count()`.
    pub fn divergence(&self, x: &[Vec3], out: &mut [f64]) {
        assert_eq!(x.len(), self.face_count(), "one vector per face");
        assert_eq!(out.len(), self.vertex_count(), "one value per vertex");
        out.par_iter_mut().enumerate().for_each(|(v, div)| {
            let corners = &self.vertex_corners
                [self.vertex_offsets[v] as usize..self.vertex_offsets[v + 1] as usize];
            *div = -corners
                .iter()
                .map(|&c| {
                    let (f, i) = (c as usize / 3, c as usize % 3);
                    self.areas[f] * self.hat_gradients[f][i].dot(x[f])
                })
                .sum::<f64>();
        });
    }
}

/// Hat-function gradients `n̂ × e_i / (2A)` and effective area `A` of one triangle, with the
/// regularised doubled area `2A` of the [module docs](self).
fn hat_gradients(p: &[Vec3; 3]) -> ([Vec3; 3], f64) {
    let double_area = regularised_double_area(p);
    let Some(normal) = (p[1] - p[0]).cross(p[2] - p[0]).normalized() else {
        return ([Vec3::ZERO; 3], double_area / 2.0);
    };
    let gradients = std::array::from_fn(|i| {
        let opposite = p[(i + 2) % 3] - p[(i + 1) % 3];
        normal.cross(opposite) / double_area
    });
    (gradients, double_area / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::{self, SplitMix64};
    use faer::Col;

    fn apply(l: &SparseColMat<usize, f64>, u: &[f64]) -> Vec<f64> {
        let product = l * Col::from_fn(u.len(), |i| u[i]);
        product.iter().copied().collect()
    }

    #[test]
    fn laplacian_of_linear_function_vanishes_at_interior_vertices() {
        let mesh = shapes::perturbed_plane_grid(20, 15, 2.0, 1.5, 0.3, 11);
        let l = cotan_laplacian(&mesh);
        let u: Vec<f64> = mesh
            .positions()
            .iter()
            .map(|p| 3.0 * p.x - 2.0 * p.y + 1.0)
            .collect();
        let lu = apply(&l, &u);
        let conn = mesh.connectivity();
        let interior = (0..mesh.vertex_count() as u32).filter(|&v| !conn.is_boundary_vertex(v));
        let worst = interior.map(|v| lu[v as usize].abs()).fold(0.0, f64::max);
        assert!(worst < 1e-12, "max |L u| at interior vertices: {worst}");
        // On the boundary it is the (non-zero) outward flux, so the test is not vacuous.
        assert!(lu.iter().any(|x| x.abs() > 0.1));
    }

    #[test]
    fn laplacian_is_symmetric_with_zero_row_sums_and_positive_semidefinite() {
        let mesh = shapes::jittered_sphere(1.0, 3, 0.35, 3);
        let l = cotan_laplacian(&mesh);
        let n = mesh.vertex_count();
        let dense = l.to_dense();
        for i in 0..n {
            for j in 0..i {
                assert!((dense[(i, j)] - dense[(j, i)]).abs() < 1e-14);
            }
        }
        let row_sums = apply(&l, &vec![1.0; n]);
        assert!(row_sums.iter().all(|s| s.abs() < 1e-12));
        let mut rng = SplitMix64::new(9);
        for _ in 0..20 {
            let u: Vec<f64> = (0..n).map(|_| rng.next_f64() - 0.5).collect();
            let energy: f64 = u.iter().zip(apply(&l, &u)).map(|(a, b)| a * b).sum();
            assert!(energy > 0.0);
        }
    }

    #[test]
    fn total_mass_is_the_area() {
        for mesh in [
            shapes::icosphere(2.0, 3),
            shapes::perturbed_plane_grid(10, 7, 3.0, 2.0, 0.3, 2),
            shapes::torus(2.0, 0.5, 30, 12),
        ] {
            let total: f64 = lumped_mass(&mesh).iter().sum();
            assert!((total - mesh.area()).abs() < 1e-12 * mesh.area());
        }
    }

    #[test]
    fn divergence_of_gradient_is_minus_laplacian() {
        let mesh = shapes::jittered_sphere(1.5, 3, 0.35, 4);
        let (l, op) = (cotan_laplacian(&mesh), GradientOperator::new(&mesh));
        let mut rng = SplitMix64::new(5);
        let u: Vec<f64> = (0..mesh.vertex_count()).map(|_| rng.next_f64()).collect();
        let mut grad = vec![Vec3::ZERO; mesh.face_count()];
        let mut div = vec![0.0; mesh.vertex_count()];
        op.gradient(&u, &mut grad);
        op.divergence(&grad, &mut div);
        for (d, lu) in div.iter().zip(apply(&l, &u)) {
            assert!((d + lu).abs() < 1e-12, "{d} vs {lu}");
        }
    }

    /// A strip of two triangles whose shared edge carries a needle (a vertex almost on the
    /// opposite side): cotangents stay bounded, L stays PSD, div ∘ grad = −L still holds.
    #[test]
    fn slivers_are_regularised_consistently() {
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.5, 1e-9, 0.0),
            Vec3::new(0.5, -1.0, 0.0),
        ];
        let mesh = TriMesh::new(p, vec![[0, 1, 2], [0, 3, 1]]).unwrap();
        let cot = corner_cotangents(&mesh);
        let bound = 1.0 / (2.0 * DEGENERACY_RATIO);
        assert!(cot
            .iter()
            .flatten()
            .all(|c| c.abs() <= bound * (1.0 + 1e-12)));
        assert!(
            cot[0][2] < -100.0,
            "the needle's flat angle stays strongly obtuse"
        );
        let l = cotan_laplacian(&mesh);
        let op = GradientOperator::new(&mesh);
        let mut rng = SplitMix64::new(1);
        for _ in 0..50 {
            let u: Vec<f64> = (0..4).map(|_| rng.next_f64() - 0.5).collect();
            let lu = apply(&l, &u);
            let energy: f64 = u.iter().zip(&lu).map(|(a, b)| a * b).sum();
            assert!(energy >= -1e-12);
            let mut grad = vec![Vec3::ZERO; 2];
            let mut div = vec![0.0; 4];
            op.gradient(&u, &mut grad);
            op.divergence(&grad, &mut div);
            assert!(div
                .iter()
                .zip(&lu)
                .all(|(d, x)| (d + x).abs() < 1e-9 * bound));
        }
    }
}
