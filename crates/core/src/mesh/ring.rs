//! Ring clusters of order 1..k around a vertex: vertex, face and EDGE sets.
//!
//! The cluster of order `k` around `v` (the paper's "k-th order ring cluster") is the set of
//! faces incident to a vertex at ring distance `< k` from `v`, together with their vertices
//! (ring distance `≤ k`) and their edges. Order 1 is the star of `v`: its faces, its
//! neighbours, its spokes and the rim edges opposite to it. Curvature by normal sections
//! intersects cutting planes with these edges.

use crate::math::Vec3;
use crate::mesh::Connectivity;

/// A ring cluster around a centre vertex. Reuse one value across calls to avoid allocation.
#[derive(Clone, Debug, Default)]
pub struct RingCluster {
    /// Vertices in breadth-first order, the centre first.
    pub vertices: Vec<u32>,
    /// Ring distance of each entry of `vertices` (0 for the centre).
    pub rings: Vec<u8>,
    /// Faces of the cluster.
    pub faces: Vec<u32>,
    /// Edges of the cluster's faces, each once.
    pub edges: Vec<u32>,
}

/// Builds [`RingCluster`]s without allocating once warmed up; keep one per thread.
///
/// ```
/// use trimetric::shapes;
/// use trimetric::mesh::{ClusterBuilder, RingCluster};
/// let mesh = shapes::icosphere(1.0, 2);
/// let conn = mesh.connectivity();
/// let mut builder = ClusterBuilder::new(conn);
/// let mut cluster = RingCluster::default();
/// builder.build(conn, 0, 1, &mut cluster);
/// let valence = conn.valence(0);
/// assert_eq!(cluster.vertices.len(), 1 + valence);
/// assert_eq!(cluster.faces.len(), valence);
/// assert_eq!(cluster.edges.len(), 2 * valence); // spokes and rim
/// ```
#[derive(Clone, Debug)]
pub struct ClusterBuilder {
    vertex_stamp: Vec<u32>,
    face_stamp: Vec<u32>,
    edge_stamp: Vec<u32>,
    stamp: u32,
}

impl ClusterBuilder {
    /// A builder sized for `conn`.
    pub fn new(conn: &Connectivity) -> Self {
        ClusterBuilder {
            vertex_stamp: vec![0; conn.vertex_count()],
            face_stamp: vec![0; conn.face_count()],
            edge_stamp: vec![0; conn.edge_count()],
            stamp: 0,
        }
    }

    /// Fills `out` with the cluster of order `order` (≥ 1) around `center`.
    pub fn build(&mut self, conn: &Connectivity, center: u32, order: u8, out: &mut RingCluster) {
        self.start(center, out);
        let mut ring_start = 0;
        for ring in 0..order {
            let ring_end = out.vertices.len();
            for i in ring_start..ring_end {
                self.add_star(conn, out.vertices[i], ring + 1, out);
            }
            ring_start = ring_end;
        }
    }

    /// Fills `out` with the ball cluster of `radius` around `center`: the faces incident to
    /// the vertices that lie within Euclidean distance `radius` of the centre and are
    /// connected to it through such vertices (always at least the order-1 cluster).
    /// Neighbourhoods of a fixed size, not a fixed ring count, suit irregular meshes.
    /// `rings` holds breadth-first hop counts.
    ///
    /// ```
    /// use trimetric::shapes;
    /// use trimetric::mesh::{ClusterBuilder, RingCluster};
    /// let mesh = shapes::plane_grid(20, 20, 2.0, 2.0); // spacing 0.1, vertex 220 at (0, 0)
    /// let conn = mesh.connectivity();
    /// let mut builder = ClusterBuilder::new(conn);
    /// let (mut ball, mut ring) = (RingCluster::default(), RingCluster::default());
    /// builder.build_ball(conn, mesh.positions(), 220, 0.15, &mut ball);
    /// builder.build(conn, 220, 3, &mut ring);
    /// assert!(ball.vertices.len() > 13 && ball.vertices.len() < ring.vertices.len());
    /// ```
    pub fn build_ball(
        &mut self,
        conn: &Connectivity,
        positions: &[Vec3],
        center: u32,
        radius: f64,
        out: &mut RingCluster,
    ) {
        self.start(center, out);
        let c = positions[center as usize];
        let r2 = radius * radius;
        let mut i = 0;
        while i < out.vertices.len() {
            let v = out.vertices[i];
            if i == 0 || (positions[v as usize] - c).norm_squared() <= r2 {
                let hops = out.rings[i].saturating_add(1);
                self.add_star(conn, v, hops, out);
            }
            i += 1;
        }
    }

    /// Whether face `f` belongs to the cluster built last.
    pub fn has_face(&self, f: u32) -> bool {
        self.stamp != 0 && self.face_stamp[f as usize] == self.stamp
    }

    fn start(&mut self, center: u32, out: &mut RingCluster) {
        self.next_stamp();
        out.vertices.clear();
        out.rings.clear();
        out.faces.clear();
        out.edges.clear();
        self.vertex_stamp[center as usize] = self.stamp;
        out.vertices.push(center);
        out.rings.push(0);
    }

    /// Adds the faces around `v` that are not in `out` yet, with their new vertices (at ring
    /// `ring`) and edges.
    fn add_star(&mut self, conn: &Connectivity, v: u32, ring: u8, out: &mut RingCluster) {
        let s = self.stamp;
        for &h in conn.outgoing(v) {
            let f = conn.face(h);
            if self.face_stamp[f as usize] == s {
                continue;
            }
            self.face_stamp[f as usize] = s;
            out.faces.push(f);
            for g in [h, conn.next(h), conn.prev(h)] {
                let w = conn.origin(g);
                if self.vertex_stamp[w as usize] != s {
                    self.vertex_stamp[w as usize] = s;
                    out.vertices.push(w);
                    out.rings.push(ring);
                }
                if let Some(e) = conn.edge(g) {
                    if self.edge_stamp[e as usize] != s {
                        self.edge_stamp[e as usize] = s;
                        out.edges.push(e);
                    }
                }
            }
        }
    }

    fn next_stamp(&mut self) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.vertex_stamp.fill(0);
            self.face_stamp.fill(0);
            self.edge_stamp.fill(0);
            self.stamp = 1;
        }
    }
}
