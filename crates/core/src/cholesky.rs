//! Sparse Cholesky factors for many solves with one matrix.
//!
//! faer analyses and factors (AMD ordering, supernodal numeric factorisation, the fastest
//! factorisation available to us); the factor is then copied into plain compressed columns
//! with `u32` row indices, and solves run two simple sweeps over it.
//!
//! # Why not faer's own solve
//! A solve is bound by memory traffic over `L`. faer's supernodal solve calls dense kernels
//! per supernode, and the supernodes of a mesh Laplacian are small (a few columns), so the
//! call overhead dominates; its relaxed supernodes also store explicit zeros (about 30% of
//! the values on face scans). The column sweeps read only the non-zeros, 12 bytes each. And
//! a right-hand side with few non-zeros (the heat method's source impulse) makes the forward
//! sweep nearly free: a column whose unknown is still zero is skipped, so only the
//! elimination-tree ancestors of the non-zeros are touched. Measured in
//! `scripts/heat_vs_peers.py` (see the heat method's docs).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::Side;
use std::sync::Arc;

use crate::error::{Error, Result};

/// The symbolic analysis of a sparsity pattern (fill-reducing ordering and the structure of
/// `L`), shared by every matrix with that pattern.
#[derive(Clone, Debug)]
pub struct CholeskyAnalysis {
    symbolic: Arc<SymbolicCholesky<usize>>,
}

impl CholeskyAnalysis {
    /// Analyses the lower triangle of a symmetric pattern.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when faer rejects the pattern (not square, out of memory).
    pub fn new(lower: SymbolicSparseColMatRef<'_, usize>) -> Result<Self> {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic =
            factorize_symbolic_cholesky(lower, Side::Lower, SymmetricOrdering::Amd, params)
                .map_err(|e| failure("the symbolic Cholesky analysis", e))?;
        Ok(CholeskyAnalysis {
            symbolic: Arc::new(symbolic),
        })
    }

    /// Factors a symmetric positive definite matrix with the analysed pattern (only its lower
    /// triangle is read).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when the matrix is not positive definite.
    pub fn factor(&self, lower: SparseColMatRef<'_, usize, f64>) -> Result<CholeskyFactor> {
        let symbolic = &*self.symbolic;
        let mut values = vec![0.0; symbolic.len_val()];
        let par = faer::get_global_parallelism();
        let scratch = symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default());
        let mut buffer =
            MemBuffer::try_new(scratch).map_err(|e| failure("allocating the factorisation", e))?;
        symbolic
            .factorize_numeric_llt::<f64>(
                &mut values,
                lower,
                Side::Lower,
                LltRegularization::default(),
                par,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|e| failure("the Cholesky factorisation", e))?;
        CholeskyFactor::from_supernodal(symbolic, &values).ok_or_else(|| {
            Error::InvalidInput("Cholesky factorisation: the matrix has no entries".into())
        })
    }
}

/// `A = Pᵀ L Lᵀ P`: the lower-triangular factor `L` by columns and the fill-reducing
/// permutation `P`, ready for repeated solves ([`Self::solve_in_place`]).
#[derive(Clone, Debug)]
pub struct CholeskyFactor {
    /// `order[i]`: the row of `A` that is row `i` of `L`.
    order: Vec<u32>,
    /// Start of each column's strictly-lower entries in `rows`/`values` (`n + 1` entries).
    column_start: Vec<usize>,
    rows: Vec<u32>,
    values: Vec<f64>,
    /// `1 / L[j, j]`.
    inverse_diagonal: Vec<f64>,
}

impl CholeskyFactor {
    /// Copies the non-zeros of faer's supernodal factor into compressed columns; `None` when
    /// faer made a simplicial factor despite the forced threshold (a matrix without entries).
    fn from_supernodal(symbolic: &SymbolicCholesky<usize>, values: &[f64]) -> Option<Self> {
        let n = symbolic.nrows();
        let order = match symbolic.perm() {
            Some(perm) => perm.arrays().0.iter().map(|&i| i as u32).collect(),
            None => (0..n as u32).collect(),
        };
        let SymbolicCholeskyRaw::Supernodal(supernodal) = symbolic.raw() else {
            return None;
        };
        let stored_below = values.len().saturating_sub(n);
        let mut factor = CholeskyFactor {
            order,
            column_start: Vec::with_capacity(n + 1),
            rows: Vec::with_capacity(stored_below),
            values: Vec::with_capacity(stored_below),
            inverse_diagonal: Vec::with_capacity(n),
        };
        let value_start = supernodal.col_ptr_for_val();
        for s in 0..supernodal.n_supernodes() {
            let first = supernodal.supernode_begin()[s];
            let width = supernodal.supernode_end()[s] - first;
            let pattern = supernodal.supernode(s).pattern();
            let height = width + pattern.len();
            let block = &values[value_start[s]..value_start[s + 1]];
            for c in 0..width {
                let column = &block[c * height..(c + 1) * height];
                factor.column_start.push(factor.rows.len());
                factor.inverse_diagonal.push(1.0 / column[c]);
                let below = (first + c + 1..first + width).chain(pattern.iter().copied());
                for (row, &value) in below.zip(&column[c + 1..]) {
                    if value != 0.0 {
                        factor.rows.push(row as u32);
                        factor.values.push(value);
                    }
                }
            }
        }
        factor.column_start.push(factor.rows.len());
        Some(factor)
    }

