//! The continuous Dijkstra: sources become windows, windows are propagated across faces in
//! order of their smallest distance, and every edge keeps the lower envelope of the
//! windows that reached it.

use crate::surface_point::SurfacePoint;

use super::queue::RadixQueue;
use super::surface::{opposite_halfedge, Surface};
use super::window::{split_overlap, State, Window, P2};

/// Windows (and pieces of windows) shorter than this fraction of their edge are dropped:
/// they carry no distance information beyond rounding, and would only multiply.
pub(super) const MIN_WINDOW_REL: f64 = 1e-10;

/// A source is snapped to a vertex or edge when its barycentric coordinates are this close to
/// one (a source on the edge line would unfold onto the edge itself).
const SOURCE_SNAP: f64 = 1e-12;

/// A saddle is re-expanded as a pseudo-source only when its distance improves by more than
/// this (relative): smaller gains cannot change the result beyond rounding.
const VERTEX_GAIN_REL: f64 = 1e-12;

/// A window within this fraction of an edge's length of a vertex (an end of its own edge, or
/// the apex of the face it enters) also offers that vertex the path through its nearest
/// point. Such a path is a real one, so this never shortens a distance; it closes the
/// slivers of coverage that rounding leaves between windows whose sources differ by a hair
/// (lines through vertices, nearly tied pseudo-sources), which a vertex may sit in exactly.
const REACH_REL: f64 = 1e-5;

/// How often (in queue pops) a point-to-point run checks whether its targets are final.
const TARGET_CHECK_INTERVAL: usize = 16;

/// Marks a segment of an edge owned by the window being inserted.
const NEW: u32 = u32::MAX;

/// Source number `source` of a run touches `face` (the queries reach it from there).
#[derive(Clone, Copy, Debug)]
pub(super) struct SourceInFace {
    pub face: u32,
    pub source: u32,
}

/// A window is rejected when an end vertex of its edge, with the path along the edge, beats
/// it by more than this (relative) everywhere on its interval.
const DOMINANCE_REL: f64 = 1e-12;

/// What a queue entry asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Task {
    /// Propagate a window across the face in front of it.
    Window(u32),
    /// Expand a saddle or boundary vertex as a pseudo-source.
    Vertex(u32),
}

/// A part of an edge during an insertion: `owner` is a window id or [`NEW`].
#[derive(Clone, Copy, Debug)]
struct Segment {
    owner: u32,
    lo: f64,
    hi: f64,
}

/// The propagation state, kept between runs so its buffers are reused.
#[derive(Default)]
pub(super) struct Run {
    /// Every window created in this run (trimmed ones stay, marked dead).
    pub windows: Vec<Window>,
    /// Per edge: ids of its live windows, sorted and disjoint.
    pub edge_windows: Vec<Vec<u32>>,
    /// Per vertex: the best distance found.
    pub distance: Vec<f64>,
    /// The sources of this run, as given.
    pub sources: Vec<SurfacePoint>,
    /// The faces each source touches, sorted by face.
    pub source_faces: Vec<SourceInFace>,
    /// Per vertex: the distance it was last queued with as a pseudo-source.
    expanded_at: Vec<f64>,
    touched_edges: Vec<u32>,
    touched_vertices: Vec<u32>,
    queue: RadixQueue<Task>,
    segments: Vec<Segment>,
    claimed: Vec<u32>,
    replacement: Vec<u32>,
}

impl Run {
    /// An empty state sized for the surface.
    pub fn new(s: &Surface) -> Run {
        let vertices = s.mesh.vertex_count();
        Run {
            edge_windows: vec![Vec::new(); s.conn.edge_count()],
            distance: vec![f64::INFINITY; vertices],
            expanded_at: vec![f64::INFINITY; vertices],
            ..Run::default()
        }
    }

    /// Number of vertices that got a distance.
    pub fn touched_vertex_count(&self) -> usize {
        self.touched_vertices.len()
    }

