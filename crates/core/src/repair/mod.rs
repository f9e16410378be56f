//! Fixing what can be fixed safely, and saying what was done.
//!
//! [`repair`] applies, in this order: drop faces that touch non-finite vertices; weld vertices
//! at exactly equal positions that coincident edges join; drop faces that repeat a vertex; drop zero-area faces; drop
//! duplicate faces; orient every orientable component consistently (closed components
//! outwards); split non-manifold (bow-tie) vertices into one vertex per fan; optionally keep
//! only the largest component; drop unused vertices. Non-manifold edges and non-orientable
//! components are left as they are and reported as remaining.
//!
//! Dropping a zero-area face can open a hole of zero width; that is safer for measuring than
//! keeping a face without a normal, and the report says how many were dropped.

pub mod orientation;

use serde::Serialize;

use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::validate::{self, FaceShape};

/// Options of [`repair`].
#[derive(Clone, Copy, Debug, Default)]
pub struct RepairOptions {
    /// Keep only the connected component with the most faces.
    pub largest_component: bool,
}

/// One step of a repair and how many elements it changed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Action {
    /// Short identifier, e.g. `weld_duplicate_vertices`.
    pub kind: &'static str,
    /// Number of vertices or faces affected.
    pub count: usize,
    /// A sentence for people.
    pub description: String,
}

/// The repaired mesh, what was done, and where each new vertex came from.
#[derive(Clone, Debug)]
pub struct Repaired {
    /// The result.
    pub mesh: TriMesh,
    /// The steps that changed something, in order.
    pub actions: Vec<Action>,
    /// For each vertex of `mesh`, the vertex of the input it was taken from (use it to carry
    /// per-vertex attributes over).
    pub vertex_origin: Vec<u32>,
}

/// Repairs a mesh; see the module documentation for the steps.
///
/// ```
/// use trimetric::{TriMesh, Vec3, repair::{repair, RepairOptions}};
/// let p = vec![
///     Vec3::new(0., 0., 0.), Vec3::new(1., 0., 0.), Vec3::new(0., 1., 0.),
///     Vec3::new(1., 0., 0.), // duplicate of vertex 1
///     Vec3::new(9., 9., 9.), // unused
/// ];
/// let mesh = TriMesh::new(p, vec![[0, 1, 2], [2, 3, 0]]).unwrap();
/// let fixed = repair(&mesh, RepairOptions::default());
/// assert_eq!(fixed.mesh.vertex_count(), 3);
/// assert_eq!(fixed.mesh.face_count(), 1);
/// ```
pub fn repair(mesh: &TriMesh, options: RepairOptions) -> Repaired {
    let mut work = Work {
        positions: mesh.positions().to_vec(),
        faces: mesh.faces().to_vec(),
        origin: (0..mesh.vertex_count() as u32).collect(),
        actions: Vec::new(),
    };
    work.drop_faces(
        "drop_non_finite_faces",
        "faces touching vertices with NaN/Inf",
        |w, f| f.iter().any(|&v| !w.positions[v as usize].is_finite()),
    );
    work.weld_duplicates();
    work.drop_faces(
        "drop_repeated_index_faces",
        "faces naming a vertex twice",
        |_, f| validate::has_repeated_index(*f),
    );
    work.drop_faces("drop_zero_area_faces", "faces of zero area", |w, f| {
        validate::face_shape(f.map(|v| w.positions[v as usize])) == FaceShape::ZeroArea
    });
    work.drop_duplicate_faces();
    work.orient();
    work.split_nonmanifold_vertices();
    if options.largest_component {
        work.keep_largest_component();
    }
    work.drop_unused_vertices();
    let mesh = work.mesh();
    Repaired {
        mesh,
        actions: work.actions,
        vertex_origin: work.origin,
    }
}

struct Work {
    positions: Vec<Vec3>,
    faces: Vec<[u32; 3]>,
    origin: Vec<u32>,
    actions: Vec<Action>,
}

impl Work {
    fn mesh(&self) -> TriMesh {
        TriMesh::new(self.positions.clone(), self.faces.clone())
            .expect("repair keeps indices in range")
    }

    fn record(&mut self, kind: &'static str, count: usize, description: String) {
        if count > 0 {
            self.actions.push(Action {
                kind,
                count,
                description,
            });
        }
    }

    fn drop_faces(
        &mut self,
        kind: &'static str,
        what: &str,
        drop: impl Fn(&Work, &[u32; 3]) -> bool,
    ) {
        let keep: Vec<bool> = self.faces.iter().map(|f| !drop(self, f)).collect();
        self.retain_faces(&keep, kind, &format!("dropped {what}"));
    }

