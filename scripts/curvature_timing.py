#!/usr/bin/env python3
"""Time per vertex of principal-curvature estimation on one (large) mesh: trimetric against
libigl and pymeshlab, in one run, with ratios.

Usage (from the repository root):
    /work/venv-curv/bin/pip install numpy libigl pymeshlab
    cargo build --release -p trimetric-cli
    target/release/trimetric shape torus --vertices 1000000 -o /tmp/torus1m.ply
    /work/venv-curv/bin/python scripts/curvature_timing.py /tmp/torus1m.ply [--rounds 2]

Settings: trimetric `curvature --rings 3` with `sections` (the paper) and `sections-fit`
(ours), on all cores (2 here), timed by the `seconds` of its --json summary (the curvature
call alone, as below); libigl `principal_curvature(V, F, 3, useKring=True)` (3 rings) and
pymeshlab `compute_curvature_principal_directions_per_vertex` ('Quadric Fitting' and 'Scale
Dependent Quadric Fitting' at 2% of the bounding-box diagonal), both single-threaded, timed
around the call with the mesh already loaded. Each tool runs `rounds` times interleaved; the
minimum is reported. Accuracy is not measured here (see scripts/curvature_peers.py).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def time_trimetric(binary, mesh, method):
    out = subprocess.run(
        [binary, "--quiet", "curvature", mesh, "--method", method, "--rings", "3", "--json"],
        check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)["seconds"]


def time_libigl(v, f):
    import igl
    start = time.perf_counter()
    igl.principal_curvature(v, f, 3, True)
    return time.perf_counter() - start


def time_pymeshlab(v, f, method, scale):
    """In a forked child: pymeshlab aborts ("double free or corruption") on some meshes."""
    read, write = os.pipe()
    if os.fork() == 0:
        os.close(read)
        import pymeshlab
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(v, f))
        kwargs = {"method": method, "curvcolormethod": "Max Curvature", "autoclean": False}
        if scale is not None:
            kwargs["scale"] = pymeshlab.PercentageValue(scale)
        start = time.perf_counter()
        ms.compute_curvature_principal_directions_per_vertex(**kwargs)
        os.write(write, repr(time.perf_counter() - start).encode())
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as pipe:
        text = pipe.read()
    os.wait()
    if not text:
        raise RuntimeError("pymeshlab crashed")
    return float(text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--binary", default="target/release/trimetric")
    args = ap.parse_args()
    import igl
    v, f = igl.read_triangle_mesh(args.mesh)
    n = len(v)
    tools = {
        "trimetric sections (3 rings)": lambda: time_trimetric(args.binary, args.mesh, "sections"),
        "trimetric sections-fit (3 rings)": lambda: time_trimetric(
            args.binary, args.mesh, "sections-fit"),
        "libigl principal_curvature (3 rings)": lambda: time_libigl(v, f),
        "pymeshlab Quadric Fitting": lambda: time_pymeshlab(v, f, "Quadric Fitting", None),
        "pymeshlab Scale Dependent QF 2%": lambda: time_pymeshlab(
            v, f, "Scale Dependent Quadric Fitting", 2.0),
    }
    best = {name: float("inf") for name in tools}
    for _ in range(args.rounds):
        for name, run in tools.items():
            try:
                best[name] = min(best[name], run())
                print(f"{name}: {best[name]:.2f} s", file=sys.stderr, flush=True)
            except Exception as e:  # a peer that fails is reported, not fatal
                print(f"{name}: failed: {e}", file=sys.stderr)
    reference = best["trimetric sections-fit (3 rings)"]
    print(f"mesh: {args.mesh}: {n} vertices, {len(f)} faces; best of {args.rounds} rounds")
    print(f"{'tool':40s} {'seconds':>9s} {'us/vertex':>10s} {'vs sections-fit':>16s}")
    for name, t in best.items():
        print(f"{name:40s} {t:9.2f} {1e6 * t / n:10.2f} {t / reference:15.2f}x")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
