//! Osculating jets (Cazals & Pouget, *Estimating differential quantities using polynomial
//! fitting of osculating jets*, CAGD 2005), as CGAL's `Monge_via_jet_fitting`.
//!
//! Over a fitting frame at the vertex, the heights of the neighbourhood's vertices (the
//! vertex included) are fitted by least squares with a bivariate polynomial (the jet) of
//! degree `d` with all its `(d + 1)(d + 2)/2` coefficients, constant included, in
//! coordinates divided by the neighbourhood's size. The curvature is that of the graph of
//! the jet at the origin, through its exact fundamental forms ([`MongeDerivatives`]), and
//! the normal is re-estimated as the jet's. The fitting frame is the PCA frame of the
//! neighbourhood (the eigenvector of the least variance as normal, oriented like the vertex
//! normal), as in the paper, or the vertex-normal frame.
//!
//! A degree needs at least as many points as coefficients (6, 10, 15 for degrees 2, 3, 4);
//! with fewer, the degree is lowered and the vertex flagged [`Flags::FEW_POINTS`]; below six
//! points it is missing.

use super::lsq::Lsq;
use super::monge::MongeDerivatives;
use super::{
    local_scale, per_cluster, vertex_normals, CurvatureField, Flags, Frame, Neighbourhood,
    VertexCurvature,
};
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::mesh::{RingCluster, TriMesh};

/// The frame whose tangent plane the jet is a height function over.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JetFrame {
    /// Principal component analysis of the neighbourhood (Cazals & Pouget): normal along the
    /// direction of least variance, oriented like the vertex normal.
    #[default]
    Pca,
    /// The angle-weighted vertex normal.
    VertexNormal,
}

/// Options of jet fitting.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct JetOptions {
    /// The vertices fitted. Default `Rings(2)` (about 19 points on a regular mesh, enough
    /// for degree 3; degree 4 wants `Rings(3)`).
    pub neighbourhood: Neighbourhood,
    /// Degree of the jet, 2..=4. Default 2, the most robust. On clean ~10k-vertex analytic
    /// surfaces degree 4 over `Rings(3)` is far more accurate (median relative error 0.002%
    /// against 0.15% for degree 2 over `Rings(2)`); degree 3 gains little over degree 2.
    pub degree: u8,
    /// Fitting frame. Default [`JetFrame::Pca`], as the paper; on clean meshes both frames
    /// give the same accuracy, since the jet's slope terms absorb the frame's tilt.
    pub frame: JetFrame,
}

impl Default for JetOptions {
    fn default() -> Self {
        JetOptions {
            neighbourhood: Neighbourhood::Rings(2),
            degree: 2,
            frame: JetFrame::Pca,
        }
    }
}

impl JetOptions {
    /// `self`, or an error for an invalid degree or neighbourhood.
    pub(crate) fn checked(self) -> Result<Self> {
        self.neighbourhood.checked()?;
        if !(2..=4).contains(&self.degree) {
            return Err(Error::InvalidInput(format!(
                "jet degree {}: must be 2, 3 or 4",
                self.degree
            )));
        }
        Ok(self)
    }
}

/// Jet-fitting curvature of every vertex (see the [module docs](self)).
pub(crate) fn estimate(mesh: &TriMesh, opts: &JetOptions) -> CurvatureField {
    let normals = vertex_normals(mesh);
    per_cluster(mesh, &opts.neighbourhood, |v, cluster, flags| {
        fitting_frame(mesh, normals[v as usize], cluster, opts.frame)
            .and_then(|frame| fit(mesh, &frame, cluster, opts.degree, flags))
    })
}

/// Number of coefficients of a jet of degree `d`.
fn coefficients(d: u8) -> usize {
    let d = usize::from(d);
    (d + 1) * (d + 2) / 2
}

/// The fitting frame at the centre of `cluster`; `None` without a vertex normal (needed for
/// the orientation) or for a degenerate neighbourhood.
fn fitting_frame(
    mesh: &TriMesh,
    normal: Vec3,
    cluster: &RingCluster,
    kind: JetFrame,
) -> Option<Frame> {
    let normal = normal.normalized()?;
    let n = match kind {
        JetFrame::VertexNormal => normal,
        JetFrame::Pca => {
            let pca = least_variance_direction(mesh, &cluster.vertices)?;
            if pca.dot(normal) < 0.0 {
                -pca
            } else {
                pca
            }
        }
    };
    Some(Frame::from_normal(n))
}

/// The unit direction of least variance of the positions of `vertices` (the eigenvector of
/// the smallest eigenvalue of their covariance).
fn least_variance_direction(mesh: &TriMesh, vertices: &[u32]) -> Option<Vec3> {
    let count = vertices.len() as f64;
    let centroid = vertices
        .iter()
        .fold(Vec3::ZERO, |s, &w| s + mesh.position(w))
        / count;
    let mut covariance = [[0.0; 3]; 3];
    for &w in vertices {
        let d = (mesh.position(w) - centroid).to_array();
        for (i, row) in covariance.iter_mut().enumerate() {
            for (j, c) in row.iter_mut().enumerate() {
                *c += d[i] * d[j];
            }
        }
    }
    smallest_eigenvector(covariance)
}

