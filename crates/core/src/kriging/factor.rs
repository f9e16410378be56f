//! The generalized least-squares fit at a fixed θ (DACE, section 3): Cholesky factor of R,
//! QR of the transformed regressors, β, σ², ψ, and the gradient of ln ψ with respect to the
//! correlation parameters and the nugget.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, MatMut, MatRef, Par, Side};
use rayon::prelude::*;

use super::design::Design;
use super::kernel;
use super::Correlation;

/// Why a fit at a given θ has no solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Failure {
    /// R (+ nugget) is not positive definite to working precision.
    Singular,
    /// The transformed regressors are rank deficient (reciprocal condition estimate).
    Trend(f64),
}

/// The factors of a fit at one θ, all in normalised units.
#[derive(Clone, Debug)]
pub(crate) struct Factors {
    /// Lower Cholesky factor C of R (+ nugget), column-major `m × m`.
    c: Vec<f64>,
    m: usize,
    /// The `p × p` upper triangular G of C⁻¹F = QG.
    pub g: Mat<f64>,
    /// R⁻¹F (`m × p`), for the kriging variance.
    pub rinv_f: Mat<f64>,
    pub beta: Vec<f64>,
    /// γ = R⁻¹(Y − Fβ).
    pub gamma: Vec<f64>,
    pub sigma2: f64,
    /// ln det R.
    pub log_det: f64,
}

impl Factors {
    /// The Cholesky factor C.
    pub fn c(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.c, self.m, self.m)
    }

    /// DACE's objective ψ = σ² det(R)^(1/m).
    pub fn psi(&self) -> f64 {
        self.sigma2 * (self.log_det / self.m as f64).exp()
    }

    /// ln ψ.
    pub fn log_psi(&self) -> f64 {
        self.sigma2.ln() + self.log_det / self.m as f64
    }

    /// A cheap estimate of the 2-norm condition number of R: (max C_ii / min C_ii)².
    pub fn condition_estimate(&self) -> f64 {
        let d = self
            .c()
            .diagonal()
            .column_vector()
            .iter()
            .copied()
            .collect::<Vec<f64>>();
        let (lo, hi) = d.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        (hi / lo).powi(2)
    }
}

/// The correlation matrix R + nugget·I (lower triangle), column-major.
pub(crate) fn correlation_matrix(
    design: &Design,
    correlation: Correlation,
    theta: &[f64],
    nugget: f64,
) -> Vec<f64> {
    let m = design.len();
    let mut r = vec![0.0; m * m];
    let column = |(j, col): (usize, &mut [f64])| {
        col[j] = 1.0 + nugget;
        let below = design.columns().skip(j + 1);
        kernel::correlations(correlation, theta, design.site(j), below, &mut col[j + 1..]);
    };
    if m >= PARALLEL_SITES {
        r.par_chunks_mut(m).enumerate().for_each(column);
    } else {
        r.chunks_mut(m).enumerate().for_each(column);
    }
    r
}

/// From this many sites on, matrices are built and factored in parallel.
pub(crate) const PARALLEL_SITES: usize = 600;

/// The parallelism for dense linear algebra on `m` sites: sequential for small problems,
/// where threads cost more than they save.
pub(crate) fn parallelism(m: usize) -> Par {
    if m >= PARALLEL_SITES {
        Par::rayon(0)
    } else {
        Par::Seq
    }
}

/// The 2-norm condition number of R + nugget·I from its eigenvalues (∞ when not positive
/// definite); costs an eigen-decomposition, so it is only used to explain a failure.
pub(crate) fn condition_number(
    design: &Design,
    correlation: Correlation,
    theta: &[f64],
    nugget: f64,
) -> f64 {
    let m = design.len();
    let r = correlation_matrix(design, correlation, theta, nugget);
    let r = MatRef::from_column_major_slice(&r, m, m);
    match r.self_adjoint_eigenvalues(Side::Lower) {
        Ok(ev) => {
            let lo = ev.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = ev.iter().copied().fold(0.0, f64::max);
            if lo > 0.0 {
                hi / lo
            } else {
                f64::INFINITY
            }
        }
        Err(_) => f64::NAN,
    }
}

