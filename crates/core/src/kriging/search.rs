//! Maximum-likelihood search for θ (and optionally the nugget): DACE's `boxmin` and a
//! multistart projected quasi-Newton search in log θ with the analytic gradient.
//!
//! Both minimise ln ψ(t) over a box, where t = (θ scales, the `expg` power, the nugget),
//! whichever of these are searched. A θ at which R is not positive definite counts as +∞.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use faer::Par;

use super::design::Design;
use super::factor::{self, Factors};
use super::Correlation;

/// What is searched and how t maps onto the model's θ and nugget.
#[derive(Clone, Debug)]
pub(crate) struct Layout {
    /// 1 (isotropic) or the number of inputs.
    pub scales: usize,
    /// Whether the nugget is the last entry of t; otherwise it is this fixed value.
    pub nugget: Option<f64>,
    pub correlation: Correlation,
}

impl Layout {
    /// The model's θ (as stored) and the nugget for a parameter vector t.
    pub fn split(&self, t: &[f64]) -> (Vec<f64>, f64) {
        match self.nugget {
            Some(v) => (t.to_vec(), v),
            None => (t[..t.len() - 1].to_vec(), t[t.len() - 1]),
        }
    }
}

/// A fit remembered by the objective: t, the expanded θ and the factors.
type Cached = (Vec<f64>, Vec<f64>, Factors);

/// ln ψ and its gradient as functions of t, counting evaluations.
pub(crate) struct Objective<'a> {
    pub design: &'a Design,
    pub layout: Layout,
    evaluations: AtomicUsize,
    par: Par,
    /// The last successful fit, reused when the gradient is asked for at the same t (the
    /// line search accepts a point by its value, then needs the gradient there).
    last: Mutex<Option<Cached>>,
}

impl<'a> Objective<'a> {
    /// The objective on a design.
    pub fn new(design: &'a Design, layout: Layout, par: Par) -> Self {
        Objective {
            design,
            layout,
            evaluations: AtomicUsize::new(0),
            par,
            last: Mutex::new(None),
        }
    }

    fn factors(&self, t: &[f64]) -> Option<(Vec<f64>, Factors)> {
        if let Ok(mut last) = self.last.lock() {
            if last.as_ref().is_some_and(|(lt, _, _)| lt == t) {
                return last.take().map(|(_, full, f)| (full, f));
            }
        }
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let (theta, nugget) = self.layout.split(t);
        let full = self
            .layout
            .correlation
            .expand_theta(&theta, self.design.dims)?;
        let f = factor::factorise(
            self.design,
            self.layout.correlation,
            &full,
            nugget,
            self.par,
        )
        .ok()?;
        f.log_psi().is_finite().then_some((full, f))
    }

    /// ln ψ(t), +∞ where the fit fails.
    pub fn value(&self, t: &[f64]) -> f64 {
        let Some((full, f)) = self.factors(t) else {
            return f64::INFINITY;
        };
        let value = f.log_psi();
        self.remember(t, full, f);
        value
    }

    /// ln ψ and its gradient with respect to ln t (None where the fit fails).
    pub fn value_and_log_gradient(&self, t: &[f64]) -> Option<(f64, Vec<f64>)> {
        let (full, f) = self.factors(t)?;
        let (g_full, g_nugget) =
            factor::log_psi_gradient(self.design, self.layout.correlation, &full, &f, self.par);
        let mut g = collapse_gradient(&g_full, self.layout.scales, self.design.dims);
        if self.layout.nugget.is_none() {
            g.push(g_nugget);
        }
        let g = g.iter().zip(t).map(|(gi, ti)| gi * ti).collect();
        let value = f.log_psi();
        self.remember(t, full, f);
        Some((value, g))
    }

    fn remember(&self, t: &[f64], full: Vec<f64>, f: Factors) {
        if let Ok(mut last) = self.last.lock() {
            *last = Some((t.to_vec(), full, f));
        }
    }

    /// The factors at exactly `t` if they are the last ones computed (a search usually ends
    /// where it last evaluated), so that the final model need not factorise again.
    pub fn take_factors(&self, t: &[f64]) -> Option<Factors> {
        let mut last = self.last.lock().ok()?;
        if last.as_ref().is_some_and(|(lt, _, _)| lt == t) {
            last.take().map(|(_, _, f)| f)
        } else {
            None
        }
    }

