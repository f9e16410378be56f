//! Kriging on the 2-D Branin function (Halton sites): maximum-likelihood fits (θ by the
//! default multistart search, and by DACE's boxmin) for n = 200, 1000, 3000, and predicting
//! 10 000 points. Run: `cargo bench -p trimetric --bench kriging`.
//! `scripts/kriging_peers.py` compares the same task with SMT, scikit-learn, egobox, PyKrige.

use trimetric::kriging::{fit, Bounds, FitOptions, Kriging, Search, Theta};

fn main() {
    divan::main();
}

/// The Branin function on [−5, 10] × [0, 15].
fn branin(x: f64, y: f64) -> f64 {
    use std::f64::consts::PI;
    let t = y - 5.1 / (4.0 * PI * PI) * x * x + 5.0 / PI * x - 6.0;
    t * t + 10.0 * (1.0 - 1.0 / (8.0 * PI)) * x.cos() + 10.0
}

/// Radical inverse of `i` in `base` (Halton sequence).
fn radical(mut i: usize, base: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= base as f64;
        r += f * (i % base) as f64;
        i /= base;
    }
    r
}

/// `n` Halton points in the Branin domain (offset by `skip`) and their values.
fn data(n: usize, skip: usize) -> (Vec<f64>, Vec<f64>) {
    let sites: Vec<f64> = (skip + 1..=skip + n)
        .flat_map(|i| [-5.0 + 15.0 * radical(i, 2), 15.0 * radical(i, 3)])
        .collect();
    let values = sites.chunks(2).map(|p| branin(p[0], p[1])).collect();
    (sites, values)
}

fn options(search: Search) -> FitOptions {
    FitOptions {
        theta: Theta::Search(Bounds::default()),
        search,
        ..FitOptions::default()
    }
}

#[divan::bench(args = [200, 1000, 3000], sample_count = 1, sample_size = 1)]
fn fit_multistart(n: usize) -> f64 {
    let (sites, values) = data(n, 0);
    let fitted = fit(&sites, 2, &values, &options(FitOptions::default().search)).unwrap();
    fitted.model.file().log_likelihood
}

#[divan::bench(args = [200, 1000], sample_count = 1, sample_size = 1)]
fn fit_boxmin(n: usize) -> f64 {
    let (sites, values) = data(n, 0);
    let fitted = fit(&sites, 2, &values, &options(Search::Boxmin)).unwrap();
    fitted.model.file().log_likelihood
}

fn model_1000() -> Kriging {
    let (sites, values) = data(1000, 0);
    Kriging::at_theta(
        &sites,
        2,
        &values,
        trimetric::kriging::Regression::Poly0,
        trimetric::kriging::Correlation::Gauss,
        &[0.05, 0.05],
        None,
    )
    .unwrap()
}

#[divan::bench(sample_count = 5)]
fn predict_10k_values(bencher: divan::Bencher) {
    let model = model_1000();
    let (points, _) = data(10_000, 5000);
    bencher.bench_local(|| model.predict_values(&points).unwrap());
}

#[divan::bench(sample_count = 3)]
fn predict_10k_with_mse(bencher: divan::Bencher) {
    let model = model_1000();
    let (points, _) = data(10_000, 5000);
    bencher.bench_local(|| model.predict_many(&points).unwrap());
}
