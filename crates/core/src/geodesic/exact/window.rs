//! Windows: intervals of an edge reached by straight lines from one unfolded
//! (pseudo-)source, and how two windows on the same edge split it between them.

pub(super) use crate::geodesic::beam::{MIN_WINDOW_REL, P2};

/// Two distances closer than this (relative) count as equal: the window already on an edge
/// keeps such a tie, so windows that differ only by rounding do not fragment an edge. Kept
/// near rounding level: a window that wins a tie it should have lost sends its light from
/// a slightly different source, which leaves slivers of the surface uncovered behind it.
pub(super) const TIE_REL: f64 = 1e-14;

/// What a window is waiting for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum State {
    /// In the priority queue, not yet propagated.
    Queued,
    /// Propagated, or on a boundary with nothing to propagate into.
    Done,
}

/// An interval `[lo, hi]` of edge `edge` (distances from its first vertex) whose points are
/// reached by straight lines from the source `src`, unfolded into the edge's frame, at
/// distance `sigma + |src − p|`. `sigma` is the distance of the (pseudo-)source from the
/// real sources.
#[derive(Clone, Copy, Debug)]
pub(super) struct Window {
    pub lo: f64,
    pub hi: f64,
    pub src: P2,
    pub sigma: f64,
    pub edge: u32,
    /// Propagates into the face of the edge's first half-edge (the source lies across).
    pub into_first: bool,
    pub state: State,
}

impl Window {
    /// A queued window.
    pub fn new(edge: u32, src: P2, lo: f64, hi: f64, sigma: f64, into_first: bool) -> Self {
        Window {
            lo,
            hi,
            src,
            sigma,
            edge,
            into_first,
            state: State::Queued,
        }
    }

    /// The same window described in the frame of the edge's other half-edge.
    pub fn flipped(&self, len: f64) -> Window {
        Window {
            lo: len - self.hi,
            hi: len - self.lo,
            src: [len - self.src[0], -self.src[1]],
            into_first: !self.into_first,
            ..*self
        }
    }

    /// Geodesic distance at the point `x` of the edge through this window.
    pub fn distance(&self, x: f64) -> f64 {
        let dx = x - self.src[0];
        self.sigma + (dx * dx + self.src[1] * self.src[1]).sqrt()
    }

    /// The smallest distance over the interval (the priority of the window).
    pub fn min_distance(&self) -> f64 {
        self.distance(self.src[0].clamp(self.lo, self.hi))
    }

    /// True when this window is better than `other` at `x` by more than a tie.
    pub fn beats(&self, other: &Window, x: f64) -> bool {
        let theirs = other.distance(x);
        self.distance(x) < theirs - TIE_REL * theirs
    }
}

/// The pieces of `[lo, hi]` on which `new` beats `old`, as `(new_wins, from, to)` in order
/// (at most three). Pieces are split where the two distance functions may cross and each
/// piece is judged at its middle.
pub(super) fn split_overlap(new: &Window, old: &Window, lo: f64, hi: f64) -> ([Piece; 3], usize) {
    let mut cuts = [lo, hi, hi, hi];
    let mut n = 1;
    for r in crossings(new, old) {
        if r > lo && r < hi {
            cuts[n] = r;
            n += 1;
        }
    }
    cuts[n] = hi;
    if n == 3 && cuts[1] > cuts[2] {
        cuts.swap(1, 2);
    }
    let mut pieces = [Piece::default(); 3];
    for (i, piece) in pieces.iter_mut().enumerate().take(n) {
        let (a, b) = (cuts[i], cuts[i + 1]);
        *piece = Piece {
            new_wins: new.beats(old, 0.5 * (a + b)),
            lo: a,
            hi: b,
        };
    }
    (pieces, n)
}

/// A part of an overlap and which window owns it.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Piece {
    pub new_wins: bool,
    pub lo: f64,
    pub hi: f64,
}

/// Candidate points where `σa + |x − a| = σb + |x − b|` along the edge line: the real roots of
/// the quadratic left after squaring twice (spurious roots are possible and harmless, see
/// [`split_overlap`]). NaN marks a missing root.
fn crossings(a: &Window, b: &Window) -> [f64; 2] {
    // Shift x so that b's source sits at x = 0, which keeps the coefficients small.
    let origin = b.src[0];
    let ax = a.src[0] - origin;
    let (p, q) = (a.src[1] * a.src[1], b.src[1] * b.src[1]);
    let delta = b.sigma - a.sigma;
    let d2 = delta * delta;
    let big_b = ax * ax + p - q - d2;
    let qa = ax * ax - d2;
    let qb = -ax * big_b;
    let qc = 0.25 * big_b * big_b - d2 * q;
    let [r1, r2] = quadratic_roots(qa, qb, qc);
    [r1 + origin, r2 + origin]
}

/// Real roots of `a x² + b x + c`; a negative discriminant gives the vertex of the parabola
/// (a near-tangency), NaN marks a missing root.
fn quadratic_roots(a: f64, b: f64, c: f64) -> [f64; 2] {
    if a == 0.0 {
        return if b == 0.0 {
            [f64::NAN; 2]
        } else {
            [-c / b, f64::NAN]
        };
    }
    let sq = (b * b - 4.0 * a * c).max(0.0).sqrt();
    let t = -0.5 * (b + sq.copysign(b));
    if t == 0.0 {
        return [0.0, f64::NAN];
    }
    [t / a, c / t]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn window(src: P2, sigma: f64) -> Window {
        Window::new(0, src, 0.0, 10.0, sigma, true)
    }

    #[test]
    fn equal_sigmas_cross_at_the_bisector() {
        let (a, b) = (window([2.0, -1.0], 0.0), window([6.0, -1.0], 0.0));
        let (pieces, n) = split_overlap(&a, &b, 0.0, 10.0);
        assert!((pieces[0].hi - 4.0).abs() < 1e-12);
        for p in pieces[..n].iter().filter(|p| p.hi - p.lo > 1e-9) {
            assert_eq!(p.new_wins, p.hi <= 4.0 + 1e-9);
        }
    }

    #[test]
    fn crossing_solves_the_distance_equation() {
        let (a, b) = (window([1.0, -3.0], 0.5), window([7.0, 2.0], 0.0));
        let (pieces, n) = split_overlap(&a, &b, 0.0, 10.0);
        assert!(n >= 2);
        let x = pieces[0].hi;
        assert!((a.distance(x) - b.distance(x)).abs() < 1e-12);
    }

    #[test]
    fn identical_windows_tie_to_the_old_one() {
        let a = window([3.0, -2.0], 1.0);
        let (pieces, n) = split_overlap(&a, &a, 0.0, 10.0);
        assert!(pieces[..n].iter().all(|p| !p.new_wins));
    }

    #[test]
    fn flipping_twice_is_the_identity() {
        let a = Window::new(3, [1.5, -2.0], 0.5, 2.0, 0.25, true);
        let b = a.flipped(4.0).flipped(4.0);
        assert_eq!(
            (a.lo, a.hi, a.src, a.into_first),
            (b.lo, b.hi, b.src, b.into_first)
        );
        assert!((a.distance(1.0) - a.flipped(4.0).distance(3.0)).abs() < 1e-15);
    }
}
