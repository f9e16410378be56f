//! Queries on the windows a run leaves behind: the exact distance at any surface point, and
//! the geodesic from a point back to its nearest source.
//!
//! The last straight piece of a geodesic to a point `q` of a face starts at a source in the
//! face, at a corner (a pseudo-source, or a vertex the path runs through), or at the point
//! where it enters the face through a side, which the final window there covers. So the
//! distance at `q` is the smallest of: source distances, corner distance plus `|corner − q|`,
//! and `σ + |src − p| + |p − q|` over the windows entering the face, with `p` the window point
//! on the line from its source to `q` (clamped into the window, so every candidate is the
//! length of a real path and the minimum is exact).

use crate::geodesic::SurfacePath;
use crate::surface_point::SurfacePoint;

use super::propagate::Run;
use super::surface::{opposite_halfedge, Surface};
use super::window::MIN_WINDOW_REL;
use crate::geodesic::beam::{dist, sight_crossing};

/// Arrivals within this relative difference are equally short; the preferred kind wins
/// (see [`Via::rank`]).
const PREFER_REL: f64 = 1e-12;

/// Where the last straight piece of a geodesic to a point starts.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Via {
    /// At source `i` of the run.
    Source(u32),
    /// At a vertex.
    Vertex(u32),
    /// At the point `x` (from the first vertex) of `edge`, entering the face from across.
    Edge { edge: u32, x: f64 },
}

impl Via {
    /// Preference among paths of equal length: end at a source, else pass through a vertex
    /// rather than graze it on an edge.
    fn rank(self) -> u8 {
        match self {
            Via::Source(_) => 0,
            Via::Vertex(_) => 1,
            Via::Edge { .. } => 2,
        }
    }
}

/// The best way found so far to reach a point, and the face its last piece crosses.
#[derive(Clone, Copy, Debug)]
struct Arrival {
    distance: f64,
    via: Via,
    face: u32,
}

impl Arrival {
    /// Keeps the better of `self` and a candidate; ties go to the lower rank.
    fn consider(&mut self, distance: f64, via: Via) {
        let tie = PREFER_REL * self.distance.min(distance);
        if distance < self.distance - tie
            || (distance <= self.distance + tie && via.rank() < self.via.rank())
        {
            *self = Arrival {
                distance,
                via,
                face: self.face,
            };
        }
    }

    fn better(self, other: Arrival) -> Arrival {
        let tie = PREFER_REL * self.distance.min(other.distance);
        let wins = other.distance < self.distance - tie
            || (other.distance <= self.distance + tie && other.via.rank() < self.via.rank());
        if wins {
            other
        } else {
            self
        }
    }
}

/// Where a backwards walk along a geodesic stands.
#[derive(Clone, Copy, Debug)]
enum Cursor {
    Vertex(u32),
    /// On `edge` at parameter `t`, having arrived through the face `from` (if any).
    Edge {
        edge: u32,
        t: f64,
        from: Option<u32>,
    },
    Face {
        face: u32,
        bary: [f64; 3],
    },
}

impl Run {
    /// The distance at `p`, or `None` when no source reaches it.
    pub fn distance_at(&self, s: &Surface, p: SurfacePoint) -> Option<f64> {
        let d = match p {
            SurfacePoint::Vertex(v) => self.distance[v as usize],
            _ => self.arrival(s, cursor_at(s, p))?.distance,
        };
        d.is_finite().then_some(d)
    }

    /// The geodesic from `target` back to its nearest source.
    pub fn path(&self, s: &Surface, target: SurfacePoint) -> Option<SurfacePath> {
        let mut points = vec![target];
        let mut cursor = cursor_at(s, target);
        // Each step crosses a face or reaches a vertex, and a geodesic crosses a face at most
        // once per unfolding: this bound is never reached by a well-formed walk.
        let max_steps = 4 * (s.mesh.face_count() + s.mesh.vertex_count()) + 8;
        for _ in 0..max_steps {
            if let Cursor::Vertex(v) = cursor {
                if self.is_source_vertex(v) {
                    return Some(SurfacePath { points });
                }
            }
            let arrival = self.arrival(s, cursor)?;
            if !arrival.distance.is_finite() {
                return None;
            }
            let (point, next) = match arrival.via {
                Via::Source(i) => {
                    let source = self.sources[i as usize];
                    if points.last() != Some(&source) {
                        points.push(source);
                    }
                    return Some(SurfacePath { points });
                }
                Via::Vertex(v) => (SurfacePoint::Vertex(v), Cursor::Vertex(v)),
                Via::Edge { edge, x } => edge_step(s, edge, x, arrival.face),
            };
            points.push(point);
            cursor = next;
        }
        None
    }

    fn is_source_vertex(&self, v: u32) -> bool {
        self.distance[v as usize] == 0.0
            && self
                .sources
                .iter()
                .any(|p| matches!(p, SurfacePoint::Vertex(u) if *u == v))
    }

