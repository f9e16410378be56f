//! The refinement baseline: shortest paths in a graph refined with Steiner points.
//!
//! The paper compares its direction method with shortest paths on a globally refined mesh.
//! Midpoint subdivision would not do: its new edges are parallel to the old ones, so paths
//! along them are exactly as long. Instead each edge gets `m` equally spaced Steiner points and
//! every pair of points on the boundary of a face is joined by a straight segment inside the
//! face (Lanthier, Maheshwari, Sack 1997). Paths in this graph cross faces, and their length
//! converges to the geodesic distance as `m` grows, at the cost of `O(m²)` graph edges per
//! face.

use std::collections::BinaryHeap;

use crate::geodesic::edge::{seed_vertices, Entry};
use crate::geodesic::DistanceField;
use crate::math::Vec3;
use crate::mesh::TriMesh;
use crate::surface_point::SurfacePoint;

/// The Steiner graph of a mesh: vertices first, then `m` points per edge.
#[derive(Clone, Debug)]
pub struct SteinerGraph {
    vertex_count: usize,
    per_edge: u32,
    offsets: Vec<u32>,
    neighbors: Vec<u32>,
    lengths: Vec<f64>,
}

impl SteinerGraph {
    /// Builds the graph with `per_edge` Steiner points on every edge.
    pub fn new(mesh: &TriMesh, per_edge: u32) -> Self {
        let conn = mesh.connectivity();
        let n = mesh.vertex_count();
        let m = per_edge as usize;
        let node_count = n + conn.edge_count() * m;
        let mut lists: Vec<Vec<(u32, f64)>> = vec![Vec::new(); node_count];
        let mut nodes: Vec<(u32, Vec3)> = Vec::new();
        for f in 0..mesh.face_count() as u32 {
            if conn.edge(3 * f).is_none() {
                continue;
            }
            nodes.clear();
            for h in 3 * f..3 * f + 3 {
                let v = conn.origin(h);
                nodes.push((v, mesh.position(v)));
                let e = conn.edge(h).expect("usable face") as usize;
                for j in 0..m {
                    let node = (n + e * m + j) as u32;
                    nodes.push((node, node_position(mesh, n, per_edge, node)));
                }
            }
            // Every pair of boundary points of a face is joined by a segment inside it.
            for (i, &(a, pa)) in nodes.iter().enumerate() {
                for &(b, pb) in &nodes[i + 1..] {
                    let l = pa.distance(pb);
                    lists[a as usize].push((b, l));
                    lists[b as usize].push((a, l));
                }
            }
        }
        let mut offsets = vec![0u32];
        let mut neighbors = Vec::new();
        let mut lengths = Vec::new();
        for mut l in lists {
            l.sort_unstable_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
            l.dedup_by_key(|x| x.0);
            neighbors.extend(l.iter().map(|x| x.0));
            lengths.extend(l.iter().map(|x| x.1));
            offsets.push(neighbors.len() as u32);
        }
        SteinerGraph {
            vertex_count: n,
            per_edge,
            offsets,
            neighbors,
            lengths,
        }
    }

    /// The surface point of a graph node.
    pub fn surface_point(&self, node: u32) -> SurfacePoint {
        if (node as usize) < self.vertex_count {
            return SurfacePoint::Vertex(node);
        }
        let k = node as usize - self.vertex_count;
        let m = self.per_edge as usize;
        let (edge, j) = ((k / m) as u32, (k % m) as f64 + 1.0);
        SurfacePoint::Edge {
            edge,
            t: j / (self.per_edge as f64 + 1.0),
        }
    }

    /// Dijkstra from the sources: distances at the mesh's vertices, and the predecessor of
    /// every node (vertices and Steiner points; `u32::MAX` for none).
    pub fn search(&self, mesh: &TriMesh, sources: &[SurfacePoint]) -> (DistanceField, Vec<u32>) {
        let (dist, pred) = self.search_nodes(&seed_vertices(mesh, sources));
        (DistanceField::new(dist[..self.vertex_count].to_vec()), pred)
    }

    fn search_nodes(&self, seeds: &[(u32, f64)]) -> (Vec<f64>, Vec<u32>) {
        let nodes = self.offsets.len() - 1;
        let mut dist = vec![f64::INFINITY; nodes];
        let mut pred = vec![u32::MAX; nodes];
        let mut heap = BinaryHeap::new();
        for &(v, d) in seeds {
            if d < dist[v as usize] {
                dist[v as usize] = d;
                heap.push(Entry { key: d, vertex: v });
            }
        }
        while let Some(Entry { key, vertex: u }) = heap.pop() {
            if key > dist[u as usize] {
                continue;
            }
            let r = self.offsets[u as usize] as usize..self.offsets[u as usize + 1] as usize;
            for (&w, &l) in self.neighbors[r.clone()].iter().zip(&self.lengths[r]) {
                if key + l < dist[w as usize] {
                    dist[w as usize] = key + l;
                    pred[w as usize] = u;
                    heap.push(Entry {
                        key: key + l,
                        vertex: w,
                    });
                }
            }
        }
        (dist, pred)
    }
}

fn node_position(mesh: &TriMesh, n: usize, per_edge: u32, node: u32) -> Vec3 {
    let k = node as usize - n;
    let m = per_edge as usize;
    let [a, b] = mesh.connectivity().edge_vertices((k / m) as u32);
    let t = ((k % m) as f64 + 1.0) / (per_edge as f64 + 1.0);
    mesh.position(a).lerp(mesh.position(b), t)
}
