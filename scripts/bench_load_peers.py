#!/usr/bin/env python3
"""Load a 1M-triangle binary PLY with trimetric, trimesh and libigl; print times and ratios.

Usage (from the repository root):
    python3 -m venv .venv-peers && .venv-peers/bin/pip install numpy trimesh libigl
    cargo build --release
    .venv-peers/bin/python scripts/bench_load_peers.py [--runs 5] [--mesh FILE.ply]

trimetric's times are the in-process read and connectivity times that `trimetric info --json`
reports (plus the whole process's wall time, which also includes validation). trimesh is
timed with `process=False` (as loaded) and with its default processing (merging vertices),
then building its edge/face adjacency; libigl with `read_triangle_mesh`. Peers are optional:
a missing one is reported and skipped. Medians over the runs.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.path.join(ROOT, "target", "release", "trimetric")


def median_time(fn, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def trimetric_times(mesh, runs):
    read, conn, wall = [], [], []
    for _ in range(runs):
        t = time.perf_counter()
        out = subprocess.run([BINARY, "info", mesh, "--json", "--quiet"],
                             check=True, capture_output=True, text=True).stdout
        wall.append(time.perf_counter() - t)
        info = json.loads(out)
        read.append(info["timings"]["read_seconds"])
        conn.append(info["timings"]["connectivity_seconds"])
    return statistics.median(read), statistics.median(conn), statistics.median(wall), info


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--mesh", help="binary PLY to load (default: a generated 1M-face torus)")
    args = ap.parse_args()
    if not os.path.exists(BINARY):
        sys.exit(f"build first: cargo build --release ({BINARY} missing)")
    mesh = args.mesh
    if mesh is None:
        mesh = os.path.join(tempfile.gettempdir(), "trimetric-peers-torus-1m.ply")
        if not os.path.exists(mesh):
            subprocess.run([BINARY, "shape", "torus", "--resolution", "1000", "-o", mesh,
                            "--quiet"], check=True, stdout=subprocess.DEVNULL)

    read, conn, wall, info = trimetric_times(mesh, args.runs)
    ours = read + conn
    print(f"mesh: {mesh} ({info['vertices']} vertices, {info['faces']} faces), "
          f"median of {args.runs} runs, machine load {os.getloadavg()[0]:.1f}")
    print(f"{'tool':<46} {'seconds':>9} {'ratio to trimetric':>19}")
    print(f"{'trimetric read':<46} {read:9.3f}")
    print(f"{'trimetric connectivity':<46} {conn:9.3f}")
    print(f"{'trimetric read + connectivity':<46} {ours:9.3f} {1.0:19.2f}")
    print(f"{'trimetric info process (+validation, wall)':<46} {wall:9.3f} {wall / ours:19.2f}")

    try:
        import trimesh

        t = median_time(lambda: trimesh.load(mesh, process=False), args.runs)
        print(f"{'trimesh.load(process=False)':<46} {t:9.3f} {t / ours:19.2f}")

        def trimesh_with_adjacency():
            m = trimesh.load(mesh)
            m.edges_unique
            m.face_adjacency

        t = median_time(trimesh_with_adjacency, args.runs)
        print(f"{'trimesh.load + edges_unique + face_adjacency':<46} {t:9.3f} {t / ours:19.2f}")
    except ImportError:
        print("trimesh: not installed, skipped")

    try:
        import igl

        t = median_time(lambda: igl.read_triangle_mesh(mesh), args.runs)
        print(f"{'igl.read_triangle_mesh':<46} {t:9.3f} {t / ours:19.2f}")
    except ImportError:
        print("libigl: not installed, skipped")


if __name__ == "__main__":
    main()
