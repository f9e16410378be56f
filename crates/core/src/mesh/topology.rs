//! Global topology: boundary loops, connected components, Euler characteristic.

use crate::mesh::{Connectivity, INVALID};

/// Connected components of the faces (faces sharing a vertex are connected).
#[derive(Clone, Debug)]
pub struct Components {
    /// Component of each face, numbered from 0 by decreasing face count (0 = largest).
    pub face_component: Vec<u32>,
    /// Number of faces in each component.
    pub face_counts: Vec<usize>,
}

impl Components {
    /// Number of components.
    pub fn count(&self) -> usize {
        self.face_counts.len()
    }
}

impl Connectivity {
    /// The boundary loops: the connected curves formed by boundary edges, each as a closed
    /// walk of boundary half-edges (the face is on the left). Where loops touch at a
    /// non-manifold (bow-tie) vertex they form one curve, and its walk passes through that
    /// vertex more than once; after [`repair`](crate::repair::repair) splits the vertex they
    /// become separate loops. The count equals the number of connected components of the
    /// boundary edges. On a mesh with inconsistently oriented or non-manifold edges a loop may
    /// be an open chain rather than a closed walk.
    pub fn boundary_loops(&self) -> Vec<Vec<u32>> {
        let cycles = self.boundary_cycles();
        let mut sets = UnionFind::new(cycles.len());
        let mut owner = vec![INVALID; self.vertex_count()];
        for (c, cycle) in cycles.iter().enumerate() {
            for &h in cycle {
                for end in [self.origin(h), self.target(h)] {
                    let v = &mut owner[end as usize];
                    if *v == INVALID {
                        *v = c as u32;
                    } else {
                        sets.union(*v, c as u32);
                    }
                }
            }
        }
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut group_of = vec![INVALID; cycles.len()];
        for c in 0..cycles.len() {
            let r = sets.find(c as u32) as usize;
            if group_of[r] == INVALID {
                group_of[r] = groups.len() as u32;
                groups.push(Vec::new());
            }
            groups[group_of[r] as usize].push(c);
        }
        groups
            .into_iter()
            .map(|g| self.splice_cycles(&cycles, g))
            .collect()
    }

    /// Joins cycles that share vertices into one closed walk, inserting each cycle where it
    /// meets the walk built so far.
    fn splice_cycles(&self, cycles: &[Vec<u32>], mut group: Vec<usize>) -> Vec<u32> {
        let mut walk = cycles[group.remove(0)].clone();
        while !group.is_empty() {
            let found = group.iter().enumerate().find_map(|(k, &c)| {
                cycles[c].iter().enumerate().find_map(|(j, &h)| {
                    let v = self.origin(h);
                    walk.iter()
                        .position(|&g| self.origin(g) == v)
                        .map(|i| (k, c, i, j))
                })
            });
            // Open chains (inconsistent orientation) may meet only at an end: append them.
            let (k, c, i, j) = found.unwrap_or((0, group[0], walk.len(), 0));
            let other = &cycles[c];
            let rotated = other[j..].iter().chain(&other[..j]).copied();
            walk.splice(i..i, rotated);
            group.remove(k);
        }
        walk
    }

    /// Boundary cycles walked fan by fan: at a bow-tie vertex each fan's boundary continues
    /// within that fan.
    fn boundary_cycles(&self) -> Vec<Vec<u32>> {
        let mut seen = vec![false; self.halfedge_count()];
        let mut cycles = Vec::new();
        for start in 0..self.halfedge_count() as u32 {
            if seen[start as usize] || !self.is_boundary_halfedge(start) {
                continue;
            }
            let mut cycle = Vec::new();
            let mut h = start;
            while !seen[h as usize] {
                seen[h as usize] = true;
                cycle.push(h);
                match self.next_boundary_halfedge(h) {
                    Some(n) => h = n,
                    None => break,
                }
            }
            cycles.push(cycle);
        }
        cycles
    }

    /// The boundary half-edge that follows boundary half-edge `h` around the same fan of its
    /// target vertex.
    fn next_boundary_halfedge(&self, h: u32) -> Option<u32> {
        let mut g = self.next(h);
        for _ in 0..self.vertex_face_count(self.origin(g)) + 1 {
            if self.is_boundary_halfedge(g) {
                return Some(g);
            }
            g = self.next(self.twin(g)?);
        }
        None
    }

    /// Connected components of the usable faces; faces that share a vertex are connected.
    /// Faces that repeat a vertex belong to no component ([`INVALID`]).
    pub fn components(&self) -> Components {
        let mut sets = UnionFind::new(self.face_count());
        for v in 0..self.vertex_count() as u32 {
            let out = self.outgoing(v);
            if let Some(&first) = out.first() {
                for &h in &out[1..] {
                    sets.union(self.face(first), self.face(h));
                }
            }
        }
        let mut root_label = vec![INVALID; self.face_count()];
        let mut counts = Vec::new();
        let mut face_component = vec![INVALID; self.face_count()];
        for f in 0..self.face_count() as u32 {
            if self.edge(3 * f).is_none() {
                continue;
            }
            let r = sets.find(f) as usize;
            if root_label[r] == INVALID {
                root_label[r] = counts.len() as u32;
                counts.push(0usize);
            }
            face_component[f as usize] = root_label[r];
            counts[root_label[r] as usize] += 1;
        }
        // Renumber by decreasing size so that component 0 is the largest.
        let mut order: Vec<u32> = (0..counts.len() as u32).collect();
        order.sort_by_key(|&c| (std::cmp::Reverse(counts[c as usize]), c));
        let mut rank = vec![0u32; counts.len()];
        for (new, &old) in order.iter().enumerate() {
            rank[old as usize] = new as u32;
        }
        for c in face_component.iter_mut().filter(|c| **c != INVALID) {
            *c = rank[*c as usize];
        }
        let face_counts = order.iter().map(|&c| counts[c as usize]).collect();
        Components {
            face_component,
            face_counts,
        }
    }

    /// Number of vertices used by at least one usable face.
    pub fn used_vertex_count(&self) -> usize {
        (0..self.vertex_count() as u32)
            .filter(|&v| !self.is_unused_vertex(v))
            .count()
    }

    /// Number of faces that do not repeat a vertex.
    pub fn usable_face_count(&self) -> usize {
        (0..self.face_count() as u32)
            .filter(|&f| self.edge(3 * f).is_some())
            .count()
    }

    /// Euler characteristic V − E + F over used vertices and usable faces
    /// (2 for a sphere, 0 for a torus, 1 for a disk).
    pub fn euler_characteristic(&self) -> i64 {
        self.used_vertex_count() as i64 - self.edge_count() as i64 + self.usable_face_count() as i64
    }
}

/// Disjoint sets with path halving and union by size.
struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let gp = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = gp;
            x = gp;
        }
        x
    }

    fn union(&mut self, a: u32, b: u32) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a as usize] < self.size[b as usize] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b as usize] = a;
        self.size[a as usize] += self.size[b as usize];
    }
}
