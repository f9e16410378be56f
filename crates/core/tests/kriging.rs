//! Kriging: the reference values of `../shared/reference/kriging` (an independent
//! implementation of the DACE formulas at fixed θ), two of them embedded so that they are
//! checked without the shared directory, and properties that must hold: interpolation,
//! gradients against finite differences, the search against DACE's boxmin, JSON round trip,
//! clear errors.

use std::path::Path;

use serde::Deserialize;
use trimetric::kriging::{
    fit, Bounds, Correlation, FitOptions, Kriging, MultistartOptions, Nugget, Regression, Search,
    Theta,
};
use trimetric::Error;

use crate::common::shared_reference;

/// One reference file.
#[derive(Deserialize)]
struct Case {
    regression: String,
    correlation: String,
    theta: Vec<f64>,
    nugget_added_to_diagonal: f64,
    design_sites: Vec<Vec<f64>>,
    responses: Vec<f64>,
    points: Vec<Vec<f64>>,
    prediction: Vec<f64>,
    mse: Vec<f64>,
    prediction_gradient_first5: Vec<Vec<f64>>,
    beta: Vec<f64>,
    sigma2: Vec<f64>,
    psi: f64,
    log_likelihood: f64,
    #[serde(rename = "cond_R")]
    cond_r: f64,
}

/// The README's tolerance: 1e-16·cond(R)·100 relative, 1e-12 absolute floor.
fn error_ratio(got: f64, want: f64, cond: f64) -> f64 {
    let tol = (1e-14 * cond * want.abs()).max(1e-12);
    let r = (got - want).abs() / tol;
    if r > 1.0 {
        eprintln!("  {got} vs {want}: {r} × tolerance");
    }
    r
}

/// The worst error (as a multiple of the tolerance) of a model against reference values.
#[allow(clippy::too_many_arguments)]
fn worst(
    model: &Kriging,
    points: &[Vec<f64>],
    prediction: &[f64],
    mse: &[f64],
    gradient: &[Vec<f64>],
    cond: f64,
) -> f64 {
    let flat: Vec<f64> = points.concat();
    let many = model.predict_many(&flat).unwrap();
    let values = model.predict_values(&flat).unwrap();
    let mut worst: f64 = 0.0;
    for (i, p) in many.iter().enumerate() {
        worst = worst.max(error_ratio(p.value, prediction[i], cond));
        worst = worst.max(error_ratio(values[i], prediction[i], cond));
        worst = worst.max(error_ratio(p.mse, mse[i], cond));
    }
    for (x, g) in points.iter().zip(gradient) {
        let pg = model.predict_with_gradient(x).unwrap();
        for (a, b) in pg.gradient.iter().zip(g) {
            worst = worst.max(error_ratio(*a, *b, cond));
        }
    }
    worst
}

#[test]
fn reference_values_are_reproduced() {
    let Some(dir) = shared_reference().map(|d| d.join("kriging")) else {
        return;
    };
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 60, "only {} reference files", files.len());
    let mut overall: f64 = 0.0;
    for path in &files {
        let ratio = check_file(path);
        overall = overall.max(ratio);
    }
    eprintln!(
        "kriging references: {} files, worst error {overall:.3} of the tolerance",
        files.len()
    );
}

