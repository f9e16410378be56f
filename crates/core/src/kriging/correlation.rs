//! DACE's correlation models: products of one-dimensional factors of the distance
//! `d = w − x` (in normalised coordinates), with their derivatives with respect to `d` and to
//! the parameters θ.

use serde::{Deserialize, Serialize};

/// A correlation model `R(θ, w, x) = Π_j R_j(θ_j, w_j − x_j)` (DACE, section 2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Correlation {
    /// `exp(−θ d²)`: smooth (infinitely differentiable) responses.
    Gauss,
    /// `exp(−θ |d|)`: rough responses (an Ornstein–Uhlenbeck process).
    Exp,
    /// `exp(−θ_j |d_j|^p)` with the power `p = θ_{n+1}` in (0, 2] as the last parameter.
    Expg,
    /// `max(0, 1 − θ|d|)`: compact support, piecewise linear.
    Lin,
    /// `1 − 1.5ξ + 0.5ξ³`, `ξ = min(1, θ|d|)`: compact support.
    Spherical,
    /// `1 − 3ξ² + 2ξ³`, `ξ = min(1, θ|d|)`: compact support, C¹.
    Cubic,
    /// DACE's cubic spline in `ξ = θ|d|`: compact support, C².
    Spline,
}

/// One factor `R_j` and its derivatives.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Factor {
    /// The value.
    pub value: f64,
    /// ∂R_j/∂d_j.
    pub d_dist: f64,
    /// ∂R_j/∂θ_j.
    pub d_theta: f64,
    /// ∂R_j/∂p (the `expg` power; zero for the other models).
    pub d_power: f64,
}

impl Correlation {
    /// All models, in the order of DACE's toolbox.
    pub const ALL: [Correlation; 7] = [
        Correlation::Gauss,
        Correlation::Exp,
        Correlation::Expg,
        Correlation::Lin,
        Correlation::Spherical,
        Correlation::Cubic,
        Correlation::Spline,
    ];

