//! A fitted kriging model: the predictor, its mean squared error and their gradients, and the
//! model's JSON file.

use std::path::Path;

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::design::{Design, Scaling};
use super::factor::{self, Factors, Failure};
use super::kernel;
use super::{Correlation, Regression};
use crate::{Error, ParseError, Result};

/// The `format` tag of a model file.
pub const FORMAT: &str = "trimetric-kriging";
/// The current model file version.
pub const VERSION: u32 = 1;

/// The JSON form of a model: everything needed to rebuild the predictor, plus the fitted
/// quantities for reference. Loading refits at the stored θ (the factors are not stored,
/// so the file stays `O(m·n)`); `beta`, `sigma2`, `psi` and `log_likelihood` are then
/// recomputed, identically.
///
/// `beta` is in normalised units and `sigma2` in original units (as DACE's `dmodel` stores
/// them: `sY²·σ²`); `log_likelihood` is
/// `−(m/2)(ln ψ + 1 + ln 2π)`, the concentrated Gaussian log-likelihood of the normalised
/// data, with `psi` = σ² det(R)^(1/m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`].
    pub version: u32,
    /// The trend.
    pub regression: Regression,
    /// The correlation model.
    pub correlation: Correlation,
    /// θ: one entry (isotropic) or one per input, plus the power for `expg`.
    pub theta: Vec<f64>,
    /// The value added to the diagonal of R.
    pub nugget: f64,
    /// The design sites in original units, one row per site.
    pub design_sites: Vec<Vec<f64>>,
    /// The responses in original units.
    pub responses: Vec<f64>,
    /// The normalisation.
    pub scaling: Scaling,
    /// Regression coefficients (normalised units).
    pub beta: Vec<f64>,
    /// Process variance σ² in original units (DACE's `dmodel.sigma2` = sY²·σ² of the
    /// normalised data).
    pub sigma2: f64,
    /// ψ = σ² det(R)^(1/m), DACE's objective.
    pub psi: f64,
    /// −(m/2)(ln ψ + 1 + ln 2π).
    pub log_likelihood: f64,
    /// Names of the inputs (for tables of points), when known.
    #[serde(default)]
    pub inputs: Vec<String>,
    /// Name of the output, when known.
    #[serde(default)]
    pub output: String,
}

/// A prediction and its mean squared error (the kriging variance), in original units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Prediction {
    /// The predicted value ŷ(x).
    pub value: f64,
    /// Its estimated mean squared error, by DACE's formula as is: rounding makes it about
    /// −1e-16·σ² at the design sites, and the `cubic` and `spline` models, which are not
    /// positive definite for every configuration, can make it clearly negative.
    pub mse: f64,
}

/// A prediction, its mean squared error and the gradients of both with respect to x.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PredictionGradient {
    /// The predicted value.
    pub value: f64,
    /// Its mean squared error.
    pub mse: f64,
    /// ∂ŷ/∂x.
    pub gradient: Vec<f64>,
    /// ∂mse/∂x.
    pub mse_gradient: Vec<f64>,
}

/// A fitted kriging model (DACE's `dmodel`).
///
/// ```
/// use trimetric::kriging::{Correlation, Kriging, Regression};
/// let sites: Vec<f64> = (0..8).map(|i| i as f64).collect();
/// let values: Vec<f64> = sites.iter().map(|x| x.sin()).collect();
/// let model = Kriging::at_theta(&sites, 1, &values, Regression::Poly0, Correlation::Gauss, &[1.0], None)?;
/// let p = model.predict(&[3.0])?;
/// assert!((p.value - 3f64.sin()).abs() < 1e-9 && p.mse < 1e-9);
/// # Ok::<(), trimetric::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Kriging {
    file: ModelFile,
    design: Design,
    theta: Vec<f64>,
    factors: Factors,
}

/// DACE's default nugget for `m` sites: (10 + m)·eps.
pub fn dace_nugget(m: usize) -> f64 {
    (10 + m) as f64 * f64::EPSILON
}