/// The unit eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix; `None` if the
/// matrix is not finite.
fn smallest_eigenvector(a: [[f64; 3]; 3]) -> Option<Vec3> {
    crate::math::symmetric_eigen3(a).map(|(_, vectors)| vectors[0])
}

/// The jet's curvature at the centre of `cluster` in `frame`, at the highest degree up to
/// `degree` that the points determine (flagging [`Flags::FEW_POINTS`] when lower).
fn fit(
    mesh: &TriMesh,
    frame: &Frame,
    cluster: &RingCluster,
    degree: u8,
    flags: &mut Flags,
) -> Option<VertexCurvature> {
    let origin = mesh.position(cluster.vertices[0]);
    let scale = local_scale(mesh, origin, &cluster.vertices)?;
    let fit = Fit {
        mesh,
        frame,
        cluster,
        origin,
        scale,
    };
    let points = cluster.vertices.len();
    let (d, c) = (2..=degree)
        .rev()
        .filter(|&d| points >= coefficients(d))
        .find_map(|d| {
            // Systems sized by degree: smaller normal equations are faster to build and solve.
            match d {
                2 => fit.solve::<6>(d),
                3 => fit.solve::<10>(d),
                _ => fit.solve::<15>(d),
            }
            .map(|c| (d, c))
        })?;
    if d < degree {
        flags.insert(Flags::FEW_POINTS);
    }
    // Coefficients of u, v, u², uv, v² (see `monomials`); second derivatives scale by
    // 1 / scale since coordinates were divided by it.
    MongeDerivatives {
        hu: c[1],
        hv: c[2],
        huu: 2.0 * c[3] / scale,
        huv: c[4] / scale,
        hvv: 2.0 * c[5] / scale,
    }
    .curvature(frame)
}

/// One vertex's fitting problem: the points of `cluster` around `origin` in `frame`, with
/// coordinates divided by `scale`.
struct Fit<'a> {
    mesh: &'a TriMesh,
    frame: &'a Frame,
    cluster: &'a RingCluster,
    origin: Vec3,
    scale: f64,
}

impl Fit<'_> {
    /// The coefficients of degree ≤ 2 (see [`monomials`]) of the least-squares jet of degree
    /// `d`, whose `(d + 1)(d + 2)/2` coefficients must be `N`.
    fn solve<const N: usize>(&self, d: u8) -> Option<[f64; 6]> {
        let mut lsq = Lsq::<N>::new(N);
        let mut row = [0.0; N];
        for &w in &self.cluster.vertices {
            let [u, v, h] = self
                .frame
                .local((self.mesh.position(w) - self.origin) / self.scale);
            monomials(u, v, d, &mut row);
            lsq.add(&row, h, 1.0);
        }
        let c = lsq.solve()?;
        Some(std::array::from_fn(|i| c[i]))
    }
}

/// The monomials of degree ≤ `d` in `(u, v)` by total degree, `u` powers first:
/// `1, u, v, u², uv, v², u³, u²v, ...`.
fn monomials(u: f64, v: f64, d: u8, out: &mut [f64]) {
    let mut k = 0;
    for total in 0..=i32::from(d) {
        for j in 0..=total {
            out[k] = u.powi(total - j) * v.powi(j);
            k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_finds_the_least_variance_axis() {
        // diag(3, 2, 0.5) in a rotated orthonormal basis (e1, e2, axis).
        let axis = Vec3::new(0.0, -(40f64.to_radians().sin()), 40f64.to_radians().cos());
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let e1 = Vec3::new(c, s, 0.0);
        let e1 = (e1 - axis * e1.dot(axis)).normalized().unwrap();
        let e2 = axis.cross(e1);
        let basis = [e1, e2, axis];
        let values = [3.0, 2.0, 0.5];
        let m: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| values[k] * basis[k][i] * basis[k][j]).sum())
        });
        let got = smallest_eigenvector(m).unwrap();
        assert!((got.dot(axis).abs() - 1.0).abs() < 1e-12, "{got:?}");
        assert!(smallest_eigenvector([[f64::NAN; 3]; 3]).is_none());
    }

    #[test]
    fn monomials_are_ordered_by_degree() {
        let mut row = [0.0; 15];
        monomials(2.0, 3.0, 2, &mut row);
        assert_eq!(row[..6], [1.0, 2.0, 3.0, 4.0, 6.0, 9.0]);
        monomials(2.0, 3.0, 4, &mut row);
        assert_eq!(row[10..15], [16.0, 24.0, 36.0, 54.0, 81.0]);
    }
}