fn check_file(path: &Path) -> f64 {
    let case: Case = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let dims = case.design_sites[0].len();
    let model = Kriging::at_theta(
        &case.design_sites.concat(),
        dims,
        &case.responses,
        case.regression.parse().unwrap(),
        case.correlation.parse().unwrap(),
        &case.theta,
        Some(case.nugget_added_to_diagonal),
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let f = model.file();
    let cond = case.cond_r;
    let mut ratio: f64 = 0.0;
    for (a, b) in f.beta.iter().zip(&case.beta) {
        ratio = ratio.max(error_ratio(*a, *b, cond));
    }
    ratio = ratio
        .max(error_ratio(f.sigma2, case.sigma2[0], cond))
        .max(error_ratio(f.psi, case.psi, cond))
        .max(error_ratio(f.log_likelihood, case.log_likelihood, cond));
    ratio = ratio.max(worst(
        &model,
        &case.points,
        &case.prediction,
        &case.mse,
        &case.prediction_gradient_first5,
        cond,
    ));
    assert!(
        ratio <= 1.0,
        "{}: error {ratio} × tolerance",
        path.display()
    );
    ratio
}

/// A 1-D reference case copied from `../shared/reference/kriging` (first five points).
struct Embedded {
    name: &'static str,
    regression: &'static str,
    correlation: &'static str,
    theta: &'static [f64],
    sites: &'static [f64],
    responses: &'static [f64],
    points: &'static [f64],
    prediction: &'static [f64],
    mse: &'static [f64],
    gradient: &'static [f64],
    log_likelihood: f64,
    cond_r: f64,
}

/// The 1-D design both embedded cases share (from the reference files).
const D1_SITES: &[f64] = &[
    1.9544975374124713,
    -1.9638970157713351,
    -0.41033831053896064,
    2.280441103863849,
    0.09548095628819864,
    -1.7330969290603502,
    -0.900689502351105,
    -0.5220118132090321,
    2.3378505810047283,
    -0.9640838051815956,
    0.1267289136046137,
    2.927407476511444,
];

/// The 1-D design both embedded cases share (from the reference files).
const D1_RESPONSES: &[f64] = &[
    4.3092914854438265,
    2.4619633792971634,
    2.6179181761024535,
    4.278634537261201,
    3.0962476065510542,
    2.3135043532626636,
    2.2973688330385156,
    2.528624612092336,
    4.266512723200902,
    2.2714188836694005,
    3.127995991995089,
    4.069522748157913,
];

/// The 1-D design both embedded cases share (from the reference files).
const D1_POINTS: &[f64] = &[
    1.5040923420666408,
    -0.9453672803264395,
    0.04619080200348513,
    -0.8389065856529825,
    2.003152148769999,
];

const EMBEDDED: &[Embedded] = &[
    Embedded {
        name: "d1_poly1_exp",
        regression: "poly1",
        correlation: "exp",
        theta: &[5.816],
        sites: D1_SITES,
        responses: D1_RESPONSES,
        points: D1_POINTS,
        prediction: &[
            3.793022160195457,
            2.2807136158601677,
            3.0565010995661455,
            2.366060675511144,
            4.280825879913961,
        ],
        mse: &[
            0.048446344767779585,
            0.004046384825614745,
            0.012779540226807232,
            0.014930730412951582,
            0.01219262903292027,
        ],
        gradient: &[
            0.7386171242589353,
            0.46007275343718324,
            0.8038536469171191,
            1.0005124983677525,
            -0.47959312513120556,
        ],
        log_likelihood: 2.203776743355995,
        cond_r: 22.544187755511143,
    },
    Embedded {
        name: "d1_poly2_spline",
        regression: "poly2",
        correlation: "spline",
        theta: &[5.368],
        sites: D1_SITES,
        responses: D1_RESPONSES,
        points: D1_POINTS,
        prediction: &[
            3.6716577151334064,
            2.261512421819386,
            3.030222784429231,
            2.4465315178023266,
            4.236495834971596,
        ],
        mse: &[
            0.06221109637631655,
            0.0019389075836480007,
            0.01873304301524565,
            0.02855075018570168,
            0.021972648950393112,
        ],
        gradient: &[
            0.515689138395776,
            -0.13317912032602391,
            1.1762558967640016,
            2.485396616816012,
            -2.600066160668022,
        ],
        log_likelihood: 0.6059488852065122,
        cond_r: 15.810113481046084,
    },
];

#[test]
fn embedded_reference_values_are_reproduced() {
    for case in EMBEDDED {
        let model = Kriging::at_theta(
            case.sites,
            1,
            case.responses,
            case.regression.parse().unwrap(),
            case.correlation.parse().unwrap(),
            case.theta,
            None,
        )
        .unwrap();
        let points: Vec<Vec<f64>> = case.points.iter().map(|&x| vec![x]).collect();
        let gradient: Vec<Vec<f64>> = case.gradient.iter().map(|&g| vec![g]).collect();
        let ratio = worst(
            &model,
            &points,
            case.prediction,
            case.mse,
            &gradient,
            case.cond_r,
        )
        .max(error_ratio(
            model.file().log_likelihood,
            case.log_likelihood,
            case.cond_r,
        ));
        assert!(ratio <= 1.0, "{}: error {ratio} × tolerance", case.name);
    }
}

/// A smooth test function of two inputs on [0, 1]² (Branin, rescaled inputs).
fn branin(x: f64, y: f64) -> f64 {
    let (a, b) = (15.0 * x - 5.0, 15.0 * y);
    let t = b - 5.1 / (4.0 * std::f64::consts::PI.powi(2)) * a * a + 5.0 / std::f64::consts::PI * a
        - 6.0;
    t * t + 10.0 * (1.0 - 1.0 / (8.0 * std::f64::consts::PI)) * a.cos() + 10.0
}

/// `n` points of a 2-D Halton-like low-discrepancy set in [0, 1]², with Branin values.
fn branin_data(n: usize) -> (Vec<f64>, Vec<f64>) {
    let radical = |mut i: usize, base: usize| {
        let (mut f, mut r) = (1.0, 0.0);
        while i > 0 {
            f /= base as f64;
            r += f * (i % base) as f64;
            i /= base;
        }
        r
    };
    let sites: Vec<f64> = (1..=n)
        .flat_map(|i| [radical(i, 2), radical(i, 3)])
        .collect();
    let values = sites.chunks(2).map(|p| branin(p[0], p[1])).collect();
    (sites, values)
}

fn fixed(regression: Regression, correlation: Correlation, theta: &[f64]) -> FitOptions {
    FitOptions {
        regression,
        correlation,
        theta: Theta::Fixed(theta.to_vec()),
        ..FitOptions::default()
    }
}

/// θ that keeps the compact models' supports wide enough on 25 points in [0, 1]².
fn theta_for(c: Correlation) -> Vec<f64> {
    match c {
        Correlation::Expg => vec![0.8, 1.3, 1.6],
        Correlation::Gauss => vec![0.5, 0.9],
        // Smooth at 0 like gauss: small θ makes R ill-conditioned.
        Correlation::Cubic => vec![1.0, 1.5],
        _ => vec![0.4, 0.6],
    }
}

#[test]
fn predictions_interpolate_the_data() {
    let (sites, values) = branin_data(25);
    for c in Correlation::ALL {
        let model = fit(
            &sites,
            2,
            &values,
            &fixed(Regression::Poly1, c, &theta_for(c)),
        )
        .unwrap()
        .model;
        let p = model.predict_many(&sites).unwrap();
        for (pi, v) in p.iter().zip(&values) {
            assert!(
                (pi.value - v).abs() < 1e-6 * v.abs().max(1.0),
                "{c:?}: {} vs {v}",
                pi.value
            );
            assert!(pi.mse < 1e-6, "{c:?}: mse {} at a site", pi.mse);
        }
    }
}

#[test]
fn gradients_match_finite_differences() {
    let (sites, values) = branin_data(25);
    for c in Correlation::ALL {
        for r in [Regression::Poly0, Regression::Poly2] {
            let model = fit(&sites, 2, &values, &fixed(r, c, &theta_for(c)))
                .unwrap()
                .model;
            for x in [[0.31, 0.47], [0.77, 0.13], [0.52, 0.91]] {
                let g = model.predict_with_gradient(&x).unwrap();
                for j in 0..2 {
                    let h = 1e-6;
                    let mut a = x;
                    let mut b = x;
                    a[j] += h;
                    b[j] -= h;
                    let (pa, pb) = (
                        model.predict_with_gradient(&a).unwrap(),
                        model.predict_with_gradient(&b).unwrap(),
                    );
                    let dv = (pa.value - pb.value) / (2.0 * h);
                    let dm = (pa.mse - pb.mse) / (2.0 * h);
                    let scale_v = g.gradient[j].abs().max(1.0);
                    let scale_m = g.mse_gradient[j].abs().max(1e-3);
                    assert!(
                        (dv - g.gradient[j]).abs() < 1e-5 * scale_v,
                        "{c:?} {r:?}: ∂y {dv} vs {}",
                        g.gradient[j]
                    );
                    assert!(
                        (dm - g.mse_gradient[j]).abs() < 1e-4 * scale_m,
                        "{c:?} {r:?}: ∂mse {dm} vs {}",
                        g.mse_gradient[j]
                    );
                }
            }
        }
    }
}

#[test]
fn lin_gradient_is_zero_outside_the_support() {
    // θ = 5 in normalised units: sites farther than 0.2 apart do not interact.
    let sites = [0.0, 1.0, 2.0, 3.0, 4.0];
    let values = [1.0, 3.0, 2.0, 5.0, 4.0];
    let model = Kriging::at_theta(
        &sites,
        1,
        &values,
        Regression::None,
        Correlation::Lin,
        &[5.0],
        None,
    )
    .unwrap();
    // 2.5 is more than 1/θ (in normalised units) from every site: the predictor is flat.
    let g = model.predict_with_gradient(&[2.5]).unwrap();
    assert_eq!(g.gradient, vec![0.0]);
    assert_eq!(g.mse_gradient, vec![0.0]);
}

#[test]
fn likelihood_gradient_matches_finite_differences() {
    let (sites, values) = branin_data(30);
    for c in Correlation::ALL {
        let theta = theta_for(c);
        let nugget = 1e-6;
        let ll = |theta: &[f64], nugget: f64| {
            Kriging::at_theta(
                &sites,
                2,
                &values,
                Regression::Poly1,
                c,
                theta,
                Some(nugget),
            )
            .unwrap()
            .file()
            .log_likelihood
        };
        let model = Kriging::at_theta(
            &sites,
            2,
            &values,
            Regression::Poly1,
            c,
            &theta,
            Some(nugget),
        )
        .unwrap();
        let g = model.log_likelihood_gradient();
        assert_eq!(g.len(), theta.len() + 1);
        for k in 0..=theta.len() {
            let (mut a, mut b) = (theta.clone(), theta.clone());
            let (mut na, mut nb) = (nugget, nugget);
            let h = if k < theta.len() {
                1e-6 * theta[k]
            } else {
                1e-3 * nugget
            };
            if k < theta.len() {
                a[k] += h;
                b[k] -= h;
            } else {
                na += h;
                nb -= h;
            }
            let fd = (ll(&a, na) - ll(&b, nb)) / (2.0 * h);
            assert!(
                (fd - g[k]).abs() < 1e-5 * g[k].abs().max(1.0),
                "{c:?} parameter {k}: finite difference {fd} vs analytic {}",
                g[k]
            );
        }
    }
}

fn search_options(search: Search) -> FitOptions {
    FitOptions {
        regression: Regression::Poly0,
        correlation: Correlation::Gauss,
        theta: Theta::Search(Bounds {
            lower: 1e-3,
            upper: 1e2,
            ..Bounds::default()
        }),
        nugget: Nugget::Dace,
        search,
    }
}

#[test]
fn multistart_reaches_at_least_the_boxmin_likelihood() {
    for n in [40, 120] {
        let (sites, values) = branin_data(n);
        let boxmin = fit(&sites, 2, &values, &search_options(Search::Boxmin)).unwrap();
        let ms = fit(
            &sites,
            2,
            &values,
            &search_options(Search::Multistart(MultistartOptions::default())),
        )
        .unwrap();
        let (lb, lm) = (
            boxmin.model.file().log_likelihood,
            ms.model.file().log_likelihood,
        );
        eprintln!(
            "n = {n}: boxmin {lb:.3} ({} fits), multistart {lm:.3} ({} fits)",
            boxmin.report.evaluations, ms.report.evaluations
        );
        assert!(
            lm >= lb - 1e-6 * lb.abs(),
            "n = {n}: multistart {lm} < boxmin {lb}"
        );
        assert!(ms
            .report
            .local_optima
            .first()
            .is_some_and(|o| (o.log_likelihood - lm).abs() < 1e-6 * lm.abs()));
    }
}

#[test]
fn two_stage_search_on_a_subset_refines_on_all_sites() {
    let (sites, values) = branin_data(150);
    let options = search_options(Search::Multistart(MultistartOptions {
        subset: 60,
        ..MultistartOptions::default()
    }));
    let fitted = fit(&sites, 2, &values, &options).unwrap();
    assert_eq!(fitted.report.subset_size, 60);
    assert!(fitted.report.subset_evaluations > 0 && fitted.report.evaluations > 0);
    // Refined on all sites: at least as good as DACE's boxmin there, and within 1% of the
    // one-stage multistart. (The gradient need not vanish: on smooth data the maximum sits
    // where R + nugget stops being numerically positive definite.)
    let ll = fitted.model.file().log_likelihood;
    let boxmin = fit(&sites, 2, &values, &search_options(Search::Boxmin)).unwrap();
    let one_stage = fit(
        &sites,
        2,
        &values,
        &search_options(Search::Multistart(MultistartOptions::default())),
    )
    .unwrap();
    let (lb, lo) = (
        boxmin.model.file().log_likelihood,
        one_stage.model.file().log_likelihood,
    );
    eprintln!("two-stage {ll:.3}, one-stage {lo:.3}, boxmin {lb:.3}");
    assert!(ll >= lb - 1e-6 * lb.abs(), "two-stage {ll} < boxmin {lb}");
    assert!(
        ll >= lo - 0.01 * lo.abs(),
        "two-stage {ll} far below one-stage {lo}"
    );
}

#[test]
fn estimated_nugget_fits_noisy_data() {
    let (sites, mut values) = branin_data(80);
    for (i, v) in values.iter_mut().enumerate() {
        *v += 2.0 * (((i * 7919) % 101) as f64 / 101.0 - 0.5);
    }
    let mut options = search_options(Search::Multistart(MultistartOptions::default()));
    options.nugget = Nugget::Estimate;
    let fitted = fit(&sites, 2, &values, &options).unwrap();
    let nugget = fitted.model.file().nugget;
    assert!(nugget > 1e-6 && nugget < 0.1, "nugget {nugget}");
}

#[test]
fn json_round_trip_keeps_the_model() {
    let (sites, values) = branin_data(30);
    for c in [Correlation::Expg, Correlation::Spline] {
        let model = fit(
            &sites,
            2,
            &values,
            &fixed(Regression::Poly2, c, &theta_for(c)),
        )
        .unwrap()
        .model;
        let text = model.to_json();
        let back = Kriging::from_json(&text).unwrap();
        assert_eq!(back.file(), model.file());
        let x = [0.42, 0.58];
        assert_eq!(back.predict(&x).unwrap(), model.predict(&x).unwrap());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("model.json");
        model.save(&path).unwrap();
        assert_eq!(Kriging::load(&path).unwrap().file(), model.file());
    }
    let err = Kriging::from_json("{\"format\": \"other\"}").unwrap_err();
    assert!(matches!(err, Error::Parse(_)), "{err}");
}

#[test]
fn bad_input_gives_clear_errors() {
    let message = |r: Result<trimetric::kriging::Fitted, Error>| r.unwrap_err().to_string();
    let opts = fixed(Regression::Poly0, Correlation::Gauss, &[1.0]);
    let dup = message(fit(
        &[0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 2.0, 0.5],
        2,
        &[1.0, 2.0, 1.0, 3.0],
        &opts,
    ));
    assert!(dup.contains("sites 0 and 2 are identical"), "{dup}");
    let nan = message(fit(&[0.0, 1.0, 2.0], 1, &[1.0, f64::NAN, 2.0], &opts));
    assert!(nan.contains("response 1 is not finite"), "{nan}");
    let few = message(fit(
        &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        2,
        &[1.0, 2.0, 3.0],
        &fixed(Regression::Poly2, Correlation::Gauss, &[1.0]),
    ));
    assert!(few.contains("too few"), "{few}");
    // No nugget and a tiny θ: R is singular to working precision.
    let mut bare = fixed(Regression::Poly0, Correlation::Gauss, &[1e-4]);
    bare.nugget = Nugget::Fixed(0.0);
    let sites: Vec<f64> = (0..8).map(f64::from).collect();
    let near = message(fit(
        &sites,
        1,
        &[1.0, 1.0, 2.0, 0.0, 3.0, 1.0, 2.0, 2.0],
        &bare,
    ));
    assert!(
        near.contains("singular") && near.contains("condition number"),
        "{near}"
    );
    let theta = message(fit(
        &[0.0, 1.0, 2.0],
        1,
        &[1.0, 0.0, 2.0],
        &fixed(Regression::Poly0, Correlation::Gauss, &[-1.0]),
    ));
    assert!(theta.contains("positive"), "{theta}");
    // Duplicates are fine with a nugget (noisy repeated measurements).
    let mut noisy = fixed(Regression::Poly0, Correlation::Gauss, &[1.0]);
    noisy.nugget = Nugget::Fixed(1e-3);
    assert!(fit(&[0.0, 0.0, 1.0, 2.0], 1, &[1.0, 1.1, 2.0, 0.0], &noisy).is_ok());
}

#[test]
fn minimal_nugget_is_the_default_and_interpolates_closer_than_dace() {
    let (sites, values) = branin_data(200);
    let (test_sites, test_values) = {
        let (s, v) = branin_data(700);
        (s[400..].to_vec(), v[200..].to_vec())
    };
    let test_error = |nugget: Nugget| {
        let options = FitOptions {
            nugget,
            ..FitOptions::default()
        };
        let model = fit(&sites, 2, &values, &options).unwrap().model;
        let predicted = model.predict_values(&test_sites).unwrap();
        let sum: f64 = predicted
            .iter()
            .zip(&test_values)
            .map(|(p, v)| (p - v) * (p - v))
            .sum();
        (model.file().nugget, (sum / predicted.len() as f64).sqrt())
    };
    assert_eq!(FitOptions::default().nugget, Nugget::Minimal);
    let (minimal, minimal_error) = test_error(Nugget::Minimal);
    let (dace, dace_error) = test_error(Nugget::Dace);
    assert_eq!(minimal, trimetric::kriging::MINIMAL_NUGGET);
    assert_eq!(dace, trimetric::kriging::dace_nugget(200));
    assert!(
        minimal_error < dace_error,
        "test RMSE with 100 eps {minimal_error:.3e}, with DACE's nugget {dace_error:.3e}"
    );
}

/// The showcase: a region of thousands of vertices of a real scan within 0.1 mm RMS
/// by a few hundred parameters (the range map's right cheek and nose tip).
#[test]
fn scan_regions_are_represented_compactly() {
    use trimetric::kriging::surface::{fit_region, Region, SurfaceOptions};
    let Some(data) = crate::common::shared_data() else {
        return;
    };
    let mesh = trimetric::io::read(data.join("faces/pymeshlab_face000_rangemap.ply")).unwrap();
    let options = SurfaceOptions {
        rms: Some(0.1),
        ..SurfaceOptions::default()
    };
    for (center, radius, min_vertices) in [
        (trimetric::Vec3::new(-60.0, -25.0, -800.0), 25.0, 3000),
        (trimetric::Vec3::new(-20.8, -55.6, -766.3), 20.0, 2500),
    ] {
        let region = Region::Ball { center, radius }.vertices(&mesh).unwrap();
        let fit = fit_region(&mesh, &region, &options).unwrap();
        let r = &fit.model.report;
        assert!(r.vertices >= min_vertices, "{r:?}");
        assert!(r.rms <= 0.1 && r.parameters <= 400, "{r:?}");
        assert!(r.one_to_one, "{r:?}");
    }
}
