#!/usr/bin/env python3
"""Principal curvatures on analytic surfaces: libigl, pymeshlab, trimesh and (optionally)
trimetric against the analytic truth, with the error metric of the curvature issue.

Usage (from the repository root):
    python3 -m venv /work/venv-curv
    /work/venv-curv/bin/pip install numpy scipy libigl pymeshlab trimesh rtree
    cargo build --release -p trimetric-cli
    /work/venv-curv/bin/python scripts/curvature_peers.py [--vertices 10000 [40000 160000]]
        [--ours sections,sections-fit,quadric] [--ours-rings 3] [--ours-radius R ...]
        [--trimesh] [--surfaces sphere torus ...] [--binary PATH] [--workdir DIR]

Suite (written by `trimetric shape KIND --vertices N [--irregular --seed 1]
[--noise-edge F | --noise-bbox F] --truth-out T.csv -o M.ply`, so every tool reads the same
file): sphere, cylinder, torus, ellipsoid, saddle, paraboloid (the standard sizes of
`trimetric::shapes::AnalyticSurface::SUITE`), regular and irregular, noise sigma = 0,
0.1/0.5/1% of the mean edge length and 0.02/0.05/0.1% of the bounding-box diagonal, along
the vertex normals (seed 1). The truth is that of the clean vertex positions.

Error (the same numbers as `trimetric::curvature::compare`): over the interior vertices of
the truth CSV (farther than 5 mean edges from a boundary) that have a finite estimate,
RMS(k - k_true) / RMS(k_true) for k1 and k2 separately, then averaged ("rel"); where a
principal curvature vanishes everywhere (the cylinder's k2) its error is divided by the RMS of
the other one. "sign" is the fraction of interior vertices whose class (convex, concave,
saddle, flat; flat threshold 0.5 / bbox diagonal) matches the truth's, a missing estimate
counting as wrong. "dir" is the median angle (degrees, modulo sign) between the estimated and
true k1 directions where the truth has k1 - k2 >= max(flat, 0.25 max(|k1|, |k2|)).

Sign conventions and ordering. Ours: positive where the surface bends away from the outward
normal (sphere +1/r). Every method's raw output is run once on the clean regular sphere and
multiplied by the sign of its median mean curvature there (libigl and pymeshlab both came out
positive, i.e. no flip, in our runs); then k1 = max, k2 = min of the two values, with the
direction of the one that became k1. trimesh gives only the mean and Gaussian curvature
measures over a ball: H and K are those integrals divided by the ball's area pi r^2 (checked on
the sphere), k1,2 = H +- sqrt(max(H^2 - K, 0)), no directions.

Settings: libigl `principal_curvature(V, F, radius, useKring=True)` for radius 2..5 (rings);
pymeshlab `compute_curvature_principal_directions_per_vertex` with methods 'Quadric Fitting',
'Scale Dependent Quadric Fitting' (scale 1, 2, 4, 8% of the bbox diagonal). Left out:
'Taubin approximation' (values of 1e7 at some vertices of the unit sphere, and a "double free
or corruption" abort in one of our runs), 'Principal Component Analysis' and 'Normal Cycles'
(values of another scale on the unit sphere: -826 and 0.0087). pymeshlab writes one curvature to the vertex
quality per run, so each setting runs twice (min and max) and its time is that of one run.
Which of its dir1/dir2 belongs to its max curvature is not consistent (dir2 on the torus and
saddle, dir1 on the cylinder with 'Quadric Fitting'), so its "dir" is the better of the two
pairings per mesh (in its favour). Each pymeshlab call runs in a forked child: it aborts with
"double free or corruption" on some meshes, which then count as failed for that setting.
"best" rows pick, per noise level, the setting with the lowest median rel over the surfaces
(per layout). Times are seconds per vertex of the curvature call alone (the mesh already in
memory); for trimetric the `seconds` of its --json summary when present, else the wall time
of the command. Ratios are peer time / trimetric time (first --ours method).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

SURFACES = ["sphere", "cylinder", "torus", "ellipsoid", "saddle", "paraboloid"]
NOISES = [
    ("clean", None, 0.0),
    ("0.1%e", "--noise-edge", 0.001),
    ("0.5%e", "--noise-edge", 0.005),
    ("1%e", "--noise-edge", 0.01),
    ("0.02%b", "--noise-bbox", 0.0002),
    ("0.05%b", "--noise-bbox", 0.0005),
    ("0.1%b", "--noise-bbox", 0.001),
]
LAYOUTS = ["regular", "irregular"]
DIRECTION_MIN_ANISOTROPY = 0.25
PML_SDQF_SCALES = [1.0, 2.0, 4.0, 8.0]


# ---------------------------------------------------------------- suite generation


def generate(binary, workdir, surface, layout, noise, n):
    """Writes (once) the mesh and truth of one case; returns their paths."""
    name, flag, fraction = noise
    stem = f"{surface}_{layout}_{n}_{name.replace('%', 'pc').replace('.', 'p')}"
    mesh, truth = workdir / f"{stem}.ply", workdir / f"{stem}.truth.csv"
    if not (mesh.exists() and truth.exists()):
        cmd = [str(binary), "-q", "shape", surface, "--vertices", str(n), "--seed", "1"]
        if layout == "irregular":
            cmd.append("--irregular")
        if flag:
            cmd += [flag, str(fraction)]
        cmd += ["--truth-out", str(truth), "-o", str(mesh)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return mesh, truth


def read_truth(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    d1 = np.stack([data["d1x"], data["d1y"], data["d1z"]], axis=1)
    return {"k1": data["k1"], "k2": data["k2"], "d1": d1, "interior": data["interior"] == 1}


# ---------------------------------------------------------------- the error metric


def classes(k1, k2, flat):
    """0 convex, 1 concave, 2 saddle, 3 flat, -1 missing (as trimetric's Class)."""
    out = np.full(len(k1), 3)
    bends_out, bends_in = k1 >= flat, k2 <= -flat
    out[bends_out & bends_in] = 2
    out[bends_out & ~bends_in] = 0
    out[~bends_out & bends_in] = 1
    out[~(np.isfinite(k1) & np.isfinite(k2))] = -1
    return out


def relative(err, true):
    larger = max(true)
    scale = [larger if t <= 1e-9 * larger else t for t in true] if larger > 0 else [1.0, 1.0]
    return [e / s for e, s in zip(err, scale)]


def compare(est, truth, flat):
    """The metric of trimetric::curvature::compare; est = dict k1, k2, d1 (or None)."""
    interior = truth["interior"]
    ok = interior & np.isfinite(est["k1"]) & np.isfinite(est["k2"])
    if not ok.any():
        return {"rel": math.inf, "sign": 0.0, "dir": None, "missing": int(interior.sum())}
    rms = lambda x: float(np.sqrt(np.mean(x[ok] ** 2)))
    err = [rms(est["k1"] - truth["k1"]), rms(est["k2"] - truth["k2"])]
    k1r, k2r = relative(err, [rms(truth["k1"]), rms(truth["k2"])])
    est_class = classes(est["k1"], est["k2"], flat)
    true_class = classes(truth["k1"], truth["k2"], flat)
    sign = float(np.mean(est_class[interior] == true_class[interior]))
    directions = [median_angle(est[k], truth, ok, flat) for k in ("d1", "d1_alt") if k in est]
    directions = [d for d in directions if d is not None]
    return {
        "rel": 0.5 * (k1r + k2r),
        "k1": k1r,
        "k2": k2r,
        "sign": sign,
        "dir": min(directions) if directions else None,
        "missing": int(interior.sum() - ok.sum()),
    }


def median_angle(d1, truth, ok, flat):
    """Median angle (degrees, modulo sign) of d1 to the true k1 direction where anisotropic."""
    direction = None
    if d1 is not None:
        gap = truth["k1"] - truth["k2"]
        big = np.maximum(np.abs(truth["k1"]), np.abs(truth["k2"]))
        use = ok & (gap >= flat) & (gap >= DIRECTION_MIN_ANISOTROPY * big)
        d = d1[use]
        t = truth["d1"][use]
        norms = np.linalg.norm(d, axis=1)
        good = norms > 0
        if good.any():
            d, t = d[good] / norms[good, None], t[good]
            cross = np.linalg.norm(np.cross(d, t), axis=1)
            angles = np.degrees(np.arctan2(cross, np.abs(np.sum(d * t, axis=1))))
            direction = float(np.median(angles))
    return direction


def ordered(a, b, da, db, sign):
    """k1 >= k2 with the matching directions, after multiplying by the convention sign."""
    a, b = sign * a, sign * b
    swap = b > a
    k1, k2 = np.where(swap, b, a), np.where(swap, a, b)
    d1 = None
    if da is not None:
        d1 = np.where(swap[:, None], db, da)
    return {"k1": k1, "k2": k2, "d1": d1}


# ---------------------------------------------------------------- the methods


class Quiet:
    """Silences C-level stdout (pymeshlab prints a line per fit)."""

    def __enter__(self):
        sys.stdout.flush()
        self.saved = os.dup(1)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)

    def __exit__(self, *exc):
        os.dup2(self.saved, 1)
        os.close(self.saved)


