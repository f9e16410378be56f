//! Half-edge connectivity of a triangle list, built in O(n).
//!
//! Half-edge `h = 3 f + i` runs from corner `i` of face `f` to corner `(i + 1) % 3`, so `next`,
//! `prev` and `face` are arithmetic and only twins, edges and vertex fans are stored. The
//! structure is built for any face list, including broken ones: faces that repeat a vertex
//! are left out (they get no edges), and an edge shared by more than two faces, or by two
//! faces that traverse it in the same direction, gets no twins. Such edges are reported by
//! [`Connectivity::edge_face_count`] and [`Connectivity::is_consistently_oriented_edge`], so
//! validation can name them while traversal stays well defined.

use rayon::prelude::*;

/// Marks a missing half-edge, edge or vertex.
pub const INVALID: u32 = u32::MAX;

/// Half-edge connectivity of a [`TriMesh`](crate::TriMesh).
#[derive(Clone, Debug)]
pub struct Connectivity {
    /// Flattened face corners: `corners[3 f + i]` is vertex `i` of face `f`.
    corners: Vec<u32>,
    /// Opposite half-edge, or [`INVALID`] on boundary, non-manifold and skipped half-edges.
    twin: Vec<u32>,
    /// Undirected edge of each half-edge, or [`INVALID`] for faces that repeat a vertex.
    edge: Vec<u32>,
    /// The lowest-numbered half-edge of each edge.
    edge_halfedge: Vec<u32>,
    /// Number of half-edges (= face sides) on each edge, in either direction.
    edge_faces: Vec<u32>,
    /// Per-vertex ranges into `outgoing` (CSR, length `vertices + 1`).
    vertex_offsets: Vec<u32>,
    /// Outgoing half-edges of each vertex, ordered counter-clockwise fan by fan; each open fan
    /// starts with its outgoing boundary half-edge.
    outgoing: Vec<u32>,
}

/// What a scan of one half-edge's vertex pair finds.
#[derive(Clone, Copy)]
struct EdgeScan {
    twin: u32,
    representative: u32,
    count: u32,
}

impl Connectivity {
    /// Builds connectivity for `vertex_count` vertices and the given triangles.
    ///
    /// Indices must be below `vertex_count` (as [`TriMesh::new`](crate::TriMesh::new)
    /// guarantees).
    pub fn new(vertex_count: usize, faces: &[[u32; 3]]) -> Self {
        let corners: Vec<u32> = faces.iter().flatten().copied().collect();
        let usable = |h: usize| {
            let f = h / 3;
            let [a, b, c] = faces[f];
            a != b && b != c && a != c
        };
        let (vertex_offsets, unordered) = outgoing_by_origin(vertex_count, &corners, &usable);
        let target = |h: u32| corners[next(h) as usize];
        let scans: Vec<EdgeScan> = (0..corners.len())
            .into_par_iter()
            .map(|h| {
                if !usable(h) {
                    return EdgeScan {
                        twin: INVALID,
                        representative: INVALID,
                        count: 0,
                    };
                }
                let (a, b) = (corners[h], target(h as u32));
                let out = |v: u32| {
                    &unordered[vertex_offsets[v as usize] as usize
                        ..vertex_offsets[v as usize + 1] as usize]
                };
                let mut scan = EdgeScan {
                    twin: INVALID,
                    representative: h as u32,
                    count: 0,
                };
                let mut opposite = 0;
                for &g in out(b).iter().filter(|&&g| target(g) == a) {
                    opposite += 1;
                    scan.twin = g;
                    scan.representative = scan.representative.min(g);
                }
                let same = out(a).iter().filter(|&&g| target(g) == b).count() as u32;
                for &g in out(a).iter().filter(|&&g| target(g) == b) {
                    scan.representative = scan.representative.min(g);
                }
                scan.count = opposite + same;
                if !(opposite == 1 && same == 1) {
                    scan.twin = INVALID;
                }
                scan
            })
            .collect();

        let mut edge = vec![INVALID; corners.len()];
        let mut edge_halfedge = Vec::new();
        let mut edge_faces = Vec::new();
        for (h, s) in scans.iter().enumerate() {
            if s.representative == INVALID {
                continue;
            }
            // The representative is the lowest half-edge of the pair, so it is numbered first.
            edge[h] = if s.representative as usize == h {
                edge_halfedge.push(h as u32);
                edge_faces.push(s.count);
                (edge_halfedge.len() - 1) as u32
            } else {
                edge[s.representative as usize]
            };
        }
        let twin: Vec<u32> = scans.iter().map(|s| s.twin).collect();
        let outgoing = order_fans(&vertex_offsets, &unordered, &twin);
        Connectivity {
            corners,
            twin,
            edge,
            edge_halfedge,
            edge_faces,
            vertex_offsets,
            outgoing,
        }
    }

