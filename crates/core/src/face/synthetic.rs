//! A synthetic, exactly mirror-symmetric face for tests and demonstrations.
//!
//! A height field `z = f(|x|, y)` over `x ∈ [-70, 70]`, `y ∈ [-100, 100]` mm (x towards the
//! subject's left, y up, z towards the viewer): an ellipsoidal base with a nose ridge, alae,
//! eye sockets, lips and a chin. The grid has an even number of cells across, nodes at
//! `x = ±k·step`, and every cell is split along the diagonal that points away from the
//! midline, so the mirror image `x → −x` of every vertex is a vertex and of every triangle a
//! triangle: the face is symmetric in its vertices and its triangulation, not only in shape.
//!
//! Asymmetries are added as Gaussian [`Bump`]s (one-sided by construction when the bump sits
//! off the midline) or as a one-sided horizontal stretch. Landmarks (Farkas names, `_r` at
//! negative x) are given at mirror-symmetric positions and snapped to the surface.

use std::collections::BTreeMap;

use crate::face::landmark::{Landmark, LandmarkSet, Units};
use crate::face::plane::Plane;
use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::spatial::SurfaceIndex;

/// A Gaussian bump `height · exp(−|p − centre|² / (2 sigma²))` added to the height field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bump {
    /// Centre `(x, y)` in mm.
    pub centre: [f64; 2],
    /// Height in mm (negative for a dent).
    pub height: f64,
    /// Width in mm.
    pub sigma: f64,
}

/// How to build the synthetic face.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntheticFace {
    /// Grid step in mm; 70 / step must be a whole number (the grid is symmetric about x = 0).
    pub step: f64,
    /// Bumps added to the height field.
    pub bumps: Vec<Bump>,
    /// Horizontal stretch of the subject's left half: `x → x · (1 + left_stretch)` for
    /// `x > 0` (0 = none).
    pub left_stretch: f64,
}

impl Default for SyntheticFace {
    fn default() -> Self {
        SyntheticFace {
            step: 1.0,
            bumps: Vec::new(),
            left_stretch: 0.0,
        }
    }
}

/// The landmark positions `(name, x, y)` in mm, before snapping (right side at negative x).
pub const LANDMARKS: [(&str, f64, f64); 18] = [
    ("n", 0.0, 42.0),
    ("prn", 0.0, 10.0),
    ("sn", 0.0, -8.0),
    ("ls", 0.0, -28.0),
    ("sto", 0.0, -35.0),
    ("li", 0.0, -42.0),
    ("pg", 0.0, -75.0),
    ("gn", 0.0, -88.0),
    ("en_r", -14.0, 42.0),
    ("en_l", 14.0, 42.0),
    ("ex_r", -45.0, 42.0),
    ("ex_l", 45.0, 42.0),
    ("al_r", -18.0, 2.0),
    ("al_l", 18.0, 2.0),
    ("sbal_r", -10.0, -6.0),
    ("sbal_l", 10.0, -6.0),
    ("ch_r", -25.0, -35.0),
    ("ch_l", 25.0, -35.0),
];

/// Height of the symmetric face at `(ax, y)`, `ax = |x|`.
pub fn base_height(ax: f64, y: f64) -> f64 {
    let g = |dx: f64, dy: f64, sx: f64, sy: f64| {
        (-(dx * dx) / (2.0 * sx * sx) - (dy * dy) / (2.0 * sy * sy)).exp()
    };
    let e = 1.0 - (ax / 110.0).powi(2) - (y / 150.0).powi(2);
    let base = 70.0 * e.max(0.0).sqrt();
    let nose = 20.0 * g(ax, y - 12.0, 7.0, 16.0);
    let alae = 5.0 * g(ax - 17.0, y - 1.0, 5.0, 5.0);
    let eyes = -9.0 * g(ax - 30.0, y - 42.0, 11.0, 7.0);
    let lips = 4.0 * g(ax, y + 35.0, 18.0, 7.0) - 2.5 * g(ax, y + 35.0, 20.0, 1.5);
    let chin = 7.0 * g(ax, y + 75.0, 20.0, 12.0);
    base + nose + alae + eyes + lips + chin
}

