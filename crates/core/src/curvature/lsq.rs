//! Small weighted linear least-squares fits by normal equations and Cholesky.
//!
//! The curvature kernels fit a handful of unknowns (a polynomial of degree ≤ 5 in a plane,
//! a quadric or a jet of degree ≤ 4 over a patch) to tens of points, millions of times per
//! mesh. Normal equations on a fixed-capacity stack matrix are the fastest way (measured in
//! `../shared/CRATES.md`: 1.2–1.8x faster than nalgebra, 8–15x faster than faer's QR) and
//! accurate enough when the coordinates are scaled to the neighbourhood's size, which the
//! callers do.

/// Weighted least squares `min Σ w (aᵀx − b)²` with at most `MAX` unknowns, accumulated row by
/// row without allocating.
#[derive(Clone, Debug)]
pub struct Lsq<const MAX: usize> {
    n: usize,
    rows: usize,
    ata: [[f64; MAX]; MAX],
    atb: [f64; MAX],
}

impl<const MAX: usize> Lsq<MAX> {
    /// An empty system of `n ≤ MAX` unknowns.
    ///
    /// # Panics
    /// If `n > MAX` (a programming error in the caller).
    pub fn new(n: usize) -> Self {
        assert!(n <= MAX, "Lsq: {n} unknowns exceed the capacity {MAX}");
        Lsq {
            n,
            rows: 0,
            ata: [[0.0; MAX]; MAX],
            atb: [0.0; MAX],
        }
    }

    /// Clears the system and sets the number of unknowns.
    pub fn reset(&mut self, n: usize) {
        *self = Self::new(n);
    }

    /// Number of unknowns.
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Number of rows added so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Adds the row `a · x ≈ b` with weight `w` (only the first `n` entries of `a` are read).
    #[allow(clippy::needless_range_loop)] // indices as in the formulas
    pub fn add(&mut self, a: &[f64], b: f64, w: f64) {
        let n = self.n;
        for i in 0..n {
            let wa = w * a[i];
            for j in 0..=i {
                self.ata[i][j] += wa * a[j];
            }
            self.atb[i] += wa * b;
        }
        self.rows += 1;
    }

    /// The solution, or `None` when the system is rank-deficient (fewer independent rows
    /// than unknowns, to a relative pivot tolerance of 1e-12) or not finite.
    #[allow(clippy::needless_range_loop)] // indices as in the Cholesky formulas
    pub fn solve(&self) -> Option<[f64; MAX]> {
        let n = self.n;
        let mut l = [[0.0; MAX]; MAX];
        let scale = (0..n).map(|i| self.ata[i][i]).fold(0.0, f64::max);
        if !(scale > 0.0 && scale.is_finite()) {
            return None;
        }
        for i in 0..n {
            for j in 0..=i {
                let mut s = self.ata[i][j];
                for k in 0..j {
                    s -= l[i][k] * l[j][k];
                }
                if i == j {
                    if s <= 1e-12 * self.ata[i][i].max(f64::MIN_POSITIVE) || !s.is_finite() {
                        return None;
                    }
                    l[i][i] = s.sqrt();
                } else {
                    l[i][j] = s / l[j][j];
                }
            }
        }
        let mut x = [0.0; MAX];
        for i in 0..n {
            let s = (0..i).fold(self.atb[i], |s, k| s - l[i][k] * x[k]);
            x[i] = s / l[i][i];
        }
        for i in (0..n).rev() {
            let s = (i + 1..n).fold(x[i], |s, k| s - l[k][i] * x[k]);
            x[i] = s / l[i][i];
        }
        x[..n].iter().all(|v| v.is_finite()).then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_a_cubic_exactly() {
        let mut lsq = Lsq::<6>::new(4);
        for i in 0..9 {
            let x = -1.0 + 0.25 * i as f64;
            let y = 0.5 - x + 2.0 * x * x + 0.25 * x * x * x;
            lsq.add(&[1.0, x, x * x, x * x * x], y, 1.0 + x.abs());
        }
        let c = lsq.solve().unwrap();
        for (got, want) in c.iter().zip([0.5, -1.0, 2.0, 0.25]) {
            assert!((got - want).abs() < 1e-12, "{c:?}");
        }
    }

    #[test]
    fn rank_deficient_systems_give_none() {
        let mut lsq = Lsq::<6>::new(3);
        for x in [1.0, 1.0, 1.0, 1.0] {
            lsq.add(&[1.0, x, x * x], 2.0, 1.0);
        }
        assert!(lsq.solve().is_none());
        assert!(Lsq::<4>::new(2).solve().is_none());
    }
}