    /// Number of vertices (used or not).
    pub fn vertex_count(&self) -> usize {
        self.vertex_offsets.len() - 1
    }

    /// Number of faces (including skipped ones).
    pub fn face_count(&self) -> usize {
        self.corners.len() / 3
    }

    /// Number of half-edges: three per face.
    pub fn halfedge_count(&self) -> usize {
        self.corners.len()
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.edge_halfedge.len()
    }

    /// The face a half-edge belongs to.
    pub fn face(&self, h: u32) -> u32 {
        h / 3
    }

    /// Next half-edge in the same face (counter-clockwise).
    pub fn next(&self, h: u32) -> u32 {
        next(h)
    }

    /// Previous half-edge in the same face.
    pub fn prev(&self, h: u32) -> u32 {
        prev(h)
    }

    /// Vertex a half-edge starts at.
    pub fn origin(&self, h: u32) -> u32 {
        self.corners[h as usize]
    }

    /// Vertex a half-edge points to.
    pub fn target(&self, h: u32) -> u32 {
        self.corners[next(h) as usize]
    }

    /// The opposite half-edge in the neighbouring face; `None` on a boundary and on edges
    /// that are non-manifold or inconsistently oriented.
    pub fn twin(&self, h: u32) -> Option<u32> {
        valid(self.twin[h as usize])
    }

    /// The undirected edge of a half-edge; `None` for faces that repeat a vertex.
    pub fn edge(&self, h: u32) -> Option<u32> {
        valid(self.edge[h as usize])
    }

    /// The lowest-numbered half-edge on edge `e`.
    pub fn edge_halfedge(&self, e: u32) -> u32 {
        self.edge_halfedge[e as usize]
    }

    /// The two end vertices of edge `e`, in the direction of [`Self::edge_halfedge`].
    pub fn edge_vertices(&self, e: u32) -> [u32; 2] {
        let h = self.edge_halfedge(e);
        [self.origin(h), self.target(h)]
    }

    /// How many faces share edge `e`: 1 on a boundary, 2 inside, more when non-manifold.
    pub fn edge_face_count(&self, e: u32) -> u32 {
        self.edge_faces[e as usize]
    }

    /// True for an edge with exactly one face.
    pub fn is_boundary_edge(&self, e: u32) -> bool {
        self.edge_faces[e as usize] == 1
    }

    /// True for an edge with two faces that traverse it in opposite directions, or a boundary
    /// edge; false where two faces disagree about orientation or more than two faces meet.
    pub fn is_consistently_oriented_edge(&self, e: u32) -> bool {
        match self.edge_faces[e as usize] {
            1 => true,
            2 => self.twin(self.edge_halfedge(e)).is_some(),
            _ => false,
        }
    }

    /// True for a half-edge with no face on its other side (a boundary in the strict sense:
    /// the edge has exactly one face).
    pub fn is_boundary_halfedge(&self, h: u32) -> bool {
        self.edge(h).is_some_and(|e| self.is_boundary_edge(e))
    }

    /// Outgoing half-edges of `v` ordered counter-clockwise (seen from outside), fan by fan.
    /// Each open fan starts with its boundary half-edge. Empty for unused vertices.
    pub fn outgoing(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.outgoing[self.vertex_offsets[v] as usize..self.vertex_offsets[v + 1] as usize]
    }

    /// The next outgoing half-edge counter-clockwise around the origin of `h`, if any.
    pub fn rotate_ccw(&self, h: u32) -> Option<u32> {
        self.twin(prev(h))
    }

    /// Number of faces using vertex `v` (its corners).
    pub fn vertex_face_count(&self, v: u32) -> usize {
        self.outgoing(v).len()
    }

    /// True when no usable face refers to `v`.
    pub fn is_unused_vertex(&self, v: u32) -> bool {
        self.outgoing(v).is_empty()
    }

