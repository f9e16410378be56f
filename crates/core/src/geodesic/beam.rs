//! Light through a face in the unfolding: the straight lines from one (unfolded) source
//! through an interval of an edge, and where they fall on the face's other two sides. The
//! geometry that window propagation ([`super::exact`]) and the unfolded admissible directions
//! ([`super::directions`]) share.
//!
//! The frame of a half-edge puts its origin at `(0, 0)`, its target at `(len, 0)` and its
//! face on the side `y > 0`.

use crate::mesh::{Connectivity, TriMesh};

/// Light (windows, pieces of windows) narrower than this fraction of its edge is dropped:
/// it carries no distance information beyond rounding, and would only multiply.
pub(crate) const MIN_WINDOW_REL: f64 = 1e-10;

/// A 2-D point or vector in the frame of an edge or half-edge.
pub(crate) type P2 = [f64; 2];

/// The third corner of the face of `h` in the frame of `h` (`y ≥ 0`).
pub(crate) fn apex_in_frame(mesh: &TriMesh, conn: &Connectivity, h: u32) -> P2 {
    let a = mesh.position(conn.origin(h));
    let b = mesh.position(conn.target(h));
    let c = mesh.position(conn.origin(conn.prev(h)));
    let (ab, ac) = (b - a, c - a);
    let len = ab.norm();
    if len == 0.0 {
        return [0.0, 0.0];
    }
    [ac.dot(ab) / len, ab.cross(ac).norm() / len]
}

/// The light a window sends into a face, in the frame of its entry half-edge: from `src`
/// (below the edge line) at distance `sigma` through the interval `[lo, hi]` of the edge.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Beam {
    pub src: P2,
    pub lo: f64,
    pub hi: f64,
    pub sigma: f64,
}

/// The part of a beam that falls on one side of the face, in that side's frame (x along the
/// side from its start, y towards the face, where the source lies).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SideLight {
    pub src: P2,
    pub lo: f64,
    pub hi: f64,
}

impl Beam {
    /// Where the line from the source through the face's apex `c` meets the entry edge.
    pub fn through(&self, c: P2) -> f64 {
        sight_crossing(self.src, c)
    }

    /// When the beam just misses the apex `c` (its line `xc` through the source passes
    /// within `reach` outside the interval), the length of the path through the nearest
    /// point of the interval: such a vertex would otherwise fall between two beams whose
    /// sources differ by rounding.
    pub fn grazing_apex(&self, c: P2, xc: f64, reach: f64) -> Option<f64> {
        let (lo, hi) = (self.lo, self.hi);
        if (xc < lo && xc >= lo - reach) || (xc > hi && xc <= hi + reach) {
            let x = xc.clamp(lo, hi);
            Some(self.sigma + dist(self.src, [x, 0.0]) + dist([x, 0.0], c))
        } else {
            None
        }
    }

    /// The light on the face's two other sides, for an entry edge of length `len`, apex `c`
    /// and the apex's sight line crossing the entry edge at `xc` (see [`Beam::through`]):
    /// first the side from the apex to the entry's origin, then the side from the entry's
    /// target to the apex, of lengths `side_lens`.
    pub fn sides(&self, len: f64, c: P2, xc: f64, side_lens: [f64; 2]) -> [Option<SideLight>; 2] {
        [
            self.onto_side([c, [0.0, 0.0]], [xc, 0.0], side_lens[0]),
            self.onto_side([[len, 0.0], c], [len, xc], side_lens[1]),
        ]
    }

    /// The light on the side of the face from `ends[0]` to `ends[1]` (of length `len`, in
    /// the entry frame); `proj` are the points of the entry edge through which the source
    /// sees the two ends. `None` when the beam misses the side or leaves only a sliver.
    pub fn onto_side(&self, ends: [P2; 2], proj: [f64; 2], len: f64) -> Option<SideLight> {
        let (x_hi, x_lo) = (self.hi.min(proj[0]), self.lo.max(proj[1]));
        if x_hi <= x_lo {
            return None;
        }
        let frame = SideFrame::new(ends, len);
        let src = frame.local(self.src);
        let lo = if self.hi >= proj[0] {
            0.0
        } else {
            frame.hit(src, self.hi).max(0.0)
        };
        let hi = if self.lo <= proj[1] {
            len
        } else {
            frame.hit(src, self.lo).min(len)
        };
        (hi - lo >= MIN_WINDOW_REL * len).then_some(SideLight { src, lo, hi })
    }
}

/// Where the line from `src` (below the edge line) to `q` (on or above it) crosses `y = 0`.
pub(crate) fn sight_crossing(src: P2, q: P2) -> f64 {
    src[0] + (q[0] - src[0]) * (-src[1]) / (q[1] - src[1])
}

pub(crate) fn dist(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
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