    /// Propagates from `sources` until the queue is empty or every target is final. Returns
    /// the distance up to which everything is final (infinite after a complete run).
    pub fn solve(
        &mut self,
        s: &Surface,
        sources: &[SurfacePoint],
        targets: &[SurfacePoint],
    ) -> f64 {
        self.reset();
        self.place_sources(s, sources);
        let mut pops = 0usize;
        while let Some((key, task)) = self.queue.pop() {
            if !targets.is_empty()
                && pops.is_multiple_of(TARGET_CHECK_INTERVAL)
                && self.targets_final(s, targets, key)
            {
                self.queue.push(key, task);
                return key;
            }
            pops += 1;
            match task {
                Task::Window(id) => self.pop_window(s, id),
                Task::Vertex(v) => self.pop_vertex(s, v, key),
            }
        }
        f64::INFINITY
    }

    /// True when no window still queued can improve the distance at any target.
    fn targets_final(&self, s: &Surface, targets: &[SurfacePoint], frontier: f64) -> bool {
        targets
            .iter()
            .all(|&t| self.distance_at(s, t).is_some_and(|d| d <= frontier))
    }

    /// Clears what the previous run left, touching only what it touched.
    fn reset(&mut self) {
        for &e in &self.touched_edges {
            self.edge_windows[e as usize].clear();
        }
        for &v in &self.touched_vertices {
            self.distance[v as usize] = f64::INFINITY;
            self.expanded_at[v as usize] = f64::INFINITY;
        }
        self.touched_edges.clear();
        self.touched_vertices.clear();
        self.windows.clear();
        self.queue.clear();
        self.sources.clear();
        self.source_faces.clear();
    }

    /// Records the sources and emits their first windows.
    fn place_sources(&mut self, s: &Surface, sources: &[SurfacePoint]) {
        self.sources.extend_from_slice(sources);
        for (i, &p) in sources.iter().enumerate() {
            let p = p.simplified(s.mesh, SOURCE_SNAP);
            if let SurfacePoint::Vertex(v) = p {
                // Its windows are emitted right here; no need to expand it again later.
                self.expanded_at[v as usize] = 0.0;
                self.relax_vertex(s, v, 0.0);
            }
            for (face, bary) in faces_touching(s, p) {
                self.source_faces.push(SourceInFace {
                    face,
                    source: i as u32,
                });
                self.emit_from_point(s, face, bary, 0.0);
            }
        }
        self.source_faces.sort_by_key(|f| f.face);
    }

    /// Emits windows from a point of `face` at distance `sigma` onto the sides of the face
    /// that do not contain it, all covering their whole side.
    fn emit_from_point(&mut self, s: &Surface, face: u32, bary: [f64; 3], sigma: f64) {
        for k in 0..3 {
            if bary[k] <= 0.0 {
                continue;
            }
            let h = opposite_halfedge(face, k);
            let len = s.edge_len[s.edge(h) as usize];
            let src = s.point_in_frame(face, k, bary);
            let w = s.outward_window(h, src, 0.0, len, sigma);
            self.insert(s, w);
        }
    }

    /// Propagates a window popped from the queue, unless it died or became useless. A window
    /// trimmed since it was queued keeps its old key, a lower bound, which is all the order
    /// and the early stop need.
    fn pop_window(&mut self, s: &Surface, id: u32) {
        let w = self.windows[id as usize];
        if w.state != State::Queued {
            return;
        }
        self.windows[id as usize].state = State::Done;
        if !self.dominated_by_ends(s, &w) {
            self.propagate(s, &w);
        }
    }

    /// Expands a saddle or boundary vertex, unless a better distance has been queued since.
    fn pop_vertex(&mut self, s: &Surface, v: u32, key: f64) {
        if key != self.expanded_at[v as usize] {
            return;
        }
        let sigma = self.distance[v as usize];
        for &h in s.conn.outgoing(v) {
            let (face, corner) = (h / 3, (h % 3) as usize);
            let mut bary = [0.0; 3];
            bary[corner] = 1.0;
            self.emit_from_point(s, face, bary, sigma);
        }
    }