/// `−(m/2)(ln ψ + 1 + ln 2π)`.
pub fn log_likelihood(m: usize, log_psi: f64) -> f64 {
    -0.5 * m as f64 * (log_psi + 1.0 + (2.0 * std::f64::consts::PI).ln())
}

impl Kriging {
    /// Fits at a fixed θ (DACE's `dacefit` without optimisation). `sites` is row-major with
    /// `dims` coordinates per site; `nugget` defaults to DACE's (10 + m)·eps.
    pub fn at_theta(
        sites: &[f64],
        dims: usize,
        responses: &[f64],
        regression: Regression,
        correlation: Correlation,
        theta: &[f64],
        nugget: Option<f64>,
    ) -> Result<Kriging> {
        let design = Design::new(sites, dims, responses, regression)?;
        let nugget = nugget.unwrap_or_else(|| dace_nugget(design.len()));
        Kriging::from_design(design, correlation, theta, nugget, None)
    }

    /// The fit at θ for normalised data; `known` are the factors at exactly this θ and
    /// nugget when a search has them already.
    pub(crate) fn from_design(
        design: Design,
        correlation: Correlation,
        theta: &[f64],
        nugget: f64,
        known: Option<Factors>,
    ) -> Result<Kriging> {
        let full = check_theta(correlation, theta, design.dims)?;
        if !(nugget.is_finite() && nugget >= 0.0) {
            return Err(Error::InvalidInput(format!(
                "kriging: the nugget must be finite and non-negative, not {nugget}"
            )));
        }
        if nugget <= dace_nugget(design.len()).max(super::MINIMAL_NUGGET) {
            if let Some((a, b)) = design.duplicate_sites() {
                return Err(Error::InvalidInput(format!(
                    "kriging: design sites {a} and {b} are identical; R is singular (remove duplicates, or give a nugget for noisy data)"
                )));
            }
        }
        let factors = match known {
            Some(f) => f,
            None => {
                let par = factor::parallelism(design.len());
                factor::factorise(&design, correlation, &full, nugget, par)
                    .map_err(|f| failure_error(&design, correlation, &full, nugget, f))?
            }
        };
        let m = design.len();
        let sites = design.sites.chunks_exact(design.dims).map(<[f64]>::to_vec);
        let file = ModelFile {
            format: FORMAT.into(),
            version: VERSION,
            regression: design.regression,
            correlation,
            theta: theta.to_vec(),
            nugget,
            design_sites: sites.collect(),
            responses: design.responses.clone(),
            scaling: design.scaling.clone(),
            beta: factors.beta.clone(),
            sigma2: factors.sigma2 * design.scaling.output_std.powi(2),
            psi: factors.psi(),
            log_likelihood: log_likelihood(m, factors.log_psi()),
            inputs: Vec::new(),
            output: String::new(),
        };
        Ok(Kriging {
            file,
            design,
            theta: full,
            factors,
        })
    }

    /// The model's parameters and fitted quantities, as written to JSON.
    pub fn file(&self) -> &ModelFile {
        &self.file
    }

    /// Names the inputs and the output (kept in the JSON file, used to pick the columns of
    /// tables of points). Fails when the number of inputs does not match.
    pub fn set_names(&mut self, inputs: Vec<String>, output: String) -> Result<()> {
        if inputs.len() != self.dims() {
            return Err(Error::InvalidInput(format!(
                "kriging: {} input names for a model of {} inputs",
                inputs.len(),
                self.dims()
            )));
        }
        self.file.inputs = inputs;
        self.file.output = output;
        Ok(())
    }

    /// The number of inputs.
    pub fn dims(&self) -> usize {
        self.design.dims
    }

    /// The number of design sites.
    pub fn len(&self) -> usize {
        self.design.len()
    }

    /// True when the model has no sites (never, for a fitted model).
    pub fn is_empty(&self) -> bool {
        self.design.len() == 0
    }

    /// A cheap estimate of cond(R): (max C_ii / min C_ii)², a lower bound of the truth.
    pub fn condition_estimate(&self) -> f64 {
        self.factors.condition_estimate()
    }

