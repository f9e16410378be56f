#!/usr/bin/env python3
"""Geodesic distance fields from one source vertex: trimetric against pygeodesic, potpourri3d,
libigl and scipy, with times and errors against the truth.

Usage (from the repository root):
    python3 -m venv /work/venv-gbench
    /work/venv-gbench/bin/pip install numpy scipy pygeodesic potpourri3d libigl trimesh
    cargo build --release
    /work/venv-gbench/bin/python scripts/geodesic_peers.py [--runs 3] [--skip-slow]
        [--meshes ico10k ico40k jitter40k hull10k igea FILE.ply ...] [--slow-budget 300]
        [--binary $CARGO_TARGET_DIR/release/trimetric]

Meshes (written once into --workdir, default $TMPDIR/trimetric-geodesic-peers):
    ico10k, ico40k  `trimetric shape icosphere --resolution 5 / 6` (10 242 / 40 962 vertices)
    jitter40k       ico40k with every vertex moved tangentially by up to 0.35 mean edge
                    lengths in a random direction, then projected back onto the unit sphere
    hull10k         the convex hull of 10 242 uniformly random points on the unit sphere:
                    irregular valences, sizes and shapes (half the faces obtuse, angles
                    down to 0.2 degrees)
    igea            the scan /work/shared/data/faces/igea.ply (converted to a triangle PLY by
                    `trimetric convert` when trimesh cannot read it: it is stored as strips)
    any other name  a mesh file, like igea
On the unit spheres the truth is the great-circle distance arccos(p . q) from vertex 0, and
the exact polyhedral distance (pygeodesic's MMP) is shown too; on other meshes the truth is
MMP, and the source is the vertex nearest the centroid. Relative errors exclude the
vertices within 3 mean edge lengths of the source.

Every tool sees the same vertices and faces: the file is read with trimesh (process=False)
and the counts are checked against trimetric's (`trimetric info --json` and the number of
rows of the field it writes). trimetric's time is the solve time it reports in-process
(`seconds`: building the edge graph or stencils plus the solve, without reading the file);
the peers' times are taken around their Python calls, precomputation and per-source solve
separately where the tool splits them. Medians over --runs; a method whose runs exceed
REPEAT_BUDGET seconds in total stops repeating (the `runs` column says how many were made).
Methods of `trimetric geodesic --method` that this build does not have (exact, heat, until
they land) are reported as not available. Slow peers (libigl's exact geodesic) run in a
child process killed after --slow-budget seconds, or not at all with --skip-slow (it took
about 100 s at 40k vertices on this 2-core machine, and over 300 s on igea: a whole run took
about 20 minutes, half of it libigl's exact geodesic).

The time ratio is to trimetric's directions method at rings 2 (the default, REFERENCE_ROW).
A point-to-point table follows for a far target, the vertex whose true distance is closest to
2/3 of the farthest (120 degrees away on the spheres; not the antipode, to which every
meridian is a shortest path, so no search region can be smaller than the whole sphere):
trimetric's distance, traced path length and touched fraction (the share of vertices its
restricted search worked on), against MMP's and potpourri3d's edge-flip path.

The peers are optional: a missing one is reported and skipped; no test needs them.
"""

import argparse
import importlib.metadata
import json
import multiprocessing
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.path.join(ROOT, "target", "release", "trimetric")
IGEA = "/work/shared/data/faces/igea.ply"
DEFAULT_MESHES = ["ico10k", "ico40k", "jitter40k", "hull10k", "igea"]
REFERENCE_ROW = "trimetric directions k=2"
REPEAT_BUDGET = 30.0
EXCLUDE_EDGE_LENGTHS = 3.0
JITTER = 0.35
FAR_FRACTION = 2.0 / 3.0  # of the farthest distance: the point-to-point target
SEED = 20240613

# trimetric geodesic variants: (label, CLI arguments, also timed point to point).
OUR_METHODS = [
    ("trimetric edge", ["--method", "edge"], True),
    ("trimetric directions k=1", ["--method", "directions", "--rings", "1"], True),
    (REFERENCE_ROW, ["--method", "directions", "--rings", "2"], True),
    ("trimetric directions k=3", ["--method", "directions", "--rings", "3"], True),
    ("trimetric directions k=2 n=4",
     ["--method", "directions", "--rings", "2", "--directions", "4"], False),
    ("trimetric refine steiner=2", ["--method", "refine", "--steiner", "2"], False),
    ("trimetric exact", ["--method", "exact"], True),
    ("trimetric heat", ["--method", "heat"], True),
]