    /// The best arrival at the cursor's point from the faces it can be reached through.
    fn arrival(&self, s: &Surface, cursor: Cursor) -> Option<Arrival> {
        match cursor {
            Cursor::Vertex(v) => s
                .conn
                .outgoing(v)
                .iter()
                .map(|&h| self.arrival_in_face(s, h / 3, unit_bary((h % 3) as usize)))
                .reduce(Arrival::better),
            Cursor::Edge { edge, t, from } => {
                let first = s.first(edge);
                [Some((first, t)), s.conn.twin(first).map(|h| (h, 1.0 - t))]
                    .into_iter()
                    .flatten()
                    .filter(|&(h, _)| Some(h / 3) != from)
                    .map(|(h, t)| self.arrival_in_face(s, h / 3, halfedge_bary(h, t)))
                    .reduce(Arrival::better)
            }
            Cursor::Face { face, bary } => Some(self.arrival_in_face(s, face, bary)),
        }
    }

    /// The best arrival at the point `bary` of `face` from inside the face: from sources
    /// touching it, from its corners, and through its sides from across. Sides and corners
    /// the point lies on are skipped (the neighbouring faces cover them).
    fn arrival_in_face(&self, s: &Surface, face: u32, bary: [f64; 3]) -> Arrival {
        let corners = s.mesh.faces()[face as usize];
        let tri = s.mesh.triangle(face);
        let q = tri[0] * bary[0] + tri[1] * bary[1] + tri[2] * bary[2];
        let mut best = Arrival {
            distance: f64::INFINITY,
            via: Via::Edge { edge: 0, x: 0.0 },
            face,
        };
        for k in 0..3 {
            if bary[k] < 1.0 {
                let d = self.distance[corners[k] as usize] + tri[k].distance(q);
                best.consider(d, Via::Vertex(corners[k]));
            }
            if bary[k] > 0.0 {
                self.arrive_through_side(s, face, k, bary, &mut best);
            }
        }
        let start = self.source_faces.partition_point(|f| f.face < face);
        for sf in self.source_faces[start..]
            .iter()
            .take_while(|f| f.face == face)
        {
            let d = self.sources[sf.source as usize]
                .position(s.mesh)
                .distance(q);
            best.consider(d, Via::Source(sf.source));
        }
        best
    }

    /// Considers the windows entering `face` through its side opposite corner `k`.
    fn arrive_through_side(
        &self,
        s: &Surface,
        face: u32,
        k: usize,
        bary: [f64; 3],
        best: &mut Arrival,
    ) {
        let h = opposite_halfedge(face, k);
        let edge = s.edge(h);
        let into_first = s.first(edge) == h;
        let len = s.edge_len[edge as usize];
        let q = s.point_in_frame(face, k, bary);
        for w in &self.edge_windows[edge as usize] {
            if w.into_first != into_first {
                continue;
            }
            let (src, lo, hi) = s.in_frame_of(h, w);
            if src[1] >= 0.0 {
                continue;
            }
            let x = sight_crossing(src, q).clamp(lo, hi);
            let d = w.sigma + dist(src, [x, 0.0]) + dist([x, 0.0], q);
            let x_edge = if into_first { x } else { len - x };
            best.consider(d, Via::Edge { edge, x: x_edge });
        }
    }
}

fn unit_bary(k: usize) -> [f64; 3] {
    let mut bary = [0.0; 3];
    bary[k] = 1.0;
    bary
}

/// Barycentric coordinates in the face of `h` of the point at `t` (0 at the origin of `h`,
/// 1 at its target).
fn halfedge_bary(h: u32, t: f64) -> [f64; 3] {
    let mut bary = [0.0; 3];
    bary[(h % 3) as usize] = 1.0 - t;
    bary[((h + 1) % 3) as usize] = t;
    bary
}

/// The walk's cursor at a surface point given by the caller. A face point on a side or at a
/// corner starts as that edge or vertex point, so that every face it lies on is searched
/// (a face alone covers only the point's arrivals from inside it).
fn cursor_at(s: &Surface, p: SurfacePoint) -> Cursor {
    match p.simplified(s.mesh, 0.0) {
        SurfacePoint::Vertex(v) => Cursor::Vertex(v),
        SurfacePoint::Edge { edge, t } => Cursor::Edge {
            edge,
            t,
            from: None,
        },
        SurfacePoint::Face { face, bary } => Cursor::Face { face, bary },
    }
}

/// The path point and next cursor after stepping back across `edge` at `x`, leaving face
/// `from`: a vertex when the crossing is at an end of the edge, otherwise an edge point.
fn edge_step(s: &Surface, edge: u32, x: f64, from: u32) -> (SurfacePoint, Cursor) {
    let len = s.edge_len[edge as usize];
    let [a, b] = s.conn.edge_vertices(edge);
    let end = 2.0 * MIN_WINDOW_REL * len;
    if x <= end {
        return (SurfacePoint::Vertex(a), Cursor::Vertex(a));
    }
    if x >= len - end {
        return (SurfacePoint::Vertex(b), Cursor::Vertex(b));
    }
    let t = x / len;
    let point = SurfacePoint::Edge { edge, t };
    let cursor = Cursor::Edge {
        edge,
        t,
        from: Some(from),
    };
    (point, cursor)
}