class Method:
    """One tool with one setting: raw(mesh) -> (a, b, da, db) and its time in seconds."""

    def __init__(self, name, family, run, ambiguous_pairing=False):
        self.name, self.family, self.run = name, family, run
        self.ambiguous_pairing = ambiguous_pairing
        self.sign = 1.0

    def estimate(self, mesh):
        a, b, da, db, seconds = self.run(mesh)
        est = ordered(a, b, da, db, self.sign)
        if self.ambiguous_pairing:
            est["d1_alt"] = ordered(a, b, db, da, self.sign)["d1"]
        return est, seconds


def isolated(fn, *args):
    """fn(*args) in a forked child, so that a crash (pymeshlab aborts with "double free or
    corruption" on some meshes) fails one case instead of the whole run."""
    import multiprocessing as mp
    import pickle

    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)

    def target():
        try:
            child.send_bytes(pickle.dumps(("ok", fn(*args))))
        except Exception as e:  # reported in the parent
            child.send_bytes(pickle.dumps(("error", repr(e))))

    proc = ctx.Process(target=target)
    proc.start()
    child.close()
    try:
        status, value = pickle.loads(parent.recv_bytes())
    except EOFError:
        status, value = "error", "crashed"
    proc.join()
    if status != "ok":
        raise RuntimeError(f"{value} (exit code {proc.exitcode})")
    return value