impl SyntheticFace {
    /// Height at `(x, y)` with the bumps and the stretch.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let sx = if x > 0.0 {
            x / (1.0 + self.left_stretch)
        } else {
            x
        };
        let mut z = base_height(sx.abs(), y);
        for b in &self.bumps {
            let d2 = (x - b.centre[0]).powi(2) + (y - b.centre[1]).powi(2);
            z += b.height * (-d2 / (2.0 * b.sigma * b.sigma)).exp();
        }
        z
    }

    /// The mesh: `(140 / step + 1) × (200 / step + 1)` vertices, faces counter-clockwise seen
    /// from +z (the viewer). With `left_stretch` the left half's x coordinates are stretched
    /// (the triangulation stays the mirror image, the geometry does not).
    pub fn mesh(&self) -> TriMesh {
        let half = (70.0 / self.step).round() as i64;
        let rows = (100.0 / self.step).round() as i64;
        let nx = (2 * half + 1) as u32;
        let mut positions = Vec::new();
        for j in -rows..=rows {
            for i in -half..=half {
                let mut x = i as f64 * self.step;
                if x > 0.0 {
                    x *= 1.0 + self.left_stretch;
                }
                let y = j as f64 * self.step;
                positions.push(Vec3::new(x, y, self.height(x, y)));
            }
        }
        let id = |i: i64, j: i64| ((j + rows) as u32) * nx + (i + half) as u32;
        let mut faces = Vec::new();
        for j in -rows..rows {
            for i in -half..half {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if i >= 0 {
                    // Diagonal from the inner-lower to the outer-upper corner.
                    faces.push([a, b, c]);
                    faces.push([a, c, d]);
                } else {
                    // The mirror image: from the outer-lower to the inner-upper corner.
                    faces.push([a, b, d]);
                    faces.push([b, c, d]);
                }
            }
        }
        TriMesh::new(positions, faces).expect("the grid is a valid mesh")
    }

    /// Height of the mesh (the piecewise linear surface, not the smooth function) above
    /// `(x, y)`: landmarks placed there lie exactly on the mesh, and mirrored landmarks
    /// exactly on mirrored points (a point above the smooth surface would snap to either of
    /// two mirrored closest points where the mesh is concave across the midline).
    pub fn mesh_height(&self, x: f64, y: f64) -> f64 {
        let sx = if x > 0.0 {
            1.0 + self.left_stretch
        } else {
            1.0
        };
        let (gx, gy) = (x / (self.step * sx), y / self.step);
        let (i, j) = (gx.floor(), gy.floor());
        let (u, v) = (gx - i, gy - j);
        let node = |a: f64, b: f64| {
            let nx = a
                * self.step
                * if a > 0.0 {
                    1.0 + self.left_stretch
                } else {
                    1.0
                };
            self.height(nx, b * self.step)
        };
        let (z00, z10, z11, z01) = (
            node(i, j),
            node(i + 1.0, j),
            node(i + 1.0, j + 1.0),
            node(i, j + 1.0),
        );
        if i >= 0.0 {
            if u >= v {
                z00 + u * (z10 - z00) + v * (z11 - z10)
            } else {
                z00 + v * (z01 - z00) + u * (z11 - z01)
            }
        } else if u + v <= 1.0 {
            z00 + u * (z10 - z00) + v * (z01 - z00)
        } else {
            z11 + (1.0 - u) * (z01 - z11) + (1.0 - v) * (z10 - z11)
        }
    }

    /// The landmarks of [`LANDMARKS`] on `mesh` (this face's mesh), snapped, with the
    /// mid-sagittal plane `x = 0` when `with_plane`. Landmarks on the stretched side move
    /// with the stretch.
    pub fn landmarks(&self, mesh: &TriMesh, index: &SurfaceIndex, with_plane: bool) -> LandmarkSet {
        let mut landmarks = BTreeMap::new();
        for (name, x, y) in LANDMARKS {
            let x = if x > 0.0 {
                x * (1.0 + self.left_stretch)
            } else {
                x
            };
            let position = Vec3::new(x, y, self.mesh_height(x, y));
            landmarks.insert(
                name.to_string(),
                Landmark {
                    position,
                    vertex: 0,
                    confidence: 1.0,
                },
            );
        }
        let mut set = LandmarkSet {
            units: Units::Mm,
            landmarks,
            missing: Vec::new(),
            symmetry_plane: with_plane
                .then(|| Plane::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)))
                .flatten(),
            scale: 1.0,
        };
        set.snap(mesh, index)
            .expect("the face has faces and finite landmarks");
        set
    }
}