    /// Number of rows (and columns) of `A`.
    pub fn dimension(&self) -> usize {
        self.order.len()
    }

    /// Number of stored non-zeros of `L`, diagonal included.
    pub fn nonzeros(&self) -> usize {
        self.rows.len() + self.dimension()
    }

    /// Solves `A x = b`, overwriting `b` with `x`; `work` is resized to the dimension and
    /// used as scratch (pass the same vector to repeated solves to avoid allocating).
    ///
    /// The fewer non-zeros `b` has, the cheaper the forward sweep (see the module docs).
    ///
    /// # Panics
    /// If `b.len()` is not [`Self::dimension`].
    pub fn solve_in_place(&self, b: &mut [f64], work: &mut Vec<f64>) {
        assert_eq!(b.len(), self.dimension(), "right-hand side length");
        work.clear();
        work.extend(self.order.iter().map(|&i| b[i as usize]));
        self.forward(work);
        self.backward(work);
        for (&i, &x) in self.order.iter().zip(work.iter()) {
            b[i as usize] = x;
        }
    }

    /// `y ← L⁻¹ y`, skipping columns whose unknown is zero.
    fn forward(&self, y: &mut [f64]) {
        for j in 0..y.len() {
            if y[j] == 0.0 {
                continue;
            }
            let yj = y[j] * self.inverse_diagonal[j];
            y[j] = yj;
            let range = self.column_start[j]..self.column_start[j + 1];
            for (&row, &value) in self.rows[range.clone()].iter().zip(&self.values[range]) {
                y[row as usize] -= value * yj;
            }
        }
    }

    /// `y ← L⁻ᵀ y`.
    fn backward(&self, y: &mut [f64]) {
        for j in (0..y.len()).rev() {
            let range = self.column_start[j]..self.column_start[j + 1];
            let dot: f64 = self.rows[range.clone()]
                .iter()
                .zip(&self.values[range])
                .map(|(&row, &value)| value * y[row as usize])
                .sum();
            y[j] = (y[j] - dot) * self.inverse_diagonal[j];
        }
    }
}

fn failure(step: &str, e: impl std::fmt::Debug) -> Error {
    Error::InvalidInput(format!("{step} failed: {e:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// The cotangent Laplacian of an icosphere plus its mass: symmetric positive definite.
    fn mesh_matrix() -> SparseColMat<usize, f64> {
        let mesh = crate::shapes::icosphere(1.0, 3);
        let laplacian = crate::laplacian::cotan_laplacian(&mesh);
        let mass = crate::laplacian::lumped_mass(&mesh);
        let n = mesh.vertex_count();
        let mut lower = Vec::new();
        for j in 0..n {
            let column = laplacian.as_ref();
            for (i, &v) in column.row_idx_of_col(j).zip(column.val_of_col(j)) {
                if i >= j {
                    lower.push(Triplet::new(
                        i,
                        j,
                        0.01 * v + if i == j { mass[i] } else { 0.0 },
                    ));
                }
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &lower).unwrap()
    }

    /// `A x` from the lower triangle of a symmetric `A`.
    fn multiply(lower: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; x.len()];
        let a = lower.as_ref();
        for j in 0..x.len() {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                y[i] += v * x[j];
                if i != j {
                    y[j] += v * x[i];
                }
            }
        }
        y
    }

    #[test]
    fn solves_dense_and_sparse_right_hand_sides() {
        let a = mesh_matrix();
        let analysis = CholeskyAnalysis::new(a.symbolic()).unwrap();
        let factor = analysis.factor(a.as_ref()).unwrap();
        let n = factor.dimension();
        assert!(factor.nonzeros() > 3 * n, "fill-in expected");
        let mut work = Vec::new();
        let dense: Vec<f64> = (0..n)
            .map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0)
            .collect();
        let mut impulse = vec![0.0; n];
        impulse[n / 3] = 1.0;
        for x in [dense, impulse] {
            let mut b = multiply(&a, &x);
            factor.solve_in_place(&mut b, &mut work);
            let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let error = b
                .iter()
                .zip(&x)
                .fold(0.0f64, |m, (s, t)| m.max((s - t).abs()));
            assert!(error < 1e-10 * scale, "error {error:e} (scale {scale})");
        }
    }

    #[test]
    fn an_empty_matrix_is_an_error_not_a_panic() {
        let empty = SparseColMat::<usize, f64>::try_new_from_triplets(0, 0, &[]).unwrap();
        let factor = CholeskyAnalysis::new(empty.symbolic()).and_then(|a| a.factor(empty.as_ref()));
        assert!(matches!(factor, Err(Error::InvalidInput(_))), "{factor:?}");
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_is_an_error() {
        let a = mesh_matrix();
        let negated = SparseColMat::new(
            a.symbolic().to_owned().unwrap(),
            a.val().iter().map(|v| -v).collect(),
        );
        let analysis = CholeskyAnalysis::new(a.symbolic()).unwrap();
        assert!(matches!(
            analysis.factor(negated.as_ref()),
            Err(Error::InvalidInput(_))
        ));
    }
}