    /// Sends window `w` across the face in front of it onto the face's two other sides.
    fn propagate(&mut self, s: &Surface, w: &Window) {
        let Some(h) = s.entry(w) else {
            return;
        };
        let (src, lo, hi) = s.in_frame_of(h, w);
        if src[1] >= 0.0 {
            return; // a source on the edge line sends no light into the face
        }
        let len = s.edge_len[w.edge as usize];
        let c = s.apex[h as usize];
        // Where the line from the source through the apex meets this edge.
        let xc = src[0] + (c[0] - src[0]) * (-src[1]) / (c[1] - src[1]);
        let reach = REACH_REL * len;
        if (xc < lo && xc >= lo - reach) || (xc > hi && xc <= hi + reach) {
            // The beam just misses the apex: offer the path through its nearest point.
            let x = xc.clamp(lo, hi);
            let d = w.sigma + dist(src, [x, 0.0]) + dist([x, 0.0], c);
            self.relax_vertex(s, s.conn.origin(s.conn.prev(h)), d);
        }
        let beam = Beam {
            src,
            lo,
            hi,
            sigma: w.sigma,
        };
        // Side from the apex to the origin of h, then side from the target of h to the apex.
        self.spawn(s, s.conn.prev(h), [c, [0.0, 0.0]], [xc, 0.0], &beam);
        self.spawn(s, s.conn.next(h), [[len, 0.0], c], [len, xc], &beam);
    }

    /// Creates the child window of `beam` on side `g` of the face, which runs from
    /// `ends[0]` to `ends[1]` (in the frame of the entry half-edge); `proj` are the points of
    /// the entry edge that the source sees the two ends through.
    fn spawn(&mut self, s: &Surface, g: u32, ends: [P2; 2], proj: [f64; 2], beam: &Beam) {
        let (x_hi, x_lo) = (beam.hi.min(proj[0]), beam.lo.max(proj[1]));
        if x_hi <= x_lo {
            return;
        }
        let len = s.edge_len[s.edge(g) as usize];
        let frame = SideFrame::new(ends, len);
        let src = frame.local(beam.src);
        let s_lo = if beam.hi >= proj[0] {
            0.0
        } else {
            frame.hit(src, beam.hi).max(0.0)
        };
        let s_hi = if beam.lo <= proj[1] {
            len
        } else {
            frame.hit(src, beam.lo).min(len)
        };
        if s_hi - s_lo < MIN_WINDOW_REL * len {
            return;
        }
        let child = s.outward_window(g, src, s_lo, s_hi, beam.sigma);
        self.insert(s, child);
    }

    /// True when a path to an end vertex of `w`'s edge and on along the edge beats `w` at every
    /// point of its interval: then nothing beyond the window needs it. The distance of
    /// `w` minus that of the path via the first vertex decreases along the edge, the one via
    /// the second vertex increases, so checking the far end of the interval suffices.
    fn dominated_by_ends(&self, s: &Surface, w: &Window) -> bool {
        let len = s.edge_len[w.edge as usize];
        let [a, b] = s.conn.edge_vertices(w.edge);
        let via_a = self.distance[a as usize] + w.hi;
        let via_b = self.distance[b as usize] + (len - w.lo);
        w.distance(w.hi) > via_a * (1.0 + DOMINANCE_REL)
            || w.distance(w.lo) > via_b * (1.0 + DOMINANCE_REL)
    }

    /// Inserts `new` into its edge, keeping at every point the window with the smallest
    /// distance. Surviving pieces of `new` are queued and update the vertices they reach.
    fn insert(&mut self, s: &Surface, new: Window) {
        let e = new.edge as usize;
        let min_len = MIN_WINDOW_REL * s.edge_len[e];
        if new.hi - new.lo < min_len || self.dominated_by_ends(s, &new) {
            return;
        }
        let mut list = std::mem::take(&mut self.edge_windows[e]);
        if list.is_empty() {
            self.touched_edges.push(new.edge);
        }
        // The windows overlapping `new` (the list is sorted and disjoint).
        let start = list.partition_point(|&id| self.windows[id as usize].hi <= new.lo);
        let end =
            start + list[start..].partition_point(|&id| self.windows[id as usize].lo < new.hi);
        self.split_edge(&list[start..end], &new);
        self.merge_segments(min_len);
        if self.segments.iter().any(|seg| seg.owner == NEW) {
            self.rebuild_range(s, &list[start..end], &new);
            list.splice(start..end, self.replacement.drain(..));
        }
        self.edge_windows[e] = list;
    }