    /// The number of fits so far.
    pub fn count(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }
}

/// A gradient in the expanded θ (one scale per input) as a gradient in θ with `scales`
/// scale entries (1 for isotropic θ: the sum, by the chain rule).
pub(crate) fn collapse_gradient(g_full: &[f64], scales: usize, dims: usize) -> Vec<f64> {
    let mut g: Vec<f64> = if scales == 1 && dims > 1 {
        vec![g_full[..dims].iter().sum()]
    } else {
        g_full[..dims].to_vec()
    };
    g.extend_from_slice(&g_full[dims..]);
    g
}

/// A local optimum found by the search.
#[derive(Clone, Debug)]
pub(crate) struct Optimum {
    pub t: Vec<f64>,
    pub log_psi: f64,
    /// The quasi-Newton inverse Hessian (in ln t) there; empty when not known.
    pub inverse_hessian: Vec<Vec<f64>>,
}

/// DACE's `boxmin` (Hooke–Jeeves-like pattern search on a log-scaled grid), step for step as
/// in `dacefit.m`: starting point `t0` (entries outside the bounds are replaced by
/// (lo·up⁷)^(1/8) and then improved by DACE's start-up moves), then `kmax` rounds of
/// explore and pattern moves.
pub(crate) fn boxmin(obj: &Objective, t0: &[f64], lo: &[f64], up: &[f64]) -> Optimum {
    let p = t0.len();
    let mut state = Boxmin::start(obj, t0, lo, up);
    if state.f.is_finite() {
        let kmax = if p <= 2 { 2 } else { p.min(4) };
        for _ in 0..kmax {
            let th = state.t.clone();
            state.explore(obj);
            state.pattern_move(obj, &th);
        }
    }
    Optimum {
        t: state.t,
        log_psi: state.f,
        inverse_hessian: Vec::new(),
    }
}

struct Boxmin {
    t: Vec<f64>,
    f: f64,
    delta: Vec<f64>,
    lo: Vec<f64>,
    up: Vec<f64>,
    /// Indices of the free (not fixed by lo = up) parameters.
    free: Vec<usize>,
}

impl Boxmin {
    fn start(obj: &Objective, t0: &[f64], lo: &[f64], up: &[f64]) -> Boxmin {
        let p = t0.len();
        let mut t = t0.to_vec();
        let mut delta: Vec<f64> = (1..=p)
            .map(|i| 2f64.powf(i as f64 / (p as f64 + 2.0)))
            .collect();
        for j in 0..p {
            if up[j] == lo[j] {
                delta[j] = 1.0;
                t[j] = up[j];
            }
        }
        let outside: Vec<usize> = (0..p)
            .filter(|&j| !(t[j] >= lo[j] && t[j] <= up[j]))
            .collect();
        for &j in &outside {
            t[j] = (lo[j] * up[j].powi(7)).powf(0.125);
        }
        let free = (0..p).filter(|&j| delta[j] != 1.0).collect();
        let f = obj.value(&t);
        let mut state = Boxmin {
            t,
            f,
            delta,
            lo: lo.to_vec(),
            up: up.to_vec(),
            free,
        };
        if f.is_finite() && outside.len() > 1 {
            state.improve_start(obj, &outside);
        }
        state
    }

    /// DACE's attempt to improve a starting guess in the free variables `ng`.
    fn improve_start(&mut self, obj: &Objective, ng: &[usize]) {
        let (d0, d1) = (16.0, 2.0);
        let th = self.t.clone();
        let fh = self.f;
        let mut jdom = ng[0];
        for &j in ng {
            let mut fk = fh;
            let mut tk = th.clone();
            let dd = |i: usize| -> f64 {
                if i == j {
                    1.0 / d0
                } else if ng.contains(&i) {
                    1.0 / d1
                } else {
                    1.0
                }
            };
            let alpha = ng
                .iter()
                .map(|&i| (self.lo[i] / th[i]).ln() / dd(i).ln())
                .fold(f64::INFINITY, f64::min)
                / 5.0;
            let v: Vec<f64> = (0..th.len()).map(|i| dd(i).powf(alpha)).collect();
            for _ in 0..4 {
                let tt: Vec<f64> = tk.iter().zip(&v).map(|(a, b)| a * b).collect();
                let ff = obj.value(&tt);
                if ff <= fk {
                    tk = tt.clone();
                    fk = ff;
                    if ff <= self.f {
                        self.t = tt;
                        self.f = ff;
                        jdom = j;
                    }
                } else {
                    break;
                }
            }
        }
        // DACE swaps Δ of the first and the dominating variable (1-based `jdom > 1`).
        if jdom > 0 {
            self.delta.swap(0, jdom);
        }
    }