    /// The fans of faces around `v`: maximal sequences of faces joined by manifold edges,
    /// as ranges into [`Self::outgoing`]. A manifold vertex has exactly one.
    pub fn fans(&self, v: u32) -> impl Iterator<Item = &[u32]> + '_ {
        let out = self.outgoing(v);
        let mut start = 0;
        std::iter::from_fn(move || {
            if start >= out.len() {
                return None;
            }
            let mut end = start + 1;
            while end < out.len() && self.rotate_ccw(out[end - 1]) == Some(out[end]) {
                end += 1;
            }
            let fan = &out[start..end];
            start = end;
            Some(fan)
        })
    }

    /// Number of fans around `v` (0 for an unused vertex).
    pub fn fan_count(&self, v: u32) -> usize {
        self.fans(v).count()
    }

    /// True when the faces around `v` form one fan (a disk or half-disk).
    pub fn is_manifold_vertex(&self, v: u32) -> bool {
        self.fan_count(v) == 1
    }

    /// True when `v` lies on a boundary edge.
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        self.outgoing(v)
            .iter()
            .any(|&h| self.is_boundary_halfedge(h))
            || self
                .outgoing(v)
                .iter()
                .any(|&h| self.is_boundary_halfedge(prev(h)))
    }

    /// The neighbouring vertices of `v` in counter-clockwise order, fan by fan. An open fan
    /// contributes one more vertex than it has faces.
    pub fn neighbors(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        self.fans(v).flat_map(move |fan| {
            let last = fan[fan.len() - 1];
            let closed = self.rotate_ccw(last) == Some(fan[0]);
            let closing = (!closed).then(|| self.origin(prev(last)));
            fan.iter().map(move |&h| self.target(h)).chain(closing)
        })
    }

    /// Number of neighbouring vertices.
    pub fn valence(&self, v: u32) -> usize {
        self.neighbors(v).count()
    }

    /// Edges incident to vertex `v`; each once where the edges at `v` are manifold and
    /// consistently oriented (a non-manifold edge may repeat).
    pub fn vertex_edges(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        // Every edge at v is the edge of an outgoing half-edge or of the half-edge before one.
        self.outgoing(v).iter().flat_map(move |&h| {
            let incoming = prev(h);
            let own = self.edge(h);
            // The incoming edge is listed here only if no outgoing half-edge of v covers it,
            // which is the case exactly when it has no twin.
            let extra = self
                .twin(incoming)
                .is_none()
                .then(|| self.edge(incoming))
                .flatten();
            own.into_iter().chain(extra)
        })
    }
}

fn valid(i: u32) -> Option<u32> {
    (i != INVALID).then_some(i)
}

fn next(h: u32) -> u32 {
    if h % 3 == 2 {
        h - 2
    } else {
        h + 1
    }
}

fn prev(h: u32) -> u32 {
    if h.is_multiple_of(3) {
        h + 2
    } else {
        h - 1
    }
}

/// Buckets usable half-edges by origin vertex (counting sort): CSR offsets and entries.
fn outgoing_by_origin(
    vertex_count: usize,
    corners: &[u32],
    usable: &impl Fn(usize) -> bool,
) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; vertex_count + 1];
    for (h, &v) in corners.iter().enumerate() {
        if usable(h) {
            offsets[v as usize + 1] += 1;
        }
    }
    for v in 0..vertex_count {
        offsets[v + 1] += offsets[v];
    }
    let mut fill = offsets.clone();
    let mut entries = vec![INVALID; offsets[vertex_count] as usize];
    for (h, &v) in corners.iter().enumerate() {
        if usable(h) {
            let slot = &mut fill[v as usize];
            entries[*slot as usize] = h as u32;
            *slot += 1;
        }
    }
    (offsets, entries)
}

/// Orders each vertex's outgoing half-edges counter-clockwise: open fans first (each from
/// its boundary half-edge), then closed fans.
fn order_fans(offsets: &[u32], unordered: &[u32], twin: &[u32]) -> Vec<u32> {
    let mut ordered = vec![INVALID; unordered.len()];
    let ranges: Vec<(usize, usize)> = offsets
        .windows(2)
        .map(|w| (w[0] as usize, w[1] as usize))
        .collect();
    let mut chunks: Vec<&mut [u32]> = Vec::with_capacity(ranges.len());
    let mut rest = ordered.as_mut_slice();
    for &(a, b) in &ranges {
        let (head, tail) = rest.split_at_mut(b - a);
        chunks.push(head);
        rest = tail;
    }
    chunks
        .into_par_iter()
        .zip(ranges.par_iter())
        .for_each(|(out, &(a, b))| {
            order_vertex_fans(&unordered[a..b], twin, out);
        });
    ordered
}

/// Orders one vertex's outgoing half-edges into `out` (same length as `list`).
fn order_vertex_fans(list: &[u32], twin: &[u32], out: &mut [u32]) {
    let ccw = |h: u32| valid(twin[prev(h) as usize]);
    let mut placed = 0;
    let push_orbit = |start: u32, out: &mut [u32], placed: &mut usize| {
        let mut h = start;
        loop {
            out[*placed] = h;
            *placed += 1;
            match ccw(h) {
                Some(n) if n != start && *placed < out.len() => h = n,
                _ => break,
            }
        }
    };
    // Open fans: start where no face precedes (the half-edge has no twin).
    for &h in list {
        if twin[h as usize] == INVALID {
            push_orbit(h, out, &mut placed);
        }
    }
    // Closed fans: whatever is left, one cycle at a time.
    while placed < list.len() {
        let done = &out[..placed];
        let Some(&start) = list.iter().find(|h| !done.contains(h)) else {
            break;
        };
        push_orbit(start, out, &mut placed);
    }
}