/// The fit at θ (expanded, see [`Correlation::expand_theta`]) with `nugget` on the diagonal.
pub(crate) fn factorise(
    design: &Design,
    correlation: Correlation,
    theta: &[f64],
    nugget: f64,
    par: Par,
) -> Result<Factors, Failure> {
    let m = design.len();
    let p = design.basis_len();
    let mut c = correlation_matrix(design, correlation, theta, nugget);
    cholesky(MatMut::from_column_major_slice_mut(&mut c, m, m), par)?;
    let cm = MatRef::from_column_major_slice(&c, m, m);
    let log_det = 2.0
        * cm.diagonal()
            .column_vector()
            .iter()
            .map(|v| v.ln())
            .sum::<f64>();
    // F̃ = C⁻¹F and Ỹ = C⁻¹Y in one triangular solve.
    let mut rhs = Mat::from_fn(m, p + 1, |i, k| {
        if k < p {
            design.f[i * p + k]
        } else {
            design.y[i]
        }
    });
    solve_lower_triangular_in_place(cm, rhs.as_mut(), par);
    let (beta, g) = if p > 0 {
        let qr = rhs.subcols(0, p).qr();
        let g = qr.thin_R().to_owned();
        let rcond = reciprocal_condition(g.as_ref());
        if rcond < 1e-10 {
            return Err(Failure::Trend(rcond));
        }
        // β = G⁻¹ Qᵀ Ỹ.
        let mut qty = qr.compute_thin_Q().transpose() * rhs.subcols(p, 1);
        solve_upper_triangular_in_place(g.as_ref(), qty.as_mut(), par);
        (qty.col(0).iter().copied().collect::<Vec<f64>>(), g)
    } else {
        (Vec::new(), Mat::zeros(0, 0))
    };
    // ρ = Ỹ − F̃β, σ² = ‖ρ‖²/m, γ = C⁻ᵀρ.
    let mut rho = Mat::from_fn(m, 1, |i, _| {
        rhs[(i, p)] - (0..p).map(|k| rhs[(i, k)] * beta[k]).sum::<f64>()
    });
    let sigma2 = rho.col(0).iter().map(|v| v * v).sum::<f64>() / m as f64;
    solve_upper_triangular_in_place(cm.transpose(), rho.as_mut(), par);
    let mut rinv_f = rhs.subcols(0, p).to_owned();
    solve_upper_triangular_in_place(cm.transpose(), rinv_f.as_mut(), par);
    Ok(Factors {
        m,
        g,
        rinv_f,
        beta,
        gamma: rho.col(0).iter().copied().collect(),
        sigma2,
        log_det,
        c,
    })
}

/// In-place lower Cholesky factorisation.
fn cholesky(a: MatMut<'_, f64>, par: Par) -> Result<(), Failure> {
    let n = a.nrows();
    let mut buffer = MemBuffer::new(llt::factor::cholesky_in_place_scratch::<f64>(
        n,
        par,
        Default::default(),
    ));
    llt::factor::cholesky_in_place(
        a,
        Default::default(),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .map(|_| ())
    .map_err(|_| Failure::Singular)
}

/// min |G_ii| / max |G_ii|: DACE's rcond test on the triangular factor, cheaply.
fn reciprocal_condition(g: MatRef<'_, f64>) -> f64 {
    let d: Vec<f64> = g
        .diagonal()
        .column_vector()
        .iter()
        .map(|v| v.abs())
        .collect();
    let hi = d.iter().copied().fold(0.0, f64::max);
    let lo = d.iter().copied().fold(f64::INFINITY, f64::min);
    if hi > 0.0 {
        lo / hi
    } else {
        0.0
    }
}

/// The gradient of ln ψ with respect to the expanded θ and to the nugget:
/// ∂ln ψ/∂t = (1/m) Σ_ij (R⁻¹ − γγᵀ/σ²)_ij ∂R_ij/∂t.
pub(crate) fn log_psi_gradient(
    design: &Design,
    correlation: Correlation,
    theta: &[f64],
    factors: &Factors,
    par: Par,
) -> (Vec<f64>, f64) {
    let m = design.len();
    let mut rinv = Mat::<f64>::zeros(m, m);
    let mut buffer = MemBuffer::new(llt::inverse::inverse_scratch::<f64>(m, par));
    llt::inverse::inverse(rinv.as_mut(), factors.c(), par, MemStack::new(&mut buffer));
    let gamma = &factors.gamma;
    let s2 = factors.sigma2;
    let nugget = (0..m)
        .map(|i| rinv[(i, i)] - gamma[i] * gamma[i] / s2)
        .sum::<f64>()
        / m as f64;
    let k = theta.len();
    // Adds column j of R below the diagonal, weighted by W = R⁻¹ − γγᵀ/σ², to the sum;
    // the buffers for the column's correlations and weights are reused.
    type Partial = (Vec<f64>, Vec<f64>, Vec<f64>);
    let column = |(mut acc, mut values, mut weights): Partial, j: usize| -> Partial {
        let below = design.columns().skip(j + 1);
        values.resize(m - j - 1, 0.0);
        kernel::correlations(correlation, theta, design.site(j), below, &mut values);
        let g = gamma[j] / s2;
        weights.clear();
        weights.extend(
            rinv.col_as_slice(j)[j + 1..]
                .iter()
                .zip(&gamma[j + 1..])
                .map(|(r, gi)| r - gi * g),
        );
        kernel::accumulate_theta_gradient(
            correlation,
            theta,
            design.site(j),
            below,
            &values,
            &weights,
            &mut acc,
        );
        (acc, values, weights)
    };
    let empty = || (vec![0.0; k], Vec::new(), Vec::new());
    let sum = if m >= PARALLEL_SITES {
        (0..m)
            .into_par_iter()
            .fold(empty, column)
            .map(|(acc, _, _)| acc)
            .reduce(
                || vec![0.0; k],
                |a, b| a.iter().zip(&b).map(|(x, y)| x + y).collect(),
            )
    } else {
        (0..m).fold(empty(), column).0
    };
    let grad = sum.iter().map(|v| 2.0 * v / m as f64).collect();
    (grad, nugget)
}