    fn explore(&mut self, obj: &Objective) {
        for k in 0..self.free.len() {
            let j = self.free[k];
            let mut tt = self.t.clone();
            let dd = self.delta[j];
            let at_bound = self.t[j] == self.up[j] || self.t[j] == self.lo[j];
            tt[j] = if self.t[j] == self.up[j] {
                self.t[j] / dd.sqrt()
            } else if self.t[j] == self.lo[j] {
                self.t[j] * dd.sqrt()
            } else {
                self.up[j].min(self.t[j] * dd)
            };
            let ff = obj.value(&tt);
            if ff < self.f {
                self.t = tt;
                self.f = ff;
            } else if !at_bound {
                tt[j] = self.lo[j].max(self.t[j] / dd);
                let ff = obj.value(&tt);
                if ff < self.f {
                    self.t = tt;
                    self.f = ff;
                }
            }
        }
    }

    fn pattern_move(&mut self, obj: &Objective, th: &[f64]) {
        let p = self.t.len();
        let mut v: Vec<f64> = self.t.iter().zip(th).map(|(a, b)| a / b).collect();
        let rotate =
            |d: &[f64], e: f64| -> Vec<f64> { (0..p).map(|i| d[(i + 1) % p].powf(e)).collect() };
        if v.iter().all(|&x| x == 1.0) {
            self.delta = rotate(&self.delta, 0.2);
            return;
        }
        loop {
            let tt: Vec<f64> = (0..p)
                .map(|i| self.up[i].min(self.lo[i].max(self.t[i] * v[i])))
                .collect();
            let ff = obj.value(&tt);
            let hit_bound = (0..p).any(|i| tt[i] == self.lo[i] || tt[i] == self.up[i]);
            if ff < self.f {
                self.t = tt;
                self.f = ff;
                v.iter_mut().for_each(|x| *x *= *x);
            } else {
                break;
            }
            if hit_bound {
                break;
            }
        }
        self.delta = rotate(&self.delta, 0.25);
    }
}

/// Settings of the multistart search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MultistartOptions {
    /// Starting points (the centre of the log box, then a Halton sequence).
    pub starts: usize,
    /// Quasi-Newton iterations per start.
    pub max_iterations: usize,
    /// Above this many sites, the starts run on this many well-spread sites (farthest-point
    /// sampling) and only the best optima are refined, on nested subsets twice as large
    /// each, then on all sites.
    pub subset: usize,
    /// Optima refined on all sites when a subset is used.
    pub refine: usize,
    /// Quasi-Newton iterations of each refinement (it starts from the previous stage's
    /// curvature estimate, so few are needed).
    pub refine_iterations: usize,
}

impl Default for MultistartOptions {
    fn default() -> Self {
        MultistartOptions {
            starts: 10,
            max_iterations: 40,
            subset: 250,
            refine: 1,
            refine_iterations: 10,
        }
    }
}

/// Multistart projected BFGS in ln t. Returns the distinct local optima, best first.
pub(crate) fn multistart(
    obj: &Objective,
    lo: &[f64],
    up: &[f64],
    options: &MultistartOptions,
) -> Vec<Optimum> {
    let lo_u: Vec<f64> = lo.iter().map(|v| v.ln()).collect();
    let up_u: Vec<f64> = up.iter().map(|v| v.ln()).collect();
    let mut optima = Vec::new();
    for s in 0..options.starts.max(1) {
        let u0: Vec<f64> = (0..lo.len())
            .map(|j| {
                let h = if s == 0 { 0.5 } else { halton(s, j) };
                lo_u[j] + h * (up_u[j] - lo_u[j])
            })
            .collect();
        if let Some(o) = local_search(
            obj,
            &u0,
            None,
            &lo_u,
            &up_u,
            options.max_iterations,
            &optima,
        ) {
            optima.push(o);
        }
    }
    distinct(optima)
}