    /// Fills `segments` with the partition between `new` and the windows of `list` (those of
    /// its edge that overlap it), in order.
    fn split_edge(&mut self, list: &[u32], new: &Window) {
        self.segments.clear();
        let mut cursor = new.lo;
        for &id in list {
            let w = self.windows[id as usize];
            if w.lo > cursor {
                self.segments.push(Segment {
                    owner: NEW,
                    lo: cursor,
                    hi: w.lo,
                });
            }
            if w.lo < new.lo {
                self.segments.push(Segment {
                    owner: id,
                    lo: w.lo,
                    hi: new.lo,
                });
            }
            let (lo, hi) = (w.lo.max(new.lo), w.hi.min(new.hi));
            let (pieces, n) = split_overlap(new, &w, lo, hi);
            self.segments.extend(pieces[..n].iter().map(|p| Segment {
                owner: if p.new_wins { NEW } else { id },
                lo: p.lo,
                hi: p.hi,
            }));
            if w.hi > new.hi {
                self.segments.push(Segment {
                    owner: id,
                    lo: new.hi,
                    hi: w.hi,
                });
            }
            cursor = hi;
        }
        if cursor < new.hi {
            self.segments.push(Segment {
                owner: NEW,
                lo: cursor,
                hi: new.hi,
            });
        }
    }

    /// Drops segments shorter than `min_len` and joins neighbours with the same owner
    /// across the gaps that leaves.
    fn merge_segments(&mut self, min_len: f64) {
        let mut kept = 0;
        for i in 0..self.segments.len() {
            let seg = self.segments[i];
            if seg.hi - seg.lo < min_len {
                continue;
            }
            if kept > 0 {
                let last = &mut self.segments[kept - 1];
                if last.owner == seg.owner && seg.lo - last.hi <= min_len {
                    last.hi = seg.hi;
                    continue;
                }
            }
            self.segments[kept] = seg;
            kept += 1;
        }
        self.segments.truncate(kept);
    }

    /// Fills `replacement` with the windows replacing `list` (the overlapped part of an
    /// edge) according to `segments`: old windows are trimmed (or split, or killed), pieces of
    /// `new` become windows of their own.
    fn rebuild_range(&mut self, s: &Surface, list: &[u32], new: &Window) {
        self.replacement.clear();
        self.claimed.clear();
        for i in 0..self.segments.len() {
            let seg = self.segments[i];
            let id = if seg.owner == NEW {
                let id = self.add_window(
                    s,
                    Window {
                        lo: seg.lo,
                        hi: seg.hi,
                        ..*new
                    },
                );
                self.relax_ends(s, id);
                id
            } else if self.claimed.contains(&seg.owner) {
                let old = self.windows[seg.owner as usize];
                self.add_window(
                    s,
                    Window {
                        lo: seg.lo,
                        hi: seg.hi,
                        ..old
                    },
                )
            } else {
                self.claimed.push(seg.owner);
                let w = &mut self.windows[seg.owner as usize];
                (w.lo, w.hi) = (seg.lo, seg.hi);
                seg.owner
            };
            self.replacement.push(id);
        }
        for &id in list {
            if !self.claimed.contains(&id) {
                self.windows[id as usize].state = State::Dead;
            }
        }
    }

    /// Stores a window, queueing it when it has a face to propagate into.
    fn add_window(&mut self, s: &Surface, mut w: Window) -> u32 {
        let id = self.windows.len() as u32;
        if w.state == State::Queued {
            if s.entry(&w).is_some() {
                self.push(w.min_distance(), Task::Window(id));
            } else {
                w.state = State::Done;
            }
        }
        self.windows.push(w);
        id
    }