    /// The name used in files and on the command line (`gauss`, `exp`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Correlation::Gauss => "gauss",
            Correlation::Exp => "exp",
            Correlation::Expg => "expg",
            Correlation::Lin => "lin",
            Correlation::Spherical => "spherical",
            Correlation::Cubic => "cubic",
            Correlation::Spline => "spline",
        }
    }

    /// True for `expg`, whose θ carries the power as one extra, last entry.
    pub fn has_power(self) -> bool {
        self == Correlation::Expg
    }

    /// The number of θ entries for `dims` inputs: `dims` (anisotropic) or 1 (isotropic),
    /// plus the power for `expg`.
    pub fn theta_len(self, dims: usize, isotropic: bool) -> usize {
        let scales = if isotropic { 1 } else { dims };
        scales + usize::from(self.has_power())
    }

    /// θ expanded to one scale per dimension (plus the power for `expg`): an isotropic θ is
    /// repeated, as DACE does for a scalar θ. `None` when the length fits neither form.
    pub fn expand_theta(self, theta: &[f64], dims: usize) -> Option<Vec<f64>> {
        let extra = usize::from(self.has_power());
        let (scales, power) = theta.split_at(theta.len().checked_sub(extra)?);
        let scales = match scales.len() {
            n if n == dims => scales.to_vec(),
            1 => vec![scales[0]; dims],
            _ => return None,
        };
        Some([scales, power.to_vec()].concat())
    }

    /// The correlation between two points `d` apart, as the product of its factors;
    /// `theta` is expanded (see [`Correlation::expand_theta`]). Batches of points go through
    /// the vectorised kernels instead.
    pub(crate) fn value(self, theta: &[f64], d: &[f64]) -> f64 {
        let power = self.power(theta, d.len());
        let mut r = 1.0;
        for (&t, &dj) in theta.iter().zip(d) {
            r *= self.factor(t, power, dj).value;
            if r == 0.0 {
                break;
            }
        }
        r
    }

    /// The correlation, its gradient in `d` (into `grad_d`, one per dimension; skipped when
    /// `grad_d` is empty) and its gradient in the expanded θ (into `grad_theta`, one per
    /// entry). Returns the correlation. Products of the other factors are formed from
    /// prefix and suffix products, so factors that are zero cause no division by zero.
    pub(crate) fn value_and_gradients(
        self,
        theta: &[f64],
        d: &[f64],
        grad_d: &mut [f64],
        grad_theta: &mut [f64],
    ) -> f64 {
        let n = d.len();
        let power = self.power(theta, n);
        // Suffix products Π_{k>j} R_k, kept in grad_theta[j] until overwritten below.
        let mut suffix = 1.0;
        for j in (0..n).rev() {
            grad_theta[j] = suffix;
            suffix *= self.factor(theta[j], power, d[j]).value;
        }
        let mut prefix = 1.0;
        let mut d_power = 0.0;
        for j in 0..n {
            let f = self.factor(theta[j], power, d[j]);
            let others = prefix * grad_theta[j];
            grad_theta[j] = others * f.d_theta;
            if let Some(g) = grad_d.get_mut(j) {
                *g = others * f.d_dist;
            }
            d_power += others * f.d_power;
            prefix *= f.value;
        }
        if let Some(g) = grad_theta.get_mut(n) {
            *g = d_power;
        }
        prefix
    }

    fn power(self, theta: &[f64], dims: usize) -> f64 {
        if self.has_power() {
            theta[dims]
        } else {
            1.0
        }
    }

    /// One factor `R_j(θ_j, d_j)` and its derivatives.
    pub(crate) fn factor(self, theta: f64, power: f64, d: f64) -> Factor {
        let a = d.abs();
        let sign = if d < 0.0 { -1.0 } else { 1.0 };
        match self {
            Correlation::Gauss => {
                let value = (-theta * d * d).exp();
                Factor {
                    value,
                    d_dist: -2.0 * theta * d * value,
                    d_theta: -d * d * value,
                    d_power: 0.0,
                }
            }
            Correlation::Exp => {
                let value = (-theta * a).exp();
                Factor {
                    value,
                    d_dist: -theta * sign * value,
                    d_theta: -a * value,
                    d_power: 0.0,
                }
            }
            Correlation::Expg => {
                if a == 0.0 {
                    return Factor {
                        value: 1.0,
                        ..Factor::default()
                    };
                }
                let ap = a.powf(power);
                let value = (-theta * ap).exp();
                Factor {
                    value,
                    d_dist: -theta * power * ap / a * sign * value,
                    d_theta: -ap * value,
                    d_power: -theta * ap * a.ln() * value,
                }
            }
            Correlation::Lin
            | Correlation::Spherical
            | Correlation::Cubic
            | Correlation::Spline => {
                let (value, slope) = self.compact(theta * a);
                Factor {
                    value,
                    d_dist: slope * theta * sign,
                    d_theta: slope * a,
                    d_power: 0.0,
                }
            }
        }
    }

    /// A compactly supported profile at `ξ = θ|d|` and its slope `dR/dξ` (zero outside the
    /// support, also for `lin`, where DACE's Jacobian is not zeroed).
    fn compact(self, xi: f64) -> (f64, f64) {
        if xi >= 1.0 {
            return (0.0, 0.0);
        }
        match self {
            Correlation::Lin => (1.0 - xi, -1.0),
            Correlation::Spherical => (1.0 - 1.5 * xi + 0.5 * xi.powi(3), -1.5 + 1.5 * xi * xi),
            Correlation::Cubic => (
                1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3),
                -6.0 * xi + 6.0 * xi * xi,
            ),
            Correlation::Spline if xi <= 0.2 => (
                1.0 - 15.0 * xi * xi + 30.0 * xi.powi(3),
                -30.0 * xi + 90.0 * xi * xi,
            ),
            Correlation::Spline => (1.25 * (1.0 - xi).powi(3), -3.75 * (1.0 - xi).powi(2)),
            Correlation::Gauss | Correlation::Exp | Correlation::Expg => {
                unreachable!("not a compact model")
            }
        }
    }
}

impl std::str::FromStr for Correlation {
    type Err = crate::Error;

    fn from_str(s: &str) -> crate::Result<Self> {
        Correlation::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                crate::Error::InvalidInput(format!(
                    "unknown correlation model '{s}' (expected gauss, exp, expg, lin, spherical, cubic or spline)"
                ))
            })
    }
}