/// Runs the local search from each given optimum (found on other data, with its curvature),
/// returning the optima, best first.
pub(crate) fn refine(
    obj: &Objective,
    starts: &[Optimum],
    lo: &[f64],
    up: &[f64],
    iterations: usize,
) -> Vec<Optimum> {
    let lo_u: Vec<f64> = lo.iter().map(|v| v.ln()).collect();
    let up_u: Vec<f64> = up.iter().map(|v| v.ln()).collect();
    let optima = starts
        .iter()
        .filter_map(|o| {
            let u: Vec<f64> = o.t.iter().map(|v| v.ln()).collect();
            let h = Some(&o.inverse_hessian).filter(|h| h.len() == u.len());
            local_search(obj, &u, h, &lo_u, &up_u, iterations, &[])
        })
        .collect();
    distinct(optima)
}

/// Sorts by ln ψ and drops optima within 0.05 (in ln t) of a better one.
fn distinct(mut optima: Vec<Optimum>) -> Vec<Optimum> {
    optima.sort_by(|a, b| a.log_psi.total_cmp(&b.log_psi));
    let mut kept: Vec<Optimum> = Vec::new();
    for o in optima {
        let near = kept.iter().any(|k| {
            k.t.iter()
                .zip(&o.t)
                .all(|(a, b)| (a.ln() - b.ln()).abs() < 0.05)
        });
        if !near {
            kept.push(o);
        }
    }
    kept
}

/// The `i`-th point of the Halton sequence in dimension `j` (radical inverse in the j-th
/// prime), in [0, 1).
fn halton(i: usize, j: usize) -> f64 {
    const PRIMES: [usize; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];
    let base = PRIMES[j % PRIMES.len()];
    let (mut f, mut r, mut n) = (1.0, 0.0, i);
    while n > 0 {
        f /= base as f64;
        r += f * (n % base) as f64;
        n /= base;
    }
    r
}

/// Largest step in ln t per iteration (a factor e² in θ).
const MAX_STEP: f64 = 2.0;

/// Stop when an iteration gains less than this in the log-likelihood −(m/2) ln ψ: near the
/// maximum the likelihood of an ill-conditioned R is only this smooth.
const LIKELIHOOD_TOLERANCE: f64 = 5e-2;