    /// The gradient of the log-likelihood (see [`ModelFile::log_likelihood`]) with respect
    /// to θ as stored (one entry per stored θ entry) and, last, to the nugget. Zero at an
    /// interior maximum-likelihood θ; costs an `O(m³)` inverse of R.
    pub fn log_likelihood_gradient(&self) -> Vec<f64> {
        let (g_full, g_nugget) = factor::log_psi_gradient(
            &self.design,
            self.file.correlation,
            &self.theta,
            &self.factors,
            factor::parallelism(self.len()),
        );
        let scales = self.file.theta.len() - usize::from(self.file.correlation.has_power());
        let mut g = super::search::collapse_gradient(&g_full, scales, self.dims());
        g.push(g_nugget);
        let scale = -0.5 * self.len() as f64;
        g.iter().map(|v| v * scale).collect()
    }

    /// The prediction and its mean squared error at `x` (original units).
    pub fn predict(&self, x: &[f64]) -> Result<Prediction> {
        Ok(self.predict_many(x)?[0])
    }

    /// Predictions and mean squared errors at many points (`points` row-major, `dims` per
    /// row), in parallel blocks.
    pub fn predict_many(&self, points: &[f64]) -> Result<Vec<Prediction>> {
        let xn = self.normalise_points(points)?;
        let block = 64 * self.dims();
        Ok(xn
            .par_chunks(block)
            .flat_map_iter(|chunk| self.predict_block(chunk))
            .collect())
    }

    /// Predicted values only (no mean squared error: `O(m)` per point instead of `O(m²)`).
    pub fn predict_values(&self, points: &[f64]) -> Result<Vec<f64>> {
        let xn = self.normalise_points(points)?;
        let m = self.len();
        Ok(xn
            .par_chunks(self.dims())
            .map_init(
                || (vec![0.0; m], Vec::new()),
                |(r, f), x| {
                    self.correlations(x, r);
                    f.clear();
                    self.design.regression.basis(x, f);
                    let s = &self.design.scaling;
                    self.mean(r, f) * s.output_std + s.output_mean
                },
            )
            .collect())
    }

    /// The prediction, its mean squared error and the gradients of both at `x`.
    pub fn predict_with_gradient(&self, x: &[f64]) -> Result<PredictionGradient> {
        let xn = self.normalise_points(x)?;
        let (m, n, p) = (self.len(), self.dims(), self.design.basis_len());
        let s = &self.design.scaling;
        let mut r = vec![0.0; m];
        let mut jr = vec![0.0; m * n];
        let mut scratch = vec![0.0; self.theta.len()];
        for i in 0..m {
            let d: Vec<f64> = xn
                .iter()
                .zip(self.design.site(i))
                .map(|(a, b)| a - b)
                .collect();
            r[i] = self.file.correlation.value_and_gradients(
                &self.theta,
                &d,
                &mut jr[i * n..(i + 1) * n],
                &mut scratch,
            );
        }
        let mut f = Vec::new();
        self.design.regression.basis(&xn, &mut f);
        let mut jf = vec![0.0; p * n];
        self.design.regression.jacobian(&xn, &mut jf);
        let value = self.mean(&r, &f);
        let fac = &self.factors;
        let mut rt = Mat::from_fn(m, 1, |i, _| r[i]);
        solve_lower_triangular_in_place(fac.c(), rt.as_mut(), Par::Seq);
        let u = self.u_vector(&r, &f);
        let mse_n = fac.sigma2 * (1.0 + dot(&u, &u) - rt.col(0).iter().map(|v| v * v).sum::<f64>());
        // a = R⁻¹r, v = G⁻¹u; ∂mse = 2σ²[(R⁻¹F v − a)ᵀ∂r − vᵀ∂f].
        let mut a = rt;
        solve_upper_triangular_in_place(fac.c().transpose(), a.as_mut(), Par::Seq);
        let mut v = Mat::from_fn(p, 1, |k, _| u[k]);
        solve_upper_triangular_in_place(fac.g.as_ref(), v.as_mut(), Par::Seq);
        let w: Vec<f64> = (0..m)
            .map(|i| (0..p).map(|k| fac.rinv_f[(i, k)] * v[(k, 0)]).sum::<f64>() - a[(i, 0)])
            .collect();
        let mut gradient = vec![0.0; n];
        let mut mse_gradient = vec![0.0; n];
        for j in 0..n {
            let trend: f64 = (0..p).map(|k| jf[k * n + j] * fac.beta[k]).sum();
            let corr: f64 = (0..m).map(|i| jr[i * n + j] * fac.gamma[i]).sum();
            gradient[j] = (trend + corr) * s.output_std / s.input_std[j];
            let mr: f64 = (0..m).map(|i| w[i] * jr[i * n + j]).sum();
            let mf: f64 = (0..p).map(|k| v[(k, 0)] * jf[k * n + j]).sum();
            mse_gradient[j] =
                2.0 * fac.sigma2 * (mr - mf) * s.output_std * s.output_std / s.input_std[j];
        }
        Ok(PredictionGradient {
            value: value * s.output_std + s.output_mean,
            mse: mse_n * s.output_std * s.output_std,
            gradient,
            mse_gradient,
        })
    }