# ---------------------------------------------------------------------------------------------
# Results and timing


@dataclass
class Result:
    """One method's outcome on one mesh: a field (or a point-to-point answer) and its times."""

    name: str
    seconds: float | None = None
    runs: int = 0
    values: np.ndarray | None = None  # distance per vertex, NaN where unreachable
    phases: dict = field(default_factory=dict)  # median seconds per phase, when split
    note: str = ""
    distance: float | None = None  # point-to-point only
    path_length: float | None = None
    path_points: int | None = None
    touched: float | None = None


def skipped(name, why):
    return Result(name, note=why)


def repeat(run_once, runs):
    """Calls run_once() (returning (phase seconds dict, payload)) up to `runs` times, fewer
    once REPEAT_BUDGET seconds are spent; returns the median phases, last payload, count."""
    samples, payload, spent = [], None, 0.0
    while len(samples) < runs and (not samples or spent < REPEAT_BUDGET):
        phases, payload = run_once()
        samples.append(phases)
        spent += sum(phases.values())
    medians = {k: statistics.median(s[k] for s in samples) for k in samples[0]}
    return medians, payload, len(samples)


def timed_phases(*steps):
    """Runs the callables in order, each on the previous one's return value; returns
    ({step name: seconds}, last value). Steps are (name, callable)."""
    phases, value = {}, None
    for name, step in steps:
        t = time.perf_counter()
        value = step(value)
        phases[name] = time.perf_counter() - t
    return phases, value


def measured(name, run_once, runs, note=""):
    """A Result from repeated runs of a phased computation returning a distance array."""
    phases, values, n = repeat(run_once, runs)
    notes = [x for x in (breakdown(phases), note) if x]
    return Result(name, sum(phases.values()), n, np.asarray(values, dtype=float).ravel(),
                  phases, "; ".join(notes))


def breakdown(phases):
    """'precompute 0.123 + solve 0.004' for a split time, '' for one phase."""
    return " + ".join(f"{k} {v:.3f}" for k, v in phases.items()) if len(phases) > 1 else ""


def in_child(fn, budget):
    """Runs fn() in a forked process and returns its value, or raises TimeoutError."""
    ctx = multiprocessing.get_context("fork")
    receive, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=lambda: send.send(fn()))
    proc.start()
    send.close()  # so that a child dying without an answer ends the wait
    try:
        if not receive.poll(budget):
            raise TimeoutError
        return receive.recv()
    finally:
        proc.kill()
        proc.join()


# ---------------------------------------------------------------------------------------------
# Meshes


@dataclass
class Mesh:
    name: str
    path: str
    vertices: np.ndarray
    faces: np.ndarray
    sphere: bool  # a unit sphere: analytic distances exist
    source: int = 0
    mean_edge: float = 0.0
    note: str = ""


def trimetric(*args, check=True):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, check=check)


def write_mesh(path, vertices, faces):
    """Binary PLY with double coordinates (trimesh's export rounds them to float32)."""
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(vertices)}\n"
              "property double x\nproperty double y\nproperty double z\n"
              f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
    rows = np.zeros(len(faces), dtype=[("n", "u1"), ("v", "<i4", 3)])
    rows["n"], rows["v"] = 3, faces
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(vertices, dtype="<f8").tobytes())
        f.write(rows.tobytes())


def icosphere(path, subdivisions):
    trimetric("shape", "icosphere", "--resolution", str(subdivisions), "-o", path, "--quiet")


def jittered(path, base):
    """Moves each vertex of `base` tangentially, up to JITTER mean edge lengths, and projects
    it back onto the unit sphere."""
    v, f = read_triangles(base)
    rng = np.random.default_rng(SEED)
    step = rng.normal(size=v.shape)
    step -= (step * v).sum(1, keepdims=True) * v
    step /= np.linalg.norm(step, axis=1, keepdims=True)
    step *= JITTER * mean_edge_length(v, f) * rng.uniform(size=(len(v), 1))
    moved = v + step
    write_mesh(path, moved / np.linalg.norm(moved, axis=1, keepdims=True), f)