/// Projected BFGS on the box [lo, up] in u = ln t, with Armijo backtracking along the
/// projected path. Variables at a bound whose gradient pushes outwards are held fixed.
/// A search that comes within 0.1 (in ln t) of one of the `known` optima, no better than it,
/// stops there: it is on its way to the same optimum. `h0` is a starting inverse Hessian.
fn local_search(
    obj: &Objective,
    u0: &[f64],
    h0: Option<&Vec<Vec<f64>>>,
    lo: &[f64],
    up: &[f64],
    max_iterations: usize,
    known: &[Optimum],
) -> Option<Optimum> {
    let tolerance = 2.0 * LIKELIHOOD_TOLERANCE / obj.design.len() as f64;
    let q = u0.len();
    let clamp = |u: &[f64]| -> Vec<f64> { (0..q).map(|j| u[j].clamp(lo[j], up[j])).collect() };
    let t_of = |u: &[f64]| -> Vec<f64> { u.iter().map(|v| v.exp()).collect() };
    let mut x = clamp(u0);
    let (mut f, mut g) = obj.value_and_log_gradient(&t_of(&x))?;
    let mut h = h0.cloned().unwrap_or_else(|| identity(q));
    let mut scaled = h0.is_some();
    for _ in 0..max_iterations {
        let free: Vec<bool> = (0..q)
            .map(|j| !((x[j] <= lo[j] && g[j] > 0.0) || (x[j] >= up[j] && g[j] < 0.0)))
            .collect();
        let pg = (0..q)
            .filter(|&j| free[j])
            .map(|j| g[j].abs())
            .fold(0.0, f64::max);
        if pg < 1e-8 {
            break;
        }
        let mut p: Vec<f64> = (0..q)
            .map(|i| {
                if free[i] {
                    -(0..q)
                        .filter(|&j| free[j])
                        .map(|j| h[i][j] * g[j])
                        .sum::<f64>()
                } else {
                    0.0
                }
            })
            .collect();
        if dot(&p, &g) >= 0.0 {
            h = identity(q);
            p = (0..q).map(|i| if free[i] { -g[i] } else { 0.0 }).collect();
        }
        // The quasi-Newton model's predicted gain: too small to be worth a fit.
        if -0.5 * dot(&p, &g) < tolerance {
            break;
        }
        let longest = p.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if longest > MAX_STEP {
            p.iter_mut().for_each(|v| *v *= MAX_STEP / longest);
        }
        let Some((xn, fn_)) = line_search(obj, &x, f, &g, &p, tolerance, &clamp, &t_of) else {
            break;
        };
        let Some((fv, gn)) = obj.value_and_log_gradient(&t_of(&xn)) else {
            break;
        };
        let s: Vec<f64> = (0..q).map(|j| xn[j] - x[j]).collect();
        let y: Vec<f64> = (0..q).map(|j| gn[j] - g[j]).collect();
        let sy = dot(&s, &y);
        if sy > 1e-12 * dot(&s, &s).sqrt() * dot(&y, &y).sqrt() {
            if !scaled {
                h = identity(q);
                h.iter_mut()
                    .enumerate()
                    .for_each(|(i, row)| row[i] = sy / dot(&y, &y));
                scaled = true;
            }
            bfgs_update(&mut h, &s, &y, sy);
        }
        let decrease = f - fn_;
        x = xn;
        f = fv;
        g = gn;
        let joins = known.iter().any(|k| {
            f >= k.log_psi - tolerance
                && k.t
                    .iter()
                    .zip(&x)
                    .all(|(kt, xi)| (kt.ln() - xi).abs() < 0.1)
        });
        if decrease.abs() < tolerance || joins {
            break;
        }
    }
    Some(Optimum {
        t: t_of(&x),
        log_psi: f,
        inverse_hessian: h,
    })
}

/// Armijo backtracking along the projected path x + a·p; returns the accepted point, or
/// None once the first-order gain of the step falls below `tolerance` (in ln ψ): there the
/// noise of ln ψ decides, not the step.
#[allow(clippy::too_many_arguments)]
fn line_search(
    obj: &Objective,
    x: &[f64],
    f: f64,
    g: &[f64],
    p: &[f64],
    tolerance: f64,
    clamp: &dyn Fn(&[f64]) -> Vec<f64>,
    t_of: &dyn Fn(&[f64]) -> Vec<f64>,
) -> Option<(Vec<f64>, f64)> {
    let mut a = 1.0;
    for _ in 0..10 {
        let trial: Vec<f64> = x.iter().zip(p).map(|(xi, pi)| xi + a * pi).collect();
        let xn = clamp(&trial);
        let step: Vec<f64> = xn.iter().zip(x).map(|(a, b)| a - b).collect();
        if -dot(g, &step) < tolerance {
            return None;
        }
        let fn_ = obj.value(&t_of(&xn));
        if fn_ <= f + 1e-4 * dot(g, &step) {
            return Some((xn, fn_));
        }
        a *= 0.25;
    }
    None
}

fn identity(q: usize) -> Vec<Vec<f64>> {
    (0..q)
        .map(|i| (0..q).map(|j| f64::from(u8::from(i == j))).collect())
        .collect()
}

/// H ← (I − ρsyᵀ) H (I − ρysᵀ) + ρssᵀ, ρ = 1/(sᵀy).
fn bfgs_update(h: &mut [Vec<f64>], s: &[f64], y: &[f64], sy: f64) {
    let q = s.len();
    let rho = 1.0 / sy;
    let hy: Vec<f64> = (0..q).map(|i| dot(&h[i], y)).collect();
    let yhy = dot(y, &hy);
    for i in 0..q {
        for j in 0..q {
            h[i][j] += -rho * (s[i] * hy[j] + hy[i] * s[j]) + (rho * rho * yhy + rho) * s[i] * s[j];
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
