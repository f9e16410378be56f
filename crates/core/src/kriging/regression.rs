//! DACE's regression (trend) models: polynomials of order 0, 1 and 2 in the normalised
//! inputs, or no trend at all.

use serde::{Deserialize, Serialize};

/// The trend `f(x)ᵀβ` of a kriging model (DACE, section 2.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Regression {
    /// No trend: simple kriging with mean zero (of the normalised data).
    None,
    /// `f = [1]`: ordinary kriging.
    Poly0,
    /// `f = [1, x_1, …, x_n]`.
    Poly1,
    /// `f = [1, x_1, …, x_n, x_1x_1, x_1x_2, …, x_1x_n, x_2x_2, …, x_nx_n]`.
    Poly2,
}

impl Regression {
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Regression::None => "none",
            Regression::Poly0 => "poly0",
            Regression::Poly1 => "poly1",
            Regression::Poly2 => "poly2",
        }
    }

    /// The number of basis functions (regression coefficients) for `dims` inputs.
    pub fn basis_len(self, dims: usize) -> usize {
        match self {
            Regression::None => 0,
            Regression::Poly0 => 1,
            Regression::Poly1 => 1 + dims,
            Regression::Poly2 => 1 + dims + dims * (dims + 1) / 2,
        }
    }

    /// Appends the basis functions at `x` to `out`.
    pub(crate) fn basis(self, x: &[f64], out: &mut Vec<f64>) {
        if self == Regression::None {
            return;
        }
        out.push(1.0);
        if self == Regression::Poly0 {
            return;
        }
        out.extend_from_slice(x);
        if self == Regression::Poly2 {
            for i in 0..x.len() {
                for j in i..x.len() {
                    out.push(x[i] * x[j]);
                }
            }
        }
    }

    /// The Jacobian of the basis at `x`: `out[k * dims + j] = ∂f_k/∂x_j`; `out` has
    /// `basis_len(dims) * dims` entries.
    pub(crate) fn jacobian(self, x: &[f64], out: &mut [f64]) {
        let n = x.len();
        out.fill(0.0);
        if matches!(self, Regression::None | Regression::Poly0) {
            return;
        }
        for j in 0..n {
            out[(1 + j) * n + j] = 1.0;
        }
        if self == Regression::Poly2 {
            let mut k = 1 + n;
            for i in 0..n {
                for j in i..n {
                    out[k * n + i] += x[j];
                    out[k * n + j] += x[i];
                    k += 1;
                }
            }
        }
    }
}

impl std::str::FromStr for Regression {
    type Err = crate::Error;

    /// `none`, `poly0`/`0`, `poly1`/`1`, `poly2`/`2`.
    fn from_str(s: &str) -> crate::Result<Self> {
        match s {
            "none" => Ok(Regression::None),
            "0" | "poly0" => Ok(Regression::Poly0),
            "1" | "poly1" => Ok(Regression::Poly1),
            "2" | "poly2" => Ok(Regression::Poly2),
            _ => Err(crate::Error::InvalidInput(format!(
                "unknown regression model '{s}' (expected none, 0, 1 or 2)"
            ))),
        }
    }
}