def libigl_methods():
    import igl

    def make(radius):
        def run(mesh):
            V, F = mesh["V"], mesh["F"]
            t = time.perf_counter()
            pd1, pd2, pv1, pv2, _bad = igl.principal_curvature(V, F, radius, True)
            return pv1, pv2, pd1, pd2, time.perf_counter() - t

        return Method(f"libigl r={radius}", "libigl", run)

    return [make(r) for r in (2, 3, 4, 5)]


def pymeshlab_methods():
    import pymeshlab

    def make(label, method, scale=None):
        def run(mesh):
            return isolated(run_here, mesh)

        def run_here(mesh):
            ms = pymeshlab.MeshSet()
            ms.add_mesh(pymeshlab.Mesh(mesh["V"], mesh["F"]))
            kwargs = {"method": method, "autoclean": False}
            if scale is not None:
                kwargs["scale"] = pymeshlab.PercentageValue(scale)
            out, seconds = {}, 0.0
            for which in ("Max Curvature", "Min Curvature"):
                with Quiet():
                    t = time.perf_counter()
                    ms.compute_curvature_principal_directions_per_vertex(
                        curvcolormethod=which, **kwargs
                    )
                    seconds = time.perf_counter() - t
                m = ms.current_mesh()
                out[which] = m.vertex_scalar_array().copy()
            m = ms.current_mesh()
            if m.vertex_number() != len(mesh["V"]):
                raise RuntimeError("pymeshlab changed the vertex count")
            d1 = m.vertex_curvature_principal_dir1_matrix().copy()
            d2 = m.vertex_curvature_principal_dir2_matrix().copy()
            return out["Max Curvature"], out["Min Curvature"], d2, d1, seconds

        return Method(label, "pymeshlab", run, ambiguous_pairing=True)

    methods = [make("pml quadric", "Quadric Fitting")]
    methods += [
        make(f"pml sdqf {s:g}%", "Scale Dependent Quadric Fitting", s) for s in PML_SDQF_SCALES
    ]
    return methods