    /// Updates the distances of the edge's end vertices that window `id` reaches (or nearly
    /// reaches: then by the path through its end and along the edge).
    fn relax_ends(&mut self, s: &Surface, id: u32) {
        let w = self.windows[id as usize];
        let len = s.edge_len[w.edge as usize];
        let reach = REACH_REL * len;
        let [a, b] = s.conn.edge_vertices(w.edge);
        if w.lo <= reach {
            self.relax_vertex(s, a, w.distance(w.lo) + w.lo);
        }
        if w.hi >= len - reach {
            self.relax_vertex(s, b, w.distance(w.hi) + (len - w.hi));
        }
    }

    /// Lowers the distance of `v` to `d` if smaller, queueing `v` as a pseudo-source when
    /// geodesics can bend there.
    fn relax_vertex(&mut self, s: &Surface, v: u32, d: f64) {
        let vi = v as usize;
        if d >= self.distance[vi] {
            return;
        }
        if self.distance[vi] == f64::INFINITY {
            self.touched_vertices.push(v);
        }
        self.distance[vi] = d;
        if s.bends[vi] && d < self.expanded_at[vi] * (1.0 - VERTEX_GAIN_REL) {
            self.expanded_at[vi] = d;
            self.push(d, Task::Vertex(v));
        }
    }

    fn push(&mut self, key: f64, task: Task) {
        self.queue.push(key, task);
    }
}

/// The light a window sends into a face, in the frame of its entry half-edge.
struct Beam {
    src: P2,
    lo: f64,
    hi: f64,
    sigma: f64,
}

/// The frame of a side of a face, given by its ends in another frame of the same face.
struct SideFrame {
    origin: P2,
    u: P2,
}

impl SideFrame {
    fn new([start, end]: [P2; 2], len: f64) -> SideFrame {
        SideFrame {
            origin: start,
            u: [(end[0] - start[0]) / len, (end[1] - start[1]) / len],
        }
    }

    /// `p` in this side's frame: x along the side, y towards the face.
    fn local(&self, p: P2) -> P2 {
        let (dx, dy) = (p[0] - self.origin[0], p[1] - self.origin[1]);
        [
            dx * self.u[0] + dy * self.u[1],
            dy * self.u[0] - dx * self.u[1],
        ]
    }

    /// Where the ray from `src` (local) through the point `(x, 0)` of the entry edge meets
    /// this side, as a distance from its start.
    fn hit(&self, src: P2, x: f64) -> f64 {
        let p = self.local([x, 0.0]);
        let drop = src[1] - p[1];
        if drop <= 0.0 {
            return p[0];
        }
        src[0] + (p[0] - src[0]) * src[1] / drop
    }
}

fn dist(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The faces a source point touches, each with the point's barycentric coordinates there.
fn faces_touching(s: &Surface, p: SurfacePoint) -> Vec<(u32, [f64; 3])> {
    match p {
        SurfacePoint::Vertex(v) => s
            .conn
            .outgoing(v)
            .iter()
            .map(|&h| {
                let mut bary = [0.0; 3];
                bary[(h % 3) as usize] = 1.0;
                (h / 3, bary)
            })
            .collect(),
        SurfacePoint::Edge { edge, t } => {
            let first = s.first(edge);
            let sides = [Some((first, t)), s.conn.twin(first).map(|h| (h, 1.0 - t))];
            sides
                .into_iter()
                .flatten()
                .map(|(h, t)| {
                    let mut bary = [0.0; 3];
                    bary[(h % 3) as usize] = 1.0 - t;
                    bary[((h + 1) % 3) as usize] = t;
                    (h / 3, bary)
                })
                .collect()
        }
        SurfacePoint::Face { face, bary } => {
            let usable = s.conn.edge(3 * face).is_some();
            usable.then_some((face, bary)).into_iter().collect()
        }
    }
}