def random_hull(path, count):
    """The convex hull of uniformly random points on the unit sphere, faces outwards."""
    from scipy.spatial import ConvexHull

    p = np.random.default_rng(SEED).normal(size=(count, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    f = ConvexHull(p).simplices.copy()
    a, b, c = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
    inward = (np.cross(b - a, c - a) * (a + b + c)).sum(1) < 0
    f[inward] = f[inward][:, ::-1]
    write_mesh(path, p, f)


def read_triangles(path):
    import trimesh

    m = trimesh.load(path, process=False, force="mesh")
    if not hasattr(m, "faces") or len(m.faces) == 0:
        return None
    return np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces, dtype=np.int64)


def mean_edge_length(v, f):
    e = unique_edges(f)
    return float(np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1).mean())


def unique_edges(f):
    e = np.sort(f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    return np.unique(e, axis=0)


def generated(workdir, name):
    """(path, sphere) of a named test mesh, writing it on first use; None if unknown."""
    recipes = {
        "ico10k": lambda p: icosphere(p, 5),
        "ico40k": lambda p: icosphere(p, 6),
        "jitter40k": lambda p: jittered(p, generated(workdir, "ico40k")[0]),
        "hull10k": lambda p: random_hull(p, 10242),
    }
    if name not in recipes:
        return None
    path = os.path.join(workdir, f"{name}.ply")
    if not os.path.exists(path):
        recipes[name](path)
    return path, True


def load_mesh(workdir, name):
    known = generated(workdir, name)
    path, sphere = known if known else (IGEA if name == "igea" else name, False)
    note = ""
    tri = read_triangles(path)
    if tri is None:
        # trimesh reads no faces (e.g. PLY triangle strips): let trimetric write triangles.
        converted = os.path.join(workdir, os.path.basename(path).rsplit(".", 1)[0] + "-tri.ply")
        if not os.path.exists(converted):
            trimetric("convert", path, "-o", converted, "--quiet")
        note = f"converted from {path} by trimetric convert (trimesh reads no faces there)"
        path, tri = converted, read_triangles(converted)
    v, f = tri
    mesh = Mesh(os.path.basename(name), path, v, f, sphere, note=note)
    mesh.mean_edge = mean_edge_length(v, f)
    if sphere:
        radius_error = np.abs(np.linalg.norm(v, axis=1) - 1.0).max()
        assert radius_error < 1e-9, f"{name}: vertices off the unit sphere by {radius_error}"
    else:
        mesh.source = int(np.argmin(np.linalg.norm(v - v.mean(0), axis=1)))
    check_counts(mesh)
    return mesh


def check_counts(mesh):
    info = json.loads(trimetric("info", mesh.path, "--json", "--quiet").stdout)
    ours, theirs = (info["vertices"], info["faces"]), (len(mesh.vertices), len(mesh.faces))
    if ours != theirs:
        sys.exit(f"{mesh.path}: trimetric reads {ours} vertices/faces, trimesh {theirs}")


# ---------------------------------------------------------------------------------------------
# trimetric through its CLI


def not_available(proc):
    return proc.returncode != 0 and "invalid value" in proc.stderr


def our_run(mesh, args, workdir, field_out):
    """One `trimetric geodesic --json` run; returns ({solve, wall seconds}, (json, field or
    None)): solve is the time trimetric reports, wall the whole process's."""
    csv = os.path.join(workdir, "field.csv")
    cmd = ["geodesic", mesh.path, "--from", f"v{mesh.source}", *args, "--json", "--quiet"]
    if field_out:
        cmd += ["--field-out", csv]
    t = time.perf_counter()
    proc = trimetric(*cmd, check=False)
    wall = time.perf_counter() - t
    if proc.returncode != 0:
        raise CliError(proc)
    out = json.loads(proc.stdout)
    values = read_field(csv, len(mesh.vertices)) if field_out else None
    return {"solve": out["seconds"], "wall": wall}, (out, values)


class CliError(Exception):
    def __init__(self, proc):
        super().__init__(proc.stderr.strip().splitlines()[0] if proc.stderr.strip() else
                         f"exit {proc.returncode}")
        self.unavailable = not_available(proc)


def read_field(csv, vertex_count):
    with open(csv) as f:
        rows = [line.rstrip("\n").split(",") for line in f.readlines()[1:]]
    if len(rows) != vertex_count or any(int(r[0]) != i for i, r in enumerate(rows)):
        sys.exit(f"{csv}: {len(rows)} rows for {vertex_count} vertices (or out of order)")
    return np.array([float(r[1]) if r[1] else np.nan for r in rows])


def ours(mesh, label, args, runs, workdir, target=None):
    """A Result for one trimetric method: the full field, or the path to `target`."""
    extra = args + ([] if target is None else ["--to", f"v{target}"])
    try:
        phases, (out, values), n = repeat(
            lambda: our_run(mesh, extra, workdir, field_out=target is None), runs)
    except CliError as e:
        return skipped(label, "not available in this build" if e.unavailable else f"failed: {e}")
    r = Result(label, phases["solve"], n, values,
               note=f"wall {phases['wall']:.3f} s with file read",
               touched=out["touched_fraction"])
    if target is not None:
        t = out["targets"][0]
        r.distance, r.path_length, r.path_points = t["distance"], t["path_length"], t["path_points"]
    return r


# ---------------------------------------------------------------------------------------------
# Peers: each returns (phases, distances) for one run


def pygeodesic_algorithm(mesh):
    import pygeodesic.geodesic as pg

    return pg.PyGeodesicAlgorithmExact(mesh.vertices, mesh.faces.astype(np.int32))


def pygeodesic_field(mesh):
    return timed_phases(
        ("init", lambda _: pygeodesic_algorithm(mesh)),
        ("solve", lambda alg: alg.geodesicDistances(np.array([mesh.source]))[0]),
    )


def pp3d_heat_field(mesh):
    import potpourri3d as pp3d

    return timed_phases(
        ("precompute", lambda _: pp3d.MeshHeatMethodDistanceSolver(mesh.vertices, mesh.faces)),
        ("solve", lambda s: s.compute_distance(mesh.source)),
    )


def pp3d_fmm_field(mesh):
    import potpourri3d as pp3d

    return timed_phases(
        ("precompute", lambda _: pp3d.MeshFastMarchingDistanceSolver(mesh.vertices, mesh.faces)),
        ("solve", lambda s: s.compute_distance([[(mesh.source, [])]])),
    )


def igl_heat_field(mesh):
    import igl

    def precompute(_):
        data = igl.HeatGeodesicsData()
        igl.heat_geodesics_precompute(mesh.vertices, mesh.faces, data)
        return data

    return timed_phases(
        ("precompute", precompute),
        ("solve", lambda data: igl.heat_geodesics_solve(data, np.array([mesh.source]))),
    )


def igl_exact_field(mesh):
    import igl

    every = np.arange(len(mesh.vertices), dtype=np.int64)
    return timed_phases(("solve", lambda _: igl.exact_geodesic(
        mesh.vertices, mesh.faces, VS=np.array([mesh.source]), VT=every)))


def scipy_dijkstra_field(mesh):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    def graph(_):
        e = unique_edges(mesh.faces)
        w = np.linalg.norm(mesh.vertices[e[:, 0]] - mesh.vertices[e[:, 1]], axis=1)
        n = len(mesh.vertices)
        return coo_matrix((w, (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()

    return timed_phases(
        ("graph", graph),
        ("solve", lambda g: dijkstra(g, directed=False, indices=mesh.source)),
    )


# (label, module needed, run function, slow)
PEERS = [
    ("pygeodesic exact (MMP)", "pygeodesic", pygeodesic_field, False),
    ("potpourri3d heat", "potpourri3d", pp3d_heat_field, False),
    ("potpourri3d fast marching", "potpourri3d", pp3d_fmm_field, False),
    ("libigl heat", "igl", igl_heat_field, False),
    ("libigl exact", "igl", igl_exact_field, True),
    ("scipy dijkstra (edges)", "scipy", scipy_dijkstra_field, False),
]


def installed(module):
    try:
        __import__(module)
        return True
    except ImportError:
        return False


def peer(mesh, label, module, run, slow, args):
    if not installed(module):
        return skipped(label, f"{module} not installed")
    if slow and args.skip_slow:
        return skipped(label, "slow, skipped (--skip-slow)")
    once = (lambda: in_child(lambda: run(mesh), args.slow_budget)) if slow else (lambda: run(mesh))
    try:
        return measured(label, once, args.runs)
    except TimeoutError:
        return skipped(label, f"over the time budget ({args.slow_budget:.0f} s), stopped")
    except Exception as e:  # a peer failing on a mesh is a result, not a crash
        return skipped(label, f"failed: {type(e).__name__}: {e}")


def with_solve_only(result):
    """The result, plus a row with the per-source solve time alone when precomputed."""
    if "precompute" not in result.phases:
        return [result]
    solve = Result(f"{result.name} (solve only)", result.phases["solve"], result.runs,
                   result.values)
    return [result, solve]


# ---------------------------------------------------------------------------------------------
# Point to point


def pygeodesic_path(mesh, target):
    return timed_phases(
        ("init", lambda _: pygeodesic_algorithm(mesh)),
        ("solve", lambda alg: alg.geodesicDistance(mesh.source, target)[1]),
    )


def pp3d_flip_path(mesh, target):
    import potpourri3d as pp3d

    return timed_phases(
        ("precompute", lambda _: pp3d.EdgeFlipGeodesicSolver(mesh.vertices, mesh.faces)),
        ("solve", lambda s: s.find_geodesic_path(mesh.source, target)),
    )


PATH_PEERS = [
    ("pygeodesic exact (MMP)", "pygeodesic", pygeodesic_path),
    ("potpourri3d edge-flip path", "potpourri3d", pp3d_flip_path),
]


def peer_path(mesh, target, label, module, run, runs):
    if not installed(module):
        return skipped(label, f"{module} not installed")
    try:
        phases, points, n = repeat(lambda: run(mesh, target), runs)
    except Exception as e:
        return skipped(label, f"failed: {type(e).__name__}: {e}")
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
    return Result(label, sum(phases.values()), n, phases=phases, note=breakdown(phases),
                  distance=length, path_length=length, path_points=len(points))


# ---------------------------------------------------------------------------------------------
# Errors and tables


def relative_errors(values, reference, mask):
    """(mean, max) relative error over `mask`, and how many masked vertices have no value."""
    if values is None or values.shape != reference.shape:
        return None
    ok = mask & np.isfinite(values)
    rel = np.abs(values[ok] - reference[ok]) / reference[ok]
    return rel.mean(), rel.max(), int((mask & ~np.isfinite(values)).sum())


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def ratio(seconds, reference):
    return fmt(seconds / reference if seconds and reference else None, ".2f")


def print_table(headers, rows):
    """Columns padded to their widest cell; the first and last (names, notes) left-aligned."""
    widths = [max(len(str(c)) for c in col) for col in zip(headers, *rows)]

    def line(cells):
        last = len(cells) - 1
        return "  ".join(str(c).ljust(w) if i in (0, last) else str(c).rjust(w)
                         for i, (c, w) in enumerate(zip(cells, widths))).rstrip()

    print(line(headers))
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print(line(r))


def reference_time(results):
    return next((r.seconds for r in results if r.name == REFERENCE_ROW and r.seconds), None)


def field_rows(results, references, mask):
    ref_time = reference_time(results)
    rows = []
    for r in results:
        cells = [r.name, r.runs or "-", fmt(r.seconds, ".4f"), ratio(r.seconds, ref_time)]
        notes = [r.note] if r.note else []
        for reference in references.values():
            errors = relative_errors(r.values, reference, mask)
            cells += [fmt(errors and 100 * errors[0], ".4f"),
                      fmt(errors and 100 * errors[1], ".4f")]
            if errors and errors[2]:
                notes.append(f"{errors[2]} vertices without a value")
        rows.append(cells + ["; ".join(dict.fromkeys(notes))])
    return rows


def print_field_table(mesh, results, references):
    primary = next(iter(references.values()))
    mask = primary >= EXCLUDE_EDGE_LENGTHS * mesh.mean_edge
    headers = ["method", "runs", "time s", "x ref"]
    for name in references:
        headers += [f"mean% vs {name}", f"max% vs {name}"]
    print(f"full field from v{mesh.source}; errors over {int(mask.sum())} vertices farther "
          f"than {EXCLUDE_EDGE_LENGTHS:g} mean edge lengths; x ref = time / ({REFERENCE_ROW})")
    print_table(headers + ["note"], field_rows(results, references, mask))


def print_path_table(mesh, target, results, truth, truth_name):
    ref_time = reference_time(results)

    def error(x):
        return fmt(None if x is None else 100 * abs(x - truth) / truth, ".4f")

    print(f"point to point v{mesh.source} -> v{target}: {truth_name} distance {truth:.6f}; "
          f"x ref = time / ({REFERENCE_ROW} to the target)")
    rows = [[r.name, r.runs or "-", fmt(r.seconds, ".4f"), ratio(r.seconds, ref_time),
             fmt(r.distance, ".6f"), error(r.distance),
             fmt(r.path_length, ".6f"), error(r.path_length),
             fmt(r.path_points, "d"), fmt(r.touched, ".4f"), r.note] for r in results]
    print_table(["method", "runs", "time s", "x ref", "distance", f"err% vs {truth_name}",
                 "path length", "path err%", "points", "touched", "note"], rows)


# ---------------------------------------------------------------------------------------------
# Driver


def field_results(mesh, args):
    results = [ours(mesh, label, cli, args.runs, args.workdir) for label, cli, _ in OUR_METHODS]
    for label, module, run, slow in PEERS:
        results += with_solve_only(peer(mesh, label, module, run, slow, args))
    return results


def path_results(mesh, target, args):
    results = [ours(mesh, label, cli, args.runs, args.workdir, target)
               for label, cli, point_to_point in OUR_METHODS if point_to_point]
    results += [peer_path(mesh, target, label, module, run, args.runs)
                for label, module, run in PATH_PEERS]
    return results


def references_for(mesh, results):
    """Named reference fields, the truth first: analytic on spheres, then MMP if it ran."""
    refs = {}
    if mesh.sphere:
        p = mesh.vertices[mesh.source]
        refs["analytic"] = np.arccos(np.clip(mesh.vertices @ p, -1.0, 1.0))
    mmp = next((r.values for r in results if r.name.startswith("pygeodesic") and
                r.values is not None), None)
    if mmp is not None:
        refs["MMP"] = mmp
    return refs


def far_target(truth):
    """The vertex whose distance is closest to FAR_FRACTION of the largest."""
    return int(np.nanargmin(np.abs(truth - FAR_FRACTION * np.nanmax(truth))))


def bench_mesh(name, args):
    mesh = load_mesh(args.workdir, name)
    print(f"\n=== {mesh.name}: {mesh.path}: {len(mesh.vertices)} vertices, {len(mesh.faces)} "
          f"faces, mean edge {mesh.mean_edge:.6g}, source v{mesh.source}"
          + (f"\n    ({mesh.note})" if mesh.note else ""))
    results = field_results(mesh, args)
    refs = references_for(mesh, results)
    if not refs:
        print("no reference (not a unit sphere and pygeodesic did not run): times only")
        refs = {"none": np.full(len(mesh.vertices), np.nan)}
    print_field_table(mesh, results, refs)
    truth_name, truth = next(iter(refs.items()))
    target = far_target(truth)
    print()
    print_path_table(mesh, target, path_results(mesh, target, args), truth[target], truth_name)


def versions():
    names = ["numpy", "scipy", "trimesh", "pygeodesic", "potpourri3d", "libigl"]
    found = []
    for n in names:
        try:
            found.append(f"{n} {importlib.metadata.version(n)}")
        except importlib.metadata.PackageNotFoundError:
            found.append(f"{n} missing")
    return ", ".join(found)


def git_revision():
    proc = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True)
    return proc.stdout.strip() or "unknown"


def main():
    global BINARY
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[2:]))
    ap.add_argument("--meshes", nargs="+", default=DEFAULT_MESHES,
                    help="test mesh names or mesh files (default: %(default)s)")
    ap.add_argument("--runs", type=int, default=3, help="median of this many runs")
    ap.add_argument("--skip-slow", action="store_true", help="skip libigl's exact geodesic")
    ap.add_argument("--slow-budget", type=float, default=300.0,
                    help="seconds a slow peer may take per run before it is stopped")
    ap.add_argument("--binary", default=BINARY, help="trimetric executable")
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(),
                                                      "trimetric-geodesic-peers"))
    args = ap.parse_args()
    BINARY = args.binary
    if not os.path.exists(BINARY):
        sys.exit(f"build first: cargo build --release ({BINARY} missing)")
    os.makedirs(args.workdir, exist_ok=True)
    load = os.getloadavg()
    print(f"trimetric geodesic peers: trimetric {git_revision()}, median of {args.runs} runs, "
          f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print(versions())
    for name in args.meshes:
        bench_mesh(name, args)
    load = os.getloadavg()
    print(f"\nload average at the end {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


if __name__ == "__main__":
    main()
