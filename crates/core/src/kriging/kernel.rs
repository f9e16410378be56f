//! Correlations of one point with many sites at once: the inner loop of building R, of its
//! likelihood gradient and of prediction. The exponential models share one vectorised
//! exponential per pair, compiled for the best instruction set the CPU offers.

use super::Correlation;
use crate::math::exp_in_place;

/// Sites stored coordinate by coordinate (`dims` rows of `m`), from site `start` on:
/// `column(k)[i]` is coordinate k of site `start + i`. This layout lets the loops over
/// sites vectorise.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SiteColumns<'a> {
    data: &'a [f64],
    stride: usize,
    start: usize,
}

impl<'a> SiteColumns<'a> {
    /// The columns of `m` sites, `data` holding `dims × m` values.
    pub fn new(data: &'a [f64], m: usize) -> Self {
        SiteColumns {
            data,
            stride: m,
            start: 0,
        }
    }

    /// The number of sites.
    pub fn len(&self) -> usize {
        self.stride - self.start
    }

    /// Coordinate `k` of every site.
    pub fn column(&self, k: usize) -> &'a [f64] {
        &self.data[k * self.stride + self.start..(k + 1) * self.stride]
    }

    /// The sites from the `i`-th on.
    pub fn skip(self, i: usize) -> Self {
        SiteColumns {
            start: self.start + i,
            ..self
        }
    }

    /// `d ← x − site_i`.
    fn difference(&self, x: &[f64], i: usize, d: &mut [f64]) {
        for (k, dk) in d.iter_mut().enumerate() {
            *dk = x[k] - self.column(k)[i];
        }
    }
}

/// `out[i] = R(θ, x − site_i)` for every site; `theta` is expanded (see
/// [`Correlation::expand_theta`]).
pub(crate) fn correlations(
    correlation: Correlation,
    theta: &[f64],
    x: &[f64],
    sites: SiteColumns,
    out: &mut [f64],
) {
    debug_assert_eq!(sites.len(), out.len());
    let exponent = |out: &mut [f64], g: &dyn Fn(f64) -> f64| {
        out.fill(0.0);
        for (k, (&t, &xk)) in theta.iter().zip(x).enumerate() {
            for (o, s) in out.iter_mut().zip(sites.column(k)) {
                *o -= t * g(xk - s);
            }
        }
        exp_in_place(out);
    };
    match correlation {
        Correlation::Gauss => exponent(out, &|d| d * d),
        Correlation::Exp => exponent(out, &f64::abs),
        Correlation::Expg => {
            let p = theta[x.len()];
            exponent(out, &|d| powered(d, p));
        }
        _ => {
            let mut d = vec![0.0; x.len()];
            for (i, o) in out.iter_mut().enumerate() {
                sites.difference(x, i, &mut d);
                *o = correlation.value(theta, &d);
            }
        }
    }
}

/// `acc += Σ_i w_i ∂R(θ, x − site_i)/∂θ` (one entry per expanded θ entry), given
/// `values[i] = R(θ, x − site_i)`: the exponential models use ∂R/∂θ_j = −g(d_j)·R, so no
/// exponential is evaluated again.
pub(crate) fn accumulate_theta_gradient(
    correlation: Correlation,
    theta: &[f64],
    x: &[f64],
    sites: SiteColumns,
    values: &[f64],
    weights: &[f64],
    acc: &mut [f64],
) {
    let accumulate = |acc: &mut [f64], g: fn(f64) -> f64| {
        for (k, (a, &xk)) in acc.iter_mut().zip(x).enumerate() {
            let column = sites.column(k).iter().zip(values.iter().zip(weights));
            *a -= column.map(|(s, (v, w))| w * v * g(xk - s)).sum::<f64>();
        }
    };
    match correlation {
        Correlation::Gauss => accumulate(acc, |d| d * d),
        Correlation::Exp => accumulate(acc, f64::abs),
        _ => {
            let mut d = vec![0.0; x.len()];
            let mut grad = vec![0.0; acc.len()];
            for (i, (v, w)) in values.iter().zip(weights).enumerate() {
                sites.difference(x, i, &mut d);
                theta_gradient(correlation, theta, &d, *v, &mut grad);
                acc.iter_mut().zip(&grad).for_each(|(a, g)| *a += w * g);
            }
        }
    }
}

/// The gradient of R with respect to the expanded θ for a pair `d` apart whose correlation
/// is `value`, into `grad`: closed form for `expg` (∂R/∂θ_j = −|d_j|^p·R, ∂R/∂p =
/// −Σ θ_j |d_j|^p ln|d_j|·R), the factor products for the other models.
fn theta_gradient(
    correlation: Correlation,
    theta: &[f64],
    d: &[f64],
    value: f64,
    grad: &mut [f64],
) {
    let n = d.len();
    if correlation != Correlation::Expg {
        correlation.value_and_gradients(theta, d, &mut [], grad);
        return;
    }
    let p = theta[n];
    let mut d_power = 0.0;
    for j in 0..n {
        let a = d[j].abs();
        let ap = powered(a, p);
        grad[j] = -ap * value;
        if a > 0.0 {
            d_power -= theta[j] * ap * a.ln() * value;
        }
    }
    grad[n] = d_power;
}

/// |d|^p, with 0^p = 0.
fn powered(d: f64, p: f64) -> f64 {
    let a = d.abs();
    if a == 0.0 {
        0.0
    } else {
        a.powf(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batched_correlations_equal_the_pairwise_model() {
        let x = [0.3, -0.7];
        let sites: Vec<f64> = (0..40).map(|i| (i as f64 * 0.37).sin() * 2.0).collect();
        let columns: Vec<f64> = (0..2)
            .flat_map(|k| sites.chunks_exact(2).map(move |s| s[k]))
            .collect();
        let columns = SiteColumns::new(&columns, 20);
        for c in Correlation::ALL {
            let theta: Vec<f64> = if c.has_power() {
                vec![0.8, 1.9, 1.4]
            } else {
                vec![0.8, 1.9]
            };
            let mut out = vec![0.0; 20];
            correlations(c, &theta, &x, columns, &mut out);
            for (i, (s, o)) in sites.chunks_exact(2).zip(&out).enumerate() {
                let d = [x[0] - s[0], x[1] - s[1]];
                let want = c.value(&theta, &d);
                let close = (o - want).abs() <= 1e-14 * want.abs().max(1e-300);
                assert!(close, "{c:?}: batched {o}, factor product {want}");
                let mut g = vec![0.0; theta.len()];
                let mut want_g = vec![0.0; theta.len()];
                accumulate_theta_gradient(c, &theta, &x, columns.skip(i), &[*o], &[1.0], &mut g);
                c.value_and_gradients(&theta, &d, &mut [], &mut want_g);
                for (a, b) in g.iter().zip(&want_g) {
                    assert!(
                        (a - b).abs() <= 1e-14 * b.abs().max(1e-12),
                        "{c:?} {g:?} {want_g:?}"
                    );
                }
            }
        }
    }
}