def trimesh_methods(edge_multiples=(3.0,)):
    import trimesh
    import trimesh.curvature as tc

    def make(multiple):
        def run(mesh):
            m = trimesh.Trimesh(mesh["V"], mesh["F"], process=False)
            r = multiple * mesh["edge"]
            t = time.perf_counter()
            H = tc.discrete_mean_curvature_measure(m, m.vertices, r) / (math.pi * r * r)
            K = tc.discrete_gaussian_curvature_measure(m, m.vertices, r) / (math.pi * r * r)
            seconds = time.perf_counter() - t
            root = np.sqrt(np.maximum(H * H - K, 0.0))
            return H + root, H - root, None, None, seconds

        return Method(f"trimesh {multiple:g}e", "trimesh", run)

    return [make(m) for m in edge_multiples]


def ours_methods(binary, methods, rings, radii, workdir):
    def make(method, option, value):
        label = f"ours {method}" + (f" {option[2:]}={value}" if option else "")

        def run(mesh):
            out = workdir / "ours_out.csv"
            cmd = [str(binary), "-q", "curvature", str(mesh["path"]), "--method", method]
            if option:
                cmd += [option, str(value)]
            cmd += ["-o", str(out), "--json"]
            t = time.perf_counter()
            done = subprocess.run(cmd, check=True, capture_output=True, text=True)
            seconds = time.perf_counter() - t
            try:
                seconds = float(json.loads(done.stdout)["seconds"])
            except (ValueError, KeyError, TypeError):
                pass
            data = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding=None)
            cols = lambda *names: np.stack([data[n].astype(float) for n in names], axis=1)
            return (
                data["k1"].astype(float),
                data["k2"].astype(float),
                cols("d1x", "d1y", "d1z"),
                cols("d2x", "d2y", "d2z"),
                seconds,
            )

        return Method(label, "ours", run)

    out = []
    for method in methods:
        settings = [("--rings", r) for r in rings] + [("--radius", r) for r in radii]
        out += [make(method, o, v) for o, v in settings] or [make(method, None, None)]
    return out


# ---------------------------------------------------------------- running


def load(path):
    import igl

    V, F = igl.read_triangle_mesh(str(path))
    F = F.astype(np.int64)
    edges = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    edge = float(np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1).mean())
    diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    return {"V": V, "F": F, "path": path, "edge": edge, "diag": diag}


def align_signs(methods, binary, workdir, n):
    """Each method's convention sign from the clean regular sphere (truth +1/r)."""
    path, _ = generate(binary, workdir, "sphere", "regular", NOISES[0], n)
    mesh = load(path)
    for m in methods:
        a, b, *_ = m.run(mesh)
        mean = np.nanmedian(0.5 * (np.asarray(a) + np.asarray(b)))
        m.sign = -1.0 if mean < 0 else 1.0
        print(f"# sign of {m.name}: {m.sign:+.0f} (median raw mean curvature {mean:.4g})")