    fn retain_faces(&mut self, keep: &[bool], kind: &'static str, description: &str) {
        let before = self.faces.len();
        let mut i = 0;
        self.faces.retain(|_| {
            i += 1;
            keep[i - 1]
        });
        let removed = before - self.faces.len();
        self.record(kind, removed, format!("{description}: {removed}"));
    }

    fn weld_duplicates(&mut self) {
        let first = validate::weld_targets(&self.positions, &self.faces);
        let welded = first
            .iter()
            .enumerate()
            .filter(|(v, &f)| f != *v as u32)
            .count();
        for f in &mut self.faces {
            *f = f.map(|v| first[v as usize]);
        }
        self.record(
            "weld_duplicate_vertices",
            welded,
            format!("welded {welded} vertices into earlier vertices at the same position (joined by coincident edges)"),
        );
    }

    fn drop_duplicate_faces(&mut self) {
        let first = validate::duplicate_faces(&self.faces);
        let keep: Vec<bool> = first
            .iter()
            .enumerate()
            .map(|(f, &g)| g == f as u32)
            .collect();
        self.retain_faces(&keep, "drop_duplicate_faces", "dropped duplicate faces");
    }

    fn orient(&mut self) {
        let orientation = orientation::propagate(&self.mesh());
        let flipped = orientation.flip_count();
        for (f, &flip) in self.faces.iter_mut().zip(&orientation.flip) {
            if flip {
                f.swap(1, 2);
            }
        }
        self.record(
            "orient_faces",
            flipped,
            format!("reversed {flipped} faces to orient each component consistently"),
        );
        let left = orientation.non_orientable_components;
        self.record(
            "non_orientable_remaining",
            left,
            format!("{left} components cannot be oriented and were left as they are"),
        );
    }

    /// Gives every fan after the first of a multi-fan vertex its own copy of the vertex,
    /// where all edges at the vertex are manifold.
    fn split_nonmanifold_vertices(&mut self) {
        let mesh = self.mesh();
        let conn = mesh.connectivity();
        let mut split = 0;
        for v in 0..mesh.vertex_count() as u32 {
            if conn.fan_count(v) < 2 || conn.vertex_edges(v).any(|e| conn.edge_face_count(e) > 2) {
                continue;
            }
            split += 1;
            for fan in conn.fans(v).skip(1) {
                let copy = self.positions.len() as u32;
                self.positions.push(self.positions[v as usize]);
                self.origin.push(self.origin[v as usize]);
                for &h in fan {
                    self.faces[(h / 3) as usize][(h % 3) as usize] = copy;
                }
            }
        }
        self.record(
            "split_nonmanifold_vertices",
            split,
            format!("split {split} bow-tie vertices into one vertex per fan of faces"),
        );
        let remaining = (0..conn.edge_count() as u32).filter(|&e| conn.edge_face_count(e) > 2);
        let remaining = remaining.count();
        self.record(
            "non_manifold_edges_remaining",
            remaining,
            format!("{remaining} edges with more than two faces were left as they are"),
        );
    }

    fn keep_largest_component(&mut self) {
        let mesh = self.mesh();
        let components = mesh.connectivity().components();
        let keep: Vec<bool> = components.face_component.iter().map(|&c| c == 0).collect();
        let n = components.count().saturating_sub(1);
        self.retain_faces(
            &keep,
            "drop_small_components",
            &format!("kept the largest of {} components; faces dropped", n + 1),
        );
    }

    fn drop_unused_vertices(&mut self) {
        let mut new_index = vec![u32::MAX; self.positions.len()];
        for f in &self.faces {
            for &v in f {
                new_index[v as usize] = 0;
            }
        }
        let mut kept = 0u32;
        let mut positions = Vec::new();
        let mut origin = Vec::new();
        for (v, slot) in new_index.iter_mut().enumerate() {
            if *slot == 0 {
                *slot = kept;
                kept += 1;
                positions.push(self.positions[v]);
                origin.push(self.origin[v]);
            }
        }
        let dropped = self.positions.len() - positions.len();
        for f in &mut self.faces {
            *f = f.map(|v| new_index[v as usize]);
        }
        self.positions = positions;
        self.origin = origin;
        self.record(
            "drop_unused_vertices",
            dropped,
            format!("dropped {dropped} vertices that no face uses"),
        );
    }
}