    /// The model as pretty JSON (see [`ModelFile`]).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.file).unwrap_or_default() + "\n"
    }

    /// A model from its JSON text (refitted at the stored θ).
    pub fn from_json(text: &str) -> Result<Kriging> {
        let file: ModelFile = serde_json::from_str(text)
            .map_err(|e| ParseError::whole(format!("not a kriging model file: {e}")))?;
        Kriging::from_file(&file)
    }

    /// A model from its file contents (refitted at the stored θ).
    pub fn from_file(file: &ModelFile) -> Result<Kriging> {
        if file.format != FORMAT || file.version != VERSION {
            return Err(ParseError::whole(format!(
                "not a {FORMAT} version {VERSION} model (format '{}', version {})",
                file.format, file.version
            ))
            .into());
        }
        let dims = file.design_sites.first().map_or(0, Vec::len);
        if file.design_sites.iter().any(|row| row.len() != dims) {
            return Err(ParseError::whole("design sites of different lengths").into());
        }
        let sites: Vec<f64> = file.design_sites.concat();
        let design = Design::new(&sites, dims, &file.responses, file.regression)?;
        let mut model =
            Kriging::from_design(design, file.correlation, &file.theta, file.nugget, None)?;
        if !file.inputs.is_empty() {
            model.set_names(file.inputs.clone(), file.output.clone())?;
        }
        Ok(model)
    }

    /// Writes the model to a JSON file atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        crate::io::atomic::write(path, self.to_json().as_bytes())
    }

    /// Reads a model from a JSON file.
    pub fn load(path: &Path) -> Result<Kriging> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Kriging::from_json(&text).map_err(|e| match e {
            Error::Parse(mut p) => {
                p.path = Some(path.to_path_buf());
                Error::Parse(p)
            }
            other => other,
        })
    }

    /// Checks and normalises row-major points.
    fn normalise_points(&self, points: &[f64]) -> Result<Vec<f64>> {
        let n = self.dims();
        if points.is_empty() || !points.len().is_multiple_of(n) {
            return Err(Error::InvalidInput(format!(
                "kriging: {} coordinates are not whole points of {n} dimensions",
                points.len()
            )));
        }
        if let Some(i) = points.iter().position(|v| !v.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "kriging: point {} has a non-finite coordinate",
                i / n
            )));
        }
        let mut out = vec![0.0; points.len()];
        for (x, o) in points.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
            self.design.scaling.normalise(x, o);
        }
        Ok(out)
    }

    /// r(x): the correlations of a normalised point with the sites.
    fn correlations(&self, x: &[f64], r: &mut [f64]) {
        kernel::correlations(
            self.file.correlation,
            &self.theta,
            x,
            self.design.columns(),
            r,
        );
    }

    /// f(x)ᵀβ + r(x)ᵀγ (normalised units).
    fn mean(&self, r: &[f64], f: &[f64]) -> f64 {
        dot(f, &self.factors.beta) + dot(r, &self.factors.gamma)
    }

    /// u = G⁻ᵀ(F̃ᵀr̃ − f) = G⁻ᵀ((R⁻¹F)ᵀr − f).
    fn u_vector(&self, r: &[f64], f: &[f64]) -> Vec<f64> {
        let fac = &self.factors;
        let p = f.len();
        let mut u = Mat::from_fn(p, 1, |k, _| {
            (0..r.len()).map(|i| fac.rinv_f[(i, k)] * r[i]).sum::<f64>() - f[k]
        });
        solve_lower_triangular_in_place(fac.g.transpose(), u.as_mut(), Par::Seq);
        u.col(0).iter().copied().collect()
    }

    /// Predictions for a block of normalised points, with one triangular solve for all.
    fn predict_block(&self, xn: &[f64]) -> Vec<Prediction> {
        let (m, n) = (self.len(), self.dims());
        let k = xn.len() / n;
        let s = &self.design.scaling;
        let mut rmat = Mat::<f64>::zeros(m, k);
        let mut r = vec![0.0; m];
        let mut values = Vec::with_capacity(k);
        let mut fs = Vec::with_capacity(k);
        for (c, x) in xn.chunks_exact(n).enumerate() {
            self.correlations(x, &mut r);
            let mut f = Vec::new();
            self.design.regression.basis(x, &mut f);
            values.push(self.mean(&r, &f));
            for (i, &ri) in r.iter().enumerate() {
                rmat[(i, c)] = ri;
            }
            fs.push(f);
        }
        let us: Vec<Vec<f64>> = (0..k)
            .map(|c| {
                let rc: Vec<f64> = rmat.col(c).iter().copied().collect();
                self.u_vector(&rc, &fs[c])
            })
            .collect();
        solve_lower_triangular_in_place(self.factors.c(), rmat.as_mut(), Par::Seq);
        (0..k)
            .map(|c| {
                let rt2: f64 = rmat.col(c).iter().map(|v| v * v).sum();
                let mse = self.factors.sigma2 * (1.0 + dot(&us[c], &us[c]) - rt2);
                Prediction {
                    value: values[c] * s.output_std + s.output_mean,
                    mse: mse * s.output_std * s.output_std,
                }
            })
            .collect()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// θ expanded to one entry per dimension (plus the power), after checking it.
pub(crate) fn check_theta(
    correlation: Correlation,
    theta: &[f64],
    dims: usize,
) -> Result<Vec<f64>> {
    let full = correlation.expand_theta(theta, dims).ok_or_else(|| {
        Error::InvalidInput(format!(
            "kriging: θ has {} entries; {} in {dims} dimensions needs 1 or {dims}{}",
            theta.len(),
            correlation.name(),
            if correlation.has_power() {
                " scales plus the power"
            } else {
                ""
            }
        ))
    })?;
    let power_ok = !correlation.has_power() || full[dims] <= 2.0;
    if full.iter().any(|t| !(t.is_finite() && *t > 0.0)) || !power_ok {
        return Err(Error::InvalidInput(format!(
            "kriging: θ must be positive and finite (the expg power in (0, 2]), not {theta:?}"
        )));
    }
    Ok(full)
}

/// The error for a failed fit, with the conditioning of R.
fn failure_error(
    design: &Design,
    correlation: Correlation,
    theta: &[f64],
    nugget: f64,
    failure: Failure,
) -> Error {
    match failure {
        Failure::Singular => Error::InvalidInput(format!(
            "kriging: the correlation matrix is numerically singular at θ = {theta:?} (2-norm condition number {:.3e} with nugget {nugget:.3e}): sites too close for this θ; raise θ, or add a nugget",
            factor::condition_number(design, correlation, theta, nugget)
        )),
        Failure::Trend(rcond) => Error::InvalidInput(format!(
            "kriging: the {} regressors are too ill-conditioned at the design sites (reciprocal condition {rcond:.3e}): use a lower-order trend or more spread-out sites",
            design.regression.name()
        )),
    }
}