def fmt(x, scale=100.0, digits=2):
    if x is None:
        return "-"
    if not math.isfinite(x):
        return "inf"
    return f"{x * scale:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--vertices", type=int, nargs="+", default=[10_000])
    ap.add_argument("--surfaces", nargs="+", default=SURFACES)
    ap.add_argument("--layouts", nargs="+", default=LAYOUTS)
    ap.add_argument("--ours", default="", help="comma-separated trimetric methods (optional)")
    ap.add_argument("--ours-rings", type=int, nargs="*", default=[])
    ap.add_argument("--ours-radius", type=float, nargs="*", default=[])
    ap.add_argument("--trimesh", action="store_true", help="also trimesh's ball measures")
    ap.add_argument("--no-pymeshlab", action="store_true")
    ap.add_argument("--binary", default=None)
    ap.add_argument("--workdir", default=None)
    args = ap.parse_args()

    target = os.environ.get("CARGO_TARGET_DIR", "target")
    binary = Path(args.binary or Path(target) / "release" / "trimetric")
    workdir = Path(args.workdir or Path(tempfile.gettempdir()) / "trimetric-curvature-peers")
    workdir.mkdir(parents=True, exist_ok=True)

    methods = libigl_methods()
    if not args.no_pymeshlab:
        methods += pymeshlab_methods()
    if args.trimesh:
        methods += trimesh_methods()
    if args.ours:
        methods = (
            ours_methods(binary, args.ours.split(","), args.ours_rings, args.ours_radius, workdir)
            + methods
        )
    print(f"# trimetric binary: {binary}; workdir: {workdir}")
    print(f"# python {sys.version.split()[0]}, numpy {np.__version__}")
    align_signs(methods, binary, workdir, 2500)

    for n in args.vertices:
        results = {}  # (layout, surface, noise, method) -> metrics
        times = {}  # method -> list of seconds per vertex
        print(f"\n## {n} vertices: rel % / sign % / dir deg per case")
        print(f"{'layout':9} {'surface':10} {'noise':7} {'method':24} {'rel%':>8} {'k1%':>8} "
              f"{'k2%':>8} {'sign%':>7} {'dir':>6} {'miss':>5} {'us/v':>7}")
        for layout in args.layouts:
            for surface in args.surfaces:
                for noise in NOISES:
                    path, truth_path = generate(binary, workdir, surface, layout, noise, n)
                    mesh, truth = load(path), read_truth(truth_path)
                    flat = 0.5 / mesh["diag"]
                    for m in methods:
                        try:
                            est, seconds = m.estimate(mesh)
                        except Exception as e:  # a peer failing on one mesh is reported
                            print(f"# {m.name} failed on {path.name}: {e}")
                            continue
                        r = compare(est, truth, flat)
                        results[(layout, surface, noise[0], m.name)] = r
                        times.setdefault(m.name, []).append(seconds / len(mesh["V"]))
                        print(f"{layout:9} {surface:10} {noise[0]:7} {m.name:24} "
                              f"{fmt(r['rel']):>8} {fmt(r.get('k1')):>8} {fmt(r.get('k2')):>8} "
                              f"{fmt(r['sign'], 100, 1):>7} {fmt(r['dir'], 1, 1):>6} "
                              f"{r['missing']:>5} {seconds / len(mesh['V']) * 1e6:>7.2f}",
                              flush=True)
        summarise(results, times, methods, args, n)


def summarise(results, times, methods, args, n):
    names = [m.name for m in methods]
    families = sorted({m.family for m in methods}, key=[m.family for m in methods].index)
    for layout in args.layouts + ["both"]:
        layouts = args.layouts if layout == "both" else [layout]

        def median_rel(name, noise, key="rel"):
            vals = [results[(l, s, noise, name)][key] for l in layouts for s in args.surfaces
                    if (l, s, noise, name) in results and results[(l, s, noise, name)][key] is not None]
            return float(np.median(vals)) if vals else None

        print(f"\n## {n} vertices, {layout}: median over surfaces of rel % (sign % min over "
              f"saddle+paraboloid in brackets)")
        header = f"{'method':24}" + "".join(f"{noise[0]:>16}" for noise in NOISES)
        print(header)
        for name in names:
            row = f"{name:24}"
            for noise in NOISES:
                sign = [results[(l, s, noise[0], name)]["sign"] for l in layouts
                        for s in ("saddle", "paraboloid") if (l, s, noise[0], name) in results]
                rel = median_rel(name, noise[0])
                row += f"{fmt(rel):>9} [{fmt(min(sign) if sign else None, 100, 0):>3}]" + " "
            print(row)
        for family in families:
            members = [m.name for m in methods if m.family == family]
            row, picks = f"{family + ' best':24}", []
            for noise in NOISES:
                scored = [(median_rel(nm, noise[0]), nm) for nm in members]
                scored = [s for s in scored if s[0] is not None]
                if not scored:
                    row += f"{'-':>16}"
                    continue
                best = min(scored)
                picks.append(f"{noise[0]}: {best[1]}")
                row += f"{fmt(best[0]):>16}"
            print(row)
            print(f"{'':24}  picks: " + "; ".join(picks))
        print(f"\n## {n} vertices, {layout}: median direction error (deg) over surfaces")
        print(header)
        for name in names:
            print(f"{name:24}" + "".join(f"{fmt(median_rel(name, noise[0], 'dir'), 1, 1):>16}"
                                         for noise in NOISES))
    print(f"\n## {n} vertices: time per vertex (median over all cases)")
    ours = next((m.name for m in methods if m.family == "ours"), None)
    ref = float(np.median(times[ours])) if ours and ours in times else None
    for name in names:
        if name not in times:
            continue
        t = float(np.median(times[name]))
        ratio = f"  {t / ref:.2f}x {ours}" if ref else ""
        print(f"{name:24} {t * 1e6:9.2f} us/vertex{ratio}")


if __name__ == "__main__":
    main()
