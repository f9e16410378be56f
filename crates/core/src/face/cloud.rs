//! A mesh's surface as evenly spaced, area-weighted sample points with normals, and ball
//! queries over them: the coarse view of a scan that frame detection and mirror registration
//! work on, independent of the mesh's resolution.

use std::collections::HashMap;

use crate::geometry::NormalWeighting;
use crate::math::Vec3;
use crate::mesh::TriMesh;

/// Integer cell of a uniform grid.
type Cell = (i64, i64, i64);

fn cell_of(p: Vec3, size: f64) -> Cell {
    (
        (p.x / size).floor() as i64,
        (p.y / size).floor() as i64,
        (p.z / size).floor() as i64,
    )
}

/// Sample points: one per occupied voxel, the area-weighted mean of the vertices inside.
#[derive(Clone, Debug)]
pub(crate) struct Cloud {
    pub points: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    /// Surface area each sample stands for.
    pub weights: Vec<f64>,
    grid: Grid,
}

impl Cloud {
    /// Samples the used vertices of `mesh` on voxels of edge `spacing`, with a ball-query grid
    /// of cell `query_radius`.
    pub fn new(mesh: &TriMesh, spacing: f64, query_radius: f64) -> Cloud {
        let normals = mesh.vertex_normals(NormalWeighting::Area);
        let mut area = vec![0.0; mesh.vertex_count()];
        for (f, face) in mesh.faces().iter().enumerate() {
            let a = mesh.face_area(f as u32);
            if a.is_finite() {
                for &v in face {
                    area[v as usize] += a / 3.0;
                }
            }
        }
        let mut slot: HashMap<Cell, usize> = HashMap::new();
        let mut sums: Vec<(Vec3, Vec3, f64)> = Vec::new();
        for (v, &p) in mesh.positions().iter().enumerate() {
            let w = area[v];
            if w <= 0.0 || !p.is_finite() {
                continue;
            }
            let k = *slot.entry(cell_of(p, spacing)).or_insert_with(|| {
                sums.push((Vec3::ZERO, Vec3::ZERO, 0.0));
                sums.len() - 1
            });
            let s = &mut sums[k];
            s.0 += p * w;
            s.1 += normals[v] * w;
            s.2 += w;
        }
        let mut cloud = Cloud {
            points: Vec::with_capacity(sums.len()),
            normals: Vec::with_capacity(sums.len()),
            weights: Vec::with_capacity(sums.len()),
            grid: Grid::default(),
        };
        for (p, n, w) in sums {
            if let Some(n) = n.normalized() {
                cloud.points.push(p * (1.0 / w));
                cloud.normals.push(n);
                cloud.weights.push(w);
            }
        }
        cloud.grid = Grid::new(&cloud.points, query_radius);
        cloud
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Calls `f(i)` for every sample within `radius` (at most the query radius) of `p`.
    pub fn for_each_within(&self, p: Vec3, radius: f64, mut f: impl FnMut(usize)) {
        self.grid.for_each_near(p, |i| {
            if self.points[i].distance(p) <= radius {
                f(i);
            }
        });
    }

    /// The weighted centroid of the samples within `radius` of `p`.
    pub fn centroid_within(&self, p: Vec3, radius: f64) -> Option<Vec3> {
        let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
        self.for_each_within(p, radius, |i| {
            sum += self.points[i] * self.weights[i];
            weight += self.weights[i];
        });
        (weight > 0.0).then(|| sum * (1.0 / weight))
    }
}

/// Uniform grid over points; cells as large as the query radius, so a ball query visits the
/// 27 cells around the query point.
#[derive(Clone, Debug, Default)]
struct Grid {
    size: f64,
    cells: HashMap<Cell, Vec<u32>>,
}

impl Grid {
    fn new(points: &[Vec3], size: f64) -> Grid {
        let mut cells: HashMap<Cell, Vec<u32>> = HashMap::new();
        for (i, &p) in points.iter().enumerate() {
            cells.entry(cell_of(p, size)).or_default().push(i as u32);
        }
        Grid { size, cells }
    }

    fn for_each_near(&self, p: Vec3, mut f: impl FnMut(usize)) {
        let (cx, cy, cz) = cell_of(p, self.size);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(items) = self.cells.get(&(cx + dx, cy + dy, cz + dz)) {
                        items.iter().for_each(|&i| f(i as usize));
                    }
                }
            }
        }
    }
}
