//! Consistent orientation: which faces to flip so that every manifold edge is traversed in
//! opposite directions by its two faces.

use std::collections::VecDeque;

use crate::mesh::{TriMesh, INVALID};

/// The outcome of propagating orientation over each component.
#[derive(Clone, Debug, Default)]
pub struct Orientation {
    /// Faces to reverse.
    pub flip: Vec<bool>,
    /// Components where propagation met a contradiction (non-orientable surfaces).
    pub non_orientable_components: usize,
    /// One face per contradiction found.
    pub conflict_faces: Vec<u32>,
}

impl Orientation {
    /// Number of faces to reverse.
    pub fn flip_count(&self) -> usize {
        self.flip.iter().filter(|&&f| f).count()
    }
}

/// Propagates orientation across edges with exactly two faces, component by component.
/// Closed components end up with outward normals (positive signed volume); open ones keep
/// the orientation that needs the fewest flips.
pub fn propagate(mesh: &TriMesh) -> Orientation {
    let conn = mesh.connectivity();
    let (offsets, halfedges) = halfedges_by_edge(mesh);
    let faces = mesh.face_count();
    let mut flip = vec![false; faces];
    let mut component = vec![INVALID; faces];
    let mut result = Orientation::default();
    let mut queue = VecDeque::new();
    for seed in 0..faces as u32 {
        if component[seed as usize] != INVALID || conn.edge(3 * seed).is_none() {
            continue;
        }
        let mut members = vec![seed];
        let mut closed = true;
        let mut conflict = false;
        component[seed as usize] = seed;
        queue.push_back(seed);
        while let Some(f) = queue.pop_front() {
            for h in 3 * f..3 * f + 3 {
                let e = conn.edge(h).expect("usable face") as usize;
                let around = &halfedges[offsets[e] as usize..offsets[e + 1] as usize];
                if around.len() != 2 {
                    closed &= around.len() > 2;
                    continue;
                }
                let k = if around[0] == h { around[1] } else { around[0] };
                let g = conn.face(k);
                let same_direction = conn.origin(h) == conn.origin(k);
                let wanted = flip[f as usize] ^ same_direction;
                if component[g as usize] == INVALID {
                    component[g as usize] = seed;
                    flip[g as usize] = wanted;
                    members.push(g);
                    queue.push_back(g);
                } else if flip[g as usize] != wanted && !conflict {
                    conflict = true;
                    result.conflict_faces.push(g);
                }
            }
        }
        if conflict {
            result.non_orientable_components += 1;
            continue;
        }
        let reverse_all = if closed {
            let volume: f64 = members
                .iter()
                .map(|&f| {
                    let [a, b, c] = mesh.triangle(f);
                    let v = a.dot(b.cross(c));
                    if flip[f as usize] {
                        -v
                    } else {
                        v
                    }
                })
                .sum();
            volume < 0.0
        } else {
            2 * members.iter().filter(|&&f| flip[f as usize]).count() > members.len()
        };
        if reverse_all {
            for &f in &members {
                flip[f as usize] = !flip[f as usize];
            }
        }
    }
    result.flip = flip;
    result
}

/// All half-edges of each edge (CSR), in either direction.
fn halfedges_by_edge(mesh: &TriMesh) -> (Vec<u32>, Vec<u32>) {
    let conn = mesh.connectivity();
    let mut offsets = vec![0u32; conn.edge_count() + 1];
    for h in 0..conn.halfedge_count() as u32 {
        if let Some(e) = conn.edge(h) {
            offsets[e as usize + 1] += 1;
        }
    }
    for e in 0..conn.edge_count() {
        offsets[e + 1] += offsets[e];
    }
    let mut fill = offsets.clone();
    let mut list = vec![0u32; offsets[conn.edge_count()] as usize];
    for h in 0..conn.halfedge_count() as u32 {
        if let Some(e) = conn.edge(h) {
            list[fill[e as usize] as usize] = h;
            fill[e as usize] += 1;
        }
    }
    (offsets, list)
}
