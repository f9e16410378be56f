#!/usr/bin/env python3
"""Kriging peers on the same data: SMT KRG, scikit-learn GPR, egobox Gpx, PyKrige and our
`trimetric krige fit` (multistart and DACE's boxmin), on the 2-D Branin function.

For each n (default 200, 1000, 3000) the script draws n uniform sites in [-5, 10] x [0, 15]
(seed 1) and 2000 test points (seed 2), normalises inputs and outputs as DACE does (mean 0,
sample std 1) and gives every peer the same normalised data, with a constant trend and the
Gaussian correlation. Each peer runs in its own process, single-threaded, with a timeout
(--timeout, 150 s). Reported: fit time, test RMSE (original units) and the log-likelihood
reached, evaluated by OUR model at each peer's theta converted to DACE's convention
(exp(-sum theta_j d_j^2) on normalised inputs; our default nugget 100 eps), so that all are
comparable: log_likelihood = -(m/2)(ln psi + 1 + ln 2 pi). The issue's "-m log10 psi" is
also printed. Ratios are peer time / our time.

Usage: scripts/kriging_peers.py [--n 200 1000 3000] [--timeout 150] [--trimetric PATH]
Needs: /work/venv-krige (numpy scipy smt scikit-learn egobox pykrige).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

SINGLE_THREAD = {k: "1" for k in ["OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "RAYON_NUM_THREADS"]}


def branin(x, y):
    return (y - 5.1 / (4 * math.pi**2) * x * x + 5 / math.pi * x - 6) ** 2 + 10 * (1 - 1 / (8 * math.pi)) * math.cos(x) + 10


def points(n, seed):
    import numpy as np

    rng = np.random.default_rng(seed)
    x = np.column_stack([rng.uniform(-5, 10, n), rng.uniform(0, 15, n)])
    return x, np.array([branin(a, b) for a, b in x])


def write_csv(path, x, y=None):
    with open(path, "w") as f:
        f.write("x1,x2" + (",y" if y is not None else "") + "\n")
        for i, row in enumerate(x):
            cells = [repr(float(v)) for v in row] + ([repr(float(y[i]))] if y is not None else [])
            f.write(",".join(cells) + "\n")


# ---- peers: each gets normalised (xn, yn) and returns (theta in DACE convention, predict) ----


def peer_smt(xn, yn):
    from smt.surrogate_models import KRG

    sm = KRG(poly="constant", corr="squar_exp", theta0=[1e-2], print_global=False)
    sm.set_training_values(xn, yn)
    sm.train()
    return list(sm.optimal_theta), lambda x: sm.predict_values(x).ravel()


def peer_sklearn(xn, yn):
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel

    kernel = ConstantKernel(1.0) * RBF(length_scale=[1.0, 1.0], length_scale_bounds=(1e-2, 1e3))
    gp = GaussianProcessRegressor(kernel=kernel, alpha=1e-10, normalize_y=False, n_restarts_optimizer=5, random_state=0)
    gp.fit(xn, yn)
    ls = gp.kernel_.k2.length_scale
    return [1.0 / (2.0 * l * l) for l in ls], lambda x: gp.predict(x)


def peer_egobox(xn, yn):
    import egobox as egx

    gp = egx.Gpx.builder(regr_spec=egx.RegressionSpec.CONSTANT, corr_spec=egx.CorrelationSpec.SQUARED_EXPONENTIAL, seed=0).fit(xn, yn)
    thetas = gp.thetas() if callable(gp.thetas) else gp.thetas
    theta = [float(t) for t in thetas.ravel()]
    return theta, lambda x: gp.predict(x).ravel()


def peer_pykrige(xn, yn):
    from pykrige.ok import OrdinaryKriging

    ok = OrdinaryKriging(xn[:, 0], xn[:, 1], yn, variogram_model="gaussian")
    r = ok.variogram_model_parameters[1]
    theta = 1.0 / (r * 4.0 / 7.0) ** 2
    return [theta, theta], lambda x: ok.execute("points", x[:, 0], x[:, 1])[0]


PEERS = {"smt": peer_smt, "sklearn": peer_sklearn, "egobox": peer_egobox, "pykrige": peer_pykrige}


def run_peer(name, n):
    """Child process: fit one peer, print JSON."""
    import numpy as np

    x, y = points(n, 1)
    xt, yt = points(2000, 2)
    mx, sx = x.mean(0), x.std(0, ddof=1)
    my, sy = y.mean(), y.std(ddof=1)
    xn, yn = (x - mx) / sx, (y - my) / sy
    t = time.perf_counter()
    theta, predict = PEERS[name](xn, yn)
    seconds = time.perf_counter() - t
    pred = np.asarray(predict((xt - mx) / sx)) * sy + my
    rmse = float(np.sqrt(np.mean((pred - yt) ** 2)))
    print(json.dumps({"theta": theta, "seconds": seconds, "rmse": rmse}))


def ours(trimetric, data, test, search, tmp):
    model = os.path.join(tmp, f"model_{search}.json")
    out = subprocess.run([trimetric, "krige", "fit", data, "--search", search, "-o", model, "--json", "-q"], capture_output=True, text=True, env={**os.environ, **SINGLE_THREAD}, check=True)
    fit = json.loads(out.stdout)
    pred_csv = os.path.join(tmp, "pred.csv")
    subprocess.run([trimetric, "krige", "predict", model, test, "-o", pred_csv, "-q"], check=True, capture_output=True, env={**os.environ, **SINGLE_THREAD})
    return fit, pred_csv


def likelihood_at(trimetric, data, theta, tmp):
    """Our log-likelihood at a theta given in DACE's normalised convention."""
    model = os.path.join(tmp, "at_theta.json")
    out = subprocess.run([trimetric, "krige", "fit", data, "--theta", ",".join(repr(float(t)) for t in theta), "-o", model, "--json", "-q"], capture_output=True, text=True)
    if out.returncode != 0:
        return None
    return json.loads(out.stdout)["log_likelihood"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[200, 1000, 3000])
    ap.add_argument("--timeout", type=float, default=150.0)
    ap.add_argument("--peers", nargs="+", default=list(PEERS))
    ap.add_argument("--trimetric", default=os.path.join(os.path.dirname(__file__), "..", "target", "release", "trimetric"))
    ap.add_argument("--peer", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.peer:
        return run_peer(args.peer, args.n[0])
    import numpy as np

    print(f"{'n':>5} {'method':<20} {'seconds':>9} {'ratio':>7} {'log-lik':>11} {'-m log10 psi':>13} {'test RMSE':>11}  theta")
    for n in args.n:
        with tempfile.TemporaryDirectory() as tmp:
            x, y = points(n, 1)
            xt, yt = points(2000, 2)
            mx, sx = x.mean(0), x.std(0, ddof=1)
            data, test = os.path.join(tmp, "data.csv"), os.path.join(tmp, "test.csv")
            write_csv(data, x, y)
            write_csv(test, xt)
            rows = []
            for search in ["multistart", "boxmin"]:
                fit, pred_csv = ours(args.trimetric, data, test, search, tmp)
                pred = np.loadtxt(pred_csv, delimiter=",", skiprows=1)[:, 2]
                rmse = float(np.sqrt(np.mean((pred - yt) ** 2)))
                rows.append((f"trimetric {search}", fit["seconds"], fit["log_likelihood"], rmse, fit["theta"]))
            for name in args.peers:
                try:
                    out = subprocess.run([sys.executable, __file__, "--peer", name, "--n", str(n)], capture_output=True, text=True, timeout=args.timeout, env={**os.environ, **SINGLE_THREAD})
                    if out.returncode != 0:
                        rows.append((name, None, None, None, "failed: " + out.stderr.strip().splitlines()[-1][:80]))
                        continue
                    r = json.loads(out.stdout.strip().splitlines()[-1])
                    rows.append((name, r["seconds"], likelihood_at(args.trimetric, data, r["theta"], tmp), r["rmse"], r["theta"]))
                except subprocess.TimeoutExpired:
                    rows.append((name, None, None, None, f"timed out after {args.timeout:.0f} s"))
            base = rows[0][1]
            for name, sec, ll, rmse, theta in rows:
                fmt = lambda v, f: (f % v) if v is not None else "-"
                ratio = sec / base if sec is not None else None
                log10psi = None if ll is None else (2 * ll / n + 1 + math.log(2 * math.pi)) * n / math.log(10)
                th = theta if isinstance(theta, str) else "[" + ", ".join(f"{t:.4g}" for t in theta) + "]"
                print(f"{n:>5} {name:<20} {fmt(sec, '%9.3f'):>9} {fmt(ratio, '%7.1f'):>7} {fmt(ll, '%11.2f'):>11} {fmt(log10psi, '%13.1f'):>13} {fmt(rmse, '%11.3e'):>11}  {th}")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
