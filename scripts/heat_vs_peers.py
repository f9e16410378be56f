#!/usr/bin/env python3
"""Heat-method geodesic distance: trimetric vs libigl and potpourri3d, side by side.

Usage (from the repository root):
    python3 -m venv /work/venv-heat && /work/venv-heat/bin/pip install potpourri3d libigl numpy
    /work/venv-heat/bin/python scripts/heat_vs_peers.py [--subdivisions 6] [--rounds 5]
        [--sources 10] [--mesh FILE.ply]

The mesh is the unit icosphere with 10·4^s + 2 vertices (s = 6: 40 962), written by
trimetric's `heat_timing` example so every tool reads the very same file; or, with --mesh,
any mesh file (then errors are reported against trimetric instead of the great circle).

Every tool uses t = h² (h = mean edge length): trimetric `HeatOptions::default()`
(time_factor 1, operators on the intrinsic Delaunay triangulation, like potpourri3d's robust
mode; `--laplacian mesh` on the command line gives the plain cotangent operators), libigl
`heat_geodesics_precompute(V, F, h², data)` (plain cotangent operators), potpourri3d
`MeshHeatMethodDistanceSolver(V, F, t_coef=1)`, both with `use_robust=False` (plain) and with
its default `use_robust=True` (intrinsic Delaunay retriangulation and mollification).

Timing: `rounds` rounds; in each, every tool builds its solver once and computes distances
from `sources` single vertices v = k·n/sources; reported are the median build time and the
median over the rounds of each round's median per-source time. Tools run interleaved, so load
changes on a shared machine hit all of them alike. trimetric is timed in-process by the
example (the file read and process start are excluded, as the Python timings exclude the
import and file read), with its default thread count and with RAYON_NUM_THREADS=1; libigl and
potpourri3d (Eigen) are single-threaded.

Errors (sphere): distances from vertex 0 against the great-circle distance, over vertices at
least 5 h from the source: mean and max of |d − d*| / d*, and the max of |d − d*| (radius 1).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
EXAMPLE = os.path.join(TARGET, "release", "examples", "heat_timing")


def build_example():
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "trimetric", "--example", "heat_timing"],
        cwd=ROOT,
        check=True,
    )


def run_trimetric(mesh_args, sources, distances_path, threads=None):
    """One round of the Rust example: (build seconds, per-source seconds)."""
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    args = [EXAMPLE, *mesh_args, "--runs", "1", "--sources", str(sources)]
    args += ["--distances", distances_path]
    out = subprocess.run(args, env=env, check=True, capture_output=True, text=True).stdout
    report = json.loads(out)
    return report["precompute_s"], report["solve_s"]


def time_peer(build, solve, sources, n):
    """Builds once, then solves from each source: (build seconds, [per-source seconds], d0)."""
    start = time.perf_counter()
    solver = build()
    built = time.perf_counter() - start
    per_source, first = [], None
    for k in range(sources):
        start = time.perf_counter()
        d = solve(solver, k * n // sources)
        per_source.append(time.perf_counter() - start)
        if k == 0:
            first = np.asarray(d, dtype=float)
    return built, per_source, first


def peers(V, F, h):
    """name -> (build(), solve(solver, vertex)) for each available peer."""
    tools = {}
    try:
        import igl

        def igl_build():
            data = igl.HeatGeodesicsData()
            igl.heat_geodesics_precompute(V, F, h * h, data)
            return data

        tools["libigl"] = (
            igl_build,
            lambda data, v: igl.heat_geodesics_solve(data, np.array([v], dtype=np.int64)),
        )
    except ImportError:
        print("libigl not installed: skipped", file=sys.stderr)
    try:
        import potpourri3d as pp3d

        for robust in (False, True):
            tools[f"potpourri3d robust={robust}"] = (
                lambda robust=robust: pp3d.MeshHeatMethodDistanceSolver(
                    V, F, t_coef=1.0, use_robust=robust
                ),
                lambda solver, v: solver.compute_distance(v),
            )
    except ImportError:
        print("potpourri3d not installed: skipped", file=sys.stderr)
    return tools


def read_mesh(path):
    import potpourri3d as pp3d

    V, F = pp3d.read_mesh(path)
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int64)


def sphere_errors(d, V, h):
    truth = np.arctan2(np.linalg.norm(np.cross(V, V[0]), axis=1), V @ V[0])
    far = truth >= 5 * h
    relative = np.abs(d[far] - truth[far]) / truth[far]
    return f"mean rel {relative.mean():.4f}  max rel {relative.max():.4f}  " \
        f"max abs {np.abs(d - truth).max():.4f}"


def difference_to(reference, d, h):
    ok = np.isfinite(reference) & np.isfinite(d)
    gap = np.abs(d[ok] - reference[ok]) / h
    return f"vs trimetric: mean {gap.mean():.3f} h  max {gap.max():.3f} h"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--subdivisions", type=int, default=6)
    parser.add_argument("--mesh", help="use this mesh file instead of the icosphere")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--sources", type=int, default=10)
    parser.add_argument("--no-build", action="store_true")
    args = parser.parse_args()
    if not args.no_build:
        build_example()

    with tempfile.TemporaryDirectory() as tmp:
        rust_d = os.path.join(tmp, "trimetric.txt")
        if args.mesh:
            path = args.mesh
        else:
            path = os.path.join(tmp, "icosphere.ply")
            subprocess.run(
                [EXAMPLE, "--icosphere", str(args.subdivisions), "--write", path, "--runs", "1",
                 "--sources", "1"],
                check=True, capture_output=True,
            )
        mesh_args = ["--mesh", path]
        V, F = read_mesh(path)
        n = len(V)
        h = float(np.mean(np.linalg.norm(V[F[:, [1, 2, 0]]] - V[F], axis=2)))
        tools = peers(V, F, h)
        threads = os.cpu_count()
        builds = {name: [] for name in ["trimetric", "trimetric 1 thread", *tools]}
        solves = {name: [] for name in builds}
        distances = {}
        for _ in range(args.rounds):
            for name, count in (("trimetric", None), ("trimetric 1 thread", 1)):
                b, s = run_trimetric(mesh_args, args.sources, rust_d, count)
                builds[name].append(b)
                solves[name].append(s)
            distances["trimetric"] = np.loadtxt(rust_d)
            for name, (build, solve) in tools.items():
                b, s, d0 = time_peer(build, solve, args.sources, n)
                builds[name].append(b)
                solves[name].append(statistics.median(s))
                distances[name] = d0

    print(f"mesh: {args.mesh or f'unit icosphere, {args.subdivisions} subdivisions'}: "
          f"{n} vertices, {len(F)} faces, h = {h:.4g}, t = h² = {h * h:.4g}; "
          f"{args.rounds} rounds x {args.sources} sources; {threads} cores")
    print(f"{'tool':<28} {'precompute s':>13} {'per source s':>13}   accuracy (source vertex 0)")
    reference = distances["trimetric"]
    for name in builds:
        d = distances.get(name if name in distances else "trimetric")
        if args.mesh:
            accuracy = "" if name.startswith("trimetric") else difference_to(reference, d, h)
        else:
            accuracy = sphere_errors(d, V, h)
        print(f"{name:<28} {statistics.median(builds[name]):>13.4f} "
              f"{statistics.median(solves[name]):>13.5f}   {accuracy}")


if __name__ == "__main__":
    main()
